//! bcbench-core: the plugin API and the shared numerics of bcbench.
//!
//! A run of bcbench solves the pressure Poisson equation (PPE) `∇²p = b` (Sun et al. 2023,
//! Eq. 1) on a domain Ω with Neumann or Dirichlet data on each boundary piece (Eq. 2), using
//! one *boundary treatment* and one *interior scheme*:
//!
//! - an [`InteriorScheme`], prepared once per case into a [`Stencil`], turns a centre and its
//!   neighbours into Laplacian weights (MPS, least squares, …);
//! - a [`BoundaryTreatment`] receives the [`Setup`] (problem, particles, prepared scheme) and
//!   returns its contribution as data, a [`Discretisation`]: extra unknown nodes with their
//!   closure equations, derived (ghost) points, fluid particles tied to other unknowns, and
//!   boundary probes where the wall pressure is read back;
//! - the core assembles the global sparse system ([`assemble`]), solves it with sparse LU
//!   or a Krylov method ([`LinearSystem::solve`], from `bcbench-linalg`, re-exported here) and
//!   measures the errors against the exact solution ([`evaluate`]).
//!
//! Both are [`Plugin`]s, which the harness's registry builds from manifest parameters, and
//! [`pipeline::run`] chains the steps of one case. Plugins depend on this crate alone and use
//! nothing but its public API.
#![deny(missing_docs)]

pub use assembly::{Assembled, assemble, merge_terms};
pub use bcbench_linalg::{
    Factorisation, IterativeParams, KrylovMethod, LinearSystem, Preconditioner, SolveError,
    SolveReport, SolveTimings, Solver,
};
pub use error::{Error, EvaluationError, GeometryError, SolutionError, StencilError};
pub use evaluation::{Evaluation, evaluate, evaluate_checked};
pub use geometry::{
    Arc, BoundaryPoint, Domain, Nearest, Piece, RandomShape, Segment, Vertex, random, shapes,
};
pub use gradient::{GRADIENT_SUPPORT, ls_gradients, wall_gradient_error};
pub use metrics::{ErrorNorms, convergence_orders, global_order, relative_errors};
pub use neighbours::CellList;
pub use particles::{LatticeSpec, Layout, MAX_LATTICE_SITES, MAX_OFFSET, Particles};
pub use plugin::{BoundaryPlugin, Capabilities, InteriorPlugin, Plugin, PluginInfo, check_param};
pub use problem::{BoundaryCondition, ConditionKind, Problem};
pub use rng::SplitMix64;
pub use scheme::{InteriorScheme, SchemeContext, Stencil};
pub use sharp_limits::{SharpLimit, Sharpness};
pub use solution::{
    ExactSolution, Expression, MAX_DERIVATIVE_LEN, MAX_EXPRESSION_DEPTH, MAX_EXPRESSION_LEN,
    TaylorGreen,
};
pub use treatment::{
    Affine, BoundaryProbe, BoundaryTreatment, Closure, Discretisation, ExtraNode, Ghost, NodeRef,
    Row, Setup,
};
pub use tuning::{FixedParam, ParamValue, SearchRange, TunedParam, Tuning, TuningError};

/// A point or a vector of the plane, in f64.
pub type Vec2 = nalgebra::Vector2<f64>;

mod assembly;
mod error;
mod evaluation;
mod geometry;
mod gradient;
mod metrics;
pub mod neighbourhood;
mod neighbours;
mod particles;
pub mod pipeline;
mod plugin;
mod problem;
mod rng;
mod scheme;
mod sharp_limits;
mod solution;
pub mod taylor;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
mod treatment;
mod tuning;

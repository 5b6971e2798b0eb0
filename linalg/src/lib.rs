//! bcbench-linalg: the sparse linear algebra of bcbench, apart from the plugin API.
//!
//! One square sparse system in row form, [`LinearSystem`], and its solution `A x = f`:
//!
//! - by sparse LU with partial pivoting (faer's simplicial or supernodal factorisation, COLAMD
//!   ordering): about `O(N^1.5)` flops to factor a 2D stencil matrix of `N` unknowns and
//!   `O(N log N)` per triangular solve;
//! - or by a right-preconditioned Krylov method ([`KrylovMethod`]: BiCGSTAB, restarted GMRES)
//!   with an ILU(0), Jacobi or smoothed-aggregation AMG preconditioner ([`Preconditioner`]):
//!   `O(nnz)` per iteration and per V-cycle, `O(nnz)` to set the AMG hierarchy up;
//! - a pure-Neumann system (`A·1 = 0`) is solved bordered, with the multiplier that measures
//!   its incompatibility;
//! - a [`Factorisation`] keeps the LU of one matrix for new right-hand sides (a projection
//!   method solves the same pressure matrix every step): two triangular solves each;
//! - after an LU solve, the 1-norm condition estimate `‖M‖₁ ‖M⁻¹‖₁` (Hager–Higham), a few
//!   triangular solves with the factors at hand.
//!
//! Every step is deterministic and bit-identical whatever the thread count: LU runs on one
//! thread, and the Krylov methods split work only in ways that cannot change a sum.
//!
//! The PPE pipeline of `bcbench-core` and the flow solver both solve through this crate; the
//! core re-exports its public items, so a plugin never names it.
#![deny(missing_docs)]

pub use krylov::{IterativeParams, KrylovMethod, Preconditioner, Solver};
pub use linsolve::{Factorisation, LinearSystem, SolveReport, SolveTimings};

mod amg;
mod condition;
mod krylov;
mod linsolve;
mod sparse_lu;

/// A linear solve that failed: the matrix is singular or too ill-conditioned to trust, the
/// system is malformed, or an iterative method did not converge. The message says which.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct SolveError(pub String);

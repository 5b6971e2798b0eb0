//! The boundary-treatment plugin API and the data a treatment returns.
//!
//! A treatment never touches the global matrix. It describes its work as a
//! [`Discretisation`]; [`crate::assemble`] turns that, plus the interior scheme's rows, into
//! one sparse system.
//!
//! Node numbering: `NodeRef::Fluid(i)` is fluid particle `i` of [`crate::Particles`];
//! `NodeRef::Extra(k)` is entry `k` of [`Discretisation::extra`]. Every extra node and every
//! fluid particle that is not *tied* carries one unknown and needs one equation.

use crate::{Capabilities, Error, Particles, Problem, SchemeContext, Stencil, Vec2};

/// A reference to a node that may carry an unknown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum NodeRef {
    /// Fluid particle `i`.
    Fluid(usize),
    /// Extra node `k` of the discretisation.
    Extra(usize),
}

/// An affine expression `Σ c_k p(node_k) + constant`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Affine {
    /// Coefficients on nodes.
    pub terms: Vec<(NodeRef, f64)>,
    /// Constant part.
    pub constant: f64,
}

impl Affine {
    /// The constant `value`, on no node.
    pub fn constant(value: f64) -> Self {
        Self {
            terms: Vec::new(),
            constant: value,
        }
    }

    /// The value of one node.
    pub fn node(node: NodeRef) -> Self {
        Self {
            terms: vec![(node, 1.0)],
            constant: 0.0,
        }
    }
}

/// One linear equation `Σ c_k p(node_k) = rhs`. Terms may name tied fluid particles: the
/// core substitutes their ties.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Row {
    /// Coefficients on nodes.
    pub terms: Vec<(NodeRef, f64)>,
    /// Right-hand side.
    pub rhs: f64,
}

/// How an extra node's unknown is closed.
#[derive(Debug, Clone, PartialEq)]
pub enum Closure {
    /// The interior scheme's Laplacian at the node over the visible points within `r_e`,
    /// equal to `b` at the node (for example VPM wall particles, LRBP M nodes).
    Interior,
    /// An explicit equation supplied by the treatment.
    Equation(Row),
}

/// An extra node that carries an unknown (a wall particle, a background particle).
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraNode {
    /// Position.
    pub position: Vec2,
    /// Class label for diagnostics and plots (`"wall"`, `"G"`, `"D"`, `"M"`, …).
    pub class: &'static str,
    /// Whether the node is a neighbour in interior-scheme stencils.
    pub visible: bool,
    /// Its equation.
    pub closure: Closure,
}

/// A derived point: visible to interior stencils, with a value tied to unknowns (a dummy
/// particle, a mirror image). Terms may name tied fluid particles.
#[derive(Debug, Clone, PartialEq)]
pub struct Ghost {
    /// Position.
    pub position: Vec2,
    /// Class label (`"dummy"`, `"mirror"`, …).
    pub class: &'static str,
    /// Its value.
    pub value: Affine,
}

/// A point on the boundary where the treatment reads the wall pressure back (for boundary
/// errors and the paper's Fig. 10).
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryProbe {
    /// Position on the boundary.
    pub position: Vec2,
    /// Arc-length coordinate along the boundary.
    pub arc_length: f64,
    /// The pressure there, in terms of nodes.
    pub value: Affine,
}

/// Everything a treatment contributes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Discretisation {
    /// Extra unknowns with their closures.
    pub extra: Vec<ExtraNode>,
    /// Derived visible points.
    pub ghosts: Vec<Ghost>,
    /// Fluid particles whose value is tied to other unknowns: they carry no unknown and get no
    /// row (LRBP band particles). A tie may not name another tied particle.
    pub tied: Vec<(usize, Affine)>,
    /// Rows that replace the interior-scheme row of an (untied) fluid particle.
    pub fluid_rows: Vec<(usize, Row)>,
    /// Where the wall pressure is read back, in arc-length order.
    pub probes: Vec<BoundaryProbe>,
    /// Named scalar diagnostics (node counts, smallest anchor gap, …), in a stable order.
    pub diagnostics: Vec<(String, f64)>,
}

/// What a treatment receives.
#[derive(Clone, Copy)]
pub struct Setup<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The fluid particles.
    pub particles: &'a Particles,
    /// The interior scheme paired with the treatment, prepared for this case.
    pub interior: &'a dyn Stencil,
    /// Spacing and support radius.
    pub ctx: SchemeContext,
}

/// A wall boundary treatment.
///
/// Two required methods: [`BoundaryTreatment::capabilities`], what the treatment supports and
/// its natural layout (no default: a treatment states where its method places the fluid), and
/// [`BoundaryTreatment::discretise`].
pub trait BoundaryTreatment: Send + Sync {
    /// What the treatment supports, and its natural layout with the source for it.
    fn capabilities(&self) -> Capabilities;

    /// Builds the treatment's contribution for one case.
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error>;
}

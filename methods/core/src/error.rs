//! Typed errors of the core and of the plugins built on it.

use crate::Vec2;

/// Everything that can go wrong while setting up, assembling or solving a case.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The domain description is invalid.
    #[error("invalid geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// An interior stencil could not be built.
    #[error(transparent)]
    Stencil(#[from] StencilError),
    /// A parameter is out of its valid range.
    #[error("invalid parameter `{name}`: {message}")]
    Parameter {
        /// Name of the parameter, as written in a manifest.
        name: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// The lattice spacing would lay more lattice sites than [`crate::MAX_LATTICE_SITES`].
    #[error(
        "dr = {dr:e} is too fine for the domain: its lattice would have {} sites (about {} fluid \
         particles); the limit is {limit} sites",
        count(*sites),
        count(*particles)
    )]
    TooManyParticles {
        /// The spacing asked for.
        dr: f64,
        /// Lattice sites over the domain's bounding box (may be infinite).
        sites: f64,
        /// The fluid particles that would result, estimated from the domain's share of its
        /// bounding box.
        particles: f64,
        /// The most sites allowed.
        limit: usize,
    },
    /// The exact solution could not be built or evaluated.
    #[error("exact solution: {0}")]
    Solution(#[from] SolutionError),
    /// The errors of a solved case cannot be measured.
    #[error("cannot measure the errors: {0}")]
    Evaluation(#[from] EvaluationError),
    /// The boundary treatment cannot handle this problem (for example a concave corner or a
    /// Dirichlet piece it does not support).
    #[error("unsupported by `{treatment}`: {message}")]
    Unsupported {
        /// The treatment's registered name.
        treatment: String,
        /// Why the case is not supported.
        message: String,
    },
    /// A discretisation returned by a treatment is inconsistent (a bad node reference, a tie
    /// to a tied node, a non-finite coefficient).
    #[error("inconsistent discretisation: {0}")]
    Discretisation(String),
    /// The linear system is singular or too ill-conditioned to trust.
    #[error("linear solve failed: {0}")]
    Solve(#[from] bcbench_linalg::SolveError),
}

/// A count for a message: three significant digits, or a bound when it overflows.
fn count(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.3e}")
    } else {
        format!("more than {:.1e}", f64::MAX)
    }
}

/// An exact solution that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolutionError {
    /// The expression text exceeds [`crate::MAX_EXPRESSION_LEN`].
    #[error("the expression is {length} characters long; at most {max} are allowed")]
    TooLong {
        /// Its length in characters.
        length: usize,
        /// The cap.
        max: usize,
    },
    /// The expression nests parentheses deeper than [`crate::MAX_EXPRESSION_DEPTH`].
    #[error("`{text}` nests parentheses {depth} deep; at most {max} levels are allowed")]
    TooDeep {
        /// The expression.
        text: String,
        /// Its deepest nesting.
        depth: usize,
        /// The cap.
        max: usize,
    },
    /// A symbolic derivative exceeds [`crate::MAX_DERIVATIVE_LEN`] characters.
    #[error(
        "{derivative} of `{text}` is over {max} characters long (the cap on each derivative); \
         simplify the expression"
    )]
    DerivativeTooLarge {
        /// The expression.
        text: String,
        /// Which derivative: `∂p/∂x`, `∂²p/∂x²`, ….
        derivative: &'static str,
        /// The cap.
        max: usize,
    },
    /// The text is not a well-formed formula.
    #[error("cannot parse `{text}`: {message}")]
    Syntax {
        /// The expression.
        text: String,
        /// What is wrong, and where.
        message: String,
    },
    /// A function that the parser does not know.
    #[error("`{text}` calls the unknown function `{name}`; valid functions: {valid}")]
    UnknownFunction {
        /// The expression.
        text: String,
        /// The function name as written.
        name: String,
        /// The functions an expression may call.
        valid: String,
    },
    /// A function the parser knows but cannot differentiate symbolically.
    #[error(
        "`{text}` calls `{name}`, which cannot be differentiated symbolically; valid functions: \
         {valid}"
    )]
    NotDifferentiable {
        /// The expression.
        text: String,
        /// The function name.
        name: String,
        /// The functions an expression may call.
        valid: String,
    },
    /// A name that is neither `x`, `y` nor a constant.
    #[error(
        "`{text}` uses the variable `{name}`; only `x` and `y` are allowed (and the constants \
         PI, E, TAU)"
    )]
    UnknownVariable {
        /// The expression.
        text: String,
        /// The name.
        name: String,
    },
    /// The solution, its gradient or its Laplacian is not finite at a point where the case
    /// needs it (a singularity in the closed domain, an overflow).
    #[error("{quantity} = {value} at ({x}, {y}), {place}", x = at.x, y = at.y)]
    NotFinite {
        /// `p`, `∂p/∂x`, `∂p/∂y` or `∇²p`.
        quantity: &'static str,
        /// The value found.
        value: f64,
        /// The point.
        at: Vec2,
        /// What the point is (a fluid particle, a boundary sample of piece k).
        place: String,
    },
    /// The parser could not run.
    #[error("{0}")]
    Internal(String),
}

/// Errors of a solved case that cannot be measured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvaluationError {
    /// The exact pressure is zero at every point of an evaluation set, so the relative norms
    /// (paper Eq. 29–30) divide by zero.
    #[error(
        "the exact pressure is zero at every one of the {points} {set}, so the relative errors \
         are undefined; add a constant to the solution"
    )]
    ZeroExactNorm {
        /// `fluid particles` or `boundary probes`.
        set: &'static str,
        /// How many points the set has.
        points: usize,
    },
    /// An error norm or the shift came out infinite or NaN.
    #[error("{quantity} is {value}, not a finite number")]
    NonFinite {
        /// `the L2 error over the fluid particles`, `the shift`, ….
        quantity: &'static str,
        /// The value.
        value: f64,
    },
}

/// A domain that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// Fewer pieces or vertices than a closed region needs.
    #[error("a closed boundary needs at least {needed} pieces, got {got}")]
    TooFewPieces {
        /// Minimum count.
        needed: usize,
        /// Count given.
        got: usize,
    },
    /// Two consecutive pieces do not meet.
    #[error("piece {piece} ends at ({x:.6}, {y:.6}) but piece {next} starts elsewhere", x = at.x, y = at.y)]
    NotClosed {
        /// Index of the piece whose end is off.
        piece: usize,
        /// Index of the following piece.
        next: usize,
        /// End point of `piece`.
        at: Vec2,
    },
    /// A piece of (near) zero length, or a circle of non-positive radius.
    #[error("piece {piece} is degenerate: {message}")]
    Degenerate {
        /// Index of the piece.
        piece: usize,
        /// What is degenerate.
        message: String,
    },
    /// Two non-adjacent pieces cross or touch.
    #[error("the boundary intersects itself: pieces {a} and {b} meet")]
    SelfIntersecting {
        /// First piece.
        a: usize,
        /// Second piece.
        b: usize,
    },
    /// Two pieces come closer than the contact tolerance without touching: a sliver.
    #[error(
        "the shape is too thin: pieces {a} and {b} come within {gap:.3e} of each other without \
         touching, closer than the contact tolerance {tolerance:.3e} (1e-9 of the perimeter); \
         widen the shape there"
    )]
    TooThin {
        /// First piece.
        a: usize,
        /// Second piece.
        b: usize,
        /// Their distance.
        gap: f64,
        /// The contact tolerance.
        tolerance: f64,
    },
    /// A shape parameter is out of range.
    #[error("invalid shape parameter: {0}")]
    Shape(String),
}

/// An interior stencil that cannot be built at a particle.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StencilError {
    /// Too few neighbours for the scheme.
    #[error("{scheme}: point at ({x:.6}, {y:.6}) has {got} neighbours within r_e, needs at least {needed}", x = at.x, y = at.y)]
    TooFewNeighbours {
        /// Scheme name.
        scheme: String,
        /// Position of the centre.
        at: Vec2,
        /// Neighbours found.
        got: usize,
        /// Neighbours needed.
        needed: usize,
    },
    /// Enough neighbours lie within the support, but too few of them have a positive weight:
    /// the weight function underflows to zero there (for example under a large weight
    /// exponent), so those neighbours do not count.
    #[error(
        "{scheme}: point at ({x:.6}, {y:.6}) has {within} neighbours within r_e but only \
         {positive} with a positive weight, needs at least {needed}: the weight function \
         underflows to zero there (lower the scheme's weight exponent)",
        x = at.x, y = at.y
    )]
    WeightsVanish {
        /// Scheme name.
        scheme: String,
        /// Position of the centre.
        at: Vec2,
        /// Neighbours strictly within the support radius `r_e`.
        within: usize,
        /// Neighbours with a positive weight.
        positive: usize,
        /// Neighbours of positive weight needed.
        needed: usize,
    },
    /// The neighbourhood is degenerate (for example collinear) and the stencil's moment
    /// matrix is singular.
    #[error("{scheme}: neighbourhood of point at ({x:.6}, {y:.6}) is degenerate: {message}", x = at.x, y = at.y)]
    Degenerate {
        /// Scheme name.
        scheme: String,
        /// Position of the centre.
        at: Vec2,
        /// Detail, such as the reciprocal condition number.
        message: String,
    },
}

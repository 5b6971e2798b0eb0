//! Planar domains bounded by one closed chain of straight segments and circular arcs.
//!
//! A [`Domain`] is traversed counter-clockwise: the interior lies on the left of every piece,
//! and the outward unit normal of a piece with unit tangent `τ` is `(τ.y, −τ.x)`. Each piece is
//! parametrised by `t ∈ [0, 1]`, proportional to arc length; the arc-length coordinate `s` of
//! the whole boundary starts at 0 at the start of piece 0.
//!
//! Entry points: [`Domain::new`], the constructors in [`shapes`] and the seeded generator
//! [`RandomShape`].
//!
//! # note
//! Queries are exact for segments and arcs (no polyline approximation). The cost of every
//! point query is O(number of pieces). Tolerances are relative: to the perimeter when a chain
//! is validated, to the bounding-box diagonal ([`Domain::scale`]) in point queries.

mod crossing;
mod domain;
mod piece;
pub mod random;
pub mod shapes;
mod sharpness;
mod validate;

pub use domain::{BoundaryPoint, Domain, Nearest, Vertex};
pub use piece::{Arc, Piece, Segment};
pub use random::RandomShape;

#[cfg(test)]
mod properties;

/// Piece constructors for the unit tests.
#[cfg(test)]
mod fixtures {
    use super::{Arc, Piece, Segment};
    use crate::Vec2;

    /// The segment from `(ax, ay)` to `(bx, by)`.
    pub(crate) fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> Piece {
        Piece::Segment(Segment {
            a: Vec2::new(ax, ay),
            b: Vec2::new(bx, by),
        })
    }

    /// The arc of centre `(cx, cy)` and radius `radius` from angle `start` over `sweep`.
    pub(crate) fn arc(cx: f64, cy: f64, radius: f64, start: f64, sweep: f64) -> Piece {
        Piece::Arc(Arc {
            centre: Vec2::new(cx, cy),
            radius,
            start,
            sweep,
        })
    }
}

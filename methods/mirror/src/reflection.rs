//! Mirror geometry: the reflection of a point across a boundary piece, and through a vertex.
//!
//! A point `x` of Ω *faces* piece `k` when its closest point on the piece, the foot `x_f`,
//! is an orthogonal projection (`x_f − x` is along the outward normal `n` of the piece at
//! `x_f`) and the straight path from `x` to `x_f` crosses no other piece. The reflection
//! across the piece is then
//!
//! ```text
//! x' = x + 2 s n,    s = (x_f − x) · n > 0,
//! ```
//!
//! the mirror image across the piece's line (a segment) or across the tangent line at the
//! foot (an arc); the foot is the midpoint of `x` and `x'`. The point image through a vertex
//! `x_v` is `x' = 2 x_v − x`.
//!
//! Entry points: [`reflect`] and [`point_image`].
//!
//! # note
//! The core's piece queries are exact for segments and arcs, so the reflections are exact
//! to round-off. A query costs O(number of pieces) for the visibility test.

use bcbench_core::{Domain, Vec2};

/// Relative tolerance of the orthogonality and visibility tests. The quantities compared are
/// computed to a few ulps of the domain's size, so any value far above 1e-15 and far below
/// the relative size of a lattice spacing works.
const RELATIVE_TOL: f64 = 1e-9;

/// The reflection of a point across one boundary piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reflection {
    /// The foot `x_f` on the piece: the midpoint of the point and its image.
    pub foot: Vec2,
    /// Outward unit normal of the piece at the foot.
    pub normal: Vec2,
    /// Distance `s` from the point to the foot.
    pub depth: f64,
    /// The image `x + 2 s n`.
    pub image: Vec2,
}

/// The reflection of `x` across piece `k` of `domain`, if `x` faces the piece (see the module
/// documentation); `None` otherwise.
pub(crate) fn reflect(domain: &Domain, k: usize, x: Vec2) -> Option<Reflection> {
    let (t, foot, _) = domain.pieces()[k].closest(x);
    let normal = domain.normal(k, t);
    let depth = (foot - x).dot(&normal);
    if !depth.is_finite() || depth <= 0.0 {
        return None;
    }
    // A foot clamped to an end of the piece is not an orthogonal projection.
    if (foot - x - depth * normal).norm() > RELATIVE_TOL * depth {
        return None;
    }
    let blocked = domain.pieces().iter().enumerate().any(|(j, piece)| {
        j != k
            && piece
                .intersect_ray(x, normal)
                .first()
                .is_some_and(|&d| d < depth * (1.0 - RELATIVE_TOL))
    });
    if blocked {
        return None;
    }
    Some(Reflection {
        foot,
        normal,
        depth,
        image: x + 2.0 * depth * normal,
    })
}

/// The point image of `x` through the vertex `vertex`: `2 x_v − x`.
pub(crate) fn point_image(vertex: Vec2, x: Vec2) -> Vec2 {
    2.0 * vertex - x
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::shapes;
    use bcbench_core::testing::polygon;
    use std::f64::consts::{FRAC_PI_2, TAU};

    fn close(a: Vec2, b: Vec2) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn reflection_across_a_segment_is_the_mirror_image() {
        let d = shapes::rectangle(0.0, 0.0, 2.0, 1.0).unwrap();
        let x = Vec2::new(0.7, 0.2);
        // Pieces: bottom, right, top, left.
        let r = reflect(&d, 0, x).unwrap();
        assert!(close(r.foot, Vec2::new(0.7, 0.0)));
        assert!(close(r.normal, Vec2::new(0.0, -1.0)));
        assert!((r.depth - 0.2).abs() < 1e-14);
        assert!(close(r.image, Vec2::new(0.7, -0.2)));
        let r = reflect(&d, 2, x).unwrap();
        assert!(close(r.image, Vec2::new(0.7, 1.8)));
        let r = reflect(&d, 3, x).unwrap();
        assert!(close(r.image, Vec2::new(-0.7, 0.2)));
    }

    #[test]
    fn a_foot_beyond_the_end_of_a_piece_is_not_faced() {
        // A box with one corner cut off by a short edge.
        let d = polygon(&[(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (3.5, 1.5), (0.0, 1.5)]);
        // Piece 2 runs (4,1) → (3.5,1.5); from (1, 0.5) its line foot lies far beyond it.
        assert!(reflect(&d, 2, Vec2::new(1.0, 0.5)).is_none());
        // From (3.6, 1.1) the foot (3.75, 1.25) is on it.
        let r = reflect(&d, 2, Vec2::new(3.6, 1.1)).unwrap();
        assert!(close(r.foot, Vec2::new(3.75, 1.25)));
        assert!(d.signed_distance(r.image) < 0.0);
    }

    #[test]
    fn reflection_across_an_arc_is_across_the_tangent_at_the_radial_foot() {
        let d = shapes::sector(Vec2::zeros(), 2.0, 0.0, FRAC_PI_2).unwrap();
        let x = Vec2::new(1.2, 0.9); // radius 1.5
        let k = (0..d.pieces().len())
            .find(|&k| matches!(d.pieces()[k], bcbench_core::Piece::Arc(_)))
            .unwrap();
        let r = reflect(&d, k, x).unwrap();
        let u = x / x.norm();
        assert!(close(r.foot, 2.0 * u));
        assert!(close(r.normal, u));
        assert!((r.depth - 0.5).abs() < 1e-12);
        assert!(close(r.image, 2.5 * u));
    }

    #[test]
    fn a_piece_hidden_behind_another_is_not_faced() {
        // A box split by a thin fin rising from the bottom: x = 1 ± 0.05, up to y = 1.
        let d = polygon(&[
            (0.0, 0.0),
            (0.95, 0.0),
            (0.95, 1.0),
            (1.05, 1.0),
            (1.05, 0.0),
            (2.0, 0.0),
            (2.0, 2.0),
            (0.0, 2.0),
        ]);
        let x = Vec2::new(0.6, 0.5);
        // Piece 1 is the fin's left face; piece 5, the right wall, lies behind the fin.
        assert!(reflect(&d, 1, x).is_some());
        assert!(reflect(&d, 5, x).is_none());
        let r = reflect(&d, 5, Vec2::new(1.5, 0.5)).unwrap();
        assert!(close(r.image, Vec2::new(2.5, 0.5)));
        // The fin's right face has its outward normal pointing away: not faced either.
        assert!(reflect(&d, 3, x).is_none());
    }

    #[test]
    fn point_image_through_a_vertex() {
        assert!(close(
            point_image(Vec2::new(TAU, 0.0), Vec2::new(6.0, 0.1)),
            Vec2::new(2.0 * TAU - 6.0, -0.1)
        ));
    }
}

//! How sharp a domain is: its smallest corner angle and its thinnest gap.
//!
//! A *gap* is the distance between two pieces that do not share a vertex: the height of a
//! channel, the width of a slot, the neck of a dumbbell. Two pieces that meet at a vertex
//! come arbitrarily close near it, but that is the corner's own tip, measured by its angle,
//! not a gap. A triangle, a sector and a disc have no gap; a rectangle's gap is its shorter
//! side.

use std::f64::consts::PI;

use super::Domain;
use super::validate::{candidate_pairs, piece_distance};

/// A vertex whose interior angle differs from π by more than this (radians) is a corner.
const CORNER_SLACK: f64 = 1e-9;

impl Domain {
    /// The smallest interior angle over the corners (radians, in `(0, 2π)`), or `None` when
    /// the boundary has no corner (a disc, or pieces that all meet smoothly). Below π the
    /// sharpest corner is convex; above π every corner is concave.
    pub fn smallest_corner_angle(&self) -> Option<f64> {
        self.vertices()
            .iter()
            .map(|v| v.interior_angle)
            .filter(|a| (a - PI).abs() > CORNER_SLACK)
            .reduce(f64::min)
    }

    /// The thinnest gap ([the module doc](self)): the smallest distance between two pieces
    /// that do not share a vertex, or `None` when every pair of pieces shares one (a
    /// triangle, a sector, a disc).
    ///
    /// Compares every such pair: O(n²) for n pieces. [`Domain::gap_within`] is the fast
    /// query for "is there a gap thinner than this".
    pub fn smallest_gap(&self) -> Option<f64> {
        self.gap_within(f64::INFINITY)
    }

    /// The thinnest gap if it is at most `reach` (same units as the coordinates), else
    /// `None`. Only pairs of pieces whose bounding boxes come within `reach` are compared (a
    /// sweep, O(n log n) for a boundary whose pieces are far apart relative to `reach`).
    /// A NaN or negative `reach` finds nothing.
    pub fn gap_within(&self, reach: f64) -> Option<f64> {
        if reach.is_nan() || reach < 0.0 {
            return None;
        }
        let pieces = self.pieces();
        let n = pieces.len();
        // Boxes grown by half the reach each come within `reach` of each other; an infinite
        // reach would make every box infinite, which the sweep handles, but a finite stand-in
        // keeps the arithmetic finite.
        let grow = if reach.is_finite() {
            0.5 * reach
        } else {
            self.scale()
        };
        candidate_pairs(pieces, grow)
            .into_iter()
            .filter(|&(i, j)| j != i + 1 && (j + 1) % n != i)
            .map(|(i, j)| piece_distance(&pieces[i], &pieces[j]))
            .filter(|&d| d <= reach)
            .reduce(f64::min)
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

    use super::*;
    use crate::Vec2;
    use crate::geometry::fixtures::{arc, seg};
    use crate::geometry::shapes;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn a_rectangle_has_its_height_as_gap_and_right_angles() {
        let d = shapes::rectangle(0.0, 0.0, 5.0, 0.3).unwrap();
        assert!((d.smallest_gap().unwrap() - 0.3).abs() < 1e-15);
        assert!((d.smallest_corner_angle().unwrap() - FRAC_PI_2).abs() < 1e-15);
        assert_eq!(d.gap_within(0.2), None);
        assert!((d.gap_within(0.3).unwrap() - 0.3).abs() < 1e-15);
        assert_eq!(d.gap_within(f64::NAN), None);
        assert_eq!(d.gap_within(-1.0), None);
    }

    #[test]
    fn triangles_sectors_and_discs_have_no_gap() {
        let t = shapes::triangle(v(0.0, 0.0), v(1.0, 0.0), v(1.0, 0.05)).unwrap();
        assert_eq!(t.smallest_gap(), None);
        let tip = 0.05f64.atan();
        assert!((t.smallest_corner_angle().unwrap() - tip).abs() < 1e-14);
        let s = shapes::sector(Vec2::zeros(), 1.0, 0.0, 1.5 * PI).unwrap();
        assert_eq!(s.smallest_gap(), None);
        // The radii meet the arc at right angles; the centre is the concave corner.
        assert!((s.smallest_corner_angle().unwrap() - FRAC_PI_2).abs() < 1e-14);
        let disc = shapes::disc(Vec2::zeros(), 1.0).unwrap();
        assert_eq!(disc.smallest_gap(), None);
        assert_eq!(disc.smallest_corner_angle(), None);
    }

    #[test]
    fn an_l_shape_has_the_arm_width_as_gap() {
        // [0, 2]² minus [1, 2]²: both arms are 1 wide, the notch is concave.
        let d = crate::testing::l_shape(1.0);
        assert!((d.smallest_gap().unwrap() - 1.0).abs() < 1e-15);
        assert!((d.smallest_corner_angle().unwrap() - FRAC_PI_2).abs() < 1e-15);
        let u = shapes::polygon(&[
            v(0.0, 0.0),
            v(3.0, 0.0),
            v(3.0, 2.0),
            v(2.0, 2.0),
            v(2.0, 0.25),
            v(1.0, 0.25),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ])
        .unwrap();
        // The slot's floor hovers 0.25 above the bottom wall.
        assert!((u.smallest_gap().unwrap() - 0.25).abs() < 1e-15);
    }

    #[test]
    fn gaps_between_arcs_and_segments_use_the_common_normal() {
        // A stadium of width 4 and height 2 whose top is replaced by an arc sagging towards
        // the floor: the gap is at the arc's lowest point, between its end vertices.
        let sag = 0.5;
        let half = 1.0;
        // Circle through (±1, 1) with its lowest point at (0, 1 − sag).
        let radius = (half * half + sag * sag) / (2.0 * sag);
        let centre = v(0.0, 1.0 - sag + radius);
        let alpha = (half / radius).asin();
        let d = crate::Domain::new(vec![
            seg(-1.0, 0.0, 1.0, 0.0),
            seg(1.0, 0.0, 1.0, 1.0),
            arc(centre.x, centre.y, radius, -FRAC_PI_2 + alpha, -2.0 * alpha),
            seg(-1.0, 1.0, -1.0, 0.0),
        ])
        .unwrap();
        assert!((d.smallest_gap().unwrap() - (1.0 - sag)).abs() < 1e-14);
        // Two arcs of one annulus-like slot: concentric circles of radii 1 and 1.2.
        let ring = crate::Domain::new(vec![
            arc(0.0, 0.0, 1.2, 0.0, FRAC_PI_4),
            seg(
                1.2 * FRAC_PI_4.cos(),
                1.2 * FRAC_PI_4.sin(),
                FRAC_PI_4.cos(),
                FRAC_PI_4.sin(),
            ),
            arc(0.0, 0.0, 1.0, FRAC_PI_4, -FRAC_PI_4),
            seg(1.0, 0.0, 1.2, 0.0),
        ])
        .unwrap();
        assert!((ring.smallest_gap().unwrap() - 0.2).abs() < 1e-14);
    }
}

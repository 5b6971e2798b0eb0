//! Crossings of a piece with a circle and with a ray.
//!
//! Both reduce to a quadratic in the piece's parameter (segment against circle, ray against
//! circle) or to the intersection of two circles (arc against circle), whose roots are then
//! kept if they lie on the piece.

use std::f64::consts::PI;

use super::piece::{Arc, Piece, cross};
use crate::Vec2;

/// Relative size below which a discriminant counts as zero, so that a tangential contact
/// computed with round-off is still reported once.
const TANGENT_REL: f64 = 1e-14;

/// Angular slack (radians) when deciding whether an angle lies on an arc, so that crossings
/// at an arc's end points are not lost to round-off.
const ANGLE_SLACK: f64 = 1e-12;

/// Parametric slack when deciding whether a root lies on a segment.
const PARAM_SLACK: f64 = 1e-12;

/// Roots of `a s² + 2 h s + c = 0` (`a > 0`), ascending; a double root (within round-off) is
/// returned once.
fn quadratic_roots(a: f64, h: f64, c: f64) -> Vec<f64> {
    let disc = h * h - a * c;
    let size = h * h + (a * c).abs();
    if disc < -TANGENT_REL * size || !disc.is_finite() {
        return Vec::new();
    }
    if disc <= TANGENT_REL * size {
        return vec![-h / a];
    }
    // The root of larger magnitude first, then the other from the product of roots: no
    // cancellation.
    let q = -(h + h.signum() * disc.sqrt());
    let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    if r1 <= r2 { vec![r1, r2] } else { vec![r2, r1] }
}

/// Sorts ascending and drops repeats (values equal after clamping).
fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The parameters of a set of circle angles that lie on the arc, sorted, unique.
fn params_of_angles(arc: &Arc, angles: &[f64]) -> Vec<f64> {
    sorted_unique(
        angles
            .iter()
            .filter_map(|&th| arc.param_of_angle(th, ANGLE_SLACK))
            .collect(),
    )
}

impl Piece {
    /// Parameters `t ∈ [0, 1]` where the piece crosses the circle of centre `c` and radius `r`,
    /// sorted ascending. Tangential contacts are reported once.
    ///
    /// An arc on the very circle `(c, r)` shares no isolated crossing with it and gets none.
    pub fn intersect_circle(&self, c: Vec2, r: f64) -> Vec<f64> {
        if !(r >= 0.0 && r.is_finite()) {
            return Vec::new();
        }
        match self {
            Piece::Segment(s) => {
                let d = s.b - s.a;
                let f = s.a - c;
                let roots = quadratic_roots(d.norm_squared(), d.dot(&f), f.norm_squared() - r * r);
                sorted_unique(
                    roots
                        .into_iter()
                        .filter(|t| (-PARAM_SLACK..=1.0 + PARAM_SLACK).contains(t))
                        .map(|t| t.clamp(0.0, 1.0))
                        .collect(),
                )
            }
            Piece::Arc(a) => {
                let big_r = a.radius;
                let dv = c - a.centre;
                let d = dv.norm();
                if d == 0.0 {
                    return Vec::new();
                }
                // Distance from the arc's centre, along dv, to the common chord.
                let along = (d * d + big_r * big_r - r * r) / (2.0 * d);
                let gap = big_r - along.abs();
                let slack = TANGENT_REL * (big_r + r + d);
                let base = dv.y.atan2(dv.x);
                if gap < -slack {
                    Vec::new()
                } else if gap <= slack {
                    let th = if along >= 0.0 { base } else { base + PI };
                    params_of_angles(a, &[th])
                } else {
                    let h = ((big_r - along) * (big_r + along)).max(0.0).sqrt();
                    let half = h.atan2(along);
                    params_of_angles(a, &[base - half, base + half])
                }
            }
        }
    }

    /// Distances `d >= 0` along the ray `origin + d·dir` (`dir` a unit vector) where it crosses
    /// the piece, sorted ascending.
    ///
    /// A ray running along a segment meets it over an interval; the two ends of that interval
    /// are reported (once if they coincide).
    pub fn intersect_ray(&self, origin: Vec2, dir: Vec2) -> Vec<f64> {
        let uu = dir.norm_squared();
        if !(uu > 0.0 && uu.is_finite()) {
            return Vec::new();
        }
        match self {
            Piece::Segment(s) => {
                let e = s.b - s.a;
                let w = s.a - origin;
                let den = cross(dir, e);
                let scale = dir.norm() * e.norm();
                if den.abs() > 1e-14 * scale {
                    let d = cross(w, e) / den;
                    let t = cross(w, dir) / den;
                    let on = (-PARAM_SLACK..=1.0 + PARAM_SLACK).contains(&t);
                    let ahead = d >= -PARAM_SLACK * (w.norm() + e.norm());
                    if on && ahead {
                        vec![d.max(0.0)]
                    } else {
                        Vec::new()
                    }
                } else if cross(w, dir).abs() <= 1e-14 * dir.norm() * (w.norm() + e.norm()) {
                    let da = w.dot(&dir) / uu;
                    let db = (s.b - origin).dot(&dir) / uu;
                    let (lo, hi) = (da.min(db), da.max(db));
                    if hi < 0.0 {
                        Vec::new()
                    } else {
                        sorted_unique(vec![lo.max(0.0), hi])
                    }
                } else {
                    Vec::new()
                }
            }
            Piece::Arc(a) => {
                let f = origin - a.centre;
                let roots =
                    quadratic_roots(uu, dir.dot(&f), f.norm_squared() - a.radius * a.radius);
                let slack = PARAM_SLACK * (f.norm() + a.radius) / uu.sqrt();
                sorted_unique(
                    roots
                        .into_iter()
                        .filter(|&d| d >= -slack)
                        .map(|d| d.max(0.0))
                        .filter(|&d| {
                            let p = f + dir * d;
                            a.param_of_angle(p.y.atan2(p.x), ANGLE_SLACK).is_some()
                        })
                        .collect(),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::fixtures::{arc, seg};
    use std::f64::consts::{FRAC_PI_2, TAU};

    const EPS: f64 = 1e-13;

    /// Asserts that the crossing parameters `got` are `want` to within [`EPS`].
    #[track_caller]
    fn assert_close(got: Vec<f64>, want: &[f64]) {
        let close =
            got.len() == want.len() && got.iter().zip(want).all(|(x, y)| (x - y).abs() < EPS);
        assert!(close, "{got:?} != {want:?}");
    }

    #[test]
    fn segment_circle_crossings() {
        let s = seg(-2.0, 0.0, 2.0, 0.0);
        assert_close(s.intersect_circle(Vec2::zeros(), 1.0), &[0.25, 0.75]);
        // One crossing inside the segment, the other beyond its end.
        assert_close(s.intersect_circle(Vec2::new(2.0, 0.0), 1.0), &[0.75]);
        // Tangent: once.
        assert_close(s.intersect_circle(Vec2::new(1.0, 1.0), 1.0), &[0.75]);
        assert!(s.intersect_circle(Vec2::new(0.0, 1.5), 1.0).is_empty());
        // A 3-4-5 chord: circle of radius 5 at (0, 3) crosses y = 0 at x = ±4.
        let long = seg(-8.0, 0.0, 8.0, 0.0);
        assert_close(
            long.intersect_circle(Vec2::new(0.0, 3.0), 5.0),
            &[0.25, 0.75],
        );
    }

    #[test]
    fn arc_circle_crossings() {
        // Unit circle against the circle of radius 1 at (1, 0): crossings at angles ±π/3.
        let upper = arc(0.0, 0.0, 1.0, 0.0, PI);
        assert_close(
            upper.intersect_circle(Vec2::new(1.0, 0.0), 1.0),
            &[1.0 / 3.0],
        );
        let full = arc(0.0, 0.0, 1.0, -PI, TAU);
        assert_close(
            full.intersect_circle(Vec2::new(1.0, 0.0), 1.0),
            &[1.0 / 3.0, 2.0 / 3.0],
        );
        // Clockwise arc from π to 0 through the top: the crossing at π/3 has t = 2/3.
        let cw = arc(0.0, 0.0, 1.0, PI, -PI);
        assert_close(cw.intersect_circle(Vec2::new(1.0, 0.0), 1.0), &[2.0 / 3.0]);
        // External tangency at (1, 0), reported once, at the arc's start.
        let right = arc(0.0, 0.0, 1.0, -FRAC_PI_2, PI);
        assert_close(right.intersect_circle(Vec2::new(3.0, 0.0), 2.0), &[0.5]);
        // Internal tangency: circle of radius 0.5 at (0.5, 0) touches at (1, 0).
        assert_close(right.intersect_circle(Vec2::new(0.5, 0.0), 0.5), &[0.5]);
        // Disjoint, nested, concentric.
        assert!(right.intersect_circle(Vec2::new(5.0, 0.0), 1.0).is_empty());
        assert!(right.intersect_circle(Vec2::new(0.1, 0.0), 0.2).is_empty());
        assert!(right.intersect_circle(Vec2::zeros(), 1.0).is_empty());
    }

    #[test]
    fn segment_ray_crossings() {
        let s = seg(1.0, -1.0, 1.0, 1.0);
        assert_close(s.intersect_ray(Vec2::zeros(), Vec2::new(1.0, 0.0)), &[1.0]);
        assert!(
            s.intersect_ray(Vec2::zeros(), Vec2::new(-1.0, 0.0))
                .is_empty()
        );
        let diag = Vec2::new(1.0, 1.0).normalize();
        assert_close(s.intersect_ray(Vec2::zeros(), diag), &[2f64.sqrt()]);
        assert!(
            s.intersect_ray(Vec2::new(0.0, 2.0), Vec2::new(1.0, 0.0))
                .is_empty()
        );
        // Along the segment: the ends of the overlap.
        let up = Vec2::new(0.0, 1.0);
        assert_close(s.intersect_ray(Vec2::new(1.0, -3.0), up), &[2.0, 4.0]);
        assert_close(s.intersect_ray(Vec2::new(1.0, 0.0), up), &[0.0, 1.0]);
        assert!(s.intersect_ray(Vec2::new(1.0, 2.0), up).is_empty());
        // Parallel, not collinear.
        assert!(s.intersect_ray(Vec2::new(0.0, -3.0), up).is_empty());
    }

    #[test]
    fn arc_ray_crossings() {
        let upper = arc(0.0, 0.0, 1.0, 0.0, PI);
        let x = Vec2::new(1.0, 0.0);
        // From below the circle, upwards through x = 0.5: enters the lower half (not on the
        // arc), leaves through the upper half at y = √3/2.
        let d = upper.intersect_ray(Vec2::new(0.5, -2.0), Vec2::new(0.0, 1.0));
        assert_close(d, &[2.0 + 0.75f64.sqrt()]);
        // Along the x axis from the left: meets the arc's two ends.
        assert_close(upper.intersect_ray(Vec2::new(-3.0, 0.0), x), &[2.0, 4.0]);
        // From the centre: one crossing at distance 1, in direction π/4.
        let diag = Vec2::new(1.0, 1.0).normalize();
        assert_close(upper.intersect_ray(Vec2::zeros(), diag), &[1.0]);
        assert!(upper.intersect_ray(Vec2::zeros(), -diag).is_empty());
        // Tangent to the top: once.
        assert_close(upper.intersect_ray(Vec2::new(-2.0, 1.0), x), &[2.0]);
        // Pointing away.
        assert!(upper.intersect_ray(Vec2::new(3.0, 0.5), x).is_empty());
    }

    #[test]
    fn tangency_under_round_off_is_one_contact() {
        // y = 0.4 touches the circle of radius 0.3 about (0.1, 0.7) at x = 0.1; the computed
        // discriminant is 9e-16, not zero.
        let s = seg(-1.0, 0.4, 1.0, 0.4);
        assert_close(s.intersect_circle(Vec2::new(0.1, 0.7), 0.3), &[0.55]);
        // Externally tangent circles whose computed gap is +6e-17 and −2e-16.
        for (th, big, small) in [(0.7f64, 0.3, 0.2), (0.3, 1.3, 0.45)] {
            let c = Vec2::new(0.1, 0.2);
            let a = arc(c.x, c.y, big, -PI, TAU);
            let other = c + Vec2::new(th.cos(), th.sin()) * (big + small);
            assert_close(a.intersect_circle(other, small), &[(th + PI) / TAU]);
        }
    }
}

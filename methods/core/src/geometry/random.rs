//! Random simple domains drawn from a seed, with a prescribed smallest corner angle and a
//! lower bound on the thinnest gap: the shapes that check a treatment on geometry nobody
//! chose.
//!
//! [`RandomShape::generate`] draws a star-shaped polygon about the centre of the paper's
//! square `[0, 2π]²` ([`SplitMix64`] seeded with [`RandomShape::seed`]: the same shape on
//! every machine), turns some of its edges into circular arcs bulging in or out, and then
//! sharpens its sharpest vertex until its interior angle is exactly
//! [`RandomShape::min_angle`]: the two neighbours of that vertex move along their rays
//! from the centre, found by bisection. A draw whose other corners come out sharper,
//! whose thinnest gap ([`Domain::smallest_gap`]) is below [`RandomShape::min_gap`], that
//! leaves the square or that is not simple is thrown away, and the next is drawn from the
//! same stream, up to [`MAX_ATTEMPTS`] times.
//!
//! A convex shape ([`RandomShape::convex`]) is built from its sharpest corner instead: a tip
//! of exactly [`RandomShape::min_angle`] whose two rays end at random lengths, closed by a
//! cap of the other vertices on a circular arc that bulges away from the tip (its vertices
//! at random angles along the arc, pulled in by up to 4%); arcs replace only cap edges and
//! bulge out, so the tip keeps its angle. The shape is rotated, scaled to a random size and
//! centred in the square; a draw with a corner of 180° or more, or that breaks another
//! constraint, is thrown away as above.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use super::validate::turn_angle;
use super::{Arc, Domain, Piece, Segment};
use crate::{GeometryError, SplitMix64, Vec2};

/// The most vertices a random shape may have.
pub const MAX_VERTICES: usize = 64;
/// The most draws [`RandomShape::generate`] makes before it gives up.
pub const MAX_ATTEMPTS: usize = 2000;
/// Side of the square `[0, SIDE]²` the shapes lie in: the paper's `2π`.
pub const SIDE: f64 = TAU;

/// The parameters of a random domain. Lengths are in the units of the square `[0, 2π]²`
/// the shape lies in; angles in degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomShape {
    /// The seed of the draw.
    pub seed: u64,
    /// Number of vertices (and of pieces): 3 to [`MAX_VERTICES`].
    pub vertices: usize,
    /// The smallest interior angle of a corner, in degrees, in `[1, 150]`: the sharpest
    /// vertex has exactly this angle (to 1e-9 rad), every other corner a larger one.
    pub min_angle: f64,
    /// A lower bound on the thinnest gap (the distance between two pieces that share no
    /// vertex), in `[0, π/2]` (units of the square of side 2π).
    pub min_gap: f64,
    /// How many of the edges are circular arcs, `0..=vertices` (`0..=vertices − 2` for a
    /// convex shape: the two edges of its tip stay straight). Default 0.
    #[serde(default)]
    pub arcs: usize,
    /// Whether the shape is convex: every corner below 180° and every arc bulging out, for
    /// the treatments that decline concave corners. Default false (left out of the
    /// serialised form then, so that the shapes drawn before the option keep their keys).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub convex: bool,
}

impl RandomShape {
    /// A compact description with every parameter, for tables.
    pub fn describe(&self) -> String {
        let convex = if self.convex { "convex=true, " } else { "" };
        format!(
            "random(seed={}, vertices={}, min_angle={}, min_gap={}, {convex}arcs={})",
            self.seed, self.vertices, self.min_angle, self.min_gap, self.arcs
        )
    }

    /// Checks the parameters against their ranges.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let bad = |what: String| Err(GeometryError::Shape(format!("random shape: {what}")));
        if !(3..=MAX_VERTICES).contains(&self.vertices) {
            return bad(format!(
                "vertices must lie in [3, {MAX_VERTICES}], got {}",
                self.vertices
            ));
        }
        if !(1.0..=150.0).contains(&self.min_angle) {
            return bad(format!(
                "min_angle must lie in [1, 150] (degrees), got {}",
                self.min_angle
            ));
        }
        // The angles of a polygon sum to (n − 2)·180°: the smallest is at most their mean.
        let mean = 180.0 * (self.vertices - 2) as f64 / self.vertices as f64;
        if self.min_angle >= mean {
            return bad(format!(
                "min_angle = {}° is not below the mean angle {mean:.1}° of a polygon of {} \
                 vertices: use more vertices or a smaller angle",
                self.min_angle, self.vertices
            ));
        }
        if !(0.0..=PI / 2.0).contains(&self.min_gap) {
            return bad(format!(
                "min_gap must lie in [0, π/2] (units of the square [0, 2π]²), got {}",
                self.min_gap
            ));
        }
        if self.arcs > self.vertices {
            return bad(format!(
                "arcs must lie in [0, vertices = {}], got {}",
                self.vertices, self.arcs
            ));
        }
        if self.convex && self.arcs > self.vertices - 2 {
            return bad(format!(
                "a convex shape keeps the two edges of its tip straight: arcs must lie in [0, \
                 vertices − 2 = {}], got {}",
                self.vertices - 2,
                self.arcs
            ));
        }
        Ok(())
    }

    /// The domain of this seed; a [`GeometryError::Shape`] if the parameters are out of
    /// range or no draw of [`MAX_ATTEMPTS`] met the constraints.
    pub fn generate(&self) -> Result<Domain, GeometryError> {
        self.validate()?;
        let mut rng = SplitMix64::new(self.seed);
        for _ in 0..MAX_ATTEMPTS {
            let drawn = if self.convex {
                self.attempt_convex(&mut rng)
            } else {
                self.attempt(&mut rng)
            };
            if let Some(domain) = drawn {
                return Ok(domain);
            }
        }
        Err(GeometryError::Shape(format!(
            "{}: no draw of {MAX_ATTEMPTS} met the constraints; use a larger min_angle, a \
             smaller min_gap, fewer arcs or another seed",
            self.describe()
        )))
    }

    /// One convex draw: the domain if it meets every constraint.
    fn attempt_convex(&self, rng: &mut SplitMix64) -> Option<Domain> {
        let n = self.vertices;
        let alpha = self.min_angle.to_radians();
        // The tip at the origin, its rays at -b1 and +b2 from the x axis (b1 + b2 = alpha).
        let b1 = alpha * (0.3 + 0.4 * rng.next_f64());
        let b2 = alpha - b1;
        let p1 = Vec2::new(b1.cos(), -b1.sin()) * (0.7 + 0.3 * rng.next_f64());
        let p2 = Vec2::new(b2.cos(), b2.sin()) * (0.7 + 0.3 * rng.next_f64());
        // The cap from p1 to p2: a circular arc bulging away from the tip, of sagitta k
        // times the half chord.
        let chord = p2 - p1;
        let half = 0.5 * chord.norm();
        let out = Vec2::new(chord.y, -chord.x) / chord.norm();
        let k = 0.3 + 0.7 * rng.next_f64();
        let sagitta = k * half;
        let rho = (half * half + sagitta * sagitta) / (2.0 * sagitta);
        let c = (p1 + p2) * 0.5 + out * (sagitta - rho);
        let a1 = (p1.y - c.y).atan2(p1.x - c.x);
        let span = 2.0 * (half / rho).asin() * if sagitta > rho { -1.0 } else { 1.0 };
        let span = if sagitta > rho { TAU + span } else { span };
        let mut t: Vec<f64> = (0..n - 3).map(|_| 0.05 + 0.9 * rng.next_f64()).collect();
        t.sort_by(f64::total_cmp);
        let mut local = vec![Vec2::zeros(), p1];
        for ti in t {
            let phi = a1 + span * ti;
            let pull = 1.0 - 0.04 * rng.next_f64();
            local.push(c + Vec2::new(phi.cos(), phi.sin()) * (rho * pull));
        }
        local.push(p2);
        // Rotated, scaled to a random size and centred in the square.
        let (sin, cos) = (TAU * rng.next_f64()).sin_cos();
        let turned: Vec<Vec2> = local
            .iter()
            .map(|p| Vec2::new(cos * p.x - sin * p.y, sin * p.x + cos * p.y))
            .collect();
        let (mut lo, mut hi) = (turned[0], turned[0]);
        for p in &turned {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let size = (hi - lo).max();
        let scale = SIDE * (0.7 + 0.28 * rng.next_f64()) / size;
        let mid = (lo + hi) * 0.5;
        let centre = Vec2::new(0.5 * SIDE, 0.5 * SIDE);
        let points: Vec<Vec2> = turned.iter().map(|p| centre + (p - mid) * scale).collect();
        // Arcs on cap edges only (edges 1 … n − 2), bulging out.
        let mut sweeps = vec![0.0; n];
        let mut cap: Vec<usize> = (1..n - 1).collect();
        for i in (1..cap.len()).rev() {
            cap.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        for &edge in &cap[..self.arcs] {
            sweeps[edge] = (10.0 + 50.0 * rng.next_f64()).to_radians();
        }
        let pieces = chain(&points, &sweeps);
        if (angle_at(&pieces, 0) - alpha).abs() > 1e-9 {
            return None;
        }
        self.accept(pieces, alpha)
    }

    /// The domain of `pieces` if it is simple, inside the square, no corner sharper than
    /// `alpha`, no gap below [`RandomShape::min_gap`] and, for a convex shape, no corner of
    /// 180° or more.
    fn accept(&self, pieces: Vec<Piece>, alpha: f64) -> Option<Domain> {
        let domain = Domain::new(pieces).ok()?;
        let (lo, hi) = domain.bbox();
        let inside = lo.x >= 0.0 && lo.y >= 0.0 && hi.x <= SIDE && hi.y <= SIDE;
        let convex = !self.convex
            || domain
                .vertices()
                .iter()
                .all(|v| v.interior_angle < PI - 1e-9);
        let sharpest = domain.smallest_corner_angle()?;
        let gap_ok = domain
            .gap_within(self.min_gap)
            .is_none_or(|g| g >= self.min_gap);
        (inside && convex && sharpest >= alpha - 1e-9 && gap_ok).then_some(domain)
    }

    /// One draw: the domain if it meets every constraint.
    fn attempt(&self, rng: &mut SplitMix64) -> Option<Domain> {
        let n = self.vertices;
        let centre = Vec2::new(0.5 * SIDE, 0.5 * SIDE);
        let reach = 0.47 * SIDE;
        let phase = TAU * rng.next_f64();
        // Jittered angles: consecutive ones at most 1.4 · 2π/n < π apart (n ≥ 3), so the
        // polygon is star-shaped about the centre.
        let theta: Vec<f64> = (0..n)
            .map(|i| phase + TAU / n as f64 * (i as f64 + 0.8 * (rng.next_f64() - 0.5)))
            .collect();
        let mut radius: Vec<f64> = (0..n)
            .map(|_| reach * (0.35 + 0.65 * rng.next_f64()))
            .collect();
        let mut sweeps = vec![0.0; n];
        let mut order: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            order.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        for &edge in &order[..self.arcs] {
            let magnitude = (20.0 + 70.0 * rng.next_f64()).to_radians();
            sweeps[edge] = if rng.next_u64() & 1 == 0 {
                magnitude
            } else {
                -magnitude
            };
        }
        let points = |radius: &[f64]| -> Vec<Vec2> {
            (0..n)
                .map(|i| centre + Vec2::new(theta[i].cos(), theta[i].sin()) * radius[i])
                .collect()
        };
        let alpha = self.min_angle.to_radians();
        let first = chain(&points(&radius), &sweeps);
        let tip = (0..n).min_by(|&a, &b| angle_at(&first, a).total_cmp(&angle_at(&first, b)))?;
        let (before, after) = ((tip + n - 1) % n, (tip + 1) % n);
        // Scale the two neighbours' radii by s: the tip's angle is continuous in s, small
        // as they near the centre; bisect for the angle alpha.
        let most = 0.999 * reach / radius[before].max(radius[after]);
        let angle_for = |s: f64, radius: &mut Vec<f64>, base: (f64, f64)| {
            radius[before] = base.0 * s;
            radius[after] = base.1 * s;
            angle_at(&chain(&points(radius), &sweeps), tip)
        };
        let base = (radius[before], radius[after]);
        let (mut lo, mut hi) = (0.02, most);
        let f_lo = angle_for(lo, &mut radius, base) - alpha;
        let f_hi = angle_for(hi, &mut radius, base) - alpha;
        if !(f_lo.is_finite() && f_hi.is_finite()) || f_lo.signum() == f_hi.signum() {
            return None;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            let f = angle_for(mid, &mut radius, base) - alpha;
            if f.signum() == f_lo.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        angle_for(0.5 * (lo + hi), &mut radius, base);
        let pieces = chain(&points(&radius), &sweeps);
        if (angle_at(&pieces, tip) - alpha).abs() > 1e-9 {
            return None;
        }
        self.accept(pieces, alpha)
    }
}

/// The chain through `points` whose edge `i` (from point `i` to point `i + 1`) is a
/// segment if `sweeps[i]` is 0, else the circular arc of that signed sweep (positive:
/// counter-clockwise, bulging out of a counter-clockwise polygon).
fn chain(points: &[Vec2], sweeps: &[f64]) -> Vec<Piece> {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            let phi = sweeps[i];
            if phi == 0.0 {
                return Piece::Segment(Segment { a, b });
            }
            let chord = b - a;
            let length = chord.norm();
            let radius = length / (2.0 * (0.5 * phi.abs()).sin());
            let left = Vec2::new(-chord.y, chord.x) / length;
            let centre = (a + b) * 0.5 + left * (radius * (0.5 * phi).cos() * phi.signum());
            let start = (a.y - centre.y).atan2(a.x - centre.x);
            Piece::Arc(Arc {
                centre,
                radius,
                start,
                sweep: phi,
            })
        })
        .collect()
}

/// The interior angle of a counter-clockwise chain at vertex `i` (where piece `i` starts).
fn angle_at(pieces: &[Piece], i: usize) -> f64 {
    let n = pieces.len();
    PI - turn_angle(pieces[(i + n - 1) % n].tangent(1.0), pieces[i].tangent(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn shape(seed: u64, vertices: usize, min_angle: f64, min_gap: f64, arcs: usize) -> RandomShape {
        RandomShape {
            seed,
            vertices,
            min_angle,
            min_gap,
            arcs,
            convex: false,
        }
    }

    /// Every constraint the generator promises, checked on the built domain. A draw the
    /// generator refuses (no draw of its budget met tight constraints, such as a 5° corner
    /// with a gap of 0.3 on five vertices) is a valid answer, not a failure: the refusal says
    /// which constraint to relax, and is rejected as a case.
    fn check(spec: &RandomShape) -> Result<(), TestCaseError> {
        // Parameters in range, so an error of `generate` can only be the exhausted budget.
        spec.validate()
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let d = spec
            .generate()
            .map_err(|e| TestCaseError::reject(e.to_string()))?;
        // Simple and valid: the validator accepts its own pieces again, counter-clockwise.
        let again = Domain::new(d.pieces().to_vec());
        prop_assert!(again.is_ok(), "{}: {:?}", spec.describe(), again.err());
        prop_assert!(d.notices().is_empty(), "{}: clockwise", spec.describe());
        prop_assert_eq!(d.pieces().len(), spec.vertices);
        let arcs = d
            .pieces()
            .iter()
            .filter(|p| matches!(p, Piece::Arc(_)))
            .count();
        prop_assert_eq!(arcs, spec.arcs);
        let alpha = spec.min_angle.to_radians();
        let sharpest = d.smallest_corner_angle().unwrap();
        prop_assert!(
            (sharpest - alpha).abs() <= 1e-9,
            "{}: {sharpest}",
            spec.describe()
        );
        if let Some(gap) = d.smallest_gap() {
            prop_assert!(gap >= spec.min_gap, "{}: gap {gap}", spec.describe());
        }
        let (lo, hi) = d.bbox();
        prop_assert!(lo.x >= 0.0 && lo.y >= 0.0 && hi.x <= SIDE && hi.y <= SIDE);
        if spec.convex {
            for v in d.vertices() {
                prop_assert!(v.interior_angle < PI, "{}: {v:?}", spec.describe());
            }
            for p in d.pieces() {
                if let Piece::Arc(a) = p {
                    // A counter-clockwise arc of the counter-clockwise chain bulges out.
                    prop_assert!(a.sweep > 0.0, "{}: {a:?}", spec.describe());
                }
            }
        }
        Ok(())
    }

    proptest! {
        // A fixed seed, so that every run draws the same cases, and no failure files.
        #![proptest_config(crate::testing::proptest_cases(2183, 64))]

        #[test]
        fn polygons_meet_their_constraints(
            seed in any::<u64>(),
            vertices in 5usize..13,
            min_angle in 5.0..60.0f64,
            min_gap in 0.0..0.3f64,
        ) {
            check(&shape(seed, vertices, min_angle, min_gap, 0))?;
        }

        #[test]
        fn polygons_with_arcs_meet_their_constraints(
            seed in any::<u64>(),
            vertices in 5usize..10,
            min_angle in 10.0..60.0f64,
            arcs in 0usize..4,
        ) {
            check(&shape(seed, vertices, min_angle, 0.2, arcs))?;
        }

        #[test]
        fn convex_shapes_meet_their_constraints(
            seed in any::<u64>(),
            vertices in 4usize..10,
            min_angle in 10.0..80.0f64,
            arcs in 0usize..3,
        ) {
            let spec = RandomShape { convex: true, ..shape(seed, vertices, min_angle, 0.2, arcs) };
            check(&RandomShape { arcs: arcs.min(vertices - 2), ..spec })?;
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_shape() {
        let a = shape(7, 7, 30.0, 0.5, 2).generate().unwrap();
        let b = shape(7, 7, 30.0, 0.5, 2).generate().unwrap();
        assert_eq!(a.pieces(), b.pieces());
        let c = shape(8, 7, 30.0, 0.5, 2).generate().unwrap();
        assert_ne!(a.pieces(), c.pieces());
    }

    #[test]
    fn sharp_triangles_and_extremes_are_drawn() {
        for (vertices, angle) in [(3, 5.0), (3, 45.0), (5, 1.0), (12, 120.0)] {
            let s = shape(1, vertices, angle, 0.0, 0);
            check(&s).unwrap_or_else(|e| panic!("{}: {e}", s.describe()));
        }
    }

    #[test]
    fn out_of_range_parameters_are_refused_with_the_range() {
        for (s, needle) in [
            (shape(0, 2, 30.0, 0.1, 0), "vertices must lie in [3, 64]"),
            (shape(0, 65, 30.0, 0.1, 0), "vertices must lie in [3, 64]"),
            (shape(0, 5, 0.5, 0.1, 0), "min_angle must lie in [1, 150]"),
            (
                shape(0, 5, f64::NAN, 0.1, 0),
                "min_angle must lie in [1, 150]",
            ),
            (shape(0, 3, 60.0, 0.1, 0), "not below the mean angle 60.0°"),
            (shape(0, 5, 30.0, 2.0, 0), "min_gap must lie in [0, π/2]"),
            (shape(0, 5, 30.0, -0.1, 0), "min_gap must lie in [0, π/2]"),
            (
                shape(0, 5, 30.0, 0.1, 6),
                "arcs must lie in [0, vertices = 5]",
            ),
        ] {
            let e = s.generate().unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
    }

    #[test]
    fn impossible_constraints_give_up_with_advice() {
        // A gap of π/2 in a square of side 2π leaves no room for 40 vertices.
        let e = shape(3, 40, 100.0, PI / 2.0, 0).generate().unwrap_err();
        assert!(e.to_string().contains("no draw of 2000"), "{e}");
    }
}

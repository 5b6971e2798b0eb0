//! Validation of a boundary chain: piece count, finiteness, degenerate pieces, closure,
//! cusps and self-intersection.
//!
//! Tolerances are relative to the perimeter `P`: consecutive pieces must meet within
//! `1e-9 P`, two pieces count as touching when they come within `1e-9 P` of each other, and a
//! contact of two adjacent pieces is allowed only within `1e-6 P` of their shared vertex (a
//! crossing at a shallow vertex is computed with a round-off error of order `ε / angle`).
//! Pieces within the contact distance that do not touch (farther apart than `1e-14 P`) make
//! a sliver, reported as such rather than as a self-intersection. Only pairs of pieces whose
//! bounding boxes overlap are compared (a sweep), so a chain of 10⁵ pieces is checked in
//! well under a second.

use std::f64::consts::{PI, TAU};

use super::piece::{Piece, cross};
use crate::{GeometryError, Vec2};

/// Closure tolerance, relative to the perimeter.
pub(crate) const CLOSURE_REL: f64 = 1e-9;
/// Distance below which two pieces touch, relative to the perimeter.
const CONTACT_REL: f64 = 1e-9;
/// Distance below which two pieces within the contact tolerance count as touching (a
/// crossing computed with round-off) rather than as a sliver, relative to the perimeter.
const TOUCH_REL: f64 = 1e-14;
/// Radius around a shared vertex where adjacent pieces may touch, relative to the perimeter.
const VERTEX_REL: f64 = 1e-6;
/// A piece shorter than this (relative to the perimeter) has zero length.
const LENGTH_REL: f64 = 1e-12;
/// A turn this close to ±π (radians) folds the chain back onto itself.
const CUSP_SLACK: f64 = 1e-12;

/// Signed turn from the incoming tangent `a` to the outgoing tangent `b`, in `[−π, π]`:
/// positive turns left.
pub(crate) fn turn_angle(a: Vec2, b: Vec2) -> f64 {
    cross(a, b).atan2(a.dot(&b))
}

/// Checks the chain and returns its perimeter.
pub(crate) fn check_chain(pieces: &[Piece]) -> Result<f64, GeometryError> {
    let n = pieces.len();
    match (n, pieces.first()) {
        (0, _) => return Err(GeometryError::TooFewPieces { needed: 1, got: 0 }),
        (1, Some(Piece::Segment(_))) => {
            return Err(GeometryError::TooFewPieces { needed: 2, got: 1 });
        }
        _ => {}
    }
    for (i, p) in pieces.iter().enumerate() {
        if !p.is_finite() {
            return Err(GeometryError::Shape(format!(
                "piece {i} has a non-finite coordinate"
            )));
        }
        if let Piece::Arc(a) = p {
            let message = if a.radius <= 0.0 {
                Some(format!("radius {} is not positive", a.radius))
            } else if a.sweep == 0.0 {
                Some("zero sweep".to_string())
            } else if a.sweep.abs() > TAU * (1.0 + 1e-14) {
                Some(format!("sweep {} exceeds a full turn", a.sweep))
            } else {
                None
            };
            if let Some(message) = message {
                return Err(GeometryError::Degenerate { piece: i, message });
            }
        }
    }
    let perimeter: f64 = pieces.iter().map(Piece::length).sum();
    if !perimeter.is_finite() {
        return Err(GeometryError::Shape("the perimeter overflows".into()));
    }
    for (i, p) in pieces.iter().enumerate() {
        let len = p.length();
        // Finite data and a finite perimeter leave no NaN here.
        if len <= LENGTH_REL * perimeter {
            return Err(GeometryError::Degenerate {
                piece: i,
                message: format!("length {len} is zero relative to the perimeter {perimeter}"),
            });
        }
    }
    for i in 0..n {
        let next = (i + 1) % n;
        let at = pieces[i].end();
        if (at - pieces[next].start()).norm() > CLOSURE_REL * perimeter {
            return Err(GeometryError::NotClosed { piece: i, next, at });
        }
    }
    if n > 1 {
        for (i, p) in pieces.iter().enumerate() {
            if matches!(p, Piece::Arc(a) if a.sweep.abs() >= TAU * (1.0 - 1e-14)) {
                // A full circle closes on itself: it can only be the whole boundary.
                return Err(GeometryError::SelfIntersecting { a: i, b: i });
            }
        }
    }
    for i in 0..n {
        let prev = (i + n - 1) % n;
        let turn = turn_angle(pieces[prev].tangent(1.0), pieces[i].tangent(0.0));
        if turn.abs() > PI - CUSP_SLACK {
            return Err(GeometryError::SelfIntersecting {
                a: prev.min(i),
                b: prev.max(i),
            });
        }
    }
    check_contacts(pieces, perimeter)?;
    Ok(perimeter)
}

/// The pairs `(i, j)`, `i < j`, of pieces whose bounding boxes, grown by `tol`, overlap, in
/// ascending order: a sweep along x over the boxes sorted by their left edge, O(n log n + k)
/// for k pairs (a few per piece for a simple boundary, where the quadratic loop over all
/// pairs took 11 s for 10⁴ vertices).
pub(crate) fn candidate_pairs(pieces: &[Piece], tol: f64) -> Vec<(usize, usize)> {
    let boxes: Vec<(Vec2, Vec2)> = pieces
        .iter()
        .map(|p| {
            let (lo, hi) = p.bbox();
            (
                Vec2::new(lo.x - tol, lo.y - tol),
                Vec2::new(hi.x + tol, hi.y + tol),
            )
        })
        .collect();
    let mut order: Vec<usize> = (0..pieces.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x).then(a.cmp(&b)));
    let mut pairs = Vec::new();
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        let (lo, hi) = boxes[i];
        active.retain(|&j| boxes[j].1.x >= lo.x);
        for &j in &active {
            if boxes[j].0.y <= hi.y && lo.y <= boxes[j].1.y {
                pairs.push((i.min(j), i.max(j)));
            }
        }
        active.push(i);
    }
    pairs.sort_unstable();
    pairs
}

/// Rejects pairs of pieces that touch anywhere but at a shared vertex: a crossing or a
/// contact is [`GeometryError::SelfIntersecting`], two pieces that only come closer than the
/// contact tolerance (a sliver) [`GeometryError::TooThin`].
fn check_contacts(pieces: &[Piece], perimeter: f64) -> Result<(), GeometryError> {
    let n = pieces.len();
    let tol = CONTACT_REL * perimeter;
    let near_vertex = VERTEX_REL * perimeter;
    for (i, j) in candidate_pairs(pieces, tol) {
        // The vertices the two pieces share, if adjacent in the cycle.
        let mut shared = Vec::new();
        if j == i + 1 {
            shared.push(pieces[j].start());
        }
        if (j + 1) % n == i {
            shared.push(pieces[i].start());
        }
        let gap = contact_points(&pieces[i], &pieces[j], tol)
            .into_iter()
            .filter(|p| shared.iter().all(|v| (p - v).norm() > near_vertex))
            .map(|x| pieces[i].closest(x).2.max(pieces[j].closest(x).2))
            .reduce(f64::min);
        match gap {
            Some(gap) if gap > TOUCH_REL * perimeter => {
                return Err(GeometryError::TooThin {
                    a: i,
                    b: j,
                    gap,
                    tolerance: tol,
                });
            }
            Some(_) => return Err(GeometryError::SelfIntersecting { a: i, b: j }),
            None => {}
        }
    }
    Ok(())
}

/// Points where `p` and `q` come within `tol` of each other.
fn contact_points(p: &Piece, q: &Piece, tol: f64) -> Vec<Vec2> {
    let mut candidates = near_point_candidates(p, q);
    candidates.retain(|&x| p.closest(x).2 <= tol && q.closest(x).2 <= tol);
    candidates
}

/// The distance between the pieces `p` and `q`: the smallest, over [`near_point_candidates`],
/// of the candidate's distance to the piece it does not lie on.
pub(crate) fn piece_distance(p: &Piece, q: &Piece) -> f64 {
    near_point_candidates(p, q)
        .into_iter()
        .map(|x| p.closest(x).2.max(q.closest(x).2))
        .fold(f64::INFINITY, f64::min)
}

/// Points, each on `p` or on `q`, among which lie the nearest points of the two pieces.
///
/// Sufficient to detect every contact: the distance between two pieces has its local minima
/// at end points, at crossings, or at pairs joined by a common normal (for a segment and an
/// arc the foot of the centre on the segment; for two arcs the line of centres).
fn near_point_candidates(p: &Piece, q: &Piece) -> Vec<Vec2> {
    let mut candidates = Vec::new();
    for (a, b) in [(p, q), (q, p)] {
        candidates.push(a.start());
        candidates.push(a.end());
        match (a, b) {
            (Piece::Segment(s), Piece::Segment(t)) => {
                let e = s.b - s.a;
                let f = t.b - t.a;
                let den = cross(e, f);
                if den != 0.0 {
                    let u = cross(t.a - s.a, f) / den;
                    if (0.0..=1.0).contains(&u) {
                        candidates.push(a.point(u));
                    }
                }
            }
            (Piece::Segment(s), Piece::Arc(arc)) => {
                for t in a.intersect_circle(arc.centre, arc.radius) {
                    candidates.push(a.point(t));
                }
                let e = s.b - s.a;
                let t = ((arc.centre - s.a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
                candidates.push(a.point(t));
            }
            (Piece::Arc(arc), Piece::Segment(_)) => {
                for t in b.intersect_circle(arc.centre, arc.radius) {
                    candidates.push(b.point(t));
                }
            }
            (Piece::Arc(arc), Piece::Arc(other)) => {
                for t in a.intersect_circle(other.centre, other.radius) {
                    candidates.push(a.point(t));
                }
                let d = other.centre - arc.centre;
                if d.norm() > 0.0 {
                    let u = d.normalize();
                    for sign in [1.0, -1.0] {
                        candidates.push(a.closest(arc.centre + u * (sign * arc.radius)).1);
                    }
                }
            }
        }
    }
    candidates
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Arc, Segment};
    use std::f64::consts::FRAC_PI_2;

    fn seg(a: (f64, f64), b: (f64, f64)) -> Piece {
        Piece::Segment(Segment {
            a: Vec2::new(a.0, a.1),
            b: Vec2::new(b.0, b.1),
        })
    }

    fn arc_piece(centre: Vec2, radius: f64, start: f64, sweep: f64) -> Piece {
        Piece::Arc(Arc {
            centre,
            radius,
            start,
            sweep,
        })
    }

    fn chain(points: &[(f64, f64)]) -> Vec<Piece> {
        (0..points.len())
            .map(|i| seg(points[i], points[(i + 1) % points.len()]))
            .collect()
    }

    #[test]
    fn counts() {
        assert_eq!(
            check_chain(&[]),
            Err(GeometryError::TooFewPieces { needed: 1, got: 0 })
        );
        let one = [seg((0.0, 0.0), (1.0, 0.0))];
        assert_eq!(
            check_chain(&one),
            Err(GeometryError::TooFewPieces { needed: 2, got: 1 })
        );
        let disc = [arc_piece(Vec2::zeros(), 1.0, 0.0, TAU)];
        assert!(check_chain(&disc).is_ok());
    }

    #[test]
    fn open_chains_are_rejected() {
        let mut p = chain(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        p[2] = seg((1.0, 1.0), (0.0, 1e-6));
        assert!(matches!(
            check_chain(&p),
            Err(GeometryError::NotClosed {
                piece: 2,
                next: 0,
                ..
            })
        ));
        let open = [arc_piece(Vec2::zeros(), 1.0, 0.0, 6.0)];
        assert!(matches!(
            check_chain(&open),
            Err(GeometryError::NotClosed { piece: 0, .. })
        ));
        // A gap within tolerance is accepted.
        p[2] = seg((1.0, 1.0), (0.0, 1e-10));
        assert!(check_chain(&p).is_ok());
    }

    #[test]
    fn degenerate_pieces_are_rejected() {
        let p = chain(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        assert!(matches!(
            check_chain(&p),
            Err(GeometryError::Degenerate { piece: 1, .. })
        ));
        for (radius, sweep) in [(0.0, 1.0), (-1.0, 1.0), (1.0, 0.0), (1.0, 7.0)] {
            let a = arc_piece(Vec2::zeros(), radius, 0.0, sweep);
            let p = vec![a, seg((0.0, 0.0), (1.0, 0.0))];
            assert!(matches!(
                check_chain(&p),
                Err(GeometryError::Degenerate { piece: 0, .. })
            ));
        }
        let nan = chain(&[(0.0, 0.0), (f64::NAN, 0.0), (0.0, 1.0)]);
        assert!(matches!(check_chain(&nan), Err(GeometryError::Shape(_))));
    }

    #[test]
    fn bow_tie_and_pinch_are_rejected() {
        let bow = chain(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]);
        assert_eq!(
            check_chain(&bow),
            Err(GeometryError::SelfIntersecting { a: 0, b: 2 })
        );
        // Two triangles sharing the vertex (1, 1).
        let pinch = chain(&[
            (0.0, 0.0),
            (1.0, 1.0),
            (2.0, 0.0),
            (2.0, 2.0),
            (1.0, 1.0),
            (0.0, 2.0),
        ]);
        assert!(matches!(
            check_chain(&pinch),
            Err(GeometryError::SelfIntersecting { .. })
        ));
        // Folding back along the previous edge.
        let fold = chain(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        assert!(matches!(
            check_chain(&fold),
            Err(GeometryError::SelfIntersecting { .. })
        ));
    }

    #[test]
    fn adjacent_pieces_crossing_away_from_their_vertex_are_rejected() {
        let arc = |centre: Vec2, radius, sweep| arc_piece(centre, radius, 0.0, sweep);
        // A three-quarter disc closed by a chord: valid.
        let a = arc(Vec2::zeros(), 1.0, 1.5 * PI);
        assert!(check_chain(&[seg((0.0, -1.0), (1.0, 0.0)), a]).is_ok());
        // An arc leaving (1, 0) that swings back across the incoming segment at (0.2, 0).
        let a = arc(Vec2::new(0.6, 0.0), 0.4, 1.5 * PI);
        let end = a.end();
        let p = [
            seg((0.0, 0.0), (1.0, 0.0)),
            a,
            seg((end.x, end.y), (0.0, 0.0)),
        ];
        assert_eq!(
            check_chain(&p),
            Err(GeometryError::SelfIntersecting { a: 0, b: 1 })
        );
    }

    #[test]
    fn tangent_junctions_are_accepted() {
        // A stadium: two segments joined by half circles, all junctions smooth.
        let top = arc_piece(Vec2::new(2.0, 0.0), 1.0, -FRAC_PI_2, PI);
        let bottom = arc_piece(Vec2::zeros(), 1.0, FRAC_PI_2, PI);
        let p = vec![
            seg((0.0, -1.0), (2.0, -1.0)),
            top,
            seg((2.0, 1.0), (0.0, 1.0)),
            bottom,
        ];
        assert!(check_chain(&p).is_ok());
        // Two half circles of one circle.
        let c = |start| arc_piece(Vec2::zeros(), 1.0, start, PI);
        assert!(check_chain(&[c(0.0), c(PI)]).is_ok());
    }

    /// A U shape; its inner floor, piece 4, runs from (2, 1) to (1, 1).
    const U: [(f64, f64); 8] = [
        (0.0, 0.0),
        (3.0, 0.0),
        (3.0, 2.0),
        (2.0, 2.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ];

    /// The floor of [`U`] as an arc through (2, 1) and (1, 1) with centre (1.5, k), bulging
    /// down to y = k − r.
    fn floor(k: f64) -> Piece {
        let radius = (0.25 + (1.0 - k) * (1.0 - k)).sqrt();
        let alpha = (1.0 - k).atan2(0.5);
        arc_piece(Vec2::new(1.5, k), radius, alpha, -(PI + 2.0 * alpha))
    }

    #[test]
    fn touching_non_adjacent_pieces_are_rejected() {
        let p = chain(&U);
        assert!(check_chain(&p).is_ok());
        let mut q = p.clone();
        q[4] = floor(0.7);
        assert!(check_chain(&q).is_ok());
        // k = 0.625 gives r = 0.625: the arc touches the bottom wall at (1.5, 0).
        q[4] = floor(0.625);
        assert_eq!(
            check_chain(&q),
            Err(GeometryError::SelfIntersecting { a: 0, b: 4 })
        );
        // Deeper: it crosses the bottom wall.
        q[4] = floor(0.5);
        assert_eq!(
            check_chain(&q),
            Err(GeometryError::SelfIntersecting { a: 0, b: 4 })
        );
    }

    #[test]
    fn cusps_are_rejected() {
        // The bottom edge runs right to (0, 0); the arc leaves tangentially back to the left
        // (a quarter of the circle about (0, 1)): the pieces touch only at the vertex, with
        // interior angle 0.
        let a = arc_piece(Vec2::new(0.0, 1.0), 1.0, -FRAC_PI_2, -FRAC_PI_2);
        let p = [
            seg((-1.0, 0.0), (0.0, 0.0)),
            a,
            seg((-1.0, 1.0), (-1.0, 0.0)),
        ];
        assert_eq!(
            check_chain(&p),
            Err(GeometryError::SelfIntersecting { a: 0, b: 1 })
        );
    }

    #[test]
    fn near_touches_are_rejected() {
        // The U shape with a floor arc whose lowest point hovers `gap` above the bottom
        // wall: no crossing, only the common normal finds the contact.
        let mut p = chain(&U);
        for (gap, ok) in [(1e-6, true), (1e-11, false)] {
            p[4] = floor((1.25 - gap * gap) / (2.0 - 2.0 * gap));
            assert_eq!(check_chain(&p).is_ok(), ok, "gap {gap}");
        }
    }

    #[test]
    fn slivers_are_too_thin_not_self_intersecting() {
        let p = chain(&[(0.0, 0.0), (1.0, 0.0), (0.5, 1e-10)]);
        let e = check_chain(&p).unwrap_err();
        assert!(
            matches!(e, GeometryError::TooThin { gap, .. } if (gap - 1e-10).abs() < 1e-12),
            "{e:?}"
        );
        assert!(e.to_string().contains("too thin"), "{e}");
    }

    #[test]
    fn the_sweep_keeps_every_pair_whose_boxes_overlap() {
        // A wobbly 300-gon: compare with the pairs of the quadratic loop.
        let points: Vec<(f64, f64)> = (0..300)
            .map(|k| {
                let t = TAU * k as f64 / 300.0;
                let r = 1.0 + 0.3 * (7.0 * t).cos();
                (r * t.cos(), r * t.sin())
            })
            .collect();
        let p = chain(&points);
        let tol = 1e-3;
        let mut all = Vec::new();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let ((a, b), (c, d)) = (p[i].bbox(), p[j].bbox());
                if a.x <= d.x + 2.0 * tol
                    && c.x <= b.x + 2.0 * tol
                    && a.y <= d.y + 2.0 * tol
                    && c.y <= b.y + 2.0 * tol
                {
                    all.push((i, j));
                }
            }
        }
        assert_eq!(candidate_pairs(&p, tol), all);
        assert!(check_chain(&p).is_ok());
    }

    #[test]
    fn a_chain_of_a_hundred_thousand_pieces_is_checked() {
        let points: Vec<(f64, f64)> = (0..100_000)
            .map(|k| {
                let t = TAU * k as f64 / 100_000.0;
                let r = 1.0 + 0.1 * (7.0 * t).cos();
                (r * t.cos(), r * t.sin())
            })
            .collect();
        assert!(check_chain(&chain(&points)).is_ok());
    }
}

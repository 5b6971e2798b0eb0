//! Property tests of the point queries on the built-in shapes and on a concave chain with
//! arcs.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use proptest::prelude::*;

use super::{Arc, Domain, Nearest, Piece, Segment, shapes};
use crate::Vec2;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

/// The square `[0, 2]²` with a circular bite out of its top: the top edge is a clockwise arc
/// bulging into the domain, so its two end vertices are convex and the arc concave.
fn bitten_square() -> Domain {
    let seg = |a: Vec2, b: Vec2| Piece::Segment(Segment { a, b });
    // From (2, 2) to (0, 2), clockwise through (1, 2.5 − √1.25).
    let half = 0.5f64.atan();
    let bite = Arc {
        centre: v(1.0, 2.5),
        radius: 1.25f64.sqrt(),
        start: -half,
        sweep: -(PI - 2.0 * half),
    };
    Domain::new(vec![
        seg(v(0.0, 0.0), v(2.0, 0.0)),
        seg(v(2.0, 0.0), v(2.0, 2.0)),
        Piece::Arc(bite),
        seg(v(0.0, 2.0), v(0.0, 0.0)),
    ])
    .unwrap()
}

/// The fixed shapes of the properties.
fn fixed_shapes() -> Vec<(&'static str, Domain)> {
    vec![
        ("rectangle", shapes::rectangle(-1.0, 0.5, 2.0, 3.0).unwrap()),
        (
            "triangle",
            shapes::triangle(v(0.0, 0.0), v(TAU, 0.0), v(0.0, TAU)).unwrap(),
        ),
        (
            "quarter disc",
            shapes::sector(Vec2::zeros(), TAU, 0.0, FRAC_PI_2).unwrap(),
        ),
        ("disc", shapes::disc(v(0.3, -0.2), 1.5).unwrap()),
        ("L shape", crate::testing::l_shape(1.0)),
        ("bitten square", bitten_square()),
    ]
}

/// A convex polygon: vertices on an ellipse at increasing angles.
fn convex_polygon() -> impl Strategy<Value = Domain> {
    (
        prop::collection::vec(0.2..1.0f64, 3..9),
        0.5..2.0f64,
        0.5..2.0f64,
        -1.0..1.0f64,
    )
        .prop_map(|(gaps, a, b, phase)| {
            let total: f64 = gaps.iter().sum();
            let mut th = phase;
            let pts: Vec<Vec2> = gaps
                .iter()
                .map(|g| {
                    th += TAU * g / total;
                    v(a * th.cos(), b * th.sin())
                })
                .collect();
            shapes::polygon(&pts).unwrap()
        })
}

/// Inside test from the nearest foot alone, independent of the winding number: at a foot
/// inside a piece `x − foot` is along the normal; at a vertex the sum of the two adjacent
/// normals separates a convex corner (outside) from a reflex one (inside).
fn inside_from_foot(d: &Domain, x: Vec2, n: &Nearest) -> bool {
    let p = d.pieces();
    let m = p.len();
    let u = x - n.point;
    let vertex = if n.t == 0.0 {
        Some(n.piece)
    } else if n.t == 1.0 {
        Some((n.piece + 1) % m)
    } else {
        None
    };
    match vertex {
        None => u.dot(&n.normal) < 0.0,
        Some(k) => u.dot(&(p[(k + m - 1) % m].right_normal(1.0) + p[k].right_normal(0.0))) < 0.0,
    }
}

/// Checks every point-query property at `x`.
fn check_point(name: &str, d: &Domain, x: Vec2) -> Result<(), TestCaseError> {
    let scale = d.scale();
    let n = d.nearest(x);
    let piece = &d.pieces()[n.piece];
    // The foot lies on its piece, at its parameter.
    prop_assert!(
        piece.closest(n.point).2 <= 1e-14 * scale,
        "{name}: foot off its piece"
    );
    prop_assert!((piece.point(n.t) - n.point).norm() <= 1e-14 * scale);
    prop_assert!(
        (d.piece_offset(n.piece) + n.t * piece.length() - n.arc_length).abs() <= 1e-13 * scale
    );
    // It is the nearest point: no densely sampled boundary point is closer, and the
    // sampling's own error bounds it from the other side.
    let samples = 400;
    let mut best = f64::INFINITY;
    let mut step: f64 = 0.0;
    for q in d.pieces() {
        step = step.max(q.length() / samples as f64);
        for k in 0..=samples {
            best = best.min((q.point(k as f64 / samples as f64) - x).norm());
        }
    }
    prop_assert!(
        n.distance <= best + 1e-14 * scale,
        "{name}: sample closer than the foot at {x:?}"
    );
    prop_assert!(
        n.distance >= best - step,
        "{name}: foot closer than the boundary at {x:?}"
    );
    // |x − foot| is the signed distance's magnitude.
    let sd = d.signed_distance(x);
    prop_assert!(((x - n.point).norm() - sd.abs()).abs() <= 1e-15 * scale);
    prop_assert!((n.normal.norm() - 1.0).abs() < 1e-14);
    // Away from the boundary, the inside test agrees with the sign and with the foot.
    if sd.abs() > 1e-9 * scale {
        prop_assert_eq!(
            d.contains(x),
            sd > 0.0,
            "{}: contains vs sign at {:?}",
            name,
            x
        );
        prop_assert_eq!(
            d.contains(x),
            inside_from_foot(d, x, &n),
            "{}: winding vs foot at {:?}",
            name,
            x
        );
    }
    // The normal points outwards, checked at a foot away from the vertices.
    let clear = d
        .vertices()
        .iter()
        .all(|vx| (vx.position - n.point).norm() > 1e-3 * scale);
    if clear {
        let eps = 1e-7 * scale;
        prop_assert!(
            !d.contains(n.point + n.normal * eps),
            "{name}: normal inwards at {:?}",
            n.point
        );
        prop_assert!(
            d.contains(n.point - n.normal * eps),
            "{name}: normal outwards at {:?}",
            n.point
        );
        prop_assert!(d.contains(n.point), "{name}: foot not inside");
    }
    Ok(())
}

/// The point at fractional position `(u, v)` of the bounding box grown by 20% on each side.
fn in_box(d: &Domain, u: f64, w: f64) -> Vec2 {
    let (lo, hi) = d.bbox();
    let size = hi - lo;
    lo + v((u * 1.4 - 0.2) * size.x, (w * 1.4 - 0.2) * size.y)
}

proptest! {
    #![proptest_config(crate::testing::proptest_cases(0x9e0_0179, 96))]

    #[test]
    fn point_queries_on_fixed_shapes(u in 0.0..1.0f64, w in 0.0..1.0f64) {
        for (name, d) in fixed_shapes() {
            check_point(name, &d, in_box(&d, u, w))?;
        }
    }

    #[test]
    fn point_queries_on_convex_polygons(d in convex_polygon(), u in 0.0..1.0f64, w in 0.0..1.0f64) {
        prop_assert!(d.notices().is_empty());
        prop_assert!(d.vertices().iter().all(|x| x.interior_angle < PI));
        check_point("convex polygon", &d, in_box(&d, u, w))?;
    }

    #[test]
    fn boundary_points_count_as_inside(s in 0.0..1.0f64) {
        for (name, d) in fixed_shapes() {
            let (i, t, p) = d.at_arc_length(s * d.perimeter());
            prop_assert!((d.piece_offset(i) + t * d.pieces()[i].length() - s * d.perimeter()).abs() < 1e-12 * d.scale());
            prop_assert!(d.contains(p), "{}: boundary point {:?} outside", name, p);
            prop_assert!(d.signed_distance(p).abs() <= 1e-13 * d.scale());
        }
    }

    #[test]
    fn reversed_chains_give_the_same_domain(u in 0.0..1.0f64, w in 0.0..1.0f64) {
        for (name, d) in fixed_shapes() {
            let back: Vec<Piece> = d.pieces().iter().rev().map(Piece::reversed).collect();
            let r = Domain::new(back).unwrap();
            prop_assert_eq!(r.notices().len(), 1);
            prop_assert!((r.area() - d.area()).abs() <= 1e-14 * d.area());
            let x = in_box(&d, u, w);
            prop_assert!((r.signed_distance(x) - d.signed_distance(x)).abs() <= 1e-14 * d.scale(), "{}", name);
        }
    }
}

#[test]
fn bitten_square_has_a_concave_arc() {
    let d = bitten_square();
    let depth = 2.5 - 1.25f64.sqrt();
    assert!((d.pieces()[2].point(0.5) - v(1.0, depth)).norm() < 1e-14);
    // Above the bite is outside, below it inside.
    assert!(!d.contains(v(1.0, depth + 1e-6)) && d.contains(v(1.0, depth - 1e-6)));
    let n = d.nearest(v(1.0, 1.9));
    assert_eq!(n.piece, 2);
    assert!((n.normal - v(0.0, 1.0)).norm() < 1e-14);
    let angles: Vec<f64> = d.vertices().iter().map(|x| x.interior_angle).collect();
    assert!(angles.iter().all(|&a| a < PI));
    // The square minus the circular segment cut off by the chord y = 2.
    let r2 = 1.25;
    let phi = PI - 2.0 * 0.5f64.atan();
    assert!((d.area() - (4.0 - 0.5 * r2 * (phi - phi.sin()))).abs() < 1e-14);
}

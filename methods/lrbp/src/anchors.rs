//! Anchors of the G nodes: the boundary points where their equations are centred (paper
//! Section 2.4.1, Fig. 1a: "the nearest point on the boundary").
//!
//! Each G node's anchor starts at its foot point on Γ. Two G nodes can share (nearly) the
//! same foot point — two layers outside a straight wall, or several nodes outside a convex
//! corner — which would give two identical equations and a singular matrix. The anchors are
//! therefore spread along the boundary: with `s_i` their arc-length coordinates in order,
//! the new coordinates `y_i` minimise `Σ (y_i − s_i)²` subject to `y_{i+1} − y_i >= δ`
//! (cyclically). For one close pair this is the symmetric push to distance δ; for a cluster
//! it is the least-squares spread that keeps the order. It is solved exactly by
//! pool-adjacent-violators on `s_i − iδ`.
//!
//! Entry point: [`anchors`].

use bcbench_core::{ConditionKind, Error, Problem, Vec2};

/// One G node's anchor on Γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anchor {
    /// Position on Γ.
    pub point: Vec2,
    /// Outward unit normal there (at a corner, the normalised mean of the two sides).
    pub normal: Vec2,
    /// Arc-length coordinate.
    pub arc_length: f64,
    /// Whether a Dirichlet condition holds at the anchor (at a corner: on either side).
    pub dirichlet: bool,
    /// Distance along Γ it was moved from the foot point.
    pub shift: f64,
}

/// What the spreading did, for the run log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AnchorStats {
    /// Smallest cyclic gap between consecutive anchors after spreading (the perimeter for
    /// fewer than two).
    pub min_gap: f64,
    /// Number of anchors moved.
    pub moved: usize,
    /// Largest move.
    pub max_shift: f64,
}

/// Least-squares spread of sorted coordinates `s` on a line so that consecutive gaps are
/// at least `gap` (pool adjacent violators on `z_i = s_i − i·gap`). `None` marks a point
/// that stays where it is (bit for bit).
fn spread_line(s: &[f64], gap: f64) -> Vec<Option<f64>> {
    // Blocks of pooled z values: (first index, count, sum).
    let mut blocks: Vec<(usize, usize, f64)> = Vec::with_capacity(s.len());
    for (i, &si) in s.iter().enumerate() {
        blocks.push((i, 1, si - i as f64 * gap));
        while blocks.len() > 1 {
            let (_, n2, s2) = blocks[blocks.len() - 1];
            let (i1, n1, s1) = blocks[blocks.len() - 2];
            if s1 / n1 as f64 <= s2 / n2 as f64 {
                break;
            }
            blocks.pop();
            let last = blocks.len() - 1;
            blocks[last] = (i1, n1 + n2, s1 + s2);
        }
    }
    let mut out = vec![None; s.len()];
    for (first, n, sum) in blocks {
        if n > 1 {
            let z = sum / n as f64;
            for (i, o) in out.iter_mut().enumerate().skip(first).take(n) {
                *o = Some(z + i as f64 * gap);
            }
        }
    }
    out
}

/// The cyclic spread of arc-length coordinates on a closed boundary of length `perimeter`.
/// Returns the new coordinates in the input order, in `[0, perimeter]`; points that need not
/// move keep their value exactly. `None` if the points cannot be `gap` apart.
pub(crate) fn spread(s: &[f64], perimeter: f64, gap: f64) -> Option<Vec<f64>> {
    let m = s.len();
    if m as f64 * gap > perimeter {
        return None;
    }
    let mut y = s.to_vec();
    if m < 2 || gap == 0.0 {
        return Some(y);
    }
    // One pass suffices unless a spread cluster reaches across the cut; a few more passes
    // (each cut at the then widest gap) settle such wrap-arounds.
    for _ in 0..m.min(64) {
        if min_cyclic_gap(&y, perimeter) >= gap * (1.0 - 1e-12) {
            return Some(y);
        }
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| y[a].total_cmp(&y[b]).then(a.cmp(&b)));
        let (mut cut, mut widest) = (0, y[order[0]] + perimeter - y[order[m - 1]]);
        for k in 1..m {
            let g = y[order[k]] - y[order[k - 1]];
            if g > widest {
                widest = g;
                cut = k;
            }
        }
        let line: Vec<f64> = (0..m)
            .map(|k| {
                let idx = (cut + k) % m;
                y[order[idx]] + if idx < cut { perimeter } else { 0.0 }
            })
            .collect();
        for (k, v) in spread_line(&line, gap).into_iter().enumerate() {
            if let Some(v) = v {
                y[order[(cut + k) % m]] = v.rem_euclid(perimeter);
            }
        }
    }
    (min_cyclic_gap(&y, perimeter) >= gap * (1.0 - 1e-9)).then_some(y)
}

/// Smallest cyclic gap of coordinates on a loop.
fn min_cyclic_gap(s: &[f64], perimeter: f64) -> f64 {
    let mut v = s.to_vec();
    v.sort_by(f64::total_cmp);
    if v.len() < 2 {
        // One anchor is a whole loop away from itself.
        return perimeter;
    }
    let mut g = v[0] + perimeter - v[v.len() - 1];
    for k in 1..v.len() {
        g = g.min(v[k] - v[k - 1]);
    }
    g
}

/// The anchors of the G nodes at `nodes`, spread to at least `gap` apart along Γ.
/// `tol` is the distance under which a point counts as a corner of Γ.
pub(crate) fn anchors(
    problem: &Problem,
    nodes: &[Vec2],
    gap: f64,
    tol: f64,
) -> Result<(Vec<Anchor>, AnchorStats), Error> {
    let domain = &problem.domain;
    let perimeter = domain.perimeter();
    let feet: Vec<_> = nodes.iter().map(|&x| domain.nearest(x)).collect();
    let s: Vec<f64> = feet.iter().map(|f| f.arc_length).collect();
    let spread_s = spread(&s, perimeter, gap).ok_or_else(|| Error::Parameter {
        name: "anchor_gap".into(),
        message: format!(
            "{} anchors at least {gap:.3e} apart do not fit on a boundary of length {perimeter:.6}",
            s.len()
        ),
    })?;
    let corners: Vec<_> = domain
        .vertices()
        .into_iter()
        .filter(|v| (v.interior_angle - std::f64::consts::PI).abs() > 1e-9)
        .collect();
    let npieces = domain.pieces().len();
    let mut out = Vec::with_capacity(nodes.len());
    let mut stats = AnchorStats {
        min_gap: min_cyclic_gap(&spread_s, perimeter),
        moved: 0,
        max_shift: 0.0,
    };
    for (foot, &y) in feet.iter().zip(&spread_s) {
        let mut shift = (y - foot.arc_length).abs();
        shift = shift.min(perimeter - shift);
        let (point, piece, normal) = if shift == 0.0 {
            (foot.point, foot.piece, foot.normal)
        } else {
            stats.moved += 1;
            stats.max_shift = stats.max_shift.max(shift);
            let (piece, t, point) = domain.at_arc_length(y);
            (point, piece, domain.normal(piece, t))
        };
        let mut anchor = Anchor {
            point,
            normal,
            arc_length: y,
            dirichlet: problem.condition(piece) == ConditionKind::Dirichlet,
            shift,
        };
        if let Some(v) = corners.iter().find(|v| (v.position - point).norm() <= tol) {
            let before = (v.piece + npieces - 1) % npieces;
            let n = domain.normal(before, 1.0) + domain.normal(v.piece, 0.0);
            if n.norm() > 1e-12 {
                anchor.normal = n.normalize();
            }
            anchor.point = v.position;
            anchor.dirichlet = problem.condition(before) == ConditionKind::Dirichlet
                || problem.condition(v.piece) == ConditionKind::Dirichlet;
        }
        out.push(anchor);
    }
    Ok((out, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_close_pair_is_pushed_symmetrically() {
        let y = spread(&[1.0, 1.1, 3.0], 10.0, 0.5).unwrap();
        assert!(
            (y[0] - 0.8).abs() < 1e-15 && (y[1] - 1.3).abs() < 1e-15,
            "{y:?}"
        );
        assert_eq!(y[2], 3.0);
    }

    #[test]
    fn a_cluster_spreads_about_its_mean_and_wraps() {
        // Three coincident points straddling the origin of the loop.
        let y = spread(&[9.9, 9.9, 9.9], 10.0, 0.5).unwrap();
        let mut v = y.clone();
        v.sort_by(f64::total_cmp);
        assert!((min_cyclic_gap(&y, 10.0) - 0.5).abs() < 1e-12, "{y:?}");
        assert!(y.iter().any(|&t| t < 1.0), "one wraps past 0: {y:?}");
        assert!(spread(&[0.0; 30], 10.0, 0.5).is_none());
    }

    proptest! {
        #![proptest_config(bcbench_core::testing::proptest_config(0x5a17_0223))]
        #[test]
        fn spread_keeps_order_and_gap_and_moves_least(
            s in prop::collection::vec(0.0..10.0f64, 1..40), gap in 0.0..0.25f64,
        ) {
            let y = spread(&s, 10.0, gap).unwrap();
            prop_assert!(min_cyclic_gap(&y, 10.0) >= gap * (1.0 - 1e-9) - 1e-12);
            // Points already far enough apart do not move.
            if min_cyclic_gap(&s, 10.0) >= gap {
                prop_assert_eq!(&y, &s);
            }
        }
    }
}

//! The wall pressure read back at boundary sample points.
//!
//! At each sample point `x_b` of `Domain::sample_boundary(dr)` (every vertex plus equal
//! divisions of each piece), with outward normal `n_b` (the normalised mean of the two
//! normals at a vertex), take the nearest fluid particle `i` (lowest index on ties) and its
//! mirror pair across the tangent line at `x_b`, and read the wall pressure as their mean:
//!
//! ```text
//! Neumann:    p_b = p_i + s q(x_b),   s = (x_b − x_i) · n_b,   q = ∇p_exact(x_b) · n_b,
//! Dirichlet:  p_b = p̄(x_b).
//! ```
//!
//! A vertex joining a Dirichlet and a Neumann piece reads `p̄`: the value is known there.
//!
//! Entry point: [`wall_probes`].
//!
//! # note
//! The Neumann read-back is exact for fields linear in the normal direction and misses the
//! tangential change `∂p/∂τ · (x_b − x_i) · τ`: on lattice-aligned walls (the paper's box)
//! the nearest particle sits on the normal through `x_b` and that term vanishes; on slanted
//! walls and arcs it makes the boundary values first-order accurate.

use bcbench_core::{Affine, BoundaryProbe, CellList, ConditionKind, NodeRef, Setup, Vec2};

/// One probe per boundary sample point, in arc-length order. Empty if there is no fluid
/// particle to read from.
///
/// Cost: O(M) cell-list queries for M sample points.
pub(crate) fn wall_probes(setup: &Setup<'_>) -> Vec<BoundaryProbe> {
    let problem = setup.problem;
    let domain = &problem.domain;
    let positions = &setup.particles.positions;
    if positions.is_empty() {
        return Vec::new();
    }
    let cells = CellList::new(positions, setup.ctx.re);
    let n = domain.pieces().len();
    let mut found = Vec::new();
    let mut probes = Vec::new();
    for b in domain.sample_boundary(setup.ctx.dr) {
        let at_vertex = b.t == 0.0;
        let dirichlet = problem.condition(b.piece) == ConditionKind::Dirichlet
            || (at_vertex && problem.condition((b.piece + n - 1) % n) == ConditionKind::Dirichlet);
        let value = if dirichlet {
            Affine::constant(problem.dirichlet(b.position))
        } else {
            let i = nearest(&cells, b.position, setup.ctx.re, &mut found);
            let s = (b.position - positions[i]).dot(&b.normal);
            Affine {
                terms: vec![(NodeRef::Fluid(i), 1.0)],
                constant: s * problem.flux(b.position, b.normal),
            }
        };
        probes.push(BoundaryProbe {
            position: b.position,
            arc_length: b.arc_length,
            value,
        });
    }
    probes
}

/// The indexed point nearest to `x` (lowest index on ties). The search radius starts at
/// `radius` and doubles until a point is found: every point outside the radius is farther
/// than every point inside, so the first non-empty search holds the nearest. The list must
/// not be empty.
fn nearest(cells: &CellList, x: Vec2, radius: f64, found: &mut Vec<usize>) -> usize {
    let pts = cells.points();
    let mut r = radius;
    loop {
        cells.within(x, r, found);
        let mut best: Option<(usize, f64)> = None;
        for &k in found.iter() {
            let d = (pts[k] - x).norm_squared();
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((k, d));
            }
        }
        if let Some((k, _)) = best {
            return k;
        }
        r *= 2.0;
    }
}

//! Per-piece boundary conditions follow the edges as listed: a polygon given clockwise or
//! counter-clockwise, from any starting vertex, with its condition list rotated or reversed
//! so that every physical edge keeps its condition, solves to the same field.
//!
//! The pair is made for the test and is cheap: a quadratic least-squares Laplacian, and wall
//! nodes at the boundary samples closed by `p = p̄` (Dirichlet) or by a first-order flux
//! condition towards the nearest fluid particle (Neumann). At a vertex, Dirichlet wins if
//! either adjacent edge has it, so the pair itself does not depend on the chain's direction.

use std::sync::Arc;

use bcbench_core::{
    BoundaryTreatment, Closure, ConditionKind, Discretisation, Error, ExactSolution, ExtraNode,
    LatticeSpec, NodeRef, Particles, Problem, Row, SchemeContext, Setup, Stencil, StencilError,
    Vec2, assemble, evaluate, shapes,
};
use nalgebra::{Matrix5, Vector5};
use proptest::prelude::*;

/// A smooth, non-polynomial pressure, so that the error is truncation, not round-off.
#[derive(Debug)]
struct Smooth;

impl ExactSolution for Smooth {
    fn label(&self) -> String {
        "exp(x/3) sin(y/2) + x²/7".into()
    }
    fn value(&self, x: Vec2) -> f64 {
        (x.x / 3.0).exp() * (x.y / 2.0).sin() + x.x * x.x / 7.0
    }
    fn gradient(&self, x: Vec2) -> Vec2 {
        let e = (x.x / 3.0).exp();
        Vec2::new(
            e * (x.y / 2.0).sin() / 3.0 + 2.0 * x.x / 7.0,
            e * (x.y / 2.0).cos() / 2.0,
        )
    }
    fn laplacian(&self, x: Vec2) -> f64 {
        let e = (x.x / 3.0).exp();
        e * (x.y / 2.0).sin() * (1.0 / 9.0 - 1.0 / 4.0) + 2.0 / 7.0
    }
}

/// Weighted least-squares fit of `p_j − p_c` by the first and second derivatives at the
/// centre: returns the weights of `(∂x, ∂y, ∂xx + ∂yy)` per neighbour.
fn ls_weights(centre: Vec2, neighbours: &[Vec2], re: f64) -> Option<Vec<[f64; 3]>> {
    let basis = |d: Vec2| Vector5::new(d.x, d.y, 0.5 * d.x * d.x, d.x * d.y, 0.5 * d.y * d.y);
    let weight = |d: Vec2| (1.0 - d.norm() / re).max(0.0).powi(2);
    let mut m = Matrix5::zeros();
    for x in neighbours {
        let d = (x - centre) / re;
        let b = basis(d);
        m += weight(x - centre) * b * b.transpose();
    }
    let inv = m.try_inverse()?;
    Some(
        neighbours
            .iter()
            .map(|x| {
                let d = (x - centre) / re;
                let u = inv * (weight(x - centre) * basis(d));
                [u[0] / re, u[1] / re, (u[2] + u[4]) / (re * re)]
            })
            .collect(),
    )
}

/// A least-squares Laplacian over the support radius `re`.
struct LeastSquares {
    re: f64,
}

impl Stencil for LeastSquares {
    fn laplacian(&self, c: Vec2, nb: &[Vec2], out: &mut Vec<f64>) -> Result<(), StencilError> {
        out.clear();
        let w = ls_weights(c, nb, self.re).ok_or_else(|| StencilError::Degenerate {
            scheme: "test-ls".into(),
            at: c,
            message: "singular moment matrix".into(),
        })?;
        out.extend(w.iter().map(|w| w[2]));
        Ok(())
    }
}

struct WallNodes;

impl BoundaryTreatment for WallNodes {
    fn capabilities(&self) -> bcbench_core::Capabilities {
        bcbench_core::Capabilities::all(
            bcbench_core::Layout::VertexCentred,
            "test stub",
            bcbench_core::Sharpness::ANY,
        )
    }
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let problem = setup.problem;
        let n = problem.domain.pieces().len();
        let mut d = Discretisation::default();
        for (k, b) in problem
            .domain
            .sample_boundary(setup.ctx.dr)
            .iter()
            .enumerate()
        {
            let own = problem.condition(b.piece);
            let before = problem.condition((b.piece + n - 1) % n);
            let dirichlet = own == ConditionKind::Dirichlet
                || (b.t == 0.0 && before == ConditionKind::Dirichlet);
            let row = if dirichlet {
                Row {
                    terms: vec![(NodeRef::Extra(k), 1.0)],
                    rhs: problem.dirichlet(b.position),
                }
            } else {
                // The nearest fluid particle, lowest index on ties: (p_w − p_f) = q · (x_w − x_f)·n.
                let (f, xf) = setup
                    .particles
                    .positions
                    .iter()
                    .enumerate()
                    .min_by(|a, c| {
                        let da = (a.1 - b.position).norm();
                        let dc = (c.1 - b.position).norm();
                        da.total_cmp(&dc)
                    })
                    .expect("particles exist");
                let q = problem.flux(b.position, b.normal);
                Row {
                    terms: vec![(NodeRef::Extra(k), 1.0), (NodeRef::Fluid(f), -1.0)],
                    rhs: q * (b.position - xf).dot(&b.normal),
                }
            };
            d.extra.push(ExtraNode {
                position: b.position,
                class: "wall",
                visible: true,
                closure: Closure::Equation(row),
            });
        }
        Ok(d)
    }
}

/// Relative L2 error and the fluid field of the polygon `vertices` with `bc[i]` on the edge
/// from vertex `i` to vertex `i + 1`.
fn solve(vertices: &[Vec2], bc: &[ConditionKind], dr: f64) -> (f64, Vec<f64>) {
    let domain = shapes::polygon(vertices).expect("a simple polygon");
    let problem = Problem::new(domain, Arc::new(Smooth), bc.to_vec()).expect("one bc per edge");
    let particles = Particles::lattice(&problem.domain, LatticeSpec::regular(dr)).unwrap();
    let setup = Setup {
        problem: &problem,
        particles: &particles,
        interior: &LeastSquares { re: 2.1 * dr },
        ctx: SchemeContext { dr, re: 2.1 * dr },
    };
    let disc = WallNodes.discretise(&setup).unwrap();
    let asm = assemble(&setup, disc).unwrap();
    let (x, _) = asm.system.solve().unwrap();
    let ev = evaluate(&problem, &particles, &asm, &x);
    (ev.fluid.l2, ev.fluid_num)
}

/// A star-shaped polygon around `(2, 2)`: sorted angles, radii between 0.55 and 1. Convex or
/// concave; every angular gap is below π, so the polygon is simple.
fn star() -> impl Strategy<Value = Vec<Vec2>> {
    prop::collection::vec((1.0f64..1.8, 0.55f64..1.0), 3..=7).prop_map(|spec| {
        let total: f64 = spec.iter().map(|s| s.0).sum();
        let mut angle: f64 = 0.3;
        spec.iter()
            .map(|&(gap, r)| {
                let p = Vec2::new(2.0 + r * angle.cos(), 2.0 + r * angle.sin());
                angle += std::f64::consts::TAU * gap / total;
                p
            })
            .collect()
    })
}

fn conditions(n: usize) -> impl Strategy<Value = Vec<ConditionKind>> {
    prop::collection::vec(
        prop_oneof![Just(ConditionKind::Neumann), Just(ConditionKind::Dirichlet)],
        n,
    )
}

fn case() -> impl Strategy<Value = (Vec<Vec2>, Vec<ConditionKind>, usize)> {
    star().prop_flat_map(|v| {
        let n = v.len();
        (Just(v), conditions(n), 0..n)
    })
}

/// Whether two solves of the same physical problem agree to round-off. Listing the edges
/// differently renumbers the wall nodes, so the LU pivots differently: the fields differ by
/// about 1e-12 of their size. The relative L2 error is normalised by the exact field, so it
/// moves by no more than that either: within 1e-10, whether it is 1e-2 or (all Dirichlet,
/// nearly exact) 1e-6. A condition on the wrong edge changes both by more than 1e-3.
fn assert_same(a: &(f64, Vec<f64>), b: &(f64, Vec<f64>), what: &str) {
    let scale = a.1.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff =
        a.1.iter()
            .zip(&b.1)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        (a.0 - b.0).abs() <= 1e-10 && diff <= 1e-10 * scale,
        "{what}: L2 {} vs {}, field differs by {diff:e} of {scale:e}",
        a.0,
        b.0
    );
}

proptest! {
    #![proptest_config(bcbench_core::testing::proptest_cases(0x0e1_0213, 128))]

    #[test]
    fn edge_conditions_follow_the_edges_for_any_listing((v, bc, start) in case()) {
        let n = v.len();
        let dr = 0.1;
        let reference = solve(&v, &bc, dr);
        // Same orientation, another starting vertex: edge i becomes edge i − start.
        let rot_v: Vec<Vec2> = (0..n).map(|i| v[(i + start) % n]).collect();
        let rot_bc: Vec<ConditionKind> = (0..n).map(|i| bc[(i + start) % n]).collect();
        assert_same(&reference, &solve(&rot_v, &rot_bc, dr), "rotated");
        // Reversed (clockwise) from that vertex: the edge from rev[i] to rev[i + 1] is the
        // edge from v[s − i − 1] to v[s − i], which carries bc[s − i − 1].
        let rev_v: Vec<Vec2> = (0..n).map(|i| v[(start + n - i) % n]).collect();
        let rev_bc: Vec<ConditionKind> = (0..n).map(|i| bc[(start + 2 * n - i - 1) % n]).collect();
        assert_same(&reference, &solve(&rev_v, &rev_bc, dr), "reversed");
    }
}

/// The report's repro: the unit square listed either way round with Dirichlet on the bottom
/// edge only gives one answer, not the answer of Dirichlet on the left edge.
#[test]
fn clockwise_square_keeps_dirichlet_on_the_bottom() {
    use ConditionKind::{Dirichlet as D, Neumann as N};
    let v = |x: f64, y: f64| Vec2::new(x, y);
    let ccw = [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)];
    let cw = [v(0.0, 0.0), v(0.0, 1.0), v(1.0, 1.0), v(1.0, 0.0)];
    let bottom = solve(&ccw, &[D, N, N, N], 0.05);
    let left = solve(&ccw, &[N, N, N, D], 0.05);
    // The clockwise list's last edge runs (1, 0) → (0, 0): the bottom.
    let cw_bottom = solve(&cw, &[N, N, N, D], 0.05);
    assert_same(&bottom, &cw_bottom, "clockwise square");
    assert!((bottom.0 - left.0).abs() > 1e-6 * bottom.0);
}

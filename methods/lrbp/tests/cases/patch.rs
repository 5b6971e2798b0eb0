//! Patch tests: a quadratic pressure with exact boundary data is reproduced to round-off by
//! a second-order consistent scheme. Q2 cells, ties and probes interpolate it exactly, its
//! fluxes are polynomials (on arcs, trigonometric polynomials integrated to round-off) and
//! its source is constant, so every row holds exactly; only the interior scheme must be
//! consistent for quadratics (least squares always; MPS on the perfect lattice).

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use bcbench_core::testing::{Case, Quadratic, paper_box, paper_shapes};
use bcbench_core::{ConditionKind, Domain, InteriorScheme, Vec2, shapes};
use bcbench_lrbp::Lrbp;
use proptest::prelude::*;

use crate::support;

/// Round-off bound on the relative L2 error: the matrix has condition number ~1/h² ~ 1e3 and
/// every row sums O(10–100) terms.
const ROUND_OFF: f64 = 1e-8;

fn quadratic() -> impl Strategy<Value = [f64; 6]> {
    (1.0..2.0f64, prop::array::uniform5(-1.0..1.0f64)).prop_map(|(a, r)| {
        // Scale so that every term is O(1) on a domain of size 2π.
        [
            a,
            r[0] / PI,
            r[1] / PI,
            r[2] / (PI * PI),
            r[3] / (PI * PI),
            r[4] / (PI * PI),
        ]
    })
}

fn check(
    domain: &Domain,
    kinds: Vec<ConditionKind>,
    n: usize,
    interior: &dyn InteriorScheme,
    c: [f64; 6],
    what: &str,
) {
    let out = Case::new(domain.clone(), Arc::new(Quadratic(c)), &kinds)
        .nodes(n)
        .run(&Lrbp::default(), interior)
        .unwrap_or_else(|e| panic!("{what} {kinds:?}: {e}"));
    let boundary = out.boundary.expect("LRBP gives boundary probes");
    eprintln!(
        "patch {what} {kinds:?} n={n}: L2 {:.2e}, boundary L2 {:.2e}",
        out.l2, boundary.l2
    );
    assert!(
        out.l2 < ROUND_OFF,
        "{what} {kinds:?}: relative L2 {:.3e} for {c:?}",
        out.l2
    );
    assert!(
        boundary.l2 < ROUND_OFF,
        "{what} {kinds:?}: boundary L2 {:.3e}",
        boundary.l2
    );
    if let Some(mu) = out.multiplier {
        assert!(
            mu.abs() < 1e-9,
            "{what}: compatible data give μ = 0, got {mu:e}"
        );
    }
}

/// A convex polygon inscribed in the circle of radius π about (π, π), with angular gaps
/// in [0.5, 2.4] rad: interior angles between 0.74 and 2.6 rad.
fn convex_polygon() -> impl Strategy<Value = Vec<Vec2>> {
    (prop::collection::vec(0.5..2.4f64, 3..8), 0.0..TAU).prop_filter_map(
        "gaps must close the circle",
        |(gaps, start)| {
            let total: f64 = gaps.iter().sum();
            // Rescale so the gaps sum to 2π, keep them in range.
            let gaps: Vec<f64> = gaps.iter().map(|g| g * TAU / total).collect();
            if gaps.iter().any(|&g| !(0.5..=2.4).contains(&g)) {
                return None;
            }
            let mut th = start;
            Some(
                gaps.iter()
                    .map(|g| {
                        th += g;
                        Vec2::new(PI + PI * th.cos(), PI + PI * th.sin())
                    })
                    .collect(),
            )
        },
    )
}

proptest! {
    #![proptest_config(bcbench_core::testing::proptest_cases(0x9a7c_0095, 4))]

    #[test]
    fn ls_lrbp_reproduces_quadratics_with_neumann_data(c in quadratic()) {
        for (name, d) in paper_shapes() {
            check(&d, vec![ConditionKind::Neumann], 21, &support::ls(), c, name);
        }
    }

    #[test]
    fn ls_lrbp_reproduces_quadratics_with_dirichlet_and_mixed_data(c in quadratic()) {
        use ConditionKind::{Dirichlet as D, Neumann as N};
        for (name, d) in paper_shapes() {
            check(&d, vec![D], 21, &support::ls(), c, name);
            let mixed: Vec<_> = (0..d.pieces().len()).map(|k| if k % 2 == 0 { D } else { N }).collect();
            check(&d, mixed, 21, &support::ls(), c, name);
        }
    }

    #[test]
    fn ls_lrbp_reproduces_quadratics_on_convex_polygons(
        poly in convex_polygon(), c in quadratic(), dirichlet in any::<bool>(),
    ) {
        let d = shapes::polygon(&poly).expect("a convex polygon is valid");
        let kind = if dirichlet { ConditionKind::Dirichlet } else { ConditionKind::Neumann };
        check(&d, vec![kind], 25, &support::ls(), c, "convex polygon");
    }

    #[test]
    fn mps_lrbp_reproduces_quadratics_on_the_box(c in quadratic(), dirichlet in any::<bool>()) {
        let mps = support::mps();
        let kind = if dirichlet { ConditionKind::Dirichlet } else { ConditionKind::Neumann };
        check(&paper_box(), vec![kind], 21, &mps, c, "box (MPS)");
    }
}

#[test]
fn ls_lrbp_reproduces_quadratics_on_perturbed_particles() {
    // Least squares is consistent on any neighbourhood, the band ties interpolate on Q2
    // cells: the patch test holds off the lattice too.
    let c = [1.3, 0.2, -0.1, 0.05, -0.03, 0.08];
    for (name, d) in paper_shapes() {
        for kind in [ConditionKind::Neumann, ConditionKind::Dirichlet] {
            let out = Case::new(d.clone(), Arc::new(Quadratic(c)), &[kind])
                .noise(0.1, 7)
                .run(&Lrbp::default(), &support::ls())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            eprintln!("patch perturbed {name} {kind:?}: L2 {:.2e}", out.l2);
            assert!(out.l2 < ROUND_OFF, "{name} {kind:?}: {:.3e}", out.l2);
        }
    }
}

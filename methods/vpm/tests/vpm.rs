//! End-to-end checks of the virtual particle method with the MPS and LS interiors.

use std::f64::consts::TAU;
use std::sync::Arc;

use bcbench_core::testing::{Case, Series, paper_box, paper_triangle};
use bcbench_core::{
    ConditionKind, ExactSolution, Expression, InteriorScheme, Plugin, TaylorGreen, assert_order,
    shapes,
};
use bcbench_ls::LeastSquares;
use bcbench_mps::Mps;
use bcbench_vpm::{DummyRule, Vpm, VpmParams};

const GRIDS: [usize; 3] = [21, 41, 81];

/// Koshizuka and Oka's copy rule (dummies copy the nearest wall particle; the default) at the
/// default depths: the rule whose first order the tests below bound.
fn wall_rule() -> VpmParams {
    VpmParams {
        dummy_rule: DummyRule::Wall,
        ..Default::default()
    }
}

fn study(name: &str, case: &Case, interior: &dyn InteriorScheme) -> Series {
    study_with(name, case, interior, wall_rule())
}

fn study_with(name: &str, case: &Case, interior: &dyn InteriorScheme, p: VpmParams) -> Series {
    let vpm = Vpm::from_params(p).unwrap();
    Series::run(name, case, &GRIDS, &vpm, interior)
}

fn taylor_green_box() -> Case {
    Case::new(
        paper_box(),
        Arc::new(TaylorGreen::default()),
        &[ConditionKind::Neumann],
    )
}

fn expression(text: &str) -> Arc<dyn ExactSolution> {
    Arc::new(Expression::parse(text).unwrap())
}

#[test]
fn mps_vpm_converges_at_first_order_on_the_box() {
    let mps = Mps::from_params(Default::default()).unwrap();
    let s = study("MPS-VPM box", &taylor_green_box(), &mps);
    // The copy rule of the dummies is first-order accurate; the paper measures 0.9–1.6.
    assert_order!(s.dr(), s.l2(), 0.7..=1.8);
}

#[test]
fn ls_vpm_converges_on_the_box() {
    let ls = LeastSquares::from_params(Default::default()).unwrap();
    let s = study("LS-VPM box", &taylor_green_box(), &ls);
    // The copy rule of the dummies is first-order accurate, whatever the interior scheme.
    assert_order!(s.dr(), s.l2(), 0.7..=1.5);
}

#[test]
fn dirichlet_walls_converge() {
    let domain = shapes::rectangle(0.0, 0.0, 2.0, 1.0).unwrap();
    let sol = expression("exp(x/2)*sin(y+0.3) + x^2/5");
    let mps = Mps::from_params(Default::default()).unwrap();
    let s = study(
        "MPS-VPM Dirichlet",
        &Case::new(domain, sol, &[ConditionKind::Dirichlet]),
        &mps,
    );
    // Prescribed wall values, but the dummies still copy them at first order.
    assert_order!(s.dr(), s.l2(), 0.7..=1.5);
}

#[test]
fn every_wall_is_a_probe_and_dummies_surround_the_box() {
    let case = taylor_green_box().spacing(TAU / 20.0);
    let mps = Mps::from_params(Default::default()).unwrap();
    for (depth, dummies) in [
        // Lattice sites at distance (0, 2.1 dr] outside the box: two layers along each side
        // (4 · 2 · 21 = 168) and, per corner, the diagonal offset (1,1) only, since
        // |(1,2)| = √5 dr > 2.1 dr (4 · 1 = 4).
        (1.0, 172),
        // The tuned depth, 1.25 r_e = 2.625 dr: the same two layers and, per corner, (1,1),
        // (1,2) and (2,1), since √5 dr <= 2.625 dr < |(2,2)| = √8 dr (4 · 3 = 12).
        (1.25, 180),
    ] {
        let vpm = Vpm::from_params(VpmParams {
            dummy_depth: depth,
            ..Default::default()
        })
        .unwrap();
        let (particles, disc) = case.discretise(&vpm, &mps).unwrap();
        assert_eq!(particles.len(), 19 * 19);
        assert_eq!(disc.extra.len(), 80);
        assert_eq!(disc.probes.len(), 80);
        assert_eq!(disc.ghosts.len(), dummies, "dummy depth {depth} r_e");
    }
}

/// The `"fluid"` rule (the tuning protocol's choice, not adopted): a dummy copies its nearest
/// fluid particle `f` with the Neumann correction `q_g δ` taken at its own foot. Across a
/// lattice-aligned wall the first dummy layer's nearest fluid particle is its mirror image,
/// and the Taylor terms cancel to O(dr³) (`δ (p_n(x_f) − q_g) + ½ δ² p_nn = 0` for
/// `δ = −2 dr`); a deeper layer copies the same particle and keeps an O(dr²) remainder
/// (`1.5 dr² p_nn` at `δ = −3 dr`). So the wall condition is first-order accurate where the
/// interior stencils reach the deeper layers and up to second order where they weigh them
/// little: the band runs from first order (0.7 allowing for pre-asymptotic grids, as above) to
/// the interior schemes' second order (2.3).
#[test]
fn the_fluid_rule_converges_between_first_and_second_order() {
    let mps = Mps::from_params(Default::default()).unwrap();
    let ls = LeastSquares::from_params(Default::default()).unwrap();
    let triangle = Case::new(
        paper_triangle(),
        expression("exp(x/3)*sin(y/2) + x^2/7"),
        &[ConditionKind::Neumann],
    );
    let dirichlet = Case::new(
        shapes::rectangle(0.0, 0.0, 2.0, 1.0).unwrap(),
        expression("exp(x/2)*sin(y+0.3) + x^2/5"),
        &[ConditionKind::Dirichlet],
    );
    let fluid = VpmParams {
        dummy_rule: DummyRule::Fluid,
        dummy_depth: 1.25,
        ..Default::default()
    };
    for (name, case) in [
        ("box", taylor_green_box()),
        ("triangle", triangle),
        ("Dirichlet", dirichlet),
    ] {
        for (scheme, interior) in [
            ("MPS", &mps as &dyn InteriorScheme),
            ("LS", &ls as &dyn InteriorScheme),
        ] {
            let s = study_with(name, &case, interior, fluid);
            assert_order!(s.dr(), s.l2(), 0.7..=2.3, "{scheme}-VPM {name}, fluid rule");
        }
    }
}

#[test]
fn rejects_invalid_params() {
    let p = bcbench_vpm::VpmParams {
        wall_depth: 1.5,
        ..Default::default()
    };
    assert!(Vpm::from_params(p).is_err());
}

#[test]
fn mps_vpm_converges_at_first_order_on_the_triangle_with_neumann_data() {
    let sol = expression("exp(x/3)*sin(y/2) + x^2/7");
    let case = Case::new(paper_triangle(), sol, &[ConditionKind::Neumann]);
    let mps = Mps::from_params(Default::default()).unwrap();
    let s = study("MPS-VPM triangle", &case, &mps);
    // Non-zero flux through a 45° wall: the dummies beyond it have two equidistant wall
    // particles, whose average keeps the copy rule first-order accurate.
    assert_order!(s.dr(), s.l2(), 0.7..=1.5);
}

/// Near the tip of a 10° wedge (bisector along the lattice diagonal, the conformance
/// battery's) the fluid ends many spacings from the walls, and some dummies have no fluid
/// particle within reach: under the fluid rule they copy their nearest wall particle instead
/// (diagnostic `dummies_from_walls`), so the wall particles at the tip keep their neighbours
/// and the least-squares interior, which needs five of them, solves. The band is the
/// battery's sharp-geometry bound (a finite error below the solution's size).
#[test]
fn fluid_rule_dummies_without_a_fluid_source_copy_a_wall_particle() {
    let wedge = bcbench_core::testing::diagonal_wedge(10.0);
    let case = Case::new(
        wedge,
        expression("exp(x/3)*sin(y/2) + x^2/7"),
        &[ConditionKind::Neumann],
    )
    .spacing(TAU / 40.0);
    let ls = LeastSquares::from_params(Default::default()).unwrap();
    let fluid = Vpm::from_params(VpmParams {
        dummy_rule: DummyRule::Fluid,
        ..Default::default()
    })
    .unwrap();
    let out = case
        .run(&fluid, &ls)
        .expect("the fluid rule solves the 10° wedge");
    let from_walls = out.diagnostic("dummies_from_walls").expect("reported");
    assert!(from_walls > 0.0, "no dummy fell back to a wall particle");
    assert!(out.l2.is_finite() && out.l2 < 1.0, "L2 {:e}", out.l2);
    let wall = Vpm::from_params(wall_rule()).unwrap();
    let out = case
        .run(&wall, &ls)
        .expect("the wall rule solves the 10° wedge");
    assert_eq!(out.diagnostic("dummies_from_walls"), Some(0.0));
}

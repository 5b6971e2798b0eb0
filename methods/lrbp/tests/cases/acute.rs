//! A corner sharper than the background cell: the training triangle of 8° of the README's
//! "Sharp corners". Its tip has no D node within the first search window, so the boundary
//! probes there search farther (`d_search`); band particles still find theirs at once.

use std::sync::Arc;

use bcbench_core::testing::{Case, polygon};
use bcbench_core::{ConditionKind, Expression, Plugin};
use bcbench_lrbp::{Lrbp, LrbpParams};

use crate::support;

/// The right triangle with an 8° angle at (0.3, 0.2), legs 4π along x, Neumann data, at
/// dr = 2π/48, offset off the lattice.
fn triangle_8() -> Case {
    let (x0, y0, l) = (0.3, 0.2, 2.0 * std::f64::consts::TAU);
    let domain = polygon(&[
        (x0, y0),
        (x0 + l, y0),
        (x0 + l, y0 + l * 8f64.to_radians().tan()),
    ]);
    let solution = Arc::new(Expression::parse("cos(x/2)*exp(y/4) + y^2/5").expect("valid"));
    Case::new(domain, solution, &[ConditionKind::Neumann])
        .spacing(std::f64::consts::TAU / 48.0)
        .offset([0.37, 0.61])
}

fn lrbp(d_search: usize) -> Lrbp {
    Lrbp::from_params(LrbpParams {
        d_search,
        ..Default::default()
    })
    .expect("valid")
}

#[test]
fn the_tip_probe_searches_past_the_first_window_and_nothing_else_moves() {
    let case = triangle_8();
    // The search of before (3 steps past the first window) finds no D node from the tip.
    let err = case.run(&lrbp(3), &support::ls()).unwrap_err().to_string();
    assert!(
        err.contains("no background D node within") && err.contains("d_search"),
        "{err}"
    );
    let wide = case.run(&lrbp(24), &support::ls()).expect("runs");
    let probe_steps = wide.diagnostic("probe_search_steps").expect("diagnostic");
    assert!(probe_steps > 5.0 && probe_steps <= 24.0, "{probe_steps}");
    assert_eq!(wide.diagnostic("tie_search_steps"), Some(1.0));
    // The first ring with a D node wins: a wider search changes no number.
    let wider = case.run(&lrbp(40), &support::ls()).expect("runs");
    assert_eq!(wide.l2.to_bits(), wider.l2.to_bits());
    assert_eq!(wide.boundary_l2().to_bits(), wider.boundary_l2().to_bits());
    assert!(wide.l2 < 1e-2, "{}", wide.l2);
}

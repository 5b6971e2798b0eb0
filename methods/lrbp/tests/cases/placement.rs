//! Where the lattice falls next to an acute vertex between two Neumann walls.
//!
//! The battery's pentagon has a 48° vertex at (5, 2π). There the domain is thinner than a
//! Q2 cell, and the D node next to the vertex carries on its cell its own balance and five
//! G balances, all over small overlapping regions in the wedge. The block of those six rows
//! on their own nodes is singular for a curve of lattice offsets: at n = 61 and offset
//! `[0.436, y]` it passes through 0 near y = 0.1717, the pure-Neumann system gains a second
//! null vector, and the L2 error climbs from 4.1e-4 (y = 0.16) to 3.0e-2 (y = 0.172): 200
//! times the median over the seeded offsets. Combining such a cell's rows by least squares
//! with the Neumann collocations at their anchors removes the pole.

use bcbench_core::testing::{Case, notched_pentagon};
use bcbench_core::{ConditionKind, Expression, Plugin};
use bcbench_lrbp::{Lrbp, LrbpParams};

use crate::support;

/// L2 errors over the offsets `[0.436, 0.160 + 0.002 k]`, k = 0..=10, at n = 61.
fn errors_across_the_pole(params: LrbpParams) -> Vec<f64> {
    let solution =
        std::sync::Arc::new(Expression::parse("exp(x/3)*sin(y/2) + x^2/7").expect("valid"));
    let lrbp = Lrbp::from_params(params).expect("valid parameters");
    (0..=10)
        .map(|k| {
            Case::new(
                notched_pentagon(),
                solution.clone(),
                &[ConditionKind::Neumann],
            )
            .nodes(61)
            .offset([0.436, 0.160 + 0.002 * k as f64])
            .run(&lrbp, &support::mps())
            .expect("solves")
            .l2
        })
        .collect()
}

fn max_over_median(e: &[f64]) -> f64 {
    let mut s = e.to_vec();
    s.sort_by(f64::total_cmp);
    s[s.len() - 1] / s[s.len() / 2]
}

#[test]
fn no_lattice_offset_is_singular_next_to_an_acute_neumann_vertex() {
    // Without the combination the pole is there: the sweep is not vacuous. The pole was
    // located with every balance of radius R (G rows included); with the wider Neumann G
    // rows of the default `g_radius` the singular curve of offsets lies elsewhere.
    let off = errors_across_the_pole(LrbpParams {
        min_cell_conditioning: 0.0,
        g_radius: LrbpParams::default().radius,
        ..Default::default()
    });
    assert!(
        max_over_median(&off) > 10.0,
        "no pole without the combination: {off:?}"
    );
    // With it, an offset shift of 0.02 dr moves a second-order error by much less than the
    // issue's bound of 3 between the worst and the median placement.
    let on = errors_across_the_pole(LrbpParams::default());
    assert!(max_over_median(&on) <= 3.0, "{on:?}");
    let median_off = {
        let mut s = off.clone();
        s.sort_by(f64::total_cmp);
        s[s.len() / 2]
    };
    assert!(on.iter().all(|&e| e < median_off), "{on:?} vs {off:?}");
}

#[test]
fn combined_rows_keep_the_patch_test() {
    // At the placement where the tip cell's block is nearly singular its rows are combined;
    // every equation of the combination is exact on Q2 fields, so a quadratic pressure with
    // exact Neumann data is still reproduced to round-off (least-squares interior). The
    // round-off bound is that of `patch.rs`.
    use bcbench_core::testing::Quadratic;
    let out = Case::new(
        notched_pentagon(),
        std::sync::Arc::new(Quadratic([1.3, 0.2, -0.1, 0.05, -0.03, 0.04])),
        &[ConditionKind::Neumann],
    )
    .nodes(61)
    .offset([0.436, 0.1717])
    .run(&Lrbp::default(), &support::ls())
    .expect("solves");
    let combined = out.diagnostic("cells_combined").expect("reported");
    eprintln!("combined cells: {combined}, relative L2 {:.2e}", out.l2);
    assert!(combined >= 1.0, "no cell combined");
    assert!(out.l2 < 1e-8, "relative L2 {:.3e}", out.l2);
}

/// The L-shape `[0, 2π]² \ [π, 2π]²` with Neumann and Dirichlet walls alternating, over the
/// 20 seeded offsets of seed 1 at n = 41. With G rows of radius `R` (the paper's, and the
/// tuned default's `wide_g_rows = false`) the offset `[0.971, 0.444]`, which puts the first
/// lattice row just inside the G/D threshold along the bottom wall, gives 3.82 times the
/// (upper) median error with MPS; the wider G rows of `g_radius` (`wide_g_rows = true`,
/// `g_radius = 1`) flatten the truncation's dependence on where the wall cuts the lattice, to
/// within the bound of 3. The rule is set explicitly: the default is the tuning
/// protocol's choice, whose placement spread the report measures on held-out offset seeds
/// (§8.3).
#[test]
fn wide_g_rows_keep_the_error_from_depending_on_where_the_lattice_cuts_a_straight_wall() {
    use bcbench_core::testing::l_shape;
    let domain = l_shape(std::f64::consts::PI);
    let conditions = support::alternating_conditions(domain.pieces().len());
    let solution =
        std::sync::Arc::new(Expression::parse("exp(x/3)*sin(y/2) + x^2/7").expect("valid"));
    let offsets = support::seeded_offsets(20, 1);
    let ratios = |params: LrbpParams, interior: &dyn bcbench_core::InteriorScheme| {
        let lrbp = Lrbp::from_params(params).expect("valid parameters");
        let errors: Vec<f64> = offsets
            .iter()
            .map(|&o| {
                Case::new(domain.clone(), solution.clone(), &conditions)
                    .nodes(41)
                    .offset(o)
                    .run(&lrbp, interior)
                    .expect("solves")
                    .l2
            })
            .collect();
        (max_over_median(&errors), errors)
    };
    let wide = LrbpParams {
        wide_g_rows: true,
        g_radius: 1.0,
        ..Default::default()
    };
    let interiors: [(&str, &dyn bcbench_core::InteriorScheme); 2] =
        [("MPS", &support::mps()), ("LS", &support::ls())];
    for (name, interior) in interiors {
        let (ratio, errors) = ratios(wide, interior);
        assert!(ratio <= 3.0, "{name}: max/median {ratio:.2}: {errors:?}");
    }
    // Without the rule the spread is there: the sweep is not vacuous.
    let narrow = LrbpParams {
        wide_g_rows: false,
        ..wide
    };
    let (ratio, errors) = ratios(narrow, &support::mps());
    assert!(
        ratio > 3.0,
        "MPS with G rows of radius R: max/median {ratio:.2}: {errors:?}"
    );
}

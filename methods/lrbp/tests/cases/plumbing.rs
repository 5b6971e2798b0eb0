//! What LRBP hands to the core: node classes, closures, ties, probes, diagnostics,
//! determinism and parameter checks.

use std::sync::Arc;

use bcbench_core::testing::{Case, paper_quarter_disc};
use bcbench_core::{
    BoundaryTreatment, Closure, ConditionKind, Discretisation, Particles, Plugin, TaylorGreen,
};
use bcbench_lrbp::{Lrbp, LrbpParams};

use crate::support;

fn quarter_disc(n: usize) -> Case {
    let tg = Arc::new(TaylorGreen::default());
    Case::new(paper_quarter_disc(), tg, &[ConditionKind::Neumann]).nodes(n)
}

fn discretise(case: &Case, params: LrbpParams) -> (Particles, Discretisation) {
    let lrbp = Lrbp::from_params(params).expect("valid");
    case.discretise(&lrbp, &support::mps()).expect("discretise")
}

#[test]
fn classes_closures_ties_and_probes_are_consistent() {
    let case = quarter_disc(31);
    let problem = &case.problem;
    let (particles, disc) = discretise(&case, LrbpParams::default());
    let mut counts = std::collections::BTreeMap::new();
    for e in &disc.extra {
        *counts.entry(e.class).or_insert(0usize) += 1;
        assert!(
            !e.visible,
            "background nodes are invisible to interior stencils"
        );
        match (e.class, &e.closure) {
            ("M", Closure::Interior) => {}
            ("G" | "D", Closure::Equation(row)) => {
                // One Q2 cell (a G row may average the cells of tied D nodes: at most two
                // here, both in the G node's block).
                let most = if e.class == "D" { 9 } else { 18 };
                assert!(!row.terms.is_empty() && row.terms.len() <= most);
                // Difference form: Σ coefficients = 0 (constants are in the kernel).
                let sum: f64 = row.terms.iter().map(|t| t.1).sum();
                let size: f64 = row.terms.iter().map(|t| t.1.abs()).sum();
                assert!(sum.abs() < 1e-12 * size, "{} row sums to {sum}", e.class);
            }
            other => panic!("unexpected class/closure {other:?}"),
        }
    }
    let diag: std::collections::BTreeMap<_, _> = disc.diagnostics.iter().cloned().collect();
    for class in ["G", "D", "M"] {
        assert_eq!(diag[&format!("nodes_{class}")], counts[class] as f64);
    }
    // Band particles: exactly the fluid particles within s_int of the wall, each tied to
    // a partition of unity over background nodes.
    let s_int = diag["s_int_dr"] * particles.dr;
    let band = particles
        .positions
        .iter()
        .filter(|x| problem.domain.signed_distance(**x) < s_int)
        .count();
    assert_eq!(disc.tied.len(), band);
    assert_eq!(diag["band_particles"], band as f64);
    for (_, a) in &disc.tied {
        let s: f64 = a.terms.iter().map(|t| t.1).sum();
        assert!((s - 1.0).abs() < 1e-13);
    }
    // Probes: the sampled boundary, in arc-length order.
    let expected = problem.domain.sample_boundary(particles.dr).len();
    assert_eq!(disc.probes.len(), expected);
    assert!(
        disc.probes
            .windows(2)
            .all(|w| w[0].arc_length < w[1].arc_length)
    );
    assert!(diag["anchor_min_gap_h"] >= 0.5 - 1e-12);
}

#[test]
fn diagnostics_have_a_stable_order() {
    let names: Vec<String> = discretise(&quarter_disc(21), LrbpParams::default())
        .1
        .diagnostics
        .into_iter()
        .map(|d| d.0)
        .collect();
    let expected = [
        "nodes_G",
        "nodes_D",
        "nodes_M",
        "band_particles",
        "tie_search_steps",
        "probe_search_steps",
        "cut_D_regions",
        "min_D_region_fraction",
        "anchor_min_gap_h",
        "anchors_moved",
        "anchor_max_shift_h",
        "cells_combined",
        "min_cell_conditioning",
        "h_over_dr",
        "radius_h",
        "s_int_dr",
        "line_points",
        "max_arc_span",
        "radial_points",
    ];
    assert_eq!(names, expected);
}

#[test]
fn identical_for_any_thread_count() {
    let case = quarter_disc(41);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| discretise(&case, LrbpParams::default()).1)
    };
    assert_eq!(run(1), run(4));
}

#[test]
fn parameters_are_checked() {
    let bad = LrbpParams {
        radius: 0.1,
        ..LrbpParams::default()
    };
    assert!(
        Lrbp::from_params(bad)
            .unwrap_err()
            .to_string()
            .contains("radius")
    );
    let params: LrbpParams =
        serde_json::from_str(r#"{"radius": 0.75, "band_margin": 0.0}"#).expect("json");
    assert!(Lrbp::from_params(params).is_ok());
    assert_eq!(Lrbp::INFO.name, "lrbp");
    assert!(Lrbp::default().capabilities().concave_corners);
}

#[test]
fn a_domain_too_thin_for_the_lattice_is_an_error_not_a_panic() {
    // A strip 1.25 dr thick: its fluid particles (clearance 0) lie within dr/2 of a wall, so
    // no background node is a D node.
    let d = bcbench_core::shapes::rectangle(0.0, 0.0, 6.0, 0.25).expect("valid strip");
    let tg = Arc::new(TaylorGreen::default());
    let case = Case::new(d, tg, &[ConditionKind::Neumann])
        .spacing(0.2)
        .clearance(0.0);
    assert!(case.particles().is_ok(), "one row of particles");
    let err = case
        .discretise(&Lrbp::default(), &support::mps())
        .expect_err("no D node");
    assert!(err.to_string().contains("D node"), "{err}");
}

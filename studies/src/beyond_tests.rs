//! Tests of [`super`]: declined runs keep one row with their reason, and the SPH-community
//! treatments' runs of the treatments study meet the exact floor on their natural layout.

use super::*;

fn record(label: &str, boundary: &str, problem: &str, n: u64, l2: Option<f64>) -> RunRecord {
    RunRecord {
        experiment: "placement".into(),
        boundary: boundary.into(),
        interior: "mps".into(),
        label: label.into(),
        problem: problem.into(),
        shape: problem.into(),
        solution: "p".into(),
        bc: "neumann".into(),
        layout: "vertex-centred".into(),
        n: Some(n),
        dr: Some(1.0 / n as f64),
        l2,
        status: if l2.is_some() {
            Status::Ok
        } else {
            Status::Skipped
        },
        message: if l2.is_some() {
            String::new()
        } else {
            "unsupported by `adami`: concave corners".into()
        },
        ..RunRecord::default()
    }
}

#[test]
fn a_declined_treatment_has_one_placement_row_with_its_reason() {
    let mut runs = Vec::new();
    for n in [21, 41] {
        for k in 0..3 {
            runs.push(record(
                "MPS-LRBP",
                "lrbp",
                "pentagon",
                n,
                Some(1e-3 * (1 + k) as f64),
            ));
            runs.push(record("MPS-ADAMI", "adami", "pentagon", n, None));
            runs.push(record("MPS-ADAMI", "adami", "hexagon", n, Some(2e-3)));
        }
    }
    let (t, stats) = placement_table(&runs);
    // LRBP and adami on the hexagon: one row per grid; adami on the pentagon: one row.
    assert_eq!(t.height(), 5);
    let declined: Vec<usize> = (0..t.height())
        .filter(|&r| t.text_at("status", r).is_some_and(|s| !s.is_empty()))
        .collect();
    assert_eq!(declined.len(), 1);
    let r = declined[0];
    assert_eq!(t.text_at("method", r), Some("MPS-ADAMI"));
    assert_eq!(t.text_at("problem", r), Some("pentagon"));
    assert_eq!(t.text_at("solved", r), Some("0/6"));
    assert_eq!(
        t.text_at("status", r),
        Some("declined: unsupported by `adami`: concave corners")
    );
    assert_eq!(t.number("n", r), None);
    // The findings list every treatment that solved a problem, the done-when LRBP's alone.
    let findings = placement_findings(&stats);
    assert!(findings.contains("| pentagon | MPS-LRBP |"), "{findings}");
    assert!(
        findings.contains("| hexagon | MPS-ADAMI | 1.00 |"),
        "{findings}"
    );
    assert!(!findings.contains("| pentagon | MPS-ADAMI |"), "{findings}");
}

#[test]
fn the_sph_community_runs_meet_the_floor_on_their_natural_layout() {
    let natural = |b: &str| {
        if b == "adami" {
            Layout::CellCentred
        } else {
            Layout::VertexCentred
        }
    };
    let cell = |mut r: RunRecord| {
        r.layout = "cell-centred".into();
        r
    };
    let floor = vec![record("MPS-EXACT", "exact", "box", 21, Some(1e-3))];
    let treatments = vec![
        // The floor on the cell-centred layout, from the treatments study.
        cell(record("mps-exact", "exact", "box", 21, Some(2e-3))),
        cell(record("mps-adami", "adami", "box", 21, Some(6e-3))),
        // Not on adami's natural layout, not an SPH-community treatment, not a floor problem.
        record("mps-adami", "adami", "box", 21, Some(5e-2)),
        cell(record("mps-lrbp", "lrbp", "box", 21, Some(3e-3))),
        cell(record("mps-adami", "adami", "disc", 21, Some(6e-3))),
    ];
    let conv = vec![record("MPS-LRBP", "lrbp", "box", 21, Some(4e-3))];
    let t = floor_table(&floor, &[&conv], &treatments, &natural);
    assert_eq!(t.height(), 2);
    assert_eq!(t.text_at("method", 0), Some("MPS-LRBP"));
    let near = |v: Option<f64>, x: f64| v.is_some_and(|v| (v - x).abs() <= 1e-12 * x);
    assert!(near(t.number("L2 / floor", 0), 4.0));
    assert_eq!(t.text_at("method", 1), Some("mps-adami"));
    assert_eq!(t.text_at("layout", 1), Some("cell-centred"));
    assert!(near(t.number("L2 exact floor", 1), 2e-3));
    assert!(near(t.number("L2 / floor", 1), 3.0));
}

#[test]
fn the_placement_verdict_names_every_problem_where_lrbp_misses_it() {
    // Second-order medians on two problems; on the L-shape one offset of n = 41 is 5 times
    // the median (the bound is 3).
    let mut runs = Vec::new();
    for (n, scale) in [(21u64, 4.0), (41, 1.0)] {
        for k in 0..5 {
            let spread = 1.0 + 0.01 * k as f64;
            runs.push(record(
                "MPS-LRBP",
                "lrbp",
                "pentagon",
                n,
                Some(1e-3 * scale * spread),
            ));
            let l = if n == 41 && k == 4 { 5.0 } else { spread };
            runs.push(record(
                "MPS-LRBP",
                "lrbp",
                "l-shape",
                n,
                Some(1e-3 * scale * l),
            ));
        }
    }
    let (_, stats) = placement_table(&runs);
    let words = placement_in_words(&stats);
    assert!(
        words.contains("MPS-LRBP meets it on 1 of 2 problems; not on l-shape (max/median"),
        "{words}"
    );
    assert!(words.contains("at n = 41)"), "{words}");
    assert!(!words.contains("not on pentagon"), "{words}");
}

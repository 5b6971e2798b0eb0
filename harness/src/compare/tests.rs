use std::path::{Path, PathBuf};

use super::*;

/// A successful record of experiment `e`, label `label`, `n` nodes, with `l2` (and L∞ twice
/// that) on `dr = 1/(n-1)`.
fn rec(label: &str, n: u64, l2: f64) -> RunRecord {
    RunRecord {
        experiment: "e".into(),
        problem: "box".into(),
        label: label.into(),
        boundary: "lrbp".into(),
        interior: "ls".into(),
        series_id: label.into(),
        case_id: format!("{label}-{n}"),
        n: Some(n),
        dr: Some(1.0 / (n as f64 - 1.0)),
        layout: "vertex-centred".into(),
        status: Status::Ok,
        l2: Some(l2),
        linf: Some(2.0 * l2),
        solve_s: Some(0.5),
        ..RunRecord::default()
    }
}

fn side(name: &str, mut records: Vec<RunRecord>) -> Side {
    crate::fill_orders(&mut records);
    Side {
        name: name.into(),
        runs: vec![RunSource {
            path: PathBuf::from(name),
            experiment: "e".into(),
            manifest_hash: crate::manifest_hash(records.iter().map(|r| r.case_id.as_str())),
            code_version: format!("version of {name}"),
            records: records.len(),
            tag: None,
            host: String::new(),
        }],
        records,
    }
}

/// Second-order errors on n = 11, 21, 41 for label `label`, scaled by `scale`.
fn series_of(label: &str, scale: f64) -> Vec<RunRecord> {
    [11u64, 21, 41]
        .iter()
        .map(|&n| rec(label, n, scale * (1.0 / (n as f64 - 1.0)).powi(2)))
        .collect()
}

#[test]
fn added_removed_and_changed_cases_are_listed() {
    let mut base = series_of("A", 1.0);
    base.push(rec("B", 11, 1e-2));
    let mut new = series_of("A", 1.0);
    new[0].l2 = new[0].l2.map(|v| v * 1.5);
    new[1].l2 = new[1].l2.map(|v| v * (1.0 + 1e-12)); // round-off: unchanged
    new[2].boundary_params = "{\"g_radius\":0.9}".into(); // a changed parameter
    new[2].case_id = "another digest".into();
    new.push(rec("C", 11, 1e-2));
    let c = compare(side("base", base), side("new", new), &Tolerances::default());

    assert!(c.manifest_mismatch);
    let names = |keys: &[CaseKey]| keys.iter().map(|k| k.label.clone()).collect::<Vec<_>>();
    assert_eq!(names(&c.only_base), ["B"]);
    assert_eq!(names(&c.only_new), ["C"]);
    assert!(
        c.notes
            .iter()
            .any(|n| n.contains("manifest mismatch") && n.contains("1 cases in BASE only")),
        "{:?}",
        c.notes
    );
    // The changed parameter kept the case matched, and is named.
    assert_eq!(c.cases.len(), 3);
    assert_eq!(c.cases[2].inputs[0].field, "boundary_params");
    let l2 = |i: usize| &c.cases[i].metrics[0];
    assert_eq!(l2(0).metric, Metric::L2);
    assert_eq!(l2(0).change, Change::Regressed);
    assert!((l2(0).ratio.unwrap() - 1.5).abs() < 1e-12);
    assert_eq!(l2(1).change, Change::Unchanged, "round-off is not a change");
    assert_eq!(c.cases[0].change, Change::Regressed);
    assert_eq!(
        (c.summary.cases.regressed, c.summary.cases.improved),
        (1, 1)
    );
    // The coarse grid's error went up, so the local order at n = 21 rose and the global
    // order dropped.
    let s = c
        .series
        .iter()
        .find(|s| s.metric == Metric::OrderL2)
        .unwrap();
    assert_eq!(s.grids, [3, 3]);
    assert_eq!(
        s.change,
        Change::Improved,
        "a larger coarse error steepens the slope"
    );
    // Timings are never judged by default.
    let t = c.cases[0]
        .metrics
        .iter()
        .find(|m| m.metric == Metric::SolveS)
        .unwrap();
    assert_eq!(t.change, Change::Unjudged);
    assert!(!c.summary.worst.is_empty());
    assert!(
        c.summary.worst[0].what.starts_with("l2"),
        "{:?}",
        c.summary.worst
    );
}

#[test]
fn identical_sides_are_unchanged_and_a_failed_case_regresses() {
    let c = compare(
        side("a", series_of("A", 1.0)),
        side("b", series_of("A", 1.0)),
        &Tolerances::default(),
    );
    assert!(!c.manifest_mismatch);
    assert_eq!(c.summary.cases.unchanged, 3);
    assert!(c.summary.worst.is_empty());
    let mut new = series_of("A", 1.0);
    new[2].status = Status::Failed;
    new[2].l2 = None;
    let c = compare(
        side("a", series_of("A", 1.0)),
        side("b", new),
        &Tolerances::default(),
    );
    assert_eq!(c.cases[2].status, [Status::Ok, Status::Failed]);
    assert_eq!(c.cases[2].change, Change::Regressed);
    assert!(c.summary.worst[0].what.contains("status ok -> failed"));
}

#[test]
fn repeats_are_compared_by_their_median_timing() {
    let mut base = side("a", series_of("A", 1.0));
    let mut again = side("a2", series_of("A", 1.0));
    for r in &mut again.records {
        r.solve_s = Some(0.7);
    }
    let mut third = side("a3", series_of("A", 1.0));
    for r in &mut third.records {
        r.solve_s = Some(0.6);
    }
    base.merge(again);
    base.merge(third);
    let c = compare(base, side("b", series_of("A", 1.0)), &Tolerances::default());
    assert_eq!(c.cases.len(), 3);
    assert_eq!(c.cases[0].repeats, [3, 1]);
    let t = c.cases[0]
        .metrics
        .iter()
        .find(|m| m.metric == Metric::SolveS)
        .unwrap();
    assert_eq!(t.base, Some(0.6), "median of 0.5, 0.7, 0.6");
    let spread = t.spread.unwrap()[0];
    assert!((spread - 0.2 / 0.6).abs() < 1e-12, "{spread}");
    assert!(c.notes.iter().any(|n| n.contains("medians of repeats")));
}

fn gates(text: &str) -> Result<Gates, GatesError> {
    Gates::parse(Path::new("gates.toml"), text)
}

#[test]
fn gates_name_each_breach() {
    let mut new = series_of("A", 1.0);
    new[1].l2 = new[1].l2.map(|v| v * 1.01);
    let mut other = series_of("Z", 1.0);
    for r in &mut other {
        r.boundary = "vpm".into();
        r.l2 = r.l2.map(|v| v * 2.0);
    }
    let mut base = series_of("A", 1.0);
    base.extend(series_of("Z", 1.0));
    new.extend(other);
    let c = compare(side("a", base), side("b", new), &Tolerances::default());
    let g = gates(
        "[[gate]]\nmetric = \"l2\"\nmax_ratio = 1.0\nwhere = { boundary = \"lrbp\" }\n\n\
         [[gate]]\nmetric = \"order_l2\"\nmax_order_drop = 0.1\n\n\
         [[gate]]\nmetric = \"solve_s\"\nmax_ratio = 1.5\nmin_seconds = 0.01\n",
    )
    .unwrap();
    assert_eq!(g.gates[0].at, "gates.toml:1");
    assert_eq!(g.gates[1].at, "gates.toml:6");
    let out = g.evaluate(&c);
    assert!(!out.passed());
    // The L2 gate names the lrbp case that moved, not the vpm ones (filtered out).
    let l2: Vec<String> = out
        .breaches
        .iter()
        .filter(|b| b.metric == Metric::L2)
        .map(|b| b.key.to_string())
        .collect();
    assert_eq!(l2, ["e/box/A n=21 vertex-centred seed=0"]);
    assert_eq!(out.breaches[0].limit, 1.0);
    assert!((out.breaches[0].measured.unwrap() - 1.01).abs() < 1e-12);
    assert!(
        out.notes
            .iter()
            .any(|n| n.contains("single timing per case") && n.contains("50%")),
        "{:?}",
        out.notes
    );
    let text = render(&c, Some(&out), CompareFormat::Text, false);
    assert!(text.contains("gate breaches"), "{text}");
    assert!(
        text.contains("l2 max_ratio 1 where boundary = lrbp (gates.toml:1)"),
        "{text}"
    );
    // Within the limits, it passes.
    let loose =
        gates("[[gate]]\nmetric = \"l2\"\nmax_ratio = 1.05\nwhere = { boundary = \"lrbp\" }\n")
            .unwrap();
    assert!(loose.evaluate(&c).passed());
}

#[test]
fn bad_gates_files_get_located_errors() {
    for (text, expected) in [
        (
            "[[gate]]\nmetric = \"l3\"\nmax_ratio = 1\n",
            "gates.toml:2:10: `gate[0].metric`: unknown metric `l3`; valid metrics: `l2`",
        ),
        (
            "[[gate]]\nmetric = \"l2\"\nmax_ratio = 0\n",
            "gates.toml:3:13: `gate[0].max_ratio`: must be > 0",
        ),
        (
            "[[gate]]\nmetric = \"l2\"\nmax_ratoi = 1\n",
            "gates.toml:3:1: `gate[0].max_ratoi`: unknown key `max_ratoi`; valid keys here: `metric`",
        ),
        (
            "[[gate]]\nmetric = \"order_l2\"\nmax_ratio = 1\n",
            "`gate[0].max_ratio`: an order gate (`order_l2`) takes `max_order_drop`",
        ),
        (
            "[[gate]]\nmetric = \"l2\"\nmax_ratio = 1\nwhere = { method = \"x\" }\n",
            "gates.toml:4:11: `gate[0].where.method`: unknown key `method`; valid keys here: `experiment`",
        ),
        (
            "[[gate]]\nmetric = \"l2\"\n",
            "`gate[0]`: missing key `max_ratio`",
        ),
        ("[gate\n", "gates.toml:1:"),
        ("", "no gates"),
    ] {
        let e = gates(text).unwrap_err().to_string();
        assert!(e.contains(expected), "{text:?}: {e}");
    }
}

#[test]
fn every_format_renders_the_changes() {
    let mut new = series_of("A", 1.0);
    new[0].l2 = new[0].l2.map(|v| v * 2.0);
    let c = compare(
        side("a", series_of("A", 1.0)),
        side("b", new),
        &Tolerances::default(),
    );
    let text = render(&c, None, CompareFormat::Text, false);
    assert!(
        text.contains("e/box/A n=11 vertex-centred seed=0  l2  "),
        "{text}"
    );
    assert!(text.contains("round-off"), "{text}");
    let md = render(&c, None, CompareFormat::Markdown, false);
    assert!(
        md.contains("| e/box/A n=11 vertex-centred seed=0 | l2 |"),
        "{md}"
    );
    let csv = render(&c, None, CompareFormat::Csv, false);
    assert!(
        csv.lines()
            .any(|l| l.starts_with("case,e/box/A n=11 vertex-centred seed=0,l2,")),
        "{csv}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&render(&c, None, CompareFormat::Json, false)).unwrap();
    assert_eq!(
        json["comparison"]["cases"][0]["metrics"][0]["change"],
        "regressed"
    );
    assert_eq!(json["comparison"]["summary"]["cases"]["regressed"], 1);
}

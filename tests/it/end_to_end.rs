//! A small convergence run through the library API: records, orders and the output files.

use std::f64::consts::TAU;

use bcbench_harness::{RunOptions, Status, read_runs, run_cases, write_runs};

use crate::common::{box_manifest, entries, manifest, methods, registry, scratch, write};

#[test]
fn box_run_fills_records_and_writes_one_row_per_run() {
    let registry = registry();
    let text = box_manifest("[11, 21]", "", &methods(&[("vpm", "mps"), ("lrbp", "mps")]));
    let m = manifest(&text, &registry);
    let cases = m.cases();
    assert_eq!(cases.len(), 4);
    let start = std::time::Instant::now();
    let results = run_cases(
        &cases,
        &registry,
        &RunOptions {
            keep_fields: true,
            ..Default::default()
        },
    );
    let wall = start.elapsed().as_secs_f64();
    assert_eq!(results.len(), 4);
    let records: Vec<_> = results.iter().map(|r| r.0.clone()).collect();

    // Case order: resolutions outside, methods inside.
    let order: Vec<(Option<u64>, &str)> =
        records.iter().map(|r| (r.n, r.boundary.as_str())).collect();
    assert_eq!(
        order,
        [
            (Some(11), "vpm"),
            (Some(11), "lrbp"),
            (Some(21), "vpm"),
            (Some(21), "lrbp")
        ]
    );

    for (r, fields) in &results {
        assert_eq!(r.status, Status::Ok, "{}: {}", r.label, r.message);
        assert!(r.message.is_empty());
        assert_eq!(r.experiment, "it");
        assert_eq!(r.problem, "box");
        assert_eq!(r.bc, "neumann");
        assert!(r.shape.starts_with("rectangle("), "{}", r.shape);
        assert!(r.solution.starts_with("taylor-green"), "{}", r.solution);
        assert_eq!(r.interior, "mps");
        assert_eq!(r.label, format!("mps-{}", r.boundary));
        let n = r.n.expect("given as node counts") as f64;
        assert_eq!(r.dr, Some(TAU / (n - 1.0)));
        assert_eq!(
            (r.re_factor, r.noise, r.clearance, r.seed),
            (2.1, 0.0, 0.5, 0)
        );
        assert_eq!(r.case_id.len(), 16);
        assert!(r.case_id.chars().all(|c| c.is_ascii_hexdigit()));
        // The resolved parameters carry every default.
        assert!(
            r.boundary_params.starts_with('{') && r.boundary_params.len() > 2,
            "{}",
            r.boundary_params
        );
        let unknowns = r.unknowns.expect("solved");
        assert!(
            unknowns as f64 >= (n - 2.0).powi(2),
            "{unknowns} unknowns at n = {n}"
        );
        assert!(r.nnz.expect("solved") > unknowns);
        // LU on a well-posed system leaves round-off only.
        assert!(r.residual.expect("solved") < 1e-10);
        // Pure Neumann: bordered system with a multiplier and an L2-optimal shift.
        assert!(r.multiplier.is_some() && r.shift.is_some());
        let (l2, linf) = (r.l2.expect("solved"), r.linf.expect("solved"));
        assert!(
            l2 > 0.0 && l2 < 1.0 && linf >= l2 * 0.5,
            "l2 {l2}, linf {linf}"
        );
        assert!(
            r.boundary_l2.is_some(),
            "both treatments read the wall pressure back"
        );
        // Each case's timings are real durations within the wall time of the whole run.
        let (setup, solve) = (r.setup_s.expect("timed"), r.solve_s.expect("timed"));
        for t in [setup, solve] {
            assert!(t.is_finite() && t > 0.0, "timing {t}");
        }
        assert!(
            setup + solve <= wall,
            "{setup} + {solve} s in a {wall} s run"
        );
        let fluid = r
            .diagnostics
            .iter()
            .find(|d| d.0 == "fluid_particles")
            .expect("counted")
            .1;
        // Sites closer than dr/2 to the wall are left out: (n − 2)² interior sites remain.
        assert_eq!(fluid, (n - 2.0).powi(2));

        let f = fields.as_ref().expect("fields kept");
        assert_eq!(
            f.kind
                .iter()
                .filter(|k| *k == "fluid" || *k == "band")
                .count() as f64,
            fluid
        );
        assert!(
            f.len() > fluid as usize,
            "extra nodes and ghosts are listed too"
        );
        for k in 0..f.len() {
            assert_eq!(f.error[k], f.p_num[k] - f.p_exact[k]);
        }
        assert!(!f.probes.arc_length.is_empty());
        assert!(
            f.probes.arc_length.windows(2).all(|w| w[0] <= w[1]),
            "probes in arc-length order"
        );
    }
    assert_eq!(
        results[1]
            .1
            .as_ref()
            .map(|f| f.kind.iter().any(|k| k == "band")),
        Some(true)
    );

    // Orders: none on the coarse grid, the error falls under refinement on the fine one.
    for (coarse, fine) in [(0, 2), (1, 3)] {
        assert!(records[coarse].order_l2.is_none() && records[coarse].order_linf.is_none());
        let o = records[fine].order_l2.expect("second grid of the series");
        let expected = (records[coarse].l2.unwrap() / records[fine].l2.unwrap()).ln() / 2f64.ln();
        assert!((o - expected).abs() < 1e-12);
        assert!(o > 0.0, "{}: order {o}", records[fine].label);
        assert_eq!(records[coarse].series_id, records[fine].series_id);
        assert_ne!(records[coarse].case_id, records[fine].case_id);
    }
    assert_ne!(records[0].series_id, records[1].series_id);

    let dir = scratch("end-to-end");
    let files = write_runs(&dir, &records).expect("outputs written");
    let csv = std::fs::read_to_string(&files.csv).expect("csv exists");
    let mut lines = csv.lines();
    let header = lines.next().expect("header");
    for col in [
        "case_id",
        "l2",
        "linf",
        "order_l2",
        "order_linf",
        "setup_s",
        "status",
        "diagnostics",
    ] {
        assert!(
            header.split(',').any(|h| h == col),
            "missing column {col} in {header}"
        );
    }
    assert_eq!(lines.count(), records.len());
    let back = read_runs(&files.parquet).expect("parquet reads back");
    assert_eq!(back, records, "parquet round trip is exact");
    let leftovers = entries(&dir, |n| n.ends_with(".tmp"));
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn cli_run_writes_the_default_tables_and_prints_the_summary() {
    use clap::Parser as _;
    let dir = scratch("cli-run");
    let text = box_manifest("[11, 21]", "", &methods(&[("vpm", "mps")]));
    let file = write(&dir, "m.toml", text);
    let out_dir = dir.join("out");
    let cli = bcbench::Cli::parse_from([
        "bcbench",
        "run",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--threads",
        "2",
        "-v",
    ]);
    let mut out = Vec::new();
    bcbench::execute(&cli, &mut out).expect("run succeeds");
    let text = String::from_utf8(out).unwrap();
    assert!(text.contains("box · mps-vpm"), "{text}");
    assert!(text.contains("global order"), "{text}");
    assert!(
        text.contains("unknowns=") && text.contains("multiplier="),
        "verbose diagnostics: {text}"
    );
    assert!(text.contains("2 runs: 2 ok, 0 failed, 0 skipped"), "{text}");
    assert!(out_dir.join("runs.csv").is_file() && out_dir.join("runs.parquet").is_file());

    let cli = bcbench::Cli::parse_from(["bcbench", "methods"]);
    let mut out = Vec::new();
    bcbench::execute(&cli, &mut out).expect("methods lists");
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.lines()
            .any(|l| l.starts_with("boundary") && l.contains("vpm")),
        "{text}"
    );
    // Every boundary treatment shows the layout it declares natural, with its source.
    let boundary: Vec<&str> = text.lines().filter(|l| l.starts_with("boundary")).collect();
    assert!(
        boundary
            .iter()
            .all(|l| l.contains("[natural layout: ") && l.contains("; source: ")),
        "{text}"
    );
    for (name, layout) in [
        ("mirror", "cell-centred"),
        ("adami", "cell-centred"),
        ("mdbc", "cell-centred"),
        ("ghost", "cell-centred"),
        ("vpm", "vertex-centred"),
        ("lrbp", "vertex-centred"),
    ] {
        let prefix = format!("boundary {name:<10}");
        assert!(
            boundary.iter().any(|l| l.starts_with(&prefix)
                && l.contains(&format!("[natural layout: {layout}; source: "))),
            "{name}: {text}"
        );
    }
    assert!(
        text.lines()
            .any(|l| l.starts_with("interior") && l.contains("mps")),
        "{text}"
    );
}

//! `bcbench compare` on real runs: a small version of experiments/convergence.toml run
//! twice, once with a plugin parameter changed; manifests that differ; damaged inputs;
//! gates; stored tags and `cache prune`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bcbench_harness::{RunRecord, read_runs};

use crate::common::{scratch, write};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bcbench"))
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// experiments/convergence.toml on the grids `n` (the real file, with its grids replaced),
/// with `ls_params` as the LS interior's parameters when given.
fn convergence(n: &str, ls_params: Option<&str>) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let real = std::fs::read_to_string(root.join("experiments/convergence.toml")).unwrap();
    let mut out: Vec<String> = Vec::new();
    for line in real.lines() {
        if line.starts_with("n = [") {
            out.push(format!("n = {n}"));
            continue;
        }
        out.push(line.to_string());
        if let Some(p) = ls_params
            && line == "interior = \"ls\""
        {
            out.push(format!("interior_params = {p}"));
        }
    }
    assert!(
        out.iter().any(|l| l == &format!("n = {n}")),
        "the grids line is replaced"
    );
    out.join("\n")
}

/// How many `[[method]]` entries the real convergence manifest has (every grid runs each).
fn methods() -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let real = std::fs::read_to_string(root.join("experiments/convergence.toml")).unwrap();
    real.lines().filter(|l| l.trim() == "[[method]]").count()
}

/// Runs `manifest` text into `dir/<out>` (cache `dir/cache`), with extra arguments.
fn run(dir: &Path, name: &str, manifest: &str, extra: &[&str]) -> Output {
    let file = write(dir, &format!("{name}.toml"), manifest);
    bin()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(dir.join(name))
        .args(["--threads", "2"])
        .args(extra)
        .output()
        .unwrap()
}

fn run_ok(dir: &Path, name: &str, manifest: &str, extra: &[&str]) -> PathBuf {
    let o = run(dir, name, manifest, extra);
    assert!(o.status.success(), "{o:?}");
    dir.join(name)
}

fn compare(args: &[&std::ffi::OsStr]) -> Output {
    bin().arg("compare").args(args).output().unwrap()
}

/// The error metrics of a record, by column name.
fn errors(r: &RunRecord) -> [(&'static str, Option<f64>); 5] {
    [
        ("l2", r.l2),
        ("linf", r.linf),
        ("boundary_l2", r.boundary_l2),
        ("boundary_linf", r.boundary_linf),
        ("grad_l2", r.grad_l2),
    ]
}

#[test]
fn a_changed_plugin_parameter_lists_every_changed_metric_and_a_gate_names_the_case() {
    let dir = scratch("compare-convergence");
    let grids = "[11, 21, 31]";
    let base = run_ok(&dir, "base", &convergence(grids, None), &[]);
    let new = run_ok(
        &dir,
        "new",
        &convergence(grids, Some("{ weight_power = 0 }")),
        &[],
    );
    let o = compare(&[base.as_os_str(), new.as_os_str()]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "no gates: status 0\n{out}\n{err}");

    // Every error that moved beyond round-off, found from the two tables directly, is listed
    // with its case and metric; no other error is.
    let b = read_runs(&base.join("runs.parquet")).unwrap();
    let n = read_runs(&new.join("runs.parquet")).unwrap();
    assert_eq!(b.len(), 3 * methods());
    let mut changed = 0;
    for (rb, rn) in b.iter().zip(&n) {
        assert_eq!((&rb.label, rb.n), (&rn.label, rn.n), "same case order");
        let case = format!(
            "convergence/box/{} n={} vertex-centred seed=0",
            rb.label,
            rb.n.unwrap()
        );
        for ((metric, vb), (_, vn)) in errors(rb).into_iter().zip(errors(rn)) {
            let moved = match (vb, vn) {
                (Some(x), Some(y)) => (y - x).abs() > 1e-9 * x.abs(),
                (x, y) => x.is_some() != y.is_some(),
            };
            let listed = out.lines().any(|l| {
                l.trim_start()
                    .strip_prefix(case.as_str())
                    .is_some_and(|rest| rest.split_whitespace().next() == Some(metric))
            });
            assert_eq!(
                moved, listed,
                "{case} {metric}: moved {moved}, listed {listed}\n{out}"
            );
            changed += usize::from(moved);
        }
    }
    assert!(changed > 0, "the LS weight changes some errors\n{out}");
    assert!(out.contains("changed inputs"), "{out}");
    assert!(out.contains("interior_params"), "{out}");
    assert!(out.contains("global orders per series"), "{out}");
    assert!(out.contains("summary: cases"), "{out}");
    assert!(
        !out.contains("manifest mismatch"),
        "the same cases on both sides\n{out}"
    );

    // A gate `l2 max_ratio 1.0` breaches and names the cases whose L2 rose.
    let gates = write(
        &dir,
        "gates.toml",
        "[[gate]]\nmetric = \"l2\"\nmax_ratio = 1.0\n",
    );
    let o = compare(&[
        base.as_os_str(),
        new.as_os_str(),
        "--gates".as_ref(),
        gates.as_os_str(),
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "a breach: status 1\n{out}\n{err}");
    assert!(err.contains("gate breaches"), "{err}");
    let rose: Vec<String> = b
        .iter()
        .zip(&n)
        .filter(|(rb, rn)| rn.l2.unwrap() > rb.l2.unwrap())
        .map(|(rb, _)| {
            format!(
                "convergence/box/{} n={} vertex-centred seed=0",
                rb.label,
                rb.n.unwrap()
            )
        })
        .collect();
    assert!(!rose.is_empty());
    let section = out.split("gate breaches").nth(1).unwrap();
    for case in &rose {
        assert!(section.contains(case.as_str()), "{case} is named\n{out}");
    }
    assert!(section.contains("l2 max_ratio 1 ("), "{out}");
    // The JSON says the same.
    let o = compare(&[
        base.as_os_str(),
        new.as_os_str(),
        "--gates".as_ref(),
        gates.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        json["gates"]["breaches"].as_array().unwrap().len(),
        rose.len()
    );
}

#[test]
fn a_different_manifest_lists_its_one_sided_cases_and_a_damaged_input_is_refused() {
    let dir = scratch("compare-mismatch");
    let base = run_ok(&dir, "base", &convergence("[11, 21]", None), &[]);
    let new = run_ok(&dir, "new", &convergence("[11, 21, 31]", None), &[]);
    let o = compare(&[
        base.as_os_str(),
        new.as_os_str(),
        "--format".as_ref(),
        "markdown".as_ref(),
    ]);
    let (out, err) = text(&o);
    assert_eq!(
        o.status.code(),
        Some(0),
        "a different manifest is not an error\n{err}"
    );
    assert!(
        out.contains(&format!(
            "manifest mismatch: experiment `convergence` has 0 cases in BASE only and {} in NEW only",
            methods()
        )),
        "{out}"
    );
    assert!(
        out.contains(&format!("## only in NEW ({} cases)", methods())),
        "{out}"
    );
    assert!(
        out.contains("| convergence/box/LS-LRBP n=31 vertex-centred seed=0 |"),
        "{out}"
    );
    // The same cases on both sides at the same code version: nothing changed.
    assert!(out.contains("values 0 regressed, 0 improved"), "{out}");

    // A damaged table is refused, naming the file.
    let parquet = base.join("runs.parquet");
    let mut bytes = std::fs::read(&parquet).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 0x40;
    std::fs::write(&parquet, &bytes).unwrap();
    let o = compare(&[base.as_os_str(), new.as_os_str()]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}\n{err}");
    assert!(err.contains(&parquet.display().to_string()), "{err}");
    assert!(err.contains("does not match outputs.json"), "{err}");
    // So is a damaged outputs.json, and a side that is not a run.
    write(&new, "outputs.json", "{ not json");
    let o = compare(&[new.as_os_str(), new.as_os_str()]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("outputs.json") && err.contains("not a valid outputs.json"),
        "{err}"
    );
    let o = compare(&[
        "no-such-run".as_ref(),
        "x".as_ref(),
        "--results".as_ref(),
        dir.as_os_str(),
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`no-such-run` is neither a run directory"),
        "{err}"
    );
}

#[test]
fn a_bad_gates_file_is_located() {
    let dir = scratch("compare-bad-gates");
    let gates = write(
        &dir,
        "gates.toml",
        "[[gate]]\nmetric = \"l2\"\nmax_ratio = \"big\"\n",
    );
    let o = compare(&[
        "a".as_ref(),
        "b".as_ref(),
        "--gates".as_ref(),
        gates.as_os_str(),
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("gates.toml:3:13: `gate[0].max_ratio`"),
        "{err}"
    );
}

#[test]
fn a_tagged_run_is_stored_compared_by_name_and_kept_by_cache_prune() {
    let dir = scratch("compare-tags");
    let manifest = convergence("[11, 21]", None);
    let results = dir.join("results");
    std::fs::create_dir_all(&results).unwrap();
    let base = run_ok(&results, "conv", &manifest, &["--tag", "v1"]);
    let tag = results.join("runs").join("v1");
    assert!(tag.join("tag.json").is_file());
    assert!(tag.join("convergence").join("runs.parquet").is_file());
    let info: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tag.join("tag.json")).unwrap()).unwrap();
    assert_eq!(info["tag"], "v1");
    assert_eq!(
        info["code_version"].as_str().unwrap(),
        bcbench::CODE_VERSION
    );
    assert!(info["host"].is_string());
    assert_eq!(info["runs"][0]["experiment"], "convergence");
    assert_eq!(info["runs"][0]["records"], 2 * methods());
    // No staging directory is left behind.
    let hidden = crate::common::entries(&results.join("runs"), |n| n.starts_with('.'));
    assert!(hidden.is_empty(), "{hidden:?}");

    // The same tag again is refused before any case runs; bad names are refused.
    let o = run(&results, "conv", &manifest, &["--tag", "v1"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("tag `v1` already exists"), "{err}");
    for bad in ["a/b", "..", "x\u{7}"] {
        let o = run(&results, "conv", &manifest, &["--tag", bad]);
        let (_, err) = text(&o);
        assert!(!o.status.success(), "{bad:?}");
        assert!(err.contains("a tag is 1 to 64 bytes"), "{bad:?}: {err}");
    }

    // Pruning the cache as if the code had moved on removes every entry but no tag; the tag
    // still compares, by name.
    let entries = |d: &Path| std::fs::read_dir(d).into_iter().flatten().flatten().count();
    assert!(entries(&results.join("cache")) > 0);
    let pruned =
        bcbench_harness::prune_cache(&results.join("cache"), "another code version").unwrap();
    assert!(pruned.removed > 0);
    // The tags directory holds no cache entry: pruning it is refused and touches nothing.
    let again = bcbench_harness::prune_cache(&results.join("runs"), "another code version");
    assert!(
        matches!(again, Err(bcbench_harness::PruneError::NotACache { .. })),
        "{again:?}"
    );
    let o = bin()
        .args(["cache", "prune", "--cache"])
        .arg(&results)
        .output()
        .unwrap();
    // The results directory is not a cache: refused, and the tag in it is untouched.
    assert!(
        !o.status.success()
            && String::from_utf8_lossy(&o.stderr).contains("not a bcbench result cache"),
        "{o:?}"
    );
    assert!(tag.join("convergence").join("runs.mcap").is_file());
    let o = compare(&[
        "v1".as_ref(),
        base.as_os_str(),
        "--results".as_ref(),
        results.as_os_str(),
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(
        out.contains(&format!(
            "BASE v1: convergence ({} records, code ",
            2 * methods()
        )),
        "{out}"
    );
    assert!(out.contains(", tag v1"), "{out}");
    assert!(out.contains("same code version"), "{out}");
    assert!(
        out.contains(&format!(
            "cases 0 regressed, 0 improved, {} unchanged",
            2 * methods()
        )),
        "{out}"
    );
}

#[test]
fn the_site_compares_the_two_newest_tags_and_links_the_page() {
    let dir = scratch("compare-site");
    let results = dir.join("results");
    std::fs::create_dir_all(&results).unwrap();
    let grids = "[11, 21]";
    run_ok(&results, "a", &convergence(grids, None), &["--tag", "v1"]);
    // One tag: nothing to compare.
    assert!(bcbench::site_comparison(&results, None).unwrap().is_none());
    let changed = convergence(grids, Some("{ weight_power = 0 }"));
    run_ok(&results, "b", &changed, &["--tag", "v2"]);
    // The newer (or, in the same second, the later by name) is NEW.
    let c = bcbench::site_comparison(&results, None).unwrap().unwrap();
    assert_eq!((c.base.name.as_str(), c.new.name.as_str()), ("v1", "v2"));
    let named = ["v2".to_string(), "v1".to_string()];
    let r = bcbench::site_comparison(&results, Some(&named))
        .unwrap()
        .unwrap();
    assert_eq!((r.base.name.as_str(), r.new.name.as_str()), ("v2", "v1"));
    assert!(c.summary.metrics.regressed + c.summary.metrics.improved > 0);

    let report = bcbench_report::Report {
        index: "INDEX".into(),
        pages_dir: "pages".into(),
        title: "R".into(),
        intro: vec![bcbench_report::Block::Text("summary\n".into())],
        parts: Vec::new(),
    };
    let site = dir.join("site");
    let files = bcbench_report::write_site(&report, &site, Some(&c)).unwrap();
    let page = site.join("compare.html");
    assert!(files.contains(&page));
    let html = std::fs::read_to_string(&page).unwrap();
    let index = std::fs::read_to_string(site.join("index.html")).unwrap();
    assert!(index.contains("href=\"compare.html\""), "{index}");
    // Both tags with their code versions and hosts, the summary, and a sortable table row
    // per changed metric.
    assert!(
        html.contains("<strong>v1</strong> against NEW <strong>v2</strong>"),
        "{html}"
    );
    let short = &bcbench::CODE_VERSION[..12];
    assert!(
        html.contains(&format!("code {short}, tag v1, host ")),
        "{html}"
    );
    assert!(html.contains(", tag v2, host "), "{html}");
    assert!(html.contains("summary: cases "), "{html}");
    assert!(html.contains("<table class=\"data\">"), "{html}");
    let changed_rows = c
        .cases
        .iter()
        .flat_map(|k| &k.metrics)
        .filter(|m| {
            matches!(
                m.change,
                bcbench_harness::Change::Regressed | bcbench_harness::Change::Improved
            )
        })
        .count();
    assert!(changed_rows > 0);
    let l2_rows = html.matches("<td>l2</td>").count();
    assert!(l2_rows > 0 && l2_rows <= changed_rows, "{html}");
    assert!(
        html.contains("<th data-type=\"text\">new/base</th>"),
        "{html}"
    );

    // Without a comparison, no page and no link.
    bcbench_report::write_site(&report, &site, None).unwrap();
    assert!(!page.exists());
    let index = std::fs::read_to_string(site.join("index.html")).unwrap();
    assert!(!index.contains("compare.html"), "{index}");
}

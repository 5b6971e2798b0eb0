//! Sharded runs merged back: equal to a single run apart from timing and host fields, and
//! readable by the paper's report; shards written as sets, and what a merge refuses.

use std::path::{Path, PathBuf};

use bcbench::{EXPERIMENTS, REVIEWER_EXPERIMENTS, ReproduceOptions, STUDIES};
use bcbench_harness::{
    LOCK_FILE, LoggedRun, Manifest, OUTPUTS_FILE, OutputSet, RUN_FILES, Registry, RunRecord,
    SHARD_FILE, Shard, Store, check_results, host_name, merge_shards, read_log, read_runs,
    run_experiment, run_shard, verify_output_set,
};

use crate::common::{registry, scratch};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn assert_same_runs(merged: &[LoggedRun], single: &[LoggedRun]) {
    assert_eq!(merged.len(), single.len());
    for (k, ((a, fa), (b, fb))) in merged.iter().zip(single).enumerate() {
        assert_eq!(a.comparable(), b.comparable(), "run {k}");
        assert_eq!(format!("{fa:?}"), format!("{fb:?}"), "fields of run {k}");
    }
}

#[test]
fn three_shards_of_polygon_mixed_merge_into_the_single_run() {
    let dir = scratch("shard-polygon");
    let registry = registry();
    let manifest =
        Manifest::load(&root().join("experiments/polygon-mixed.toml"), &registry).unwrap();
    let shards: Vec<PathBuf> = (1..=3)
        .map(|index| {
            let out = dir.join(format!("shard-{index}"));
            let shard = Shard { index, count: 3 };
            rayon::ThreadPoolBuilder::new()
                .num_threads(2)
                .build()
                .unwrap()
                .install(|| run_shard(&manifest, &registry, &out, None, None, shard))
                .unwrap();
            out
        })
        .collect();
    let (single, _) =
        run_experiment(&manifest, &registry, &dir.join("single"), None, None).unwrap();
    assert_eq!(single.len(), 48);
    // Given in another order, and one twice: the merge follows the manifest and keeps one copy.
    let given = [
        shards[2].clone(),
        shards[0].clone(),
        shards[1].clone(),
        shards[0].clone(),
    ];
    let report = merge_shards(&given, &dir.join("merged"), false).unwrap();
    assert_eq!((report.merged, report.total), (48, 48));
    assert!(report.duplicates > 0);
    let merged = read_log(&dir.join("merged/runs.mcap")).unwrap();
    assert_same_runs(&merged, &single);
    // The orders come from whole series, though each shard held only part of them.
    let parts: Vec<Vec<LoggedRun>> = shards
        .iter()
        .map(|s| read_log(&s.join("runs.mcap")).unwrap())
        .collect();
    assert!(parts.iter().all(|p| p.len() < 48 && !p.is_empty()));
    let orders = merged.iter().filter(|r| r.0.order_l2.is_some()).count();
    assert_eq!(
        orders,
        single.iter().filter(|r| r.0.order_l2.is_some()).count()
    );
    let table = read_runs(&dir.join("merged/runs.parquet")).unwrap();
    let records: Vec<RunRecord> = single.iter().map(|r| r.0.clone()).collect();
    assert_eq!(
        table.iter().map(RunRecord::comparable).collect::<Vec<_>>(),
        records
            .iter()
            .map(RunRecord::comparable)
            .collect::<Vec<_>>()
    );
    let csv = std::fs::read_to_string(dir.join("merged/runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 49);
}

#[test]
fn report_and_reproduce_read_merged_directories() {
    let dir = scratch("shard-report");
    let registry = registry();
    let options = ReproduceOptions {
        // Tiny versions of the paper's three experiments, in a few seconds.
        experiments: root().join("tests/data/tiny"),
        results: dir.join("results"),
        reference: root().join("reference"),
        paper: dir.join("paper"),
        cache: true,
        threads: Some(2),
        tag: None,
        html: false,
        compare: None,
        profile: bcbench_harness::Profile::FULL,
    };
    // Each experiment in two shards sharing results/cache, merged into results/<name>; the
    // reviewer's studies where the tiny set has them.
    let store = Store::new(options.results.join("cache"));
    let path = |name: &str| options.experiments.join(format!("{name}.toml"));
    for name in EXPERIMENTS.iter().chain(&STUDIES).chain(
        REVIEWER_EXPERIMENTS
            .iter()
            .filter(|name| path(name).is_file()),
    ) {
        let manifest = Manifest::load(&path(name), &registry).unwrap();
        let shards: Vec<PathBuf> = (1..=2)
            .map(|index| {
                let out = dir.join("shards").join(name).join(index.to_string());
                let shard = Shard { index, count: 2 };
                run_shard(&manifest, &registry, &out, Some(&store), None, shard).unwrap();
                out
            })
            .collect();
        merge_shards(&shards, &options.results.join(name), false).unwrap();
    }
    let mut out = Vec::new();
    bcbench::report(&options, &registry, &mut out).unwrap();
    let merged_report = bcbench::read_report(&options.paper);
    assert!(merged_report.contains("1. Convergence on the Neumann box"));

    // The shards filled the cache: reproduce computes nothing and writes the same report.
    bcbench::assert_cached_rerun(&options, &registry, &merged_report);
}

/// A small manifest (VPM/MPS, three grids) in `dir`, parsed with `registry`.
fn small(dir: &Path, registry: &Registry) -> (PathBuf, Manifest) {
    let path = crate::set_faults::tiny_manifest(dir, "sets", "[7, 9, 11]");
    let manifest = Manifest::load(&path, registry).unwrap();
    (path, manifest)
}

/// A scratch directory `name` with `experiments/sets.toml` ([`small`]): the directory, the
/// experiments directory, the manifest's path and the manifest.
fn experiments_dir(name: &str, registry: &Registry) -> (PathBuf, PathBuf, PathBuf, Manifest) {
    let dir = scratch(name);
    let experiments = dir.join("experiments");
    std::fs::create_dir_all(&experiments).unwrap();
    let (path, manifest) = small(&experiments, registry);
    (dir, experiments, path, manifest)
}

/// Shard `k` of 2 of `manifest` into `dir/shard-k`.
fn shard_of(manifest: &Manifest, registry: &Registry, dir: &Path, k: usize) -> PathBuf {
    let out = dir.join(format!("shard-{k}"));
    let shard = Shard { index: k, count: 2 };
    run_shard(manifest, registry, &out, None, None, shard).unwrap();
    out
}

/// Edits `dir/shard.json` with `edit` and updates its entry in `outputs.json`, as a forger
/// would, so that only the plan's own checks can catch it.
fn forge(dir: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let file = dir.join(SHARD_FILE);
    let mut plan: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
    edit(&mut plan);
    let bytes = serde_json::to_vec_pretty(&plan).unwrap();
    std::fs::write(&file, &bytes).unwrap();
    let outputs = dir.join(OUTPUTS_FILE);
    let mut set: OutputSet = serde_json::from_slice(&std::fs::read(&outputs).unwrap()).unwrap();
    let entry = set.files.iter_mut().find(|f| f.file == SHARD_FILE).unwrap();
    entry.sha256 = bcbench_harness::sha256_hex(&bytes);
    entry.bytes = bytes.len() as u64;
    std::fs::write(&outputs, serde_json::to_vec_pretty(&set).unwrap()).unwrap();
}

/// A registry of VPM and MPS only, of the code version `version`.
fn registry_of(version: &str) -> Registry {
    let mut r = Registry::new(version);
    r.add_boundary::<bcbench_vpm::Vpm>().unwrap();
    r.add_interior::<bcbench_mps::Mps>().unwrap();
    r
}

#[test]
fn a_shard_is_written_as_a_set_and_refuses_a_locked_directory_before_computing() {
    let dir = scratch("shard-set");
    let registry = registry();
    let (path, manifest) = small(&dir, &registry);
    let out = shard_of(&manifest, &registry, &dir, 1);
    let set = verify_output_set(&out).unwrap().expect("outputs.json");
    let listed: Vec<&str> = set.files.iter().map(|f| f.file.as_str()).collect();
    assert_eq!(listed, [RUN_FILES.as_slice(), &[SHARD_FILE]].concat());
    // A shard into a directory another run holds (a live pid on this host: this test's) is
    // refused at once, naming the holder, and computes nothing.
    std::fs::write(
        out.join(LOCK_FILE),
        format!("pid={}\nhost={}\n", std::process::id(), host_name()),
    )
    .unwrap();
    let dead = 4_194_304 + 29;
    let tmp = out.join(format!(".runs.csv.{dead}.1.tmp"));
    std::fs::write(&tmp, b"half").unwrap();
    let cache = dir.join("cache");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_bcbench"))
        .args(["run", path.to_str().unwrap(), "--shard", "2/2", "--cache"])
        .arg(&cache)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("in use by another run")
            && stderr.contains(&format!("pid {}", std::process::id())),
        "{stderr}"
    );
    assert!(!cache.exists(), "nothing was computed");
    // Once free, the next shard there removes the dead temporary.
    std::fs::remove_file(out.join(LOCK_FILE)).unwrap();
    run_shard(
        &manifest,
        &registry,
        &out,
        None,
        None,
        Shard { index: 2, count: 2 },
    )
    .unwrap();
    assert!(!tmp.exists());
}

#[test]
fn too_many_shards_are_refused_with_the_cap_not_an_allocation() {
    let dir = scratch("shard-cap");
    let (path, _) = small(&dir, &registry());
    for (spec, what) in [
        ("1/1000000000", "N `1000000000` is too large"),
        ("1/184467440737095516160", "is too large"),
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_bcbench"))
            .args(["run", path.to_str().unwrap(), "--no-cache", "--shard", spec])
            .arg("--out")
            .arg(dir.join("out"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{spec}: {stderr}");
        assert!(
            stderr.contains(what) && stderr.contains("100000"),
            "{stderr}"
        );
    }
}

#[test]
fn merge_refuses_invalid_or_forged_shard_plans_naming_what_is_wrong() {
    let dir = scratch("shard-forged");
    let registry = registry();
    let (_, manifest) = small(&dir, &registry);
    let good = shard_of(&manifest, &registry, &dir, 1);
    let other = shard_of(&manifest, &registry, &dir, 2);
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit); 5] = [
        ("`shard` = 5, `shards` = 0", |p| {
            p["shard"] = 5.into();
            p["shards"] = 0.into();
        }),
        ("`shard` = 3, `shards` = 2", |p| p["shard"] = 3.into()),
        ("`shards` = 1000000", |p| p["shards"] = 1_000_000.into()),
        ("hashes to", |p| p["plan_hash"] = "0".repeat(64).into()),
        ("`cases` lists", |p| {
            p["cases"] = serde_json::json!([0, 1, 2])
        }),
    ];
    for (k, (message, edit)) in cases.into_iter().enumerate() {
        let copy = dir.join(format!("forged-{k}"));
        std::fs::create_dir_all(&copy).unwrap();
        for f in std::fs::read_dir(&good).unwrap().flatten() {
            std::fs::copy(f.path(), copy.join(f.file_name())).unwrap();
        }
        forge(&copy, edit);
        let out = dir.join(format!("merged-{k}"));
        let e = merge_shards(&[copy, other.clone()], &out, false)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(message) && e.contains(SHARD_FILE),
            "{message}: {e}"
        );
        assert!(!out.join("runs.mcap").exists());
    }
}

#[cfg(unix)]
#[test]
fn a_shard_plan_that_is_a_device_is_refused_without_reading_it() {
    let dir = scratch("shard-device");
    let registry = registry();
    let (_, manifest) = small(&dir, &registry);
    let shard = shard_of(&manifest, &registry, &dir, 1);
    std::fs::remove_file(shard.join(SHARD_FILE)).unwrap();
    std::os::unix::fs::symlink("/dev/zero", shard.join(SHARD_FILE)).unwrap();
    let e = merge_shards(&[shard], &dir.join("m"), true)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("shard.json") && e.contains("not a regular file"),
        "{e}"
    );
}

#[test]
fn merge_refuses_shards_of_another_code_version_and_its_own_input_as_output() {
    let dir = scratch("shard-version");
    let (_, manifest) = small(&dir, &registry_of("version-a"));
    let a = shard_of(&manifest, &registry_of("version-a"), &dir, 1);
    let b = dir.join("b");
    let s = Shard { index: 2, count: 2 };
    run_shard(&manifest, &registry_of("version-b"), &b, None, None, s).unwrap();
    let e = merge_shards(&[a.clone(), b.clone()], &dir.join("m"), false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`version-b`") && e.contains("`version-a`") && e.contains("code version"),
        "{e}"
    );
    // OUT is one of the inputs: refused before anything is written, the shard unchanged.
    let before = std::fs::read(a.join("runs.mcap")).unwrap();
    let e = merge_shards(std::slice::from_ref(&a), &a, true)
        .unwrap_err()
        .to_string();
    assert!(e.contains("is also given as the shard directory"), "{e}");
    assert_eq!(std::fs::read(a.join("runs.mcap")).unwrap(), before);
    assert!(verify_output_set(&a).unwrap().is_some());
}

#[test]
fn a_partial_merge_is_marked_and_inspect_and_report_say_so() {
    let registry = registry();
    let (dir, experiments, _, manifest) = experiments_dir("shard-partial", &registry);
    let shard = shard_of(&manifest, &registry, &dir, 1);
    let results = dir.join("results");
    let merged = results.join("sets");
    let report = merge_shards(&[shard], &merged, true).unwrap();
    assert!(!report.missing.is_empty());
    let set = verify_output_set(&merged).unwrap().unwrap();
    let partial = set.partial.expect("marked partial");
    assert_eq!((partial.missing, partial.total), (report.missing.len(), 3));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_bcbench"))
        .arg("inspect")
        .arg(merged.join("runs.mcap"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && stdout.contains("partial merge") && stdout.contains("of the 3 cases"),
        "{o:?}"
    );
    let warnings = check_results(&experiments, &results, &["sets"], &registry).unwrap();
    assert!(
        warnings.iter().any(|w| w.contains("partial merge")),
        "{warnings:?}"
    );
}

#[test]
fn a_log_of_a_changed_manifest_is_refused_naming_both_hashes() {
    let registry = registry();
    let (dir, experiments, path, manifest) = experiments_dir("shard-bound", &registry);
    let results = dir.join("results");
    run_experiment(&manifest, &registry, &results.join("sets"), None, None).unwrap();
    assert!(
        check_results(&experiments, &results, &["sets"], &registry)
            .unwrap()
            .is_empty()
    );
    // Comments and formatting do not change the manifest hash.
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, format!("# a comment\n{text}")).unwrap();
    assert!(
        check_results(&experiments, &results, &["sets"], &registry)
            .unwrap()
            .is_empty()
    );
    // Runs of another code version: a warning naming both.
    let warnings = check_results(&experiments, &results, &["sets"], &registry_of("older")).unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("`older`") && w.contains(registry.code_version())),
        "{warnings:?}"
    );
    // The manifest changed after the run (noise, as in a modified irregular.toml): refused.
    std::fs::write(
        &path,
        text.replace("n = [7, 9, 11]", "n = [7, 9, 11]\nnoise = 0.1"),
    )
    .unwrap();
    let e = check_results(&experiments, &results, &["sets"], &registry)
        .unwrap_err()
        .to_string();
    let set = verify_output_set(&results.join("sets")).unwrap().unwrap();
    assert!(
        e.contains(&set.manifest_hash)
            && e.contains("now has manifest hash")
            && e.contains("sets.toml"),
        "{e}"
    );
}

#[test]
fn runs_of_the_ci_profile_are_bound_to_their_manifest_with_a_warning() {
    let registry = registry();
    let (dir, experiments, path, _) = experiments_dir("shard-profile", &registry);
    // Five grids: the ci profile keeps the four coarsest.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("n = [7, 9, 11]", "n = [7, 9, 11, 13, 15]");
    std::fs::write(&path, &text).unwrap();
    let manifest = Manifest::load(&path, &registry).unwrap();
    let results = dir.join("results");
    let ci = manifest.profiled(&bcbench_harness::Profile::CI);
    assert_eq!(ci.resolutions.len(), 4);
    run_experiment(&ci, &registry, &results.join("sets"), None, None).unwrap();
    let warnings = check_results(&experiments, &results, &["sets"], &registry).unwrap();
    assert!(
        warnings.iter().any(|w| w.contains("profile ci")),
        "{warnings:?}"
    );
    // Three of the five grids are no profile of the manifest: refused.
    let mut three = manifest.clone();
    three.resolutions.truncate(3);
    run_experiment(&three, &registry, &results.join("sets"), None, None).unwrap();
    let e = check_results(&experiments, &results, &["sets"], &registry)
        .unwrap_err()
        .to_string();
    assert!(e.contains("now has manifest hash"), "{e}");
}

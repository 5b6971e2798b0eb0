//! Sharded runs merged back: equal to a single run apart from timing and host fields, and
//! readable by the paper's report.

use std::path::{Path, PathBuf};

use bcbench::{EXPERIMENTS, REVIEWER_EXPERIMENTS, ReproduceOptions, STUDIES};
use bcbench_harness::{
    LoggedRun, Manifest, RunRecord, Shard, Store, merge_shards, read_log, read_runs,
    run_experiment, run_shard,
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
        html: false,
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

//! Merging shard outputs ([`crate::run_shard`]) into one output directory, equal to a
//! single-machine run of the same manifest apart from timings and host fields.
//!
//! Each shard directory holds `runs.mcap` (records and point fields) and
//! [`crate::SHARD_FILE`] (the manifest's plan and which cases the shard ran). All shards must
//! share one plan. Records are put in plan order (the manifest's case order); a case delivered
//! by several shards (a rerun task, overlapping directories) is kept once, from the first
//! directory given that has it. The orders `order_l2` / `order_linf` are recomputed over the
//! merged records ([`crate::fill_orders`]), since a shard may hold part of a series.
//!
//! Entry point: [`merge_shards`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::{
    LoggedRun, PlanEntry, RunRecord, SHARD_FILE, SHARD_FORMAT, ShardInfo, decode_log,
    decode_metadata, fill_orders,
};

/// Why shard outputs cannot be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// No shard directory was given.
    #[error("no shard directory given: name one or more directories written by `run --shard`")]
    NoShards,
    /// A file of a shard cannot be read.
    #[error("{}: {message}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A shard's plan is not the first shard's.
    #[error(
        "{}: {message}: shards of one merge must come from the same manifest and code version",
        dir.display()
    )]
    OtherPlan {
        /// The shard directory.
        dir: PathBuf,
        /// Its plan and the first shard's.
        message: String,
    },
    /// A shard's log does not match its plan file.
    #[error("{}: {message}", dir.display())]
    Inconsistent {
        /// The shard directory.
        dir: PathBuf,
        /// What does not match.
        message: String,
    },
    /// Some cases were delivered by no shard (and missing cases are not allowed).
    #[error(
        "{} of {total} cases were delivered by no shard (rerun their shards, or pass \
         --allow-missing for a partial merge):\n  {}",
        missing.len(),
        missing.iter().map(PlanEntry::describe).collect::<Vec<_>>().join("\n  ")
    )]
    Missing {
        /// The cases no shard delivered, in plan order.
        missing: Vec<PlanEntry>,
        /// Cases of the plan.
        total: usize,
    },
    /// The merged output cannot be written.
    #[error("{}: {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// What [`merge_shards`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    /// Experiment name.
    pub experiment: String,
    /// Cases of the plan.
    pub total: usize,
    /// Records written.
    pub merged: usize,
    /// Records dropped because an earlier shard had delivered the same case.
    pub duplicates: usize,
    /// Cases no shard delivered (empty unless missing cases were allowed).
    pub missing: Vec<PlanEntry>,
    /// The shards read, as `K/N` per directory.
    pub shards: Vec<(PathBuf, String)>,
}

/// One shard read back.
struct ShardOutput {
    dir: PathBuf,
    info: ShardInfo,
    runs: Vec<LoggedRun>,
    code_version: String,
}

fn read_shard(dir: &Path) -> Result<ShardOutput, MergeError> {
    let read = |path: PathBuf| -> Result<Vec<u8>, MergeError> {
        std::fs::read(&path).map_err(|e| MergeError::Read {
            message: if e.kind() == std::io::ErrorKind::NotFound {
                "not found: is this a directory written by `run --shard`?".to_string()
            } else {
                e.to_string()
            },
            path,
        })
    };
    let plan_file = dir.join(SHARD_FILE);
    let info: ShardInfo =
        serde_json::from_slice(&read(plan_file.clone())?).map_err(|e| MergeError::Read {
            path: plan_file.clone(),
            message: format!("not a shard plan: {e}"),
        })?;
    if info.format != SHARD_FORMAT {
        return Err(MergeError::Read {
            path: plan_file,
            message: format!(
                "plan format {} is not the supported {SHARD_FORMAT}",
                info.format
            ),
        });
    }
    let log = dir.join("runs.mcap");
    let bytes = read(log.clone())?;
    let runs = decode_log(&bytes).map_err(|e| MergeError::Read {
        path: log.clone(),
        message: e.to_string(),
    })?;
    let code_version = decode_metadata(&bytes)
        .map_err(|e| MergeError::Read {
            path: log.clone(),
            message: e.to_string(),
        })?
        .remove("source_hash")
        .unwrap_or_default();
    let inconsistent = |message: String| MergeError::Inconsistent {
        dir: dir.to_path_buf(),
        message,
    };
    if runs.len() != info.cases.len() {
        return Err(inconsistent(format!(
            "runs.mcap has {} runs but {SHARD_FILE} lists {} cases",
            runs.len(),
            info.cases.len()
        )));
    }
    for (k, (&i, (record, _))) in info.cases.iter().zip(&runs).enumerate() {
        let Some(entry) = info.plan.get(i) else {
            return Err(inconsistent(format!(
                "{SHARD_FILE} lists case {i}, beyond its plan of {}",
                info.plan.len()
            )));
        };
        if entry.case_id != record.case_id {
            return Err(inconsistent(format!(
                "run {k} of runs.mcap is case {} but {SHARD_FILE} says {}",
                record.case_id, entry.case_id
            )));
        }
    }
    Ok(ShardOutput {
        dir: dir.to_path_buf(),
        info,
        runs,
        code_version,
    })
}

/// Merges the shard directories `dirs` into `out/runs.csv`, `out/runs.parquet` and
/// `out/runs.mcap`. Fails with [`MergeError::Missing`], writing nothing, if some case of the
/// plan is in no shard, unless `allow_missing` is set: then the cases present are written
/// and the report lists the missing ones.
pub fn merge_shards(
    dirs: &[PathBuf],
    out: &Path,
    allow_missing: bool,
) -> Result<MergeReport, MergeError> {
    let shards: Vec<ShardOutput> = dirs
        .iter()
        .map(|d| read_shard(d))
        .collect::<Result<_, _>>()?;
    let Some(first) = shards.first() else {
        return Err(MergeError::NoShards);
    };
    for s in &shards[1..] {
        if s.info.plan_hash != first.info.plan_hash || s.info.experiment != first.info.experiment {
            return Err(MergeError::OtherPlan {
                dir: s.dir.clone(),
                message: format!(
                    "a shard of another plan (experiment `{}`, plan {}) than {} \
                     (experiment `{}`, plan {})",
                    s.info.experiment,
                    s.info.plan_hash,
                    first.dir.display(),
                    first.info.experiment,
                    first.info.plan_hash
                ),
            });
        }
    }
    let plan = first.info.plan.clone();
    let code_version = first.code_version.clone();
    let experiment = first.info.experiment.clone();
    let report_shards = shards
        .iter()
        .map(|s| (s.dir.clone(), s.info.shard.to_string()))
        .collect();
    let mut by_index: BTreeMap<usize, LoggedRun> = BTreeMap::new();
    let mut duplicates = 0;
    for s in shards {
        for (i, run) in s.info.cases.into_iter().zip(s.runs) {
            match by_index.entry(i) {
                std::collections::btree_map::Entry::Occupied(_) => duplicates += 1,
                std::collections::btree_map::Entry::Vacant(e) => {
                    e.insert(run);
                }
            }
        }
    }
    let missing: Vec<PlanEntry> = plan
        .iter()
        .enumerate()
        .filter(|(i, _)| !by_index.contains_key(i))
        .map(|(_, e)| e.clone())
        .collect();
    if !missing.is_empty() && !allow_missing {
        return Err(MergeError::Missing {
            missing,
            total: plan.len(),
        });
    }
    let (mut records, fields): (Vec<RunRecord>, Vec<_>) = by_index.into_values().unzip();
    fill_orders(&mut records);
    let runs: Vec<LoggedRun> = records.into_iter().zip(fields).collect();
    // The same writer as a single run: a locked directory, outputs.json written last.
    let write_error = |message: String| MergeError::Write {
        path: out.to_path_buf(),
        message,
    };
    let dir = crate::OutputDir::open(out).map_err(|e| write_error(e.to_string()))?;
    dir.write_set(&runs, &code_version, &experiment)
        .map_err(|e| write_error(e.to_string()))?;
    Ok(MergeReport {
        experiment,
        total: plan.len(),
        merged: runs.len(),
        duplicates,
        missing,
        shards: report_shards,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Manifest, Shard, read_log, run_experiment, run_shard, test_registry};

    const MANIFEST: &str = include_str!("../tests/data/merge.toml");

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bcbench-merge-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn shards(root: &Path, count: usize) -> (Manifest, Vec<PathBuf>) {
        let registry = test_registry();
        let m = Manifest::parse(Path::new("merge.toml"), MANIFEST, &registry).unwrap();
        let dirs: Vec<PathBuf> = (1..=count)
            .map(|index| {
                let dir = root.join(format!("shard-{index}"));
                run_shard(&m, &registry, &dir, None, None, Shard { index, count }).unwrap();
                dir
            })
            .collect();
        (m, dirs)
    }

    #[test]
    fn merged_shards_equal_a_single_run_and_duplicates_are_dropped() {
        let root = scratch("equal");
        let registry = test_registry();
        let (m, dirs) = shards(&root, 3);
        let (single, _) = run_experiment(&m, &registry, &root.join("single"), None, None).unwrap();
        // Every shard dir twice: the second copies are duplicates.
        let mut twice = dirs.clone();
        twice.extend(dirs.iter().rev().cloned());
        let report = merge_shards(&twice, &root.join("merged"), false).unwrap();
        assert_eq!((report.total, report.merged), (6, 6));
        assert_eq!(report.duplicates, 6);
        assert!(report.missing.is_empty());
        let merged = read_log(&root.join("merged/runs.mcap")).unwrap();
        assert_eq!(merged.len(), single.len());
        for ((a, fa), (b, fb)) in merged.iter().zip(&single) {
            assert_eq!(a.comparable(), b.comparable());
            assert_eq!(format!("{fa:?}"), format!("{fb:?}"));
        }
        // The orders span shards: the finer grids of each series have them.
        assert_eq!(merged.iter().filter(|r| r.0.order_l2.is_some()).count(), 4);
        let table = crate::read_runs(&root.join("merged/runs.parquet")).unwrap();
        assert_eq!(table.len(), 6);
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn concurrent_shards_share_one_cache() {
        let root = scratch("cache");
        let registry = test_registry();
        let m = Manifest::parse(Path::new("merge.toml"), MANIFEST, &registry).unwrap();
        let store = crate::Store::new(root.join("cache"));
        let shard = |index| {
            let dir = root.join(format!("shard-{index}"));
            let s = Shard { index, count: 2 };
            run_shard(&m, &registry, &dir, Some(&store), None, s).unwrap();
            dir
        };
        // Both shards write entries into the same cache directories at the same time.
        let (a, b) = rayon::join(|| shard(1), || shard(2));
        let report = merge_shards(&[a, b], &root.join("merged"), false).unwrap();
        assert_eq!(report.merged, 6);
        // Every entry is whole: a single run reads all of them back.
        let (single, stats) =
            run_experiment(&m, &registry, &root.join("single"), Some(&store), None).unwrap();
        assert_eq!((stats.hits, stats.computed), (6, 0), "{:?}", stats.warnings);
        let merged = read_log(&root.join("merged/runs.mcap")).unwrap();
        for ((a, _), (b, _)) in merged.iter().zip(&single) {
            assert_eq!(a.comparable(), b.comparable());
        }
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn missing_cases_are_an_error_unless_allowed() {
        let root = scratch("missing");
        let (_, dirs) = shards(&root, 3);
        let partial = &dirs[..2];
        let err = merge_shards(partial, &root.join("merged"), false).unwrap_err();
        let MergeError::Missing { missing, total } = &err else {
            panic!("expected missing cases, got {err}");
        };
        assert_eq!(*total, 6);
        assert!(!missing.is_empty());
        let text = err.to_string();
        assert!(
            text.contains("--allow-missing") && text.contains("box"),
            "{text}"
        );
        assert!(!root.join("merged/runs.mcap").exists(), "nothing written");

        let report = merge_shards(partial, &root.join("merged"), true).unwrap();
        assert_eq!(report.merged + report.missing.len(), 6);
        let merged = read_log(&root.join("merged/runs.mcap")).unwrap();
        assert_eq!(merged.len(), report.merged);
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn shards_of_another_plan_and_non_shard_dirs_are_refused() {
        let root = scratch("other");
        let (_, dirs) = shards(&root, 2);
        let registry = test_registry();
        let other = Manifest::parse(
            Path::new("other.toml"),
            &MANIFEST.replace("n = [9, 11, 13]", "n = [9, 11]"),
            &registry,
        )
        .unwrap();
        let odir = root.join("other");
        run_shard(
            &other,
            &registry,
            &odir,
            None,
            None,
            Shard { index: 1, count: 2 },
        )
        .unwrap();
        let err = merge_shards(&[dirs[0].clone(), odir], &root.join("m"), false).unwrap_err();
        assert!(matches!(err, MergeError::OtherPlan { .. }), "{err}");
        let err = merge_shards(&[root.join("nowhere")], &root.join("m"), false).unwrap_err();
        assert!(err.to_string().contains("run --shard"), "{err}");
        assert!(matches!(
            merge_shards(&[], &root.join("m"), false),
            Err(MergeError::NoShards)
        ));
        let _ = std::fs::remove_dir_all(&root);
    }
}

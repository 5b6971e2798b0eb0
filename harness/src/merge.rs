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
//! Every shard is checked before anything is merged: its set (`outputs.json`), its plan's
//! values (shard numbers, the plan hash recomputed from the plan, its cases recomputed from
//! the plan's costs), its log against its plan, and its plan and code version against the
//! first shard's. The output is written by the writer of a single run ([`crate::OutputDir`]);
//! a merge with missing cases (`--allow-missing`) is marked partial in its `outputs.json`.
//!
//! Entry point: [`merge_shards`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::{
    InputKind, LOCK_FILE, LoggedRun, MAX_SHARDS, OUTPUTS_FILE, Partial, PlanEntry, RunRecord,
    SHARD_FILE, SHARD_FORMAT, SetInfo, Shard, ShardInfo, assign_shards, decode_log,
    decode_metadata, fill_orders, plan_hash, read_input, verify_output_set,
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
    /// The code version of the shards' runs.
    pub code_version: String,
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
    /// What was noticed: a stale lock taken over, temporaries of killed shards removed.
    pub warnings: Vec<String>,
}

/// One shard read back.
struct ShardOutput {
    dir: PathBuf,
    info: ShardInfo,
    runs: Vec<LoggedRun>,
}

fn read_shard(dir: &Path, warnings: &mut Vec<String>) -> Result<ShardOutput, MergeError> {
    let read_error = |path: &Path, message: String| MergeError::Read {
        path: path.to_path_buf(),
        message,
    };
    let inconsistent = |message: String| MergeError::Inconsistent {
        dir: dir.to_path_buf(),
        message,
    };
    let plan_file = dir.join(SHARD_FILE);
    if !plan_file.exists() {
        return Err(read_error(
            &plan_file,
            "not found: is this a directory written by `run --shard`?".into(),
        ));
    }
    // A shard still being written is not merged; one that was killed leaves temporaries.
    if let Some((pid, host)) = live_holder(dir) {
        return Err(inconsistent(format!(
            "is still being written (pid {pid} on host `{host}` holds its lock {LOCK_FILE}); \
             wait for that shard to finish"
        )));
    }
    let removed = crate::clean_dead_temporaries(dir);
    if removed > 0 {
        warnings.push(format!(
            "{}: removed {removed} temporary file(s) left by a shard that was killed",
            dir.display()
        ));
    }
    // The shard's files are one set: outputs.json lists them, shard.json among them.
    let set = verify_output_set(dir).map_err(|e| inconsistent(e.to_string()))?;
    let Some(set) = set.filter(|s| s.files.iter().any(|f| f.file == SHARD_FILE)) else {
        return Err(inconsistent(format!(
            "{OUTPUTS_FILE} does not list {SHARD_FILE}: the shard did not finish, or was not \
             written by `run --shard` of this version; rerun the shard"
        )));
    };
    let bytes = read_input(&plan_file, InputKind::SHARD_INFO)
        .map_err(|e| read_error(&plan_file, e.to_string()))?;
    let info: ShardInfo = serde_json::from_slice(&bytes)
        .map_err(|e| read_error(&plan_file, format!("not a shard plan: {e}")))?;
    validate(&info).map_err(|m| read_error(&plan_file, m))?;
    let log = dir.join("runs.mcap");
    let bytes =
        read_input(&log, InputKind::RUN_LOG).map_err(|e| read_error(&log, e.to_string()))?;
    let runs = decode_log(&bytes).map_err(|e| read_error(&log, e.to_string()))?;
    let meta = decode_metadata(&bytes).map_err(|e| read_error(&log, e.to_string()))?;
    let code_version = meta.get("source_hash").map_or("(none)", String::as_str);
    for (what, found, expected) in [
        ("code version", code_version, info.code_version.as_str()),
        (
            "code version",
            set.source_hash.as_str(),
            info.code_version.as_str(),
        ),
        (
            "experiment",
            set.experiment.as_str(),
            info.experiment.as_str(),
        ),
        (
            "manifest hash",
            set.manifest_hash.as_str(),
            info.manifest_hash().as_str(),
        ),
    ] {
        if found != expected {
            return Err(inconsistent(format!(
                "its runs say {what} `{found}` but {SHARD_FILE} says `{expected}`: the \
                 shard's files come from different runs; rerun the shard"
            )));
        }
    }
    if runs.len() != info.cases.len() {
        return Err(inconsistent(format!(
            "runs.mcap has {} runs but {SHARD_FILE} lists {} cases",
            runs.len(),
            info.cases.len()
        )));
    }
    for (k, (&i, (record, _))) in info.cases.iter().zip(&runs).enumerate() {
        let entry = &info.plan[i];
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
    })
}

/// The pid and host of a live process holding `dir`'s lock, if any.
fn live_holder(dir: &Path) -> Option<(u32, String)> {
    let text = std::fs::read_to_string(dir.join(LOCK_FILE)).ok()?;
    let field = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .map(|v| v.trim().to_string())
    };
    let pid: u32 = field("pid=")?.parse().ok()?;
    let host = field("host=").unwrap_or_default();
    (host != crate::host_name() || crate::pid_alive(pid)).then_some((pid, host))
}

/// Checks the values of a shard plan read back: the format, `1 <= shard <= shards <=`
/// [`MAX_SHARDS`], the plan hash recomputed from the plan, and the shard's cases recomputed
/// from the plan's costs (so an edited or forged plan is refused, saying what differs).
fn validate(info: &ShardInfo) -> Result<(), String> {
    if info.format != SHARD_FORMAT {
        return Err(format!(
            "plan format {} is not the supported {SHARD_FORMAT}; rerun the shard with this \
             version",
            info.format
        ));
    }
    Shard::new(info.shard.index, info.shard.count).map_err(|reason| {
        format!(
            "`shard` = {}, `shards` = {}: {reason}; expected 1 <= shard <= shards <= \
             {MAX_SHARDS}",
            info.shard.index, info.shard.count
        )
    })?;
    let recomputed = plan_hash(&info.experiment, &info.plan);
    if recomputed != info.plan_hash {
        return Err(format!(
            "`plan_hash` is {} but its plan hashes to {recomputed}: the file was edited; \
             rerun the shard",
            info.plan_hash
        ));
    }
    if let Some(e) = info
        .plan
        .iter()
        .find(|e| !(e.cost.is_finite() && e.cost > 0.0))
    {
        return Err(format!(
            "case {} has cost {}; a plan's costs are positive",
            e.case_id, e.cost
        ));
    }
    let costs: Vec<f64> = info.plan.iter().map(|e| e.cost).collect();
    let keys: Vec<String> = info
        .plan
        .iter()
        .map(|e| format!("{} {}", e.case_id, e.label))
        .collect();
    let mine: Vec<usize> = assign_shards(&costs, &keys, info.shard.count)
        .into_iter()
        .enumerate()
        .filter(|&(_, s)| s + 1 == info.shard.index)
        .map(|(i, _)| i)
        .collect();
    if mine != info.cases {
        return Err(format!(
            "`cases` lists {} cases, but shard {} of its plan has {}: the file was edited; \
             rerun the shard",
            info.cases.len(),
            info.shard,
            mine.len()
        ));
    }
    Ok(())
}

/// Whether `a` and `b` name the same directory (both existing).
fn same_dir(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Merges the shard directories `dirs` into `out/runs.csv`, `out/runs.parquet`,
/// `out/runs.mcap` and `out/outputs.json`. `out` may not be one of `dirs`, and is checked
/// and locked before any shard is read. Each shard must be a whole set (its `outputs.json`)
/// with a valid plan ([`SHARD_FILE`], its hash recomputed), of the same plan and code version
/// as the first. Fails with [`MergeError::Missing`], writing nothing, if some case of the plan
/// is in no shard, unless `allow_missing` is set: then the cases present are written, the set
/// is marked partial in `outputs.json`, and the report lists the missing ones.
pub fn merge_shards(
    dirs: &[PathBuf],
    out: &Path,
    allow_missing: bool,
) -> Result<MergeReport, MergeError> {
    if dirs.is_empty() {
        return Err(MergeError::NoShards);
    }
    let write_error = |message: String| MergeError::Write {
        path: out.to_path_buf(),
        message,
    };
    if let Some(d) = dirs.iter().find(|d| same_dir(d, out)) {
        return Err(write_error(format!(
            "is also given as the shard directory {}; the merge would overwrite that shard: \
             give another output directory",
            d.display()
        )));
    }
    // The same writer as a single run: checked and locked first, outputs.json written last.
    let dir = crate::OutputDir::open(out).map_err(|e| write_error(e.to_string()))?;
    let mut warnings = dir.warnings.clone();
    let shards: Vec<ShardOutput> = dirs
        .iter()
        .map(|d| read_shard(d, &mut warnings))
        .collect::<Result<_, _>>()?;
    let first = &shards[0];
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
        if s.info.code_version != first.info.code_version {
            return Err(MergeError::OtherPlan {
                dir: s.dir.clone(),
                message: format!(
                    "a shard of code version `{}`, but {} is of code version `{}`; rerun \
                     the shards of one version",
                    s.info.code_version,
                    first.dir.display(),
                    first.info.code_version
                ),
            });
        }
    }
    let plan = first.info.plan.clone();
    let code_version = first.info.code_version.clone();
    let experiment = first.info.experiment.clone();
    let hash = first.info.manifest_hash();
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
    let info = SetInfo {
        experiment: &experiment,
        code_version: &code_version,
        manifest_hash: hash,
        partial: (!missing.is_empty()).then_some(Partial {
            missing: missing.len(),
            total: plan.len(),
        }),
    };
    dir.write_set(&runs, &info, &[])
        .map_err(|e| write_error(e.to_string()))?;
    Ok(MergeReport {
        experiment,
        code_version,
        total: plan.len(),
        merged: runs.len(),
        duplicates,
        missing,
        shards: report_shards,
        warnings,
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

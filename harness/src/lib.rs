//! bcbench-harness: runs wall boundary treatments and interior schemes for the pressure
//! Poisson equation over a matrix of problems, resolutions, seeds and method pairs, and
//! records, caches and logs every run. It knows no plugin and no paper: the binary hands it a
//! [`Registry`], and a paper crate reads what it writes.
//!
//! - [`Registry`]: plugins by name, and the code version that built them;
//! - [`Manifest`]: an experiment file, validated with located errors, expanded into
//!   [`Case`]s by [`Manifest::cases`];
//! - [`read_input`] / [`Limits`]: every input file read under a byte cap, and the caps on the
//!   sizes that input controls (raised by `--limit NAME=VALUE`);
//! - [`run_cases`]: runs cases in parallel into [`RunRecord`]s (and optionally
//!   [`RunFields`]), bit-identical for any thread count;
//! - [`run_cached`] / [`Store`]: the result cache, keyed by the inputs and the code version;
//! - [`run_experiment`]: a manifest's cases through the cache into an output directory;
//! - [`OutputDir`] / [`write_tree`]: the one writer of output sets (lock, staging, set
//!   manifest last); [`verify_output_set`] / [`check_results`]: a set read back, and bound
//!   to its manifest;
//! - [`run_shard`] / [`merge_shards`]: a cost-balanced share of those cases on one machine,
//!   and the shares merged back into one output; [`slurm_scripts`]: a Slurm job array for it;
//! - [`write_runs`] / [`read_runs`]: `runs.csv` and `runs.parquet`;
//! - [`write_log`] / [`read_log`]: the MCAP run log `runs.mcap` (records and point fields);
//! - [`export_vtk`]: a run log as VTK files for ParaView;
//! - [`run_checks`]: the conformance battery on method pairs, judged into a [`Scorecard`];
//! - [`summary`]: the convergence tables printed after a run;
//! - [`compare`](mod@compare): two runs (directories or stored [`Tag`]s) case by case, with
//!   regression [`Gates`]; [`TagStage`]: a run's outputs kept under a name.
#![deny(missing_docs)]

pub use case::{
    Case, MethodSpec, ParticleSpec, ProblemSpec, Resolution, ShapeSpec, SolutionSpec, digest,
};
pub use check::{
    Bands, Battery, CheckKind, CheckResult, Counts, Declared, Judgement, KnownLimitation, Pair,
    ReportFormat, Scorecard, Verdict, all_pairs, case_count, check_command, run_checks,
    validate_pair,
};
pub use compare::{
    Breach, CaseDiff, CaseKey, Change, CompareError, CompareFormat, Comparison, ComparisonTable,
    Gate, GateOutcome, Gates, GatesError, Metric, MetricDiff, MetricKind, RunSource, SeriesDiff,
    Side, Tolerances, compare, comparison_header, comparison_summary, comparison_tables,
    load_run_dir, load_side, render as render_comparison,
};
pub use convergence::{Series, fill_orders, series};
pub use error::Error;
pub use experiment::{
    THREADS_PER_CORE, input_error, max_threads, output_error, progress_bar, run_experiment,
    run_experiment_with, with_threads,
};
pub use input::{InputError, InputKind, human_bytes, read_input, read_text};
pub use integrity::{MCAP_MAGIC, record_digest, sha256_hex, verify_mcap};
pub use limits::{LimitError, LimitSetting, Limits, limits, set_limits};
pub use lock::{
    DirLock, LOCK_FILE, UNREADABLE_LOCK_GRACE_S, clean_dead_temporaries, host_name, pid_alive,
};
pub use manifest::{ExperimentInfo, MAX_MANIFEST_BYTES, Manifest, ManifestError, Profile};
pub use mcap_log::{
    FIELDS_TOPIC, LogError, LoggedRun, METADATA_NAME, PROBE_KIND, RUNS_TOPIC, decode_log,
    decode_metadata, encode_log, encode_log_with, inspect, point_cloud_schema, read_log,
    record_from_json, record_schema, write_log,
};
pub use merge::{MergeError, MergeReport, merge_shards};
pub use outdir::{
    EXPERIMENT_KEY, FAULT_ENOSPC_ENV, MANIFEST_HASH_KEY, OUTPUTS_FILE, OutDirError, OutputDir,
    REPORT_INDEX, REPORT_SET_FILE, RUN_FILES, Staging, write_tree,
};
pub use output::{OutputError, OutputFiles, read_runs, runs_frame, write_runs};
pub use outset::{FileSet, OutputEntry, OutputSet, Partial, SetInfo, manifest_hash};
pub use provenance::Provenance;
pub use prune::{PruneError, PruneStats, prune_cache};
pub use record::{
    Cell, CellError, Column, ColumnKind, Field, ProbeFields, RunFields, RunRecord, Status,
    cell_from_json,
};
pub use registry::{Built, PluginKind, Registry, RegistryError};
pub use runner::{RunOptions, run_case, run_cases};
pub use shard::{
    MAX_SHARDS, PlanEntry, SHARD_FILE, SHARD_FORMAT, Shard, ShardInfo, ShardSpecError,
    assign_shards, case_cost, case_id, plan, plan_hash, run_shard,
};
pub use slurm::{
    SlurmError, SlurmFiles, SlurmOptions, SlurmScripts, instructions as slurm_instructions,
    shell_quote, slurm_dir, slurm_scripts, write_slurm,
};
pub use store::{
    CacheStats, RECORD_DIGEST_KEY, Store, StoreError, key_of, run_cached, write_atomic,
};
pub use summary::{StatusCounts, diagnostics, summary};
pub use tags::{
    MAX_TAG_BYTES, TAG_FILE, TAGS_DIR, Tag, TagError, TagInfo, TagStage, TaggedRun, read_tag,
    stored_tags, tag_dir,
};
pub use verify::{check_results, log_notes, verify_log_in_set, verify_output_set};
pub use vtk::{VTK_SET_FILE, VtkError, VtkFiles, export_vtk};

mod case;
mod check;
pub mod compare;
mod convergence;
mod document;
mod error;
mod experiment;
mod export;
mod input;
mod integrity;
mod limits;
mod lock;
mod manifest;
mod mcap_log;
mod merge;
mod outdir;
mod output;
mod outset;
mod provenance;
mod prune;
mod record;
mod registry;
mod runner;
mod shard;
mod slurm;
mod store;
mod summary;
mod tags;
mod verify;
mod vtk;

/// A registry of the plugin crates the harness's tests depend on.
#[cfg(test)]
pub(crate) fn test_registry() -> Registry {
    let mut r = Registry::new("test");
    r.add_boundary::<bcbench_lrbp::Lrbp>().unwrap();
    r.add_boundary::<bcbench_vpm::Vpm>().unwrap();
    r.add_boundary::<bcbench_mirror::Mirror>().unwrap();
    r.add_boundary::<bcbench_example_ghost::ZeroGradientGhost>()
        .unwrap();
    r.add_interior::<bcbench_mps::Mps>().unwrap();
    r.add_interior::<bcbench_ls::LeastSquares>().unwrap();
    r
}

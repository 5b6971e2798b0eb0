//! Running a whole experiment: every case of a manifest through the cache, then its output
//! directory `DIR/{runs.csv, runs.parquet, runs.mcap, outputs.json}`.
//!
//! Entry points: [`run_experiment`], [`with_threads`] (a worker pool of a given size) and
//! [`progress_bar`].

use std::io::IsTerminal as _;
use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};

use crate::{
    CacheStats, Error, LoggedRun, Manifest, OutputDir, OutputError, Registry, RunOptions,
    RunRecord, SetInfo, Store, manifest_hash, run_cached,
};

/// An error of the log layer at `path`, as a harness error.
pub fn output_error(path: &Path, message: impl std::fmt::Display) -> Error {
    Error::Output(OutputError::Format {
        path: path.to_path_buf(),
        message: message.to_string(),
    })
}

/// How many worker threads may be asked for per available core: more only adds scheduling
/// overhead (and thousands of threads can exhaust the machine), so [`with_threads`] refuses
/// them.
pub const THREADS_PER_CORE: usize = 4;

/// The largest worker count [`with_threads`] accepts: [`THREADS_PER_CORE`] × the available
/// cores (at least one core is assumed when the count is unknown).
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    THREADS_PER_CORE * cores
}

/// An error reading the input file at `path` (a run log, a table, a reference file).
pub fn input_error(path: &Path, message: impl std::fmt::Display) -> Error {
    Error::Input(OutputError::Format {
        path: path.to_path_buf(),
        message: message.to_string(),
    })
}

/// Runs `f` on a pool of `threads` workers, or on the global pool. More than
/// [`max_threads`] workers is an error that gives the cap.
pub fn with_threads<T: Send>(
    threads: Option<u16>,
    f: impl FnOnce() -> T + Send,
) -> Result<T, Error> {
    match threads {
        None => Ok(f()),
        Some(n) => {
            let cap = max_threads();
            if usize::from(n) > cap {
                return Err(Error::Threads {
                    threads: usize::from(n),
                    message: format!(
                        "at most {cap} are allowed ({THREADS_PER_CORE} per available core, {} \
                         cores); results do not depend on the thread count",
                        cap / THREADS_PER_CORE
                    ),
                });
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(usize::from(n))
                .build()
                .map_err(|e| Error::Threads {
                    threads: usize::from(n),
                    message: e.to_string(),
                })?;
            Ok(pool.install(f))
        }
    }
}

/// A progress bar of `len` steps on stderr when it is a terminal, hidden otherwise;
/// `prefix` comes first and `unit` names a step (`cases`).
pub fn progress_bar(len: usize, prefix: &str, unit: &str) -> ProgressBar {
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(len as u64)
    } else {
        ProgressBar::hidden()
    };
    let template = format!(
        "{prefix} {{bar:40}} {{pos}}/{{len}} {unit} [{{elapsed_precise}}, eta {{eta}}] {{msg}}"
    );
    if let Ok(style) = ProgressStyle::with_template(template.trim_start()) {
        bar.set_style(style);
    }
    bar
}

/// Runs every case of `manifest` through the cache in `store` and writes `dir/runs.csv`,
/// `dir/runs.parquet`, `dir/runs.mcap` and last `dir/outputs.json` (see [`OutputDir`]).
/// The directory is checked, created and locked before any case is computed, and unlocked
/// when this returns. Returns the logged runs and what the cache did; the warnings include
/// a stale lock taken over and temporaries removed.
pub fn run_experiment(
    manifest: &Manifest,
    registry: &Registry,
    dir: &Path,
    store: Option<&Store>,
    progress: Option<&(dyn Fn(&RunRecord) + Sync)>,
) -> Result<(Vec<LoggedRun>, CacheStats), Error> {
    let options = RunOptions {
        keep_fields: true,
        progress,
        export_matrix: None,
    };
    run_experiment_with(manifest, registry, dir, store, &options)
}

/// [`run_experiment`] with every [`RunOptions`] (fields are always kept, for the logs).
/// With [`RunOptions::export_matrix`], the directory is created and a file is written in it
/// first, so an unusable or unwritable one stops the run before any case.
pub fn run_experiment_with(
    manifest: &Manifest,
    registry: &Registry,
    dir: &Path,
    store: Option<&Store>,
    options: &RunOptions<'_>,
) -> Result<(Vec<LoggedRun>, CacheStats), Error> {
    if let Some(export) = options.export_matrix {
        let refuse = |e: std::io::Error| Error::Export {
            dir: export.to_path_buf(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(export).map_err(refuse)?;
        let probe = export.join(format!(".bcbench-probe.{}.tmp", std::process::id()));
        std::fs::write(&probe, b"").map_err(|e| Error::Export {
            dir: export.to_path_buf(),
            message: format!("cannot write in it ({e})"),
        })?;
        let _ = std::fs::remove_file(&probe);
    }
    let out = OutputDir::open(dir)?;
    let cases = manifest.cases();
    let options = RunOptions {
        keep_fields: true,
        ..*options
    };
    let (runs, mut stats) = run_cached(&cases, registry, store, &options);
    let info = SetInfo {
        experiment: &manifest.experiment.name,
        code_version: registry.code_version(),
        manifest_hash: manifest_hash(runs.iter().map(|r| r.0.case_id.as_str())),
        partial: None,
    };
    out.write_set(&runs, &info, &[])?;
    let mut warnings = out.warnings.clone();
    warnings.append(&mut stats.warnings);
    stats.warnings = warnings;
    Ok((runs, stats))
}

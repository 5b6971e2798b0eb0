//! Reading the run logs a report is built from, and the error of a report that cannot be
//! built.
//!
//! Entry point: [`load_experiment`], which reads `results/<experiment>/runs.mcap` after
//! checking its output set.

use std::path::{Path, PathBuf};

use bcbench_harness::{
    EXPERIMENT_KEY, Error, LogError, OutDirError, OutputError, decode_log, decode_metadata,
    input_error, output_error, verify_output_set,
};

use crate::{FigureError, LoggedRun};

/// The report cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A run log cannot be read.
    #[error("run log {}: {source}", path.display())]
    Log {
        /// The log.
        path: PathBuf,
        /// Why.
        source: LogError,
    },
    /// An output set is incomplete or mixed from two runs.
    #[error(transparent)]
    Set(OutDirError),
    /// A log is not the one of the experiment it is filed under.
    #[error("{}: {message}", path.display())]
    Mismatch {
        /// The log.
        path: PathBuf,
        /// What disagrees.
        message: String,
    },
    /// The paper's numbers (under `reference/`) cannot be read.
    #[error(transparent)]
    Reference(Box<dyn std::error::Error + Send + Sync>),
    /// A table cannot be written.
    #[error(transparent)]
    Table(#[from] OutputError),
    /// A figure cannot be drawn or written.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// The report cannot be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl From<ReportError> for Error {
    fn from(e: ReportError) -> Self {
        match e {
            ReportError::Table(e) => Error::Output(e),
            ReportError::Io { path, source } => Error::Output(OutputError::Io { path, source }),
            ReportError::Log {
                source: LogError::Io { path, source },
                ..
            } => Error::Input(OutputError::Io { path, source }),
            ReportError::Log { path, source } => input_error(&path, source),
            ReportError::Set(e) => Error::OutDir(e),
            ReportError::Mismatch { path, message } => input_error(&path, message),
            ReportError::Reference(e) => input_error(Path::new("reference"), e),
            ReportError::Figure(e) => output_error(&e.path.clone(), e.message),
        }
    }
}

/// The runs of one experiment's log and the code version in its metadata.
pub type ExperimentLog = (Vec<LoggedRun>, Option<String>);

/// The runs of `results/<name>/runs.mcap` and the code version in its metadata, or `None`
/// when neither the log nor an output set is there. The output set is checked first (its
/// `outputs.json`, see [`verify_output_set`]), and the log must be that experiment's: the
/// set, the log's metadata and every record name it.
pub fn load_experiment(results: &Path, name: &str) -> Result<Option<ExperimentLog>, ReportError> {
    let dir = results.join(name);
    let path = dir.join("runs.mcap");
    let set = verify_output_set(&dir).map_err(ReportError::Set)?;
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound && set.is_none() => return Ok(None),
        Err(source) => {
            return Err(ReportError::Log {
                path: path.clone(),
                source: LogError::Io {
                    path: path.clone(),
                    source,
                },
            });
        }
    };
    let log = |source| ReportError::Log {
        path: path.clone(),
        source,
    };
    let runs = decode_log(&bytes).map_err(log)?;
    let meta = decode_metadata(&bytes).map_err(log)?;
    let wrong = |what: &str, found: &str| ReportError::Mismatch {
        path: path.clone(),
        message: format!(
            "{what} is `{found}`, but this is the log of the paper experiment `{name}`; \
             the report grades only the runs of experiments/{name}.toml, so run that \
             manifest (`bcbench reproduce`) instead of placing another log here"
        ),
    };
    if let Some(set) = &set
        && set.experiment != name
    {
        return Err(wrong("the experiment in outputs.json", &set.experiment));
    }
    if let Some(e) = meta.get(EXPERIMENT_KEY)
        && e != name
    {
        return Err(wrong("the experiment in its metadata", e));
    }
    if let Some(r) = runs.iter().find(|r| r.0.experiment != name) {
        return Err(wrong("the experiment of a run", &r.0.experiment));
    }
    Ok(Some((runs, meta.get("source_hash").cloned())))
}

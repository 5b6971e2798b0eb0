//! The harness's error type.

use crate::{
    ManifestError, MergeError, OutDirError, OutputError, PruneError, RegistryError, SlurmError,
    VtkError,
};

/// Everything that stops a harness command (a failing case does not: it is recorded).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The manifest is unreadable or invalid.
    #[error(transparent)]
    Manifest(#[from] ManifestError),
    /// The plugin registry is inconsistent.
    #[error(transparent)]
    Registry(#[from] RegistryError),
    /// A run table, run log, figure or report could not be written or read.
    #[error("output file: {0}")]
    Output(#[from] OutputError),
    /// Shard outputs could not be merged (or some cases are missing).
    #[error("merge: {0}")]
    Merge(#[from] MergeError),
    /// A run log could not be exported to VTK.
    #[error("VTK export: {0}")]
    Vtk(#[from] VtkError),
    /// A run log, table or reference file could not be read, or is not what it should be.
    #[error("input file: {0}")]
    Input(OutputError),
    /// The output directory cannot be used (not a directory, locked by another run), or an
    /// output set read back is incomplete or mixed.
    #[error(transparent)]
    OutDir(#[from] OutDirError),
    /// The Slurm scripts cannot be generated (an unsafe value) or written.
    #[error("slurm: {0}")]
    Slurm(#[from] SlurmError),
    /// The result cache cannot be pruned.
    #[error(transparent)]
    Prune(#[from] PruneError),
    /// The worker thread pool could not be built.
    #[error("cannot start {threads} worker threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The pool builder's message.
        message: String,
    },
    /// The `--export-matrix` directory cannot be created.
    #[error("cannot create the matrix export directory {}: {message}", dir.display())]
    Export {
        /// The directory.
        dir: std::path::PathBuf,
        /// The I/O error.
        message: String,
    },
    /// Writing to the terminal failed.
    #[error("cannot write the summary: {0}")]
    Terminal(#[from] std::io::Error),
    /// `bcbench check`: some supported conformance checks failed (the scorecard says which).
    #[error("{failed} of {checks} conformance checks failed")]
    ChecksFailed {
        /// Checks that failed.
        failed: usize,
        /// Checks run, skipped ones included.
        checks: usize,
    },
}

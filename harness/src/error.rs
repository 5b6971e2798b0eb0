//! The harness's error type.

use crate::{
    CompareError, GatesError, ManifestError, MergeError, OutDirError, OutputError, PruneError,
    RegistryError, SlurmError, TagError, VtkError,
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
    /// The `--export-matrix` directory cannot be created or written in.
    #[error(
        "output directory {}: cannot use it for --export-matrix: {message}; give a writable \
         directory",
        dir.display()
    )]
    Export {
        /// The directory.
        dir: std::path::PathBuf,
        /// The I/O error.
        message: String,
    },
    /// Writing to the terminal failed.
    #[error("cannot write the summary: {0}")]
    Terminal(#[from] std::io::Error),
    /// `bcbench compare`: a side cannot be read (a missing, damaged or unreadable input).
    #[error(transparent)]
    Compare(#[from] CompareError),
    /// `bcbench compare --gates`: the gates file is unreadable or invalid.
    #[error(transparent)]
    Gates(#[from] GatesError),
    /// `bcbench compare --gates`: gates are breached (the comparison lists each breach).
    #[error(
        "{breaches} gate breaches of {gates} gates (listed above with case, metric, base, new, ratio and limit)"
    )]
    GatesBreached {
        /// Breaches.
        breaches: usize,
        /// Gates in the file.
        gates: usize,
    },
    /// A run cannot be tagged (a bad or existing tag name, or its outputs).
    #[error("tag: {0}")]
    Tag(#[from] TagError),
    /// The tuning protocol failed, or the code defaults or stored hashes disagree with the
    /// stored tuning (`bcbench tune`, and `reproduce`'s check before it runs a case).
    #[error("tuning: {0}")]
    Tuning(Box<dyn std::error::Error + Send + Sync>),
    /// `bcbench check`: some supported conformance checks failed (the scorecard says which).
    #[error("{failed} of {checks} conformance checks failed")]
    ChecksFailed {
        /// Checks that failed.
        failed: usize,
        /// Checks run, skipped ones included.
        checks: usize,
    },
}

impl Error {
    /// The process exit status for this error: 2 for an input of `compare` that cannot be
    /// read (a run, a tag or a gates file), 1 for everything else (a breached gate, a failed
    /// check, an invalid manifest, …).
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Compare(_) | Self::Gates(_) => 2,
            _ => 1,
        }
    }
}

//! bcbench-tune: the tuning protocol, one procedure that chooses every boundary treatment's
//! free parameters.
//!
//! - [`protocol`]: the fixed choices (budget, seed, weights) and the [`objective`];
//! - [`search`](mod@search): a seeded Latin hypercube, then coordinate refinement, within
//!   the budget;
//! - [`training`]: one candidate evaluated on the training manifest through the harness's
//!   runner;
//! - [`tune`]: every treatment of the training manifest tuned, the logs and
//!   `reference/tuning/tuned.json` written with their hashes;
//! - [`TunedFile`], [`check_defaults`], [`check_hashes`]: the stored outcome, and the checks
//!   that the code defaults are the tuned values and that the stored hashes hold;
//! - [`heldout`]: the checks that no judged manifest uses a training shape, solution or
//!   offset seed.
//!
//! Each treatment declares what is tuned, over what range, and what its source fixes,
//! beside its `Params` ([`bcbench_core::Tuning`], registered as
//! [`bcbench_core::Plugin::TUNING`]). Interior schemes keep their published definitions and
//! are not tuned.
#![deny(missing_docs)]

pub use driver::{SEARCH, tune};
pub use protocol::{Objective, objective};
pub use search::{Evaluation, Outcome, search};
pub use stored::{
    ParamOutcome, ProtocolInfo, TRAINING_MANIFEST, TUNED_FILE, TUNING_DIR, TrainingInfo,
    TreatmentOutcome, TunedFile, check_defaults, check_defaults_except, check_hashes,
};

mod driver;
pub mod heldout;
pub mod protocol;
mod search;
mod stored;
pub mod training;

/// What can go wrong while tuning or checking against the stored tuning.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// A file could not be read.
    #[error(transparent)]
    Read(#[from] bcbench_harness::InputError),
    /// The training manifest is invalid.
    #[error(transparent)]
    Manifest(#[from] bcbench_harness::ManifestError),
    /// The training manifest cannot be used for tuning.
    #[error("training set: {message}")]
    Training {
        /// What is wrong.
        message: String,
    },
    /// A treatment's tuning declaration is invalid.
    #[error("`{treatment}`: {source}")]
    Declaration {
        /// The treatment.
        treatment: String,
        /// What is wrong.
        source: bcbench_core::TuningError,
    },
    /// A candidate of the declared ranges is rejected by the treatment.
    #[error(
        "`{treatment}` rejects the candidate {params}: {message} (its declared search range \
         leaves its valid range)"
    )]
    Candidate {
        /// The treatment.
        treatment: String,
        /// The candidate's parameters.
        params: String,
        /// The treatment's message.
        message: String,
    },
    /// The stored tuning file cannot be used.
    #[error("{file}: {message}")]
    Stored {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A stored hash no longer matches its file.
    #[error(
        "{file}: SHA-256 {got}, but the tuning recorded {expected}; the file changed since \
         `just tune` ran: rerun it"
    )]
    Stale {
        /// The file.
        file: String,
        /// The recorded hash.
        expected: String,
        /// The file's hash now.
        got: String,
    },
    /// The code defaults are not the tuned values.
    #[error(
        "the parameter defaults are not the tuned values (reference/tuning/tuned.json): \
         {problems}; set the defaults in the method crates' params.rs to the tuned values, or \
         rerun `just tune`"
    )]
    Defaults {
        /// Every mismatch.
        problems: String,
    },
    /// An output file could not be written.
    #[error("cannot write {file}: {message}")]
    Write {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
}

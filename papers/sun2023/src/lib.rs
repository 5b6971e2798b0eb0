//! bcbench-sun2023: the reproduction of Sun et al. 2023, "A new boundary condition framework
//! for particle method by using local regular-distributed background particles" (J. Mar. Sci.
//! Eng. 11, 2183), on top of the harness and the report machinery ([`bcbench_report`]).
//!
//! It owns what belongs to that paper and nothing else: which experiments reproduce it
//! ([`PAPER_EXPERIMENTS`]), its numbers and claims (read from `reference/` by [`Reference`]),
//! its claims' verdicts, and its tables, figures and sections of the report. A second paper
//! is a second crate of this kind; neither the harness nor the report machinery changes.
//!
//! - [`Studies`]: the logged runs of the paper's experiments;
//! - [`report_tables`], [`draw_figures`]: the paper's tables ([`Table`]) and figures;
//! - [`render`]: the paper's blocks of the report ([`Paper`]): the index's summary with a
//!   verdict per claim, and the part of its sections (1 to 6).
#![deny(missing_docs)]

pub use figures::{LayoutStudy, draw_figures};
pub use report::{
    ERROR_TOLERANCE, Inputs, ORDER_TOLERANCE, PAPER_EXPERIMENTS, Paper, Studies, TunedDefault,
    render, report_tables, tuned_labels,
};
pub use tables::{
    ClaimError, PAPER_METHODS, PaperLevels, PaperMethod, Reference, ReferenceError, Statement,
    Table, boundary_errors, monte_carlo, paired_comparisons, table1, table1_summary,
};

// The harness's and the report machinery's types, as the modules of this crate name them.
use bcbench_harness::{LoggedRun, RunFields, RunRecord, Status, series};
use bcbench_report::{FigureFile, stats};

mod figures;
mod report;
mod tables;

/// The repository's `reference/` directory, for tests.
#[cfg(test)]
pub(crate) fn reference_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../reference")
}

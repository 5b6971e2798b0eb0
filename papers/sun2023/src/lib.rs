//! bcbench-sun2023: the reproduction of Sun et al. 2023, "A new boundary condition framework
//! for particle method by using local regular-distributed background particles" (J. Mar. Sci.
//! Eng. 11, 2183), on top of the harness.
//!
//! It owns what belongs to that paper and nothing else: which experiments reproduce it
//! ([`EXPERIMENTS`]), its numbers and claims (read from `reference/` by [`Reference`]), the
//! statistics its comparisons need, and its tables, figures and report. A second paper is a
//! second crate of this kind; the harness does not change.
//!
//! - [`reproduce`]: the paper's experiments through the cache, then the report;
//! - [`build_report`]: the tables ([`Table`]), figures ([`draw_figures`]) and
//!   `REPRODUCTION.md` from the stored logs, solving nothing;
//! - [`describe`], [`paired`]: Monte Carlo statistics, bootstrap and Wilcoxon tests.
#![deny(missing_docs)]

pub use figures::{FigureError, FigureFile, LayoutStudy, draw_figures};
pub use report::{
    ERROR_TOLERANCE, EXPERIMENTS, ORDER_TOLERANCE, REVIEWER_EXPERIMENTS, ReportError, ReportFiles,
    STUDIES, Studies, build_report, report_tables,
};
pub use reproduce::{ReproduceOptions, assert_cached_rerun, report, reproduce};
pub use stats::{
    BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, Describe, Paired, WILCOXON_EXACT_MAX, Wilcoxon,
    WilcoxonMethod, bootstrap_mean_ci, describe, median, paired, quantile_sorted, std_dev,
    wilcoxon_signed_rank,
};
pub use tables::{
    Cells, ClaimError, PAPER_METHODS, PaperLevels, PaperMethod, Reference, ReferenceError,
    Statement, Table, TableFiles, boundary_errors, format_number, monte_carlo, paired_comparisons,
    table1, table1_summary,
};

// The harness's types, as the modules of this crate name them.
use bcbench_harness::{
    LogError, LoggedRun, OutputError, RunFields, RunRecord, Status, decode_log, decode_metadata,
    series, write_atomic,
};

mod figures;
mod report;
mod reproduce;
mod stats;
mod tables;

/// A registry of the plugin crates the tests depend on.
#[cfg(test)]
pub(crate) fn test_registry() -> bcbench_harness::Registry {
    let mut r = bcbench_harness::Registry::new("test");
    r.add_boundary::<bcbench_exact::Exact>().unwrap();
    r.add_boundary::<bcbench_lrbp::Lrbp>().unwrap();
    r.add_boundary::<bcbench_vpm::Vpm>().unwrap();
    r.add_boundary::<bcbench_mirror::Mirror>().unwrap();
    r.add_interior::<bcbench_mps::Mps>().unwrap();
    r.add_interior::<bcbench_ls::LeastSquares>().unwrap();
    r
}

/// The repository's `reference/` directory, for tests.
#[cfg(test)]
pub(crate) fn reference_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../reference")
}

//! bcbench-report: the report machinery, shared by every part of a report (a paper's claims,
//! the benchmark's own studies) and holding nothing of any one of them.
//!
//! - [`table`]: [`Table`], a small column store written as CSV, Parquet and Markdown;
//! - [`figure`]: drawing a figure once for PNG and SVG with plotters ([`figure::render`]),
//!   with the common frame, mesh, legend, tick and colour helpers;
//! - [`stats`]: descriptive statistics, bootstrap intervals, the Wilcoxon signed-rank test
//!   of paired comparisons, their median error ratio with its interval, Holm's adjustment and
//!   convergence orders with their fit interval;
//! - [`logs`]: reading one experiment's run log from a results directory
//!   ([`load_experiment`]) and the error of a report that cannot be built ([`ReportError`]);
//! - [`document`]: a report as data, parts of sections of blocks (prose, tables, figures,
//!   charts), written by each part's code through a [`Doc`];
//! - [`pages`]: a [`Report`] as Markdown pages, an index and a page per part (per section of
//!   a long part), and [`check_links`] for the links between them;
//! - [`chart`]: an interactive chart drawn from a table's columns ([`Chart`]);
//! - [`site`]: the same pages as a static HTML site, with sortable and filterable tables and
//!   the charts drawn by the vendored uPlot ([`write_site`]);
//! - [`site_compare`]: the site's page comparing two stored runs, from the harness's
//!   [`Comparison`](bcbench_harness::Comparison).
#![deny(missing_docs)]

pub use chart::{Chart, ChartSpec};
pub use document::{Block, Doc, FigureLink, Part, Section};
pub use figure::{FigureError, FigureFile};
pub use logs::{ExperimentLog, ReportError, load_experiment};
pub use pages::{MAX_PAGE_BYTES, Report, check_links, write_markdown};
pub use site::write_site;
pub use stats::{
    BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, Describe, OrderFit, Paired, RatioCi, WILCOXON_EXACT_MAX,
    Wilcoxon, WilcoxonMethod, bootstrap_mean_ci, describe, holm, median, median_ratio_ci,
    order_fit, paired, quantile_sorted, std_dev, student_t_quantile, wilcoxon_signed_rank,
};
pub use table::{Cells, Table, TableFiles, format_number};

// The harness's types, as the modules of this crate name them.
use bcbench_harness::{Comparison, LoggedRun, OutputError, RunRecord, Status, write_atomic};

pub mod chart;
pub mod document;
pub mod figure;
pub mod logs;
pub mod pages;
pub mod site;
pub mod site_compare;
pub mod stats;
pub mod table;

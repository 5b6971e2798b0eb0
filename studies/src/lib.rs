//! bcbench-studies: the benchmark's own parts of the report, the questions no single paper's
//! study answers, built on the report machinery ([`bcbench_report`]).
//!
//! - [`treatments`]: the part "Which wall treatment?", every registered boundary treatment
//!   with every interior scheme on the same particles ([`STUDIES`]), and its figure
//!   [`cost_figure`];
//! - [`beyond`]: "Beyond the paper", the exact floor, the boundary treatment's own order and
//!   the lattice placement ([`BEYOND_EXPERIMENTS`]);
//! - [`reviewer`]: the rest of "Beyond the paper", the questions a reviewer of a wall
//!   treatment asks ([`REVIEWER_EXPERIMENTS`]);
//! - [`stops`]: "Where each treatment stops", the corner-angle and thin-domain studies
//!   ([`STOP_EXPERIMENTS`]).
//!
//! The studies that compare with Sun et al. 2023 read its logs and levels through
//! [`bcbench_sun2023`].
#![deny(missing_docs)]

pub use beyond::{BEYOND_EXPERIMENTS, Beyond};
pub use figures::cost_figure;
pub use reviewer::{REVIEWER_EXPERIMENTS, Reviewer};
pub use stops::{STOP_EXPERIMENTS, Stops};
pub use treatments::STUDIES;

// The harness's, the report machinery's and the paper's types, as the modules of this crate
// name them.
use bcbench_harness::{LogError, LoggedRun, RunRecord, Status, decode_log};
use bcbench_report::{FigureError, FigureFile, ReportError, load_experiment, stats};
use bcbench_sun2023::Studies;

pub mod beyond;
mod figures;
pub mod reviewer;
pub mod stops;
pub mod treatments;

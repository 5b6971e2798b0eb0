//! The figures of the benchmark's own studies, drawn with the report machinery
//! ([`bcbench_report::figure`]).
//!
//! | file | what |
//! |---|---|
//! | `fig-treatments-cost` | "Which wall treatment?": error against setup + solve time |
//! | `reviewer-*` | "Beyond the paper": panels of curves with bootstrap bands ([`reviewer`]) |

pub use bcbench_report::figure::*;
pub use cost::cost_figure;

mod cost;
pub mod reviewer;

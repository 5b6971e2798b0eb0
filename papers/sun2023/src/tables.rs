//! The paper's tables, built on the report machinery's [`Table`]:
//!
//! - [`table1`]: errors and orders per grid pair of the convergence study, their means and
//!   global slopes, next to the paper's Table 1;
//! - [`monte_carlo`] and [`paired_comparisons`]: the statistics of the 50 perturbed layouts
//!   (Section 3.2) per method, and each LRBP pair against the other treatments on the same
//!   seeds;
//! - [`boundary_errors`]: the errors of the shapes study (Section 3.3) inside and on the
//!   boundary;
//! - [`Reference`]: the paper's numbers and claims, read from `reference/`.

pub use bcbench_report::table::*;
pub use montecarlo::{monte_carlo, paired_comparisons};
pub use reference::{
    ClaimError, PAPER_METHODS, PaperLevels, PaperMethod, Reference, ReferenceError, Statement,
};
pub use shapes::boundary_errors;
pub(crate) use shapes::is_fluid;
pub use table1::{table1, table1_summary};

mod montecarlo;
mod reference;
mod shapes;
mod table1;

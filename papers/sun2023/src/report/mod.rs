//! The paper's part of the report: its claims against our runs, with a verdict each, and its
//! tables, rebuilt from the stored run logs and the paper's reference numbers, without solving
//! anything.
//!
//! - [`Studies`]: the runs of the paper's three experiments ([`PAPER_EXPERIMENTS`]);
//! - [`report_tables`]: every table of the paper's part, in the order of the paper;
//! - [`render`]: the paper's blocks of the report ([`Paper`]), from their [`Inputs`].
//!
//! # note
//! The logs are `results/<experiment>/runs.mcap`; a missing log leaves its section empty
//! ("not run") rather than failing.

use std::collections::BTreeMap;
use std::path::Path;

use crate::tables::{
    ClaimError, PAPER_METHODS, Reference, ReferenceError, Table, boundary_errors, monte_carlo,
    paired_comparisons, table1, table1_summary,
};
use crate::{LoggedRun, RunRecord};
use bcbench_report::{ReportError, load_experiment};

mod findings;
mod markdown;
mod orders;
mod seeds;
mod shapes;

pub use findings::{ERROR_TOLERANCE, ORDER_TOLERANCE};
pub use markdown::{Inputs, Paper, TunedDefault, render, tuned_labels};

/// The experiments of the paper, in its order: Section 3.1, 3.2, 3.3.
pub const PAPER_EXPERIMENTS: [&str; 3] = ["convergence", "irregular", "shapes"];

/// The paper's numbers cannot be read: a report error.
impl From<ReferenceError> for ReportError {
    fn from(e: ReferenceError) -> Self {
        Self::Reference(Box::new(e))
    }
}

/// A claim of the paper cannot be read: a report error.
impl From<ClaimError> for ReportError {
    fn from(e: ClaimError) -> Self {
        Self::Reference(Box::new(ReferenceError::from(e)))
    }
}

/// The runs of the three studies, as logged.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Studies {
    /// Section 3.1: the box, regular particles, n = 21 … 201.
    pub convergence: Vec<LoggedRun>,
    /// Section 3.2: the box, 50 perturbed layouts.
    pub irregular: Vec<LoggedRun>,
    /// Section 3.3: the triangle and the quarter disc.
    pub shapes: Vec<LoggedRun>,
    /// The code version of each log that was found (experiment → source hash).
    pub source_hashes: BTreeMap<String, String>,
}

impl Studies {
    /// Reads `results/<experiment>/runs.mcap` for each of the paper's three experiments that
    /// exists. Each output set is checked first (its `outputs.json`, see
    /// [`verify_output_set`]), and the log must be that experiment's: the set, the log's
    /// metadata and every record name it.
    pub fn load(results: &Path) -> Result<Self, ReportError> {
        let mut out = Self::default();
        for name in PAPER_EXPERIMENTS {
            let Some((runs, hash)) = load_experiment(results, name)? else {
                continue;
            };
            if let Some(hash) = hash {
                out.source_hashes.insert(name.to_string(), hash);
            }
            match name {
                "convergence" => out.convergence = runs,
                "irregular" => out.irregular = runs,
                _ => out.shapes = runs,
            }
        }
        Ok(out)
    }
}

fn records(runs: &[LoggedRun]) -> Vec<RunRecord> {
    runs.iter().map(|r| r.0.clone()).collect()
}

/// The paper's Table 1 and ours side by side, one row per norm and grid, for the three
/// methods the paper tabulates (`table1-side-by-side`).
fn side_by_side(conv: &[RunRecord], reference: &Reference) -> Table {
    let mut norm = Vec::new();
    let mut n = Vec::new();
    let mut cols: Vec<Vec<Option<f64>>> = vec![Vec::new(); 2 * PAPER_METHODS.len()];
    for (key, name) in [("l2", "L2"), ("linf", "Linf")] {
        for (nx, _) in &reference.table1 {
            norm.push(name.to_string());
            n.push(Some(*nx));
            for (k, m) in PAPER_METHODS.iter().enumerate() {
                let ours = conv
                    .iter()
                    .find(|r| {
                        r.boundary == m.boundary && r.interior == m.interior && r.n == Some(*nx)
                    })
                    .and_then(|r| {
                        if key == "l2" {
                            r.order_l2
                        } else {
                            r.order_linf
                        }
                    });
                cols[2 * k].push(reference.order(*nx, m.key, key));
                cols[2 * k + 1].push(ours);
            }
        }
    }
    let mut t = Table::new(
        "table1-side-by-side",
        "Orders of convergence per grid: the paper's Table 1 and bcbench",
    )
    .text("norm", norm)
    .count("n", n);
    for (k, m) in PAPER_METHODS.iter().enumerate() {
        t = t
            .float(
                &format!("{} paper", m.name),
                std::mem::take(&mut cols[2 * k]),
            )
            .float(
                &format!("{} bcbench", m.name),
                std::mem::take(&mut cols[2 * k + 1]),
            );
    }
    t.note("order against the previous grid, log(e_{k-1}/e_k) / log(dr_{k-1}/dr_k); the first grid has none")
}

/// Every table of the report, in the order of the paper.
pub fn report_tables(studies: &Studies, reference: &Reference) -> Vec<Table> {
    let conv = records(&studies.convergence);
    let irr = records(&studies.irregular);
    vec![
        table1(&conv, reference),
        table1_summary(&conv, reference),
        side_by_side(&conv, reference),
        monte_carlo(&irr),
        paired_comparisons(&irr),
        boundary_errors(&studies.shapes),
    ]
}

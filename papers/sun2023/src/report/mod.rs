//! The reproduction report: the tables, the figures and `REPRODUCTION.md`, rebuilt from the
//! stored run logs and the paper's reference numbers, without solving anything.
//!
//! Layout, under the paper directory (`paper/` by default):
//!
//! - `REPRODUCTION.md`: every claim of the paper next to ours, with a verdict;
//! - `tables/<name>.{csv,parquet,md}`: the tables of [`crate::tables`];
//! - `figures/<name>.{png,svg}`: the figures of [`crate::draw_figures`];
//! - the part "Which wall treatment?" (its tables `treatments-<interior>` and the figure
//!   `fig-treatments-cost`) from the logs of the added studies [`STUDIES`].
//!
//! Entry points: [`build_report`], [`Studies::load`].
//!
//! # note
//! The logs are `results/<experiment>/runs.mcap` for the experiments of [`EXPERIMENTS`]; a
//! missing log leaves its section empty ("not run") rather than failing.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::tables::{
    ClaimError, PAPER_METHODS, Reference, ReferenceError, Table, TableFiles, boundary_errors,
    monte_carlo, paired_comparisons, table1, table1_summary,
};
use crate::{
    FigureError, FigureFile, LogError, LoggedRun, OutputError, RunRecord, decode_log,
    decode_metadata, draw_figures,
};
use bcbench_harness::{EXPERIMENT_KEY, OutDirError, verify_output_set};

mod beyond;
mod findings;
mod markdown;
mod orders;
mod reviewer;
mod seeds;
mod shapes;
mod treatments;

pub use findings::{ERROR_TOLERANCE, ORDER_TOLERANCE};
pub use reviewer::{REVIEWER_EXPERIMENTS, Reviewer};
pub use treatments::STUDIES;

/// The experiments of the paper, in its order: Section 3.1, 3.2, 3.3.
const PAPER_EXPERIMENTS: [&str; 3] = ["convergence", "irregular", "shapes"];

/// The experiments of the reproduction: the paper's three in its order (Section 3.1, 3.2,
/// 3.3), then the three of "Beyond the paper" (`exact-floor`, `boundary-order`,
/// `placement`).
pub const EXPERIMENTS: [&str; 6] = [
    PAPER_EXPERIMENTS[0],
    PAPER_EXPERIMENTS[1],
    PAPER_EXPERIMENTS[2],
    beyond::BEYOND_EXPERIMENTS[0],
    beyond::BEYOND_EXPERIMENTS[1],
    beyond::BEYOND_EXPERIMENTS[2],
];

/// The heading of the report's last part, the studies the paper does not make; each study
/// module writes its own subsections under it.
const BEYOND_HEADING: &str = "## 8. Beyond the paper\n\n";

/// The report cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A run log cannot be read.
    #[error("run log {}: {source}", path.display())]
    Log {
        /// The log.
        path: PathBuf,
        /// Why.
        source: LogError,
    },
    /// An output set is incomplete or mixed from two runs.
    #[error(transparent)]
    Set(OutDirError),
    /// A log is not the one of the experiment it is filed under.
    #[error("{}: {message}", path.display())]
    Mismatch {
        /// The log.
        path: PathBuf,
        /// What disagrees.
        message: String,
    },
    /// The paper's numbers cannot be read.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// A table cannot be written.
    #[error(transparent)]
    Table(#[from] OutputError),
    /// A figure cannot be drawn or written.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// The report cannot be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl From<ClaimError> for ReportError {
    fn from(e: ClaimError) -> Self {
        Self::Reference(e.into())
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

/// The runs of one experiment's log and the code version in its metadata.
pub(crate) type ExperimentLog = (Vec<LoggedRun>, Option<String>);

/// The runs of `results/<name>/runs.mcap` and the code version in its metadata, or `None`
/// when neither the log nor an output set is there. The output set is checked first (its
/// `outputs.json`, see [`verify_output_set`]), and the log must be that experiment's: the
/// set, the log's metadata and every record name it.
pub(crate) fn load_experiment(
    results: &Path,
    name: &str,
) -> Result<Option<ExperimentLog>, ReportError> {
    let dir = results.join(name);
    let path = dir.join("runs.mcap");
    let set = verify_output_set(&dir).map_err(ReportError::Set)?;
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound && set.is_none() => return Ok(None),
        Err(source) => {
            return Err(ReportError::Log {
                path: path.clone(),
                source: LogError::Io {
                    path: path.clone(),
                    source,
                },
            });
        }
    };
    let log = |source| ReportError::Log {
        path: path.clone(),
        source,
    };
    let runs = decode_log(&bytes).map_err(log)?;
    let meta = decode_metadata(&bytes).map_err(log)?;
    let wrong = |what: &str, found: &str| ReportError::Mismatch {
        path: path.clone(),
        message: format!(
            "{what} is `{found}`, but this is the log of the paper experiment `{name}`; \
             the report grades only the runs of experiments/{name}.toml, so run that \
             manifest (`bcbench reproduce`) instead of placing another log here"
        ),
    };
    if let Some(set) = &set
        && set.experiment != name
    {
        return Err(wrong("the experiment in outputs.json", &set.experiment));
    }
    if let Some(e) = meta.get(EXPERIMENT_KEY)
        && e != name
    {
        return Err(wrong("the experiment in its metadata", e));
    }
    if let Some(r) = runs.iter().find(|r| r.0.experiment != name) {
        return Err(wrong("the experiment of a run", &r.0.experiment));
    }
    Ok(Some((runs, meta.get("source_hash").cloned())))
}

/// What [`build_report`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFiles {
    /// `REPRODUCTION.md`.
    pub report: PathBuf,
    /// The tables.
    pub tables: Vec<TableFiles>,
    /// The figures.
    pub figures: Vec<FigureFile>,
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

/// Rebuilds the report from the logs under `results` and the reference numbers in
/// `reference`, writing everything under `paper`. `natural` gives the lattice layout each
/// boundary treatment declares natural ([`bcbench_harness::Registry::natural_layout`]).
pub fn build_report(
    results: &Path,
    reference: &Path,
    paper: &Path,
    code_version: &str,
    natural: &dyn Fn(&str) -> bcbench_core::Layout,
) -> Result<ReportFiles, ReportError> {
    let reference = Reference::load(reference)?;
    let studies = Studies::load(results)?;
    let tables = report_tables(&studies, &reference);
    let [regular, noisy] = treatments::load(results)?;
    let treatment_tables = treatments::tables(&regular, &noisy, natural);
    let mut tables = tables;
    tables.extend(treatment_tables.iter().cloned());
    let table_dir = paper.join("tables");
    let mut table_files = Vec::new();
    for t in &tables {
        table_files.push(t.write(&table_dir)?);
    }
    let mut figures = draw_figures(
        &studies.convergence,
        &studies.irregular,
        &studies.shapes,
        &reference.levels()?,
        &paper.join("figures"),
    )?;
    let cost = crate::figures::cost_figure(&regular, natural, &paper.join("figures"))?;
    let link = cost.as_ref().map(|f| {
        let rel = |p: &Path| {
            p.strip_prefix(paper)
                .unwrap_or(p)
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join("/")
        };
        (rel(&f.png), f.caption.clone(), rel(&f.svg))
    });
    figures.extend(cost);
    let treatments = treatments::section(&treatment_tables, link, &regular, &noisy);
    let reviewer = Reviewer::load(results)?;
    figures.extend(reviewer::figures(
        &reviewer,
        &studies,
        &reference.level("mps_vpm")?,
        &paper.join("figures"),
    )?);
    let reviewer_text = reviewer::section(&reviewer, &studies, &reference, &figures)?;
    let text = markdown::render(&markdown::Inputs {
        studies: &studies,
        reference: &reference,
        tables: &tables,
        figures: &figures,
        paper_dir: paper,
        code_version,
        treatments: &treatments,
    })?;
    // The part of our own studies comes last, so the paper's sections stay as they were.
    let beyond = beyond::build(results, paper)?;
    let mut text = text;
    if !beyond.text.is_empty() || !reviewer_text.is_empty() {
        text.push_str(BEYOND_HEADING);
        text.push_str(&beyond.text);
        if !text.ends_with("\n\n") {
            text.push('\n');
        }
        text.push_str(&reviewer_text);
    }
    table_files.extend(beyond.tables);
    figures.extend(beyond.figures);
    let report = paper.join("REPRODUCTION.md");
    crate::write_atomic(&report, text.as_bytes()).map_err(|source| ReportError::Io {
        path: report.clone(),
        source,
    })?;
    Ok(ReportFiles {
        report,
        tables: table_files,
        figures,
    })
}

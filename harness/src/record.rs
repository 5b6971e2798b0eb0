//! What one run leaves behind: a [`RunRecord`] (one row of `runs.csv` / `runs.parquet`) and,
//! for a successful run, its [`RunFields`] (the pressure at every point, for logs and plots).
//!
//! The record's fields are declared once, below; its columns ([`RunRecord::COLUMNS`]) and the
//! conversions every table and log uses come from that declaration (see [`column`]).

use serde::{Deserialize, Serialize};

use column::run_record;
pub use column::{Cell, CellError, Column, ColumnKind, Field, cell_from_json};

pub mod column;

/// How a case ended. A record starts as `Failed` until its run succeeds or is skipped.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Solved and evaluated.
    Ok,
    /// An error stopped it; see [`RunRecord::message`].
    #[default]
    Failed,
    /// The treatment does not declare support for the problem; see [`RunRecord::message`].
    Skipped,
}

impl Status {
    /// Every status, in table order.
    pub const ALL: [Status; 3] = [Self::Ok, Self::Failed, Self::Skipped];

    /// The name used in tables: `ok`, `failed`, `skipped`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Failed => "failed",
            Self::Skipped => "skipped",
        }
    }
}

run_record! {
/// One run of one case. Optional numbers are `None` when the case did not get that far.
///
/// One field is one column of `runs.csv` / `runs.parquet` and one property of the `/runs`
/// messages of a run log, in this order; the field's doc is the column's description. The
/// default record is a failed run with nothing filled in.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Experiment name.
    pub experiment: String,
    /// Hex digest of the case's canonical inputs (see [`crate::Case::canonical`]).
    pub case_id: String,
    /// Hex digest of the same inputs without the resolution: runs sharing it form one
    /// convergence series.
    pub series_id: String,
    /// Problem name.
    pub problem: String,
    /// The domain, with its parameters (such as `rectangle(x0=0, y0=0, x1=…, y1=…)`).
    pub shape: String,
    /// The exact solution, with its parameters.
    pub solution: String,
    /// Boundary conditions: one name, or `piece: condition` per piece separated by `; `
    /// (see [`crate::ProblemSpec::describe_bc`]).
    pub bc: String,
    /// Boundary treatment name.
    pub boundary: String,
    /// Interior scheme name.
    pub interior: String,
    /// Method label.
    pub label: String,
    /// Resolved boundary-treatment parameters, as JSON.
    pub boundary_params: String,
    /// Resolved interior-scheme parameters, as JSON.
    pub interior_params: String,
    /// Lattice nodes across the width, if the resolution was given that way.
    pub n: Option<u64>,
    /// Lattice spacing; `None` if the domain could not be built.
    pub dr: Option<f64>,
    /// `r_e / dr`.
    pub re_factor: f64,
    /// Perturbation radius in units of `dr`.
    pub noise: f64,
    /// Wall clearance of the lattice in units of `dr`.
    pub clearance: f64,
    /// Lattice layout: `vertex-centred` or `cell-centred`.
    pub layout: String,
    /// Lattice offset along `x`, in units of `dr`.
    pub offset_x: f64,
    /// Lattice offset along `y`, in units of `dr`.
    pub offset_y: f64,
    /// Perturbation seed.
    pub seed: u64,
    /// Unknowns of the discretisation (the pure-Neumann border excluded).
    pub unknowns: Option<u64>,
    /// Non-zeros of the matrix.
    pub nnz: Option<u64>,
    /// Relative L2 error over the fluid particles (paper Eq. 29).
    pub l2: Option<f64>,
    /// Relative L∞ error over the fluid particles (paper Eq. 30).
    pub linf: Option<f64>,
    /// Relative L2 error over the treatment's boundary probes.
    pub boundary_l2: Option<f64>,
    /// Relative L∞ error over the treatment's boundary probes.
    pub boundary_linf: Option<f64>,
    /// Relative L2 error of `∇p` at the fluid particles within `r_e` of the wall: one
    /// second-order least-squares gradient of the solved fluid pressures, the same for every
    /// treatment (see `bcbench_core::wall_gradient_error`).
    pub grad_l2: Option<f64>,
    /// Order of `l2` against the next coarser grid of the series.
    pub order_l2: Option<f64>,
    /// Order of `linf` against the next coarser grid of the series.
    pub order_linf: Option<f64>,
    /// Seconds spent before the LU: particles, discretisation, assembly.
    pub setup_s: Option<f64>,
    /// Seconds spent in the sparse LU and the solve.
    pub solve_s: Option<f64>,
    /// Of `setup_s`: seconds laying the particles (the lattice).
    pub particles_s: Option<f64>,
    /// Of `setup_s`: seconds in the treatment's setup (its neighbour searches included).
    pub discretise_s: Option<f64>,
    /// Of `setup_s`: seconds in the stencils and the assembly (their neighbour search
    /// included).
    pub assemble_s: Option<f64>,
    /// Of `solve_s`: seconds in the LU factorisation, or building the preconditioner.
    pub factor_s: Option<f64>,
    /// Of `solve_s`: seconds in the triangular solves, or the Krylov iterations.
    pub iterate_s: Option<f64>,
    /// Seconds evaluating the errors.
    pub evaluate_s: Option<f64>,
    /// The linear solver: `lu`, or `iterative:<method>+<preconditioner>` (such as
    /// `iterative:gmres+amg`).
    pub solver: String,
    /// Krylov iterations of an iterative solve; empty for LU.
    pub iterations: Option<u64>,
    /// Relative residual `‖Ap − f‖₂ / ‖f‖₂` of the solve (what an iterative solve stops on).
    pub solve_residual: Option<f64>,
    /// Relative residual `‖Ap − f‖∞ / ‖f‖∞` of the solve.
    pub residual: Option<f64>,
    /// Lagrange multiplier of the pure-Neumann border (0 for a compatible discrete problem).
    pub multiplier: Option<f64>,
    /// Constant added to the numerical pressure before measuring (pure Neumann).
    pub shift: Option<f64>,
    /// Estimate of the 1-norm condition number of the matrix solved (bordered for pure
    /// Neumann), by Hager's estimator on the LU of the solve; a lower bound.
    pub cond_est: Option<f64>,
    /// 1 if the matrix solved is symmetric to round-off (`|m_ij − m_ji| <= 1e-12 max|m|`),
    /// 0 if not.
    pub symmetric: Option<u64>,
    /// How the case ended.
    pub status: Status,
    /// Why it failed or was skipped; empty when ok.
    pub message: String,
    /// Named scalars: the harness's node counts, then the treatment's own diagnostics.
    pub diagnostics: Vec<(String, f64)>,
    /// Host that delivered the record (see [`crate::Provenance`]); not an input.
    pub host: String,
    /// Slurm job id (`SLURM_JOB_ID`), empty outside Slurm.
    pub slurm_job_id: String,
    /// Slurm array job id (`SLURM_ARRAY_JOB_ID`), empty outside a job array.
    pub slurm_array_job_id: String,
    /// Slurm array task id (`SLURM_ARRAY_TASK_ID`), empty outside a job array.
    pub slurm_array_task_id: String,
}
}

impl RunRecord {
    /// The record as text without what may differ between machines and runs (the timings and
    /// the provenance: host and Slurm ids): equal text, equal results. Debug prints the
    /// shortest representation of a float that round-trips, so equal text means equal bits.
    pub fn comparable(&self) -> String {
        let mut r = self.without_timings();
        for field in [
            &mut r.host,
            &mut r.slurm_job_id,
            &mut r.slurm_array_job_id,
            &mut r.slurm_array_task_id,
        ] {
            field.clear();
        }
        format!("{r:?}")
    }
}

/// The point values of one successful run.
///
/// Points are the fluid particles (kind `fluid`, or `band` when the treatment ties their value
/// to other unknowns), then the treatment's extra nodes (kind = their class, such as `wall`,
/// `G`, `D`, `M`) and its ghosts (`dummy`, `mirror`, …). Pressures are shifted by the run's
/// `shift`; the exact value at a point outside the domain is the exact solution's extension.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RunFields {
    /// Point x coordinates.
    pub x: Vec<f64>,
    /// Point y coordinates.
    pub y: Vec<f64>,
    /// Point kinds.
    pub kind: Vec<String>,
    /// Numerical pressure.
    pub p_num: Vec<f64>,
    /// Exact pressure.
    pub p_exact: Vec<f64>,
    /// `p_num − p_exact`.
    pub error: Vec<f64>,
    /// The treatment's boundary probes, in arc-length order.
    pub probes: ProbeFields,
}

/// Pressure read back on the boundary (the paper's Fig. 10).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ProbeFields {
    /// Arc-length coordinate along the boundary.
    pub arc_length: Vec<f64>,
    /// x coordinates.
    pub x: Vec<f64>,
    /// y coordinates.
    pub y: Vec<f64>,
    /// Numerical pressure (shifted).
    pub p_num: Vec<f64>,
    /// Exact pressure.
    pub p_exact: Vec<f64>,
}

impl RunRecord {
    /// The record without its wall-clock timings (every `*_s` column empty): the part that
    /// is bit-identical for any thread count and machine.
    pub fn without_timings(&self) -> RunRecord {
        RunRecord {
            setup_s: None,
            solve_s: None,
            particles_s: None,
            discretise_s: None,
            assemble_s: None,
            factor_s: None,
            iterate_s: None,
            evaluate_s: None,
            ..self.clone()
        }
    }
}

impl RunFields {
    /// Appends one point.
    pub(crate) fn push(&mut self, x: f64, y: f64, kind: &str, p_num: f64, p_exact: f64) {
        self.x.push(x);
        self.y.push(y);
        self.kind.push(kind.to_string());
        self.p_num.push(p_num);
        self.p_exact.push(p_exact);
        self.error.push(p_num - p_exact);
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

//! One case from start to finish: particles → discretisation → assembly → sparse LU →
//! errors.
//!
//! Entry point: [`run`]. The harness and the plugins' tests call it alike, so a case solved in
//! a test is solved exactly as the harness solves it.
//!
//! # note
//! [`run`] is deterministic: the same inputs give a bit-identical [`Outcome`] for any thread
//! count; only [`Timings`] differ.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use crate::{
    Assembled, BoundaryTreatment, Discretisation, Error, Evaluation, InteriorScheme, LatticeSpec,
    Particles, Problem, SchemeContext, Setup, SolveReport, Solver, assemble, evaluate_checked,
};

/// Wall-clock time of the phases of one case.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timings {
    /// Laying the particles.
    pub particles: Duration,
    /// Preparing the interior scheme ([`InteriorScheme::prepare`]) and the treatment's
    /// [`BoundaryTreatment::discretise`].
    pub discretise: Duration,
    /// [`assemble`].
    pub assemble: Duration,
    /// The sparse LU and the solve (the sum of the two fields below).
    pub solve: Duration,
    /// Of [`Timings::solve`]: the factorisation (LU) or the preconditioner (iterative).
    pub factorisation: Duration,
    /// Of [`Timings::solve`]: the triangular solves (LU) or the Krylov iterations.
    pub substitution: Duration,
    /// Evaluating the errors.
    pub evaluation: Duration,
}

impl Timings {
    /// Everything before the LU: particles, discretisation, assembly.
    pub fn setup(&self) -> Duration {
        self.particles + self.discretise + self.assemble
    }
}

/// Everything one case produced.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The fluid particles.
    pub particles: Particles,
    /// Spacing and support radius of the case.
    pub ctx: SchemeContext,
    /// The assembled system, with the treatment's discretisation.
    pub assembled: Assembled,
    /// The unknowns (the border excluded).
    pub solution: Vec<f64>,
    /// What the solve measured.
    pub report: SolveReport,
    /// Pressures and errors.
    pub evaluation: Evaluation,
    /// [`node_counts`], then the treatment's own diagnostics.
    pub diagnostics: Vec<(String, f64)>,
    /// Time per phase.
    pub timings: Timings,
}

/// Why a case stopped, with the diagnostics known by then (empty if the treatment did not
/// get to return its discretisation).
#[derive(Debug)]
pub struct Failure {
    /// What went wrong.
    pub error: Error,
    /// [`node_counts`] and the treatment's diagnostics, when the failure came after
    /// [`BoundaryTreatment::discretise`].
    pub diagnostics: Vec<(String, f64)>,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for Failure {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        std::error::Error::source(&self.error)
    }
}

impl From<Error> for Failure {
    fn from(error: Error) -> Self {
        Self {
            error,
            diagnostics: Vec::new(),
        }
    }
}

impl From<Failure> for Error {
    fn from(f: Failure) -> Self {
        f.error
    }
}

/// Runs one case: lays the particles of `lattice` in the problem's domain, prepares the
/// scheme `interior` once for the spacing and the support radius `re`, has `boundary`
/// discretise, assembles, solves by sparse LU and evaluates the errors against the exact
/// solution.
///
/// Capabilities are not checked here: call [`crate::Capabilities::missing_for`] first.
pub fn run(
    problem: &Problem,
    lattice: LatticeSpec,
    re: f64,
    boundary: &dyn BoundaryTreatment,
    interior: &dyn InteriorScheme,
) -> Result<Outcome, Failure> {
    run_with(problem, lattice, re, boundary, interior, &Solver::Lu)
}

/// [`run`] with the linear solver `solver` instead of sparse LU.
pub fn run_with(
    problem: &Problem,
    lattice: LatticeSpec,
    re: f64,
    boundary: &dyn BoundaryTreatment,
    interior: &dyn InteriorScheme,
    solver: &Solver,
) -> Result<Outcome, Failure> {
    let mut timings = Timings::default();
    let start = Instant::now();
    let particles = Particles::lattice(&problem.domain, lattice)?;
    // A solution singular somewhere in the domain is named here, not as a bad matrix row.
    problem.check_solution(&particles.positions, lattice.dr)?;
    timings.particles = start.elapsed();
    let start = Instant::now();
    let ctx = SchemeContext { dr: lattice.dr, re };
    let stencil = interior.prepare(&ctx)?;
    let setup = Setup {
        problem,
        particles: &particles,
        interior: &*stencil,
        ctx,
    };
    let disc = boundary.discretise(&setup)?;
    timings.discretise = start.elapsed();
    let mut diagnostics = node_counts(&disc, particles.len());
    diagnostics.extend(disc.diagnostics.iter().cloned());
    let start = Instant::now();
    let assembled = match assemble(&setup, disc) {
        Ok(a) => a,
        Err(error) => return Err(Failure { error, diagnostics }),
    };
    timings.assemble = start.elapsed();

    let start = Instant::now();
    let (solution, report, steps) = match assembled.system.solve_with(solver) {
        Ok(s) => s,
        Err(error) => {
            return Err(Failure {
                error: error.into(),
                diagnostics,
            });
        }
    };
    timings.solve = start.elapsed();
    timings.factorisation = steps.factorisation;
    timings.substitution = steps.solve;

    let start = Instant::now();
    let evaluation = match evaluate_checked(problem, &particles, &assembled, &solution, &ctx) {
        Ok(e) => e,
        Err(error) => return Err(Failure { error, diagnostics }),
    };
    timings.evaluation = start.elapsed();
    Ok(Outcome {
        particles,
        ctx,
        assembled,
        solution,
        report,
        evaluation,
        diagnostics,
        timings,
    })
}

/// The node counts of a discretisation: fluid particles, tied ones, extra nodes, ghosts and
/// probes, then extra nodes and ghosts by class (`extra.<class>`, `ghost.<class>`, in name
/// order).
pub fn node_counts(disc: &Discretisation, fluid: usize) -> Vec<(String, f64)> {
    let mut out = vec![
        ("fluid_particles".to_string(), fluid as f64),
        ("tied_particles".to_string(), disc.tied.len() as f64),
        ("extra_nodes".to_string(), disc.extra.len() as f64),
        ("ghosts".to_string(), disc.ghosts.len() as f64),
        ("probes".to_string(), disc.probes.len() as f64),
    ];
    let mut classes: BTreeMap<String, usize> = BTreeMap::new();
    for e in &disc.extra {
        *classes.entry(format!("extra.{}", e.class)).or_default() += 1;
    }
    for g in &disc.ghosts {
        *classes.entry(format!("ghost.{}", g.class)).or_default() += 1;
    }
    out.extend(classes.into_iter().map(|(k, v)| (k, v as f64)));
    out
}

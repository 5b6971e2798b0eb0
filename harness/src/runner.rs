//! Running cases: particles → discretisation → assembly → sparse LU → errors.
//!
//! Entry point: [`run_cases`], which runs every case in parallel (rayon) and returns the
//! records in case order with the convergence orders filled in. [`run_case`] runs one.
//!
//! # note
//! Every case is independent and deterministic (seeded particles, sequential LU, assembly
//! collected in a fixed order), so the records are bit-identical for any thread count; only
//! the timings differ. A case that fails, or even panics, is recorded as `failed` and the
//! others still run.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use bcbench_core::{BoundaryTreatment, InteriorScheme, LatticeSpec, pipeline};

use crate::case::digest;
use crate::{Built, Case, Registry, RegistryError, RunFields, RunRecord, Status};

/// How to run.
#[derive(Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Return the [`RunFields`] of every successful run (memory grows with the grid).
    pub keep_fields: bool,
    /// Called once per finished case, from the worker thread that ran it.
    pub progress: Option<&'a (dyn Fn(&RunRecord) + Sync)>,
    /// Write each solved case's system and solution under this directory (see
    /// [`crate::export`]); cases are then computed, never read from the cache.
    pub export_matrix: Option<&'a Path>,
}

impl std::fmt::Debug for RunOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("keep_fields", &self.keep_fields)
            .field("progress", &self.progress.is_some())
            .field("export_matrix", &self.export_matrix)
            .finish()
    }
}

/// Runs every case on the current rayon pool and returns `(record, fields)` in case order,
/// with `order_l2` / `order_linf` filled in per series (see [`fill_orders`]). The same as
/// [`crate::run_cached`] without a store.
pub fn run_cases(
    cases: &[Case],
    registry: &Registry,
    options: &RunOptions<'_>,
) -> Vec<(RunRecord, Option<RunFields>)> {
    crate::run_cached(cases, registry, None, options).0
}

/// A case with its plugins built from their parameters and its identity computed, once.
pub(crate) struct Prepared<'c> {
    case: &'c Case,
    boundary: Built<dyn BoundaryTreatment>,
    interior: Built<dyn InteriorScheme>,
    /// [`Case::canonical`] with the resolved parameters: what the case id and the cache key
    /// hash.
    pub(crate) canonical: String,
    /// The digest of `canonical`.
    pub(crate) case_id: String,
}

impl<'c> Prepared<'c> {
    /// Builds the case's plugins; an unregistered plugin or rejected parameters are an error.
    pub(crate) fn new(case: &'c Case, registry: &Registry) -> Result<Self, RegistryError> {
        let m = &case.method;
        let boundary = registry.build_boundary(&m.boundary, &m.boundary_params)?;
        let interior = registry.build_interior(&m.interior, &m.interior_params)?;
        let canonical = case.canonical(&boundary.params, &interior.params, true);
        let case_id = digest(&canonical);
        Ok(Self {
            case,
            boundary,
            interior,
            canonical,
            case_id,
        })
    }
}

/// How a case ended, before it is written into its record.
enum Outcome {
    Solved(Option<Box<RunFields>>),
    Skipped(String),
}

/// Runs one case. Never panics: errors and panics become a `failed` record.
pub fn run_case(
    case: &Case,
    registry: &Registry,
    keep_fields: bool,
) -> (RunRecord, Option<RunFields>) {
    match Prepared::new(case, registry) {
        Ok(prepared) => run_prepared(&prepared, keep_fields, None),
        Err(e) => {
            let raw = |t: &toml::Table| serde_json::to_value(t).unwrap_or_default();
            let (bp, ip) = (
                raw(&case.method.boundary_params),
                raw(&case.method.interior_params),
            );
            let mut record = blank_record(case, &bp, &ip, digest(&case.canonical(&bp, &ip, true)));
            record.message = e.to_string();
            (record, None)
        }
    }
}

/// Runs a prepared case. Never panics: errors and panics become a `failed` record.
pub(crate) fn run_prepared(
    prepared: &Prepared<'_>,
    keep_fields: bool,
    export: Option<&Path>,
) -> (RunRecord, Option<RunFields>) {
    let case = prepared.case;
    let mut record = blank_record(
        case,
        &prepared.boundary.params,
        &prepared.interior.params,
        prepared.case_id.clone(),
    );
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        execute(prepared, keep_fields, export, &mut record)
    }));
    let fields = match outcome {
        Ok(Ok(Outcome::Solved(fields))) => {
            record.status = Status::Ok;
            fields.map(|f| *f)
        }
        Ok(Ok(Outcome::Skipped(reason))) => {
            record.status = Status::Skipped;
            record.message = reason;
            None
        }
        // A treatment that declines the problem (a concave corner, Dirichlet data it cannot
        // take) has not failed: the case is outside what it claims to support.
        Ok(Err(e @ bcbench_core::Error::Unsupported { .. })) => {
            record.status = Status::Skipped;
            record.message = e.to_string();
            None
        }
        Ok(Err(e)) => {
            record.status = Status::Failed;
            record.message = e.to_string();
            None
        }
        Err(panic) => {
            let text = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic payload".into());
            record.status = Status::Failed;
            record.message = format!("panicked: {text}");
            None
        }
    };
    (record, fields)
}

/// A record holding the case's inputs, its identity and the given parameters, before any run:
/// `failed`, with no result.
fn blank_record(
    case: &Case,
    boundary_params: &serde_json::Value,
    interior_params: &serde_json::Value,
    case_id: String,
) -> RunRecord {
    let p = &case.problem;
    let prov = crate::Provenance::current();
    RunRecord {
        experiment: case.experiment.clone(),
        case_id,
        series_id: digest(&case.canonical(boundary_params, interior_params, false)),
        problem: p.name.clone(),
        shape: p.shape.describe(),
        solution: p.solution.describe(),
        bc: p.describe_bc(),
        boundary: case.method.boundary.clone(),
        interior: case.method.interior.clone(),
        label: case.method.label.clone(),
        boundary_params: boundary_params.to_string(),
        interior_params: interior_params.to_string(),
        n: case.resolution.nodes().map(|n| n as u64),
        re_factor: case.particles.re_factor,
        noise: case.particles.noise,
        clearance: case.particles.clearance,
        layout: case.particles.layout.as_str().to_string(),
        offset_x: case.particles.offset[0],
        offset_y: case.particles.offset[1],
        seed: case.seed,
        host: prov.host.clone(),
        slurm_job_id: prov.slurm_job_id.clone(),
        slurm_array_job_id: prov.slurm_array_job_id.clone(),
        slurm_array_task_id: prov.slurm_array_task_id.clone(),
        ..RunRecord::default()
    }
}

fn execute(
    prepared: &Prepared<'_>,
    keep_fields: bool,
    export: Option<&Path>,
    record: &mut RunRecord,
) -> Result<Outcome, bcbench_core::Error> {
    let (case, boundary, interior) = (prepared.case, &prepared.boundary, &prepared.interior);
    let method = &case.method;
    let problem = case.problem.build()?;
    let dr = case.resolution.spacing(&problem.domain)?;
    record.dr = Some(dr);
    let missing = boundary
        .plugin
        .capabilities()
        .missing_for(&problem, case.particles.noise, dr);
    if !missing.is_empty() {
        return Ok(Outcome::Skipped(format!(
            "`{}` does not support {}",
            method.boundary,
            missing.join(", ")
        )));
    }
    let spec = LatticeSpec {
        dr,
        clearance: case.particles.clearance,
        noise: case.particles.noise,
        seed: case.seed,
        layout: case.particles.layout,
        offset: case.particles.offset,
    };
    let re = case.particles.re_factor * dr;
    record.solver = method.solver.describe();
    let out = pipeline::run_with(
        &problem,
        spec,
        re,
        &*boundary.plugin,
        &*interior.plugin,
        &method.solver,
    )
    .map_err(|failure| {
        record.diagnostics = failure.diagnostics;
        failure.error
    })?;
    if let Some(dir) = export {
        crate::export::write_case(dir, record, &out)?;
    }
    let pipeline::Outcome {
        particles,
        assembled,
        solution: x,
        report,
        evaluation: ev,
        diagnostics,
        timings,
        ..
    } = out;
    record.diagnostics = diagnostics;
    record.setup_s = Some(timings.setup().as_secs_f64());
    record.solve_s = Some(timings.solve.as_secs_f64());
    record.particles_s = Some(timings.particles.as_secs_f64());
    record.discretise_s = Some(timings.discretise.as_secs_f64());
    record.assemble_s = Some(timings.assemble.as_secs_f64());
    record.factor_s = Some(timings.factorisation.as_secs_f64());
    record.iterate_s = Some(timings.substitution.as_secs_f64());
    record.evaluate_s = Some(timings.evaluation.as_secs_f64());
    record.iterations = report.iterations;
    record.solve_residual = Some(report.solve_residual);
    record.unknowns = Some(report.unknowns as u64);
    record.nnz = Some(report.nnz as u64);
    record.residual = Some(report.residual);
    record.multiplier = report.multiplier;
    record.cond_est = report.cond_est;
    record.symmetric = Some(u64::from(report.symmetric));
    record.grad_l2 = ev.grad_l2;
    record.shift = Some(ev.shift);
    record.l2 = Some(ev.fluid.l2);
    record.linf = Some(ev.fluid.linf);
    record.boundary_l2 = ev.boundary.map(|b| b.l2);
    record.boundary_linf = ev.boundary.map(|b| b.linf);
    if !keep_fields {
        return Ok(Outcome::Solved(None));
    }

    let mut fields = RunFields::default();
    for (i, p) in particles.positions.iter().enumerate() {
        let kind = if assembled.fluid_unknown[i].is_some() {
            "fluid"
        } else {
            "band"
        };
        fields.push(p.x, p.y, kind, ev.fluid_num[i], ev.fluid_exact[i]);
    }
    let disc = &assembled.discretisation;
    for (e, v) in disc.extra.iter().zip(assembled.extra_pressure(&x)) {
        let exact = problem.solution.value(e.position);
        fields.push(e.position.x, e.position.y, e.class, v + ev.shift, exact);
    }
    for (g, v) in disc.ghosts.iter().zip(assembled.ghost_pressure(&x)) {
        let exact = problem.solution.value(g.position);
        fields.push(g.position.x, g.position.y, g.class, v + ev.shift, exact);
    }
    for (k, probe) in disc.probes.iter().enumerate() {
        let pf = &mut fields.probes;
        pf.arc_length.push(probe.arc_length);
        pf.x.push(probe.position.x);
        pf.y.push(probe.position.y);
        pf.p_num.push(ev.probe_num[k]);
        pf.p_exact.push(ev.probe_exact[k]);
    }
    Ok(Outcome::Solved(Some(Box::new(fields))))
}

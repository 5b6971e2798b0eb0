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

/// Checks that the repeats of every repeated case (consecutive cases with more than one
/// [`Case::repeats`] and repeat indices 0, 1, …) gave the same results to the bit: the same record without
/// its identity, timings and provenance ([`RunRecord::comparable`] with the ids cleared) and,
/// where kept, the same pressures. A repeat that differs marks every record of its case
/// `failed`, saying which repeat differed: timings of a solve that is not deterministic do
/// not time the same work.
pub(crate) fn check_repeats(
    cases: &[Case],
    records: &mut [RunRecord],
    fields: &[Option<RunFields>],
) {
    let text = |r: &RunRecord| {
        let mut r = r.clone();
        r.case_id.clear();
        r.series_id.clear();
        r.comparable()
    };
    let bits = |f: &Option<RunFields>| {
        f.as_ref()
            .map(|f| f.p_num.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
    };
    let mut start = 0;
    while start < records.len() {
        let mut end = start + 1;
        while end < records.len()
            && cases[end].repeats > 1
            && cases[end].repeat == cases[end - 1].repeat + 1
        {
            end += 1;
        }
        let (first, first_bits) = (text(&records[start]), bits(&fields[start]));
        let differs = (start + 1..end).find(|&k| {
            let p = bits(&fields[k]);
            text(&records[k]) != first || (p.is_some() && first_bits.is_some() && p != first_bits)
        });
        if let Some(k) = differs {
            for r in &mut records[start..end] {
                r.status = Status::Failed;
                r.message = format!(
                    "repeat {} of {} gave other results than repeat 1 (the solve is not \
                     deterministic, so its timings do not time the same work)",
                    k - start + 1,
                    end - start
                );
            }
        }
        start = end;
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Manifest;

    fn cases(repeats: u32) -> Vec<Case> {
        let text = format!(
            r#"
[experiment]
name = "timing"
repeats = {repeats}
[[problem]]
name = "box"
shape = {{ kind = "rectangle", x0 = 0, y0 = 0, x1 = "2*pi", y1 = "2*pi" }}
[particles]
n = [11, 13]
[[method]]
boundary = "vpm"
interior = "mps"
"#
        );
        let registry = crate::test_registry();
        Manifest::parse(Path::new("timing.toml"), &text, &registry)
            .expect("valid manifest")
            .cases()
    }

    #[test]
    fn repeats_are_cases_of_their_own_with_identical_results() {
        let registry = crate::test_registry();
        let repeated = cases(3);
        assert_eq!(repeated.len(), 2 * 3);
        let repeat: Vec<u32> = repeated.iter().map(|c| c.repeat).collect();
        assert_eq!(repeat, [0, 1, 2, 0, 1, 2]);
        let options = RunOptions {
            keep_fields: true,
            ..Default::default()
        };
        let runs = run_cases(&repeated, &registry, &options);
        let ids: std::collections::BTreeSet<&str> =
            runs.iter().map(|r| r.0.case_id.as_str()).collect();
        assert_eq!(ids.len(), 6, "every repeat has its own id");
        for r in &runs {
            assert_eq!(r.0.status, Status::Ok, "{}", r.0.message);
        }
        assert_eq!(
            runs[0].0.l2.map(f64::to_bits),
            runs[2].0.l2.map(f64::to_bits)
        );
        // The orders are those of each repeat's own series, as without repeats.
        let once = run_cases(&cases(1), &registry, &options);
        assert_eq!(runs[3].0.order_l2, once[1].0.order_l2);
        assert!(runs[3].0.order_l2.is_some());
        // One case's id does not change with repeats = 1.
        assert_eq!(
            once[0].0.case_id,
            run_case(&cases(1)[0], &registry, false).0.case_id
        );
    }

    #[test]
    fn a_repeat_with_other_results_fails_its_case() {
        let cases = cases(3);
        let record = |l2: f64| RunRecord {
            status: Status::Ok,
            l2: Some(l2),
            setup_s: Some(l2),
            ..RunRecord::default()
        };
        let mut records = vec![
            record(0.5),
            record(0.5),
            record(0.5),
            record(0.25),
            record(0.25),
            record(0.25 * (1.0 + f64::EPSILON)),
        ];
        // Timings may differ between repeats.
        records[1].setup_s = Some(9.0);
        let fields = vec![None; 6];
        check_repeats(&cases, &mut records, &fields);
        assert!(records[..3].iter().all(|r| r.status == Status::Ok));
        for r in &records[3..] {
            assert_eq!(r.status, Status::Failed);
            assert!(
                r.message.starts_with("repeat 3 of 3 gave other results"),
                "{}",
                r.message
            );
        }
    }
}

//! One evaluation of a treatment's candidate parameters on the training manifest: its
//! supported cases run through the harness's runner, scored by [`objective`].

use std::sync::Arc;

use bcbench_core::{ParamValue, SearchRange, TunedParam};
use bcbench_harness::{Case, Manifest, MethodSpec, Registry, RunOptions, Status, run_cases};

use crate::TuneError;
use crate::protocol::{Objective, Sample, objective};

/// The boundary parameters of a candidate: every tuned parameter at its grid index.
pub fn candidate_params(tuned: &[TunedParam], point: &[usize]) -> toml::Table {
    let mut t = toml::Table::new();
    for (p, &k) in tuned.iter().zip(point) {
        let v = match p.range.value(k) {
            Some(ParamValue::Real(x)) => toml::Value::Float(x),
            Some(ParamValue::Bool(b)) => toml::Value::Boolean(b),
            Some(ParamValue::Name(n)) => toml::Value::String(n.to_string()),
            None => continue,
        };
        t.insert(p.name.to_string(), v);
    }
    t
}

/// The boundary parameters of `values` (stored JSON values, in the order of `tuned`), as a
/// manifest would write them; a value of no TOML type (null, array, object) is left out.
pub fn stored_params(
    tuned: &[bcbench_core::TunedParam],
    values: &[serde_json::Value],
) -> toml::Table {
    let mut t = toml::Table::new();
    for (p, v) in tuned.iter().zip(values) {
        // Every searched value is a real, a switch or a name (`ParamValue`): a number is a real.
        let value = match v {
            serde_json::Value::Bool(b) => toml::Value::Boolean(*b),
            serde_json::Value::Number(x) => match x.as_f64() {
                Some(f) => toml::Value::Float(f),
                None => continue,
            },
            serde_json::Value::String(s) => toml::Value::String(s.clone()),
            _ => continue,
        };
        t.insert(p.name.to_string(), value);
    }
    t
}

/// The ranges of `tuned`, in order.
pub fn ranges(tuned: &[TunedParam]) -> Vec<SearchRange> {
    tuned.iter().map(|t| t.range).collect()
}

/// The training cases of `boundary` in `manifest` (its methods with that treatment).
pub fn training_cases(manifest: &Manifest, boundary: &str) -> Vec<Case> {
    manifest
        .cases()
        .into_iter()
        .filter(|c| c.method.boundary == boundary)
        .collect()
}

/// Runs `cases` with the boundary parameters `params` (an empty table: the code defaults)
/// and scores them. A case whose problem needs what the treatment, built with `params`,
/// does not declare (its capabilities) is left out; a supported case that fails or is
/// declined at run time is unsolved.
pub fn evaluate(
    registry: &Registry,
    boundary: &str,
    cases: &[Case],
    params: &toml::Table,
) -> Result<Objective, TuneError> {
    let built = registry
        .build_boundary(boundary, params)
        .map_err(|e| TuneError::Candidate {
            treatment: boundary.to_string(),
            params: params.to_string(),
            message: e.to_string(),
        })?;
    let caps = built.plugin.capabilities();
    let mut methods: Vec<(Arc<MethodSpec>, Arc<MethodSpec>)> = Vec::new();
    let mut supported: Vec<Case> = Vec::with_capacity(cases.len());
    for case in cases {
        let problem = case.problem.build().map_err(|e| TuneError::Training {
            message: format!("problem `{}`: {e}", case.problem.name),
        })?;
        let dr = case
            .resolution
            .spacing(&problem.domain)
            .map_err(|e| TuneError::Training {
                message: format!("problem `{}`: {e}", case.problem.name),
            })?;
        if !caps
            .missing_for(&problem, case.particles.noise, dr)
            .is_empty()
        {
            continue;
        }
        let method = match methods.iter().find(|(a, _)| Arc::ptr_eq(a, &case.method)) {
            Some((_, m)) => Arc::clone(m),
            None => {
                let m = Arc::new(MethodSpec {
                    boundary_params: params.clone(),
                    ..(*case.method).clone()
                });
                methods.push((Arc::clone(&case.method), Arc::clone(&m)));
                m
            }
        };
        supported.push(Case {
            method,
            ..case.clone()
        });
    }
    let records = run_cases(&supported, registry, &RunOptions::default());
    let mut samples = Vec::with_capacity(records.len());
    let mut unsolved = 0;
    for (case, (record, _)) in supported.iter().zip(&records) {
        match (record.status, record.l2) {
            (Status::Ok, Some(l2)) => samples.push(Sample {
                group: format!(
                    "{} n={} {}",
                    case.problem.name,
                    record
                        .n
                        .map_or_else(|| format!("{:?}", record.dr), |n| n.to_string()),
                    case.method.interior
                ),
                l2,
            }),
            _ => unsolved += 1,
        }
    }
    Ok(objective(&samples, unsolved))
}

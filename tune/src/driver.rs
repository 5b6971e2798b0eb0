//! `bcbench tune`: every tuned treatment of the training manifest searched by the protocol,
//! and the outcome written (the evaluation logs first, then `tuned.json` with their hashes).

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use bcbench_core::SearchRange;
use bcbench_harness::{InputKind, Manifest, Registry, read_text, sha256_hex, write_atomic};

use crate::TuneError;
use crate::protocol::{BUDGET, LATIN_POINTS, OBJECTIVE, Objective, SEED};
use crate::search::{Outcome, search};
use crate::stored::{
    FORMAT, ParamOutcome, ProtocolInfo, TUNED_FILE, TrainingInfo, TreatmentOutcome, TunedFile,
};
use crate::training::{candidate_params, evaluate, ranges, stored_params, training_cases};

/// The search, in words, for the stored file.
pub const SEARCH: &str = "seeded Latin hypercube of 10 points over the grid of every tuned \
     parameter (SplitMix64, seed 2183), then coordinate refinement from its best point (real \
     ranges: +-step grid points, step from a quarter of the range halved after a round \
     without improvement; choices: every other value), 20 evaluations at most; the best \
     point replaces the previous defaults only if its objective is strictly lower";

fn range_text(r: &SearchRange) -> String {
    match r {
        SearchRange::Real { lo, hi, step } => format!("[{lo}, {hi}] step {step}"),
        SearchRange::Choice(c) => c.iter().map(param_text).collect::<Vec<_>>().join(" or "),
    }
}

/// A candidate value as the logs and the stored ranges write it (a name unquoted).
fn param_text(v: &bcbench_core::ParamValue) -> String {
    match v {
        bcbench_core::ParamValue::Real(x) => x.to_string(),
        bcbench_core::ParamValue::Bool(b) => b.to_string(),
        bcbench_core::ParamValue::Name(n) => n.to_string(),
    }
}

fn log_row(out: &mut String, index: &str, phase: &str, o: &Objective, values: &[String]) {
    let _ = writeln!(
        out,
        "{index},{phase},{:.6},{:.6},{:.6},{},{},{}",
        o.value,
        o.median_log10_l2,
        o.spread,
        o.solved,
        o.unsolved,
        values.join(",")
    );
}

/// Tunes every treatment of the training manifest `training` (a path relative to the
/// working directory, the repository root) and writes the logs and `tuned.json` into `out`.
/// `progress` receives one line per evaluation.
pub fn tune(
    registry: &Registry,
    training: &Path,
    out: &Path,
    progress: &dyn Fn(&str),
) -> Result<TunedFile, TuneError> {
    let start = Instant::now();
    let text = read_text(training, InputKind::MANIFEST)?;
    let manifest = Manifest::load(training, registry)?;
    let previous_file = TunedFile::load(out).ok();
    let mut names: Vec<String> = Vec::new();
    for m in &manifest.methods {
        if !names.contains(&m.boundary) {
            names.push(m.boundary.clone());
        }
    }
    let mut treatments = Vec::new();
    for name in &names {
        let (tuning, keys) = registry
            .boundary_tuning(name)
            .ok_or_else(|| TuneError::Training {
                message: format!(
                    "`{name}` in {} declares no tuning (Plugin::TUNING)",
                    training.display()
                ),
            })?;
        tuning.validate(keys).map_err(|e| TuneError::Declaration {
            treatment: name.clone(),
            source: e,
        })?;
        let cases = training_cases(&manifest, name);
        let defaults = registry
            .build_boundary(name, &toml::Table::new())
            .map_err(|e| TuneError::Training {
                message: format!("`{name}` at its defaults: {e}"),
            })?
            .params;
        let current: Vec<serde_json::Value> = tuning
            .tuned
            .iter()
            .map(|t| defaults.get(t.name).cloned().unwrap_or_default())
            .collect();
        // The previous defaults: those stored before, when the code defaults are the values
        // that tuning chose (a rerun); else the code defaults now. Either way their objective
        // is measured with the code as it is now.
        let carried = previous_file
            .as_ref()
            .and_then(|f| f.treatment(name))
            .filter(|t| {
                t.params.len() == current.len()
                    && t.params.iter().zip(&current).all(|(p, c)| p.value == *c)
            });
        let (previous, previous_objective) = match carried {
            Some(t) => {
                let previous: Vec<serde_json::Value> =
                    t.params.iter().map(|p| p.previous.clone()).collect();
                let params = stored_params(tuning.tuned, &previous);
                let o = evaluate(registry, name, &cases, &params)?;
                progress(&format!("{name}: previous defaults J = {:.4}", o.value));
                (previous, o)
            }
            None => {
                let o = evaluate(registry, name, &cases, &toml::Table::new())?;
                progress(&format!("{name}: defaults J = {:.4}", o.value));
                (current.clone(), o)
            }
        };
        let outcome: Outcome = search(&ranges(tuning.tuned), BUDGET, LATIN_POINTS, SEED, |p| {
            let params = candidate_params(tuning.tuned, p);
            let o = evaluate(registry, name, &cases, &params)?;
            progress(&format!("{name}: {params} J = {:.4}", o.value).replace('\n', ", "));
            Ok::<_, TuneError>(o)
        })?;
        let value_text = |t: &bcbench_core::TunedParam, k: usize| {
            t.range.value(k).map(|v| param_text(&v)).unwrap_or_default()
        };
        let mut log =
            String::from("evaluation,phase,objective,median_log10_l2,spread,solved,unsolved");
        for t in tuning.tuned {
            log.push(',');
            log.push_str(t.name);
        }
        log.push('\n');
        let prev_text: Vec<String> = previous.iter().map(|v| v.to_string()).collect();
        log_row(
            &mut log,
            "-",
            "previous-defaults",
            &previous_objective,
            &prev_text,
        );
        for (i, e) in outcome.evaluations.iter().enumerate() {
            let values: Vec<String> = tuning
                .tuned
                .iter()
                .zip(&e.point)
                .map(|(t, &k)| value_text(t, k))
                .collect();
            log_row(&mut log, &i.to_string(), e.phase, &e.objective, &values);
        }
        let log_name = format!("{name}.csv");
        write_atomic(&out.join(&log_name), log.as_bytes()).map_err(|e| TuneError::Write {
            file: out.join(&log_name).display().to_string(),
            message: e.to_string(),
        })?;
        // Among candidates of exactly the best objective, the code defaults' point if it is
        // one of them (a default changes only on a strict improvement), else the first.
        let default_point: Option<Vec<usize>> = tuning
            .tuned
            .iter()
            .zip(&current)
            .map(|(t, c)| {
                (0..t.range.len()).find(|&k| {
                    let v = candidate_params(std::slice::from_ref(t), &[k]);
                    v.get(t.name)
                        .and_then(|v| serde_json::to_value(v).ok())
                        .as_ref()
                        == Some(c)
                })
            })
            .collect();
        let best_value = outcome
            .evaluations
            .get(outcome.best)
            .map(|e| e.objective.value);
        let best_index = outcome
            .evaluations
            .iter()
            .position(|e| {
                Some(e.objective.value) == best_value && Some(&e.point) == default_point.as_ref()
            })
            .unwrap_or(outcome.best);
        let best = outcome
            .evaluations
            .get(best_index)
            .ok_or_else(|| TuneError::Training {
                message: format!("`{name}`: the search made no evaluation"),
            })?;
        // The search's best replaces the previous defaults only if it is strictly better on
        // the training set: the protocol never returns values that the previous defaults
        // beat (the search itself never sees them).
        let keep_previous = previous_objective.value <= best.objective.value;
        let chosen = candidate_params(tuning.tuned, &best.point);
        let params = tuning
            .tuned
            .iter()
            .zip(previous)
            .map(|(t, previous)| ParamOutcome {
                name: t.name.to_string(),
                value: if keep_previous {
                    previous.clone()
                } else {
                    chosen
                        .get(t.name)
                        .and_then(|v| serde_json::to_value(v).ok())
                        .unwrap_or_default()
                },
                previous,
                range: range_text(&t.range),
            })
            .collect();
        let objective = if keep_previous {
            previous_objective
        } else {
            best.objective
        };
        treatments.push(TreatmentOutcome {
            name: name.clone(),
            interiors: manifest
                .methods
                .iter()
                .filter(|m| m.boundary == *name)
                .map(|m| m.interior.clone())
                .collect(),
            cases: cases.len(),
            evaluations: outcome.evaluations.len(),
            objective,
            previous_objective,
            params,
            fixed: tuning
                .fixed
                .iter()
                .map(|f| (f.name.to_string(), f.source.to_string()))
                .collect(),
            log: log_name,
            log_sha256: sha256_hex(log.as_bytes()),
        });
    }
    let file = TunedFile {
        format: FORMAT,
        protocol: ProtocolInfo {
            objective: OBJECTIVE.to_string(),
            budget: BUDGET,
            latin_points: LATIN_POINTS,
            seed: SEED,
            search: SEARCH.to_string(),
        },
        training: TrainingInfo {
            manifest: training.display().to_string(),
            sha256: sha256_hex(text.as_bytes()),
        },
        wall_time_s: (start.elapsed().as_secs_f64() * 10.0).round() / 10.0,
        treatments,
    };
    let json = serde_json::to_string_pretty(&file).map_err(|e| TuneError::Write {
        file: TUNED_FILE.into(),
        message: e.to_string(),
    })?;
    write_atomic(&out.join(TUNED_FILE), format!("{json}\n").as_bytes()).map_err(|e| {
        TuneError::Write {
            file: out.join(TUNED_FILE).display().to_string(),
            message: e.to_string(),
        }
    })?;
    Ok(file)
}

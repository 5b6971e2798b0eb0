//! The conformance kit: a fixed battery of checks run on any registered method pair, judged
//! against documented bands, and printed as a scorecard.
//!
//! Entry point: [`run_checks`] plans the [`Battery`] for each [`Pair`] as plain [`crate::Case`]
//! values, runs all of them in one [`crate::run_cases`] call (so pairs run in parallel), and
//! judges each check's runs with [`Bands`] into a [`Scorecard`]. The kit knows no plugin:
//! it reads the [`Registry`] for names and lets the runner build and run them.
//!
//! The checks, per pair (see `battery` for the problems and `bands` for the limits):
//!
//! | check | problems | figure | verdict |
//! |---|---|---|---|
//! | patch | quadratic on box, triangle, polygon; Neumann and Dirichlet | L2 error | grade: `exact` below 1e-8, else `inexact` |
//! | convergence | Taylor–Green and `exp(x/3)·sin(y/2) + x²/7` on box and triangle; Neumann and Dirichlet | global L2 order | pass at or above 0.8 |
//! | robustness | Taylor–Green on the box, 10 seeds of 0.1 dr noise; Neumann and Dirichlet | max / median L2 | pass below 5 |
//! | sharp | `exp-sin` on a wedge at the declared smallest angle (else 10°) and a channel at the declared thinnest gap (else 2 dr), 3 lattice offsets; Neumann and Dirichlet | max L2 | pass below 1 |
//!
//! # note
//! Pass/fail checks are what any correct treatment must satisfy whatever its order: it
//! solves, its error is finite, it converges on smooth solutions, and no particle layout
//! breaks it. Exactness for quadratics separates consistent treatments from first-order
//! ones, but plugins do not declare their order, so it is reported as a grade and never
//! fails a run. A run passes iff no check fails; declined checks are skipped with the
//! treatment's reason. A failure that a plugin of the pair declares ([`KnownLimitation`]) is an
//! `xfail` and a declared check that passes an `xpass`; neither fails the run.

pub use bands::{Bands, Judgement, Verdict};
pub use battery::{Battery, CheckKind, Pair};
pub use limitations::{Declared, KnownLimitation};
pub use scorecard::{CheckResult, Counts, ReportFormat, Scorecard};

use crate::{PluginKind, Registry, RegistryError, RunOptions, RunRecord, run_cases};

pub use command::check_command;

mod bands;
mod battery;
mod command;
mod limitations;
mod scorecard;
mod sharp;

/// Every registered boundary treatment with every registered interior scheme, in name order.
pub fn all_pairs(registry: &Registry) -> Vec<Pair> {
    let interiors = registry.names(PluginKind::Interior);
    registry
        .names(PluginKind::Boundary)
        .iter()
        .flat_map(|b| interiors.iter().map(move |i| Pair::new(b, i)))
        .collect()
}

/// Checks that both plugins of `pair` are registered.
pub fn validate_pair(registry: &Registry, pair: &Pair) -> Result<(), RegistryError> {
    for (kind, name) in [
        (PluginKind::Boundary, &pair.boundary),
        (PluginKind::Interior, &pair.interior),
    ] {
        if !registry.contains(kind, name) {
            return Err(RegistryError::Unknown {
                kind,
                name: name.clone(),
                valid: registry.names(kind),
            });
        }
    }
    Ok(())
}

/// Runs the battery on every pair and judges it. `options.progress` sees every finished run;
/// fields are never kept. Deterministic: the scorecard does not depend on the thread count.
pub fn run_checks(
    registry: &Registry,
    pairs: &[Pair],
    battery: &Battery,
    options: &RunOptions<'_>,
) -> Scorecard {
    let planned: Vec<(Pair, Vec<battery::PlannedCheck>)> = pairs
        .iter()
        .map(|p| {
            let layout = registry.natural_layout(&p.boundary);
            (
                p.clone(),
                battery.plan(p, layout, registry.sharpness(&p.boundary)),
            )
        })
        .collect();
    let cases: Vec<crate::Case> = planned
        .iter()
        .flat_map(|(_, checks)| checks.iter().flat_map(|c| c.cases.iter().cloned()))
        .collect();
    let options = RunOptions {
        keep_fields: false,
        ..*options
    };
    let records: Vec<RunRecord> = run_cases(&cases, registry, &options)
        .into_iter()
        .map(|(r, _)| r)
        .collect();
    let mut next = 0;
    let mut results = Vec::new();
    for (pair, checks) in planned {
        for check in checks {
            let runs: Vec<&RunRecord> = records[next..next + check.cases.len()].iter().collect();
            next += check.cases.len();
            let bands = &battery.bands;
            let judgement = match check.kind {
                CheckKind::Patch => bands.judge_patch(&runs),
                CheckKind::Convergence => bands.judge_convergence(&runs),
                CheckKind::Robustness => bands.judge_robustness(&runs),
                CheckKind::Sharp => bands.judge_sharp(&runs),
            };
            let bc = battery::condition_name(check.bc);
            let problem = (check.shape, check.solution, bc);
            let judgement = limitations::apply(
                judgement,
                registry.known_limitation(&pair, check.kind, problem),
            );
            results.push(CheckResult {
                pair: pair.clone(),
                kind: check.kind,
                shape: check.shape.into(),
                solution: check.solution.into(),
                bc: bc.into(),
                judgement,
            });
        }
    }
    Scorecard {
        bands: battery.bands,
        results,
    }
}

/// The battery's case count for `pairs`, for progress bars.
pub fn case_count(pairs: &[Pair], battery: &Battery) -> usize {
    pairs
        .iter()
        .map(|p| {
            battery
                .plan(
                    p,
                    bcbench_core::Layout::default(),
                    bcbench_core::Sharpness::ANY,
                )
                .iter()
                .map(|c| c.cases.len())
                .sum::<usize>()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_pairs_is_the_product_in_name_order() {
        let registry = crate::test_registry();
        let pairs = all_pairs(&registry);
        let b = registry.names(PluginKind::Boundary);
        let i = registry.names(PluginKind::Interior);
        assert_eq!(pairs.len(), b.len() * i.len());
        assert_eq!(pairs[0], Pair::new(&b[0], &i[0]));
        let mut sorted = pairs.clone();
        sorted.sort();
        assert_eq!(pairs, sorted);
    }

    #[test]
    fn unknown_pairs_are_rejected_with_the_valid_names() {
        let registry = crate::test_registry();
        let err = validate_pair(&registry, &Pair::new("nope", "mps")).unwrap_err();
        assert!(
            err.to_string().contains("no boundary plugin named `nope`"),
            "{err}"
        );
        let err = validate_pair(&registry, &Pair::new("vpm", "nope")).unwrap_err();
        assert!(err.to_string().contains("`mps`"), "{err}");
        assert!(validate_pair(&registry, &Pair::new("vpm", "mps")).is_ok());
    }

    #[test]
    fn case_count_follows_the_battery() {
        let b = Battery::default();
        // 6 patch runs, 8 series of 3 grids, 2 × 10 seeds, 4 sharp checks of 3 offsets.
        assert_eq!(case_count(&[Pair::new("a", "b")], &b), 6 + 24 + 20 + 12);
    }
}

//! `bcbench check`: the battery on the named pairs (or all of them), the scorecard on the
//! output, and an error iff a supported check failed, so the exit status tells CI the result.

use std::io::Write;
use std::time::Instant;

use super::{Battery, Pair, ReportFormat, Scorecard, all_pairs, case_count, run_checks};
use crate::{Error, Registry, RunOptions, RunRecord};

/// The command's outcome as a result: `Ok` iff every supported check passed.
pub(crate) fn verdict(card: &Scorecard) -> Result<(), Error> {
    if card.passed() {
        Ok(())
    } else {
        Err(Error::ChecksFailed {
            failed: card.counts().failed,
            checks: card.results.len(),
        })
    }
}

/// `bcbench check`: runs the default battery on `pairs` (every registered pair with `all`) with `threads`
/// workers, writes the scorecard in `format` to `out` and the elapsed time to stderr.
pub fn check_command(
    registry: &Registry,
    pairs: &[Pair],
    all: bool,
    format: ReportFormat,
    threads: Option<u16>,
    out: &mut dyn Write,
) -> Result<(), Error> {
    let pairs = if all {
        all_pairs(registry)
    } else {
        pairs.to_vec()
    };
    for pair in &pairs {
        super::validate_pair(registry, pair)?;
    }
    let battery = Battery::default();
    let bar = crate::progress_bar(case_count(&pairs, &battery), "", "check runs");
    let tick = |r: &RunRecord| {
        bar.set_message(format!("{}/{}", r.boundary, r.interior));
        bar.inc(1);
    };
    let options = RunOptions {
        keep_fields: false,
        progress: Some(&tick),
        export_matrix: None,
    };
    let start = Instant::now();
    let card = crate::with_threads(threads, || run_checks(registry, &pairs, &battery, &options))?;
    bar.finish_and_clear();
    write!(out, "{}", card.render(format))?;
    out.flush()?;
    eprintln!(
        "ran {} cases of the battery in {:.1} s",
        case_count(&pairs, &battery),
        start.elapsed().as_secs_f64()
    );
    verdict(&card)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Bands, CheckKind, CheckResult, Judgement, Verdict};

    fn card(verdicts: Vec<Verdict>) -> Scorecard {
        let results = verdicts
            .into_iter()
            .map(|verdict| CheckResult {
                pair: Pair::new("b", "i"),
                kind: CheckKind::Convergence,
                shape: "box".into(),
                solution: "taylor-green".into(),
                bc: "neumann".into(),
                judgement: Judgement {
                    figure: None,
                    verdict,
                    detail: String::new(),
                },
            })
            .collect();
        Scorecard {
            bands: Bands::default(),
            results,
        }
    }

    #[test]
    fn exit_status_fails_iff_a_check_fails() {
        let ok = card(vec![
            Verdict::Pass,
            Verdict::Skipped("declined".into()),
            Verdict::Inexact,
            Verdict::Exact,
        ]);
        assert!(verdict(&ok).is_ok());
        let bad = card(vec![Verdict::Pass, Verdict::Fail("order 0.1".into())]);
        let err = verdict(&bad).unwrap_err();
        assert!(matches!(
            err,
            Error::ChecksFailed {
                failed: 1,
                checks: 2
            }
        ));
        assert_eq!(err.to_string(), "1 of 2 conformance checks failed");
    }
}

//! The expected bands of the conformance checks, and the judgement of a check's runs against
//! them.
//!
//! Three figures are measured, each on the relative L2 error of the fluid particles (paper
//! Eq. 29):
//!
//! - *patch test*: the error itself, for a quadratic pressure. A second-order consistent
//!   treatment reproduces a quadratic to round-off, so below [`Bands::exact`] the grade is
//!   `exact`; above it the pair is graded `inexact`. This is a grade, not a failure: a
//!   first-order treatment (a mirror or dummy-particle copy rule) is not wrong, only less
//!   accurate.
//! - *convergence*: the least-squares slope of `log e` against `log dr` over the battery's
//!   resolutions (the paper's "global" order). Any consistent discretisation of a smooth
//!   problem converges, so an order below [`Bands::min_order`] is a failure.
//! - *robustness*: the spread `max e / median e` over the perturbed-particle seeds. A
//!   treatment that is stable on irregular particles gives errors of one size for every
//!   seed; one seed far above the others (a near-singular stencil, a lost neighbour) is a
//!   failure above [`Bands::max_spread`].
//!
//! # note
//! Before any figure is judged, every run of the check must have solved with a finite error.
//! A run the treatment declines (its capabilities, or an `Error::Unsupported`) makes the
//! whole check skipped, with the treatment's reason; any other failure fails the check.

use bcbench_core::{convergence_orders, global_order};

use crate::{RunRecord, Status};

/// The limits the checks are judged against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bands {
    /// Below this relative L2 error a quadratic is reproduced exactly (round-off of an LU
    /// solve on a few thousand unknowns is 1e-14 to 1e-12; 1e-8 leaves four orders of
    /// margin and is still six orders below the error of a first-order treatment). Default
    /// `1e-8`.
    pub exact: f64,
    /// The least global L2 order that counts as converging. First-order treatments measure
    /// 0.9–1.2 on the battery's grids (paper Table 1: MPS-VPM 1.16); 0.8 accepts them with a
    /// margin for pre-asymptotic grids and rejects a stalled error (order near 0). Default
    /// `0.8`.
    pub min_order: f64,
    /// The largest `max / median` ratio of the L2 error over the noisy seeds. Over the 50
    /// seeds of the paper's Fig. 7, max over mean is about 1.4 for MPS-LRBP (0.05–0.25, mean
    /// 0.18) and 1.1 for MPS-VPM (0.27–0.35, mean 0.32); 5 flags only a seed several times
    /// worse than the typical one. Default `5`.
    pub max_spread: f64,
    /// The largest relative L2 error of a sharp-geometry run (see `sharp`): an error as
    /// large as the solution itself means the run solved but not the problem. Default `1`.
    pub max_sharp_error: f64,
}

impl Default for Bands {
    fn default() -> Self {
        Self {
            exact: 1e-8,
            min_order: 0.8,
            max_spread: 5.0,
            max_sharp_error: 1.0,
        }
    }
}

/// The outcome of one check.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// A pass/fail check that met its band.
    Pass,
    /// A check that missed its band, or whose runs did not all solve; with the reason.
    Fail(String),
    /// A check the treatment declines for this problem; with the treatment's reason.
    Skipped(String),
    /// A graded check within the exactness band.
    Exact,
    /// A graded check that solved but is above the exactness band.
    Inexact,
    /// A pass/fail check that missed its band, as a plugin of the pair declares it will
    /// ([`crate::KnownLimitation`]): shown, not a failure of the run.
    XFail {
        /// Why the check failed, as measured.
        failure: String,
        /// The plugin that declared the limitation.
        plugin: String,
        /// The declared reason.
        reason: String,
        /// The declared numbers.
        numbers: String,
    },
    /// A check that passed although a plugin of the pair declares it fails: shown, so that
    /// the stale declaration is noticed, but not a failure of the run.
    XPass {
        /// The plugin that declared the limitation.
        plugin: String,
        /// The declared reason.
        reason: String,
    },
}

impl Verdict {
    /// The word printed in the scorecard.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Pass => "pass",
            Self::Fail(_) => "FAIL",
            Self::Skipped(_) => "skipped",
            Self::Exact => "exact",
            Self::Inexact => "inexact",
            Self::XFail { .. } => "xfail",
            Self::XPass { .. } => "xpass",
        }
    }

    /// The reason of a failure, skip, expected failure or unexpected pass.
    pub fn reason(&self) -> Option<String> {
        match self {
            Self::Fail(r) | Self::Skipped(r) => Some(r.clone()),
            Self::XFail {
                failure,
                plugin,
                reason,
                numbers,
            } => Some(format!(
                "{failure}; known limitation of `{plugin}`: {reason} (declared: {numbers})"
            )),
            Self::XPass { plugin, reason } => Some(format!(
                "passed, but `{plugin}` declares it a known limitation: {reason}"
            )),
            _ => None,
        }
    }

    /// Whether this verdict makes the battery fail.
    pub fn is_failure(&self) -> bool {
        matches!(self, Self::Fail(_))
    }
}

/// A judged check: the measured figure, what it was compared with, the verdict and the
/// numbers behind the figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgement {
    /// The measured figure, if the runs got that far.
    pub figure: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
    /// The values behind the figure (errors per grid, median and max over seeds).
    pub detail: String,
}

/// Where a run sits in its check: its resolution, and its seed when the check has several.
fn locate(r: &RunRecord) -> String {
    let n = r.n.map_or_else(|| "-".to_string(), |n| n.to_string());
    format!("n = {n}, seed {}", r.seed)
}

/// The verdict forced by the runs' statuses, if any: a real failure first, then a decline.
pub(super) fn screen(runs: &[&RunRecord]) -> Option<Verdict> {
    // The runner records a treatment's `Error::Unsupported` as skipped, like a capability
    // mismatch: both are declines, not failures.
    let declined = |r: &RunRecord| r.status == Status::Skipped;
    if let Some(r) = runs
        .iter()
        .find(|r| r.status == Status::Failed && !declined(r))
    {
        return Some(Verdict::Fail(format!("{}: {}", locate(r), r.message)));
    }
    if let Some(r) = runs.iter().find(|r| declined(r)) {
        return Some(Verdict::Skipped(r.message.clone()));
    }
    if let Some(r) = runs.iter().find(|r| !r.l2.is_some_and(f64::is_finite)) {
        return Some(Verdict::Fail(format!(
            "{}: the L2 error is not a finite number",
            locate(r)
        )));
    }
    if runs.is_empty() {
        return Some(Verdict::Fail("the check has no runs".into()));
    }
    None
}

fn l2(r: &RunRecord) -> f64 {
    r.l2.unwrap_or(f64::NAN)
}

pub(super) fn stopped(verdict: Verdict) -> Judgement {
    Judgement {
        figure: None,
        verdict,
        detail: String::new(),
    }
}

/// The median of finite values (the mean of the middle two for an even count).
pub(crate) fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[m],
        _ => 0.5 * (v[m - 1] + v[m]),
    }
}

impl Bands {
    /// The patch test: the largest L2 error over the runs, graded against [`Self::exact`].
    pub fn judge_patch(&self, runs: &[&RunRecord]) -> Judgement {
        if let Some(v) = screen(runs) {
            return stopped(v);
        }
        let e = runs.iter().map(|r| l2(r)).fold(0.0, f64::max);
        let linf = runs
            .iter()
            .map(|r| r.linf.unwrap_or(f64::NAN))
            .fold(0.0, f64::max);
        Judgement {
            figure: Some(e),
            verdict: if e < self.exact {
                Verdict::Exact
            } else {
                Verdict::Inexact
            },
            detail: format!("Linf {linf:.2e}"),
        }
    }

    /// Convergence: the global L2 order over the runs (one per resolution), which must be at
    /// least [`Self::min_order`]. An error already at round-off on the finest grid has no
    /// meaningful order and passes.
    pub fn judge_convergence(&self, runs: &[&RunRecord]) -> Judgement {
        if let Some(v) = screen(runs) {
            return stopped(v);
        }
        let mut sorted: Vec<&RunRecord> = runs.to_vec();
        sorted.sort_by(|a, b| {
            b.dr.unwrap_or(f64::NAN)
                .total_cmp(&a.dr.unwrap_or(f64::NAN))
        });
        let h: Vec<f64> = sorted.iter().map(|r| r.dr.unwrap_or(f64::NAN)).collect();
        let e: Vec<f64> = sorted.iter().map(|r| l2(r)).collect();
        let linf: Vec<f64> = sorted.iter().map(|r| r.linf.unwrap_or(f64::NAN)).collect();
        let errors: Vec<String> = e.iter().map(|v| format!("{v:.2e}")).collect();
        // Local orders show what the least-squares slope averages away (a bump on one grid).
        let local: Vec<String> = convergence_orders(&h, &e)
            .iter()
            .flatten()
            .map(|o| format!("{o:.2}"))
            .collect();
        let linf_order =
            global_order(&h, &linf).map_or_else(|| "-".to_string(), |o| format!("{o:.2}"));
        let detail = format!(
            "L2 {} (local orders {}); Linf order {linf_order}",
            errors.join(" → "),
            local.join(", ")
        );
        let order = global_order(&h, &e);
        let finest = e.last().copied().unwrap_or(f64::NAN);
        let verdict = match order {
            _ if finest < self.exact => Verdict::Pass,
            Some(o) if o >= self.min_order => Verdict::Pass,
            Some(o) => Verdict::Fail(format!(
                "order {o:.2} is below {}: the error does not decrease with dr",
                self.min_order
            )),
            None => Verdict::Fail("the order is undefined (fewer than two grids)".into()),
        };
        Judgement {
            figure: order,
            verdict,
            detail,
        }
    }

    /// Robustness: `max / median` of the L2 error over the seeds, which must stay below
    /// [`Self::max_spread`]. Errors all at round-off pass.
    pub fn judge_robustness(&self, runs: &[&RunRecord]) -> Judgement {
        if let Some(v) = screen(runs) {
            return stopped(v);
        }
        let e: Vec<f64> = runs.iter().map(|r| l2(r)).collect();
        let max = e.iter().copied().fold(0.0, f64::max);
        let med = median(&e);
        let spread = max / med;
        let worst = runs
            .iter()
            .max_by(|a, b| l2(a).total_cmp(&l2(b)))
            .map_or(0, |r| r.seed);
        let detail = format!(
            "L2 median {med:.2e}, max {max:.2e} (seed {worst}) over {} seeds",
            e.len()
        );
        let verdict = if max < self.exact || spread < self.max_spread {
            Verdict::Pass
        } else {
            Verdict::Fail(format!(
                "seed {worst} has {spread:.1} times the median error (limit {})",
                self.max_spread
            ))
        };
        Judgement {
            figure: spread.is_finite().then_some(spread),
            verdict,
            detail,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A successful record with the given spacing, error and seed.
    pub(crate) fn record(dr: f64, l2: f64, seed: u64) -> RunRecord {
        RunRecord {
            experiment: "check".into(),
            label: "i-b".into(),
            n: Some((std::f64::consts::TAU / dr).round() as u64 + 1),
            dr: Some(dr),
            re_factor: 2.1,
            clearance: 0.5,
            layout: "vertex-centred".into(),
            offset_x: 0.0,
            offset_y: 0.0,
            seed,
            l2: Some(l2),
            linf: Some(l2),
            status: Status::Ok,
            ..RunRecord::default()
        }
    }

    fn refs(v: &[RunRecord]) -> Vec<&RunRecord> {
        v.iter().collect()
    }

    /// Errors `c · dr^p` on three grids.
    fn series(order: f64) -> Vec<RunRecord> {
        [0.4, 0.2, 0.1]
            .iter()
            .map(|&h: &f64| record(h, 0.5 * h.powf(order), 0))
            .collect()
    }

    #[test]
    fn convergence_band_separates_converging_from_stalled() {
        let b = Bands::default();
        let j = b.judge_convergence(&refs(&series(2.0)));
        assert_eq!(j.verdict, Verdict::Pass);
        assert!((j.figure.unwrap() - 2.0).abs() < 1e-12);
        let j = b.judge_convergence(&refs(&series(0.9)));
        assert_eq!(j.verdict, Verdict::Pass);
        let j = b.judge_convergence(&refs(&series(0.5)));
        assert!(j.verdict.is_failure(), "{j:?}");
        // Record order must not matter: the series is sorted by dr.
        let mut rev = series(2.0);
        rev.reverse();
        assert!((b.judge_convergence(&refs(&rev)).figure.unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn round_off_errors_pass_convergence_without_an_order() {
        let runs: Vec<RunRecord> = [0.4, 0.2, 0.1]
            .iter()
            .map(|&h| record(h, 3e-15, 0))
            .collect();
        assert_eq!(
            Bands::default().judge_convergence(&refs(&runs)).verdict,
            Verdict::Pass
        );
    }

    #[test]
    fn failures_declines_and_non_finite_errors_are_screened() {
        let b = Bands::default();
        let mut runs = series(2.0);
        runs[1].status = Status::Failed;
        runs[1].message = "linear solve failed: singular".into();
        runs[2].status = Status::Skipped;
        runs[2].message = "`b` does not support Dirichlet pieces".into();
        let j = b.judge_convergence(&refs(&runs));
        assert!(
            matches!(&j.verdict, Verdict::Fail(m) if m.contains("singular")),
            "{j:?}"
        );

        runs[1].status = Status::Skipped;
        runs[1].message = "unsupported by `b`: a concave corner".into();
        let j = b.judge_convergence(&refs(&runs));
        assert_eq!(
            j.verdict,
            Verdict::Skipped("unsupported by `b`: a concave corner".into())
        );

        let mut runs = series(2.0);
        runs[0].l2 = Some(f64::NAN);
        assert!(b.judge_patch(&refs(&runs)).verdict.is_failure());
        assert!(b.judge_convergence(&[]).verdict.is_failure());
    }

    #[test]
    fn patch_test_is_graded_not_failed() {
        let b = Bands::default();
        let exact = [record(0.3, 2e-14, 0)];
        let j = b.judge_patch(&refs(&exact));
        assert_eq!(j.verdict, Verdict::Exact);
        let inexact = [record(0.3, 7e-3, 0)];
        let j = b.judge_patch(&refs(&inexact));
        assert_eq!(j.verdict, Verdict::Inexact);
        assert!(!j.verdict.is_failure());
        assert_eq!(j.figure, Some(7e-3));
    }

    #[test]
    fn robustness_fails_on_one_outlying_seed() {
        let b = Bands::default();
        let even: Vec<RunRecord> = (0..10)
            .map(|s| record(0.15, 0.03 + 0.001 * s as f64, s))
            .collect();
        let j = b.judge_robustness(&refs(&even));
        assert_eq!(j.verdict, Verdict::Pass);
        assert!(j.figure.unwrap() < 1.2);
        let mut outlier = even.clone();
        outlier[7].l2 = Some(0.5);
        let j = b.judge_robustness(&refs(&outlier));
        assert!(
            matches!(&j.verdict, Verdict::Fail(m) if m.contains("seed 7")),
            "{j:?}"
        );
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }
}

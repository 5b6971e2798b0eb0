//! The metrics `compare` reads from a record, what "better" means for each, and the
//! tolerances that decide whether a metric changed.

use serde::{Deserialize, Serialize};

use crate::RunRecord;

/// What kind of number a metric is: how it is compared and what "better" means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MetricKind {
    /// A relative error: lower is better, compared by the ratio NEW/BASE.
    Error,
    /// An order of convergence: higher is better, compared by the difference NEW − BASE.
    Order,
    /// A count (Krylov iterations): lower is better, compared exactly.
    Count,
    /// Seconds of wall-clock time: lower is better, never judged unless asked.
    Timing,
}

/// A column of the run records that `compare` compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Relative L2 error over the fluid particles.
    L2,
    /// Relative L∞ error over the fluid particles.
    Linf,
    /// Relative L2 error over the boundary probes.
    BoundaryL2,
    /// Relative L∞ error over the boundary probes.
    BoundaryLinf,
    /// Relative L2 error of the pressure gradient near the wall.
    GradL2,
    /// Local order of `l2` against the next coarser grid.
    OrderL2,
    /// Local order of `linf` against the next coarser grid.
    OrderLinf,
    /// Krylov iterations.
    Iterations,
    /// Setup seconds (particles, discretisation, assembly).
    SetupS,
    /// Solve seconds (factorisation or preconditioner, and the solve).
    SolveS,
    /// Seconds laying the particles.
    ParticlesS,
    /// Seconds in the treatment's setup.
    DiscretiseS,
    /// Seconds in the stencils and the assembly.
    AssembleS,
    /// Seconds in the factorisation or building the preconditioner.
    FactorS,
    /// Seconds in the triangular solves or the Krylov iterations.
    IterateS,
    /// Seconds evaluating the errors.
    EvaluateS,
}

impl Metric {
    /// Every metric, in report order.
    pub const ALL: [Metric; 16] = [
        Self::L2,
        Self::Linf,
        Self::BoundaryL2,
        Self::BoundaryLinf,
        Self::GradL2,
        Self::OrderL2,
        Self::OrderLinf,
        Self::Iterations,
        Self::SetupS,
        Self::SolveS,
        Self::ParticlesS,
        Self::DiscretiseS,
        Self::AssembleS,
        Self::FactorS,
        Self::IterateS,
        Self::EvaluateS,
    ];

    /// The record column's name (`l2`, `order_l2`, `solve_s`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::L2 => "l2",
            Self::Linf => "linf",
            Self::BoundaryL2 => "boundary_l2",
            Self::BoundaryLinf => "boundary_linf",
            Self::GradL2 => "grad_l2",
            Self::OrderL2 => "order_l2",
            Self::OrderLinf => "order_linf",
            Self::Iterations => "iterations",
            Self::SetupS => "setup_s",
            Self::SolveS => "solve_s",
            Self::ParticlesS => "particles_s",
            Self::DiscretiseS => "discretise_s",
            Self::AssembleS => "assemble_s",
            Self::FactorS => "factor_s",
            Self::IterateS => "iterate_s",
            Self::EvaluateS => "evaluate_s",
        }
    }

    /// The metric named `name` ([`Metric::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Its kind.
    pub fn kind(self) -> MetricKind {
        match self {
            Self::L2 | Self::Linf | Self::BoundaryL2 | Self::BoundaryLinf | Self::GradL2 => {
                MetricKind::Error
            }
            Self::OrderL2 | Self::OrderLinf => MetricKind::Order,
            Self::Iterations => MetricKind::Count,
            _ => MetricKind::Timing,
        }
    }

    /// The record's value of this metric.
    pub fn of(self, r: &RunRecord) -> Option<f64> {
        match self {
            Self::L2 => r.l2,
            Self::Linf => r.linf,
            Self::BoundaryL2 => r.boundary_l2,
            Self::BoundaryLinf => r.boundary_linf,
            Self::GradL2 => r.grad_l2,
            Self::OrderL2 => r.order_l2,
            Self::OrderLinf => r.order_linf,
            Self::Iterations => r.iterations.map(|i| i as f64),
            Self::SetupS => r.setup_s,
            Self::SolveS => r.solve_s,
            Self::ParticlesS => r.particles_s,
            Self::DiscretiseS => r.discretise_s,
            Self::AssembleS => r.assemble_s,
            Self::FactorS => r.factor_s,
            Self::IterateS => r.iterate_s,
            Self::EvaluateS => r.evaluate_s,
        }
        .filter(|v| v.is_finite())
    }
}

/// The default relative tolerance of an error metric: `|NEW/BASE − 1| <= 1e-9` is round-off.
///
/// The same code gives the same bits on any machine and thread count, so any difference comes
/// from a code change. A change that only reorders floating-point operations moves a relative
/// error far less than this; the convergence study's GMRES solve (relative residual 1e-12)
/// and an LU solve of the same cases agree to about 3e-11 in L2, so 1e-9 separates reordering
/// from a changed discretisation with a wide margin on both sides.
pub const ERROR_RTOL: f64 = 1e-9;

/// The default absolute tolerance of an order: `|NEW − BASE| <= 1e-7`. A local order is
/// `ln(e_coarse / e_fine) / ln(dr_coarse / dr_fine)`; errors that each move within
/// [`ERROR_RTOL`] move it by at most `2e-9 / ln(dr ratio)`, which is 2e-8 for the finest step
/// of the convergence study (n = 181 → 201) and 1e-7 down to a dr ratio of 1.02.
pub const ORDER_ATOL: f64 = 1e-7;

/// How `compare` decides that a metric changed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Relative tolerance of the error metrics ([`ERROR_RTOL`] by default).
    pub error_rtol: f64,
    /// Absolute tolerance of the orders, local and global ([`ORDER_ATOL`] by default).
    pub order_atol: f64,
    /// Relative tolerance of the timings; `None` (the default): timings are never judged,
    /// only reported apart.
    pub timing_rtol: Option<f64>,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            error_rtol: ERROR_RTOL,
            order_atol: ORDER_ATOL,
            timing_rtol: None,
        }
    }
}

impl Tolerances {
    /// One line saying what counts as changed.
    pub fn describe(&self) -> String {
        let timings = match self.timing_rtol {
            None => "timings are not judged (reported apart)".to_string(),
            Some(t) => format!("timings |NEW/BASE - 1| > {t:e}"),
        };
        format!(
            "changed: errors |NEW/BASE - 1| > {:e} (round-off), orders |NEW - BASE| > {:e}, \
             iterations any difference, {timings}",
            self.error_rtol, self.order_atol
        )
    }
}

/// How a metric (or a case, or a series) moved from BASE to NEW.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Change {
    /// Worse beyond the tolerance, or a value lost.
    Regressed,
    /// Better beyond the tolerance, or a value gained.
    Improved,
    /// Within the tolerance (or absent on both sides).
    Unchanged,
    /// A timing when timings are not judged.
    Unjudged,
}

impl Change {
    /// `regressed`, `improved`, `unchanged` or `unjudged`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Regressed => "regressed",
            Self::Improved => "improved",
            Self::Unchanged => "unchanged",
            Self::Unjudged => "unjudged",
        }
    }
}

/// NEW/BASE, if both are finite and BASE is not zero (or both are zero: 1).
pub fn ratio(base: f64, new: f64) -> Option<f64> {
    if base == 0.0 {
        return (new == 0.0).then_some(1.0);
    }
    let r = new / base;
    r.is_finite().then_some(r)
}

/// Judges one metric: `base` and `new` are its values (`None`: the run has none).
pub fn judge(metric: Metric, base: Option<f64>, new: Option<f64>, tol: &Tolerances) -> Change {
    let kind = metric.kind();
    let (b, n) = match (base, new) {
        (None, None) => return Change::Unchanged,
        _ if kind == MetricKind::Timing && tol.timing_rtol.is_none() => return Change::Unjudged,
        (Some(_), None) => return Change::Regressed,
        (None, Some(_)) => return Change::Improved,
        (Some(b), Some(n)) => (b, n),
    };
    let worse = match kind {
        MetricKind::Order => {
            let d = n - b;
            if d.abs() <= tol.order_atol {
                return Change::Unchanged;
            }
            d < 0.0
        }
        MetricKind::Count => {
            if b == n {
                return Change::Unchanged;
            }
            n > b
        }
        MetricKind::Error | MetricKind::Timing => {
            let rtol = if kind == MetricKind::Error {
                tol.error_rtol
            } else {
                tol.timing_rtol.unwrap_or(f64::INFINITY)
            };
            if (n - b).abs() <= rtol * b.abs() {
                return Change::Unchanged;
            }
            n > b
        }
    };
    if worse {
        Change::Regressed
    } else {
        Change::Improved
    }
}

/// How bad a regression is, to rank them: the natural log of the ratio NEW/BASE for errors,
/// counts and timings; an order drop `d` counts as a ratio `2^d` (the error of one halving of
/// `dr`). A lost value ranks above any ratio.
pub fn severity(metric: Metric, base: Option<f64>, new: Option<f64>) -> f64 {
    match (base, new) {
        (Some(b), Some(n)) => match metric.kind() {
            MetricKind::Order => (b - n) * std::f64::consts::LN_2,
            _ => ratio(b, n).map_or(f64::INFINITY, |r| r.max(f64::MIN_POSITIVE).ln()),
        },
        _ => f64::INFINITY,
    }
}

/// The median of `values` (NaN-free), `None` when empty.
pub fn median(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let k = v.len();
    match k {
        0 => None,
        _ if k % 2 == 1 => Some(v[k / 2]),
        _ => Some(0.5 * (v[k / 2 - 1] + v[k / 2])),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_change_beyond_round_off_and_orders_by_their_difference() {
        let t = Tolerances::default();
        let e = |b, n| judge(Metric::L2, Some(b), Some(n), &t);
        assert_eq!(e(1e-3, 1e-3 * (1.0 + 1e-10)), Change::Unchanged);
        assert_eq!(e(1e-3, 1.01e-3), Change::Regressed);
        assert_eq!(e(1e-3, 0.99e-3), Change::Improved);
        assert_eq!(e(0.0, 0.0), Change::Unchanged);
        let o = |b, n| judge(Metric::OrderL2, Some(b), Some(n), &t);
        assert_eq!(o(2.0, 2.0 + 1e-8), Change::Unchanged);
        assert_eq!(o(2.0, 1.9), Change::Regressed);
        assert_eq!(o(1.9, 2.0), Change::Improved);
        assert_eq!(
            judge(Metric::L2, Some(1.0), None, &t),
            Change::Regressed,
            "a value lost is a regression"
        );
        assert_eq!(
            judge(Metric::Iterations, Some(5.0), Some(6.0), &t),
            Change::Regressed
        );
    }

    #[test]
    fn timings_are_judged_only_when_asked() {
        let mut t = Tolerances::default();
        assert_eq!(
            judge(Metric::SolveS, Some(1.0), Some(9.0), &t),
            Change::Unjudged
        );
        t.timing_rtol = Some(0.2);
        assert_eq!(
            judge(Metric::SolveS, Some(1.0), Some(1.1), &t),
            Change::Unchanged
        );
        assert_eq!(
            judge(Metric::SolveS, Some(1.0), Some(1.5), &t),
            Change::Regressed
        );
    }

    #[test]
    fn names_round_trip_and_medians() {
        for m in Metric::ALL {
            assert_eq!(Metric::from_name(m.name()), Some(m));
        }
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[]), None);
        assert!(severity(Metric::OrderL2, Some(2.0), Some(1.0)) > 0.69);
    }
}

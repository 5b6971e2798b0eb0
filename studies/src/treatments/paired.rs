//! One paired comparison of a treatment's errors with the baseline's over the same particles:
//! the effect size (the median error ratio with its bootstrap interval), the two-sided
//! signed-rank p-value, its Holm adjustment over the comparison's family, and the verdict.
//!
//! # note
//! A treatment beats the baseline when the whole 95% interval of the median ratio lies below
//! 1 and the Holm-adjusted p-value is below [`ALPHA`]; the baseline wins when the interval
//! lies above 1 with the same p; anything else is a tie.

use bcbench_report::format_number;

use crate::stats::{BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, RatioCi, holm, median_ratio_ci, paired};

/// The family-wise level of the verdicts.
pub const ALPHA: f64 = 0.05;

/// Which side a comparison came down on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The treatment's errors are smaller.
    Beats,
    /// The baseline's errors are smaller.
    Loses,
    /// Neither is shown to be smaller.
    Tie,
}

impl Verdict {
    /// A word for tables: `better`, `worse`, `tie`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Beats => "better",
            Self::Loses => "worse",
            Self::Tie => "tie",
        }
    }

    /// One character for compact tables: `+`, `−`, `=`.
    pub fn symbol(&self) -> char {
        match self {
            Self::Beats => '+',
            Self::Loses => '−',
            Self::Tie => '=',
        }
    }
}

/// A treatment's errors against the baseline's, paired.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Comparison {
    /// Pairs compared.
    pub pairs: usize,
    /// Pairs where the treatment has the smaller error.
    pub wins: usize,
    /// The median ratio treatment / baseline with its 95% bootstrap interval.
    pub ratio: Option<RatioCi>,
    /// The two-sided signed-rank p-value (`None`: every pair ties).
    pub p: Option<f64>,
    /// `p` adjusted by Holm's method over the family (see [`adjust`]).
    pub p_holm: Option<f64>,
}

impl Comparison {
    /// Compares the treatment's errors `a` with the baseline's `b`, paired by index.
    pub fn of(a: &[f64], b: &[f64]) -> Self {
        let p = paired(a, b);
        Self {
            pairs: p.n,
            wins: p.wins_a,
            ratio: median_ratio_ci(a, b, BOOTSTRAP_RESAMPLES, 0.95, BOOTSTRAP_SEED),
            p: p.wilcoxon.map(|w| w.p_value),
            p_holm: None,
        }
    }

    /// The verdict, once [`adjust`] has set `p_holm`; `None` without pairs.
    pub fn verdict(&self) -> Option<Verdict> {
        let ratio = self.ratio?;
        let significant = self.p_holm.is_some_and(|p| p < ALPHA);
        Some(if significant && ratio.below_one() {
            Verdict::Beats
        } else if significant && ratio.above_one() {
            Verdict::Loses
        } else {
            Verdict::Tie
        })
    }

    /// `ratio [low, high]` with four significant digits, or `–`.
    pub fn ratio_text(&self) -> String {
        match self.ratio {
            Some(r) => format!(
                "{} [{}, {}]",
                format_number(r.median),
                format_number(r.low),
                format_number(r.high)
            ),
            None => "–".into(),
        }
    }
}

/// Sets `p_holm` of every member of the family by Holm's step-down method over the members
/// that have a p-value.
pub fn adjust<'a>(family: impl IntoIterator<Item = &'a mut Comparison>) {
    let mut members: Vec<&mut Comparison> = family.into_iter().collect();
    let adjusted = holm(&members.iter().map(|c| c.p).collect::<Vec<_>>());
    for (c, p) in members.iter_mut().zip(adjusted) {
        c.p_holm = p;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clear_winner_tie_and_loser() {
        let b: Vec<f64> = (1..=20).map(|i| 0.01 * i as f64).collect();
        // Half the error on every pair: ratio 0.5 exactly, p at the signed-rank floor.
        let better: Vec<f64> = b.iter().map(|x| 0.5 * x).collect();
        // Alternately 10% above and below: no side.
        let same: Vec<f64> = (0..20)
            .map(|i| b[i] * if i % 2 == 0 { 1.1 } else { 0.9 })
            .collect();
        let worse: Vec<f64> = b.iter().map(|x| 3.0 * x).collect();
        let mut family = [
            Comparison::of(&better, &b),
            Comparison::of(&same, &b),
            Comparison::of(&worse, &b),
        ];
        adjust(family.iter_mut());
        assert_eq!(family[0].verdict(), Some(Verdict::Beats));
        assert_eq!(family[1].verdict(), Some(Verdict::Tie));
        assert_eq!(family[2].verdict(), Some(Verdict::Loses));
        let floor = 2.0 / 2f64.powi(20);
        assert_eq!(family[0].p, Some(floor));
        // Holm over 3 members: the smallest p is multiplied by 3.
        assert_eq!(family[0].p_holm, Some(3.0 * floor));
        assert_eq!(family[0].ratio_text(), "0.5000 [0.5000, 0.5000]");
        assert_eq!(family[0].wins, 20);
        assert_eq!(Comparison::default().verdict(), None);
    }

    #[test]
    fn few_pairs_cannot_be_significant_after_holm() {
        // Five pairs all of one sign: p = 2/2⁵ = 0.0625 > 0.05, so a tie however large.
        let b = [1.0, 2.0, 3.0, 4.0, 5.0];
        let a = [0.1, 0.2, 0.3, 0.4, 0.5];
        let mut c = [Comparison::of(&a, &b)];
        adjust(c.iter_mut());
        assert_eq!(c[0].p_holm, Some(0.0625));
        assert_eq!(c[0].verdict(), Some(Verdict::Tie));
    }
}

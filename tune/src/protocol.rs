//! The protocol's fixed choices and its objective: the same for every treatment.

/// Evaluations of candidate parameters per treatment (the reference evaluation of the code
/// defaults at tuning time is not one of them and is never a candidate).
pub const BUDGET: usize = 20;

/// Points of the seeded Latin hypercube that starts the search; the rest of [`BUDGET`] goes
/// to coordinate refinement from its best point.
pub const LATIN_POINTS: usize = 10;

/// Seed of the Latin hypercube (SplitMix64), the same for every treatment.
pub const SEED: u64 = 2183;

/// Weight of the spread penalty: the mean over training groups (problem × resolution ×
/// interior) of `log10(max / median)` of the L2 error over the group's lattice offsets.
pub const SPREAD_WEIGHT: f64 = 0.5;

/// Weight of the unsolved fraction: the share of the cases the treatment declares it
/// supports that failed or that it declined at run time. A treatment that declined every
/// case would pay one decade.
pub const UNSOLVED_WEIGHT: f64 = 1.0;

/// The objective as one line, for the stored file and the README.
pub const OBJECTIVE: &str = "J = median over solved cases of log10(L2) + 0.5 * mean over \
     groups (problem x n x interior) of log10(max/median L2 over the offsets) + 1.0 * \
     (unsolved cases / supported cases); lower is better";

/// One solved training case's relative L2 error and the group it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Problem, resolution and interior: the cases that differ only by the lattice offset.
    pub group: String,
    /// The relative L2 error of the pressure.
    pub l2: f64,
}

/// An evaluated objective and its parts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Objective {
    /// [`Objective::median_log10_l2`] + [`SPREAD_WEIGHT`] · spread + [`UNSOLVED_WEIGHT`] ·
    /// unsolved fraction; infinite when no case was solved.
    pub value: f64,
    /// Median of `log10(L2)` over the solved cases.
    pub median_log10_l2: f64,
    /// Mean over groups of `log10(max/median)`.
    pub spread: f64,
    /// Supported cases solved.
    pub solved: usize,
    /// Supported cases that failed or were declined at run time.
    pub unsolved: usize,
}

/// The median (NaN when empty): the harness's.
fn median(v: &[f64]) -> f64 {
    bcbench_harness::compare::median(v).unwrap_or(f64::NAN)
}

/// The objective of the solved `samples` with `unsolved` supported cases unsolved. A
/// sample whose error is not a positive finite number counts as unsolved.
pub fn objective(samples: &[Sample], unsolved: usize) -> Objective {
    let good: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.l2.is_finite() && s.l2 > 0.0)
        .collect();
    let unsolved = unsolved + (samples.len() - good.len());
    let solved = good.len();
    if solved == 0 {
        return Objective {
            value: f64::INFINITY,
            median_log10_l2: f64::NAN,
            spread: f64::NAN,
            solved,
            unsolved,
        };
    }
    let logs: Vec<f64> = good.iter().map(|s| s.l2.log10()).collect();
    let median_log10_l2 = median(&logs);
    let mut groups: Vec<&str> = good.iter().map(|s| s.group.as_str()).collect();
    groups.sort_unstable();
    groups.dedup();
    let spreads: Vec<f64> = groups
        .iter()
        .map(|g| {
            let v: Vec<f64> = good
                .iter()
                .filter(|s| s.group == *g)
                .map(|s| s.l2)
                .collect();
            let max = v.iter().copied().fold(f64::MIN_POSITIVE, f64::max);
            (max / median(&v)).log10()
        })
        .collect();
    let spread = spreads.iter().sum::<f64>() / spreads.len() as f64;
    let fraction = unsolved as f64 / (solved + unsolved) as f64;
    Objective {
        value: median_log10_l2 + SPREAD_WEIGHT * spread + UNSOLVED_WEIGHT * fraction,
        median_log10_l2,
        spread,
        solved,
        unsolved,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(group: &str, l2: f64) -> Sample {
        Sample {
            group: group.into(),
            l2,
        }
    }

    #[test]
    fn median_spread_and_unsolved_add_up() {
        // Group a: 1e-3, 1e-3, 1e-2 (max/median 10); group b: 1e-2 alone (ratio 1).
        let samples = [s("a", 1e-3), s("a", 1e-2), s("a", 1e-3), s("b", 1e-2)];
        let o = objective(&samples, 0);
        assert!((o.median_log10_l2 - (-2.5)).abs() < 1e-12, "{o:?}");
        assert!((o.spread - 0.5).abs() < 1e-12, "{o:?}");
        assert!((o.value - (-2.25)).abs() < 1e-12, "{o:?}");
        let o = objective(&samples, 4);
        assert!((o.value - (-2.25 + 0.5)).abs() < 1e-12, "{o:?}");
        assert_eq!((o.solved, o.unsolved), (4, 4));
    }

    #[test]
    fn nothing_solved_is_infinitely_bad() {
        let o = objective(&[s("a", f64::NAN)], 2);
        assert_eq!(o.value, f64::INFINITY);
        assert_eq!(o.unsolved, 3);
    }
}

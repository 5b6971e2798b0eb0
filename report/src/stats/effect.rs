//! How much one method's errors differ from another's over the same pairs, and how many of a
//! family of such comparisons survive a multiplicity correction.
//!
//! - [`median_ratio_ci`]: the median of the per-pair ratios a_i / b_i with a seeded
//!   percentile bootstrap interval (the pairs resampled with replacement);
//! - [`holm`]: Holm's step-down adjustment of a family of p-values (Holm 1979), which keeps the
//!   family-wise error rate at the nominal level for any dependence between the tests.

use bcbench_core::SplitMix64;

use super::{median, quantile_sorted};

/// The median error ratio of a paired comparison with its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatioCi {
    /// Pairs with a finite ratio (the others are dropped).
    pub n: usize,
    /// Median of a_i / b_i over those pairs: below 1, `a` has the smaller errors.
    pub median: f64,
    /// Lower end of the percentile bootstrap interval of the median.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl RatioCi {
    /// Whether the whole interval lies below 1 (`a` has smaller errors than `b`).
    pub fn below_one(&self) -> bool {
        self.high < 1.0
    }

    /// Whether the whole interval lies above 1 (`b` has smaller errors than `a`).
    pub fn above_one(&self) -> bool {
        self.low > 1.0
    }
}

/// The median of `buf` (type 7: the mean of the two middle values of an even count), moving
/// its values around; NaN when empty.
fn median_in_place(buf: &mut [f64]) -> f64 {
    let n = buf.len();
    if n == 0 {
        return f64::NAN;
    }
    let (lower, mid, _) = buf.select_nth_unstable_by(n / 2, f64::total_cmp);
    if !n.is_multiple_of(2) {
        return *mid;
    }
    // For an even count the other middle value is the largest of the lower half.
    let lower = lower.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mid = *mid;
    0.5 * (lower + mid)
}

/// The median of the ratios `a[i] / b[i]` (paired by index, the shorter length) and its
/// percentile bootstrap interval at `level` (such as 0.95): `resamples` resamples of the pairs
/// with replacement, drawn with [`SplitMix64`] seeded by `seed`, and the (1 ± level)/2
/// quantiles of their medians. Pairs whose ratio is not finite (b = 0, a missing value) are
/// dropped first; `None` when none is left. The same inputs and seed give the same bits.
pub fn median_ratio_ci(
    a: &[f64],
    b: &[f64],
    resamples: usize,
    level: f64,
    seed: u64,
) -> Option<RatioCi> {
    let ratios: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(x, y)| x / y)
        .filter(|r| r.is_finite())
        .collect();
    let n = ratios.len();
    if n == 0 {
        return None;
    }
    let point = median(&ratios);
    if resamples == 0 {
        return Some(RatioCi {
            n,
            median: point,
            low: f64::NAN,
            high: f64::NAN,
        });
    }
    let mut rng = SplitMix64::new(seed);
    let mut buf = vec![0.0; n];
    let mut medians: Vec<f64> = (0..resamples)
        .map(|_| {
            for v in buf.iter_mut() {
                *v = ratios[((rng.next_f64() * n as f64) as usize).min(n - 1)];
            }
            median_in_place(&mut buf)
        })
        .collect();
    medians.sort_by(f64::total_cmp);
    let tail = (1.0 - level.clamp(0.0, 1.0)) / 2.0;
    Some(RatioCi {
        n,
        median: point,
        low: quantile_sorted(&medians, tail),
        high: quantile_sorted(&medians, 1.0 - tail),
    })
}

/// Holm's step-down adjustment of the family `p` (a missing p-value is no member of the
/// family and stays missing). With the m members sorted ascending, p₍ᵢ₎ becomes
/// max over j ≤ i of min(1, (m − j + 1) p₍ⱼ₎); the adjusted values come back in input order.
/// Rejecting every hypothesis whose adjusted p is below α keeps the family-wise error rate at
/// α. A NaN member is treated as p = 1.
pub fn holm(p: &[Option<f64>]) -> Vec<Option<f64>> {
    let mut members: Vec<(usize, f64)> = p
        .iter()
        .enumerate()
        .filter_map(|(i, v)| v.map(|v| (i, if v.is_nan() { 1.0 } else { v })))
        .collect();
    // Ties keep input order, so the result never depends on the sort.
    members.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)));
    let m = members.len();
    let mut out = vec![None; p.len()];
    let mut running = 0.0f64;
    for (j, &(i, v)) in members.iter().enumerate() {
        running = running.max(((m - j) as f64 * v).min(1.0));
        out[i] = Some(running);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_on_a_known_vector() {
        // Sorted: 0.005 (×4 = 0.02), 0.01 (×3 = 0.03), 0.03 (×2 = 0.06), 0.04 (×1 = 0.04,
        // raised to the running maximum 0.06).
        let adj = holm(&[Some(0.01), Some(0.04), Some(0.03), Some(0.005)]);
        let want = [0.03, 0.06, 0.06, 0.02];
        for (a, w) in adj.iter().zip(want) {
            assert!((a.unwrap() - w).abs() < 1e-15, "{adj:?}");
        }
    }

    #[test]
    fn holm_skips_missing_values_caps_at_one_and_keeps_a_single_test() {
        let adj = holm(&[None, Some(0.2), Some(0.6), None, Some(0.01)]);
        // m = 3: 0.01 × 3 = 0.03, 0.2 × 2 = 0.4, 0.6 × 1 = 0.6.
        assert_eq!(adj[0], None);
        assert_eq!(adj[3], None);
        assert!((adj[4].unwrap() - 0.03).abs() < 1e-15);
        assert!((adj[1].unwrap() - 0.4).abs() < 1e-15);
        assert!((adj[2].unwrap() - 0.6).abs() < 1e-15);
        assert_eq!(holm(&[Some(0.5), Some(0.9)]), vec![Some(1.0), Some(1.0)]);
        assert_eq!(holm(&[Some(0.02)]), vec![Some(0.02)]);
        assert!(holm(&[]).is_empty());
    }

    #[test]
    fn median_in_place_matches_the_median() {
        for n in 1..12 {
            let x: Vec<f64> = (0..n).map(|i| ((i * 7919) % 13) as f64).collect();
            let mut buf = x.clone();
            assert_eq!(median_in_place(&mut buf), median(&x), "n = {n}");
        }
        assert!(median_in_place(&mut []).is_nan());
    }

    #[test]
    fn ratio_interval_is_seeded_and_contains_the_sample_median() {
        let a: Vec<f64> = (0..20)
            .map(|i| 1.0 + ((i * 37) % 20) as f64 / 10.0)
            .collect();
        let b: Vec<f64> = (0..20)
            .map(|i| 2.0 + ((i * 11) % 20) as f64 / 20.0)
            .collect();
        let r = median_ratio_ci(&a, &b, 2000, 0.95, 7).unwrap();
        assert_eq!(Some(r), median_ratio_ci(&a, &b, 2000, 0.95, 7));
        let ratios: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x / y).collect();
        assert_eq!((r.n, r.median), (20, median(&ratios)));
        assert!(r.low <= r.median && r.median <= r.high, "{r:?}");
        assert!(r.low < r.high);
        // The bootstrap medians are medians of the sample's values: inside its range.
        let (lo, hi) = ratios
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(*v), h.max(*v))
            });
        assert!(lo <= r.low && r.high <= hi);
    }

    #[test]
    fn constant_ratios_give_a_degenerate_interval_and_bad_pairs_are_dropped() {
        let a = [1.0, 2.0, 4.0, 8.0, 3.0];
        let b = [2.0, 4.0, 8.0, 16.0, 0.0];
        let r = median_ratio_ci(&a, &b, 500, 0.95, 1).unwrap();
        assert_eq!((r.n, r.median, r.low, r.high), (4, 0.5, 0.5, 0.5));
        assert!(r.below_one() && !r.above_one());
        assert_eq!(median_ratio_ci(&[1.0], &[0.0], 100, 0.95, 1), None);
        assert_eq!(median_ratio_ci(&[], &[], 100, 0.95, 1), None);
    }
}

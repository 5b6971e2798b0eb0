//! Monte Carlo statistics of per-seed errors, and the paired comparison of two methods over
//! the same seeds.
//!
//! - [`describe`]: n, mean, sample standard deviation, median, minimum, maximum, quartiles and
//!   a percentile bootstrap confidence interval of the mean ([`bootstrap_mean_ci`], seeded);
//! - [`paired`]: wins, the Wilcoxon signed-rank test ([`wilcoxon_signed_rank`]) and the median
//!   of the ratios a_i / b_i;
//! - [`effect`]: the effect size of a paired comparison, the median ratio with a seeded
//!   bootstrap interval ([`median_ratio_ci`]), and Holm's step-down adjustment of a family of
//!   p-values ([`holm`]);
//! - [`fit`]: a convergence order as the least-squares slope of log e against log dr with its
//!   Student-t fit interval over the grids ([`order_fit`]).
//!
//! # note
//! Inputs are finite numbers; the callers drop missing values first. Quantiles interpolate
//! linearly between order statistics (Hyndman and Fan's type 7, the default of R and NumPy).

use bcbench_core::SplitMix64;

pub mod effect;
pub mod fit;

pub use effect::{RatioCi, holm, median_ratio_ci};
pub use fit::{OrderFit, order_fit, student_t_quantile};

/// Resamples of the bootstrap used by the report.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;
/// Seed of the bootstrap used by the report.
pub const BOOTSTRAP_SEED: u64 = 20_231_116;

/// Summary statistics of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Describe {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (divisor n − 1; NaN for n < 2).
    pub std: f64,
    /// Median.
    pub median: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// First quartile.
    pub q1: f64,
    /// Third quartile.
    pub q3: f64,
    /// Lower end of the 95% bootstrap confidence interval of the mean.
    pub ci_low: f64,
    /// Upper end of the 95% bootstrap confidence interval of the mean.
    pub ci_high: f64,
}

/// The arithmetic mean (NaN for an empty sample).
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// The sample standard deviation, divisor n − 1 (NaN for n < 2).
pub fn std_dev(x: &[f64]) -> f64 {
    if x.len() < 2 {
        return f64::NAN;
    }
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

pub(crate) fn sorted(x: &[f64]) -> Vec<f64> {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    s
}

/// The `q`-quantile of an ascending sample, interpolating linearly (type 7).
pub fn quantile_sorted(s: &[f64], q: f64) -> f64 {
    if s.is_empty() {
        return f64::NAN;
    }
    let h = (s.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(s.len() - 1);
    s[lo] + (h - lo as f64) * (s[hi] - s[lo])
}

/// The standard normal quantile of 0.975: the `z` of a two-sided 95% interval.
pub const Z95: f64 = 1.959963984540054;

/// The Wilson score interval (Wilson 1927) of a proportion, `k` successes in `n` trials, for
/// the normal quantile `z` ([`Z95`] for 95%): `(p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 +
/// z²/n)`, clamped to [0, 1]. Unlike the normal interval it stays inside [0, 1] and is not
/// empty at `k = 0` or `k = n`. `None` for `n = 0` or `k > n`. Cost O(1).
pub fn wilson_interval(k: u64, n: u64, z: f64) -> Option<(f64, f64)> {
    if n == 0 || k > n {
        return None;
    }
    let (nf, p) = (n as f64, k as f64 / n as f64);
    let z2 = z * z;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = z * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / denom;
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// The median (NaN for an empty sample).
pub fn median(x: &[f64]) -> f64 {
    quantile_sorted(&sorted(x), 0.5)
}

/// The percentile bootstrap interval of the mean at `level` (such as 0.95): the mean of
/// `resamples` resamples with replacement, drawn with [`SplitMix64`] seeded by `seed`, and the
/// (1 ± level)/2 quantiles of those means.
pub fn bootstrap_mean_ci(x: &[f64], resamples: usize, level: f64, seed: u64) -> (f64, f64) {
    if x.is_empty() || resamples == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = SplitMix64::new(seed);
    let n = x.len();
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| {
            let sum: f64 = (0..n)
                .map(|_| x[((rng.next_f64() * n as f64) as usize).min(n - 1)])
                .sum();
            sum / n as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    let tail = (1.0 - level) / 2.0;
    (
        quantile_sorted(&means, tail),
        quantile_sorted(&means, 1.0 - tail),
    )
}

/// Every statistic of [`Describe`], with the report's bootstrap (10 000 resamples, 95%).
pub fn describe(x: &[f64]) -> Describe {
    let s = sorted(x);
    let (ci_low, ci_high) = bootstrap_mean_ci(x, BOOTSTRAP_RESAMPLES, 0.95, BOOTSTRAP_SEED);
    Describe {
        n: x.len(),
        mean: mean(x),
        std: std_dev(x),
        median: quantile_sorted(&s, 0.5),
        min: s.first().copied().unwrap_or(f64::NAN),
        max: s.last().copied().unwrap_or(f64::NAN),
        q1: quantile_sorted(&s, 0.25),
        q3: quantile_sorted(&s, 0.75),
        ci_low,
        ci_high,
    }
}

/// How a Wilcoxon p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WilcoxonMethod {
    /// From the exact null distribution of W+ (no ties, no zero differences, n ≤ 50).
    Exact,
    /// From the normal approximation with the tie correction of the variance.
    Normal,
}

impl WilcoxonMethod {
    /// A name for tables.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Normal => "normal approximation",
        }
    }
}

/// The Wilcoxon signed-rank test of paired samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wilcoxon {
    /// Pairs with a non-zero difference (the others are dropped, Wilcoxon's convention).
    pub n: usize,
    /// Pairs with a zero difference.
    pub zeros: usize,
    /// Sum of the ranks of the positive differences a − b.
    pub w_plus: f64,
    /// Sum of the ranks of the negative differences.
    pub w_minus: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// How `p_value` was computed.
    pub method: WilcoxonMethod,
}

/// Largest sample for which the exact distribution is used.
pub const WILCOXON_EXACT_MAX: usize = 50;

/// Counts of W+ = w over the 2ⁿ sign patterns of ranks 1..n: the coefficients of
/// ∏ₖ (1 + z^k), by dynamic programming. Exact in f64 up to n = 50 (2⁵⁰ < 2⁵³).
fn signed_rank_counts(n: usize) -> Vec<f64> {
    let top = n * (n + 1) / 2;
    let mut c = vec![0.0; top + 1];
    c[0] = 1.0;
    for k in 1..=n {
        for w in (k..=top).rev() {
            c[w] += c[w - k];
        }
    }
    c
}

/// Standard normal upper tail P(Z > z), by the complementary error function.
fn normal_sf(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// The complementary error function (W. J. Cody's rational Chebyshev approximations, relative
/// error below 1e-13 over the real line).
fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 0.5 {
        return 1.0 - erf_small(x);
    }
    let (p, q): (&[f64], &[f64]) = if x < 4.0 {
        (
            &[
                3.004_592_610_201_616e2,
                4.519_189_537_118_729e2,
                3.393_208_167_343_437e2,
                1.529_892_850_469_404e2,
                4.316_222_722_205_674e1,
                7.211_758_250_883_094,
                5.641_955_174_789_74e-1,
                -1.368_648_573_827_167e-7,
            ],
            &[
                3.004_592_609_569_833e2,
                7.909_509_253_278_98e2,
                9.313_540_948_506_096e2,
                6.389_802_644_656_312e2,
                2.775_854_447_439_876e2,
                7.700_015_293_522_947e1,
                1.278_272_731_962_942e1,
                1.0,
            ],
        )
    } else {
        let z = 1.0 / (x * x);
        let p = [
            -2.996_107_077_035_422e-3,
            -4.947_309_106_232_507e-2,
            -2.269_565_935_396_869e-1,
            -2.786_613_086_096_478e-1,
            -2.231_924_597_341_847e-2,
        ];
        let q = [
            1.062_092_305_284_679e-2,
            1.913_089_261_078_298e-1,
            1.051_675_107_067_932,
            1.987_332_018_171_353,
            1.0,
        ];
        let num = p.iter().rev().fold(0.0, |acc, c| acc * z + c);
        let den = q.iter().rev().fold(0.0, |acc, c| acc * z + c);
        let r = z * num / den;
        return (-x * x).exp() / x * (1.0 / std::f64::consts::PI.sqrt() + r);
    };
    let num = p.iter().rev().fold(0.0, |acc, c| acc * x + c);
    let den = q.iter().rev().fold(0.0, |acc, c| acc * x + c);
    (-x * x).exp() * num / den
}

fn erf_small(x: f64) -> f64 {
    let p = [
        3.209_377_589_138_469e3,
        3.774_852_376_853_02e2,
        1.138_641_541_510_502e2,
        3.161_123_743_870_566,
        1.857_777_061_846_032e-1,
    ];
    let q = [
        2.844_236_833_439_171e3,
        1.282_616_526_077_372e3,
        2.440_246_379_344_442e2,
        2.360_129_095_234_412e1,
        1.0,
    ];
    let z = x * x;
    let num = p.iter().rev().fold(0.0, |acc, c| acc * z + c);
    let den = q.iter().rev().fold(0.0, |acc, c| acc * z + c);
    x * num / den
}

/// The Wilcoxon signed-rank test of `a` against `b` (paired by index), two-sided.
///
/// Zero differences are dropped; the |differences| get average ranks. With no ties and at
/// most [`WILCOXON_EXACT_MAX`] pairs the p-value comes from the exact distribution of W+;
/// otherwise from the normal approximation of W+ with variance
/// n(n+1)(2n+1)/24 − Σ(t³ − t)/48 over tie groups of size t, without continuity correction.
/// `None` if no pair differs.
pub fn wilcoxon_signed_rank(a: &[f64], b: &[f64]) -> Option<Wilcoxon> {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let nonzero: Vec<f64> = d.iter().copied().filter(|v| *v != 0.0).collect();
    let zeros = d.len() - nonzero.len();
    let n = nonzero.len();
    if n == 0 {
        return None;
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| nonzero[i].abs().total_cmp(&nonzero[j].abs()));
    let mut ranks = vec![0.0; n];
    let mut tie_term = 0.0;
    let mut ties = false;
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && nonzero[order[end]].abs() == nonzero[order[start]].abs() {
            end += 1;
        }
        // Positions start..end share the average of ranks start+1..=end.
        let rank = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = rank;
        }
        let t = (end - start) as f64;
        if end - start > 1 {
            ties = true;
            tie_term += t * t * t - t;
        }
        start = end;
    }
    let w_plus: f64 = (0..n).filter(|&i| nonzero[i] > 0.0).map(|i| ranks[i]).sum();
    let total = (n * (n + 1)) as f64 / 2.0;
    let w_minus = total - w_plus;
    let (p_value, method) = if !ties && zeros == 0 && n <= WILCOXON_EXACT_MAX {
        let counts = signed_rank_counts(n);
        let all = 2f64.powi(n as i32);
        // W+ is an integer without ties; the distribution is symmetric about n(n+1)/4.
        let w = w_plus.min(w_minus).round() as usize;
        let tail: f64 = counts[..=w].iter().sum::<f64>() / all;
        ((2.0 * tail).min(1.0), WilcoxonMethod::Exact)
    } else {
        let nf = n as f64;
        let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - tie_term / 48.0;
        let z = (w_plus - total / 2.0) / var.sqrt();
        let p = if var > 0.0 {
            (2.0 * normal_sf(z.abs())).min(1.0)
        } else {
            1.0
        };
        (p, WilcoxonMethod::Normal)
    };
    Some(Wilcoxon {
        n,
        zeros,
        w_plus,
        w_minus,
        p_value,
        method,
    })
}

/// A paired comparison of two methods' errors over the same seeds (lower is better).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paired {
    /// Pairs compared.
    pub n: usize,
    /// Pairs where `a` has the smaller error.
    pub wins_a: usize,
    /// Pairs where `b` has the smaller error.
    pub wins_b: usize,
    /// Pairs with equal errors.
    pub ties: usize,
    /// The signed-rank test of a − b (`None` if every pair ties).
    pub wilcoxon: Option<Wilcoxon>,
    /// Median over pairs of a_i / b_i.
    pub median_ratio: f64,
}

/// Compares `a` with `b`, paired by index.
pub fn paired(a: &[f64], b: &[f64]) -> Paired {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let wins_a = a.iter().zip(b).filter(|(x, y)| x < y).count();
    let wins_b = a.iter().zip(b).filter(|(x, y)| x > y).count();
    let ratios: Vec<f64> = a.iter().zip(b).map(|(x, y)| x / y).collect();
    Paired {
        n,
        wins_a,
        wins_b,
        ties: n - wins_a - wins_b,
        wilcoxon: wilcoxon_signed_rank(a, b),
        median_ratio: median(&ratios),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn wilson_interval_matches_the_closed_form_and_stays_in_the_unit_interval() {
        // Reference values of the closed form, evaluated independently in double precision.
        let (lo, hi) = wilson_interval(30, 32, Z95).unwrap();
        assert!((lo - 0.798_528_768_558_454_2).abs() < 1e-14, "{lo}");
        assert!((hi - 0.982_689_432_968_359).abs() < 1e-14, "{hi}");
        let (lo, hi) = wilson_interval(0, 10, Z95).unwrap();
        assert_eq!(lo, 0.0);
        assert!((hi - 0.277_532_799_862_889_2).abs() < 1e-14, "{hi}");
        let (lo, hi) = wilson_interval(10, 10, Z95).unwrap();
        assert!(
            (lo - 0.722_467_200_137_110_7).abs() < 1e-14 && hi <= 1.0,
            "{lo} {hi}"
        );
        assert_eq!(wilson_interval(1, 0, Z95), None);
        assert_eq!(wilson_interval(3, 2, Z95), None);
    }

    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    #[test]
    fn median_and_quantiles() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&[]).is_nan());
        let s = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile_sorted(&s, 0.25), 2.0);
        assert_eq!(quantile_sorted(&[1.0, 2.0, 3.0, 4.0], 0.25), 1.75);
        let d = describe(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!((d.n, d.mean, d.min, d.max), (8, 5.0, 2.0, 9.0));
        // Σ(x − 5)² = 32, so s = √(32/7).
        assert!(close(d.std, (32.0f64 / 7.0).sqrt(), 1e-15));
    }

    #[test]
    fn bootstrap_is_seeded_and_brackets_the_mean() {
        let x: Vec<f64> = (0..50).map(|i| ((i * 37) % 50) as f64 / 10.0).collect();
        let a = bootstrap_mean_ci(&x, 2000, 0.95, 7);
        let b = bootstrap_mean_ci(&x, 2000, 0.95, 7);
        assert_eq!(a, b, "same seed, same interval");
        assert_ne!(a, bootstrap_mean_ci(&x, 2000, 0.95, 8));
        let m = mean(&x);
        assert!(a.0 < m && m < a.1, "{a:?} around {m}");
        // The interval is about ±1.96 σ/√n wide.
        let half = 1.96 * std_dev(&x) / (x.len() as f64).sqrt();
        assert!(close(a.1 - a.0, 2.0 * half, 0.15), "{a:?} vs ±{half}");
        // A constant sample has a degenerate interval.
        assert_eq!(bootstrap_mean_ci(&[3.0; 10], 100, 0.95, 1), (3.0, 3.0));
    }

    #[test]
    fn exact_distribution_counts() {
        // n = 3: W+ over the 8 sign patterns takes 0, 1, 2, 3, 3, 4, 5, 6.
        assert_eq!(
            signed_rank_counts(3),
            vec![1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0]
        );
        let c = signed_rank_counts(50);
        assert_eq!(c.iter().sum::<f64>(), 2f64.powi(50));
        assert_eq!(c[0], 1.0);
        assert_eq!(c[1], 1.0);
        assert_eq!(c[3], 2.0);
    }

    #[test]
    fn wilcoxon_exact_known_values() {
        // All five differences positive: p = 2 / 2⁵.
        let w =
            wilcoxon_signed_rank(&[2.0, 3.0, 4.0, 5.0, 6.0], &[1.0, 1.0, 1.0, 1.0, 1.0]).unwrap();
        assert_eq!(w.method, WilcoxonMethod::Exact);
        assert_eq!((w.w_plus, w.w_minus), (15.0, 0.0));
        assert!(close(w.p_value, 0.0625, 1e-15));
        // Differences 1, −2, 3, −4, 5, 6, 7, −8, 9, 10: W− = 2 + 4 + 8 = 14. Count the sign
        // patterns of ranks 1..10 with a rank sum ≤ 14 by brute force: p = 2 · count / 2¹⁰.
        let d = [1.0, -2.0, 3.0, -4.0, 5.0, 6.0, 7.0, -8.0, 9.0, 10.0];
        let zero = [0.0; 10];
        let w = wilcoxon_signed_rank(&d, &zero).unwrap();
        assert_eq!(w.w_minus, 14.0);
        let count = (0u32..1 << 10)
            .filter(|m| {
                (0..10)
                    .filter(|k| m & (1 << k) != 0)
                    .map(|k| k + 1)
                    .sum::<u32>()
                    <= 14
            })
            .count();
        assert_eq!(count, 99);
        assert!(
            close(w.p_value, 2.0 * 99.0 / 1024.0, 1e-15),
            "{}",
            w.p_value
        );
        // The test is symmetric in its arguments.
        let v = wilcoxon_signed_rank(&zero, &d).unwrap();
        assert_eq!(v.p_value, w.p_value);
    }

    #[test]
    fn wilcoxon_normal_with_ties_known_value() {
        // Differences with ties: 1, 1, −2, 3, 3, 3, 4, −5, 6, 7 and one zero.
        // Ranks of |d|: 1.5, 1.5, 3, 5, 5, 5, 7, 8, 9, 10; W− = 3 + 8 = 11, W+ = 44, n = 10.
        // var = 10·11·21/24 − [(2³−2) + (3³−3)]/48 = 96.25 − 0.625 = 95.625,
        // z = (44 − 27.5)/√95.625 = 1.687323, p = 2·(1 − Φ(z)) = erfc(z/√2) = 0.0915413.
        let d = [1.0, 1.0, -2.0, 3.0, 3.0, 3.0, 4.0, -5.0, 6.0, 7.0, 0.0];
        let w = wilcoxon_signed_rank(&d, &[0.0; 11]).unwrap();
        assert_eq!(w.method, WilcoxonMethod::Normal);
        assert_eq!((w.n, w.zeros, w.w_plus), (10, 1, 44.0));
        let z: f64 = 16.5 / 95.625f64.sqrt();
        assert!(close(w.p_value, 2.0 * normal_sf(z), 1e-15));
        assert!(close(w.p_value, 0.091_541_3, 1e-5), "{}", w.p_value);
    }

    #[test]
    fn wilcoxon_large_sample_uses_normal_approximation() {
        let a: Vec<f64> = (0..60).map(|i| i as f64 + 0.5).collect();
        let b: Vec<f64> = (0..60).map(|i| (i as f64) * 1.01).collect();
        let w = wilcoxon_signed_rank(&a, &b).unwrap();
        assert_eq!(w.method, WilcoxonMethod::Normal);
        assert!(w.p_value > 0.0 && w.p_value <= 1.0);
        assert!(wilcoxon_signed_rank(&[1.0, 2.0], &[1.0, 2.0]).is_none());
    }

    #[test]
    fn normal_tail_known_values() {
        assert!(close(normal_sf(0.0), 0.5, 1e-15));
        assert!(close(normal_sf(1.959_963_984_540_054), 0.025, 1e-12));
        assert!(close(normal_sf(5.0), 2.866_515_718_791_939e-7, 1e-12));
        assert!(close(normal_sf(-1.0), 0.841_344_746_068_542_9, 1e-14));
    }

    #[test]
    fn paired_counts_wins_and_ratio() {
        let a = [1.0, 2.0, 3.0, 4.0];
        let b = [2.0, 2.0, 6.0, 2.0];
        let p = paired(&a, &b);
        assert_eq!((p.n, p.wins_a, p.wins_b, p.ties), (4, 2, 1, 1));
        // Ratios 0.5, 1, 0.5, 2: median 0.75.
        assert_eq!(p.median_ratio, 0.75);
    }
}

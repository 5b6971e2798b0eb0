//! A convergence order with its uncertainty: the least-squares slope of log e against log dr
//! over the grids of one series, and the Student-t interval of that slope.
//!
//! # note
//! The interval is a fit interval over grids: it treats the deviations of the points from the
//! fitted line as independent noise with a common variance, estimated from the residuals
//! with k − 2 degrees of freedom for k grids. It measures how straight the points lie (a
//! pre-asymptotic curve widens it), not the spread over seeds or lattice offsets, and with
//! few grids it is wide by construction (t = 4.30 at k = 4).

/// Degrees of freedom beyond which [`student_t_quantile`] uses this many (the quantile then
/// exceeds the normal one by less than 3e-4).
pub const MAX_DF: u64 = 10_000;

/// A least-squares order and its interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderFit {
    /// The slope of log e against log dr.
    pub order: f64,
    /// Grids used (positive, finite spacings and errors).
    pub grids: usize,
    /// The Student-t interval of the slope at the requested level, `None` with fewer than
    /// three grids (no residual degree of freedom).
    pub interval: Option<(f64, f64)>,
}

/// P(|T| < t) for Student's t with `df` degrees of freedom (`df` ≥ 1, t ≥ 0), by the finite
/// series of Abramowitz and Stegun 26.7.3 and 26.7.4 in θ = atan(t/√df).
fn two_sided_cdf(t: f64, df: u64) -> f64 {
    let theta = (t / (df as f64).sqrt()).atan();
    let (s, c2) = (theta.sin(), theta.cos().powi(2));
    if df.is_multiple_of(2) {
        // sin θ (1 + ½ cos²θ + (1·3)/(2·4) cos⁴θ + … up to cos^(df−2) θ).
        let (mut term, mut sum) = (1.0, 1.0);
        for j in 1..df / 2 {
            term *= (2 * j - 1) as f64 / (2 * j) as f64 * c2;
            sum += term;
        }
        s * sum
    } else {
        // (2/π)(θ + sin θ cos θ (1 + (2/3) cos²θ + … up to cos^(df−3) θ)); df = 1: 2θ/π.
        let mut extra = 0.0;
        if df > 1 {
            let (mut term, mut sum) = (1.0, 1.0);
            for j in 1..(df - 1) / 2 {
                term *= (2 * j) as f64 / (2 * j + 1) as f64 * c2;
                sum += term;
            }
            extra = s * theta.cos() * sum;
        }
        2.0 / std::f64::consts::PI * (theta + extra)
    }
}

/// The two-sided quantile of Student's t: the t with P(|T| < t) = `level` (0.95 gives
/// 12.706 for df = 1, 4.303 for df = 2, 1.960 for large df), by bisection of the exact
/// distribution to round-off. `df` is capped at [`MAX_DF`]; NaN for df = 0 or a level outside
/// (0, 1).
pub fn student_t_quantile(level: f64, df: u64) -> f64 {
    if df == 0 || !(level > 0.0 && level < 1.0) {
        return f64::NAN;
    }
    let df = df.min(MAX_DF);
    let mut hi = 1.0;
    // The quantile of df = 1 at level 1 − 1e-15 is about 6e14: 64 doublings reach any level.
    for _ in 0..64 {
        if two_sided_cdf(hi, df) >= level {
            break;
        }
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if two_sided_cdf(mid, df) < level {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The least-squares slope of ln e against ln dr over the points with a positive spacing and
/// a positive finite error, with its Student-t interval at `level` (such as 0.95):
/// slope ± t(level, k − 2) · √(SSR / (k − 2) / Sxx), SSR the residual sum of squares and
/// Sxx = Σ (ln dr − mean)². `None` with fewer than two points or a single distinct spacing.
pub fn order_fit(dr: &[f64], err: &[f64], level: f64) -> Option<OrderFit> {
    let pts: Vec<(f64, f64)> = dr
        .iter()
        .zip(err)
        .filter(|(h, e)| **h > 0.0 && h.is_finite() && **e > 0.0 && e.is_finite())
        .map(|(h, e)| (h.ln(), e.ln()))
        .collect();
    let k = pts.len();
    if k < 2 {
        return None;
    }
    let kf = k as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / kf;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / kf;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
    let interval = (k >= 3).then(|| {
        let ssr: f64 = pts
            .iter()
            .map(|p| (p.1 - my - slope * (p.0 - mx)).powi(2))
            .sum();
        let df = (k - 2) as u64;
        let half = student_t_quantile(level, df) * (ssr / df as f64 / sxx).sqrt();
        (slope - half, slope + half)
    });
    Some(OrderFit {
        order: slope,
        grids: k,
        interval,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs()
    }

    #[test]
    fn t_quantiles_from_closed_forms() {
        // df = 1 is Cauchy: t = tan(level · π/2).
        let want = (0.95 * std::f64::consts::FRAC_PI_2).tan();
        assert!(close(student_t_quantile(0.95, 1), want, 1e-12));
        // df = 2: P(|T| < t) = t / √(2 + t²), so t = √(2 L² / (1 − L²)).
        let l: f64 = 0.95;
        let want = (2.0 * l * l / (1.0 - l * l)).sqrt();
        assert!(close(student_t_quantile(0.95, 2), want, 1e-12));
        assert!(close(student_t_quantile(0.95, 2), 4.302_652_73, 1e-8));
        // df = 3: P(|T| < t) = (2/π)(θ + sin θ cos θ); the tabulated 3.182446.
        assert!(close(student_t_quantile(0.95, 3), 3.182_446_305, 1e-8));
        // Large df approach the normal quantile 1.959964.
        let t = student_t_quantile(0.95, 1_000_000);
        assert!(t > 1.959_964 && t < 1.959_964 + 3e-4, "{t}");
        assert!(student_t_quantile(0.95, 0).is_nan());
        assert!(student_t_quantile(1.0, 4).is_nan());
    }

    #[test]
    fn exact_power_laws_fit_their_order_with_a_zero_width_interval() {
        let dr: Vec<f64> = [21.0, 31.0, 41.0, 61.0, 81.0]
            .iter()
            .map(|n| 1.0 / (n - 1.0))
            .collect();
        for p in [1.0, 2.0, 3.5] {
            let e: Vec<f64> = dr.iter().map(|h| 3.0 * h.powf(p)).collect();
            let f = order_fit(&dr, &e, 0.95).unwrap();
            assert_eq!(f.grids, 5);
            assert!((f.order - p).abs() < 1e-12, "{f:?}");
            let (lo, hi) = f.interval.unwrap();
            // Round-off residuals only.
            assert!(hi - lo < 1e-10 && lo <= f.order && f.order <= hi, "{f:?}");
        }
    }

    #[test]
    fn interval_of_points_off_the_line_computed_by_hand() {
        // ln dr = 0, 1, 2, 3 and ln e = 2 ln dr + (δ, −δ, −δ, δ): the residual pattern is
        // orthogonal to 1 and ln dr, so the slope stays 2, SSR = 4δ², Sxx = 5 and the
        // half-width is t(0.95, 2) · √(4δ² / 2 / 5).
        let d = 0.1;
        let x = [0.0f64, 1.0, 2.0, 3.0];
        let r = [d, -d, -d, d];
        let dr: Vec<f64> = x.iter().map(|v| v.exp()).collect();
        let e: Vec<f64> = x.iter().zip(r).map(|(v, r)| (2.0 * v + r).exp()).collect();
        let f = order_fit(&dr, &e, 0.95).unwrap();
        assert!((f.order - 2.0).abs() < 1e-12);
        let half = student_t_quantile(0.95, 2) * (4.0 * d * d / 2.0 / 5.0).sqrt();
        let (lo, hi) = f.interval.unwrap();
        assert!((lo - (2.0 - half)).abs() < 1e-12 && (hi - (2.0 + half)).abs() < 1e-12);
        assert!(close(half, 0.272_124, 1e-5), "{half}");
    }

    #[test]
    fn too_few_grids() {
        assert_eq!(order_fit(&[0.1], &[0.01], 0.95), None);
        assert_eq!(order_fit(&[0.1, 0.1], &[0.01, 0.02], 0.95), None);
        let f = order_fit(&[0.2, 0.1, 0.05], &[0.04, 0.0, f64::NAN], 0.95);
        assert_eq!(f, None, "zero and NaN errors are dropped");
        let f = order_fit(&[0.2, 0.1], &[0.04, 0.01], 0.95).unwrap();
        assert!((f.order - 2.0).abs() < 1e-12 && f.interval.is_none());
    }
}

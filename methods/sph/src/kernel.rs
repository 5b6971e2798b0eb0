//! Smoothing kernels in two dimensions, normalised so that `∫ W dA = 1`, and their support.
//!
//! With `q = r/h`:
//!
//! ```text
//! Wendland C2:  W = 7/(4π h²) (1 − q/2)⁴ (1 + 2q),              0 <= q < 2     (S2)
//! cubic spline: W = 10/(7π h²) (1 − 3q²/2 + 3q³/4),              0 <= q < 1
//!                   10/(7π h²) (2 − q)³/4,                       1 <= q < 2     (S3)
//! Gaussian:     W = 1/(π h²) exp(−q²),                           0 <= q < 3     (S4)
//! ```
//!
//! The support radius is `κ h` with `κ = 2` (Wendland, cubic spline) or `κ = 3` (Gaussian,
//! truncated there), and the scheme ties it to the PPE support: `κ h = r_e`.

use serde::{Deserialize, Serialize};

/// Which smoothing kernel the Laplacian differentiates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kernel {
    /// Wendland (1995) C2, support `2h` (Eq. S2). The default: positive, no pairing
    /// instability, smooth second derivative.
    #[default]
    WendlandC2,
    /// The M4 cubic spline of Monaghan & Lattanzio (1985), support `2h` (Eq. S3).
    CubicSpline,
    /// The Gaussian, truncated at `3h` (Eq. S4); the truncation loses `e⁻⁹ ≈ 1.2e-4` of the
    /// mass.
    Gaussian,
}

impl Kernel {
    /// `κ`: the support radius in units of the smoothing length `h`.
    pub fn support(self) -> f64 {
        match self {
            Self::WendlandC2 | Self::CubicSpline => 2.0,
            Self::Gaussian => 3.0,
        }
    }

    /// `W(r)` for a smoothing length `h`.
    pub fn value(self, r: f64, h: f64) -> f64 {
        let q = r / h;
        let pi = std::f64::consts::PI;
        match self {
            Self::WendlandC2 if q < 2.0 => {
                let u = 1.0 - 0.5 * q;
                7.0 / (4.0 * pi * h * h) * u * u * u * u * (1.0 + 2.0 * q)
            }
            Self::CubicSpline if q < 1.0 => {
                10.0 / (7.0 * pi * h * h) * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
            }
            Self::CubicSpline if q < 2.0 => {
                let u = 2.0 - q;
                10.0 / (7.0 * pi * h * h) * 0.25 * u * u * u
            }
            Self::Gaussian if q < 3.0 => (-q * q).exp() / (pi * h * h),
            _ => 0.0,
        }
    }

    /// `dW/dr` at `r` for a smoothing length `h` (non-positive for every kernel here).
    pub fn derivative(self, r: f64, h: f64) -> f64 {
        let q = r / h;
        let pi = std::f64::consts::PI;
        match self {
            Self::WendlandC2 if q < 2.0 => {
                let u = 1.0 - 0.5 * q;
                -7.0 / (4.0 * pi * h * h * h) * 5.0 * q * u * u * u
            }
            Self::CubicSpline if q < 1.0 => {
                10.0 / (7.0 * pi * h * h * h) * (-3.0 * q + 2.25 * q * q)
            }
            Self::CubicSpline if q < 2.0 => {
                let u = 2.0 - q;
                -10.0 / (7.0 * pi * h * h * h) * 0.75 * u * u
            }
            Self::Gaussian if q < 3.0 => -2.0 * q * (-q * q).exp() / (pi * h * h * h),
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KERNELS: [Kernel; 3] = [Kernel::WendlandC2, Kernel::CubicSpline, Kernel::Gaussian];

    /// `∫ W dA = 2π ∫ W(r) r dr` by the midpoint rule: 1 up to the quadrature error (and the
    /// Gaussian's truncation, `e⁻⁹`).
    #[test]
    fn kernels_are_normalised() {
        for k in KERNELS {
            let h = 0.7;
            let n = 20_000;
            let top = k.support() * h;
            let dr = top / n as f64;
            let mass: f64 = (0..n)
                .map(|i| {
                    let r = (i as f64 + 0.5) * dr;
                    std::f64::consts::TAU * k.value(r, h) * r * dr
                })
                .sum();
            let truncation = if k == Kernel::Gaussian { 1.3e-4 } else { 1e-7 };
            assert!((mass - 1.0).abs() < truncation, "{k:?}: {mass}");
        }
    }

    /// The derivative matches a central difference of the value, and vanishes at the edge.
    #[test]
    fn derivatives_match_central_differences() {
        for k in KERNELS {
            let h = 1.3;
            for i in 1..40 {
                let r = i as f64 * k.support() * h / 40.0;
                let e = 1e-6;
                let fd = (k.value(r + e, h) - k.value(r - e, h)) / (2.0 * e);
                assert!((k.derivative(r, h) - fd).abs() < 1e-7, "{k:?} at {r}");
                assert!(k.derivative(r, h) <= 0.0);
            }
            assert_eq!(k.value(k.support() * h, h), 0.0);
            assert_eq!(k.derivative(k.support() * h, h), 0.0);
        }
    }
}

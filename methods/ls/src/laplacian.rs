//! The Laplacian of a weighted least-squares second-order Taylor fit.
//!
//! For neighbours `j` at offsets `(h_j, k_j)` from the centre, the second-order Taylor
//! expansion (Eq. 10–11) gives one equation per neighbour (Eq. 12–13):
//!
//! ```text
//! a_j · Df = f_j − f_0,   a_j = (h, k, h²/2, hk, k²/2),   Df = (f_x, f_y, f_xx, f_xy, f_yy).
//! ```
//!
//! The overdetermined system is solved in the weighted least-squares sense, minimising
//! `Σ_j ω_j (a_j · Df − (f_j − f_0))²` with `ω_j = w_j^p`, `w_j = r_e/r_j − 1` (Eq. 14–15;
//! the paper squares the weight, `p = 2`; as printed, Eq. 14 leaves the residual unsquared and
//! Eq. 15 calls `r_e` and `r` by `R` and `dr`). The normal equations (Eq. 16–17) read
//! `M Df = Σ_j ω_j a_j (f_j − f_0)` with `M = Σ_j ω_j a_j a_jᵀ`, so
//!
//! ```text
//! f_xx + f_yy = Σ_j c_j (f_j − f_0),   c_j = ω_j (e_xx + e_yy)ᵀ M⁻¹ a_j.
//! ```
//!
//! Entry point: [`laplacian`].
//!
//! # note
//! The offsets are divided by `r_e` before `M` is formed, so the entries of the scaled matrix
//! `M̂` are all of order one and its condition number measures the geometry of the
//! neighbourhood alone; the weights are scaled back by `1/r_e²`. `M̂` is factored by Cholesky
//! and inverted (5×5, on the stack; `bcbench_core::taylor`). The neighbourhood is rejected when `M̂` is not positive
//! definite or when its reciprocal condition number in the 1-norm,
//! `1/(‖M̂‖₁ ‖M̂⁻¹‖₁)`, falls below `min_rcond`: the fit is singular when the neighbours
//! are collinear or lie on a conic through the centre, since then some combination of
//! `(h, k, h², hk, k²)` vanishes on all of them.

use bcbench_core::taylor::TaylorFit;
use bcbench_core::{StencilError, Vec2};
use nalgebra::Vector5;

use crate::LeastSquaresParams;

/// Registered name, used in error messages.
pub(crate) const SCHEME: &str = "ls";

/// Weights `c_j` with `∇²f(centre) ≈ Σ_j c_j (f_j − f_centre)` from the weighted
/// least-squares Taylor fit (Eq. 10–17), written into `weights` (cleared first), one per
/// neighbour in order. `re` is the support radius `r_e`. Returns the reciprocal condition
/// number (1-norm) of the scaled normal matrix, a measure of how well the neighbourhood
/// determines the fit.
///
/// Neighbours at or beyond `r_e` carry zero weight and do not count. Fails with
/// [`StencilError::TooFewNeighbours`] below five neighbours strictly within `r_e`, and with
/// [`StencilError::Degenerate`] when a neighbour coincides with the centre or the fit is
/// singular or too ill-conditioned (see the module note).
pub fn laplacian(
    params: &LeastSquaresParams,
    centre: Vec2,
    neighbours: &[Vec2],
    re: f64,
    weights: &mut Vec<f64>,
) -> Result<f64, StencilError> {
    let inv_re = 1.0 / re;
    // c_j = ω_j zᵀ â_j / r_e² with z = M̂⁻¹ (e_xx + e_yy).
    let fit = TaylorFit {
        scheme: SCHEME,
        matrix: "the scaled normal matrix of the Taylor fit",
        min_rcond: params.min_rcond,
        inv_length: inv_re,
        scale: inv_re * inv_re,
        support: re,
    };
    // The fit weight ω_j of Eq. 15 from the scaled distance.
    let weight = |d: Vec2| {
        let r2 = (d * inv_re).norm_squared();
        if r2 == 0.0 {
            None
        } else if r2 < 1.0 {
            Some(fit_weight(1.0 / r2.sqrt() - 1.0, params.weight_power))
        } else {
            Some(0.0)
        }
    };
    fit.laplacian(centre, neighbours, weights, weight, taylor_row)
}

/// One row `a = (h, k, h²/2, hk, k²/2)` of the Taylor system (Eq. 13).
#[inline]
fn taylor_row(s: Vec2) -> Vector5<f64> {
    Vector5::new(s.x, s.y, 0.5 * s.x * s.x, s.x * s.y, 0.5 * s.y * s.y)
}

/// `ω = w^p`, with the paper's square (`p = 2`) computed exactly.
#[inline]
fn fit_weight(w: f64, p: f64) -> f64 {
    if p == 2.0 { w * w } else { w.powf(p) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::testing::lattice_where;

    fn lattice(re: f64, keep: impl Fn(Vec2) -> bool) -> Vec<Vec2> {
        lattice_where(&bcbench_core::SchemeContext { dr: 1.0, re }, keep)
    }

    /// The weights of the default parameters at the origin for neighbours `nb` within `re`.
    fn default_weights(nb: &[Vec2], re: f64) -> Vec<f64> {
        let mut w = Vec::new();
        laplacian(
            &LeastSquaresParams::default(),
            Vec2::zeros(),
            nb,
            re,
            &mut w,
        )
        .unwrap();
        w
    }

    #[test]
    fn neighbours_outside_the_support_get_zero_weight() {
        let mut nb = lattice(2.1, |_| true);
        nb.push(Vec2::new(2.1, 0.0));
        nb.push(Vec2::new(0.0, -3.0));
        let w = default_weights(&nb, 2.1);
        assert_eq!(w.len(), nb.len());
        assert_eq!(&w[nb.len() - 2..], &[0.0, 0.0]);
    }

    /// The weights depend on the geometry only through `offset/r_e`: scaling every length by
    /// `s` scales the weights by exactly `1/s²` up to round-off.
    #[test]
    fn weights_scale_with_the_inverse_square_of_the_length_scale() {
        let nb: Vec<Vec2> = lattice(2.1, |o| o.y >= 0.0);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let p = LeastSquaresParams::default();
        laplacian(&p, Vec2::zeros(), &nb, 2.1, &mut a).unwrap();
        let small: Vec<Vec2> = nb.iter().map(|o| o * 1e-3).collect();
        laplacian(&p, Vec2::zeros(), &small, 2.1e-3, &mut b).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!((x * 1e6 - y).abs() <= 1e-12 * y.abs().max(1e6 * a[0].abs()));
        }
    }

    /// On the full lattice the stencil is symmetric under the lattice's quarter turn:
    /// neighbours at equal distance get equal weights.
    #[test]
    fn equal_distance_means_equal_weight_on_the_full_lattice() {
        let nb = lattice(3.1, |_| true);
        let w = default_weights(&nb, 3.1);
        for (i, a) in nb.iter().enumerate() {
            for (j, b) in nb.iter().enumerate() {
                if (a.norm_squared() - b.norm_squared()).abs() < 1e-12
                    && a.x.abs().min(a.y.abs()) == b.x.abs().min(b.y.abs())
                {
                    assert!((w[i] - w[j]).abs() <= 1e-12 * w[i].abs(), "{a} {b}");
                }
            }
        }
    }

    /// Points a hair off a line pass Cholesky but not the condition test, unless it is off.
    #[test]
    fn nearly_collinear_neighbours_fail_the_condition_test() {
        let nb: Vec<Vec2> = (1..=8)
            .map(|i| {
                let t = i as f64 / 4.0 - 1.125;
                Vec2::new(t, 1e-6 * t * t * t)
            })
            .collect();
        let mut w = Vec::new();
        let strict = LeastSquaresParams::default();
        let err = laplacian(&strict, Vec2::zeros(), &nb, 2.1, &mut w).unwrap_err();
        assert!(
            matches!(err, StencilError::Degenerate { ref message, .. }
                if message.contains("reciprocal condition number")),
            "{err}"
        );
        let lax = LeastSquaresParams {
            min_rcond: 0.0,
            ..strict
        };
        let rcond = laplacian(&lax, Vec2::zeros(), &nb, 2.1, &mut w).unwrap();
        assert!(rcond < strict.min_rcond);
    }

    #[test]
    fn other_weight_powers_are_applied() {
        let nb = lattice(2.1, |o| o.y >= 0.0);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let square = LeastSquaresParams::default();
        let plain = LeastSquaresParams {
            weight_power: 0.0,
            ..square
        };
        laplacian(&square, Vec2::zeros(), &nb, 2.1, &mut a).unwrap();
        laplacian(&plain, Vec2::zeros(), &nb, 2.1, &mut b).unwrap();
        assert!(a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-3));
    }

    #[test]
    fn weights_that_underflow_or_overflow_are_named_as_such() {
        // At r_e = 2.1 dr the base 1/r − 1 of Eq. 15 is 1.1 at dr, 0.485 at √2 dr and 0.05 at
        // 2 dr: the power 5000 keeps the four nearest (1.1^5000 ≈ 1e207) and underflows the
        // other eight to zero; the power 10^4 overflows the nearest.
        let nb = lattice(2.1, |_| true);
        assert_eq!(nb.len(), 12);
        let mut w = Vec::new();
        let with = |weight_power| LeastSquaresParams {
            weight_power,
            ..LeastSquaresParams::default()
        };
        let err = laplacian(&with(5000.0), Vec2::zeros(), &nb, 2.1, &mut w).unwrap_err();
        assert!(
            matches!(
                err,
                StencilError::WeightsVanish {
                    within: 12,
                    positive: 4,
                    needed: 5,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("underflows"), "{err}");
        let err = laplacian(&with(1e4), Vec2::zeros(), &nb, 2.1, &mut w).unwrap_err();
        assert!(
            matches!(err, StencilError::Degenerate { .. }) && err.to_string().contains("overflows"),
            "{err}"
        );
    }
}

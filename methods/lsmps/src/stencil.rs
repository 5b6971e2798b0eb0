//! The LSMPS type A Laplacian (README, Eq. L1–L6).
//!
//! For a centre `x_i` and neighbours `x_j` within `r_e`, with `x_ij = x_j − x_i`:
//!
//! ```text
//! p(x)  = (x, y, x², xy, y²)                                         (L1)
//! w(r)  = (1 − r/r_e)^k  for r < r_e, 0 otherwise (k = 2)              (L2)
//! M_i   = Σ_j w(|x_ij|) p(x_ij/r_s) p(x_ij/r_s)ᵀ                        (L3)
//! b_i   = Σ_j w(|x_ij|) p(x_ij/r_s) (f_j − f_i)                         (L4)
//! H     = diag(1/r_s, 1/r_s, 2/r_s², 1/r_s², 2/r_s²)                    (L5)
//! (∂_x, ∂_y, ∂_xx, ∂_xy, ∂_yy) f(x_i) ≈ H M_i⁻¹ b_i                     (L6)
//! ```
//!
//! so `∇²f(x_i) ≈ Σ_j c_j (f_j − f_i)` with `c_j = w_j (2/r_s²) zᵀ p(x_ij/r_s)` and
//! `z = M_i⁻¹ (e_3 + e_5)` (`M_i` is symmetric).
//!
//! # note
//! `M_i` is factored by Cholesky and inverted (5×5, on the stack). The neighbourhood is
//! rejected when `M_i` is not positive definite or its reciprocal condition number in the
//! 1-norm falls below `min_rcond`: the fit is singular when the neighbours are collinear or lie
//! on a conic through the centre.

use bcbench_core::neighbourhood::check_context;
use bcbench_core::taylor::TaylorFit;
use bcbench_core::{SchemeContext, Stencil, StencilError, Vec2};
use nalgebra::Vector5;

use crate::LsmpsParams;

/// Registered name, used in error messages.
pub(crate) const SCHEME: &str = "lsmps";

/// The scheme prepared for one case: the support radius `r_e`, the scaling length `r_s` and
/// the validated parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prepared {
    re: f64,
    rs: f64,
    exponent: f64,
    min_rcond: f64,
}

impl Prepared {
    /// The scheme for spacing `ctx.dr` and support radius `ctx.re`: `r_s = rs_factor · dr`.
    /// Fails with [`StencilError::Degenerate`] (at the origin) when `dr` or `r_e` is not a
    /// positive finite number.
    pub fn new(params: &LsmpsParams, ctx: &SchemeContext) -> Result<Self, StencilError> {
        check_context(SCHEME, ctx)?;
        Ok(Self {
            re: ctx.re,
            rs: params.rs_factor * ctx.dr,
            exponent: params.weight_exponent,
            min_rcond: params.min_rcond,
        })
    }

    /// The scaling length `r_s` of L1–L5.
    pub fn rs(&self) -> f64 {
        self.rs
    }

    /// The weight `w(r)` of L2: `(1 − r/r_e)^k` inside the support, zero on and beyond it.
    #[inline]
    pub fn weight(&self, r: f64) -> f64 {
        if r >= self.re {
            return 0.0;
        }
        let u = 1.0 - r / self.re;
        if self.exponent == 2.0 {
            u * u
        } else {
            u.powf(self.exponent)
        }
    }

    /// Writes the weights `c_j` with `∇²f(centre) ≈ Σ_j c_j (f_j − f_centre)` (L1–L6) into
    /// `weights` (cleared first), one per neighbour in order, and returns the reciprocal
    /// condition number (1-norm) of the moment matrix `M_i`. [`Stencil::laplacian`] is this
    /// without the condition number.
    ///
    /// Neighbours at or beyond `r_e` get weight zero and do not count. Fails with
    /// [`StencilError::TooFewNeighbours`] below five neighbours strictly within `r_e`, and
    /// with [`StencilError::Degenerate`] when a neighbour coincides with the centre or when
    /// `M_i` is singular or too ill-conditioned.
    pub fn fit(
        &self,
        centre: Vec2,
        neighbours: &[Vec2],
        weights: &mut Vec<f64>,
    ) -> Result<f64, StencilError> {
        let inv_rs = 1.0 / self.rs;
        // Rows 3 and 5 of H M⁻¹ are (2/r_s²) times rows 3 and 5 of M⁻¹.
        let fit = TaylorFit {
            scheme: SCHEME,
            matrix: "the moment matrix",
            min_rcond: self.min_rcond,
            inv_length: inv_rs,
            scale: 2.0 * inv_rs * inv_rs,
            support: self.re,
        };
        let weight = |d: Vec2| {
            let r = d.norm();
            (r != 0.0).then(|| self.weight(r))
        };
        fit.laplacian(centre, neighbours, weights, weight, monomials)
    }
}

impl Stencil for Prepared {
    fn laplacian(
        &self,
        centre: Vec2,
        neighbours: &[Vec2],
        weights: &mut Vec<f64>,
    ) -> Result<(), StencilError> {
        self.fit(centre, neighbours, weights).map(|_| ())
    }
}

/// `p(s) = (s_x, s_y, s_x², s_x s_y, s_y²)` of L1, the scaled offset `s = x_ij / r_s`.
#[inline]
fn monomials(s: Vec2) -> Vector5<f64> {
    Vector5::new(s.x, s.y, s.x * s.x, s.x * s.y, s.y * s.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::testing::lattice_where;

    fn prepared(dr: f64, ratio: f64) -> Prepared {
        let ctx = SchemeContext { dr, re: ratio * dr };
        Prepared::new(&LsmpsParams::default(), &ctx).unwrap()
    }

    #[test]
    fn weight_is_one_at_the_centre_and_zero_at_the_support_edge() {
        let p = prepared(1.0, 2.1);
        assert_eq!(p.weight(0.0), 1.0);
        assert!((p.weight(1.05) - 0.25).abs() < 1e-15);
        assert_eq!(p.weight(2.1), 0.0);
        assert_eq!(p.weight(3.0), 0.0);
    }

    #[test]
    fn neighbours_outside_the_support_get_zero_weight() {
        let ctx = SchemeContext { dr: 1.0, re: 2.1 };
        let p = prepared(1.0, 2.1);
        let mut nb = ctx.lattice_offsets();
        nb.push(Vec2::new(2.1, 0.0));
        nb.push(Vec2::new(0.0, -3.0));
        let mut w = Vec::new();
        p.fit(Vec2::zeros(), &nb, &mut w).unwrap();
        assert_eq!(w.len(), nb.len());
        assert_eq!(&w[nb.len() - 2..], &[0.0, 0.0]);
    }

    /// The scaling `H` is a change of basis: in exact arithmetic the weights do not depend on
    /// `r_s`, only the conditioning of `M_i` does.
    #[test]
    fn weights_do_not_depend_on_the_scaling_length() {
        let ctx = SchemeContext { dr: 0.1, re: 0.21 };
        let nb = lattice_where(&ctx, |o| o.y >= 0.0);
        let mut out = Vec::new();
        for rs_factor in [0.5, 1.0, 2.1] {
            let params = LsmpsParams {
                rs_factor,
                ..LsmpsParams::default()
            };
            let p = Prepared::new(&params, &ctx).unwrap();
            let mut w = Vec::new();
            let rcond = p.fit(Vec2::zeros(), &nb, &mut w).unwrap();
            out.push((w, rcond));
        }
        for (w, _) in &out[1..] {
            for (a, b) in w.iter().zip(&out[0].0) {
                assert!((a - b).abs() <= 1e-10 * b.abs().max(1.0), "{a} vs {b}");
            }
        }
        // r_s = dr keeps the entries of M_i of order one: better conditioned than r_s = r_e/4.
        assert!(out[1].1 > out[0].1, "{} vs {}", out[1].1, out[0].1);
    }

    #[test]
    fn other_weight_exponents_are_applied() {
        let ctx = SchemeContext { dr: 1.0, re: 2.1 };
        let nb = lattice_where(&ctx, |o| o.y >= 0.0);
        let flat = LsmpsParams {
            weight_exponent: 0.0,
            ..LsmpsParams::default()
        };
        let (mut a, mut b) = (Vec::new(), Vec::new());
        prepared(1.0, 2.1).fit(Vec2::zeros(), &nb, &mut a).unwrap();
        Prepared::new(&flat, &ctx)
            .unwrap()
            .fit(Vec2::zeros(), &nb, &mut b)
            .unwrap();
        assert!(a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-3));
    }

    #[test]
    fn invalid_contexts_are_refused() {
        for (dr, re) in [(0.0, 2.1), (1.0, f64::NAN), (-1.0, 2.0)] {
            let ctx = SchemeContext { dr, re };
            assert!(Prepared::new(&LsmpsParams::default(), &ctx).is_err());
        }
    }
}

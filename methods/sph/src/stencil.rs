//! The SPH Laplacian of Morris, Fox & Zhu (1997) and Cummins & Rudman (1999):
//!
//! ```text
//! ∇²p_i ≈ Σ_j 2 V_j (p_i − p_j) (x_ij · ∇_i W_ij) / (|x_ij|² + η²),   x_ij = x_i − x_j   (S1)
//! ```
//!
//! With `∇_i W_ij = W'(r) x_ij / r` the product `x_ij · ∇_i W_ij = r W'(r)` is non-positive,
//! so in difference form `Σ_j c_j (p_j − p_i)` the weight of neighbour `j` is
//!
//! ```text
//! c_j = −2 V_j r_j W'(r_j) / (r_j² + η²)  >=  0,      V_j = dr²,  η = η_h h,  κ h = r_e.
//! ```
//!
//! With `normalisation = "lattice"` (the default) every weight is multiplied by one constant
//! per case, `s = 2d / Σ_o c(|o|) |o|²` summed over the perfect lattice offsets `o` within the
//! support (README, Eq. S5), so that the operator gives `∇²|x|² = 2d` exactly on the perfect
//! lattice, as the MPS Laplacian does with its `λ` and `n0` of the perfect lattice (paper
//! Eq. 21). Without it the lattice sum misses the continuous moment by a few per cent at
//! `r_e = 2.1 dr`, a bias that refinement does not remove.
//!
//! # note
//! Every neighbour, fluid particle, ghost or wall node, carries the volume `dr²` of a lattice
//! particle: the treatments place their extra points on the lattice spacing. The operator is
//! not consistent: it is exact for linear functions only on point-symmetric neighbourhoods,
//! and reproduces `∇²(x²) = 2` only up to the lattice quadrature error of the kernel (README).

use bcbench_core::neighbourhood::{check_context, count_within, neighbour_weights, no_neighbours};
use bcbench_core::{SchemeContext, Stencil, StencilError, Vec2};

use crate::{Kernel, Normalisation, SphParams};

/// Registered name, used in error messages.
pub(crate) const SCHEME: &str = "sph";

/// The scheme prepared for one case: kernel, smoothing length, `η²`, particle volume and the
/// lattice normalisation constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prepared {
    kernel: Kernel,
    h: f64,
    eta2: f64,
    volume: f64,
    scale: f64,
}

impl Prepared {
    /// The scheme for spacing `ctx.dr` and support radius `ctx.re`: `h = r_e/κ`,
    /// `η = eta · h`, `V = dr²`, and the normalisation constant `s` of Eq. S5 (1 without
    /// normalisation). Fails with [`StencilError::Degenerate`] (at the origin) when
    /// `dr` or `r_e` is not a positive finite number.
    pub fn new(params: &SphParams, ctx: &SchemeContext) -> Result<Self, StencilError> {
        check_context(SCHEME, ctx)?;
        let h = ctx.re / params.kernel.support();
        let eta = params.eta * h;
        let mut prepared = Self {
            kernel: params.kernel,
            h,
            eta2: eta * eta,
            volume: ctx.dr * ctx.dr,
            scale: 1.0,
        };
        if params.normalisation == Normalisation::Lattice {
            // Σ_o c(|o|) |o|² over the perfect lattice; positive, since the nearest offsets
            // (|o| = dr < r_e) have positive weight.
            let moment: f64 = ctx
                .lattice_offsets()
                .iter()
                .map(|o| prepared.weight(o.norm_squared()) * o.norm_squared())
                .sum();
            prepared.scale = 4.0 / moment;
        }
        Ok(prepared)
    }

    /// The weight `c` of Eq. S1 (times `s`) of a neighbour at squared distance `r2 > 0`.
    fn weight(&self, r2: f64) -> f64 {
        let r = r2.sqrt();
        -2.0 * self.scale * self.volume * r * self.kernel.derivative(r, self.h) / (r2 + self.eta2)
    }

    /// The normalisation constant `s` of Eq. S5 (1 when the scheme is not normalised).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The smoothing length `h = r_e/κ`.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Writes the weights `c_j >= 0` of Eq. S1 in difference form into `weights` (cleared
    /// first), one per neighbour in order.
    ///
    /// Neighbours at or beyond the support get weight zero. Fails with
    /// [`StencilError::TooFewNeighbours`] when no neighbour lies within the support, and with
    /// [`StencilError::Degenerate`] when a neighbour coincides with the centre.
    pub fn laplacian(
        &self,
        centre: Vec2,
        neighbours: &[Vec2],
        weights: &mut Vec<f64>,
    ) -> Result<(), StencilError> {
        let mut any = false;
        neighbour_weights(SCHEME, centre, neighbours, weights, |_, r2| {
            let c = self.weight(r2);
            any |= c > 0.0;
            c
        })?;
        if !any {
            return Err(no_neighbours(
                SCHEME,
                centre,
                count_within(centre, neighbours, self.h * self.kernel.support()),
            ));
        }
        Ok(())
    }
}

impl Stencil for Prepared {
    fn laplacian(
        &self,
        centre: Vec2,
        neighbours: &[Vec2],
        weights: &mut Vec<f64>,
    ) -> Result<(), StencilError> {
        Prepared::laplacian(self, centre, neighbours, weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prepared(kernel: Kernel, ratio: f64, dr: f64) -> Prepared {
        let params = SphParams {
            kernel,
            ..SphParams::default()
        };
        Prepared::new(&params, &SchemeContext { dr, re: ratio * dr }).unwrap()
    }

    #[test]
    fn smoothing_length_is_tied_to_the_support() {
        assert_eq!(prepared(Kernel::WendlandC2, 2.1, 1.0).h(), 1.05);
        assert_eq!(prepared(Kernel::CubicSpline, 2.1, 1.0).h(), 1.05);
        assert!((prepared(Kernel::Gaussian, 2.1, 1.0).h() - 0.7).abs() < 1e-15);
    }

    #[test]
    fn weights_are_non_negative_and_vanish_beyond_the_support() {
        let p = prepared(Kernel::WendlandC2, 2.1, 1.0);
        let nb = [
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 2.1),
            Vec2::new(3.0, 0.0),
        ];
        let mut w = Vec::new();
        p.laplacian(Vec2::zeros(), &nb, &mut w).unwrap();
        assert!(w[0] > 0.0);
        assert_eq!(&w[1..], &[0.0, 0.0]);
    }

    #[test]
    fn no_neighbour_within_the_support_or_a_coincident_one_is_an_error() {
        let p = prepared(Kernel::CubicSpline, 2.1, 1.0);
        let c = Vec2::new(0.5, 0.25);
        let mut w = Vec::new();
        let err = p
            .laplacian(c, &[c + Vec2::new(2.5, 0.0)], &mut w)
            .unwrap_err();
        assert!(matches!(err, StencilError::TooFewNeighbours { .. }));
        let err = p.laplacian(c, &[c], &mut w).unwrap_err();
        assert!(matches!(err, StencilError::Degenerate { .. }));
        assert!(err.to_string().contains("(0.500000, 0.250000)"), "{err}");
    }

    #[test]
    fn invalid_contexts_are_refused() {
        let ctx = SchemeContext { dr: 0.0, re: 2.1 };
        assert!(Prepared::new(&SphParams::default(), &ctx).is_err());
    }
}

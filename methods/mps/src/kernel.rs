//! The MPS kernel and its perfect-lattice moments.
//!
//! ```text
//! w(r) = r_e/r − 1  for r < r_e,   0 otherwise                       (Eq. 19)
//! n0   = Σ_o w(|o|),   λ = Σ_o w(|o|) |o|² / Σ_o w(|o|)               (Eq. 21)
//! ```
//!
//! Entry point: [`Kernel::lattice`], summing over the offsets `o` of the perfect square lattice
//! of spacing `dr` within `r_e` ([`SchemeContext::lattice_offsets`]).
//!
//! # note
//! The kernel is singular at `r = 0`; callers reject a neighbour that coincides with the centre
//! before evaluating it.

use bcbench_core::{Error, SchemeContext};

/// Registered name, used in error messages.
pub(crate) const SCHEME: &str = "mps";

/// The MPS weight function of support `r_e` (Eq. 19) together with the number density `n0`
/// and the Laplacian correction `λ` (Eq. 21) of the perfect lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kernel {
    /// Support radius `r_e`.
    pub re: f64,
    /// Reference particle number density `n0 = Σ w(|o|)` of the perfect lattice.
    pub n0: f64,
    /// `λ = Σ w(|o|) |o|² / n0` of the perfect lattice (a length squared).
    pub lambda: f64,
}

impl Kernel {
    /// The kernel of `ctx` with `n0` and `λ` summed over the perfect lattice of spacing `dr`
    /// (Eq. 21). `None` when `dr` or `r_e` is not a positive finite number or when no lattice
    /// site lies within `r_e` (`r_e <= dr`), since `n0` would vanish.
    pub fn lattice(ctx: &SchemeContext) -> Option<Self> {
        let valid = |v: f64| v.is_finite() && v > 0.0;
        if !(valid(ctx.dr) && valid(ctx.re)) {
            return None;
        }
        let (mut n0, mut moment) = (0.0, 0.0);
        for o in ctx.lattice_offsets() {
            let r2 = o.norm_squared();
            let w = weight(r2.sqrt(), ctx.re);
            n0 += w;
            moment += w * r2;
        }
        // A lattice site at exactly r_e carries zero weight, so test the sum, not the count.
        (n0 > 0.0).then(|| Self {
            re: ctx.re,
            n0,
            lambda: moment / n0,
        })
    }

    /// `w(r)` of Eq. 19 for `r > 0`.
    #[inline]
    pub fn weight(&self, r: f64) -> f64 {
        weight(r, self.re)
    }
}

/// Eq. 19: `r_e/r − 1` inside the support, zero on and beyond its edge.
#[inline]
fn weight(r: f64, re: f64) -> f64 {
    if r < re { re / r - 1.0 } else { 0.0 }
}

/// The perfect lattice has no site within `r_e`, so `n0` is zero (or `dr`, `r_e` are invalid).
pub(crate) fn no_lattice(ctx: &SchemeContext) -> Error {
    Error::Parameter {
        name: "re_factor".into(),
        message: format!(
            "{SCHEME}: the perfect lattice of spacing dr = {} has no site within r_e = {}, so n0 = 0",
            ctx.dr, ctx.re
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_vanishes_at_the_support_edge_and_beyond() {
        let k = Kernel {
            re: 2.0,
            n0: 1.0,
            lambda: 1.0,
        };
        assert_eq!(k.weight(1.0), 1.0);
        assert_eq!(k.weight(2.0), 0.0);
        assert_eq!(k.weight(3.0), 0.0);
    }

    /// For `r_e = 2.1 dr` the lattice within `r_e` is the 12 sites at distances 1, √2 and 2
    /// (in units of dr), four of each (√5 ≈ 2.24 lies outside); the sums follow by hand.
    #[test]
    fn lattice_moments_match_the_hand_sums_for_re_2_1() {
        let dr = 0.3;
        let k = Kernel::lattice(&SchemeContext { dr, re: 2.1 * dr }).unwrap();
        let shells = [(1.0f64, 4.0), (2.0, 4.0), (4.0, 4.0)];
        let n0: f64 = shells
            .iter()
            .map(|&(r2, m)| m * (2.1 / r2.sqrt() - 1.0))
            .sum();
        let mom: f64 = shells
            .iter()
            .map(|&(r2, m)| m * (2.1 / r2.sqrt() - 1.0) * r2)
            .sum();
        assert!((k.n0 - n0).abs() <= 1e-13 * n0);
        assert!((k.lambda - mom / n0 * dr * dr).abs() <= 1e-13 * k.lambda);
    }

    #[test]
    fn lambda_scales_with_dr_squared_and_n0_is_scale_free() {
        let a = Kernel::lattice(&SchemeContext { dr: 1.0, re: 3.1 }).unwrap();
        let b = Kernel::lattice(&SchemeContext {
            dr: 0.01,
            re: 0.031,
        })
        .unwrap();
        assert!((a.n0 - b.n0).abs() <= 1e-12 * a.n0);
        assert!((a.lambda * 1e-4 - b.lambda).abs() <= 1e-12 * b.lambda);
    }

    #[test]
    fn no_kernel_without_lattice_neighbours_or_with_bad_sizes() {
        assert!(Kernel::lattice(&SchemeContext { dr: 1.0, re: 1.0 }).is_none());
        assert!(Kernel::lattice(&SchemeContext { dr: 1.0, re: 0.5 }).is_none());
        assert!(Kernel::lattice(&SchemeContext { dr: 0.0, re: 2.1 }).is_none());
        assert!(
            Kernel::lattice(&SchemeContext {
                dr: 1.0,
                re: f64::NAN
            })
            .is_none()
        );
    }
}

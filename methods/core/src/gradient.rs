//! The pressure gradient next to the wall, measured the same way for every treatment.
//!
//! A projection step of a flow solver uses `∇p`, and the fluid particles next to the wall are
//! where a treatment's error shows first. [`wall_gradient_error`] fits one fixed operator to
//! the solved fluid pressures, whatever treatment produced them: at each fluid particle `i`
//! within `r_e` of the boundary, the unweighted least-squares fit of the second-order Taylor
//! polynomial
//!
//! ```text
//! p_j − p_i ≈ g · d + ½ dᵀ H d,    d = x_j − x_i,
//! ```
//!
//! over the fluid particles `j` with `|d| < 3.1 dr` ([`GRADIENT_SUPPORT`]); `g` is the
//! gradient. The fit reproduces a quadratic exactly, so its own error is `O(dr²)` and what is
//! measured is the error of the solved field. Only fluid particles enter (no wall nodes nor
//! ghosts), so the operator does not depend on the treatment; its radius does not depend on
//! `r_e` either.

use nalgebra::{Matrix5, Vector5};

use crate::{CellList, Domain, ExactSolution, Vec2, relative_errors};

/// Radius of the gradient fit, in units of `dr`: one-sided next to a wall it still holds
/// about ten neighbours for the five unknowns.
pub const GRADIENT_SUPPORT: f64 = 3.1;

/// Below this ratio of the smallest to the largest eigenvalue of the fit's normal matrix a
/// particle's neighbourhood does not determine the quadratic, and it is left out.
const MIN_EIGEN_RATIO: f64 = 1e-10;

/// The gradients of `values` (one per point of `positions`) at the points `at`, by the
/// second-order least-squares fit over the points within `GRADIENT_SUPPORT · dr`; `None` for a
/// point whose neighbours do not determine the fit.
pub fn ls_gradients(
    positions: &[Vec2],
    values: &[f64],
    at: &[usize],
    dr: f64,
) -> Vec<Option<Vec2>> {
    let radius = GRADIENT_SUPPORT * dr;
    let cells = CellList::new(positions, radius);
    let mut near = Vec::new();
    at.iter()
        .map(|&i| {
            cells.within(positions[i], radius, &mut near);
            let mut normal = Matrix5::<f64>::zeros();
            let mut rhs = Vector5::<f64>::zeros();
            for &j in near.iter().filter(|&&j| j != i) {
                // Scaled by dr, so the normal matrix is O(1) at every resolution.
                let d = (positions[j] - positions[i]) / dr;
                let basis = Vector5::new(d.x, d.y, 0.5 * d.x * d.x, d.x * d.y, 0.5 * d.y * d.y);
                normal += basis * basis.transpose();
                rhs += basis * (values[j] - values[i]);
            }
            let eig = normal.symmetric_eigenvalues();
            let (lo, hi) = (eig.min(), eig.max());
            if !(hi > 0.0 && lo > MIN_EIGEN_RATIO * hi) {
                return None;
            }
            let coef = normal.cholesky()?.solve(&rhs);
            Some(Vec2::new(coef[0], coef[1]) / dr)
        })
        .collect()
}

/// Relative L2 error `(Σ|∇p_num − ∇p|² / Σ|∇p|²)^½` of the least-squares gradient
/// ([`ls_gradients`]) of the fluid pressures `values` at the fluid particles within `re` of
/// the boundary of `domain`, against the exact `∇p`. `None` when no such particle has a
/// determined fit, or the exact gradient vanishes there.
pub fn wall_gradient_error(
    domain: &Domain,
    solution: &dyn ExactSolution,
    positions: &[Vec2],
    values: &[f64],
    dr: f64,
    re: f64,
) -> Option<f64> {
    let at: Vec<usize> = (0..positions.len())
        .filter(|&i| domain.signed_distance(positions[i]) < re)
        .collect();
    let (mut num, mut exact) = (Vec::new(), Vec::new());
    for (&i, g) in at.iter().zip(ls_gradients(positions, values, &at, dr)) {
        if let Some(g) = g {
            let e = solution.gradient(positions[i]);
            num.extend([g.x, g.y]);
            exact.extend([e.x, e.y]);
        }
    }
    let l2 = relative_errors(&num, &exact, 0.0).l2;
    l2.is_finite().then_some(l2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Quadratic, paper_box, paper_triangle};
    use crate::{LatticeSpec, Particles, SplitMix64, TaylorGreen};

    /// A quadratic field is reproduced by the fit: the gradient error is round-off, on regular
    /// and perturbed particles, in the box and in the triangle (acute corners).
    #[test]
    fn a_quadratic_has_an_exact_gradient() {
        let mut rng = SplitMix64::new(11);
        for domain in [paper_box(), paper_triangle()] {
            for noise in [0.0, 0.3] {
                let q = Quadratic::random(&mut rng);
                let dr = std::f64::consts::TAU / 40.0;
                let spec = LatticeSpec {
                    noise,
                    seed: 3,
                    ..LatticeSpec::regular(dr)
                };
                let parts = Particles::lattice(&domain, spec).unwrap();
                let values: Vec<f64> = parts.positions.iter().map(|p| q.value(*p)).collect();
                let e = wall_gradient_error(&domain, &q, &parts.positions, &values, dr, 2.1 * dr);
                let e = e.unwrap();
                assert!(e < 1e-11, "noise {noise}: {e}");
            }
        }
    }

    /// On a smooth non-polynomial field the fit's own error falls as dr².
    #[test]
    fn the_fit_is_second_order_on_a_smooth_field() {
        let tg = TaylorGreen::default();
        let domain = paper_box();
        let err = |n: usize| {
            let dr = std::f64::consts::TAU / (n - 1) as f64;
            let parts = Particles::lattice(&domain, LatticeSpec::regular(dr)).unwrap();
            let values: Vec<f64> = parts.positions.iter().map(|p| tg.value(*p)).collect();
            wall_gradient_error(&domain, &tg, &parts.positions, &values, dr, 2.1 * dr).unwrap()
        };
        let order = (err(41) / err(81)).log2();
        assert!((1.7..2.5).contains(&order), "order {order}");
    }
}

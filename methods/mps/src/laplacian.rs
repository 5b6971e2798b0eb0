//! The MPS Laplacian.
//!
//! ```text
//! ⟨∇²φ⟩_i = 2d/(n0 λ) Σ_{j≠i} (φ_j − φ_i) w(|r_j − r_i|),   d = 2            (Eq. 20)
//! ```
//!
//! Entry point: [`laplacian`], which writes the weights `2d w_j/(n0 λ)` of the difference
//! form. `n0` is always the perfect-lattice density; `λ` (Eq. 21) is chosen by [`Lambda`].
//!
//! # note
//! The weights are positive and depend on distances only, so the stencil is exact for
//! quadratics only where the neighbourhood has the lattice's second moments (the full perfect
//! lattice, for instance). On irregular particles it is inconsistent: the error does not shrink
//! under refinement.

use bcbench_core::neighbourhood::{count_within, neighbour_weights, no_neighbours};
use bcbench_core::{StencilError, Vec2};
use serde::{Deserialize, Serialize};

use crate::Kernel;
use crate::kernel::SCHEME;

/// Spatial dimension `d` of Eq. 18 and 20.
pub(crate) const DIM: f64 = 2.0;

/// Where `λ` of Eq. 20 comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lambda {
    /// Eq. 21 summed over the perfect lattice, one constant for the whole run: the standard
    /// MPS choice and the one of Sun et al. 2023.
    #[default]
    Lattice,
    /// Eq. 21 summed over the actual neighbours of each point, `n0` staying the lattice
    /// constant. Identical to [`Lambda::Lattice`] on the full perfect lattice; it differs where
    /// the neighbourhood is perturbed or truncated.
    Local,
}

/// Weights `w_j` with `∇²φ(centre) ≈ Σ_j w_j (φ_j − φ_centre)` by the MPS Laplacian (Eq. 20,
/// `d = 2`), written into `weights` (cleared first), one per neighbour in order.
///
/// Neighbours at or beyond `r_e` get weight zero. Fails with
/// [`StencilError::TooFewNeighbours`] when no neighbour lies strictly within `r_e`, and with
/// [`StencilError::Degenerate`] when a neighbour coincides with the centre.
pub fn laplacian(
    kernel: &Kernel,
    lambda: Lambda,
    centre: Vec2,
    neighbours: &[Vec2],
    weights: &mut Vec<f64>,
) -> Result<(), StencilError> {
    let (mut density, mut moment) = (0.0, 0.0);
    neighbour_weights(SCHEME, centre, neighbours, weights, |_, r2| {
        let w = kernel.weight(r2.sqrt());
        density += w;
        moment += w * r2;
        w
    })?;
    if density <= 0.0 {
        return Err(no_neighbours(
            SCHEME,
            centre,
            count_within(centre, neighbours, kernel.re),
        ));
    }
    let lambda = match lambda {
        Lambda::Lattice => kernel.lambda,
        Lambda::Local => moment / density,
    };
    let scale = 2.0 * DIM / (kernel.n0 * lambda);
    for w in weights.iter_mut() {
        *w *= scale;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::SchemeContext;
    use bcbench_core::testing::lattice_where;

    fn ctx() -> SchemeContext {
        SchemeContext { dr: 0.1, re: 0.21 }
    }

    /// On the full lattice, both choices of λ give the same weights, and they sum so that
    /// `∇²|x − x_c|² = 2d` holds exactly.
    #[test]
    fn local_and_lattice_lambda_agree_on_the_full_lattice() {
        let ctx = ctx();
        let k = Kernel::lattice(&ctx).unwrap();
        let c = Vec2::new(0.7, -0.2);
        let nb: Vec<Vec2> = ctx.lattice_offsets().iter().map(|o| c + o).collect();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        laplacian(&k, Lambda::Lattice, c, &nb, &mut a).unwrap();
        laplacian(&k, Lambda::Local, c, &nb, &mut b).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-13 * x.abs());
        }
        let radial: f64 = a
            .iter()
            .zip(&nb)
            .map(|(w, x)| w * (x - c).norm_squared())
            .sum();
        assert!((radial - 4.0).abs() <= 1e-13);
    }

    /// With the local λ the radial quadratic `|x − x_c|²` is reproduced up to the density ratio
    /// `n_i/n0`, on any neighbourhood, here a half-lattice.
    #[test]
    fn local_lambda_scales_the_radial_quadratic_by_the_density_ratio() {
        let ctx = ctx();
        let k = Kernel::lattice(&ctx).unwrap();
        let c = Vec2::new(0.0, 0.0);
        let nb = lattice_where(&ctx, |o| o.y >= 0.0);
        let mut w = Vec::new();
        laplacian(&k, Lambda::Local, c, &nb, &mut w).unwrap();
        let density: f64 = nb.iter().map(|x| k.weight(x.norm())).sum();
        let radial: f64 = w.iter().zip(&nb).map(|(w, x)| w * x.norm_squared()).sum();
        let expected = 4.0 * density / k.n0;
        assert!((radial - expected).abs() <= 1e-13 * expected);
        assert!(expected < 4.0);
    }

    #[test]
    fn neighbours_outside_the_support_get_zero_weight() {
        let ctx = ctx();
        let k = Kernel::lattice(&ctx).unwrap();
        // At the origin the distances are exact, so the edge r = r_e is met exactly.
        let c = Vec2::zeros();
        let nb = [
            c + Vec2::new(0.1, 0.0),
            c + Vec2::new(0.21, 0.0),
            c + Vec2::new(0.0, 0.3),
        ];
        let mut w = Vec::new();
        laplacian(&k, Lambda::Lattice, c, &nb, &mut w).unwrap();
        assert!(w[0] > 0.0);
        assert_eq!(&w[1..], &[0.0, 0.0]);
    }

    #[test]
    fn no_neighbour_within_the_support_is_an_error_naming_the_point() {
        let k = Kernel::lattice(&ctx()).unwrap();
        let c = Vec2::new(0.25, -1.5);
        let mut w = vec![1.0];
        for nb in [vec![], vec![c + Vec2::new(0.3, 0.0)]] {
            let err = laplacian(&k, Lambda::Lattice, c, &nb, &mut w).unwrap_err();
            assert!(matches!(
                err,
                StencilError::TooFewNeighbours {
                    got: 0,
                    needed: 1,
                    ..
                }
            ));
            assert!(err.to_string().contains("(0.250000, -1.500000)"), "{err}");
        }
    }

    #[test]
    fn a_coincident_neighbour_is_an_error() {
        let k = Kernel::lattice(&ctx()).unwrap();
        let c = Vec2::new(0.5, 0.5);
        let mut w = Vec::new();
        let err = laplacian(
            &k,
            Lambda::Lattice,
            c,
            &[c + Vec2::new(0.1, 0.0), c],
            &mut w,
        )
        .unwrap_err();
        assert!(matches!(err, StencilError::Degenerate { .. }));
        assert!(err.to_string().contains("neighbour 1"), "{err}");
    }
}

//! The MPS gradient.
//!
//! ```text
//! ⟨∇φ⟩_i = d/n0 Σ_{j≠i} (φ_j − φ_i) (r_j − r_i) w(|r_j − r_i|) / |r_j − r_i|²,   d = 2   (Eq. 18)
//! ```
//!
//! Entry point: [`gradient`], which writes the vector weights of the difference form.
//!
//! # note
//! On the full perfect lattice `Σ_o w(|o|) o oᵀ/|o|² = (n0/2) I` by the lattice's quarter-turn
//! symmetry, so the operator is exact for linear functions there (and, the lattice being
//! point-symmetric, for quadratics too). Elsewhere it is not consistent, like the Laplacian.
//! Eq. 18 is written here in difference form `φ_j − φ_i`, as printed; the pressure-gradient
//! variant with `φ_j − min φ` used in MPS flow solvers is a different operator.

use bcbench_core::neighbourhood::{count_within, neighbour_weights, no_neighbours};
use bcbench_core::{StencilError, Vec2};

use crate::Kernel;
use crate::kernel::SCHEME;
use crate::laplacian::DIM;

/// Vector weights `g_j` with `∇φ(centre) ≈ Σ_j g_j (φ_j − φ_centre)` by the MPS gradient
/// (Eq. 18, `d = 2`, `n0` of the perfect lattice), written into `weights` (cleared first), one
/// per neighbour in order.
///
/// Neighbours at or beyond `r_e` get weight zero. Fails with
/// [`StencilError::TooFewNeighbours`] when no neighbour lies strictly within `r_e`, and with
/// [`StencilError::Degenerate`] when a neighbour coincides with the centre.
pub fn gradient(
    kernel: &Kernel,
    centre: Vec2,
    neighbours: &[Vec2],
    weights: &mut Vec<Vec2>,
) -> Result<(), StencilError> {
    let scale = DIM / kernel.n0;
    let mut any = false;
    neighbour_weights(SCHEME, centre, neighbours, weights, |d, r2| {
        let w = kernel.weight(r2.sqrt());
        any |= w > 0.0;
        d * (scale * w / r2)
    })?;
    if !any {
        return Err(no_neighbours(
            SCHEME,
            centre,
            count_within(centre, neighbours, kernel.re),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::testing::{Quadratic, lattice_where};
    use bcbench_core::{ExactSolution, SchemeContext, SplitMix64};

    fn apply(g: &[Vec2], nb: &[Vec2], c: Vec2, f: impl Fn(Vec2) -> f64) -> Vec2 {
        g.iter()
            .zip(nb)
            .fold(Vec2::zeros(), |acc, (g, x)| acc + g * (f(*x) - f(c)))
    }

    /// Exact (to round-off) for linear and quadratic functions on the full perfect lattice,
    /// for several support ratios.
    #[test]
    fn exact_for_linear_and_quadratic_functions_on_the_perfect_lattice() {
        let mut rng = SplitMix64::new(18);
        for ratio in [1.5, 2.1, 3.1, 4.0] {
            let dr = 0.05 + rng.next_f64();
            let ctx = SchemeContext { dr, re: ratio * dr };
            let k = Kernel::lattice(&ctx).unwrap();
            let c = Vec2::new(rng.next_f64() * 6.0, rng.next_f64() * 6.0);
            let nb: Vec<Vec2> = ctx.lattice_offsets().iter().map(|o| c + o).collect();
            let mut g = Vec::new();
            gradient(&k, c, &nb, &mut g).unwrap();
            let q = Quadratic::random(&mut rng);
            let f = |x: Vec2| q.value(x);
            let exact = q.gradient(c);
            let got = apply(&g, &nb, c, f);
            // Round-off: the terms summed are of size |∇f|·(Σ|g_j||o_j|) plus the cancellation
            // error of f_j − f_c, itself of order ε·max|f|/dr per term.
            let scale = exact.norm() + q.0.iter().map(|v| v.abs()).sum::<f64>() * 12.0 / dr;
            assert!(
                (got - exact).norm() <= 1e-13 * scale,
                "ratio {ratio}: {got} vs {exact}"
            );
        }
    }

    /// On a one-sided neighbourhood the linear part is off: the operator is not consistent.
    #[test]
    fn not_exact_for_a_linear_function_on_a_half_lattice() {
        let ctx = SchemeContext { dr: 1.0, re: 2.1 };
        let k = Kernel::lattice(&ctx).unwrap();
        let c = Vec2::zeros();
        let nb = lattice_where(&ctx, |o| o.y >= 0.0);
        let mut g = Vec::new();
        gradient(&k, c, &nb, &mut g).unwrap();
        let got = apply(&g, &nb, c, |x| x.y);
        assert!((got.y - 1.0).abs() > 0.1, "{got}");
    }

    #[test]
    fn errors_for_no_neighbour_and_for_a_coincident_one() {
        let k = Kernel::lattice(&SchemeContext { dr: 1.0, re: 2.1 }).unwrap();
        let c = Vec2::new(3.0, 4.0);
        let mut g = Vec::new();
        let err = gradient(&k, c, &[c + Vec2::new(2.5, 0.0)], &mut g).unwrap_err();
        assert!(matches!(err, StencilError::TooFewNeighbours { .. }));
        assert!(err.to_string().contains("(3.000000, 4.000000)"), "{err}");
        let err = gradient(&k, c, &[c], &mut g).unwrap_err();
        assert!(matches!(err, StencilError::Degenerate { .. }));
    }
}

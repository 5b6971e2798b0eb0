//! First-order consistent (kernel and kernel-gradient corrected) SPH interpolation.
//!
//! At a point `x` with fluid neighbours `x_f` inside the kernel radius `R`, the linear Taylor
//! expansion `p_f ≈ p(x) + ∇p(x) · (x_f − x)` is tested against the kernel and its gradient,
//! which gives the 3 × 3 system of the corrected SPH interpolation used by mDBC:
//!
//! ```text
//! Σ_f V_f ψ_f ⊗ (1, x_f − x) · (p(x), ∇p(x)) = Σ_f V_f ψ_f p_f,    ψ_f = (W_f, ∇W_f)
//! ```
//!
//! All fluid particles have the same volume `V_f = dr²`, which cancels. Offsets are divided by
//! `R` and the gradient rows multiplied by `R`, so every entry is of order one and the
//! reciprocal condition number measures the geometry of the neighbourhood, not its size. The
//! value is `p(x) = Σ_f c_f p_f` with `c_f = e₀ᵀ A⁻¹ ψ_f`; it is exact for linear fields on
//! any neighbourhood that makes `A` regular.

use bcbench_core::Vec2;
use bcbench_wall_sites::fit::{Basis, wendland};
use nalgebra::{Matrix3, Vector3};

/// The kernel and kernel-gradient test row `ψ_f = (W_f, R ∇W_f)` against the linear Taylor
/// column `(1, d)`, of the Wendland C2 kernel of radius `R`, unnormalised (the normalisation
/// cancels), with `d = (x_f − x)/R`, `u = |d|` and `R ∂W/∂x_f = −20 (1 − u)³ d`.
pub(crate) struct CorrectedSph;

impl Basis for CorrectedSph {
    type Row = (Vector3<f64>, Vector3<f64>);
    fn row(&self, d: Vec2) -> (f64, Self::Row) {
        let u = d.norm();
        let w = wendland(u);
        let a = 1.0 - u;
        let g = if u >= 1.0 {
            Vec2::zeros()
        } else {
            -20.0 * a * a * a * d
        };
        (w, (Vector3::new(w, g.x, g.y), Vector3::new(1.0, d.x, d.y)))
    }
    /// `ψ_f (1, d)ᵀ`.
    fn moment(&self, _: f64, (row, col): &Self::Row) -> Matrix3<f64> {
        row * col.transpose()
    }
    /// `e₀ᵀ A⁻¹ ψ_f`.
    fn weight(&self, e0: &Vector3<f64>, _: f64, (row, _): &Self::Row) -> f64 {
        e0.dot(row)
    }
}

#[cfg(test)]
mod tests {
    bcbench_wall_sites::basis_tests!(super::CorrectedSph, 7, 1e-6);
}

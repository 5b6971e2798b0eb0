//! Moving-least-squares interpolation with a linear basis.
//!
//! At an interpolation point `x` with fluid neighbours `x_f` inside the kernel radius `R`, the
//! linear MLS fit minimises `Σ_f W_f (p_f − a₀ − a · (x_f − x))²`, whose normal equations are
//!
//! ```text
//! M a = Σ_f W_f P_f p_f,    M = Σ_f W_f P_f P_fᵀ,    P_f = (1, (x_f − x)/R)
//! ```
//!
//! so the value is `p(x) = a₀ = Σ_f c_f p_f` with `c_f = W_f e₀ᵀ M⁻¹ P_f`, the MLS-corrected
//! kernel of Marrone et al. It is exact for linear fields on any neighbourhood that makes `M`
//! regular. Offsets are divided by `R`, so the reciprocal condition number of `M` measures the
//! geometry of the neighbourhood, not its size.

use bcbench_core::Vec2;
use bcbench_wall_sites::fit::{Basis, wendland};
use nalgebra::{Matrix3, Vector3};

/// The linear MLS basis `P_f = (1, d)` with the Wendland weight `W_f`.
pub(crate) struct Mls;

impl Basis for Mls {
    type Row = Vector3<f64>;
    fn row(&self, d: Vec2) -> (f64, Vector3<f64>) {
        (wendland(d.norm()), Vector3::new(1.0, d.x, d.y))
    }
    /// `W_f P_f P_fᵀ`.
    fn moment(&self, w: f64, p: &Vector3<f64>) -> Matrix3<f64> {
        w * p * p.transpose()
    }
    /// `W_f e₀ᵀ M⁻¹ P_f`.
    fn weight(&self, e0: &Vector3<f64>, w: f64, p: &Vector3<f64>) -> f64 {
        w * e0.dot(p)
    }
}

#[cfg(test)]
mod tests {
    bcbench_wall_sites::basis_tests!(super::Mls, 11, 1e-10);
}

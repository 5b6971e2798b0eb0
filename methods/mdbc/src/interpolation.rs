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

use bcbench_core::{CellList, Vec2};
use bcbench_wall_sites::fit::{Weights, first_inverse_row, wendland};
use nalgebra::{Matrix3, Vector3};

/// `(1 − u)⁴ (1 + 4u)` and `R ∂W/∂x_f = −20 (1 − u)³ (x_f − x)/R` of the Wendland C2 kernel of
/// radius `R`, unnormalised (the normalisation cancels), with `d = (x_f − x)/R`, `u = |d|`.
fn kernel(d: Vec2) -> (f64, Vec2) {
    let u = d.norm();
    if u >= 1.0 {
        return (0.0, Vec2::zeros());
    }
    let a = 1.0 - u;
    (wendland(u), -20.0 * a * a * a * d)
}

/// The interpolation weights at `x` from the fluid particles of `cells` within `radius`.
/// Falls back to the Shepard weights `W_f / Σ W` when the corrected system's reciprocal
/// condition number is below `min_rcond`. `None` when no fluid particle lies inside the
/// kernel.
pub(crate) fn weights(
    cells: &CellList,
    x: Vec2,
    radius: f64,
    min_rcond: f64,
    near: &mut Vec<usize>,
) -> Option<Weights> {
    cells.within(x, radius, near);
    let pts = cells.points();
    let mut a = Matrix3::zeros();
    let mut psi = Vec::with_capacity(near.len());
    let mut sum = 0.0;
    for &f in near.iter() {
        let d = (pts[f] - x) / radius;
        let (w, g) = kernel(d);
        if w <= 0.0 {
            continue;
        }
        let row = Vector3::new(w, g.x, g.y);
        let col = Vector3::new(1.0, d.x, d.y);
        a += row * col.transpose();
        sum += w;
        psi.push((f, row));
    }
    if sum <= 0.0 {
        return None;
    }
    let Some(e0) = first_inverse_row(&a, min_rcond) else {
        return Some(Weights::shepard(
            psi.iter().map(|(f, row)| (*f, row.x)),
            sum,
        ));
    };
    let terms = psi.iter().map(|(f, row)| (*f, e0.dot(row))).collect();
    Some(Weights {
        terms,
        shepard: false,
    })
}

#[cfg(test)]
mod tests {
    use bcbench_wall_sites::testing::{
        assert_collinear_falls_back, assert_exact_for_linear_fields,
    };

    #[test]
    fn exact_for_linear_fields_on_one_sided_supports() {
        assert_exact_for_linear_fields(super::weights, 7, 1e-6);
    }

    #[test]
    fn collinear_neighbours_fall_back_to_shepard() {
        assert_collinear_falls_back(super::weights, 1e-6);
    }
}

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

use bcbench_core::{CellList, Vec2};
use bcbench_wall_sites::fit::{Weights, first_inverse_row, wendland};
use nalgebra::{Matrix3, Vector3};

/// The MLS weights of the value at `x`, from the fluid particles of `cells` within
/// `radius`. Falls back to the Shepard weights `W_f / Σ W` when the reciprocal condition
/// number of `M` is below `min_rcond`. `None` when no fluid particle lies inside the kernel.
pub(crate) fn weights(
    cells: &CellList,
    x: Vec2,
    radius: f64,
    min_rcond: f64,
    near: &mut Vec<usize>,
) -> Option<Weights> {
    cells.within(x, radius, near);
    let pts = cells.points();
    let mut m = Matrix3::zeros();
    let mut basis = Vec::with_capacity(near.len());
    let mut sum = 0.0;
    for &f in near.iter() {
        let d = (pts[f] - x) / radius;
        let w = wendland(d.norm());
        if w <= 0.0 {
            continue;
        }
        let p = Vector3::new(1.0, d.x, d.y);
        m += w * p * p.transpose();
        sum += w;
        basis.push((f, w, p));
    }
    if sum <= 0.0 {
        return None;
    }
    let Some(e0) = first_inverse_row(&m, min_rcond) else {
        return Some(Weights::shepard(basis.iter().map(|b| (b.0, b.1)), sum));
    };
    let terms = basis.iter().map(|(f, w, p)| (*f, w * e0.dot(p))).collect();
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
        assert_exact_for_linear_fields(super::weights, 11, 1e-10);
    }

    #[test]
    fn collinear_neighbours_fall_back_to_shepard() {
        assert_collinear_falls_back(super::weights, 1e-10);
    }
}

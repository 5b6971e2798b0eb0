//! What the linear interpolations of `ghost` (moving least squares) and `mdbc` (corrected
//! SPH) have in common: the Wendland C2 kernel, the guarded inverse of the 3 × 3 system, the
//! Shepard fallback, and the wall value as an affine expression of fluid unknowns. Each
//! treatment keeps its own system.

use std::ops::Bound::{Excluded, Included};

use bcbench_core::{
    Affine, CellList, Error, FixedParam, NodeRef, SearchRange, TunedParam, Vec2, check_param,
};

use crate::Plane;
use nalgebra::{Matrix3, Vector3};

/// The weights of the interpolated value at a point, over fluid particle indices.
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    /// `(fluid index, c_f)`, in ascending index order.
    pub terms: Vec<(usize, f64)>,
    /// Whether the system was too ill-conditioned and the Shepard (zeroth-order) value was
    /// used instead.
    pub shepard: bool,
}

impl Weights {
    /// The Shepard weights `W_f / Σ W` of `(fluid index, W_f)` pairs whose sum is `sum`.
    pub fn shepard(kernel: impl Iterator<Item = (usize, f64)>, sum: f64) -> Self {
        Self {
            terms: kernel.map(|(f, w)| (f, w / sum)).collect(),
            shepard: true,
        }
    }

    /// `scale · Σ c_f p_f + constant` as an affine expression of the fluid unknowns.
    pub fn affine(&self, scale: f64, constant: f64) -> Affine {
        Affine {
            terms: self
                .terms
                .iter()
                .map(|&(f, c)| (NodeRef::Fluid(f), scale * c))
                .collect(),
            constant,
        }
    }
}

/// What a linear interpolation makes of one neighbour: the method-specific part of
/// [`interpolate`].
pub trait Basis {
    /// What is kept per neighbour.
    type Row;
    /// The kernel weight `W_f` (zero outside the kernel) and the row of the neighbour at
    /// offset `d = (x_f − x)/R`.
    fn row(&self, d: Vec2) -> (f64, Self::Row);
    /// The neighbour's contribution to the 3 × 3 system.
    fn moment(&self, w: f64, row: &Self::Row) -> Matrix3<f64>;
    /// The neighbour's weight `c_f` given the first row `e₀ᵀ A⁻¹` of the inverse.
    fn weight(&self, e0: &Vector3<f64>, w: f64, row: &Self::Row) -> f64;
}

/// How far the weights of a linear fit may sum from 1 before the fit counts as degenerate:
/// the assembly's test that a row annihilates constants (`1e-10` of its magnitude), which a
/// ghost's weights pass on to every row that reads the ghost.
pub const REPRODUCTION_TOL: f64 = 1e-10;

/// The weights of the value at `x` from the points of `cells` within `radius` by `basis`:
/// `c_f` from the system `A = Σ_f moment_f`, or the Shepard weights `W_f / Σ W` when the fit
/// is degenerate: fewer than three points in the kernel (a linear fit in the plane needs
/// three), `A`'s reciprocal condition number below `min_rcond` ([`first_inverse_row`]), or
/// weights that do not reproduce constants, `|Σ c_f − 1| > REPRODUCTION_TOL` (the closed-form
/// inverse of a nearly singular 3 × 3 matrix can look well conditioned: its cofactors and
/// its determinant are both round-off). `None` when no point lies inside the kernel.
pub fn interpolate<B: Basis>(
    basis: &B,
    cells: &CellList,
    x: Vec2,
    radius: f64,
    min_rcond: f64,
    near: &mut Vec<usize>,
) -> Option<Weights> {
    cells.within(x, radius, near);
    let pts = cells.points();
    let mut a = Matrix3::zeros();
    let mut rows = Vec::with_capacity(near.len());
    let mut sum = 0.0;
    for &f in near.iter() {
        let (w, row) = basis.row((pts[f] - x) / radius);
        if w <= 0.0 {
            continue;
        }
        a += basis.moment(w, &row);
        sum += w;
        rows.push((f, w, row));
    }
    if sum <= 0.0 {
        return None;
    }
    let shepard = || Some(Weights::shepard(rows.iter().map(|r| (r.0, r.1)), sum));
    if rows.len() < 3 {
        return shepard();
    }
    let Some(e0) = first_inverse_row(&a, min_rcond) else {
        return shepard();
    };
    let terms: Vec<(usize, f64)> = rows
        .iter()
        .map(|(f, w, row)| (*f, basis.weight(&e0, *w, row)))
        .collect();
    let miss = (terms.iter().map(|t| t.1).sum::<f64>() - 1.0).abs();
    if miss.is_nan() || miss > REPRODUCTION_TOL {
        return shepard();
    }
    Some(Weights {
        terms,
        shepard: false,
    })
}

/// The Shepard weights `W_f / Σ W` (Wendland kernel of radius `radius`) of the points of
/// `cells` around `x`; `None` when no point lies inside the kernel.
pub fn shepard(cells: &CellList, x: Vec2, radius: f64, near: &mut Vec<usize>) -> Option<Weights> {
    cells.within(x, radius, near);
    let pts = cells.points();
    let kernel: Vec<(usize, f64)> = near
        .iter()
        .map(|&f| (f, wendland((pts[f] - x).norm() / radius)))
        .filter(|&(_, w)| w > 0.0)
        .collect();
    let sum: f64 = kernel.iter().map(|k| k.1).sum();
    (sum > 0.0).then(|| Weights::shepard(kernel.into_iter(), sum))
}

/// The tuning declaration of `support`, shared by the treatments that fit across the wall
/// (`ghost`, `mdbc`), whose sources interpolate over a kernel of the user's radius: from just
/// under `r_e` to about twice it, in steps of 0.05 `r_e`; `why` cites the treatment's source.
pub const fn support_tuned(why: &'static str) -> TunedParam {
    TunedParam {
        name: "support",
        range: SearchRange::Real {
            lo: 0.9,
            hi: 2.0,
            step: 0.05,
        },
        why,
    }
}

/// The tuning declaration of `min_image`, shared by the treatments that mirror across the
/// wall (`ghost`, `mdbc`): the sources mirror across the wall and say nothing of sites on or
/// next to it. The range starts at one spacing: below it a site and its interpolation point
/// share most of the MLS support, and the first search (range from half a spacing) chose
/// 0.65, at which ghost's end-to-end Neumann convergence test loses its first order.
pub const MIN_IMAGE_TUNED: TunedParam = TunedParam {
    name: "min_image",
    range: SearchRange::Real {
        lo: 1.0,
        hi: 1.5,
        step: 0.05,
    },
    why: "the source mirrors across the wall and says nothing of sites on or next to it; one \
          to one and a half spacings (below one, first-order Neumann convergence is lost: a \
          first search from 0.5 chose 0.65, which fails the end-to-end convergence test)",
};

/// The fit parameters those treatments fix: `min_rcond` (a degeneracy guard) and `plane`
/// (the wall where it lies).
pub const FIT_FIXED: [FixedParam; 2] = [
    FixedParam {
        name: "min_rcond",
        source: "a degeneracy guard far below every measured fit (README, Parameters), not an \
                 accuracy parameter",
    },
    FixedParam {
        name: "plane",
        source: "the wall itself, where it lies relative to the lattice (the source's mirror \
                 across the wall; README, Placement)",
    },
];

/// Checks the parameters shared by the mirror-site treatments: the kernel radius `support`
/// (units of `r_e`) in (0.5, 3], `min_rcond` in [0, 1), the Neumann plane ([`Plane`]: `"auto"`
/// or a shift in [0, 1] units of `dr`) and the smallest image distance `min_image` (units of
/// `dr`) in (0, 2].
pub fn check_fit_params(
    support: f64,
    min_rcond: f64,
    plane: &Plane,
    min_image: f64,
) -> Result<(), Error> {
    let support_range = (Excluded(0.5), Included(3.0));
    check_param("support", support, support_range, " (units of r_e)")?;
    check_param("min_rcond", min_rcond, 0.0..1.0, "")?;
    plane.validate()?;
    check_param(
        "min_image",
        min_image,
        (Excluded(0.0), Included(2.0)),
        " (units of dr)",
    )
}

/// The Wendland C2 kernel `(1 − u)⁴ (1 + 4u)` at `u = r / R`, unnormalised (the
/// normalisation cancels in every ratio it enters); zero for `u ≥ 1`.
pub fn wendland(u: f64) -> f64 {
    if u >= 1.0 {
        return 0.0;
    }
    let a = 1.0 - u;
    a * a * a * a * (1.0 + 4.0 * u)
}

/// The reciprocal 1-norm condition number of `a` given its inverse.
fn rcond(a: &Matrix3<f64>, inv: &Matrix3<f64>) -> f64 {
    let norm1 = |m: &Matrix3<f64>| {
        (0..3)
            .map(|j| (0..3).map(|i| m[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    1.0 / (norm1(a) * norm1(inv))
}

/// The first row `e₀ᵀ a⁻¹` of the inverse of `a`, if `a` is invertible with a finite inverse
/// and a reciprocal condition number of at least `min_rcond`; `None` calls for the Shepard
/// fallback.
pub fn first_inverse_row(a: &Matrix3<f64>, min_rcond: f64) -> Option<Vector3<f64>> {
    let inv = a.try_inverse()?;
    (rcond(a, &inv) >= min_rcond && inv.iter().all(|v| v.is_finite()))
        .then(|| inv.row(0).transpose())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wendland_is_positive_inside_and_zero_outside() {
        assert_eq!(wendland(0.0), 1.0);
        assert!(wendland(0.9995) > 0.0);
        assert_eq!(wendland(1.0), 0.0);
        assert_eq!(wendland(1.5), 0.0);
    }

    #[test]
    fn singular_and_ill_conditioned_systems_have_no_row() {
        let id = Matrix3::identity();
        assert_eq!(
            first_inverse_row(&id, 0.5),
            Some(Vector3::new(1.0, 0.0, 0.0))
        );
        assert_eq!(first_inverse_row(&Matrix3::zeros(), 0.0), None);
        let flat = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1e-9));
        assert_eq!(first_inverse_row(&flat, 1e-6), None);
        assert!(first_inverse_row(&flat, 1e-12).is_some());
    }
}

//! The weighted least-squares second-order Taylor fit shared by least-squares Laplacians.
//!
//! For neighbours `x_j` of a centre `x_0` with weights `w_j` and scaled offsets
//! `s_j = (x_j − x_0)/ℓ`, a scheme supplies one row `a(s_j)` of five monomials of `s_j`
//! (whose entries 3 and 5 carry `s_x²` and `s_y²` up to a constant factor). The moment
//! matrix `M = Σ_j w_j a_j a_jᵀ` is factored by Cholesky and inverted (5×5, on the stack),
//! and the weights of the Laplacian are `c_j = w_j · zᵀ a_j · scale` with
//! `z = M⁻¹ (e_3 + e_5)`, `scale` absorbing the factors of the monomials and of `ℓ`.
//!
//! Entry point: [`TaylorFit::laplacian`].
//!
//! # note
//! The neighbourhood is rejected when `M` is not positive definite or when its reciprocal
//! condition number in the 1-norm, `1/(‖M‖₁ ‖M⁻¹‖₁)`, falls below `min_rcond`: the fit is
//! singular when the neighbours are collinear or lie on a conic through the centre.

use nalgebra::{Cholesky, Matrix5, Vector5};

use crate::neighbourhood::{count_within, few_positive};
use crate::{StencilError, Vec2};

/// Unknowns of the fit: the five derivatives of the Taylor expansion.
pub const UNKNOWNS: usize = 5;

/// What a scheme's fit is called in error messages, and how ill-conditioned it may be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorFit<'a> {
    /// Registered name of the scheme.
    pub scheme: &'a str,
    /// The matrix as named in messages, e.g. `"the moment matrix"`.
    pub matrix: &'a str,
    /// Smallest accepted reciprocal condition number (1-norm) of the matrix.
    pub min_rcond: f64,
    /// Inverse of the length `ℓ` by which offsets are scaled before forming a row.
    pub inv_length: f64,
    /// The factor applied to every `zᵀ a_j`.
    pub scale: f64,
    /// The support radius `r_e`: beyond it every weight is zero by construction, so a
    /// neighbour inside it with a zero weight is one whose weight underflowed.
    pub support: f64,
}

impl TaylorFit<'_> {
    /// Writes the weights `c_j` with `∇²f(centre) ≈ Σ_j c_j (f_j − f_centre)` into `weights`
    /// (cleared first), one per neighbour in order, and returns the reciprocal condition number
    /// (1-norm) of the moment matrix. `weight(d)` is the fit weight of the unscaled offset `d`
    /// (zero outside the support), or `None` when the neighbour coincides with the centre;
    /// `row(s)` is the row of monomials of the scaled offset `s = d · inv_length`.
    ///
    /// Fails with [`StencilError::TooFewNeighbours`] below five neighbours within `support`,
    /// with [`StencilError::WeightsVanish`] when enough lie within it but fewer than five have
    /// a positive weight (the weight underflowed), with [`StencilError::Degenerate`] for a
    /// weight that is not finite,
    /// and with [`StencilError::Degenerate`] when a neighbour coincides with the centre or the
    /// matrix is singular or too ill-conditioned.
    pub fn laplacian(
        &self,
        centre: Vec2,
        neighbours: &[Vec2],
        weights: &mut Vec<f64>,
        weight: impl Fn(Vec2) -> Option<f64>,
        row: impl Fn(Vec2) -> Vector5<f64>,
    ) -> Result<f64, StencilError> {
        weights.clear();
        weights.reserve(neighbours.len());
        let mut m = Matrix5::<f64>::zeros();
        let mut count = 0;
        for (j, x) in neighbours.iter().enumerate() {
            let d = x - centre;
            let Some(w) = weight(d) else {
                return Err(
                    self.degenerate(centre, format!("neighbour {j} coincides with the centre"))
                );
            };
            if !w.is_finite() {
                return Err(self.degenerate(
                    centre,
                    format!(
                        "the weight of neighbour {j} is {w}: the weight function overflows \
                         (lower the scheme's weight exponent)"
                    ),
                ));
            }
            if w > 0.0 {
                count += 1;
                let a = row(d * self.inv_length);
                m.syger(w, &a, &a, 1.0);
            }
            weights.push(w);
        }
        if count < UNKNOWNS {
            let within = count_within(centre, neighbours, self.support);
            return Err(few_positive(self.scheme, centre, within, count, UNKNOWNS));
        }
        let Some(cholesky) = Cholesky::new(m) else {
            return Err(self.degenerate(
                centre,
                format!(
                    "{} is not positive definite ({count} neighbours collinear or on a conic \
                     through the centre)",
                    self.matrix
                ),
            ));
        };
        let inverse = cholesky.inverse();
        m.fill_upper_triangle_with_lower_triangle();
        let rcond = 1.0 / (norm_1(&m) * norm_1(&inverse));
        if rcond.is_nan() || rcond < self.min_rcond {
            return Err(self.degenerate(
                centre,
                format!(
                    "reciprocal condition number (1-norm) of {} is {rcond:.3e}, below \
                     min_rcond = {:.3e} ({count} neighbours)",
                    self.matrix, self.min_rcond
                ),
            ));
        }
        // M⁻¹ is symmetric, so its rows 3 and 5 are its columns 3 and 5.
        let z = inverse.column(2) + inverse.column(4);
        for (c, x) in weights.iter_mut().zip(neighbours) {
            if *c != 0.0 {
                *c *= z.dot(&row((x - centre) * self.inv_length)) * self.scale;
            }
        }
        Ok(rcond)
    }

    fn degenerate(&self, at: Vec2, message: String) -> StencilError {
        StencilError::Degenerate {
            scheme: self.scheme.into(),
            at,
            message,
        }
    }
}

/// The 1-norm (largest absolute column sum) of a 5×5 matrix.
fn norm_1(m: &Matrix5<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

//! The 1-norm condition estimate of a solved system, `‖M‖₁ ‖M⁻¹‖₁`, from the LU of its solve.
//!
//! `‖M⁻¹‖₁` is estimated by Hager's iteration (Hager 1984) with Higham's refinements
//! (Higham 1988, as in LAPACK's `xLACN2`), which needs only products with `M⁻¹` and `M⁻ᵀ`,
//! that is triangular solves with the LU factors already at hand.
//!
//! # cost
//! Two starts run side by side, so each step solves for both of them at once: at most five
//! steps of one forward and one transposed two-column solve. A two-column triangular solve
//! reads the factors once, which is most of its cost.

use crate::linsolve::{LinearSystem, undeflate};
use crate::sparse_lu::SparseLu;

/// The LU a solve used: of `A` itself, or of `B = A + α e_r e_rᵀ` for the bordered system.
pub(crate) enum Factors {
    /// The LU of `A`.
    Plain(SparseLu),
    /// The LU of `B = A + α e_r e_rᵀ`, with `B⁻¹e_r` and `B⁻¹1` from the solve.
    Deflated {
        /// The factors of `B`.
        lu: SparseLu,
        /// The deflated row.
        r: usize,
        /// The shift at `(r, r)`.
        alpha: f64,
        /// `B⁻¹e_r` and `B⁻¹1`.
        forward: [Vec<f64>; 2],
    },
}

/// Solves with the whole matrix `M` (bordered included) or its transpose, from [`Factors`].
pub(crate) struct Inverse<'a> {
    factors: &'a Factors,
    /// Size of `M`.
    n: usize,
    /// For the deflated LU: `B⁻ᵀe_r` and `B⁻ᵀ1`.
    transposed: [Vec<f64>; 2],
}

impl<'a> Inverse<'a> {
    /// The inverse of `system`'s matrix through the factors of its solve.
    pub(crate) fn new(system: &LinearSystem, factors: &'a Factors) -> Self {
        let n = system.dim();
        let mut transposed: [Vec<f64>; 2] = Default::default();
        if let Factors::Deflated { lu, r, .. } = factors {
            let m = n - 1;
            let unit: Vec<f64> = (0..m).map(|i| f64::from(u8::from(i == *r))).collect();
            let ones = vec![1.0; m];
            let mut cols = lu.solve_columns(&[&unit, &ones], true);
            let z1 = cols.pop().unwrap_or_default();
            let zr = cols.pop().unwrap_or_default();
            transposed = [zr, z1];
        }
        Self {
            factors,
            n,
            transposed,
        }
    }

    /// `M⁻¹b`, or `M⁻ᵀb` if `transpose`.
    #[cfg(test)]
    pub(crate) fn apply(&self, b: &[f64], transpose: bool) -> Vec<f64> {
        self.apply_many(&[b.to_vec()], transpose).remove(0)
    }

    /// `M⁻¹b` (or `M⁻ᵀb` if `transpose`) for every `b` of `bs`, in one multi-column solve;
    /// for the bordered matrix through [`undeflate`], with `Mᵀ = [Aᵀ 1; 1ᵀ 0]` undeflated by
    /// the columns of `Bᵀ`.
    fn apply_many(&self, bs: &[Vec<f64>], transpose: bool) -> Vec<Vec<f64>> {
        match self.factors {
            Factors::Plain(lu) => {
                let cols: Vec<&[f64]> = bs.iter().map(Vec::as_slice).collect();
                lu.solve_columns(&cols, transpose)
            }
            Factors::Deflated {
                lu,
                r,
                alpha,
                forward,
            } => {
                let m = self.n - 1;
                let cols: Vec<&[f64]> = bs.iter().map(|b| &b[..m]).collect();
                let zs = lu.solve_columns(&cols, transpose);
                let [zr, z1] = if transpose { &self.transposed } else { forward };
                zs.iter()
                    .zip(bs)
                    .map(|(zf, b)| {
                        // The solve succeeded, so the 2×2 system is regular.
                        undeflate(zf, zr, z1, *r, *alpha, b[m])
                            .unwrap_or_else(|| vec![f64::NAN; m + 1])
                    })
                    .collect()
            }
        }
    }

    /// Estimate of `‖M⁻¹‖₁`: Hager's iteration from two starts, the uniform vector `1/n` and
    /// the alternating vector `x_i = (−1)ⁱ (1 + i/(n − 1))` scaled to `‖x‖₁ = 1`, and
    /// Higham's extra estimate `2‖M⁻¹x‖₁ / 3n` of the (unscaled) alternating vector, which
    /// the alternating start's first step computes; the largest of the three. Each is a
    /// lower bound of the norm. The second start matters for the bordered matrix, where
    /// `M⁻¹` maps the uniform start to a nearly constant pressure and the uniform start
    /// alone stalls.
    pub(crate) fn norm1_estimate(&self) -> f64 {
        let n = self.n;
        let alt: Vec<f64> = (0..n)
            .map(|i| {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                sign * (1.0 + i as f64 / (n.max(2) - 1) as f64)
            })
            .collect();
        let alt_norm = norm1(&alt);
        let starts = vec![
            vec![1.0 / n as f64; n],
            alt.iter().map(|v| v / alt_norm).collect(),
        ];
        let (estimates, first) = self.hager(starts);
        let extra = 2.0 * alt_norm * first[1] / (3.0 * n as f64);
        estimates.into_iter().fold(extra, f64::max)
    }

    /// Hager's iteration from each start `x` (`‖x‖₁ = 1`), all advanced together: at most
    /// five steps `y = M⁻¹x`, `z = M⁻ᵀ sign(y)`, moving `x` to the unit vector of the largest
    /// `|z_j|`, until the estimate `‖y‖₁` stops growing or `‖z‖∞ <= zᵀx` (a local maximum).
    /// Returns each start's estimate and the `‖y‖₁` of its first step.
    fn hager(&self, starts: Vec<Vec<f64>>) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        let k = starts.len();
        let mut x = starts;
        let mut est = vec![0.0f64; k];
        let mut first = vec![0.0f64; k];
        let mut last: Vec<Option<usize>> = vec![None; k];
        let mut active: Vec<usize> = (0..k).collect();
        for step in 0..5 {
            if active.is_empty() {
                break;
            }
            let xs: Vec<Vec<f64>> = active.iter().map(|&c| x[c].clone()).collect();
            let ys = self.apply_many(&xs, false);
            let mut grown = Vec::new();
            let mut signs = Vec::new();
            for (&c, y) in active.iter().zip(&ys) {
                let new = norm1(y);
                if step == 0 {
                    first[c] = new;
                }
                if step > 0 && new <= est[c] {
                    continue;
                }
                est[c] = new;
                grown.push(c);
                signs.push(
                    y.iter()
                        .map(|v| if *v < 0.0 { -1.0 } else { 1.0 })
                        .collect::<Vec<f64>>(),
                );
            }
            let zs = self.apply_many(&signs, true);
            active.clear();
            for (&c, z) in grown.iter().zip(&zs) {
                let (j, zmax) = z.iter().enumerate().fold((0, -1.0), |(bj, bv), (i, v)| {
                    if v.abs() > bv { (i, v.abs()) } else { (bj, bv) }
                });
                let ztx: f64 = z.iter().zip(&x[c]).map(|(a, b)| a * b).sum();
                if zmax <= ztx || last[c] == Some(j) {
                    continue;
                }
                x[c] = vec![0.0; n];
                x[c][j] = 1.0;
                last[c] = Some(j);
                active.push(c);
            }
        }
        (est, first)
    }
}

/// `‖v‖₁`.
fn norm1(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum()
}

//! The global sparse system and its solution by sparse LU (faer) or by a preconditioned
//! Krylov method ([`crate::krylov`]).
//!
//! Solves `A p = f`, or for a pure-Neumann problem (where `A·1 = 0`) the bordered system
//!
//! ```text
//! [ A   1 ] [ p ]   [ f ]
//! [ 1ᵀ  0 ] [ μ ] = [ 0 ]
//! ```
//!
//! whose multiplier μ measures how far the discrete problem is from compatible (μ → 0 under
//! refinement for a consistent scheme) and whose `1ᵀp = 0` fixes the free constant.
//!
//! The iterative solver keeps the border: it runs on the bordered matrix itself, with the
//! block-diagonal preconditioner `diag(M, 1)` where `M` approximates `A + α e_r e_rᵀ` (the
//! deflated matrix of the LU path, nonsingular). The bordered operator differs from
//! `diag(A + α e_r e_rᵀ, 1)` by a matrix of rank at most three, so the Krylov method needs only
//! a few more iterations than on a nonsingular `A`.
//!
//! # note
//! `A` is square, sparse and in general non-symmetric. LU and the Krylov methods are computed
//! sequentially, so the result is bit-identical whatever the thread count.

use std::time::{Duration, Instant};

use crate::SolveError;
use crate::condition::{Factors, Inverse};
use crate::krylov::{self, Csr, Operator, Solver};
use crate::sparse_lu::SparseLu;

/// A square sparse system in row form.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// Rows: `(column, value)` sorted by column, no duplicates.
    pub rows: Vec<Vec<(usize, f64)>>,
    /// Right-hand side.
    pub rhs: Vec<f64>,
    /// Whether the last row and column are the pure-Neumann border.
    pub bordered: bool,
}

/// What the solve measured.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolveReport {
    /// Number of unknowns of the discretisation (the border excluded).
    pub unknowns: usize,
    /// Stored non-zeros of the matrix (the border included).
    pub nnz: usize,
    /// `‖A p − f‖∞ / ‖f‖∞` (absolute when `f = 0`).
    pub residual: f64,
    /// The Lagrange multiplier μ of the border, if bordered.
    pub multiplier: Option<f64>,
    /// `‖A p − f‖₂ / ‖f‖₂` (absolute when `f = 0`), the quantity an iterative solve
    /// stops on.
    pub solve_residual: f64,
    /// Krylov iterations; `None` for LU.
    pub iterations: Option<u64>,
    /// Estimate of the 1-norm condition number `‖M‖₁ ‖M⁻¹‖₁` of the matrix `M` solved (the
    /// bordered one for a pure-Neumann problem): Hager's estimator with Higham's refinements,
    /// a lower bound that is exact in most cases, from the LU of the solve; `None` after an
    /// iterative solve, which factors nothing.
    pub cond_est: Option<f64>,
    /// Whether the matrix is symmetric to round-off: `|m_ij − m_ji| <= 1e-12 · max|m|` for
    /// every pair, an entry absent on one side counting as zero.
    pub symmetric: bool,
}

/// Wall-clock time of the two steps of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveTimings {
    /// LU: building the matrix, the symbolic and the numeric factorisation. Iterative: the
    /// compressed matrix and the preconditioner.
    pub factorisation: Duration,
    /// LU: the triangular solves. Iterative: the Krylov iterations. Both with the final
    /// residual checks.
    pub solve: Duration,
}

/// Relative tolerance of [`LinearSystem::is_symmetric`], against the largest entry.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// Above this relative residual the LU solution is not trusted.
const RESIDUAL_LIMIT: f64 = 1e-6;

impl LinearSystem {
    /// Size of the matrix (the border included).
    pub fn dim(&self) -> usize {
        self.rows.len()
    }

    /// Solves by sparse LU with partial pivoting. Returns the unknowns (border excluded) and a
    /// report. A singular or ill-conditioned matrix is an [`SolveError`], never NaN.
    ///
    /// Cost: one symbolic and one numeric sparse LU factorisation, then two triangular
    /// solves; for 2D stencils about O(N^1.5) with nested-dissection-like orderings.
    pub fn solve(&self) -> Result<(Vec<f64>, SolveReport), SolveError> {
        self.solve_with(&Solver::Lu).map(|(x, r, _)| (x, r))
    }

    /// Solves with `solver`: [`Solver::Lu`] as [`LinearSystem::solve`], or a preconditioned
    /// Krylov method, which fails with [`SolveError`] (and the reason) when it does not
    /// reach its tolerance within its iteration limit. Also returns the time of each step.
    pub fn solve_with(
        &self,
        solver: &Solver,
    ) -> Result<(Vec<f64>, SolveReport, SolveTimings), SolveError> {
        self.solve_keeping(solver)
            .map(|(x, report, timings, _)| (x, report, timings))
    }

    /// Factorises the matrix by sparse LU once, for any number of right-hand sides: the
    /// returned [`Factorisation`] solves `A x = f` for a new `f` (the matrix unchanged) with
    /// two triangular solves and no new factorisation. Also returns the solution for the
    /// system's own right-hand side, its report and timings, exactly as
    /// [`LinearSystem::solve_with`] with [`Solver::Lu`] computes them (the same code).
    ///
    /// A pure-Neumann (bordered) system keeps the deflation row that solved its own
    /// right-hand side: a new one only needs `B⁻¹f`, since `B⁻¹e_r` and `B⁻¹1` are stored.
    ///
    /// Cost: that of [`LinearSystem::solve`]; then each [`Factorisation::solve`] costs one
    /// forward and one backward triangular solve, O(nnz(L) + nnz(U)).
    pub fn factorise(
        &self,
    ) -> Result<(Factorisation, Vec<f64>, SolveReport, SolveTimings), SolveError> {
        let (x, report, timings, factors) = self.solve_keeping(&Solver::Lu)?;
        let factors = factors.ok_or_else(|| SolveError("LU kept no factors".into()))?;
        let factorisation = Factorisation {
            dim: self.dim(),
            bordered: self.bordered,
            factors,
        };
        Ok((factorisation, x, report, timings))
    }

    /// [`LinearSystem::solve_with`], keeping the LU factors (`None` after an iterative solve).
    fn solve_keeping(
        &self,
        solver: &Solver,
    ) -> Result<(Vec<f64>, SolveReport, SolveTimings, Option<Factors>), SolveError> {
        let n = self.dim();
        if n == 0 || (self.bordered && n == 1) {
            return Err(SolveError("the system has no unknowns".into()));
        }
        for (i, row) in self.rows.iter().enumerate() {
            if row.is_empty() {
                return Err(SolveError(format!(
                    "row {i} is empty: an unknown has no equation"
                )));
            }
            if row.iter().any(|&(j, v)| j >= n || !v.is_finite()) {
                return Err(SolveError(format!(
                    "row {i} has a non-finite coefficient or a column out of range"
                )));
            }
        }
        let mut timings = SolveTimings::default();
        let mut iterations = None;
        let (sol, factors) = match solver {
            Solver::Lu if self.bordered => {
                let (x, f) = self.solve_bordered(&mut timings)?;
                (x, Some(f))
            }
            Solver::Lu => {
                let (x, f) = self.solve_plain(&mut timings)?;
                (x, Some(f))
            }
            Solver::Iterative(p) => {
                let (x, it) = self.solve_iterative(p, &mut timings)?;
                iterations = Some(it as u64);
                (x, None)
            }
        };
        let start = Instant::now();
        if sol.iter().any(|v| !v.is_finite()) {
            return Err(SolveError(
                "the matrix is singular: LU produced non-finite values".into(),
            ));
        }
        let residual = self.relative_residual(&sol);
        if residual.is_nan() || residual > RESIDUAL_LIMIT {
            return Err(SolveError(format!(
                "the matrix is singular or ill-conditioned: relative residual {residual:.3e} after {}",
                if iterations.is_some() {
                    "the iterative solve"
                } else {
                    "LU"
                }
            )));
        }
        let solve_residual = self.relative_residual_2(&sol);
        let nnz = self.rows.iter().map(Vec::len).sum();
        let (unknowns, multiplier) = if self.bordered {
            (n - 1, Some(sol[n - 1]))
        } else {
            (n, None)
        };
        let cond_est = factors
            .as_ref()
            .map(|f| self.norm1() * Inverse::new(self, f).norm1_estimate());
        let mut sol = sol;
        sol.truncate(unknowns);
        timings.solve += start.elapsed();
        Ok((
            sol,
            SolveReport {
                unknowns,
                nnz,
                residual,
                multiplier,
                solve_residual,
                iterations,
                cond_est,
                symmetric: self.is_symmetric(),
            },
            timings,
            factors,
        ))
    }

    /// Writes the matrix in Matrix Market coordinate format (`real general`, one-based
    /// indices, every value in shortest round-trip form, so a reader gets the same f64).
    pub fn write_matrix_market(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let n = self.dim();
        let nnz: usize = self.rows.iter().map(Vec::len).sum();
        writeln!(w, "%%MatrixMarket matrix coordinate real general")?;
        writeln!(w, "{n} {n} {nnz}")?;
        for (i, row) in self.rows.iter().enumerate() {
            for &(j, v) in row {
                writeln!(w, "{} {} {v:e}", i + 1, j + 1)?;
            }
        }
        Ok(())
    }

    /// Writes `v` as a Matrix Market dense column (`array real general`).
    pub fn write_vector_market(v: &[f64], w: &mut dyn std::io::Write) -> std::io::Result<()> {
        writeln!(w, "%%MatrixMarket matrix array real general")?;
        writeln!(w, "{} 1", v.len())?;
        for x in v {
            writeln!(w, "{x:e}")?;
        }
        Ok(())
    }

    /// `‖A x − f‖₂ / ‖f‖₂` (absolute when `f = 0`).
    fn relative_residual_2(&self, x: &[f64]) -> f64 {
        let mut r2 = 0.0;
        for (i, row) in self.rows.iter().enumerate() {
            let ax: f64 = row.iter().map(|&(j, v)| v * x[j]).sum();
            r2 += (ax - self.rhs[i]) * (ax - self.rhs[i]);
        }
        let f2: f64 = self.rhs.iter().map(|v| v * v).sum();
        if f2 > 0.0 {
            (r2 / f2).sqrt()
        } else {
            r2.sqrt()
        }
    }

    /// The row of the deflation shift and its size: the largest coefficient of row `r`.
    fn shift(&self, r: usize) -> f64 {
        let m = self.dim() - 1;
        let alpha = self.rows[r]
            .iter()
            .filter(|t| t.0 < m)
            .fold(0.0f64, |a, t| a.max(t.1.abs()));
        if alpha > 0.0 { alpha } else { 1.0 }
    }

    /// The Krylov solve (see the module note for the bordered case).
    fn solve_iterative(
        &self,
        p: &krylov::IterativeParams,
        timings: &mut SolveTimings,
    ) -> Result<(Vec<f64>, usize), SolveError> {
        let start = Instant::now();
        let m = self.dim() - usize::from(self.bordered);
        let a = Csr::from_rows(&self.rows, m, None);
        let precond = if self.bordered {
            // The shift takes the diagonal's sign, so that it cannot cancel the diagonal.
            let diag = self.rows[0].iter().find(|t| t.0 == 0).map_or(0.0, |t| t.1);
            let alpha = if diag < 0.0 {
                -self.shift(0)
            } else {
                self.shift(0)
            };
            let shifted = Csr::from_rows(&self.rows, m, Some((0, alpha)));
            krylov::preconditioner(p.preconditioner, &shifted)
        } else {
            krylov::preconditioner(p.preconditioner, &a)
        }
        .map_err(|e| SolveError(format!("cannot build the preconditioner: {e}")))?;
        let op = Operator {
            a: &a,
            bordered: self.bordered,
            precond,
        };
        timings.factorisation = start.elapsed();
        let start = Instant::now();
        let out = krylov::solve(&op, &self.rhs, p).map_err(SolveError)?;
        timings.solve = start.elapsed();
        Ok((out.x, out.iterations))
    }

    /// `‖M‖₁`, the largest column sum of absolute values.
    pub fn norm1(&self) -> f64 {
        let mut sums = vec![0.0f64; self.dim()];
        for row in &self.rows {
            for &(j, v) in row {
                sums[j] += v.abs();
            }
        }
        sums.into_iter().fold(0.0, f64::max)
    }

    /// Whether `|m_ij − m_ji| <= 1e-12 · max|m|` for every pair (an absent entry is zero), so
    /// that the matrix is symmetric structurally and numerically up to round-off.
    pub fn is_symmetric(&self) -> bool {
        let max = self
            .rows
            .iter()
            .flatten()
            .fold(0.0f64, |m, t| m.max(t.1.abs()));
        let tol = SYMMETRY_TOLERANCE * max;
        let entry = |i: usize, j: usize| {
            self.rows
                .get(i)
                .and_then(|row| row.binary_search_by_key(&j, |t| t.0).ok().map(|k| row[k].1))
                .unwrap_or(0.0)
        };
        self.rows.iter().enumerate().all(|(i, row)| {
            row.iter()
                .all(|&(j, v)| j == i || (v - entry(j, i)).abs() <= tol)
        })
    }

    /// `‖A x − f‖∞ / ‖f‖∞` (absolute when `f = 0`); NaN if `x` is not finite.
    fn relative_residual(&self, x: &[f64]) -> f64 {
        if x.iter().any(|v| !v.is_finite()) {
            return f64::NAN;
        }
        let mut rmax = 0.0f64;
        for (i, row) in self.rows.iter().enumerate() {
            let ax: f64 = row.iter().map(|&(j, v)| v * x[j]).sum();
            rmax = rmax.max((ax - self.rhs[i]).abs());
        }
        let fmax = self.rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if fmax > 0.0 { rmax / fmax } else { rmax }
    }

    /// The bordered solve by deflation at a few rows `r`: the first whose result satisfies the
    /// bordered equations wins. A row fails when `e_r` lies in the range of `A` (its left null
    /// vector vanishes there), which no single fixed choice can rule out.
    fn solve_bordered(
        &self,
        timings: &mut SolveTimings,
    ) -> Result<(Vec<f64>, Factors), SolveError> {
        let m = self.dim() - 1;
        let mut last = Err(SolveError("no deflation row was tried".into()));
        let mut tried = Vec::new();
        for r in [0, m / 2, m - 1, m / 3, (2 * m) / 3] {
            if tried.contains(&r) {
                continue;
            }
            tried.push(r);
            let x = self.solve_deflated(r, timings);
            match x {
                Ok((v, f)) if self.relative_residual(&v) <= RESIDUAL_LIMIT => return Ok((v, f)),
                Ok(found) => last = Ok(found),
                Err(e) => last = Err(e),
            }
        }
        last
    }

    /// Sparse LU of the first `m` rows and columns, plus `shift` added at `(r, r)`.
    fn factor(&self, m: usize, shift: Option<(usize, f64)>) -> Result<SparseLu, SolveError> {
        use faer::sparse::Triplet;
        let mut triplets = Vec::with_capacity(self.rows.iter().map(Vec::len).sum::<usize>() + 1);
        for (i, row) in self.rows.iter().take(m).enumerate() {
            triplets.extend(
                row.iter()
                    .filter(|t| t.0 < m)
                    .map(|&(j, v)| Triplet::new(i, j, v)),
            );
        }
        if let Some((r, alpha)) = shift {
            triplets.push(Triplet::new(r, r, alpha));
        }
        SparseLu::factor(m, &triplets).map_err(SolveError)
    }

    fn solve_plain(&self, timings: &mut SolveTimings) -> Result<(Vec<f64>, Factors), SolveError> {
        let n = self.dim();
        let start = Instant::now();
        let lu = self.factor(n, None)?;
        timings.factorisation += start.elapsed();
        let start = Instant::now();
        let x = lu.solve_columns(&[&self.rhs], false).remove(0);
        timings.solve += start.elapsed();
        Ok((x, Factors::Plain(lu)))
    }

    /// The bordered system without its dense border, whose fill would make the LU dense.
    ///
    /// With `B = A + α e_r e_rᵀ` (nonsingular when `A` has the single null vector `1` and
    /// `e_r` is not in the range of `A`), `A p + μ1 = f` becomes
    /// `p = B⁻¹f + α p_r B⁻¹e_r − μ B⁻¹1`. The two scalars `p_r = e_rᵀp` and `μ` follow from
    /// that identity at row `r` and from `1ᵀp = 0`: a 2×2 system. One sparse LU and three
    /// solves give exactly the bordered solution (in exact arithmetic).
    fn solve_deflated(
        &self,
        r: usize,
        timings: &mut SolveTimings,
    ) -> Result<(Vec<f64>, Factors), SolveError> {
        use faer::prelude::*;
        let m = self.dim() - 1;
        let alpha = self.shift(r);
        let start = Instant::now();
        let lu = self.factor(m, Some((r, alpha)))?;
        timings.factorisation += start.elapsed();
        let start = Instant::now();
        let rhs = Mat::<f64>::from_fn(m, 3, |i, c| match c {
            0 => self.rhs[i],
            1 => f64::from(u8::from(i == r)),
            _ => 1.0,
        });
        let mut z = rhs;
        lu.solve_in_place(z.as_mut(), false);
        let column = |c: usize| -> Vec<f64> { (0..m).map(|i| z[(i, c)]).collect() };
        let (zf, zr, z1) = (column(0), column(1), column(2));
        let x = undeflate(&zf, &zr, &z1, r, alpha, 0.0).ok_or_else(|| {
            SolveError(
                "the pure-Neumann system is singular: its null space is not the constants".into(),
            )
        })?;
        timings.solve += start.elapsed();
        Ok((
            x,
            Factors::Deflated {
                lu,
                r,
                alpha,
                forward: [zr, z1],
            },
        ))
    }
}

/// The LU factors of one system's matrix, reusable for new right-hand sides
/// ([`LinearSystem::factorise`]): a projection method's pressure matrix is factorised once per
/// geometry and solved every step.
pub struct Factorisation {
    /// Size of the matrix (the border included).
    dim: usize,
    /// Whether the last row and column are the pure-Neumann border.
    bordered: bool,
    factors: Factors,
}

impl std::fmt::Debug for Factorisation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Factorisation")
            .field("dim", &self.dim)
            .field("bordered", &self.bordered)
            .finish_non_exhaustive()
    }
}

impl Factorisation {
    /// Size of the matrix it factors (the border included): the length a right-hand side
    /// must have.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Solves the factorised matrix for the right-hand side `rhs` (of length
    /// [`Factorisation::dim`], the border's entry last for a bordered system): the unknowns
    /// (border excluded) and, for a bordered system, the multiplier μ.
    ///
    /// Cost: one forward and one backward triangular solve with the stored factors.
    pub fn solve(&self, rhs: &[f64]) -> Result<(Vec<f64>, Option<f64>), SolveError> {
        if rhs.len() != self.dim {
            return Err(SolveError(format!(
                "the right-hand side has {} entries; the factorised matrix has {} rows",
                rhs.len(),
                self.dim
            )));
        }
        if rhs.iter().any(|v| !v.is_finite()) {
            return Err(SolveError("the right-hand side is not finite".into()));
        }
        let mut x = match &self.factors {
            Factors::Plain(lu) => lu.solve_columns(&[rhs], false).remove(0),
            Factors::Deflated {
                lu,
                r,
                alpha,
                forward: [zr, z1],
            } => {
                let m = self.dim - 1;
                let zf = lu.solve_columns(&[&rhs[..m]], false).remove(0);
                undeflate(&zf, zr, z1, *r, *alpha, rhs[m]).ok_or_else(|| {
                    SolveError(
                        "the pure-Neumann system is singular: its null space is not the \
                         constants"
                            .into(),
                    )
                })?
            }
        };
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SolveError(
                "the factorised solve produced non-finite values".into(),
            ));
        }
        let multiplier = self.bordered.then(|| x[self.dim - 1]);
        if self.bordered {
            x.truncate(self.dim - 1);
        }
        Ok((x, multiplier))
    }
}

/// The bordered solution `[p; μ]` of `[A 1; 1ᵀ 0] [p; μ] = [f; g]` (or of its transpose)
/// from three solves with `B = A + α e_r e_rᵀ` (or `Bᵀ`): `z_f = B⁻¹f`, `z_r = B⁻¹e_r`,
/// `z_1 = B⁻¹1`. From `p = z_f + α p_r z_r − μ z_1`, row `r` and `1ᵀp = g` give the 2×2
/// system `(1 − α z_r[r]) p_r + z_1[r] μ = z_f[r]`, `α S(z_r) p_r − S(z_1) μ = g − S(z_f)`
/// (`S` the sum of the entries). `None` when that system is singular.
pub(crate) fn undeflate(
    zf: &[f64],
    zr: &[f64],
    z1: &[f64],
    r: usize,
    alpha: f64,
    g: f64,
) -> Option<Vec<f64>> {
    let sum = |z: &[f64]| z.iter().sum::<f64>();
    let (a11, a12, b1) = (1.0 - alpha * zr[r], z1[r], zf[r]);
    let (a21, a22, b2) = (alpha * sum(zr), -sum(z1), g - sum(zf));
    let det = a11 * a22 - a12 * a21;
    if det == 0.0 || det.is_nan() {
        return None;
    }
    let pr = (b1 * a22 - a12 * b2) / det;
    let mu = (a11 * b2 - a21 * b1) / det;
    let mut x: Vec<f64> = (0..zf.len())
        .map(|i| zf[i] + alpha * pr * zr[i] - mu * z1[i])
        .collect();
    x.push(mu);
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laplace_1d(n: usize) -> LinearSystem {
        tridiagonal(n, [-1.0, 2.0, -1.0])
    }

    /// The `n × n` tridiagonal system with rows `(lower, diagonal, upper)` and `f = 1`.
    fn tridiagonal(n: usize, [lower, diag, upper]: [f64; 3]) -> LinearSystem {
        let rows = (0..n)
            .map(|i| {
                let mut r = Vec::new();
                if i > 0 {
                    r.push((i - 1, lower));
                }
                r.push((i, diag));
                if i + 1 < n {
                    r.push((i + 1, upper));
                }
                r
            })
            .collect();
        LinearSystem {
            rows,
            rhs: vec![1.0; n],
            bordered: false,
        }
    }

    /// A factorisation solves new right-hand sides as a fresh solve does, to round-off of
    /// the solution's size, and gives the system's own solution bit for bit.
    #[test]
    fn a_factorisation_solves_new_right_hand_sides() {
        let close = |a: &[f64], b: &[f64]| {
            let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12 * scale)
        };
        // Plain: the Dirichlet 1D Laplacian.
        let plain = laplace_1d(40);
        let (f, x, report, _) = plain.factorise().unwrap();
        let (fresh, fresh_report) = plain.solve().unwrap();
        assert_eq!(x, fresh);
        assert_eq!(report, fresh_report);
        assert_eq!(f.dim(), 40);
        let rhs: Vec<f64> = (0..40).map(|i| (0.3 * i as f64).sin()).collect();
        let (y, mu) = f.solve(&rhs).unwrap();
        let other = LinearSystem {
            rhs: rhs.clone(),
            ..plain.clone()
        };
        assert!(close(&y, &other.solve().unwrap().0));
        assert_eq!(mu, None);
        // Bordered: the pure-Neumann 1D Laplacian, a compatible and an incompatible source.
        let neumann = neumann_1d(30, |i| (0.2 * i as f64).cos());
        let (f, _, _, _) = neumann.factorise().unwrap();
        for shift in [0.0, 0.25] {
            let mut rhs: Vec<f64> = (0..30).map(|i| (0.5 * i as f64).sin() + shift).collect();
            rhs.push(0.0);
            let (y, mu) = f.solve(&rhs).unwrap();
            let other = LinearSystem {
                rhs: rhs.clone(),
                ..neumann.clone()
            };
            let (z, rep) = other.solve().unwrap();
            assert!(close(&y, &z), "shift {shift}");
            let (mu, want) = (mu.unwrap(), rep.multiplier.unwrap());
            assert!(
                (mu - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{mu} vs {want}"
            );
        }
        // Wrong length and non-finite data are errors, not panics.
        assert!(f.solve(&[1.0; 3]).is_err());
        let mut bad = vec![0.0; 31];
        bad[2] = f64::NAN;
        assert!(f.solve(&bad).is_err());
    }

    #[test]
    fn solves_tridiagonal_to_round_off() {
        let s = laplace_1d(50);
        let (x, rep) = s.solve().unwrap();
        assert!(rep.residual < 1e-12);
        // Exact solution of the discrete problem: x_i = (i+1)(n-i)/2.
        for (i, v) in x.iter().enumerate() {
            let e = (i as f64 + 1.0) * (50.0 - i as f64) / 2.0;
            assert!((v - e).abs() < 1e-9 * e);
        }
    }

    /// The 1D Neumann Laplacian bordered: rows sum to zero, so `A·1 = 0` and `1ᵀA = 0`.
    fn neumann_1d(n: usize, f: impl Fn(usize) -> f64) -> LinearSystem {
        let mut rows = Vec::new();
        for i in 0..n {
            let mut r = Vec::new();
            if i > 0 {
                r.push((i - 1, -1.0));
            }
            let deg = f64::from(u8::from(i > 0)) + f64::from(u8::from(i + 1 < n));
            r.push((i, deg));
            if i + 1 < n {
                r.push((i + 1, -1.0));
            }
            r.push((n, 1.0));
            rows.push(r);
        }
        rows.push((0..n).map(|j| (j, 1.0)).collect());
        let mut rhs: Vec<f64> = (0..n).map(f).collect();
        rhs.push(0.0);
        LinearSystem {
            rows,
            rhs,
            bordered: true,
        }
    }

    #[test]
    fn bordered_solve_matches_the_bordered_equations() {
        let n = 40;
        let f = |i: usize| (i as f64 * 0.37).sin() + 0.25;
        let s = neumann_1d(n, f);
        let (p, rep) = s.solve().unwrap();
        assert_eq!(rep.unknowns, n);
        // 1ᵀA = 0 gives μ = mean(f) exactly; the rest is round-off of a 40-unknown solve.
        let mean = (0..n).map(f).sum::<f64>() / n as f64;
        let mu = rep.multiplier.unwrap();
        assert!((mu - mean).abs() < 1e-12, "{mu} vs {mean}");
        assert!(p.iter().sum::<f64>().abs() < 1e-9);
        assert!(rep.residual < 1e-10, "{}", rep.residual);
    }

    /// `‖M‖₁ ‖M⁻¹‖₁` of a dense matrix, its inverse by Gauss–Jordan with partial pivoting.
    fn exact_cond1(s: &LinearSystem) -> f64 {
        let n = s.dim();
        let mut a = vec![vec![0.0; 2 * n]; n];
        for (i, row) in s.rows.iter().enumerate() {
            for &(j, v) in row {
                a[i][j] = v;
            }
            a[i][n + i] = 1.0;
        }
        for c in 0..n {
            let p = (c..n)
                .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
                .unwrap();
            a.swap(c, p);
            let d = a[c][c];
            a[c].iter_mut().for_each(|v| *v /= d);
            let pivot = a[c].clone();
            for (_, row) in a.iter_mut().enumerate().filter(|(i, _)| *i != c) {
                let f = row[c];
                row.iter_mut().zip(&pivot).for_each(|(v, p)| *v -= f * p);
            }
        }
        let inv_norm = (0..n)
            .map(|j| (0..n).map(|i| a[i][n + j].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        s.norm1() * inv_norm
    }

    /// A non-symmetric tridiagonal M-matrix (upwinded convection–diffusion): its inverse is
    /// entrywise positive, so the estimator's first step lands on the largest column of
    /// `M⁻¹` and the estimate is exact.
    #[test]
    fn condition_estimate_is_exact_for_a_positive_inverse() {
        let s = tridiagonal(7, [-1.5, 2.6, -0.9]);
        let (_, rep) = s.solve().unwrap();
        let exact = exact_cond1(&s);
        let est = rep
            .cond_est
            .expect("an LU solve estimates the condition number");
        assert!((est - exact).abs() <= 1e-12 * exact, "{est} vs {exact}");
        assert!(!rep.symmetric);
        assert!(laplace_1d(5).is_symmetric());
    }

    /// The solves of the estimator invert the bordered matrix and its transpose.
    #[test]
    fn deflated_inverse_solves_the_bordered_system_and_its_transpose() {
        let mut s = neumann_1d(9, |i| i as f64 - 1.5);
        // Make A non-symmetric while keeping A·1 = 0.
        s.rows[2][0].1 -= 0.5;
        s.rows[2][1].1 += 0.5;
        let (_, factors) = s.solve_bordered(&mut SolveTimings::default()).unwrap();
        let inv = Inverse::new(&s, &factors);
        let b: Vec<f64> = (0..s.dim()).map(|i| (i as f64 * 0.7).cos()).collect();
        for transpose in [false, true] {
            let x = inv.apply(&b, transpose);
            let n = s.dim();
            let mut mx = vec![0.0; n];
            for (i, row) in s.rows.iter().enumerate() {
                for &(j, v) in row {
                    if transpose {
                        mx[j] += v * x[i];
                    } else {
                        mx[i] += v * x[j];
                    }
                }
            }
            for i in 0..n {
                assert!(
                    (mx[i] - b[i]).abs() < 1e-12,
                    "{transpose} {i}: {} vs {}",
                    mx[i],
                    b[i]
                );
            }
        }
    }

    /// The bordered pure-Neumann matrix, estimated through the deflated LU: a lower bound of
    /// the exact value, and equal to it (the alternating start reaches the largest column of
    /// `M⁻¹`, the one of an end node).
    #[test]
    fn condition_estimate_of_the_bordered_matrix() {
        for n in [4, 9, 16] {
            let s = neumann_1d(n, |i| i as f64 - 1.5);
            let (_, rep) = s.solve().unwrap();
            let exact = exact_cond1(&s);
            let est = rep
                .cond_est
                .expect("an LU solve estimates the condition number");
            assert!(est <= exact * (1.0 + 1e-12), "{est} > {exact}");
            assert!((est - exact).abs() <= 1e-12 * exact, "{est} vs {exact}");
            assert!(rep.symmetric);
        }
    }

    #[test]
    fn singular_matrix_is_an_error_not_nan() {
        let s = LinearSystem {
            rows: vec![vec![(0, 1.0), (1, 1.0)], vec![(0, 1.0), (1, 1.0)]],
            rhs: vec![1.0, 2.0],
            bordered: false,
        };
        assert!(matches!(s.solve(), Err(SolveError(_))));
    }

    #[test]
    fn empty_row_is_an_error() {
        let s = LinearSystem {
            rows: vec![vec![]],
            rhs: vec![0.0],
            bordered: false,
        };
        assert!(s.solve().is_err());
    }

    /// A non-symmetric 2D five-point operator (diffusion plus upwinded convection) on a
    /// `k × k` grid with Dirichlet rows folded in.
    fn convection_2d(k: usize) -> LinearSystem {
        let id = |i: usize, j: usize| i * k + j;
        let mut rows = Vec::new();
        for i in 0..k {
            for j in 0..k {
                let mut r = vec![(id(i, j), 4.3)];
                if i > 0 {
                    r.push((id(i - 1, j), -1.2));
                }
                if i + 1 < k {
                    r.push((id(i + 1, j), -0.8));
                }
                if j > 0 {
                    r.push((id(i, j - 1), -1.0));
                }
                if j + 1 < k {
                    r.push((id(i, j + 1), -1.0));
                }
                r.sort_by_key(|t| t.0);
                rows.push(r);
            }
        }
        let rhs = (0..k * k).map(|i| ((i as f64) * 0.1).cos()).collect();
        LinearSystem {
            rows,
            rhs,
            bordered: false,
        }
    }

    fn iterative(method: krylov::KrylovMethod, preconditioner: krylov::Preconditioner) -> Solver {
        Solver::Iterative(krylov::IterativeParams {
            method,
            preconditioner,
            rtol: 1e-12,
            ..Default::default()
        })
    }

    #[test]
    fn every_krylov_method_and_preconditioner_agrees_with_lu() {
        use krylov::{KrylovMethod as K, Preconditioner as P};
        let s = convection_2d(30);
        let (lu, _) = s.solve().unwrap();
        let scale = lu.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for method in [K::Gmres, K::Bicgstab] {
            for pre in [P::Amg, P::Ilu0, P::Jacobi, P::None] {
                let (x, rep, _) = s.solve_with(&iterative(method, pre)).unwrap();
                assert!(rep.solve_residual <= 1e-11, "{method:?}/{pre:?}: {rep:?}");
                assert!(rep.iterations.is_some());
                // An iterative solve factors nothing, so it estimates no condition number.
                assert_eq!(rep.cond_est, None);
                // Forward error ≤ condition number × residual; this operator is well
                // conditioned (diagonally dominant), so 1e-9 of the scale is ample.
                for (a, b) in x.iter().zip(&lu) {
                    assert!(
                        (a - b).abs() <= 1e-9 * scale,
                        "{method:?}/{pre:?}: {a} vs {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn iterative_bordered_solve_matches_the_bordered_equations() {
        let n = 40;
        let f = |i: usize| (i as f64 * 0.37).sin() + 0.25;
        let s = neumann_1d(n, f);
        let mean = (0..n).map(f).sum::<f64>() / n as f64;
        for pre in [krylov::Preconditioner::Amg, krylov::Preconditioner::Ilu0] {
            let (p, rep, _) = s
                .solve_with(&iterative(krylov::KrylovMethod::Gmres, pre))
                .unwrap();
            let mu = rep.multiplier.unwrap();
            assert!((mu - mean).abs() < 1e-10, "{pre:?}: {mu} vs {mean}");
            assert!(p.iter().sum::<f64>().abs() < 1e-8, "{pre:?}");
        }
    }

    #[test]
    fn an_iterative_solve_that_does_not_converge_is_an_error_with_the_reason() {
        let s = convection_2d(30);
        let solver = Solver::Iterative(krylov::IterativeParams {
            preconditioner: krylov::Preconditioner::None,
            max_iter: 3,
            ..Default::default()
        });
        match s.solve_with(&solver) {
            Err(SolveError(m)) => assert!(m.contains("did not converge"), "{m}"),
            other => panic!("expected a solve error, got {other:?}"),
        }
    }

    #[test]
    fn matrix_market_round_trips_every_value() {
        let s = convection_2d(3);
        let mut out = Vec::new();
        s.write_matrix_market(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("%%MatrixMarket matrix coordinate real general")
        );
        let nnz: usize = s.rows.iter().map(Vec::len).sum();
        assert_eq!(lines.next(), Some(format!("9 9 {nnz}").as_str()));
        let entries: Vec<(usize, usize, f64)> = lines
            .map(|l| {
                let v: Vec<&str> = l.split(' ').collect();
                (
                    v[0].parse().unwrap(),
                    v[1].parse().unwrap(),
                    v[2].parse().unwrap(),
                )
            })
            .collect();
        let want: Vec<(usize, usize, f64)> = s
            .rows
            .iter()
            .enumerate()
            .flat_map(|(i, r)| r.iter().map(move |&(j, v)| (i + 1, j + 1, v)))
            .collect();
        assert_eq!(entries, want);
    }
}

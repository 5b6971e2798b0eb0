//! The global sparse system and its solution by sparse LU (faer).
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
//! # note
//! `A` is square, sparse and in general non-symmetric. LU is computed sequentially, so the
//! result is bit-identical whatever the thread count.

use crate::Error;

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
    /// Estimate of the 1-norm condition number `‖M‖₁ ‖M⁻¹‖₁` of the matrix `M` solved (the
    /// bordered one for a pure-Neumann problem): Hager's estimator with Higham's refinements,
    /// a lower bound that is exact in most cases, from the LU of the solve.
    pub cond_est: f64,
    /// Whether the matrix is symmetric to round-off: `|m_ij − m_ji| <= 1e-12 · max|m|` for
    /// every pair, an entry absent on one side counting as zero.
    pub symmetric: bool,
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
    /// report. A singular or ill-conditioned matrix is an [`Error::Solve`], never NaN.
    ///
    /// Cost: one symbolic and one numeric sparse LU factorisation, then two triangular
    /// solves; for 2D stencils about O(N^1.5) with nested-dissection-like orderings.
    pub fn solve(&self) -> Result<(Vec<f64>, SolveReport), Error> {
        let n = self.dim();
        if n == 0 || (self.bordered && n == 1) {
            return Err(Error::Solve("the system has no unknowns".into()));
        }
        for (i, row) in self.rows.iter().enumerate() {
            if row.is_empty() {
                return Err(Error::Solve(format!(
                    "row {i} is empty: an unknown has no equation"
                )));
            }
            if row.iter().any(|&(j, v)| j >= n || !v.is_finite()) {
                return Err(Error::Solve(format!(
                    "row {i} has a non-finite coefficient or a column out of range"
                )));
            }
        }
        let (sol, factors) = if self.bordered {
            self.solve_bordered()?
        } else {
            self.solve_plain()?
        };
        if sol.iter().any(|v| !v.is_finite()) {
            return Err(Error::Solve(
                "the matrix is singular: LU produced non-finite values".into(),
            ));
        }
        let residual = self.relative_residual(&sol);
        if residual.is_nan() || residual > RESIDUAL_LIMIT {
            return Err(Error::Solve(format!(
                "the matrix is singular or ill-conditioned: relative residual {residual:.3e} after LU"
            )));
        }
        let nnz = self.rows.iter().map(Vec::len).sum();
        let (unknowns, multiplier) = if self.bordered {
            (n - 1, Some(sol[n - 1]))
        } else {
            (n, None)
        };
        let cond_est = self.norm1() * Inverse::new(self, factors).norm1_estimate();
        let mut sol = sol;
        sol.truncate(unknowns);
        Ok((
            sol,
            SolveReport {
                unknowns,
                nnz,
                residual,
                multiplier,
                cond_est,
                symmetric: self.is_symmetric(),
            },
        ))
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
    fn solve_bordered(&self) -> Result<(Vec<f64>, Factors), Error> {
        let m = self.dim() - 1;
        let mut last = Err(Error::Solve("no deflation row was tried".into()));
        let mut tried = Vec::new();
        for r in [0, m / 2, m - 1, m / 3, (2 * m) / 3] {
            if tried.contains(&r) {
                continue;
            }
            tried.push(r);
            let x = self.solve_deflated(r);
            match x {
                Ok((v, lu, alpha)) if self.relative_residual(&v) <= RESIDUAL_LIMIT => {
                    return Ok((v, Factors::Deflated { lu, r, alpha }));
                }
                Ok((v, lu, alpha)) => last = Ok((v, Factors::Deflated { lu, r, alpha })),
                Err(e) => last = Err(e),
            }
        }
        last
    }

    /// Sparse LU of the first `m` rows and columns, plus `shift` added at `(r, r)`.
    fn factor(&self, m: usize, shift: Option<(usize, f64)>) -> Result<SparseLu, Error> {
        use faer::sparse::{SparseColMat, Triplet};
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
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &triplets)
            .map_err(|e| Error::Solve(format!("cannot build the matrix: {e:?}")))?;
        a.sp_lu()
            .map_err(|e| Error::Solve(format!("sparse LU failed (singular matrix?): {e:?}")))
    }

    fn solve_plain(&self) -> Result<(Vec<f64>, Factors), Error> {
        use faer::prelude::*;
        let n = self.dim();
        let lu = self.factor(n, None)?;
        let x = lu.solve(Mat::<f64>::from_fn(n, 1, |i, _| self.rhs[i]));
        Ok(((0..n).map(|i| x[(i, 0)]).collect(), Factors::Plain(lu)))
    }

    /// The bordered system without its dense border, whose fill would make the LU dense.
    ///
    /// With `B = A + α e_r e_rᵀ` (nonsingular when `A` has the single null vector `1` and
    /// `e_r` is not in the range of `A`), `A p + μ1 = f` becomes
    /// `p = B⁻¹f + α p_r B⁻¹e_r − μ B⁻¹1`. The two scalars `p_r = e_rᵀp` and `μ` follow from
    /// that identity at row `r` and from `1ᵀp = 0`: a 2×2 system. One sparse LU and three
    /// solves give exactly the bordered solution (in exact arithmetic).
    fn solve_deflated(&self, r: usize) -> Result<(Vec<f64>, SparseLu, f64), Error> {
        use faer::prelude::*;
        let m = self.dim() - 1;
        let alpha = self.rows[r]
            .iter()
            .filter(|t| t.0 < m)
            .fold(0.0f64, |a, t| a.max(t.1.abs()));
        let alpha = if alpha > 0.0 { alpha } else { 1.0 };
        let lu = self.factor(m, Some((r, alpha)))?;
        let rhs = Mat::<f64>::from_fn(m, 3, |i, c| match c {
            0 => self.rhs[i],
            1 => f64::from(u8::from(i == r)),
            _ => 1.0,
        });
        let z = lu.solve(rhs);
        let sum = |c: usize| (0..m).map(|i| z[(i, c)]).sum::<f64>();
        // (1 − α z_r[r]) p_r + z_1[r] μ = z_f[r]   and   α S(z_r) p_r − S(z_1) μ = −S(z_f).
        let (a11, a12, b1) = (1.0 - alpha * z[(r, 1)], z[(r, 2)], z[(r, 0)]);
        let (a21, a22, b2) = (alpha * sum(1), -sum(2), -sum(0));
        let det = a11 * a22 - a12 * a21;
        if det == 0.0 || det.is_nan() {
            return Err(Error::Solve(
                "the pure-Neumann system is singular: its null space is not the constants".into(),
            ));
        }
        let pr = (b1 * a22 - a12 * b2) / det;
        let mu = (a11 * b2 - a21 * b1) / det;
        let mut x: Vec<f64> = (0..m)
            .map(|i| z[(i, 0)] + alpha * pr * z[(i, 1)] - mu * z[(i, 2)])
            .collect();
        x.push(mu);
        Ok((x, lu, alpha))
    }
}

type SparseLu = faer::sparse::linalg::solvers::Lu<usize, f64>;

/// The LU a solve used: of `A` itself, or of `B = A + α e_r e_rᵀ` for the bordered system.
enum Factors {
    Plain(SparseLu),
    Deflated { lu: SparseLu, r: usize, alpha: f64 },
}

/// Solves with the whole matrix `M` (bordered included) or its transpose, from [`Factors`].
struct Inverse {
    factors: Factors,
    /// Size of `M`.
    n: usize,
    /// For the deflated LU: `B⁻¹e_r`, `B⁻¹1`, then `B⁻ᵀe_r`, `B⁻ᵀ1`.
    columns: [Vec<f64>; 4],
}

impl Inverse {
    fn new(system: &LinearSystem, factors: Factors) -> Self {
        let n = system.dim();
        let mut columns: [Vec<f64>; 4] = Default::default();
        if let Factors::Deflated { lu, r, .. } = &factors {
            let m = n - 1;
            let unit: Vec<f64> = (0..m).map(|i| f64::from(u8::from(i == *r))).collect();
            let ones = vec![1.0; m];
            columns = [
                lu_solve(lu, &unit, false),
                lu_solve(lu, &ones, false),
                lu_solve(lu, &unit, true),
                lu_solve(lu, &ones, true),
            ];
        }
        Self {
            factors,
            n,
            columns,
        }
    }

    /// `M⁻¹b`, or `M⁻ᵀb` if `transpose`.
    ///
    /// With `M = [A 1; 1ᵀ 0]` and `B = A + α e_r e_rᵀ` (and `Mᵀ = [Aᵀ 1; 1ᵀ 0]`, `Bᵀ` alike),
    /// `M [p; μ] = [f; g]` gives `p = B⁻¹f + α p_r B⁻¹e_r − μ B⁻¹1`, and `p_r`, `μ` follow from
    /// row `r` of that identity and from `1ᵀp = g`.
    fn apply(&self, b: &[f64], transpose: bool) -> Vec<f64> {
        match &self.factors {
            Factors::Plain(lu) => lu_solve(lu, b, transpose),
            Factors::Deflated { lu, r, alpha } => {
                let (m, r, alpha) = (self.n - 1, *r, *alpha);
                let zf = lu_solve(lu, &b[..m], transpose);
                let k = if transpose { 2 } else { 0 };
                let (zr, z1) = (&self.columns[k], &self.columns[k + 1]);
                let sum = |z: &[f64]| z.iter().sum::<f64>();
                let (a11, a12, b1) = (1.0 - alpha * zr[r], z1[r], zf[r]);
                let (a21, a22, b2) = (alpha * sum(zr), -sum(z1), b[m] - sum(&zf));
                let det = a11 * a22 - a12 * a21;
                let pr = (b1 * a22 - a12 * b2) / det;
                let mu = (a11 * b2 - a21 * b1) / det;
                let mut x: Vec<f64> = (0..m)
                    .map(|i| zf[i] + alpha * pr * zr[i] - mu * z1[i])
                    .collect();
                x.push(mu);
                x
            }
        }
    }

    /// Estimate of `‖M⁻¹‖₁`: Hager's iteration (Hager 1984; Higham 1988, as in LAPACK's
    /// `xLACN2`) from two starts, the uniform vector `1/n` and the alternating vector
    /// `x_i = (−1)ⁱ (1 + i/(n − 1))` scaled to `‖x‖₁ = 1`, and Higham's extra estimate
    /// `2‖M⁻¹x‖₁ / 3n` of the alternating vector; the largest of the three. Each is a lower
    /// bound of the norm. The second start matters for the bordered matrix, where `M⁻¹` maps
    /// the uniform start to a nearly constant pressure and the uniform start alone stalls.
    fn norm1_estimate(&self) -> f64 {
        let n = self.n;
        let alt: Vec<f64> = (0..n)
            .map(|i| {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                sign * (1.0 + i as f64 / (n.max(2) - 1) as f64)
            })
            .collect();
        let alt_norm = norm1(&alt);
        let extra = 2.0 * norm1(&self.apply(&alt, false)) / (3.0 * n as f64);
        let uniform = self.hager(vec![1.0 / n as f64; n]);
        let alternating = self.hager(alt.iter().map(|v| v / alt_norm).collect());
        uniform.max(alternating).max(extra)
    }

    /// Hager's iteration from `x` (`‖x‖₁ = 1`): at most five steps `y = M⁻¹x`,
    /// `z = M⁻ᵀ sign(y)`, moving `x` to the unit vector of the largest `|z_j|`, until the
    /// estimate `‖y‖₁` stops growing or `‖z‖∞ <= zᵀx` (a local maximum).
    fn hager(&self, mut x: Vec<f64>) -> f64 {
        let n = self.n;
        let mut est = 0.0f64;
        let mut last = None;
        for step in 0..5 {
            let y = self.apply(&x, false);
            let new = norm1(&y);
            if step > 0 && new <= est {
                break;
            }
            est = new;
            let sign: Vec<f64> = y
                .iter()
                .map(|v| if *v < 0.0 { -1.0 } else { 1.0 })
                .collect();
            let z = self.apply(&sign, true);
            let (j, zmax) = z.iter().enumerate().fold((0, -1.0), |(bj, bv), (i, v)| {
                if v.abs() > bv { (i, v.abs()) } else { (bj, bv) }
            });
            let ztx: f64 = z.iter().zip(&x).map(|(a, b)| a * b).sum();
            if zmax <= ztx || last == Some(j) {
                break;
            }
            x = vec![0.0; n];
            x[j] = 1.0;
            last = Some(j);
        }
        est
    }
}

/// `‖v‖₁`.
fn norm1(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum()
}

/// `L U x = b` (or the transpose) with one sparse LU.
fn lu_solve(lu: &SparseLu, b: &[f64], transpose: bool) -> Vec<f64> {
    use faer::prelude::*;
    let rhs = Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
    let x = if transpose {
        lu.solve_transpose(rhs)
    } else {
        lu.solve(rhs)
    };
    (0..b.len()).map(|i| x[(i, 0)]).collect()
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
        assert!(
            (rep.cond_est - exact).abs() <= 1e-12 * exact,
            "{} vs {exact}",
            rep.cond_est
        );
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
        let (_, factors) = s.solve_bordered().unwrap();
        let inv = Inverse::new(&s, factors);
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
            assert!(
                rep.cond_est <= exact * (1.0 + 1e-12),
                "{} > {exact}",
                rep.cond_est
            );
            assert!(
                (rep.cond_est - exact).abs() <= 1e-12 * exact,
                "{} vs {exact}",
                rep.cond_est
            );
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
        assert!(matches!(s.solve(), Err(Error::Solve(_))));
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
}

//! Preconditioned Krylov solvers for the global system: BiCGSTAB and restarted GMRES, with an
//! ILU(0), a Jacobi or an aggregation-AMG preconditioner.
//!
//! Work is split over threads only in ways that cannot change a result: matrix products row
//! by row, vector updates element by element, and every dot product as the in-order sum of
//! partial sums over fixed blocks of [`BLOCK`] entries. An iterative solve is therefore
//! bit-identical whatever the thread count.
//!
//! # note
//! The matrices are non-symmetric (LRBP's wall rows, the LS stencils), so CG does not apply.
//! Both Krylov methods are right-preconditioned: the residual they monitor is the true
//! residual `f − A x`, and they stop when `‖f − A x‖₂ ≤ rtol · ‖f‖₂`.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The fixed block of the partial sums of a dot product (and of the block Gauss–Seidel
/// smoother of [`crate::amg`]): a property of the algorithm, not of the thread count.
pub(crate) const BLOCK: usize = 4096;

/// The Krylov method of an iterative solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KrylovMethod {
    /// BiCGSTAB (van der Vorst 1992): two matrix products and two preconditioner
    /// applications per iteration, short recurrences, no restart.
    Bicgstab,
    /// GMRES restarted every [`IterativeParams::restart`] iterations (Saad & Schultz 1986):
    /// one product and one application per iteration; minimises the residual over the
    /// Krylov space.
    Gmres,
}

/// The preconditioner of an iterative solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preconditioner {
    /// Incomplete LU with the sparsity pattern of `A` (no fill).
    Ilu0,
    /// The inverse of the diagonal.
    Jacobi,
    /// Aggregation algebraic multigrid: one V-cycle per application.
    Amg,
    /// None.
    None,
}

/// Parameters of an iterative solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IterativeParams {
    /// The Krylov method.
    pub method: KrylovMethod,
    /// The preconditioner.
    pub preconditioner: Preconditioner,
    /// Stop when `‖f − A x‖₂ ≤ rtol · ‖f‖₂`.
    pub rtol: f64,
    /// Give up (a failed solve) after this many iterations.
    pub max_iter: usize,
    /// GMRES restart length (ignored by BiCGSTAB).
    pub restart: usize,
}

impl Default for IterativeParams {
    fn default() -> Self {
        Self {
            method: KrylovMethod::Gmres,
            preconditioner: Preconditioner::Amg,
            rtol: 1e-10,
            max_iter: 2000,
            restart: 50,
        }
    }
}

/// How the global system is solved.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "solver", rename_all = "lowercase")]
pub enum Solver {
    /// Sparse LU with partial pivoting (faer).
    #[default]
    Lu,
    /// A preconditioned Krylov method.
    Iterative(IterativeParams),
}

impl Solver {
    /// `lu`, or `iterative:<method>+<preconditioner>` (such as `iterative:gmres+amg`).
    pub fn describe(&self) -> String {
        match self {
            Self::Lu => "lu".into(),
            Self::Iterative(p) => {
                let method = match p.method {
                    KrylovMethod::Bicgstab => "bicgstab",
                    KrylovMethod::Gmres => "gmres",
                };
                let pre = match p.preconditioner {
                    Preconditioner::Ilu0 => "ilu0",
                    Preconditioner::Jacobi => "jacobi",
                    Preconditioner::Amg => "amg",
                    Preconditioner::None => "none",
                };
                format!("iterative:{method}+{pre}")
            }
        }
    }
}

/// A square sparse matrix in compressed rows, columns sorted in each row.
#[derive(Debug, Clone)]
pub(crate) struct Csr {
    pub n: usize,
    pub ptr: Vec<usize>,
    pub col: Vec<usize>,
    pub val: Vec<f64>,
}

impl Csr {
    /// The leading `m × m` block of sorted rows, with a stored diagonal in every row (an
    /// explicit zero where a row has none); `shift = (r, α)` adds `α` at `(r, r)`.
    pub fn from_rows(rows: &[Vec<(usize, f64)>], m: usize, shift: Option<(usize, f64)>) -> Self {
        let mut ptr = Vec::with_capacity(m + 1);
        let nnz: usize = rows.iter().take(m).map(Vec::len).sum();
        let mut col = Vec::with_capacity(nnz + m);
        let mut val = Vec::with_capacity(nnz + m);
        ptr.push(0);
        for (i, row) in rows.iter().take(m).enumerate() {
            let add = match shift {
                Some((r, a)) if r == i => a,
                _ => 0.0,
            };
            let mut seen = false;
            for &(j, v) in row.iter().filter(|t| t.0 < m) {
                if !seen && j > i {
                    col.push(i);
                    val.push(add);
                    seen = true;
                }
                if j == i {
                    seen = true;
                    col.push(j);
                    val.push(v + add);
                } else {
                    col.push(j);
                    val.push(v);
                }
            }
            if !seen {
                col.push(i);
                val.push(add);
            }
            ptr.push(col.len());
        }
        Self {
            n: m,
            ptr,
            col,
            val,
        }
    }

    /// `y = A x`, rows in parallel (each row's sum in index order).
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        y[..self.n].par_iter_mut().enumerate().for_each(|(i, yi)| {
            *yi = self.row_dot(i, x);
        });
    }

    /// `Σ_j a_ij x_j` over row `i`, in index order.
    pub fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        let (a, b) = (self.ptr[i], self.ptr[i + 1]);
        self.col[a..b]
            .iter()
            .zip(&self.val[a..b])
            .map(|(&j, &v)| v * x[j])
            .sum()
    }

    /// Position of each row's diagonal entry; an error names a row without a stored,
    /// finite, non-zero diagonal.
    pub fn diag_pos_checked(&self) -> Result<Vec<usize>, String> {
        (0..self.n)
            .map(|i| {
                let (a, b) = (self.ptr[i], self.ptr[i + 1]);
                let p = a + self.col[a..b].partition_point(|&j| j < i);
                if p < b && self.col[p] == i && self.val[p] != 0.0 && self.val[p].is_finite() {
                    Ok(p)
                } else {
                    Err(format!("row {i} has a zero diagonal"))
                }
            })
            .collect()
    }
}

/// Something applied as `z = M⁻¹ r`.
pub(crate) trait Precond {
    fn apply(&self, r: &[f64], z: &mut [f64]);
}

struct Identity;

impl Precond for Identity {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        z.copy_from_slice(r);
    }
}

struct Jacobi(Vec<f64>);

impl Jacobi {
    fn new(a: &Csr) -> Result<Self, String> {
        let d = a.diag_pos_checked()?;
        Ok(Self(d.iter().map(|&p| 1.0 / a.val[p]).collect()))
    }
}

impl Precond for Jacobi {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        for ((z, r), d) in z.iter_mut().zip(r).zip(&self.0) {
            *z = r * d;
        }
    }
}

/// ILU(0): `L U ≈ A` with the pattern of `A`; `L` unit lower, stored with `U` in one array.
pub(crate) struct Ilu0 {
    lu: Csr,
    diag: Vec<usize>,
}

impl Ilu0 {
    pub fn new(a: &Csr) -> Result<Self, String> {
        let mut lu = a.clone();
        let diag = lu.diag_pos_checked()?;
        let n = lu.n;
        // Position of column j in the current row, or usize::MAX.
        let mut at = vec![usize::MAX; n];
        for i in 0..n {
            let (a0, a1) = (lu.ptr[i], lu.ptr[i + 1]);
            for p in a0..a1 {
                at[lu.col[p]] = p;
            }
            for p in a0..diag[i] {
                let k = lu.col[p];
                let piv = lu.val[diag[k]];
                let l = lu.val[p] / piv;
                lu.val[p] = l;
                for q in diag[k] + 1..lu.ptr[k + 1] {
                    let t = at[lu.col[q]];
                    if t != usize::MAX {
                        lu.val[t] -= l * lu.val[q];
                    }
                }
            }
            let d = lu.val[diag[i]];
            if d == 0.0 || !d.is_finite() {
                return Err(format!("ILU(0): zero pivot in row {i}"));
            }
            for p in a0..a1 {
                at[lu.col[p]] = usize::MAX;
            }
        }
        Ok(Self { lu, diag })
    }
}

impl Precond for Ilu0 {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        let lu = &self.lu;
        for i in 0..lu.n {
            let mut s = r[i];
            for p in lu.ptr[i]..self.diag[i] {
                s -= lu.val[p] * z[lu.col[p]];
            }
            z[i] = s;
        }
        for i in (0..lu.n).rev() {
            let mut s = z[i];
            for p in self.diag[i] + 1..lu.ptr[i + 1] {
                s -= lu.val[p] * z[lu.col[p]];
            }
            z[i] = s / lu.val[self.diag[i]];
        }
    }
}

/// The operator of a Krylov solve: `A`, optionally bordered by a column and a row of ones
/// (the pure-Neumann system), with its preconditioner.
pub(crate) struct Operator<'a> {
    pub a: &'a Csr,
    pub bordered: bool,
    pub precond: Box<dyn Precond>,
}

impl Operator<'_> {
    fn dim(&self) -> usize {
        self.a.n + usize::from(self.bordered)
    }

    fn mul(&self, x: &[f64], y: &mut [f64]) {
        let m = self.a.n;
        self.a.mul(&x[..m], &mut y[..m]);
        if self.bordered {
            let mu = x[m];
            for v in &mut y[..m] {
                *v += mu;
            }
            y[m] = x[..m].iter().sum();
        }
    }

    /// The block-diagonal preconditioner `diag(M, 1)` of the bordered operator.
    fn prec(&self, r: &[f64], z: &mut [f64]) {
        let m = self.a.n;
        self.precond.apply(&r[..m], &mut z[..m]);
        if self.bordered {
            z[m] = r[m];
        }
    }
}

/// Builds the preconditioner of `a`.
pub(crate) fn preconditioner(kind: Preconditioner, a: &Csr) -> Result<Box<dyn Precond>, String> {
    Ok(match kind {
        Preconditioner::Ilu0 => Box::new(Ilu0::new(a)?),
        Preconditioner::Jacobi => Box::new(Jacobi::new(a)?),
        Preconditioner::Amg => Box::new(crate::amg::Amg::new(a)?),
        Preconditioner::None => Box::new(Identity),
    })
}

/// `a · b` as the in-order sum of the partial sums over blocks of [`BLOCK`] entries.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(BLOCK)
        .zip(b.par_chunks(BLOCK))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>())
        .collect();
    partial.iter().sum()
}

/// `y += c x`, element by element.
fn axpy(c: f64, x: &[f64], y: &mut [f64]) {
    y.par_iter_mut().zip(x).for_each(|(yi, xi)| *yi += c * xi);
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// What a Krylov solve ended with.
#[derive(Debug, Clone)]
pub(crate) struct KrylovResult {
    pub x: Vec<f64>,
    pub iterations: usize,
}

/// Runs the Krylov method; `Err` with the reason when it does not converge.
pub(crate) fn solve(
    op: &Operator<'_>,
    f: &[f64],
    p: &IterativeParams,
) -> Result<KrylovResult, String> {
    let n = op.dim();
    let fnorm = norm(f);
    if fnorm == 0.0 {
        return Ok(KrylovResult {
            x: vec![0.0; n],
            iterations: 0,
        });
    }
    let run = Run { op, f, fnorm, p };
    let (x, iterations) = match p.method {
        KrylovMethod::Bicgstab => bicgstab(&run)?,
        KrylovMethod::Gmres => gmres(&run)?,
    };
    let mut r = vec![0.0; n];
    op.mul(&x, &mut r);
    for (ri, fi) in r.iter_mut().zip(f) {
        *ri = fi - *ri;
    }
    let relative_residual = norm(&r) / fnorm;
    if !relative_residual.is_finite() || relative_residual > p.rtol * 10.0 {
        return Err(format!(
            "{:?} stopped at relative residual {relative_residual:.3e} after {iterations} \
             iterations (rtol {:.1e})",
            p.method, p.rtol
        ));
    }
    Ok(KrylovResult { x, iterations })
}

fn not_converged(p: &IterativeParams, it: usize, res: f64) -> String {
    format!(
        "{:?} did not converge: relative residual {res:.3e} after {it} iterations (rtol {:.1e}, \
         max_iter {})",
        p.method, p.rtol, p.max_iter
    )
}

/// A Krylov run: the operator, the right-hand side and its norm, the parameters.
struct Run<'a> {
    op: &'a Operator<'a>,
    f: &'a [f64],
    fnorm: f64,
    p: &'a IterativeParams,
}

/// Both methods start from `x = 0`, so `r = f`: returns the size, `x` and `r`.
fn start(run: &Run<'_>) -> (usize, Vec<f64>, Vec<f64>) {
    let n = run.op.dim();
    (n, vec![0.0; n], run.f.to_vec())
}

fn bicgstab(run: &Run<'_>) -> Result<(Vec<f64>, usize), String> {
    let (op, fnorm, p) = (run.op, run.fnorm, run.p);
    let (n, mut x, mut r) = start(run);
    let r0 = r.clone();
    let (mut rho, mut alpha, mut omega) = (1.0, 1.0, 1.0);
    let mut v = vec![0.0; n];
    let mut pv = vec![0.0; n];
    let mut ph = vec![0.0; n];
    let mut s = vec![0.0; n];
    let mut sh = vec![0.0; n];
    let mut t = vec![0.0; n];
    let mut res = 1.0;
    for it in 1..=p.max_iter {
        let rho_new = dot(&r0, &r);
        if rho_new == 0.0 || !rho_new.is_finite() {
            return Err(format!(
                "BiCGSTAB broke down (ρ = {rho_new:e}) at iteration {it}"
            ));
        }
        let beta = (rho_new / rho) * (alpha / omega);
        rho = rho_new;
        for i in 0..n {
            pv[i] = r[i] + beta * (pv[i] - omega * v[i]);
        }
        op.prec(&pv, &mut ph);
        op.mul(&ph, &mut v);
        let rv = dot(&r0, &v);
        if rv == 0.0 || !rv.is_finite() {
            return Err(format!(
                "BiCGSTAB broke down (r̂·v = {rv:e}) at iteration {it}"
            ));
        }
        alpha = rho / rv;
        for i in 0..n {
            s[i] = r[i] - alpha * v[i];
        }
        if norm(&s) <= p.rtol * fnorm {
            for i in 0..n {
                x[i] += alpha * ph[i];
            }
            return Ok((x, it));
        }
        op.prec(&s, &mut sh);
        op.mul(&sh, &mut t);
        let tt = dot(&t, &t);
        omega = if tt > 0.0 { dot(&t, &s) / tt } else { 0.0 };
        if omega == 0.0 || !omega.is_finite() {
            return Err(format!(
                "BiCGSTAB broke down (ω = {omega:e}) at iteration {it}"
            ));
        }
        for i in 0..n {
            x[i] += alpha * ph[i] + omega * sh[i];
            r[i] = s[i] - omega * t[i];
        }
        res = norm(&r) / fnorm;
        if res <= p.rtol {
            return Ok((x, it));
        }
    }
    Err(not_converged(p, p.max_iter, res))
}

fn gmres(run: &Run<'_>) -> Result<(Vec<f64>, usize), String> {
    let (op, f, fnorm, p) = (run.op, run.f, run.fnorm, run.p);
    let m = p.restart.max(1);
    let (n, mut x, mut r) = start(run);
    let mut w = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut it = 0;
    let mut res = 1.0;
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(m + 1);
    let mut zs: Vec<Vec<f64>> = Vec::with_capacity(m);
    while it < p.max_iter {
        let beta = norm(&r);
        res = beta / fnorm;
        if res <= p.rtol {
            return Ok((x, it));
        }
        basis.clear();
        zs.clear();
        basis.push(r.iter().map(|v| v / beta).collect());
        // Hessenberg columns, rotated into triangular form as they come.
        let mut h: Vec<Vec<f64>> = Vec::with_capacity(m);
        let (mut cs, mut sn) = (Vec::with_capacity(m), Vec::with_capacity(m));
        let mut g = vec![0.0; m + 1];
        g[0] = beta;
        let mut k = 0;
        while k < m && it < p.max_iter {
            it += 1;
            op.prec(&basis[k], &mut z);
            op.mul(&z, &mut w);
            zs.push(z.clone());
            let mut hk = vec![0.0; k + 2];
            for (j, vj) in basis.iter().enumerate() {
                let hj = dot(&w, vj);
                hk[j] = hj;
                axpy(-hj, vj, &mut w);
            }
            let hn = norm(&w);
            hk[k + 1] = hn;
            for j in 0..k {
                let (c, s): (f64, f64) = (cs[j], sn[j]);
                let (a, b) = (hk[j], hk[j + 1]);
                hk[j] = c * a + s * b;
                hk[j + 1] = -s * a + c * b;
            }
            let d = hk[k].hypot(hk[k + 1]);
            let (c, s) = if d == 0.0 {
                (1.0, 0.0)
            } else {
                (hk[k] / d, hk[k + 1] / d)
            };
            cs.push(c);
            sn.push(s);
            hk[k] = d;
            hk[k + 1] = 0.0;
            g[k + 1] = -s * g[k];
            g[k] *= c;
            h.push(hk);
            k += 1;
            res = g[k].abs() / fnorm;
            if res <= p.rtol || hn == 0.0 {
                break;
            }
            basis.push(w.iter().map(|v| v / hn).collect());
        }
        // Back substitution for y, then x += Z y.
        let mut y = vec![0.0; k];
        for i in (0..k).rev() {
            let mut s = g[i];
            for j in i + 1..k {
                s -= h[j][i] * y[j];
            }
            if h[i][i] == 0.0 {
                return Err(format!(
                    "GMRES broke down (singular Hessenberg) at iteration {it}"
                ));
            }
            y[i] = s / h[i][i];
        }
        for (zj, yj) in zs.iter().zip(&y) {
            axpy(*yj, zj, &mut x);
        }
        op.mul(&x, &mut r);
        for (ri, fi) in r.iter_mut().zip(f) {
            *ri = fi - *ri;
        }
        if !res.is_finite() {
            break;
        }
    }
    let res_true = norm(&r) / fnorm;
    if res_true <= p.rtol {
        return Ok((x, it));
    }
    Err(not_converged(p, it, res_true.max(res.min(res_true))))
}

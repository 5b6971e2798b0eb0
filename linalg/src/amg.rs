//! Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina 1996) as a
//! preconditioner: one V-cycle per application.
//!
//! Setup, per level:
//! - strength: `j` is a strong neighbour of `i` when `|a_ij| ≥ θ · max_{k≠i} |a_ik|`
//!   (θ = [`THETA`]), symmetrised (strong in either row);
//! - aggregates: the greedy three-pass aggregation of Vaněk et al. (a root with all its strong
//!   neighbours free starts an aggregate of itself and them; the rest join a neighbouring
//!   aggregate; the remainder form aggregates of their own), in index order;
//! - prolongation `P = (I − ω D⁻¹A) P₀` with `P₀` the aggregates' indicator and
//!   `ω = 4 / (3 ρ(D⁻¹A))` (ρ estimated by [`POWER_STEPS`] power iterations from a fixed
//!   vector); restriction `R = Pᵀ`; coarse matrix `R A P` (Galerkin);
//! - until [`COARSE_SIZE`] unknowns or fewer, which are solved by dense LU.
//!
//! Cycle: one forward block Gauss–Seidel sweep before, one backward sweep after the coarse
//! correction. The blocks are fixed runs of [`BLOCK`] rows, swept in parallel: Gauss–Seidel
//! inside a block, Jacobi between blocks (a row reads the previous sweep's values outside its
//! block). The result depends on the blocks, never on the thread count.

use rayon::prelude::*;

use crate::krylov::{BLOCK, Csr, Precond};

/// Strength threshold.
const THETA: f64 = 0.08;
/// Coarsening stops at this size.
const COARSE_SIZE: usize = 400;
/// At most this many levels.
const MAX_LEVELS: usize = 25;
/// Power iterations for ρ(D⁻¹A).
const POWER_STEPS: usize = 12;

struct Level {
    a: Csr,
    diag: Vec<usize>,
    p: Csr,
    r: Csr,
}

/// The multigrid hierarchy.
pub(crate) struct Amg {
    levels: Vec<Level>,
    coarse: DenseLu,
}

fn transpose(a: &Csr, ncols: usize) -> Csr {
    let mut count = vec![0usize; ncols + 1];
    for &j in &a.col {
        count[j + 1] += 1;
    }
    for j in 0..ncols {
        count[j + 1] += count[j];
    }
    let mut fill = count.clone();
    let mut col = vec![0; a.col.len()];
    let mut val = vec![0.0; a.col.len()];
    for i in 0..a.n {
        for p in a.ptr[i]..a.ptr[i + 1] {
            let j = a.col[p];
            col[fill[j]] = i;
            val[fill[j]] = a.val[p];
            fill[j] += 1;
        }
    }
    Csr {
        n: ncols,
        ptr: count,
        col,
        val,
    }
}

/// `A B` for `A` with `a.n` rows and `B` with `ncols` columns; columns sorted in each row.
/// Rows are computed in parallel, each with its terms summed in the order of `A`'s row: the
/// same result for any thread count.
fn product(a: &Csr, b: &Csr, ncols: usize) -> Csr {
    let rows: Vec<Vec<(usize, f64)>> = (0..a.n)
        .into_par_iter()
        .map_init(
            || (vec![0.0; ncols], vec![usize::MAX; ncols]),
            |(acc, mark), i| {
                let mut cols = Vec::new();
                for p in a.ptr[i]..a.ptr[i + 1] {
                    let (k, v) = (a.col[p], a.val[p]);
                    for q in b.ptr[k]..b.ptr[k + 1] {
                        let j = b.col[q];
                        if mark[j] != i {
                            mark[j] = i;
                            acc[j] = 0.0;
                            cols.push(j);
                        }
                        acc[j] += v * b.val[q];
                    }
                }
                cols.sort_unstable();
                cols.into_iter().map(|j| (j, acc[j])).collect()
            },
        )
        .collect();
    let mut ptr = Vec::with_capacity(a.n + 1);
    ptr.push(0);
    let nnz = rows.iter().map(Vec::len).sum();
    let (mut col, mut val) = (Vec::with_capacity(nnz), Vec::with_capacity(nnz));
    for r in rows {
        for (j, v) in r {
            col.push(j);
            val.push(v);
        }
        ptr.push(col.len());
    }
    Csr {
        n: a.n,
        ptr,
        col,
        val,
    }
}

/// Aggregate index of every node and the number of aggregates.
fn aggregate(a: &Csr) -> (Vec<usize>, usize) {
    let n = a.n;
    // Symmetrised strong graph.
    let mut strong: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        let (s, e) = (a.ptr[i], a.ptr[i + 1]);
        let big = (s..e)
            .filter(|&p| a.col[p] != i)
            .fold(0.0f64, |m, p| m.max(a.val[p].abs()));
        for p in s..e {
            let j = a.col[p];
            if j != i && big > 0.0 && a.val[p].abs() >= THETA * big {
                strong[i].push(j);
                strong[j].push(i);
            }
        }
    }
    for s in &mut strong {
        s.sort_unstable();
        s.dedup();
    }
    const FREE: usize = usize::MAX;
    let mut agg = vec![FREE; n];
    let mut count = 0;
    for i in 0..n {
        if agg[i] == FREE && !strong[i].is_empty() && strong[i].iter().all(|&j| agg[j] == FREE) {
            agg[i] = count;
            for &j in &strong[i] {
                agg[j] = count;
            }
            count += 1;
        }
    }
    let first = agg.clone();
    for i in 0..n {
        if agg[i] == FREE
            && let Some(&j) = strong[i].iter().find(|&&j| first[j] != FREE)
        {
            agg[i] = first[j];
        }
    }
    for i in 0..n {
        if agg[i] == FREE {
            agg[i] = count;
            for &j in &strong[i] {
                if agg[j] == FREE {
                    agg[j] = count;
                }
            }
            count += 1;
        }
    }
    (agg, count)
}

/// ρ(D⁻¹A) by power iteration from a fixed non-constant vector.
fn spectral_radius(a: &Csr, diag: &[usize]) -> f64 {
    let n = a.n;
    let mut x: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 97) as f64 / 97.0)
        .collect();
    let mut y = vec![0.0; n];
    let mut rho = 1.0;
    for _ in 0..POWER_STEPS {
        a.mul(&x, &mut y);
        for (yi, &d) in y.iter_mut().zip(diag) {
            *yi /= a.val[d];
        }
        let ny = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        let nx = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if ny == 0.0 || !ny.is_finite() {
            break;
        }
        rho = ny / nx;
        for (xi, yi) in x.iter_mut().zip(&y) {
            *xi = yi / ny;
        }
    }
    rho
}

/// Dense LU with partial pivoting for the coarsest level.
struct DenseLu {
    n: usize,
    lu: Vec<f64>,
    piv: Vec<usize>,
}

impl DenseLu {
    fn new(a: &Csr) -> Result<Self, String> {
        let n = a.n;
        let mut lu = vec![0.0; n * n];
        for i in 0..n {
            for p in a.ptr[i]..a.ptr[i + 1] {
                lu[i * n + a.col[p]] += a.val[p];
            }
        }
        let mut piv: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let (mut best, mut at) = (0.0f64, k);
            for i in k..n {
                if lu[i * n + k].abs() > best {
                    best = lu[i * n + k].abs();
                    at = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return Err(format!("AMG: the coarsest matrix ({n}×{n}) is singular"));
            }
            if at != k {
                for j in 0..n {
                    lu.swap(k * n + j, at * n + j);
                }
                piv.swap(k, at);
            }
            let d = lu[k * n + k];
            for i in k + 1..n {
                let l = lu[i * n + k] / d;
                lu[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..n {
                        lu[i * n + j] -= l * lu[k * n + j];
                    }
                }
            }
        }
        Ok(Self { n, lu, piv })
    }

    fn solve(&self, b: &[f64], x: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            let row = &self.lu[i * n..i * n + i];
            let s = b[self.piv[i]] - row.iter().zip(&x[..i]).map(|(l, v)| l * v).sum::<f64>();
            x[i] = s;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n + i + 1..(i + 1) * n];
            let s = x[i] - row.iter().zip(&x[i + 1..]).map(|(u, v)| u * v).sum::<f64>();
            x[i] = s / self.lu[i * n + i];
        }
    }
}

impl Amg {
    /// Builds the hierarchy of `a` (square, with a stored non-zero diagonal in every row).
    pub fn new(a: &Csr) -> Result<Self, String> {
        let mut levels = Vec::new();
        let mut cur = a.clone();
        while cur.n > COARSE_SIZE && levels.len() < MAX_LEVELS {
            let diag = cur.diag_pos_checked()?;
            let (agg, nc) = aggregate(&cur);
            if nc == 0 || nc * 10 > cur.n * 9 {
                break;
            }
            let rho = spectral_radius(&cur, &diag);
            let omega = if rho > 0.0 && rho.is_finite() {
                4.0 / (3.0 * rho)
            } else {
                2.0 / 3.0
            };
            // P = (I − ω D⁻¹A) P₀.
            let p0 = Csr {
                n: cur.n,
                ptr: (0..=cur.n).collect(),
                col: agg,
                val: vec![1.0; cur.n],
            };
            let mut s = cur.clone();
            for (i, &di) in diag.iter().enumerate() {
                let d = cur.val[di];
                for q in s.ptr[i]..s.ptr[i + 1] {
                    s.val[q] *= -omega / d;
                }
                s.val[di] += 1.0;
            }
            let p = product(&s, &p0, nc);
            let r = transpose(&p, nc);
            let ap = product(&cur, &p, nc);
            let coarse = product(&r, &ap, nc);
            levels.push(Level {
                a: std::mem::replace(&mut cur, coarse),
                diag,
                p,
                r,
            });
        }
        let coarse = DenseLu::new(&cur)?;
        Ok(Self { levels, coarse })
    }

    fn cycle(&self, l: usize, b: &[f64], x: &mut [f64]) {
        if l == self.levels.len() {
            self.coarse.solve(b, x);
            return;
        }
        let lev = &self.levels[l];
        let a = &lev.a;
        x.fill(0.0);
        gauss_seidel(a, &lev.diag, b, x, false);
        let mut res = vec![0.0; a.n];
        a.mul(x, &mut res);
        for (ri, bi) in res.iter_mut().zip(b) {
            *ri = bi - *ri;
        }
        let nc = lev.r.n;
        let mut bc = vec![0.0; nc];
        lev.r.mul(&res, &mut bc);
        let mut xc = vec![0.0; nc];
        self.cycle(l + 1, &bc, &mut xc);
        lev.p.mul(&xc, &mut res);
        for (xi, ci) in x.iter_mut().zip(&res) {
            *xi += ci;
        }
        gauss_seidel(a, &lev.diag, b, x, true);
    }
}

fn gauss_seidel(a: &Csr, diag: &[usize], b: &[f64], x: &mut [f64], backward: bool) {
    let old = x.to_vec();
    x.par_chunks_mut(BLOCK).enumerate().for_each(|(k, xb)| {
        let lo = k * BLOCK;
        let hi = lo + xb.len();
        let mut sweep = |i: usize| {
            let mut s = b[i];
            for p in a.ptr[i]..a.ptr[i + 1] {
                let j = a.col[p];
                if p != diag[i] {
                    let xj = if (lo..hi).contains(&j) {
                        xb[j - lo]
                    } else {
                        old[j]
                    };
                    s -= a.val[p] * xj;
                }
            }
            xb[i - lo] = s / a.val[diag[i]];
        };
        if backward {
            (lo..hi).rev().for_each(&mut sweep);
        } else {
            (lo..hi).for_each(&mut sweep);
        }
    });
}

impl Precond for Amg {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        self.cycle(0, r, z);
    }
}

//! Sparse LU with partial (row) pivoting: faer's factorisation, with the choice of its form
//! made here rather than left to faer's default.
//!
//! The factorisation is `P A Q = L U`: `Q` is COLAMD's fill-reducing column ordering, `P`
//! the row pivots of threshold-free partial pivoting. faer factors either column by column
//! (simplicial: sparse triangular solves, good for very sparse factors) or by supernodes
//! (dense blocks of columns with the same structure, factored with dense kernels). It picks
//! by comparing the flop count with the factor's size against a threshold.
//!
//! # cost
//! The symbolic analysis (COLAMD, the column elimination tree, the supernodal structure) is
//! close to linear in the non-zeros of `A`. The numeric factorisation of a 2D stencil matrix
//! of `N` unknowns costs about `O(N^1.5)` flops, and each triangular solve about
//! `O(N log N)`: the non-zeros of `L` and `U`.
//!
//! Every step runs on one thread, so a factorisation is the same on every thread count.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::factor::PartialPivLuParams;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{LuRef, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, Mat, MatMut, Par, Spec};

/// The LU factors of a square sparse matrix.
pub(crate) struct SparseLu {
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
}

/// The supernodal form for every matrix. faer's automatic choice takes the simplicial form
/// for the 41 × 41 layouts of the irregular study (about 1,700 unknowns, 25 non-zeros a row);
/// there the supernodal form took 17 % less time for the whole study (3.77 → 3.17 s), and
/// it is as fast from n = 101 up, where faer chooses it anyway. A larger threshold (towards
/// the simplicial form) was slower everywhere: 4.9 s for the irregular study at 4× the
/// default, and 42 s instead of 8.5 s for the convergence study with the simplicial form
/// forced.
const THRESHOLD: SupernodalThreshold = SupernodalThreshold::FORCE_SUPERNODAL;

impl SparseLu {
    /// Factors the `n × n` matrix with the entries `triplets` (duplicates are summed).
    pub(crate) fn factor(
        n: usize,
        triplets: &[Triplet<usize, usize, f64>],
    ) -> Result<Self, String> {
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, triplets)
            .map_err(|e| format!("cannot build the matrix: {e:?}"))?;
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: THRESHOLD,
            ..Default::default()
        };
        let symbolic = faer::sparse::linalg::lu::factorize_symbolic_lu(a.symbolic(), params)
            .map_err(|e| format!("symbolic LU failed: {e:?}"))?;
        let mut numeric = NumericLu::new();
        let numeric_params: Spec<PartialPivLuParams, f64> = Default::default();
        let mut mem = MemBuffer::try_new(
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, numeric_params),
        )
        .map_err(|_| "out of memory for the LU workspace".to_string())?;
        symbolic
            .factorize_numeric_lu(
                &mut numeric,
                a.as_ref(),
                Par::Seq,
                MemStack::new(&mut mem),
                numeric_params,
            )
            .map_err(|e| format!("sparse LU failed (singular matrix?): {e:?}"))?;
        Ok(Self { symbolic, numeric })
    }

    /// Solves `A X = B` (or `Aᵀ X = B` if `transpose`) in place for every column of `b`.
    pub(crate) fn solve_in_place(&self, b: MatMut<'_, f64>, transpose: bool) {
        let lu = LuRef::new_unchecked(&self.symbolic, &self.numeric);
        let req = self
            .symbolic
            .solve_in_place_scratch::<f64>(b.ncols(), Par::Seq);
        let mut mem = MemBuffer::new(req);
        let stack = MemStack::new(&mut mem);
        if transpose {
            lu.solve_transpose_in_place_with_conj(Conj::No, b, Par::Seq, stack);
        } else {
            lu.solve_in_place_with_conj(Conj::No, b, Par::Seq, stack);
        }
    }

    /// `A⁻¹ b` (or `A⁻ᵀ b` if `transpose`) for each of the columns `cols`, solved together.
    pub(crate) fn solve_columns(&self, cols: &[&[f64]], transpose: bool) -> Vec<Vec<f64>> {
        let Some(n) = cols.first().map(|c| c.len()) else {
            return Vec::new();
        };
        let mut b = Mat::<f64>::from_fn(n, cols.len(), |i, j| cols[j][i]);
        self.solve_in_place(b.as_mut(), transpose);
        (0..cols.len())
            .map(|j| (0..n).map(|i| b[(i, j)]).collect())
            .collect()
    }
}

//! The rows that share one Q2 cell, and their least-squares combination where they are
//! (nearly) singular.
//!
//! A D node's balance and the G rows that chose its cell are all written on the same nine
//! nodes. Together they form a local block: one row per node of the group (the D node and
//! those G nodes), restricted to the group's own nodes. Where the domain is thinner than a
//! cell — next to an acute vertex between two Neumann walls — up to six such rows are
//! balances over small, overlapping regions in the wedge; the block's determinant then
//! changes sign with the lattice placement, and for some placements the whole system is
//! singular beyond its constant mode. In a pure-Neumann problem the left null vector of the
//! system then peaks at the vertex, the compatibility multiplier collects the vertex rows'
//! O(h) truncation amplified, and the error is a point source at the vertex (see the crate
//! README).
//!
//! Where the block's ratio of smallest to largest singular value falls below a threshold,
//! the group's rows are replaced by the normal equations of the overdetermined set made of
//! the group's own rows and, for every Neumann G row, the Neumann collocation at its anchor,
//! `∇p(x_a)·n(x_a) = q(x_a)` (multiplied by `1/h`, the size of a balance row). Every
//! equation of that set is consistent (exact on Q2 fields), so is every combination; each
//! annihilates constants, so the pure-Neumann null space is kept; and the new block is the
//! Gram matrix of a taller matrix, positive definite unless the collocations too miss the
//! singular mode.
//!
//! Entry point: [`combine`].

use crate::balance::CellRow;
use crate::lattice::{Class, Lattice, Site};

/// A closure row before it is expanded to node references: the mean of `rows[c]` on the
/// cells centred at `centres[c]` (one cell unless a choice tied). A Neumann G row on a
/// single cell also carries the Neumann collocation at its anchor, `side`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CellClosure {
    pub centres: Vec<usize>,
    pub rows: Vec<CellRow>,
    pub side: Option<CellRow>,
}

/// What [`combine`] did, for the run log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CombineStats {
    /// Number of cells whose rows were combined.
    pub combined: usize,
    /// Smallest conditioning ratio of any group with a Neumann G row (1 if there is none).
    pub min_conditioning: f64,
}

/// Position of lattice site `u` in the Q2 cell centred at site `c` (Q2 node order), if it
/// lies in that cell.
fn cell_index(c: Site, u: Site) -> Option<usize> {
    let (a, b) = (u.0 - c.0, u.1 - c.1);
    ((-1..=1).contains(&a) && (-1..=1).contains(&b)).then(|| (3 * (b + 1) + (a + 1)) as usize)
}

/// Ratio of the smallest to the largest singular value of the square block of `rows`
/// restricted to the cell nodes `cols` (0 for a zero block).
pub(crate) fn conditioning(rows: &[CellRow], cols: &[usize]) -> f64 {
    let m = nalgebra::DMatrix::from_fn(rows.len(), cols.len(), |r, j| rows[r].coeffs[cols[j]]);
    let s = m.singular_values();
    let max = s.max();
    if max > 0.0 { s.min() / max } else { 0.0 }
}

/// The normal equations of `equations` for the unknowns at cell nodes `cols`: for node `u`,
/// `Σ_e (a_eu / ‖a_·u‖) · equation_e`, so that each row keeps the size of its equations.
pub(crate) fn least_squares(equations: &[CellRow], cols: &[usize]) -> Vec<CellRow> {
    cols.iter()
        .map(|&u| {
            let norm = equations
                .iter()
                .map(|e| e.coeffs[u] * e.coeffs[u])
                .sum::<f64>()
                .sqrt();
            let mut row = CellRow {
                coeffs: [0.0; 9],
                rhs: 0.0,
            };
            for e in equations {
                let w = e.coeffs[u] / norm;
                for (r, c) in row.coeffs.iter_mut().zip(&e.coeffs) {
                    *r += w * c;
                }
                row.rhs += w * e.rhs;
            }
            row
        })
        .collect()
}

/// Groups the closures of the active nodes `active` (lattice slots, with their `closures`)
/// by the single cell they are written on, and replaces the rows of every group that has a
/// Neumann G row and whose block's conditioning ratio is below `threshold` by their
/// least-squares combination with the groups' Neumann collocations. Groups are visited in
/// lattice order.
pub(crate) fn combine(
    lattice: &Lattice,
    active: &[usize],
    closures: &mut [Option<CellClosure>],
    threshold: f64,
) -> CombineStats {
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for (i, c) in closures.iter().enumerate() {
        if let Some(c) = c.as_ref().filter(|c| c.centres.len() == 1) {
            groups.entry(c.centres[0]).or_default().push(i);
        }
    }
    let mut stats = CombineStats {
        combined: 0,
        min_conditioning: 1.0,
    };
    for (centre, members) in groups {
        let get = |i: usize| closures[i].as_ref().expect("grouped closures exist");
        let sides: Vec<CellRow> = members.iter().filter_map(|&i| get(i).side).collect();
        if sides.is_empty() || lattice.class(centre) != Class::D {
            continue;
        }
        let c = lattice.site_of(centre);
        let cols: Vec<usize> = members
            .iter()
            .map(|&i| {
                cell_index(c, lattice.site_of(active[i])).expect("a node lies in its row's cell")
            })
            .collect();
        let mut equations: Vec<CellRow> = members.iter().map(|&i| get(i).rows[0]).collect();
        let ratio = conditioning(&equations, &cols);
        stats.min_conditioning = stats.min_conditioning.min(ratio);
        if ratio >= threshold {
            continue;
        }
        stats.combined += 1;
        equations.extend(sides);
        for (&i, row) in members.iter().zip(least_squares(&equations, &cols)) {
            let closure = closures[i].as_mut().expect("grouped closures exist");
            closure.rows = vec![row];
        }
    }
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(coeffs: [f64; 9], rhs: f64) -> CellRow {
        CellRow { coeffs, rhs }
    }

    #[test]
    fn conditioning_of_a_singular_and_a_regular_block() {
        let mut a = [0.0; 9];
        a[0] = 1.0;
        a[1] = 2.0;
        let b = row(a, 0.0);
        // Two equal rows on nodes 0 and 1: singular.
        assert_eq!(conditioning(&[b, b], &[0, 1]), 0.0);
        let mut c = [0.0; 9];
        c[1] = 1.0;
        let r = conditioning(&[b, row(c, 0.0)], &[0, 1]);
        // [[1, 2], [0, 1]]: singular values 1 ± √2.
        let expect = (2.0f64.sqrt() - 1.0) / (2.0f64.sqrt() + 1.0);
        assert!((r - expect).abs() < 1e-14, "{r}");
    }

    #[test]
    fn least_squares_solves_a_consistent_overdetermined_set_exactly() {
        // Three consistent equations in the unknowns at nodes 0 and 4, with node 8 known:
        // p0 = 1, p4 = 2, p8 = 3.
        let p = [1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0];
        let eq = |c: [f64; 9]| row(c, c.iter().zip(&p).map(|(a, b)| a * b).sum());
        let mut e = [[0.0; 9]; 3];
        e[0][0] = 1.0;
        e[0][4] = 1.0;
        e[0][8] = -1.0;
        e[1][0] = 2.0;
        e[1][4] = -1.0;
        e[2][0] = 1.0;
        e[2][4] = 1.0;
        e[2][8] = 1.0;
        let equations: Vec<CellRow> = e.into_iter().map(eq).collect();
        let rows = least_squares(&equations, &[0, 4]);
        // Every combined row holds for the solution, and their block is symmetric positive
        // definite (the Gram matrix, up to the column scaling).
        for r in &rows {
            let lhs: f64 = r.coeffs.iter().zip(&p).map(|(a, b)| a * b).sum();
            assert!((lhs - r.rhs).abs() < 1e-14);
        }
        let (a, b, c) = (rows[0].coeffs[0], rows[0].coeffs[4], rows[1].coeffs[4]);
        assert!(a > 0.0 && c > 0.0 && a * c - b * rows[1].coeffs[0] > 0.0);
    }
}

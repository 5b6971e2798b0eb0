//! Fixed-radius neighbour search with a uniform cell list.
//!
//! Building costs O(N); a query of radius `r <= cell` visits the 3×3 surrounding cells, O(1)
//! per reported neighbour for quasi-uniform points.

use crate::Vec2;

/// Points binned into square cells of side `cell`.
#[derive(Debug, Clone)]
pub struct CellList {
    points: Vec<Vec2>,
    lo: Vec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c]..start[c + 1]` indexes `order` for cell `c`.
    start: Vec<usize>,
    order: Vec<usize>,
}

impl CellList {
    /// Bins `points` into cells of side `cell` (> 0), typically the support radius.
    pub fn new(points: &[Vec2], cell: f64) -> Self {
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if points.is_empty() {
            lo = Vec2::zeros();
            hi = Vec2::zeros();
        }
        let nx = (((hi.x - lo.x) / cell).floor() as usize + 1).max(1);
        let ny = (((hi.y - lo.y) / cell).floor() as usize + 1).max(1);
        let mut list = Self {
            points: points.to_vec(),
            lo,
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            order: vec![0; points.len()],
        };
        let cells: Vec<usize> = points.iter().map(|p| list.cell_of(*p)).collect();
        for &c in &cells {
            list.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            list.start[c + 1] += list.start[c];
        }
        let mut fill = list.start.clone();
        for (i, &c) in cells.iter().enumerate() {
            list.order[fill[c]] = i;
            fill[c] += 1;
        }
        list
    }

    fn cell_of(&self, p: Vec2) -> usize {
        let cx = (((p.x - self.lo.x) / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let cy = (((p.y - self.lo.y) / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        cy * self.nx + cx
    }

    /// The indexed points.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// Writes into `out` (cleared first) the indices of all points with `|p − x| < r`, in
    /// ascending index order.
    pub fn within(&self, x: Vec2, r: f64, out: &mut Vec<usize>) {
        out.clear();
        let reach = (r / self.cell).ceil() as i64;
        let cx = ((x.x - self.lo.x) / self.cell).floor() as i64;
        let cy = ((x.y - self.lo.y) / self.cell).floor() as i64;
        let r2 = r * r;
        for j in (cy - reach).max(0)..=(cy + reach).min(self.ny as i64 - 1) {
            for i in (cx - reach).max(0)..=(cx + reach).min(self.nx as i64 - 1) {
                let c = j as usize * self.nx + i as usize;
                for &k in &self.order[self.start[c]..self.start[c + 1]] {
                    if (self.points[k] - x).norm_squared() < r2 {
                        out.push(k);
                    }
                }
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(crate::testing::proptest_config(0x0c_e115))]
        #[test]
        fn matches_brute_force(pts in prop::collection::vec((-5.0..5.0f64, -5.0..5.0f64), 1..200),
                               q in (-6.0..6.0f64, -6.0..6.0f64), r in 0.05..3.0f64) {
            let points: Vec<Vec2> = pts.iter().map(|&(a, b)| Vec2::new(a, b)).collect();
            let list = CellList::new(&points, 0.7);
            let x = Vec2::new(q.0, q.1);
            let mut got = Vec::new();
            list.within(x, r, &mut got);
            let want: Vec<usize> = (0..points.len()).filter(|&k| (points[k] - x).norm() < r).collect();
            prop_assert_eq!(got, want);
        }
    }
}

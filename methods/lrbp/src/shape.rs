//! The biquadratic (Q2) shape functions of a 3×3 block of background nodes, the paper's
//! "9-point grid" (Section 2.4.1, Fig. 2).
//!
//! On the cell centred at `x_c` with spacing `h`, node `(a, b) ∈ {−1, 0, 1}²` sits at
//! `x_c + h (a, b)` and carries
//!
//! ```text
//! N_ab(x) = L_a(ξ) L_b(η),   ξ = (x − x_c)/h,  η = (y − y_c)/h,
//! L_−1(ξ) = ξ(ξ − 1)/2,   L_0(ξ) = 1 − ξ²,   L_+1(ξ) = ξ(ξ + 1)/2.
//! ```
//!
//! The three 1D factors are the three "groups of construction units" of Fig. 2. The
//! interpolant `Σ N_k p_k` reproduces every polynomial in span{x^i y^j : i, j <= 2} exactly
//! (so values are O(h³) accurate and gradients O(h²)), and `Σ N_k = 1`, `Σ ∇N_k = 0`.
//!
//! Entry point: [`Q2Cell`].
//!
//! # note
//! Evaluation outside the cell (extrapolation) is allowed and equally exact on Q2.

use bcbench_core::Vec2;

/// A 3×3 block of background nodes with its biquadratic shape functions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Q2Cell {
    /// Centre node.
    pub centre: Vec2,
    /// Node spacing.
    pub h: f64,
}

/// The 1D quadratic Lagrange factors at nodes −1, 0, 1.
fn lagrange(xi: f64) -> [f64; 3] {
    [0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)]
}

/// Their derivatives with respect to ξ.
fn lagrange_derivative(xi: f64) -> [f64; 3] {
    [xi - 0.5, -2.0 * xi, xi + 0.5]
}

/// Rounds a local coordinate that is within round-off of a node to the node, so that the
/// shape functions are exactly 0 or 1 there and a coincident point ties to a single node.
fn snap(xi: f64) -> f64 {
    let r = xi.round();
    if (xi - r).abs() < 1e-10 { r } else { xi }
}

impl Q2Cell {
    /// Number of nodes.
    pub const NODES: usize = 9;

    /// Lattice offset `(a, b)` of node `k`, numbered row by row: `k = 3(b + 1) + (a + 1)`.
    pub fn offset(k: usize) -> (i64, i64) {
        ((k % 3) as i64 - 1, (k / 3) as i64 - 1)
    }

    /// Position of node `k`.
    pub fn node(&self, k: usize) -> Vec2 {
        let (a, b) = Self::offset(k);
        self.centre + Vec2::new(a as f64 * self.h, b as f64 * self.h)
    }

    fn local(&self, x: Vec2) -> (f64, f64) {
        (
            (x.x - self.centre.x) / self.h,
            (x.y - self.centre.y) / self.h,
        )
    }

    /// Shape function values `N_k(x)`.
    pub fn values(&self, x: Vec2) -> [f64; 9] {
        let (xi, eta) = self.local(x);
        let (lx, ly) = (lagrange(snap(xi)), lagrange(snap(eta)));
        std::array::from_fn(|k| lx[k % 3] * ly[k / 3])
    }

    /// Shape function gradients `∇N_k(x)`.
    pub fn gradients(&self, x: Vec2) -> [Vec2; 9] {
        let (xi, eta) = self.local(x);
        let (lx, ly) = (lagrange(xi), lagrange(eta));
        let (dx, dy) = (lagrange_derivative(xi), lagrange_derivative(eta));
        let inv = 1.0 / self.h;
        std::array::from_fn(|k| {
            let (a, b) = (k % 3, k / 3);
            Vec2::new(dx[a] * ly[b] * inv, lx[a] * dy[b] * inv)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A biquadratic `Σ_{i,j<=2} c_ij x^i y^j` with its gradient.
    fn biquadratic(c: &[f64; 9], x: Vec2) -> (f64, Vec2) {
        let pw = |t: f64| [1.0, t, t * t];
        let dpw = |t: f64| [0.0, 1.0, 2.0 * t];
        let (px, py, dx, dy) = (pw(x.x), pw(x.y), dpw(x.x), dpw(x.y));
        let mut v = 0.0;
        let mut g = Vec2::zeros();
        for i in 0..3 {
            for j in 0..3 {
                let cij = c[3 * j + i];
                v += cij * px[i] * py[j];
                g += cij * Vec2::new(dx[i] * py[j], px[i] * dy[j]);
            }
        }
        (v, g)
    }

    proptest! {
        #![proptest_config(bcbench_core::testing::proptest_config(0x5a17_0113))]
        #[test]
        fn reproduces_biquadratics_and_their_gradients(
            c in prop::array::uniform9(-2.0..2.0f64),
            centre in (-3.0..3.0f64, -3.0..3.0f64),
            h in 0.05..1.0f64,
            at in (-1.5..1.5f64, -1.5..1.5f64),
        ) {
            let cell = Q2Cell { centre: Vec2::new(centre.0, centre.1), h };
            let x = cell.centre + h * Vec2::new(at.0, at.1);
            let nodal: Vec<f64> = (0..9).map(|k| biquadratic(&c, cell.node(k)).0).collect();
            let (want, grad) = biquadratic(&c, x);
            let n = cell.values(x);
            let g = cell.gradients(x);
            let got: f64 = (0..9).map(|k| n[k] * nodal[k]).sum();
            let got_g: Vec2 = (0..9).map(|k| g[k] * nodal[k]).sum();
            // Round-off: nodal values are O(|c| · 4^4) ≈ 500 in size, shape functions O(1);
            // the gradient divides by h.
            let scale: f64 = nodal.iter().map(|v| v.abs()).fold(1.0, f64::max);
            prop_assert!((got - want).abs() < 1e-13 * scale, "{} vs {}", got, want);
            prop_assert!((got_g - grad).norm() < 1e-13 * scale / h, "{:?} vs {:?}", got_g, grad);
        }
    }

    #[test]
    fn kronecker_at_nodes_and_partition_of_unity() {
        let cell = Q2Cell {
            centre: Vec2::new(0.3, -1.2),
            h: 0.1,
        };
        for k in 0..9 {
            let n = cell.values(cell.node(k));
            for (m, v) in n.iter().enumerate() {
                assert_eq!(*v, if m == k { 1.0 } else { 0.0 });
            }
        }
        let x = Vec2::new(0.34, -1.17);
        let n = cell.values(x);
        let g = cell.gradients(x);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(g.iter().sum::<Vec2>().norm() < 1e-13);
    }
}

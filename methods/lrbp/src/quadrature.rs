//! Gauss–Legendre quadrature (paper Eq. 7) and the polar area rule built on it (Eq. 8–9).
//!
//! An n-point rule on `[a, b]`,
//!
//! ```text
//! ∫_a^b f(x) dx ≈ (b − a)/2 Σ_i A_i f((b − a)/2 t_i + (b + a)/2)          (Eq. 7)
//! ```
//!
//! with `t_i` the zeros of the Legendre polynomial `P_n` and `A_i = 2 / ((1 − t_i²) P_n'(t_i)²)`,
//! is exact for polynomials of degree `2n − 1`.
//!
//! The area rule is the polar product rule of Eq. 8–9 (θ outside, r inside, Jacobian r)
//! written on the region's boundary: for any region A with counter-clockwise boundary ∂A
//! (unit tangent τ) and any point c,
//!
//! ```text
//! ∫∫_A f dA = ∮_{∂A} G(x) (x − c) × τ ds,     G(x) = ∫_0^1 f(c + t (x − c)) t dt,
//! ```
//!
//! because div((x − c) G(x)) = f. Where a ray from c hits ∂A once this is exactly
//! `∫ dθ ∫_0^{r(θ)} f r dr`; it stays valid where rays cross ∂A several times (non-star-shaped
//! regions) and for a centre outside A.
//!
//! Entry points: [`GaussLegendre::new`], [`GaussLegendre::mapped`],
//! [`GaussLegendre::composite`], [`PolarArea::kernel`].
//!
//! # note
//! Nodes are computed by Newton's method on `P_n` (three-term recurrence), to about one ulp.

use bcbench_core::Vec2;

/// An n-point Gauss–Legendre rule on `[−1, 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let k = k as f64;
        let p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    // P_n' = n (x P_n − P_{n−1}) / (x² − 1); the nodes never reach ±1.
    let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, dp)
}

impl GaussLegendre {
    /// The rule with `n >= 1` points (`n = 0` is treated as 1). Nodes ascending, exactly
    /// symmetric about 0.
    pub fn new(n: usize) -> Self {
        let n = n.max(1);
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for i in 0..n.div_ceil(2) {
            // Tricomi's estimate of the i-th largest zero, then Newton.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(n, x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() <= 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre(n, x);
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[n - 1 - i] = x;
            nodes[i] = -x;
            weights[n - 1 - i] = w;
            weights[i] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
        Self { nodes, weights }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the rule is empty (never: at least one point).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Nodes `t_i` on `[−1, 1]`.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Weights `A_i` on `[−1, 1]`.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Nodes and weights mapped to `[a, b]` (Eq. 7): `x_i = (b − a)/2 t_i + (b + a)/2` with
    /// weight `(b − a)/2 · A_i`.
    pub fn mapped(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (b + a);
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(move |(t, w)| (half * t + mid, half * w))
    }

    /// The composite rule on `[a, b]`: the interval split into `ceil((b − a)/max_len)` equal
    /// parts, each with this rule.
    pub fn composite(&self, a: f64, b: f64, max_len: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let parts = (((b - a).abs() / max_len).ceil() as usize).max(1);
        let step = (b - a) / parts as f64;
        (0..parts).flat_map(move |k| {
            let lo = a + k as f64 * step;
            let hi = if k + 1 == parts { b } else { lo + step };
            self.mapped(lo, hi)
        })
    }
}

/// The radial factor of the polar area rule (Eq. 8–9): `G(x) = ∫_0^1 f(c + t(x − c)) t dt`
/// by Gauss–Legendre in `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarArea {
    /// `(t_i, A_i t_i)` on `[0, 1]`.
    radial: Vec<(f64, f64)>,
}

impl PolarArea {
    /// The factor with an `n`-point rule in `t`: exact when `f` is a polynomial of degree
    /// `2n − 2` (the integrand carries the extra factor `t`).
    pub fn new(n: usize) -> Self {
        let radial = GaussLegendre::new(n)
            .mapped(0.0, 1.0)
            .map(|(t, w)| (t, w * t))
            .collect();
        Self { radial }
    }

    /// `G(x)` for the centre `c`. Then `∫∫_A f dA = ∮_{∂A} G(x) (x − c) × τ ds`.
    pub fn kernel(&self, c: Vec2, x: Vec2, f: &impl Fn(Vec2) -> f64) -> f64 {
        let d = x - c;
        self.radial.iter().map(|&(t, w)| w * f(c + t * d)).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_4, PI, TAU};

    fn integrate(rule: &GaussLegendre, a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
        rule.mapped(a, b).map(|(x, w)| w * f(x)).sum()
    }

    #[test]
    fn exact_for_degree_2n_minus_1_and_not_2n() {
        let (a, b) = (-0.7f64, 1.9f64);
        for n in 1..=16 {
            let rule = GaussLegendre::new(n);
            assert!((rule.weights().iter().sum::<f64>() - 2.0).abs() < 1e-14);
            for k in 0..=(2 * n - 1) as i32 {
                let exact = (b.powi(k + 1) - a.powi(k + 1)) / (k + 1) as f64;
                let got = integrate(&rule, a, b, |x| x.powi(k));
                // Round-off grows like the size of the summands, max |x|^k (b − a).
                let scale = b.abs().max(a.abs()).powi(k) * (b - a);
                assert!(
                    (got - exact).abs() <= 1e-14 * scale,
                    "n={n} k={k}: {got} vs {exact}"
                );
            }
            // Degree 2n is not integrated exactly: the claim is sharp. On [−1, 1] the
            // remainder for x^(2n) is 2^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^2).
            let k = 2 * n as i32;
            let exact = 2.0 / (k + 1) as f64;
            let got = integrate(&rule, -1.0, 1.0, |x| x.powi(k));
            let fact = |m: usize| (1..=m).map(|i| i as f64).product::<f64>();
            let remainder =
                2f64.powi(k + 1) * fact(n).powi(4) / ((k + 1) as f64 * fact(2 * n).powi(2));
            assert!(
                ((exact - got) - remainder).abs() < 1e-15 + 1e-9 * remainder,
                "n={n}"
            );
        }
    }

    #[test]
    fn nodes_match_tabulated_values() {
        // Abramowitz & Stegun, Table 25.4; agreement to a few ulps.
        let tol = 4.0 * f64::EPSILON;
        let r = GaussLegendre::new(3);
        assert!((r.nodes()[2] - 0.774_596_669_241_483).abs() < tol);
        assert!((r.weights()[0] - 5.0 / 9.0).abs() < tol);
        let r = GaussLegendre::new(5);
        assert!((r.nodes()[4] - 0.906_179_845_938_664).abs() < tol);
        assert!((r.weights()[4] - 0.236_926_885_056_189).abs() < tol);
        assert_eq!(r.nodes()[2], 0.0);
    }

    /// GL remainder for `f = cos(mθ + φ)` on an interval of length L:
    /// `|E| <= L (mL)^{2n} (n!)^4 / ((2n+1) ((2n)!)^3)`.
    fn trig_bound(n: usize, m: f64, len: f64) -> f64 {
        let fact = |k: usize| (1..=k).map(|i| i as f64).product::<f64>();
        len * (m * len).powi(2 * n as i32) * fact(n).powi(4)
            / ((2 * n + 1) as f64 * fact(2 * n).powi(3))
    }

    #[test]
    fn arc_rule_on_trigonometric_polynomials_within_the_remainder_bound() {
        // The flux of a Q2 field through a circle is a trigonometric polynomial of degree 4;
        // with 8 points on pieces of at most π/4 the bound is below 2e-15.
        let rule = GaussLegendre::new(8);
        assert!(trig_bound(8, 4.0, FRAC_PI_4) < 2e-15);
        for &(a, b) in &[(0.0, TAU), (0.3, 2.0), (-1.0, 0.1), (1.0, 1.0 + PI)] {
            for m in 0..=4 {
                for &phase in &[0.0, 0.7] {
                    let f = |t: f64| (m as f64 * t + phase).cos();
                    let exact = if m == 0 {
                        (b - a) * phase.cos()
                    } else {
                        ((m as f64 * b + phase).sin() - (m as f64 * a + phase).sin()) / m as f64
                    };
                    let got: f64 = rule.composite(a, b, FRAC_PI_4).map(|(t, w)| w * f(t)).sum();
                    let parts = ((b - a) / FRAC_PI_4).ceil();
                    let bound = parts * trig_bound(8, m as f64, (b - a) / parts) + 4e-16 * (b - a);
                    assert!(
                        (got - exact).abs() <= bound,
                        "m={m} [{a},{b}]: {}",
                        got - exact
                    );
                }
            }
        }
    }

    /// Boundary quadrature of `∫∫ f` over the polygon `poly` (counter-clockwise) with centre
    /// `c`, by the boundary form of the polar rule.
    fn polar_polygon(
        poly: &[Vec2],
        c: Vec2,
        line: usize,
        radial: usize,
        f: impl Fn(Vec2) -> f64,
    ) -> f64 {
        let rule = GaussLegendre::new(line);
        let area = PolarArea::new(radial);
        let mut sum = 0.0;
        for k in 0..poly.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            let len = (b - a).norm();
            let tau = (b - a) / len;
            for (s, w) in rule.mapped(0.0, len) {
                let x = a + s * tau;
                sum += w * (x - c).perp(&tau) * area.kernel(c, x, &f);
            }
        }
        sum
    }

    #[test]
    fn polar_rule_on_polygons_exact_to_the_claimed_degree() {
        // With `line` points along each edge and `radial` points in t, the rule is exact for
        // polynomials of degree d <= min(2 line − 1, 2 radial − 2): G is a polynomial of degree
        // d along each edge and (x − c) × τ is constant there.
        let tri = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)].map(|(x, y)| Vec2::new(x, y));
        // ∫∫_T x^a y^b = a! b! / (a + b + 2)! on the unit triangle.
        let fact = |k: u32| (1..=k).map(|i| i as f64).product::<f64>();
        // A centre inside, on an edge, at a vertex and outside (non-star-shaped use).
        let centres = [
            Vec2::new(0.2, 0.3),
            Vec2::new(0.5, 0.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(1.5, -0.7),
        ];
        for (line, radial) in [(2usize, 2usize), (3, 3), (4, 4), (4, 5)] {
            let degree = (2 * line - 1).min(2 * radial - 2) as u32;
            for c in centres {
                for a in 0..=degree {
                    for b in 0..=(degree - a) {
                        let exact = fact(a) * fact(b) / fact(a + b + 2);
                        let got = polar_polygon(&tri, c, line, radial, |x| {
                            x.x.powi(a as i32) * x.y.powi(b as i32)
                        });
                        assert!(
                            (got - exact).abs() < 1e-14,
                            "line={line} radial={radial} c={c:?} x^{a} y^{b}: {got} vs {exact}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn polar_rule_on_a_non_star_shaped_polygon() {
        // An L-shape [0,2]² minus [1,2]²: not star-shaped from (1.8, 0.2) (the reflex
        // vertex (1, 1) hides part of it), and ∫∫ (1 + x y²) = 3 + ∫∫ x y².
        let l = bcbench_core::testing::L_SHAPE.map(|(x, y)| Vec2::new(x, y));
        // ∫∫ x y² over [0,2]² = 2 · 8/3 = 16/3; over [1,2]²: (3/2)(7/3) = 7/2.
        let exact = 3.0 + 16.0 / 3.0 - 3.5;
        let got = polar_polygon(&l, Vec2::new(1.8, 0.2), 3, 3, |x| 1.0 + x.x * x.y * x.y);
        assert!((got - exact).abs() < 1e-13, "{got} vs {exact}");
    }

    #[test]
    fn polar_rule_on_a_disc_sector() {
        // Sector of radius R, angles [α, β], centre c = apex: along the two radii
        // (x − c) × τ = 0; on the arc it is R. ∫∫ x² over the full disc at the origin is
        // π R⁴ / 4; over the sector it is R⁴/4 · ∫ cos²θ dθ.
        let r = 0.8;
        let area = PolarArea::new(3);
        let rule = GaussLegendre::new(8);
        for &(alpha, beta) in &[(0.0, TAU), (0.2, 1.3), (1.0, 4.5)] {
            let got: f64 = rule
                .composite(alpha, beta, FRAC_PI_4)
                .map(|(th, w)| {
                    let x = Vec2::new(r * th.cos(), r * th.sin());
                    w * r * r * area.kernel(Vec2::zeros(), x, &|p: Vec2| p.x * p.x)
                })
                .sum();
            let cos2 = 0.5 * (beta - alpha) + 0.25 * ((2.0 * beta).sin() - (2.0 * alpha).sin());
            let exact = r.powi(4) / 4.0 * cos2;
            // Exact in r (degree 3 in t with 3 points); the θ part is a degree-2
            // trigonometric polynomial, integrated to round-off on π/4 pieces.
            assert!((got - exact).abs() < 1e-15, "{got} vs {exact}");
        }
    }
}

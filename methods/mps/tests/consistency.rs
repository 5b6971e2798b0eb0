//! Where the MPS Laplacian (Eq. 20) is exact and where it is not.

use bcbench_core::testing::{Quadratic, in_disc, perturbed_offsets, proptest_config};
use bcbench_core::{ExactSolution, InteriorScheme, Plugin, SchemeContext, SplitMix64, Vec2};
use bcbench_mps::{Lambda, Mps, MpsParams};
use proptest::prelude::*;

fn scheme(lambda: Lambda) -> Mps {
    Mps::from_params(MpsParams { lambda }).unwrap()
}

/// The weights of `mps` prepared for `ctx`, at `c` with the neighbours `nb`.
fn weights(mps: &Mps, ctx: &SchemeContext, c: Vec2, nb: &[Vec2]) -> Vec<f64> {
    let mut w = Vec::new();
    mps.prepare(ctx).unwrap().laplacian(c, nb, &mut w).unwrap();
    w
}

fn apply(w: &[f64], nb: &[Vec2], c: Vec2, f: impl Fn(Vec2) -> f64) -> f64 {
    w.iter().zip(nb).map(|(w, x)| w * (f(*x) - f(c))).sum()
}

proptest! {
    #![proptest_config(proptest_config(0x4b4f_1996))]

    /// On the full perfect lattice with the lattice λ, Eq. 20 reproduces ∇² of every quadratic
    /// `a0 + a1 x + a2 y + a3 x² + a4 xy + a5 y²` (that is, of 1, x, y, x², xy, y²) to round-off.
    #[test]
    fn exact_for_quadratics_on_the_perfect_lattice(
        a in prop::array::uniform6(-1.0f64..1.0),
        dr in 0.01f64..1.0,
        ratio in prop::sample::select(vec![1.5, 2.1, 3.1, 4.0]),
        cx in 0.0f64..6.3,
        cy in 0.0f64..6.3,
    ) {
        let ctx = SchemeContext { dr, re: ratio * dr };
        let c = Vec2::new(cx, cy);
        let nb: Vec<Vec2> = ctx.lattice_offsets().iter().map(|o| c + o).collect();
        let q = Quadratic(a);
        let f = |x: Vec2| q.value(x);
        let w = weights(&scheme(Lambda::Lattice), &ctx, c, &nb);
        let got = apply(&w, &nb, c, f);
        let exact = q.laplacian(c);
        // Round-off relative to the size of the summed terms Σ|w_j||f_j − f_c|, plus the
        // cancellation error ε·|f| in each difference.
        let fmax = nb.iter().map(|x| f(*x).abs()).fold(f(c).abs(), f64::max);
        let terms: f64 = w.iter().zip(&nb).map(|(w, x)| w.abs() * ((f(*x) - f(c)).abs() + fmax)).sum();
        prop_assert!((got - exact).abs() <= 1e-12 * terms, "{got} vs {exact} (terms {terms})");
    }

    /// On a point-symmetric neighbourhood (pairs ±o at random radii) the weights of a pair are
    /// equal, so linear functions have zero Laplacian to round-off, for either λ.
    #[test]
    fn symmetric_neighbourhoods_cancel_linear_terms(
        seed in any::<u64>(),
        pairs in 1usize..12,
        a in prop::array::uniform3(-1.0f64..1.0),
        local in any::<bool>(),
    ) {
        let ctx = SchemeContext { dr: 0.1, re: 0.21 };
        let mut rng = SplitMix64::new(seed);
        let c = Vec2::new(1.0, 2.0);
        let mut nb = Vec::new();
        for _ in 0..pairs {
            let rho = ctx.re * (0.1 + 0.85 * rng.next_f64());
            let theta = std::f64::consts::TAU * rng.next_f64();
            let o = Vec2::new(rho * theta.cos(), rho * theta.sin());
            nb.push(c + o);
            nb.push(c - o);
        }
        let lambda = if local { Lambda::Local } else { Lambda::Lattice };
        let w = weights(&scheme(lambda), &ctx, c, &nb);
        for p in w.chunks(2) {
            prop_assert!((p[0] - p[1]).abs() <= 1e-12 * p[0].abs());
        }
        let got = apply(&w, &nb, c, |x| a[0] + a[1] * x.x + a[2] * x.y);
        let terms: f64 = w.iter().map(|w| w.abs() * 3.0 * 3.0).sum();
        prop_assert!(got.abs() <= 1e-13 * terms, "{got}");
    }
}

/// On perturbed particles (lattice sites moved within 0.1 dr, as in the paper's Section 3.2)
/// the Laplacian of `x²` is wrong by a finite amount, and refining the same configuration by a
/// factor 10 leaves the relative error unchanged: the operator is inconsistent, which is the
/// known limitation of MPS on irregular particles.
#[test]
fn inconsistent_on_perturbed_particles() {
    let mps = scheme(Lambda::Lattice);
    for seed in 0..20u64 {
        let mut errors = Vec::new();
        for dr in [0.1, 0.01] {
            let ctx = SchemeContext { dr, re: 2.1 * dr };
            let mut rng = SplitMix64::new(seed);
            let c = Vec2::new(0.3, 0.7) + in_disc(&mut rng, 0.1 * dr);
            let nb: Vec<Vec2> = ctx
                .lattice_offsets()
                .iter()
                .map(|o| Vec2::new(0.3, 0.7) + o + in_disc(&mut rng, 0.1 * dr))
                .collect();
            let w = weights(&mps, &ctx, c, &nb);
            let got = apply(&w, &nb, c, |x| (x.x - c.x).powi(2));
            errors.push((got - 2.0).abs() / 2.0);
        }
        // Round-off is ~1e-15 here; the first-order defect is orders of magnitude larger.
        assert!(errors[0] > 1e-6, "seed {seed}: error {}", errors[0]);
        assert!(
            (errors[0] - errors[1]).abs() <= 1e-9 * errors[0],
            "seed {seed}: {errors:?}"
        );
    }
}

/// The local λ does not restore consistency either: it only rescales the weights.
#[test]
fn local_lambda_is_also_inconsistent_on_perturbed_particles() {
    let mps = scheme(Lambda::Local);
    let ctx = SchemeContext { dr: 1.0, re: 2.1 };
    let c = Vec2::zeros();
    let nb = perturbed_offsets(7, ctx.dr, 2.1, 0.1, |_| true);
    let w = weights(&mps, &ctx, c, &nb);
    let got = apply(&w, &nb, c, |x| x.x * x.x - x.y * x.y);
    assert!(got.abs() > 1e-6, "{got}");
}

//! The SPH Laplacian on the regular lattice: exact for linear functions and for `xy` by the
//! lattice's symmetry, and for `x²`, `y²` up to the lattice quadrature error of the kernel,
//! which shrinks as the support holds more particles. The lattice normalisation (README,
//! Eq. S5) removes that error on the perfect lattice: the normalised operator is exact for
//! quadratics there.

use bcbench_core::testing::Quadratic;
use bcbench_core::{ExactSolution, Plugin, SchemeContext, SplitMix64, Vec2};
use bcbench_sph::{Kernel, Normalisation, Sph, SphParams};

/// `Σ_j c_j (f_j − f_c)` on the full lattice neighbourhood of `centre`, with the weights of
/// Eq. S1 as published (`Normalisation::None`) unless `params` says otherwise.
fn apply_with(params: SphParams, ratio: f64, dr: f64, centre: Vec2, f: &dyn ExactSolution) -> f64 {
    let ctx = SchemeContext { dr, re: ratio * dr };
    let scheme = Sph::from_params(params).unwrap();
    let p = scheme.stencil(&ctx).unwrap();
    let nb: Vec<Vec2> = ctx.lattice_offsets().iter().map(|o| centre + o).collect();
    let mut w = Vec::new();
    p.laplacian(centre, &nb, &mut w).unwrap();
    let fc = f.value(centre);
    w.iter().zip(&nb).map(|(c, x)| c * (f.value(*x) - fc)).sum()
}

/// [`apply_with`] for the unnormalised weights.
fn apply(
    kernel: Kernel,
    eta: f64,
    ratio: f64,
    dr: f64,
    centre: Vec2,
    f: &dyn ExactSolution,
) -> f64 {
    let params = SphParams {
        kernel,
        eta,
        normalisation: Normalisation::None,
    };
    apply_with(params, ratio, dr, centre, f)
}

/// The lattice constant `c = L(x²)/2`: 1 for a consistent operator.
fn constant(kernel: Kernel, eta: f64, ratio: f64) -> f64 {
    apply(
        kernel,
        eta,
        ratio,
        1.0,
        Vec2::zeros(),
        &Quadratic([0.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
    ) / 2.0
}

const KERNELS: [Kernel; 3] = [Kernel::WendlandC2, Kernel::CubicSpline, Kernel::Gaussian];

/// By the point symmetry of the lattice, odd monomials cancel exactly, and by its reflection
/// symmetry so does `xy`; `x²` and `y²` give the same constant by the quarter turn. So for any
/// quadratic, `L q = c ∇²q` up to round-off, with one constant `c` per kernel and ratio.
#[test]
fn quadratics_are_reproduced_up_to_one_lattice_constant() {
    let mut rng = SplitMix64::new(1997);
    for kernel in KERNELS {
        let c = constant(kernel, 0.1, 2.1);
        for _ in 0..20 {
            let q = Quadratic::random(&mut rng);
            let dr = 0.01 + rng.next_f64();
            let centre = Vec2::new(6.0 * rng.next_f64(), 6.0 * rng.next_f64());
            let got = apply(kernel, 0.1, 2.1, dr, centre, &q);
            let expected = c * q.laplacian(centre);
            // Round-off of the differences f_j − f_c, each of size ε·max|f|, times Σ c_j
            // (about 4.5/dr² for 12 neighbours).
            let size = q.magnitude(centre) + q.magnitude(centre + Vec2::new(2.1 * dr, 2.1 * dr));
            let tol = 64.0 * f64::EPSILON * size / (dr * dr) + 1e-12 * expected.abs();
            assert!(
                (got - expected).abs() <= tol,
                "{kernel:?}: {got} vs {expected} (tolerance {tol})"
            );
        }
    }
}

/// The constant `c` is a midpoint-type lattice sum of the integral `∫ −2 r W'(r) x²/r² dA = 2`
/// (for `η = 0`); its error shrinks as `h/dr` grows. With the paper's `r_e = 2.1 dr` (12
/// neighbours) the error is a few per cent, which is what the scheme's known inconsistency
/// amounts to on a regular interior lattice.
#[test]
fn the_lattice_constant_tends_to_one_with_the_support() {
    for kernel in KERNELS {
        let errors: Vec<f64> = [2.1, 3.1, 4.1, 6.1]
            .iter()
            .map(|&ratio| (constant(kernel, 0.0, ratio) - 1.0).abs())
            .collect();
        assert!(errors[0] < 0.25, "{kernel:?}: {errors:?}");
        assert!(errors[3] < 0.01, "{kernel:?}: {errors:?}");
        assert!(errors[3] < errors[0], "{kernel:?}: {errors:?}");
    }
    // η > 0 only lowers every weight (the denominator grows): by about η²h²/dr² ≈ 1 %.
    let with = constant(Kernel::WendlandC2, 0.1, 2.1);
    let without = constant(Kernel::WendlandC2, 0.0, 2.1);
    assert!(with < without && without - with < 0.02, "{with} {without}");
}

/// Prints the measured constants (run with `--nocapture`); the README quotes them.
#[test]
fn report_lattice_constants() {
    for kernel in KERNELS {
        for ratio in [2.1, 3.1, 4.1] {
            println!(
                "{kernel:?} r_e = {ratio} dr: c = {:.4} (eta = 0.1 h), {:.4} (eta = 0)",
                constant(kernel, 0.1, ratio),
                constant(kernel, 0.0, ratio)
            );
        }
    }
}

/// With the lattice normalisation (the default) the operator is exact for every quadratic on
/// the perfect lattice, for every kernel and support: the constant `c` of the unnormalised
/// operator is divided out.
#[test]
fn the_normalised_operator_is_exact_for_quadratics_on_the_lattice() {
    let mut rng = SplitMix64::new(1999);
    for kernel in KERNELS {
        for ratio in [2.1, 3.1, 4.1] {
            for _ in 0..10 {
                let q = Quadratic::random(&mut rng);
                let dr = 0.01 + rng.next_f64();
                let centre = Vec2::new(6.0 * rng.next_f64(), 6.0 * rng.next_f64());
                let params = SphParams {
                    kernel,
                    ..SphParams::default()
                };
                let got = apply_with(params, ratio, dr, centre, &q);
                let expected = q.laplacian(centre);
                // Round-off as above, with up to (2·4.1 + 1)² neighbours.
                let size =
                    q.magnitude(centre) + q.magnitude(centre + Vec2::new(ratio * dr, ratio * dr));
                let tol = 256.0 * f64::EPSILON * size / (dr * dr) + 1e-12 * expected.abs();
                assert!(
                    (got - expected).abs() <= tol,
                    "{kernel:?}, r_e = {ratio} dr: {got} vs {expected} (tolerance {tol})"
                );
            }
        }
    }
}

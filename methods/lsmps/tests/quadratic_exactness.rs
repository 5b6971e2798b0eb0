//! The LSMPS type A Laplacian is exact for quadratics on any non-degenerate neighbourhood
//! (regular, perturbed, one-sided), and refuses degenerate ones.

use bcbench_core::testing::Quadratic;
use bcbench_core::{ExactSolution, Plugin, SchemeContext, SplitMix64, StencilError, Vec2};
use bcbench_lsmps::{Lsmps, LsmpsParams};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Lattice offsets within `ratio dr`, kept by `keep`, each moved uniformly within a disc of
/// radius `noise dr`.
fn neighbourhood(
    seed: u64,
    dr: f64,
    ratio: f64,
    noise: f64,
    keep: impl Fn(Vec2) -> bool,
) -> Vec<Vec2> {
    let mut rng = SplitMix64::new(seed);
    SchemeContext { dr, re: ratio * dr }
        .lattice_offsets()
        .into_iter()
        .filter(|o| keep(*o))
        .map(|o| {
            let rho = noise * dr * rng.next_f64().sqrt();
            let theta = std::f64::consts::TAU * rng.next_f64();
            o + Vec2::new(rho * theta.cos(), rho * theta.sin())
        })
        .collect()
}

/// Checks `Σ c_j (f_j − f_0) = ∇²f` to round-off. The forward error of the 5×5 solve is a
/// modest multiple of ε times the condition number `1/rcond` of `M_i`, relative to the size of
/// what is summed: the terms `|c_j| |f_j − f_0|` and the monomials entering each difference
/// `f_j − f_0`. The factor 16 is a margin over the measured worst case.
fn check(
    offsets: &[Vec2],
    centre: Vec2,
    dr: f64,
    ratio: f64,
    q: &Quadratic,
) -> Result<(), TestCaseError> {
    let scheme = Lsmps::from_params(LsmpsParams::default()).unwrap();
    let prepared = scheme
        .stencil(&SchemeContext { dr, re: ratio * dr })
        .unwrap();
    let nb: Vec<Vec2> = offsets.iter().map(|o| centre + o).collect();
    let mut w = Vec::new();
    let rcond = prepared
        .fit(centre, &nb, &mut w)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let f0 = q.value(centre);
    let got: f64 = w.iter().zip(&nb).map(|(c, x)| c * (q.value(*x) - f0)).sum();
    let size: f64 = w
        .iter()
        .zip(&nb)
        .map(|(c, x)| c.abs() * ((q.value(*x) - f0).abs() + q.magnitude(*x) + q.magnitude(centre)))
        .sum();
    let exact = q.laplacian(centre);
    let tol = 16.0 * f64::EPSILON * (1.0 + 1.0 / rcond) * size;
    prop_assert!(
        (got - exact).abs() <= tol,
        "{got} vs {exact}, tolerance {tol}, rcond {rcond:e}"
    );
    Ok(())
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0x2014_0277),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Irregular points: a lattice neighbourhood perturbed by up to 0.3 dr, r_e = 2.1 dr.
    #[test]
    fn exact_on_perturbed_neighbourhoods(
        a in prop::array::uniform6(-1.0f64..1.0),
        seed in any::<u64>(),
        noise in 0.0f64..0.3,
        dr in 0.005f64..1.0,
        cx in 0.0f64..6.3,
        cy in 0.0f64..6.3,
    ) {
        let nb = neighbourhood(seed, dr, 2.1, noise, |_| true);
        check(&nb, Vec2::new(cx, cy), dr, 2.1, &Quadratic(a))?;
    }

    /// Beside a wall: lattice rows `y >= 0` only, perturbed, r_e = 2.1 dr.
    #[test]
    fn exact_on_one_sided_neighbourhoods(
        a in prop::array::uniform6(-1.0f64..1.0),
        seed in any::<u64>(),
        noise in 0.0f64..0.3,
        dr in 0.005f64..1.0,
    ) {
        let nb = neighbourhood(seed, dr, 2.1, noise, |o| o.y >= 0.0);
        check(&nb, Vec2::new(0.3, -1.7), dr, 2.1, &Quadratic(a))?;
    }
}

#[test]
fn exact_on_the_regular_lattice_for_every_monomial() {
    let dr = 0.1;
    let nb = neighbourhood(0, dr, 2.1, 0.0, |_| true);
    assert_eq!(nb.len(), 12);
    for k in 0..6 {
        let mut a = [0.0; 6];
        a[k] = 1.0;
        check(&nb, Vec2::new(0.4, 0.9), dr, 2.1, &Quadratic(a)).unwrap();
    }
}

#[test]
fn four_neighbours_are_too_few_and_collinear_ones_degenerate() {
    let ctx = SchemeContext { dr: 1.0, re: 2.1 };
    let p = Lsmps::from_params(LsmpsParams::default())
        .unwrap()
        .stencil(&ctx)
        .unwrap();
    let c = Vec2::new(1.5, -0.25);
    let mut nb: Vec<Vec2> = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
        .iter()
        .map(|&(x, y)| c + Vec2::new(x, y))
        .collect();
    nb.push(c + Vec2::new(2.5, 0.0));
    let mut w = Vec::new();
    let err = p.fit(c, &nb, &mut w).unwrap_err();
    assert!(
        matches!(
            err,
            StencilError::TooFewNeighbours {
                got: 4,
                needed: 5,
                ..
            }
        ),
        "{err:?}"
    );
    let line: Vec<Vec2> = [-2.0, -1.5, -1.0, -0.5, 0.5, 1.0, 1.5, 2.0]
        .iter()
        .map(|t| c + Vec2::new(0.6, 0.8) * *t)
        .collect();
    let err = p.fit(c, &line, &mut w).unwrap_err();
    assert!(matches!(err, StencilError::Degenerate { .. }), "{err:?}");
    let err = p.fit(c, &[c; 6], &mut w).unwrap_err();
    assert!(err.to_string().contains("coincides"), "{err}");
}

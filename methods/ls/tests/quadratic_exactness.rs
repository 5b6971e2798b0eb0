//! The least-squares Laplacian (Eq. 10–17) is exact for quadratics on any non-degenerate
//! neighbourhood, and refuses degenerate ones.

use bcbench_core::testing::{
    Quadratic, check_quadratic_exactness, check_taylor_refusals, exactness_cases,
    perturbed_offsets, proptest_config,
};
use bcbench_core::{InteriorScheme, Plugin, SchemeContext, StencilError, Vec2};
use bcbench_ls::{LeastSquares, LeastSquaresParams, laplacian};
use proptest::prelude::*;

fn scheme() -> LeastSquares {
    LeastSquares::from_params(LeastSquaresParams::default()).unwrap()
}

/// Why the default scheme, prepared for `dr = 1`, `r_e = 2.1`, refuses the neighbourhood.
fn refusal(centre: Vec2, nb: &[Vec2]) -> StencilError {
    let mut w = Vec::new();
    scheme()
        .prepare(&SchemeContext { dr: 1.0, re: 2.1 })
        .unwrap()
        .laplacian(centre, nb, &mut w)
        .unwrap_err()
}

/// Which part of the lattice neighbourhood is populated.
#[derive(Debug, Clone, Copy)]
enum Region {
    /// All around the centre.
    Full,
    /// Only the half-plane `y >= 0`, the centre on the wall line.
    HalfPlane,
    /// Lattice rows `y >= 0` only, perturbed freely: a first fluid row beside a wall at
    /// `y = −0.5 dr`.
    FirstRow,
    /// Only the quadrant `x, y >= 0`, the centre in the corner.
    Quadrant,
}

/// The lattice sites of `region` within `ratio dr` of the centre, each moved uniformly within
/// a disc of radius `noise dr` (and folded back into the half-plane or quadrant by reflection),
/// as offsets from the centre. Points pushed beyond the support are kept: the scheme must give
/// them zero weight.
fn perturbed(seed: u64, dr: f64, ratio: f64, noise: f64, region: Region) -> Vec<Vec2> {
    let keep = |o: Vec2| match region {
        Region::Full => true,
        Region::HalfPlane | Region::FirstRow => o.y >= 0.0,
        Region::Quadrant => o.x >= 0.0 && o.y >= 0.0,
    };
    perturbed_offsets(seed, dr, ratio, noise, keep)
        .into_iter()
        .map(|p| match region {
            Region::HalfPlane => Vec2::new(p.x, p.y.abs()),
            Region::Quadrant => p.abs(),
            Region::Full | Region::FirstRow => p,
        })
        .collect()
}

/// Checks `Σ c_j (f_j − f_0) = ∇²f` to round-off. The forward error of the 5×5 solve is a
/// modest multiple of ε times the condition number `κ = 1/rcond` of the fit, relative to the
/// size of what is summed: the terms `|c_j| |f_j − f_0|`, and the magnitudes of the monomials
/// entering each computed difference `f_j − f_0`. The factor 16 is a margin over the measured
/// worst case (about 1, plus 0.02 κ on near-degenerate one-sided stencils).
fn check(
    offsets: &[Vec2],
    centre: Vec2,
    dr: f64,
    ratio: f64,
    q: &Quadratic,
) -> Result<(), TestCaseError> {
    let params = LeastSquaresParams::default();
    let fit = |nb: &[Vec2], w: &mut Vec<f64>| laplacian(&params, centre, nb, ratio * dr, w);
    check_quadratic_exactness(offsets, centre, q, fit).map_err(TestCaseError::fail)
}

proptest! {
    #![proptest_config(proptest_config(0x15_2012))]

    /// Interior: a perturbed lattice neighbourhood, noise up to 0.3 dr, r_e = 2.1 dr.
    #[test]
    fn exact_on_perturbed_lattice_neighbourhoods(c in exactness_cases()) {
        let nb = perturbed(c.seed, c.dr, 2.1, c.noise, Region::Full);
        check(&nb, c.centre, c.dr, 2.1, &c.q)?;
    }

    /// Near a wall: only one side populated, r_e = 2.1 dr, noise up to 0.3 dr.
    #[test]
    fn exact_on_one_sided_neighbourhoods(c in exactness_cases(), first_row in any::<bool>()) {
        let region = if first_row { Region::FirstRow } else { Region::HalfPlane };
        let nb = perturbed(c.seed, c.dr, 2.1, c.noise, region);
        check(&nb, c.centre, c.dr, 2.1, &c.q)?;
    }

    /// In a right-angled corner: only the quadrant `x, y >= 0`, with the larger support
    /// r_e = 3.1 dr that such a neighbourhood needs to hold enough points.
    #[test]
    fn exact_on_corner_neighbourhoods(c in exactness_cases()) {
        let nb = perturbed(c.seed, c.dr, 3.1, c.noise, Region::Quadrant);
        check(&nb, Vec2::new(1.0, -2.0), c.dr, 3.1, &c.q)?;
    }
}

#[test]
fn exact_on_the_perfect_lattice_for_the_monomials() {
    let dr = 0.1;
    let nb = perturbed(0, dr, 2.1, 0.0, Region::Full);
    assert_eq!(nb.len(), 12);
    for q in Quadratic::monomials() {
        check(&nb, Vec2::new(0.4, 0.9), dr, 2.1, &q).unwrap();
    }
}

/// Too few, collinear and coincident neighbours are refused.
#[test]
fn degenerate_neighbourhoods_are_refused() {
    check_taylor_refusals(|c, nb, w| {
        scheme()
            .prepare(&SchemeContext { dr: 1.0, re: 2.1 })
            .unwrap()
            .laplacian(c, nb, w)
    });
}

/// Points on a circle through the centre satisfy `x² + y² − 2ρx = 0`, a combination of the
/// fitted monomials, so the fit cannot separate `f_xx + f_yy` from `f_x`.
#[test]
fn neighbours_on_a_conic_through_the_centre_are_degenerate() {
    let rho = 0.9;
    let nb: Vec<Vec2> = (1..8)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / 8.0;
            Vec2::new(rho * (1.0 - t.cos()), rho * t.sin())
        })
        .collect();
    let err = refusal(Vec2::zeros(), &nb);
    assert!(matches!(err, StencilError::Degenerate { .. }), "{err:?}");
}

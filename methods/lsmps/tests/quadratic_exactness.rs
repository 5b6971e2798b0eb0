//! The LSMPS type A Laplacian is exact for quadratics on any non-degenerate neighbourhood
//! (regular, perturbed, one-sided), and refuses degenerate ones.

use bcbench_core::testing::{
    Quadratic, check_quadratic_exactness, check_taylor_refusals, exactness_cases,
    perturbed_offsets, proptest_config,
};
use bcbench_core::{Plugin, SchemeContext, Vec2};
use bcbench_lsmps::{Lsmps, LsmpsParams};
use proptest::prelude::*;

/// Checks `Σ c_j (f_j − f_0) = ∇²f` to round-off, relative to the condition number `1/rcond`
/// of `M_i` ([`check_quadratic_exactness`]).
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
    let fit = |nb: &[Vec2], w: &mut Vec<f64>| prepared.fit(centre, nb, w);
    check_quadratic_exactness(offsets, centre, q, fit).map_err(TestCaseError::fail)
}

proptest! {
    #![proptest_config(proptest_config(0x2014_0277))]

    /// Irregular points: a lattice neighbourhood perturbed by up to 0.3 dr, r_e = 2.1 dr.
    #[test]
    fn exact_on_perturbed_neighbourhoods(c in exactness_cases()) {
        let nb = perturbed_offsets(c.seed, c.dr, 2.1, c.noise, |_| true);
        check(&nb, c.centre, c.dr, 2.1, &c.q)?;
    }

    /// Beside a wall: lattice rows `y >= 0` only, perturbed, r_e = 2.1 dr.
    #[test]
    fn exact_on_one_sided_neighbourhoods(c in exactness_cases()) {
        let nb = perturbed_offsets(c.seed, c.dr, 2.1, c.noise, |o| o.y >= 0.0);
        check(&nb, Vec2::new(0.3, -1.7), c.dr, 2.1, &c.q)?;
    }
}

#[test]
fn exact_on_the_regular_lattice_for_every_monomial() {
    let dr = 0.1;
    let nb = perturbed_offsets(0, dr, 2.1, 0.0, |_| true);
    assert_eq!(nb.len(), 12);
    for q in Quadratic::monomials() {
        check(&nb, Vec2::new(0.4, 0.9), dr, 2.1, &q).unwrap();
    }
}

/// Too few, collinear and coincident neighbours are refused.
#[test]
fn degenerate_neighbourhoods_are_refused() {
    let ctx = SchemeContext { dr: 1.0, re: 2.1 };
    let p = Lsmps::from_params(LsmpsParams::default())
        .unwrap()
        .stencil(&ctx)
        .unwrap();
    check_taylor_refusals(|c, nb, w| p.fit(c, nb, w));
}

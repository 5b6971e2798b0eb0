//! End-to-end checks of `ghost` with the MPS and LS interiors: consistency, convergence on
//! the paper's shapes, Dirichlet walls, parameters.

use bcbench_core::testing::WallStudy;
use bcbench_ghost::{FixedGhost, FixedGhostParams};
use bcbench_ls::LeastSquares;
use bcbench_mps::Mps;

/// `ghost` against the MPS and LS interiors on the grids n = 41, 81, 161: the paper's grids
/// refined once. At the tuned support (1.45 r_e, a kernel radius of 3.05 dr) the fit at a
/// mirror point reaches three spacings into the fluid, a sixth of the box at n = 21, and the
/// order over n = 21, 41, 81 is still pre-asymptotic: on the vertex-centred box with non-zero
/// Neumann data the local L2 orders are 0.52, 0.78, 0.90, 0.95 over n = 21 … 321 (MPS; LS
/// alike), rising to the first order of the argument in `bcbench_wall_sites::testing`. The
/// bands are the same as for every treatment with O(dr²) wall values.
fn study() -> WallStudy<FixedGhost> {
    let mut study = WallStudy::defaults()
        .interior::<Mps>()
        .interior::<LeastSquares>();
    study.grids = vec![41, 81, 161];
    study
}

// The claims and their arguments: `bcbench_wall_sites::testing`.
bcbench_wall_sites::mirror_site_tests!(study(), FixedGhostParams);

/// A random convex pentagon of the generator study (`experiments/generator.toml`, seed 60)
/// at dr = 2π/96 and one lattice offset: a mirror point near its 25° corner has one fluid
/// particle in its kernel, whose singular 3 × 3 system the closed-form inverse turned into
/// weights summing to −4.2; the rows reading that ghost no longer annihilated constants, the
/// pure-Neumann system lost its border and LU failed. Too few neighbours, or weights that do
/// not sum to 1, now fall back to the Shepard value, and the case solves on its border.
#[test]
fn a_mirror_point_with_one_neighbour_keeps_the_pure_neumann_border() {
    use bcbench_core::testing::Case;
    use bcbench_core::{ConditionKind, Expression, Plugin, RandomShape};
    use std::sync::Arc;
    let domain = RandomShape {
        seed: 60,
        vertices: 5,
        min_angle: 25.0,
        min_gap: 0.6,
        arcs: 0,
        convex: true,
    }
    .generate()
    .expect("the generator draws it");
    let solution = Arc::new(Expression::parse("exp(x/3)*sin(y/2) + x^2/7").expect("valid"));
    let case = Case::new(domain, solution, &[ConditionKind::Neumann])
        .spacing(std::f64::consts::TAU / 96.0)
        .offset([0.5480150059233511, 0.19695568629777827]);
    let ghost = FixedGhost::from_params(FixedGhostParams::default()).expect("defaults");
    let ls = LeastSquares::from_params(Default::default()).expect("defaults");
    let out = case.run(&ghost, &ls).expect("solves");
    assert!(out.multiplier.is_some(), "solved without its border");
    assert!(out.l2.is_finite(), "{}", out.l2);
}

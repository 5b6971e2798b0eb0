//! With exact ghosts on the full lattice, both interior Laplacians reproduce a cubic to
//! round-off: on a complete lattice stencil the odd Taylor terms (the gradient and the whole
//! cubic part) cancel by the stencil's point symmetry, and the quadratic part is reproduced,
//! so the discrete Laplacian of a cubic is its exact Laplacian at the centre. This test is
//! the proof, for MPS and least squares, on the paper's three shapes, both layouts and with
//! Neumann and Dirichlet data (which the exact treatment does not use).

use std::sync::Arc;

use bcbench_core::testing::{Case, Cubic, paper_shapes};
use bcbench_core::{ConditionKind, InteriorScheme, Layout, Plugin, SplitMix64};
use bcbench_exact::Exact;
use bcbench_ls::LeastSquares;
use bcbench_mps::Mps;

/// The solve is exact up to round-off amplified by the condition number of the system,
/// O(n²) ≈ 1e3 here, times the unit round-off: far below 1e-10.
const TOLERANCE: f64 = 1e-10;

#[test]
fn exact_ghosts_reproduce_a_cubic_with_both_interiors() {
    let mps = Mps::from_params(Default::default()).unwrap();
    let ls = LeastSquares::from_params(Default::default()).unwrap();
    let interiors: [(&str, &dyn InteriorScheme); 2] = [("mps", &mps), ("ls", &ls)];
    let cubic = Cubic::random(&mut SplitMix64::new(11));
    for (shape, domain) in paper_shapes() {
        for bc in [ConditionKind::Neumann, ConditionKind::Dirichlet] {
            for layout in Layout::ALL {
                for (name, interior) in interiors {
                    let case = Case::new(domain.clone(), Arc::new(cubic), &[bc])
                        .nodes(31)
                        .layout(layout);
                    let out = case.run(&Exact::default(), interior).unwrap();
                    assert!(
                        out.l2 < TOLERANCE && out.linf < TOLERANCE,
                        "{shape}, {bc:?}, {layout:?}, {name}: L2 {:e}, Linf {:e}",
                        out.l2,
                        out.linf
                    );
                    assert!(out.diagnostic("exact_ghosts").unwrap() > 0.0);
                    // The ghosts fix the level: no border even for pure Neumann data.
                    assert_eq!(out.multiplier, None);
                }
            }
        }
    }
}

#[test]
fn the_exact_floor_of_a_quartic_is_the_interior_truncation_error() {
    // A quartic is not reproduced: the error is the interior scheme's, second order.
    let mps = Mps::from_params(Default::default()).unwrap();
    let quartic = bcbench_core::Expression::parse("x^4/50 - x^2*y^2/30 + y^3/7").unwrap();
    let case = Case::new(
        bcbench_core::testing::paper_box(),
        Arc::new(quartic),
        &[ConditionKind::Dirichlet],
    );
    let s = bcbench_core::testing::Series::run(
        "quartic",
        &case,
        &[21, 41, 81],
        &Exact::default(),
        &mps,
    );
    bcbench_core::assert_order!(s.dr(), s.l2(), 1.9..=2.2, "exact floor, MPS");
}

#[test]
fn depth_out_of_range_is_a_parameter_error() {
    for bad in [0.5, 3.5, f64::NAN] {
        assert!(Exact::from_params(bcbench_exact::ExactParams { depth: bad }).is_err());
    }
}

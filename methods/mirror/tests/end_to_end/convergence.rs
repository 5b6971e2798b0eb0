//! Convergence on the paper's Taylor–Green case (Section 3): `r_e = 2.1 dr`, regular
//! particles, `n = 21, 41, 81` nodes across, and 161 for the first-order MPS studies.
//!
//! Order bands, from the truncation error of each pairing:
//! - MPS + mirror, Neumann: the empty wall row leaves an O(1) defect `∝ ∂²p/∂n²` in the first
//!   rows (the `∝ ∂p/∂n / dr` part vanishes because the Taylor–Green data are zero on these
//!   walls), which costs one order: first order.
//! - MPS + mirror, Dirichlet: the same hole makes the first row a penalty-type condition whose
//!   error is `∝ dr ∂p/∂n`; the Taylor–Green field has `∂p/∂n = 0` on the box, which leaves
//!   second order.
//! - LS + mirror, Neumann: consistent rows everywhere: second order.

use std::sync::Arc;

use bcbench_core::testing::{Case, Series, paper_box, paper_triangle};
use bcbench_core::{ConditionKind, Domain, InteriorScheme, TaylorGreen, assert_order};

use crate::support::{ls, mirror, mps};

const GRIDS: [usize; 3] = [21, 41, 81];
const FINER_GRIDS: [usize; 4] = [21, 41, 81, 161];

fn study(
    name: &str,
    domain: Domain,
    bc: ConditionKind,
    ns: &[usize],
    interior: &dyn InteriorScheme,
) -> Series {
    let case = Case::new(domain, Arc::new(TaylorGreen::default()), &[bc]);
    let s = Series::run(name, &case, ns, &mirror(), interior);
    assert!(s.l2_decreases(), "{name}: the L2 error does not decrease");
    s
}

/// A named shape.
type Shape = (&'static str, fn() -> Domain);

/// The paper's box and triangle.
const SHAPES: [Shape; 2] = [("box", paper_box), ("triangle", paper_triangle)];

#[test]
fn mps_neumann_is_first_order_on_the_box_and_the_triangle() {
    for (name, domain) in SHAPES {
        let label = format!("MPS {name} Neumann");
        let s = study(&label, domain(), ConditionKind::Neumann, &GRIDS, &mps());
        assert_order!(s.dr(), s.l2(), 0.9..=1.2, "{label} L2");
        assert_order!(s.dr(), s.linf(), 0.7..=1.2, "{label} L∞");
    }
}

/// Asserts that `interior` with the mirror treatment converges at second order in L2 on
/// `domain` with condition `bc`, on [`GRIDS`].
#[track_caller]
fn assert_second_order(
    name: &str,
    domain: Domain,
    bc: ConditionKind,
    interior: &dyn InteriorScheme,
) {
    let s = study(name, domain, bc, &GRIDS, interior);
    assert_order!(s.dr(), s.l2(), 1.8..=2.3, "{name} L2");
}

#[test]
fn mps_box_dirichlet_converges_at_second_order() {
    assert_second_order(
        "MPS box Dirichlet",
        paper_box(),
        ConditionKind::Dirichlet,
        &mps(),
    );
}

#[test]
fn ls_triangle_neumann_is_second_order() {
    assert_second_order(
        "LS triangle Neumann",
        paper_triangle(),
        ConditionKind::Neumann,
        &ls(),
    );
}

#[test]
fn mps_neumann_is_first_order_on_finer_grids() {
    for (name, domain) in SHAPES {
        let s = study(name, domain(), ConditionKind::Neumann, &FINER_GRIDS, &mps());
        assert_order!(s.dr(), s.l2(), 0.95..=1.1, "{name} L2");
    }
}

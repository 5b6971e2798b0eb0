//! Mirror particles on their natural layout: the cell-centred lattice, whose lattice-aligned
//! walls lie half a spacing outside the first row. The images of the first rows then land on
//! the lattice continued across the wall, every near-wall stencil is a complete lattice
//! stencil, and both interiors keep their second order: the O(1) defect of the empty wall
//! row of the vertex-centred layout is gone.

use std::sync::Arc;

use bcbench_core::testing::{Case, Cubic, Series, paper_box};
use bcbench_core::{
    BoundaryTreatment, ConditionKind, InteriorScheme, Layout, SplitMix64, TaylorGreen, assert_order,
};

use crate::support::{ls, mirror, mps};

const GRIDS: [usize; 4] = [21, 41, 81, 161];

fn study(name: &str, bc: ConditionKind, interior: &dyn InteriorScheme) -> Series {
    let case =
        Case::new(paper_box(), Arc::new(TaylorGreen::default()), &[bc]).layout(Layout::CellCentred);
    let s = Series::run(name, &case, &GRIDS, &mirror(), interior);
    assert!(s.l2_decreases(), "{name}: the L2 error does not decrease");
    s
}

#[test]
fn mirror_declares_the_cell_centred_layout_natural() {
    assert_eq!(mirror().capabilities().natural_layout, Layout::CellCentred);
}

#[test]
fn mps_and_ls_are_second_order_on_the_cell_centred_box() {
    for bc in [ConditionKind::Neumann, ConditionKind::Dirichlet] {
        for (name, interior) in [("MPS", &mps() as &dyn InteriorScheme), ("LS", &ls())] {
            let s = study(&format!("{name} cell-centred box {bc:?}"), bc, interior);
            assert_order!(s.dr(), s.l2(), 1.8..=2.2, "{} L2", s.label);
        }
    }
}

#[test]
fn cubic_wall_error_is_second_order_with_mps_on_the_cell_centred_box() {
    // A cubic is reproduced by the interior on the lattice, so the error is the wall's own:
    // the Neumann image value p_i + 2 s q misses the odd cubic term, O(s³) per image.
    let cubic = Cubic::random(&mut SplitMix64::new(5));
    let case = Case::new(paper_box(), Arc::new(cubic), &[ConditionKind::Neumann])
        .layout(Layout::CellCentred);
    let s = Series::run(
        "MPS cell-centred cubic",
        &case,
        &GRIDS[..3],
        &mirror(),
        &mps(),
    );
    assert_order!(s.dr(), s.l2(), 1.8..=2.2, "{} L2", s.label);
}

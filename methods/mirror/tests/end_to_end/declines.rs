//! When mirror particles decline a case, and when they do not.
//!
//! Two measured conditions (the crate's `consistency` module): the first row must lie within
//! `r_e / 2` of every stretch of wall, so that images enter the supports and carry the wall
//! condition; and next to images that lie off the lattice the interior scheme must be
//! first-order consistent. Both are decided from the case itself, never from a list of
//! shapes or schemes.

use std::sync::Arc;

use ConditionKind::Neumann;
use bcbench_core::testing::{Case, paper_box, paper_quarter_disc, paper_triangle};
use bcbench_core::{ConditionKind, Domain, Error, InteriorScheme, Layout, TaylorGreen};

use crate::support::{ls, mirror, mps};

/// The Taylor-Green pressure with its Neumann data, 21 nodes across.
fn case(domain: Domain) -> Case {
    Case::new(domain, Arc::new(TaylorGreen::default()), &[Neumann]).nodes(21)
}

/// Asserts that `case` is declined with a message that contains `why`.
#[track_caller]
fn assert_declined(case: &Case, interior: &dyn InteriorScheme, why: &str) {
    match case.run(&mirror(), interior) {
        Err(e @ Error::Unsupported { .. }) => assert!(e.to_string().contains(why), "{e}"),
        Err(e) => panic!("expected a decline saying `{why}`, got the error {e}"),
        Ok(o) => panic!("expected a decline saying `{why}`, got L2 {:e}", o.l2),
    }
}

/// Asserts that `case` solves to a finite error.
#[track_caller]
fn assert_solved(case: &Case, interior: &dyn InteriorScheme) {
    let out = case.run(&mirror(), interior).unwrap();
    assert!(out.l2.is_finite());
}

#[test]
fn mps_is_declined_next_to_the_arc_and_ls_is_not() {
    for layout in Layout::ALL {
        let qd = case(paper_quarter_disc()).layout(layout);
        assert_declined(&qd, &mps(), "off the lattice");
        assert_solved(&qd, &ls());
    }
}

#[test]
fn images_on_the_lattice_keep_mps() {
    // Across the box's walls and the triangle's legs and hypotenuse the images of a lattice
    // are lattice sites, on either layout.
    for domain in [paper_box(), paper_triangle()] {
        for layout in Layout::ALL {
            assert_solved(&case(domain.clone()).layout(layout), &mps());
        }
    }
}

#[test]
fn perturbed_particles_are_not_tested_for_consistency() {
    // The fluid is off the lattice everywhere: MPS's inconsistency is then the study's.
    assert_solved(&case(paper_quarter_disc()).noise(0.1, 3), &mps());
}

#[test]
fn a_first_row_deeper_than_half_the_support_is_declined() {
    // A box shifted by (0.2, 0.3) dr: the sites at 0.2 dr and 0.3 dr are cleared, the first
    // rows sit at 1.2 dr and 1.3 dr, and their images 2.4 dr and 2.6 dr away lie outside
    // r_e = 2.1 dr. Without the decline the wall condition never enters the system (LS: a
    // singular matrix).
    for interior in [&ls() as &dyn InteriorScheme, &mps()] {
        assert_declined(&case(paper_box()).offset([0.2, 0.3]), interior, "first row");
    }
    // Shifted by half a spacing both ways, the box is the cell-centred one.
    for interior in [&ls() as &dyn InteriorScheme, &mps()] {
        assert_solved(&case(paper_box()).offset([0.5, 0.5]), interior);
    }
}

/// The corner study's 45° wedge (bisector along the lattice diagonal, so both walls are
/// oblique and every image lies off the lattice) at dr = 2π/16 and the lattice offset
/// (0.633, 0.130): the images leave a support near the tip with four points within `r_e`,
/// fewer than least squares needs. The pairing is declined with the scheme's reason, before
/// the assembly would fail on the same support.
#[test]
fn ls_is_declined_where_the_images_leave_a_support_too_few_points() {
    use std::f64::consts::TAU;
    let wedge = bcbench_core::testing::diagonal_wedge(45.0);
    let case = Case::new(
        wedge,
        Arc::new(bcbench_core::Expression::parse("exp(x/3)*sin(y/2) + x^2/7").unwrap()),
        &[Neumann],
    )
    .spacing(TAU / 16.0)
    .offset([0.6329460844724781, 0.13018955575838242]);
    assert_declined(&case, &ls(), "cannot build its stencil");
}

/// The same refusal on perturbed particles (0.1 dr of noise), where the first moments are
/// not judged but the stencils still are: a 25° wedge off the lattice, both seeds of the
/// check at n = 21.
#[test]
fn ls_is_declined_where_the_images_leave_a_support_too_few_points_on_noisy_particles() {
    let wedge = bcbench_core::testing::polygon(&[(0.3, 0.4), (6.1, 1.2), (0.9, 3.3)]);
    for seed in [11, 12] {
        let case = Case::new(
            wedge.clone(),
            Arc::new(
                bcbench_core::Expression::parse("exp(0.25*x - 0.3*y) + sin(0.6*x + 0.5*y + 0.2)")
                    .unwrap(),
            ),
            &[Neumann],
        )
        .nodes(21)
        .offset([0.37, 0.61])
        .noise(0.1, seed);
        assert_declined(&case, &ls(), "cannot build its stencil");
    }
}

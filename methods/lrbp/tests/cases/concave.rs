//! A concave (reflex) corner: the L-shape `[0,6]² \ [3,6]²`. Balance regions near the
//! reflex vertex are not star-shaped from their centres; the exact cut of `B ∩ Ω` must
//! still give second order, for Neumann, Dirichlet and mixed data.
//!
//! The arms are 3 wide: at n = 21 the background band (about 3.6 dr) fills a third of an
//! arm. Neumann and mixed data are asymptotic from n = 21 on; pure Dirichlet data only from
//! n = 41 (orders 1.51, 1.91, 1.99, 2.00 from n = 21 to 321), so the sweep over every
//! condition and scheme starts at 41.

use bcbench_core::testing::{l_shape, polygon};
use bcbench_core::{ConditionKind, InteriorScheme};

use crate::mixed::{NS, SECOND_ORDER, failures, sweep};
use crate::support;

/// Sweeps `(label, conditions, least squares?)` cases over the grids `ns`.
fn l_shape_sweeps(cases: &[(&str, Vec<ConditionKind>, bool)], ns: &[usize]) {
    let d = l_shape(3.0);
    let (mps, ls) = (support::mps(), support::ls());
    let mut results = Vec::new();
    for (label, kinds, least_squares) in cases {
        let (scheme, interior): (&str, &dyn InteriorScheme) = if *least_squares {
            ("LS", &ls)
        } else {
            ("MPS", &mps)
        };
        let name = format!("L-shape {label} {scheme}");
        results.push(sweep(&name, &d, kinds, interior, ns));
    }
    let bad = failures(&results);
    assert!(bad.is_empty(), "orders outside {SECOND_ORDER:?}: {bad:?}");
}

// Mixed: the reflex vertex joins a Dirichlet and a Neumann piece.
const MIXED: [ConditionKind; 6] = {
    use ConditionKind::{Dirichlet as D, Neumann as N};
    [N, D, D, N, N, D]
};

#[test]
fn l_shape_neumann_and_mixed_second_order() {
    l_shape_sweeps(
        &[
            ("Neumann", vec![ConditionKind::Neumann], false),
            ("mixed", MIXED.to_vec(), true),
        ],
        &NS,
    );
}

#[test]
fn l_shape_all_conditions_and_schemes_second_order() {
    use ConditionKind::{Dirichlet as D, Neumann as N};
    let mut cases = Vec::new();
    for least_squares in [false, true] {
        cases.push(("Neumann", vec![N], least_squares));
        cases.push(("Dirichlet", vec![D], least_squares));
        cases.push(("mixed", MIXED.to_vec(), least_squares));
    }
    l_shape_sweeps(&cases, &[41, 81, 161]);
}

#[test]
fn l_shape_off_lattice_reflex_corner() {
    // A reflex vertex that is no lattice node: (3.1, 2.9).
    use ConditionKind::Neumann as N;
    let d = polygon(&[
        (0.0, 0.0),
        (6.0, 0.0),
        (6.0, 2.9),
        (3.1, 2.9),
        (3.1, 6.0),
        (0.0, 6.0),
    ]);
    let results = vec![sweep(
        "offset L-shape Neumann LS",
        &d,
        &[N],
        &support::ls(),
        &NS,
    )];
    let bad = failures(&results);
    assert!(bad.is_empty(), "orders outside {SECOND_ORDER:?}: {bad:?}");
}

#[test]
fn a_node_just_inside_next_to_a_reflex_vertex_does_not_spoil_the_solution() {
    // The battery's pentagon, n = 41, the lattice shifted by [0.5437…, 0.7482…] (the 19th
    // offset of `experiments/placement.toml`): a background node lies inside Ω, 0.46 h from
    // a wall and 0.49 h from the reflex vertex (π, 3.6). As a G node its own weight in its
    // row was 7 % of the row's largest, and the L2 error 9.8e-3, 22 times the median over
    // the 20 offsets (4.4e-4). As a D node the error is that of the other offsets.
    use bcbench_core::testing::{Case, notched_pentagon};
    use bcbench_core::{Expression, Plugin, SplitMix64};
    let mut rng = SplitMix64::new(1);
    let mut offset = [0.0; 2];
    for _ in 0..19 {
        offset = [rng.next_f64(), rng.next_f64()];
    }
    let solution =
        std::sync::Arc::new(Expression::parse("exp(x/3)*sin(y/2) + x^2/7").expect("valid"));
    let lrbp = bcbench_lrbp::Lrbp::from_params(Default::default()).expect("defaults");
    let case = |o: [f64; 2]| {
        Case::new(
            notched_pentagon(),
            solution.clone(),
            &[ConditionKind::Neumann],
        )
        .nodes(41)
        .offset(o)
        .run(&lrbp, &support::mps())
        .expect("solves")
        .l2
    };
    let (shifted, unshifted) = (case(offset), case([0.0, 0.0]));
    assert!(
        shifted < 2.0 * unshifted,
        "offset {offset:?}: L2 {shifted:.3e}, unshifted {unshifted:.3e}"
    );
}

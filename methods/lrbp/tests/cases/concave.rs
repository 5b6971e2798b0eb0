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

//! Every boundary × interior pair on the paper's three shapes, on both lattice layouts: the
//! global L2 order of the Taylor–Green pressure under its exact Neumann data, n = 21 to 81
//! (`experiments/treatments.toml`, regular particles).
//!
//! The band comes from the order of the treatments: the first-order ones (`adami`, `ghost`,
//! `mdbc`, `vpm`, `mirror` and `example-ghost` with a positive-weight scheme) converge at
//! order 1, so every pair must reach 0.8, the conformance battery's band; `lrbp` is exact for
//! quadratics with every registered scheme (its patch test), and `exact` leaves every scheme
//! its full lattice support with exact wall values, so their pairs must reach 1.8. A
//! pair may instead decline a shape, with the reason the treatment gives (its declared
//! capabilities or what it measures on the case), as listed below and explained in the
//! plugin's README; a listed decline that no longer happens fails this test, so that the list
//! is revisited.

use std::collections::BTreeMap;
use std::path::Path;

use bcbench_core::Layout;
use bcbench_harness::{Manifest, Pair, RunOptions, Status, all_pairs, run_cases};

use crate::common::registry;

/// The shapes of the done-when: the paper's box, triangle and quarter disc.
const SHAPES: [&str; 3] = ["box", "triangle", "quarter-disc"];

/// Pairs that decline a shape (boundary, interiors, shape; no interiors: with every one), with
/// the reason the treatment gives.
const DECLINED: [(&str, &[&str], &str); 2] = [
    // `example-ghost` copies the particle's value (dp/dn = 0 only); the arc's data are not zero.
    ("example-ghost", &[], "quarter-disc"),
    // The images across the arc lie off the lattice, where the distance-only weights of MPS
    // and SPH are not first-order consistent (methods/mirror/README.md, "Declined cases").
    ("mirror", &["mps", "sph"], "quarter-disc"),
];

/// Whether (boundary, interior, shape) is listed in [`DECLINED`].
fn declined(boundary: &str, interior: &str, shape: &str) -> bool {
    DECLINED
        .iter()
        .any(|&(b, i, s)| b == boundary && s == shape && (i.is_empty() || i.contains(&interior)))
}

#[test]
fn every_pair_converges_on_the_three_shapes_or_declines_with_a_reason() {
    let registry = registry();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/treatments.toml");
    let text = std::fs::read_to_string(&path).expect("the treatment study");
    let manifest = Manifest::parse(&path, &text, &registry).expect("a valid manifest");
    let cases: Vec<_> = manifest
        .cases()
        .into_iter()
        .filter(|c| SHAPES.contains(&c.problem.name.as_str()))
        // Each pair at its defaults (the default label `interior-boundary`); variants such
        // as `mps-lrbp (paper)` are judged by their own studies.
        .filter(|c| c.method.label == format!("{}-{}", c.method.interior, c.method.boundary))
        .collect();
    let records: Vec<_> = run_cases(&cases, &registry, &RunOptions::default())
        .into_iter()
        .map(|(r, _)| r)
        .collect();

    // The study covers every registered pair.
    let mut pairs: Vec<Pair> = records
        .iter()
        .map(|r| Pair::new(&r.boundary, &r.interior))
        .collect();
    pairs.sort();
    pairs.dedup();
    assert_eq!(
        pairs,
        all_pairs(&registry),
        "treatments.toml lists every pair"
    );

    // (boundary, interior, shape, layout) -> (status, order of the finest run, reason).
    let mut found = BTreeMap::new();
    for r in &records {
        assert_ne!(
            r.status,
            Status::Failed,
            "{}/{} on {} at n = {:?}: {}",
            r.boundary,
            r.interior,
            r.problem,
            r.n,
            r.message
        );
        if r.n == Some(81) || r.status == Status::Skipped {
            let key = (
                r.boundary.clone(),
                r.interior.clone(),
                r.problem.clone(),
                r.layout.clone(),
            );
            found.insert(key, (r.status, r.order_l2, r.message.clone()));
        }
    }
    let mut report = Vec::new();
    for ((b, i, shape, layout), (status, order, message)) in &found {
        let declined = declined(b, i, shape);
        match status {
            Status::Skipped => {
                assert!(declined, "{b}/{i} declines {shape} unexpectedly: {message}");
                assert!(
                    !message.is_empty(),
                    "{b}/{i} declines {shape} without a reason"
                );
                report.push(format!("{b}/{i} {shape} {layout}: declined ({message})"));
            }
            _ => {
                assert!(!declined, "{b}/{i} no longer declines {shape}");
                let order = order.expect("a series of three grids has an order");
                let band = if b == "lrbp" || b == "exact" {
                    1.8
                } else {
                    0.8
                };
                assert!(
                    order >= band,
                    "{b}/{i} on {shape} ({layout}): global L2 order {order:.2} below {band}"
                );
                report.push(format!("{b}/{i} {shape} {layout}: order {order:.2}"));
            }
        }
    }
    assert_eq!(
        found.len(),
        all_pairs(&registry).len() * SHAPES.len() * Layout::ALL.len(),
        "one entry per pair, shape and layout"
    );
    println!("{}", report.join("\n"));
}

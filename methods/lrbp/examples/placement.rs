//! The spread of LRBP's error with where the lattice sits: 20 seeded random lattice offsets
//! (the `offset = { random = 20, seed = 1 }` of `experiments/placement.toml`) per grid, on the
//! conformance battery's pentagon or the L-shape `[0, 2π]² \ [π, 2π]²`, with
//! `p = exp(x/3) sin(y/2) + x²/7`:
//!
//! ```text
//! cargo run --release -p bcbench-lrbp --example placement -- <pentagon|lshape> <neumann|mixed> <mps|ls> [n ...]
//! ```
//!
//! Prints, per grid, the median L2 error over the offsets, the max/median ratio and the worst
//! offset with its diagnostics; then the order of the median. `KEY=VALUE` arguments override
//! [`bcbench_lrbp::LrbpParams`] fields (JSON values). `PLACEMENT_SEED=k` draws the offsets
//! from seed `k` instead of 1; `PLACEMENT_VERBOSE=1` prints every offset and the worst case.

#[path = "../tests/cases/support.rs"]
mod support;

use std::f64::consts::PI;
use std::sync::Arc;

use bcbench_core::testing::{Case, l_shape, notched_pentagon};
use bcbench_core::{ConditionKind, ExactSolution, Expression, Plugin, global_order};
use bcbench_lrbp::Lrbp;

/// One solved offset: its L2 error, the offset and the diagnostics.
type Run = (f64, [f64; 2], Vec<(String, f64)>);

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let shape = args.first().map(String::as_str).unwrap_or("pentagon");
    let bc = args.get(1).map(String::as_str).unwrap_or("neumann");
    let scheme = args.get(2).map(String::as_str).unwrap_or("mps");
    let (ns, params) = support::example_args(&args, 3, &[21, 41, 81]);
    let domain = match shape {
        "pentagon" => notched_pentagon(),
        "lshape" => l_shape(PI),
        other => panic!("unknown shape {other}"),
    };
    let pieces = domain.pieces().len();
    let conditions: Vec<ConditionKind> = match bc {
        "neumann" => vec![ConditionKind::Neumann],
        "mixed" => support::alternating_conditions(pieces),
        other => panic!("unknown condition {other}"),
    };
    let interior = support::scheme(scheme);
    let lrbp = Lrbp::from_params(params).expect("valid parameters");
    let solution = Arc::new(Expression::parse("exp(x/3)*sin(y/2) + x^2/7").expect("valid"));
    let offsets = support::seeded_offsets(
        20,
        std::env::var("PLACEMENT_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1),
    );
    let mut drs = Vec::new();
    let mut medians = Vec::new();
    for &n in &ns {
        let mut runs: Vec<Run> = Vec::new();
        let mut worst_case: Option<bcbench_core::testing::Outcome> = None;
        for &o in &offsets {
            let case = Case::new(domain.clone(), solution.clone(), &conditions)
                .nodes(n)
                .offset(o);
            match case.run(&lrbp, interior.as_ref()) {
                Ok(out) => {
                    let asm = &out.case.assembled;
                    let weakest = (0..asm.discretisation.extra.len())
                        .map(|k| (own_weight(asm, asm.extra_offset + k), k))
                        .fold(
                            (f64::INFINITY, 0usize),
                            |a, b| if b.0 < a.0 { b } else { a },
                        );
                    let wn = &asm.discretisation.extra[weakest.1];
                    let mut diag = out.diagnostics().to_vec();
                    diag.push(("weakest_own_weight".into(), weakest.0));
                    diag.push((
                        format!("weakest_s_dr_{}", wn.class),
                        domain.signed_distance(wn.position) / out.dr,
                    ));
                    runs.push((out.l2, o, diag));
                    if worst_case.as_ref().is_none_or(|w| w.l2 < out.l2) {
                        worst_case = Some(out);
                    }
                }
                Err(e) => println!("n = {n}, offset {o:?}: {e}"),
            }
        }
        let mut l2: Vec<f64> = runs.iter().map(|r| r.0).collect();
        l2.sort_by(f64::total_cmp);
        let median = 0.5 * (l2[l2.len() / 2] + l2[(l2.len() - 1) / 2]);
        let worst = runs
            .iter()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .expect("runs");
        println!(
            "n = {n}: median {median:.3e}, max/median {:.2}, worst offset [{:.4}, {:.4}]",
            worst.0 / median,
            worst.1[0],
            worst.1[1]
        );
        if std::env::var_os("PLACEMENT_VERBOSE").is_some() {
            for r in &runs {
                let n = r.2.len();
                println!(
                    "  [{:.4}, {:.4}] {:.3e} {:?}",
                    r.1[0],
                    r.1[1],
                    r.0,
                    &r.2[n - 2..]
                );
            }
            println!("  worst diagnostics: {:?}", worst.2);
            if let Some(w) = &worst_case {
                print_worst(w, &domain, solution.as_ref());
            }
        }
        drs.push(case_dr(&domain, n));
        medians.push(median);
    }
    println!(
        "order of the median: {:.3}",
        global_order(&drs, &medians).unwrap_or(f64::NAN)
    );
}

fn case_dr(domain: &bcbench_core::Domain, n: usize) -> f64 {
    bcbench_core::Particles::spacing_for_nodes(domain, n).expect("n >= 3")
}

/// The coefficient of unknown `u` in its own row relative to the row's largest (the
/// multiplier column left out).
fn own_weight(asm: &bcbench_core::Assembled, u: usize) -> f64 {
    let row = &asm.system.rows[u];
    let d = row.iter().find(|(c, _)| *c == u).map_or(0.0, |t| t.1.abs());
    let m = row
        .iter()
        .filter(|(c, _)| *c < asm.unknowns())
        .map(|t| t.1.abs())
        .fold(0.0, f64::max);
    d / m
}

/// The `k` largest of `values`, largest first, with their indices.
fn largest(values: impl Iterator<Item = f64>, k: usize) -> Vec<(f64, usize)> {
    let mut v: Vec<(f64, usize)> = values.enumerate().map(|(i, x)| (x, i)).collect();
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    v.truncate(k);
    v
}

/// Where the worst offset's error sits: the multiplier, the rows with the largest
/// truncation error of the exact solution, the unknowns and the fluid particles with the
/// largest errors.
fn print_worst(
    w: &bcbench_core::testing::Outcome,
    domain: &bcbench_core::Domain,
    sol: &dyn ExactSolution,
) {
    let ev = &w.case.evaluation;
    println!(
        "  multiplier {:?}, residual {:?}, shift {:.3e}",
        w.multiplier, w.case.report.residual, ev.shift
    );
    let asm = &w.case.assembled;
    let mut pos = vec![bcbench_core::Vec2::new(0.0, 0.0); asm.unknowns()];
    let mut class = vec!["fluid"; asm.unknowns()];
    for (i, u) in asm.fluid_unknown.iter().enumerate() {
        if let Some(u) = u {
            pos[*u] = w.case.particles.positions[i];
        }
    }
    for (k, node) in asm.discretisation.extra.iter().enumerate() {
        pos[asm.extra_offset + k] = node.position;
        class[asm.extra_offset + k] = node.class;
    }
    let at = |x: bcbench_core::Vec2| {
        format!(
            "({:.4}, {:.4}), s = {:.3} dr",
            x.x,
            x.y,
            domain.signed_distance(x) / w.dr
        )
    };
    let exact: Vec<f64> = pos.iter().map(|x| sol.value(*x)).collect();
    let truncation = asm
        .system
        .rows
        .iter()
        .take(asm.unknowns())
        .zip(&asm.system.rhs)
        .map(|(row, b)| {
            let v: f64 = row
                .iter()
                .filter(|(c, _)| *c < exact.len())
                .map(|(c, a)| a * exact[*c])
                .sum();
            (v - b).abs()
        });
    for (t, r) in largest(truncation, 8) {
        println!(
            "  truncation {t:.3e} row {r} ({}) at {}",
            class[r],
            at(pos[r])
        );
    }
    let unknown_error = w
        .case
        .solution
        .iter()
        .zip(&exact)
        .map(|(a, b)| (a + ev.shift - b).abs());
    for (err, u) in largest(unknown_error, 10) {
        let row: Vec<_> = asm.system.rows[u]
            .iter()
            .map(|(c, a)| (*c, (a * 1e3).round() / 1e3))
            .collect();
        println!(
            "  unknown error {err:.3e} ({}, u {u}) diag/max {:.3} at {}, row {row:?}",
            class[u],
            own_weight(asm, u),
            at(pos[u])
        );
    }
    let fluid_error = ev
        .fluid_num
        .iter()
        .zip(&ev.fluid_exact)
        .map(|(a, b)| (a - b).abs());
    for (err, i) in largest(fluid_error, 5) {
        println!("  error {err:.3e} at {}", at(w.case.particles.positions[i]));
    }
}

//! Convergence tables of LRBP on the paper's cases (Taylor–Green, Neumann):
//!
//! ```text
//! cargo run --release -p bcbench-lrbp --example convergence -- <box|triangle|quarter> <mps|ls> [n ...]
//! ```
//!
//! Optional `KEY=VALUE` arguments override [`bcbench_lrbp::LrbpParams`] fields (JSON values).

#[path = "../tests/cases/support.rs"]
mod support;

use std::sync::Arc;

use bcbench_core::testing::{Case, Series, paper_box, paper_quarter_disc, paper_triangle};
use bcbench_core::{ConditionKind, Plugin, TaylorGreen};
use bcbench_lrbp::Lrbp;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let shape = args.first().map(String::as_str).unwrap_or("box");
    let scheme = args.get(1).map(String::as_str).unwrap_or("mps");
    let (ns, params) = support::example_args(&args, 2, &[21, 41, 81, 161]);
    let domain = match shape {
        "box" => paper_box(),
        "triangle" => paper_triangle(),
        "quarter" => paper_quarter_disc(),
        other => panic!("unknown shape {other}"),
    };
    let interior = support::scheme(scheme);
    let lrbp = Lrbp::from_params(params).expect("valid parameters");
    let case = Case::new(
        domain,
        Arc::new(TaylorGreen::default()),
        &[ConditionKind::Neumann],
    );
    let series = Series::run(
        format!("{shape} / {scheme}-lrbp / {params:?}"),
        &case,
        &ns,
        &lrbp,
        interior.as_ref(),
    );
    for o in &series.rows {
        let t = o.case.timings;
        eprintln!(
            "dr = {:.4e}: setup {:.2} s, solve {:.2} s, unknowns {}, multiplier {:?}",
            o.dr,
            t.setup().as_secs_f64(),
            t.solve.as_secs_f64(),
            o.unknowns,
            o.multiplier
        );
    }
    if let Some(first) = series.rows.first() {
        eprintln!("{:?}", first.diagnostics());
    }
}

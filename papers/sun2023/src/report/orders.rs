//! The convergence claims: Table 1's mean and global orders, the statements of Section 3.1
//! about Fig. 5, and the orders of the Conclusions (Section 4).

use super::findings::{Finding, Outcome, f2, order_outcome};
use crate::stats::mean;
use crate::tables::{PAPER_METHODS, Reference};
use crate::{RunRecord, series};

/// The finding of one order claim: reproduced when every `(ours, paper)` pair of orders
/// agrees ([`order_outcome`]), otherwise with `reason()` as the explanation.
fn order_finding(
    source: &str,
    claim: String,
    paper: String,
    ours: String,
    pairs: &[(f64, f64)],
    reason: impl FnOnce() -> String,
) -> Finding {
    let outcome = order_outcome(pairs);
    Finding {
        source: source.into(),
        claim,
        paper,
        ours,
        reason: if outcome == Outcome::Reproduced {
            String::new()
        } else {
            reason()
        },
        outcome,
    }
}

/// The convergence series of one method pair: grids, local orders, means and global orders.
pub(crate) struct Orders {
    /// Method label.
    pub label: String,
    /// Local L2 orders, grids 2.. .
    pub local_l2: Vec<f64>,
    /// Local L∞ orders, grids 2.. .
    pub local_linf: Vec<f64>,
    /// Least-squares slopes.
    pub global_l2: f64,
    /// Least-squares slope of L∞.
    pub global_linf: f64,
}

impl Orders {
    pub(crate) fn of(records: &[RunRecord], boundary: &str, interior: &str) -> Option<Self> {
        let s = series(records).into_iter().find(|s| {
            let r = &records[s.runs[0]];
            r.boundary == boundary && r.interior == interior && s.runs.len() >= 2
        })?;
        let runs: Vec<&RunRecord> = s.runs.iter().map(|&i| &records[i]).collect();
        Some(Self {
            label: runs[0].label.clone(),
            local_l2: runs.iter().filter_map(|r| r.order_l2).collect(),
            local_linf: runs.iter().filter_map(|r| r.order_linf).collect(),
            global_l2: s.global_l2?,
            global_linf: s.global_linf?,
        })
    }

    fn mean_l2(&self) -> f64 {
        mean(&self.local_l2)
    }

    fn mean_linf(&self) -> f64 {
        mean(&self.local_linf)
    }

    fn range(v: &[f64]) -> (f64, f64) {
        v.iter()
            .fold((f64::MAX, f64::MIN), |a, x| (a.0.min(*x), a.1.max(*x)))
    }
}

/// The range of the paper's per-grid L2 orders of one Table 1 column.
fn paper_order_range(reference: &Reference, key: &str) -> (f64, f64) {
    let orders: Vec<f64> = reference
        .table1
        .iter()
        .filter_map(|(_, v)| v.get(&format!("{key}_l2")).copied().flatten())
        .collect();
    Orders::range(&orders)
}

/// Why our LRBP orders sit near 2 when the paper's are higher.
fn lrbp_order_reason(o: &Orders, reference: &Reference) -> String {
    let (lo, hi) = Orders::range(&o.local_l2);
    let (plo, phi) = paper_order_range(reference, "mps_lrbp");
    format!(
        "Our local orders are steady ({}–{}) at about 2 on every grid. Every operator the paper \
         describes is second-order consistent on this lattice: the least-squares Laplacian \
         truncates the Taylor series after the second derivatives (Eq. 10–13), the MPS \
         Laplacian (Eq. 20–21) is exact for quadratics on the regular lattice, and the \
         background cell is biquadratic (Fig. 2), so 2 is the asymptotic order to expect. The \
         paper's mean orders above 2.5, and its MPS-LRBP orders scattering from {} to {} \
         between neighbouring grids, point to pre-asymptotic or grid-dependent effects in its \
         implementation (how the background lattice meets the wall on each grid), or to \
         details of LRBP the paper leaves open and that our reading fills in differently.",
        f2(lo),
        f2(hi),
        f2(plo),
        f2(phi)
    )
}

/// Table 1's mean and global rows, per paper method and norm.
pub(crate) fn table1_findings(conv: &[RunRecord], reference: &Reference) -> Vec<Finding> {
    let mut out = Vec::new();
    for m in &PAPER_METHODS {
        for (norm, name) in [("l2", "L2"), ("linf", "L∞")] {
            let source = "Table 1";
            let claim = format!("{} order of convergence, {name} (mean / global)", m.name);
            let (Some(pm), Some(pg)) = (
                reference.summary("mean", m.key, norm),
                reference.summary("global", m.key, norm),
            ) else {
                continue;
            };
            let paper = format!("{} / {}", f2(pm), f2(pg));
            let Some(o) = Orders::of(conv, m.boundary, m.interior) else {
                out.push(Finding::missing(source, &claim, paper));
                continue;
            };
            let (om, og) = if norm == "l2" {
                (o.mean_l2(), o.global_l2)
            } else {
                (o.mean_linf(), o.global_linf)
            };
            let outcome = order_outcome(&[(om, pm), (og, pg)]);
            let reason = match (&outcome, m.boundary) {
                (Outcome::Reproduced, _) => String::new(),
                (_, "lrbp") => lrbp_order_reason(&o, reference),
                _ => "VPM's wall and dummy layers copy pressures instead of imposing the \
                      Neumann datum, a first-order closure; the paper's VPM details (number \
                      of layers, how dummy pressures are set) are not given and ours may \
                      differ."
                    .into(),
            };
            out.push(Finding {
                source: source.into(),
                claim,
                paper,
                ours: format!("{} / {}", f2(om), f2(og)),
                outcome,
                reason,
            });
        }
    }
    out
}

/// The text of Section 3.1.
pub(crate) fn section31_findings(conv: &[RunRecord], reference: &Reference) -> Vec<Finding> {
    let text = |k: &str| {
        reference
            .claim_text("convergence", k)
            .unwrap_or("")
            .to_string()
    };
    let mut out = Vec::new();
    let source = "Section 3.1, Fig. 5";

    let claim = format!("LS-LRBP order \"{}\"", text("ls_order_text"));
    match Orders::of(conv, "lrbp", "ls") {
        Some(o) => {
            let last = o.local_l2.last().copied().unwrap_or(f64::NAN);
            out.push(order_finding(
                source,
                claim,
                "≈ 3, settling at 2.6".into(),
                format!(
                    "local L2 orders {}–{}, {} on the finest pair",
                    f2(Orders::range(&o.local_l2).0),
                    f2(Orders::range(&o.local_l2).1),
                    f2(last)
                ),
                &[(last, 2.6)],
                || lrbp_order_reason(&o, reference),
            ));
        }
        None => out.push(Finding::missing(source, &claim, "≈ 2.6".into())),
    }

    let claim = format!("MPS-LRBP order \"{}\"", text("mps_lrbp_order_text"));
    match Orders::of(conv, "lrbp", "mps") {
        Some(o) => {
            out.push(order_finding(
                source,
                claim,
                "≈ 2.5".into(),
                format!("global L2 order {}", f2(o.global_l2)),
                &[(o.global_l2, 2.5)],
                || lrbp_order_reason(&o, reference),
            ));
            let (plo, phi) = paper_order_range(reference, "mps_lrbp");
            let (lo, hi) = Orders::range(&o.local_l2);
            let steady = hi - lo < 1.0;
            out.push(Finding {
                source: source.into(),
                claim: "MPS-LRBP: \"the convergence rate fluctuates at different initial \
                        particle spacings\""
                    .into(),
                paper: format!("local L2 orders {}–{}", f2(plo), f2(phi)),
                ours: format!("local L2 orders {}–{}", f2(lo), f2(hi)),
                outcome: if steady {
                    Outcome::Differs(format!(
                        "our orders span {:.2}, the paper's {:.2}",
                        hi - lo,
                        phi - plo
                    ))
                } else {
                    Outcome::Reproduced
                },
                reason: if steady {
                    "Our errors fall smoothly with dr: the background lattice is laid the same \
                     way relative to the wall on every grid. The paper's fluctuation is a \
                     property of its implementation that its text does not let us rebuild."
                        .into()
                } else {
                    String::new()
                },
            });
        }
        None => out.push(Finding::missing(source, &claim, "≈ 2.5".into())),
    }

    let claim = format!("MPS-VPM order \"{}\"", text("mps_vpm_order_text"));
    match Orders::of(conv, "vpm", "mps") {
        Some(o) => {
            let last = o.local_l2.last().copied().unwrap_or(f64::NAN);
            out.push(order_finding(
                source,
                claim,
                "→ 1".into(),
                format!(
                    "{} on the finest pair, global {}",
                    f2(last),
                    f2(o.global_l2)
                ),
                &[(last, 1.0), (o.global_l2, 1.0)],
                || "Our VPM reading may close the wall layers differently.".into(),
            ));
        }
        None => out.push(Finding::missing(source, &claim, "≈ 1".into())),
    }
    out
}

/// The Conclusions' orders (Section 4).
pub(crate) fn conclusion_findings(conv: &[RunRecord], reference: &Reference) -> Vec<Finding> {
    let source = "Section 4";
    let mut out = Vec::new();
    let lrbp: Vec<Orders> = [("lrbp", "ls"), ("lrbp", "mps")]
        .iter()
        .filter_map(|(b, i)| Orders::of(conv, b, i))
        .collect();
    let claim = format!(
        "LRBP has \"{}\"",
        reference
            .claim_text("conclusions", "claim_lrbp_order")
            .unwrap_or("third-order convergence accuracy")
    );
    let printed: Vec<f64> = ["ls", "mps_lrbp"]
        .iter()
        .filter_map(|k| reference.summary("global", k, "l2"))
        .collect();
    let (plo, phi) = Orders::range(&printed);
    let own = if printed.is_empty() {
        String::new()
    } else {
        format!(" (its own Table 1: global {}–{})", f2(plo), f2(phi))
    };
    if lrbp.is_empty() {
        out.push(Finding::missing(source, &claim, format!("3{own}")));
    } else {
        let pairs: Vec<(f64, f64)> = lrbp.iter().map(|o| (o.global_l2, 3.0)).collect();
        let outcome = order_outcome(&pairs);
        let ours: Vec<String> = lrbp
            .iter()
            .map(|o| format!("{} {}", o.label, f2(o.global_l2)))
            .collect();
        out.push(Finding {
            source: source.into(),
            claim,
            paper: format!("3{own}"),
            ours: format!("global L2 orders: {}", ours.join(", ")),
            reason: if outcome == Outcome::Reproduced {
                String::new()
            } else {
                format!(
                    "The paper's own Table 1 does not support third order either (global L2 \
                     orders {}–{}). {}",
                    f2(plo),
                    f2(phi),
                    lrbp_order_reason(&lrbp[0], reference)
                )
            },
            outcome,
        });
    }
    let claim = format!(
        "MPS with VPM has \"{}\"",
        reference
            .claim_text("conclusions", "claim_vpm_order")
            .unwrap_or("first-order accuracy")
    );
    match Orders::of(conv, "vpm", "mps") {
        Some(o) => {
            out.push(order_finding(
                source,
                claim,
                "1".into(),
                format!("global L2 order {}", f2(o.global_l2)),
                &[(o.global_l2, 1.0)],
                || "Our VPM reading may close the wall layers differently.".into(),
            ));
        }
        None => out.push(Finding::missing(source, &claim, "1".into())),
    }
    out
}

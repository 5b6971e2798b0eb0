//! The convergence claims: Table 1's mean and global orders, the statements of Section 3.1
//! about Fig. 5, and the orders of the Conclusions (Section 4).
//!
//! Each statement's source, wording and stated order are read from `claims.toml`
//! ([`Reference::statement`]); a missing one is an error, never a dropped finding.

use super::findings::{Finding, Outcome, f2, order_outcome};
use crate::stats::mean;
use crate::tables::{PAPER_METHODS, Reference, ReferenceError};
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

/// The finding of the order statement `id` of `claims.toml` (its `source`, `claim`, `paper`
/// and `order`) on the series `orders`: `measure` gives our description and the orders
/// compared with the stated one; `reason` explains a difference. Not run without a series.
fn stated_order(
    reference: &Reference,
    id: &str,
    orders: Option<&Orders>,
    measure: impl FnOnce(&Orders) -> (String, Vec<f64>),
    reason: impl FnOnce(&Orders) -> String,
) -> Result<Finding, ReferenceError> {
    let statement = reference.statement(id)?;
    let paper = reference.statement_text(id, "paper")?.to_string();
    let stated = reference.statement_number(id, "order")?;
    let Some(o) = orders else {
        return Ok(Finding::missing(&statement.source, &statement.claim, paper));
    };
    let (ours, values) = measure(o);
    let pairs: Vec<(f64, f64)> = values.into_iter().map(|v| (v, stated)).collect();
    Ok(order_finding(
        &statement.source,
        statement.claim,
        paper,
        ours,
        &pairs,
        || reason(o),
    ))
}

/// The orders of one norm of a convergence series.
pub(crate) struct NormOrders {
    /// Local orders, grids 2.. .
    pub local: Vec<f64>,
    /// The least-squares slope over every grid.
    pub global: f64,
}

impl NormOrders {
    fn mean(&self) -> f64 {
        mean(&self.local)
    }

    /// The local order of the finest pair of grids (NaN without one).
    fn last(&self) -> f64 {
        self.local.last().copied().unwrap_or(f64::NAN)
    }

    fn range(&self) -> (f64, f64) {
        range(&self.local)
    }
}

/// The smallest and largest of `v`.
fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::MAX, f64::MIN), |a, x| (a.0.min(*x), a.1.max(*x)))
}

/// The convergence series of one method pair: its L2 and L∞ orders.
pub(crate) struct Orders {
    /// Method label.
    pub label: String,
    /// Orders of the L2 error.
    pub l2: NormOrders,
    /// Orders of the L∞ error.
    pub linf: NormOrders,
}

impl Orders {
    pub(crate) fn of(records: &[RunRecord], boundary: &str, interior: &str) -> Option<Self> {
        let s = series(records).into_iter().find(|s| {
            let r = s.first(records);
            r.boundary == boundary && r.interior == interior && s.runs.len() >= 2
        })?;
        let runs: Vec<&RunRecord> = s.runs.iter().map(|&i| &records[i]).collect();
        Some(Self {
            label: runs[0].label.clone(),
            l2: NormOrders {
                local: runs.iter().filter_map(|r| r.order_l2).collect(),
                global: s.global_l2?,
            },
            linf: NormOrders {
                local: runs.iter().filter_map(|r| r.order_linf).collect(),
                global: s.global_linf?,
            },
        })
    }
}

/// The range of the paper's per-grid L2 orders of one Table 1 column.
fn paper_order_range(reference: &Reference, key: &str) -> (f64, f64) {
    let orders: Vec<f64> = reference
        .table1
        .iter()
        .filter_map(|(_, v)| v.get(&format!("{key}_l2")).copied().flatten())
        .collect();
    range(&orders)
}

/// Why our LRBP orders sit near 2 when the paper's are higher.
fn lrbp_order_reason(o: &Orders, reference: &Reference) -> String {
    let (lo, hi) = o.l2.range();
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

/// Why our VPM orders may differ from the paper's.
fn vpm_order_reason(_: &Orders) -> String {
    "Our VPM reading may close the wall layers differently.".into()
}

/// Table 1's mean and global rows, per paper method and norm.
pub(crate) fn table1_findings(
    conv: &[RunRecord],
    reference: &Reference,
) -> Result<Vec<Finding>, ReferenceError> {
    let statement = reference.statement("table1_orders")?;
    let mut out = Vec::new();
    for m in &PAPER_METHODS {
        for (norm, name) in [("l2", "L2"), ("linf", "L∞")] {
            let claim = statement.claim_for(&[("method", m.name), ("norm", name)]);
            let pm = reference.printed("mean", m.key, norm)?;
            let pg = reference.printed("global", m.key, norm)?;
            let paper = format!("{} / {}", f2(pm), f2(pg));
            let Some(o) = Orders::of(conv, m.boundary, m.interior) else {
                out.push(Finding::missing(&statement.source, &claim, paper));
                continue;
            };
            let ours = if norm == "l2" { &o.l2 } else { &o.linf };
            let (om, og) = (ours.mean(), ours.global);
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
                source: statement.source.clone(),
                claim,
                paper,
                ours: format!("{} / {}", f2(om), f2(og)),
                outcome,
                reason,
            });
        }
    }
    Ok(out)
}

/// The text of Section 3.1.
pub(crate) fn section31_findings(
    conv: &[RunRecord],
    reference: &Reference,
) -> Result<Vec<Finding>, ReferenceError> {
    let lrbp_reason = |o: &Orders| lrbp_order_reason(o, reference);
    let ls_lrbp = Orders::of(conv, "lrbp", "ls");
    let mps_lrbp = Orders::of(conv, "lrbp", "mps");
    let mps_vpm = Orders::of(conv, "vpm", "mps");
    let mut out = vec![
        stated_order(
            reference,
            "ls_lrbp_order",
            ls_lrbp.as_ref(),
            |o| {
                let (lo, hi) = o.l2.range();
                let last = o.l2.last();
                let ours = format!(
                    "local L2 orders {}–{}, {} on the finest pair",
                    f2(lo),
                    f2(hi),
                    f2(last)
                );
                (ours, vec![last])
            },
            lrbp_reason,
        )?,
        stated_order(
            reference,
            "mps_lrbp_order",
            mps_lrbp.as_ref(),
            |o| {
                (
                    format!("global L2 order {}", f2(o.l2.global)),
                    vec![o.l2.global],
                )
            },
            lrbp_reason,
        )?,
    ];
    let fluctuation = reference.statement("mps_lrbp_fluctuation")?;
    let (plo, phi) = paper_order_range(reference, "mps_lrbp");
    let paper = format!("local L2 orders {}–{}", f2(plo), f2(phi));
    out.push(match &mps_lrbp {
        None => Finding::missing(&fluctuation.source, &fluctuation.claim, paper),
        Some(o) => {
            let (lo, hi) = o.l2.range();
            let steady = hi - lo < 1.0;
            Finding {
                source: fluctuation.source,
                claim: fluctuation.claim,
                paper,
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
                    "Our errors fall smoothly with dr: the box's walls pass through lattice \
                     nodes on every grid, so the background lattice is laid the same way \
                     relative to the wall each time. Section 8.3 moves the walls off the \
                     lattice: there LRBP's error does depend on where a wall falls between two \
                     lattice rows (the truncation of its G rows changes with that phase), which \
                     is one way a sequence of grids whose walls fall at different phases gives \
                     fluctuating orders like the paper's. Its text does not say how its walls \
                     meet its lattices, so we cannot rebuild its sequence."
                        .into()
                } else {
                    String::new()
                },
            }
        }
    });
    out.push(stated_order(
        reference,
        "mps_vpm_order",
        mps_vpm.as_ref(),
        |o| {
            let last = o.l2.last();
            let ours = format!(
                "{} on the finest pair, global {}",
                f2(last),
                f2(o.l2.global)
            );
            (ours, vec![last, o.l2.global])
        },
        vpm_order_reason,
    )?);
    Ok(out)
}

/// The Conclusions' orders (Section 4).
pub(crate) fn conclusion_findings(
    conv: &[RunRecord],
    reference: &Reference,
) -> Result<Vec<Finding>, ReferenceError> {
    let id = "conclusion_lrbp_order";
    let statement = reference.statement(id)?;
    let stated = reference.statement_number(id, "order")?;
    let lrbp: Vec<Orders> = [("lrbp", "ls"), ("lrbp", "mps")]
        .iter()
        .filter_map(|(b, i)| Orders::of(conv, b, i))
        .collect();
    let printed = ["ls", "mps_lrbp"]
        .iter()
        .map(|k| reference.printed("global", k, "l2"))
        .collect::<Result<Vec<f64>, _>>()?;
    let (plo, phi) = range(&printed);
    let paper = format!("{stated} (its own Table 1: global {}–{})", f2(plo), f2(phi));
    let lrbp_finding = if lrbp.is_empty() {
        Finding::missing(&statement.source, &statement.claim, paper)
    } else {
        let pairs: Vec<(f64, f64)> = lrbp.iter().map(|o| (o.l2.global, stated)).collect();
        let ours: Vec<String> = lrbp
            .iter()
            .map(|o| format!("{} {}", o.label, f2(o.l2.global)))
            .collect();
        order_finding(
            &statement.source,
            statement.claim,
            paper,
            format!("global L2 orders: {}", ours.join(", ")),
            &pairs,
            || {
                format!(
                    "The paper's own Table 1 does not support third order either (global L2 \
                     orders {}–{}). {}",
                    f2(plo),
                    f2(phi),
                    lrbp_order_reason(&lrbp[0], reference)
                )
            },
        )
    };
    let vpm_finding = stated_order(
        reference,
        "conclusion_vpm_order",
        Orders::of(conv, "vpm", "mps").as_ref(),
        |o| {
            (
                format!("global L2 order {}", f2(o.l2.global)),
                vec![o.l2.global],
            )
        },
        vpm_order_reason,
    )?;
    Ok(vec![lrbp_finding, vpm_finding])
}

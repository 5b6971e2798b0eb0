//! The claims of Section 3.2 about the perturbed layouts: Fig. 7's ranges and means, and the
//! comparison of MPS-LRBP with MPS-VPM inside and at the boundary (Fig. 8).

use super::findings::{ERROR_TOLERANCE, Finding, Outcome, f2, f3};
use crate::stats::{describe, mean, paired};
use crate::tables::{PaperMethod, Reference, ReferenceError};
use crate::{LoggedRun, RunRecord, Status};

/// Per-seed values of `metric` for the pair, keyed by seed.
fn per_seed(
    runs: &[RunRecord],
    boundary: &str,
    interior: &str,
    metric: fn(&RunRecord) -> Option<f64>,
) -> Vec<(u64, f64)> {
    let mut v: Vec<(u64, f64)> = runs
        .iter()
        .filter(|r| r.boundary == boundary && r.interior == interior && r.status == Status::Ok)
        .filter_map(|r| Some((r.seed, metric(r).filter(|x| x.is_finite())?)))
        .collect();
    v.sort_by_key(|x| x.0);
    v
}

/// Paired values of two pairs on their common seeds.
fn on_common_seeds(a: &[(u64, f64)], b: &[(u64, f64)]) -> (Vec<f64>, Vec<f64>) {
    a.iter()
        .filter_map(|(s, x)| b.iter().find(|(t, _)| t == s).map(|(_, y)| (*x, *y)))
        .unzip()
}

/// The paper's mean L2 errors of MPS-LRBP and MPS-VPM on the perturbed layouts, as text.
pub(crate) fn paper_means(reference: &Reference) -> Result<String, ReferenceError> {
    let (l, v) = (
        reference.level("mps_lrbp")?.mean,
        reference.level("mps_vpm")?.mean,
    );
    Ok(format!(
        "mean L2 {} (MPS-LRBP) against {} (MPS-VPM), ratio {}",
        f2(l),
        f2(v),
        f2(l / v)
    ))
}

/// Figure 7's ranges and means, and the comparisons of Section 3.2.
pub(crate) fn irregular_findings(
    irr: &[RunRecord],
    conv: &[RunRecord],
    reference: &Reference,
) -> Result<Vec<Finding>, ReferenceError> {
    let statement = reference.statement("irregular_l2")?;
    let source = statement.source.as_str();
    let mut out = Vec::new();
    for (m, level) in reference.levels()? {
        let (lo, hi, pm) = (level.low, level.high, level.mean);
        let claim = statement.claim_for(&[("method", m.name)]);
        let paper = format!("{}–{}, mean {}", f2(lo), f2(hi), f2(pm));
        let values: Vec<f64> = per_seed(irr, m.boundary, m.interior, |r| r.l2)
            .into_iter()
            .map(|x| x.1)
            .collect();
        if values.is_empty() {
            out.push(Finding::missing(source, &claim, paper));
            continue;
        }
        let d = describe(&values);
        let rel = d.mean / pm - 1.0;
        let outcome = if rel.abs() <= ERROR_TOLERANCE {
            Outcome::Reproduced
        } else {
            Outcome::Differs(format!(
                "our mean is {:.0}% {} ({:.2}× the paper's)",
                rel.abs() * 100.0,
                if rel < 0.0 { "lower" } else { "higher" },
                d.mean / pm
            ))
        };
        out.push(Finding {
            source: source.into(),
            claim,
            paper,
            ours: format!(
                "{}–{}, mean {} (95% CI {}–{}, n = {})",
                f3(d.min),
                f3(d.max),
                f3(d.mean),
                f3(d.ci_low),
                f3(d.ci_high),
                d.n
            ),
            reason: if outcome == Outcome::Reproduced {
                String::new()
            } else {
                irregular_reason(m, d.mean, pm, regular_error(conv, irr, m))
            },
            outcome,
        });
    }
    let l = per_seed(irr, "lrbp", "mps", |r| r.l2);
    let v = per_seed(irr, "vpm", "mps", |r| r.l2);
    let paper_means = paper_means(reference)?;
    let wins = reference.statement("irregular_lrbp_wins")?;
    let (a, b) = on_common_seeds(&l, &v);
    if a.is_empty() {
        out.push(Finding::missing(&wins.source, &wins.claim, paper_means));
    } else {
        let p = paired(&a, &b);
        let pv = p.wilcoxon.map_or(1.0, |w| w.p_value);
        let holds = p.wins_a * 2 > p.n && pv < 0.05;
        out.push(Finding {
            source: wins.source,
            claim: wins.claim,
            paper: paper_means,
            ours: format!(
                "LRBP smaller on {} of {} seeds; median ratio LRBP/VPM {}; Wilcoxon p = {:.2e} \
                 ({})",
                p.wins_a,
                p.n,
                f3(p.median_ratio),
                pv,
                p.wilcoxon.map_or("no test", |w| w.method.as_str())
            ),
            outcome: if holds {
                Outcome::Reproduced
            } else {
                Outcome::Differs(format!("LRBP wins on only {} of {} seeds", p.wins_a, p.n))
            },
            reason: String::new(),
        });
    }
    let lb = per_seed(irr, "lrbp", "mps", |r| r.boundary_l2);
    let vb = per_seed(irr, "vpm", "mps", |r| r.boundary_l2);
    let id = "irregular_boundary";
    let boundary = reference.statement(id)?;
    let paper = reference.statement_text(id, "paper")?.to_string();
    let (a, b) = on_common_seeds(&lb, &vb);
    if a.is_empty() {
        out.push(Finding::missing(&boundary.source, &boundary.claim, paper));
    } else {
        let p = paired(&a, &b);
        out.push(Finding {
            source: boundary.source,
            claim: boundary.claim,
            paper,
            ours: format!(
                "boundary-probe L2 error: LRBP {} against VPM {} (means), LRBP smaller on {} of \
                 {} seeds",
                f3(mean(&a)),
                f3(mean(&b)),
                p.wins_a,
                p.n
            ),
            outcome: if p.wins_a * 2 > p.n {
                Outcome::Reproduced
            } else {
                Outcome::Differs(format!(
                    "LRBP is smaller on only {} of {} seeds",
                    p.wins_a, p.n
                ))
            },
            reason: String::new(),
        });
    }
    Ok(out)
}

/// The L2 error of the same pair on the regular lattice of the same resolution, from the
/// convergence study, if it has that grid.
fn regular_error(conv: &[RunRecord], irr: &[RunRecord], m: &PaperMethod) -> Option<f64> {
    let n = irr
        .iter()
        .find(|r| r.boundary == m.boundary && r.interior == m.interior)?
        .n?;
    conv.iter()
        .find(|r| {
            r.boundary == m.boundary
                && r.interior == m.interior
                && r.n == Some(n)
                && r.noise == 0.0
                && r.status == Status::Ok
        })?
        .l2
}

fn irregular_reason(m: &PaperMethod, ours: f64, paper: f64, regular: Option<f64>) -> String {
    let direction = if ours < paper { "smaller" } else { "larger" };
    let regular = regular.map_or_else(String::new, |e| {
        format!(
            " On the regular lattice of the same resolution our {} error is {}, so the \
             perturbation multiplies it by {:.1}.",
            m.name,
            f3(e),
            ours / e
        )
    });
    format!(
        "Our {} errors are {direction} than the paper's.{regular} The paper does not say which \
         particles it perturbs (ours: the fluid particles only, uniformly over a disc of radius \
         0.1 dr), how MPS sets n0 and λ on a perturbed layout (ours: from the perfect lattice, \
         one constant per run), nor how it fixes the free constant of the pure-Neumann problem \
         before Eq. 29 (ours: the L2-optimal shift, the smallest possible); each choice moves \
         the error level.",
        m.name
    )
}

/// Whether every method of a many-seed study saw the same fluid particles for each seed:
/// `(seeds checked, methods, mismatches)`.
pub(crate) fn same_particles(runs: &[LoggedRun]) -> (usize, usize, usize) {
    let mut seeds: Vec<u64> = runs.iter().map(|r| r.0.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut methods = 0;
    let mut mismatches = 0;
    for &s in &seeds {
        let layouts: Vec<Vec<(u64, u64)>> = runs
            .iter()
            .filter(|(r, _)| r.seed == s)
            .filter_map(|(_, f)| f.as_ref())
            .map(|f| {
                (0..f.len())
                    .filter(|&i| crate::tables::is_fluid(&f.kind[i]))
                    .map(|i| (f.x[i].to_bits(), f.y[i].to_bits()))
                    .collect()
            })
            .collect();
        methods = methods.max(layouts.len());
        mismatches += layouts.iter().filter(|l| *l != &layouts[0]).count();
    }
    (seeds.len(), methods, mismatches)
}

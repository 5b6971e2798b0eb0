//! The claims of Section 3.3 about the triangle and the quarter disc (Figs. 10–11): LRBP
//! against VPM inside, on the boundary and in error range, and the straight against the
//! curved boundary pieces.

use super::findings::{Finding, Outcome, f3};
use crate::stats::mean;
use crate::tables::{Reference, ReferenceError};
use crate::{LoggedRun, Status};

/// Probe errors split by where the probe sits: on a straight piece or on a curved one.
/// A probe is on a straight piece when it is collinear with both neighbours, at a corner when
/// the boundary turns there by more than π/8, and on a curve otherwise.
pub(crate) fn straight_and_curved(fields: &crate::RunFields) -> (Vec<f64>, Vec<f64>) {
    let p = &fields.probes;
    let n = p.x.len();
    let (mut straight, mut curved) = (Vec::new(), Vec::new());
    if n < 3 {
        return (straight, curved);
    }
    for k in 0..n {
        let (i, j) = ((k + n - 1) % n, (k + 1) % n);
        let a = (p.x[k] - p.x[i], p.y[k] - p.y[i]);
        let b = (p.x[j] - p.x[k], p.y[j] - p.y[k]);
        let turn = (a.0 * b.1 - a.1 * b.0).atan2(a.0 * b.0 + a.1 * b.1).abs();
        let e = (p.p_num[k] - p.p_exact[k]).abs();
        if turn < 1e-6 {
            straight.push(e);
        } else if turn < std::f64::consts::PI / 8.0 {
            curved.push(e);
        }
    }
    (straight, curved)
}

/// The claims of Section 3.3, per shape.
pub(crate) fn shapes_findings(
    shapes: &[LoggedRun],
    reference: &Reference,
) -> Result<Vec<Finding>, ReferenceError> {
    let wins = reference.statement("shapes_lrbp_wins")?;
    let wins_paper = reference.statement_text("shapes_lrbp_wins", "paper")?;
    let straight_pieces = reference.statement("shapes_straight_pieces")?;
    let straight_paper = reference.statement_text("shapes_straight_pieces", "paper")?;
    let mut out = Vec::new();
    let mut problems: Vec<&str> = Vec::new();
    for (r, _) in shapes {
        if !problems.contains(&r.problem.as_str()) {
            problems.push(&r.problem);
        }
    }
    let find = |p: &str, b: &str| {
        shapes.iter().find(|(r, f)| {
            r.problem == p
                && r.boundary == b
                && r.interior == "mps"
                && r.status == Status::Ok
                && f.is_some()
        })
    };
    let range = |f: &crate::RunFields| {
        let e: Vec<f64> = (0..f.len())
            .filter(|&i| crate::tables::is_fluid(&f.kind[i]))
            .map(|i| f.error[i])
            .collect();
        let (lo, hi) = e
            .iter()
            .fold((f64::MAX, f64::MIN), |a, x| (a.0.min(*x), a.1.max(*x)));
        hi - lo
    };
    for p in problems {
        let claim = wins.claim_for(&[("shape", p)]);
        let (Some((l, Some(lf))), Some((v, Some(vf)))) = (find(p, "lrbp"), find(p, "vpm")) else {
            out.push(Finding::missing(&wins.source, &claim, wins_paper.into()));
            continue;
        };
        let pairs = [
            ("L2 inside", l.l2, v.l2),
            ("L2 on the boundary", l.boundary_l2, v.boundary_l2),
            ("error range", Some(range(lf)), Some(range(vf))),
        ];
        let mut ours = Vec::new();
        let mut failed = Vec::new();
        for (name, a, b) in pairs {
            let (Some(a), Some(b)) = (a, b) else {
                failed.push(format!("{name} missing"));
                continue;
            };
            ours.push(format!("{name} {} vs {}", f3(a), f3(b)));
            if a >= b {
                failed.push(format!("{name}: LRBP {} ≥ VPM {}", f3(a), f3(b)));
            }
        }
        out.push(Finding {
            source: wins.source.clone(),
            claim,
            paper: wins_paper.into(),
            ours: format!("LRBP vs VPM: {}", ours.join("; ")),
            outcome: if failed.is_empty() {
                Outcome::Reproduced
            } else {
                Outcome::Differs(failed.join("; "))
            },
            reason: String::new(),
        });
        let (straight, curved) = straight_and_curved(lf);
        if !curved.is_empty() && !straight.is_empty() {
            let (s, c) = (mean(&straight), mean(&curved));
            out.push(Finding {
                source: straight_pieces.source.clone(),
                claim: straight_pieces.claim_for(&[("shape", p)]),
                paper: straight_paper.into(),
                ours: format!(
                    "mean |p_num − p_exact| at the probes: straight {} ({} probes), curved {} \
                     ({} probes)",
                    f3(s),
                    straight.len(),
                    f3(c),
                    curved.len()
                ),
                outcome: if s < c {
                    Outcome::Reproduced
                } else {
                    Outcome::Differs(format!("straight {:.2}× the curved error", s / c))
                },
                reason: if s < c {
                    String::new()
                } else {
                    "On our runs the arc is resolved as well as the straight pieces: the \
                     boundary points of LRBP are anchored on the exact arc, so its \
                     discretisation does not favour straight pieces."
                        .into()
                },
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probes_split_into_straight_and_curved() {
        // A quarter disc of radius 1: two straight legs and an arc, 4 probes each.
        let mut f = crate::RunFields::default();
        let mut push = |x: f64, y: f64, e: f64| {
            f.probes.x.push(x);
            f.probes.y.push(y);
            f.probes.p_num.push(e);
            f.probes.p_exact.push(0.0);
            f.probes.arc_length.push(0.0);
        };
        for k in 0..4 {
            push(k as f64 / 4.0, 0.0, 0.1);
        }
        for k in 0..8 {
            let t = std::f64::consts::FRAC_PI_2 * k as f64 / 8.0;
            push(t.cos(), t.sin(), 0.5);
        }
        for k in 0..4 {
            push(0.0, 1.0 - k as f64 / 4.0, 0.1);
        }
        let (s, c) = straight_and_curved(&f);
        assert!(s.iter().all(|e| *e == 0.1) && s.len() == 6, "{s:?}");
        assert!(c.iter().all(|e| *e == 0.5) && c.len() == 7, "{c:?}");
    }
}

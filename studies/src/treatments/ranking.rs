//! The ranking in words that opens "Which wall treatment?", generated from the records.
//!
//! A situation is interior scheme × regular/noisy particles × straight/curved walls ×
//! Neumann/mixed data: walls are curved when the shape has an arc piece (a disc or a sector),
//! the data mixed when some piece carries a Dirichlet condition and another a Neumann one. In
//! each situation every treatment on the layout it declares natural is paired with `lrbp` on
//! its own natural layout, over every problem, grid and (noisy) radius and seed of the
//! situation (the same particles when the two layouts agree, the same perturbation seed
//! otherwise); the verdicts follow [`super::paired`], with Holm's adjustment over every
//! comparison of the ranking. The `exact` reference is no treatment and is left out.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use bcbench_core::Layout;

use super::paired::{ALPHA, Comparison, Verdict, adjust};
use super::{BASELINE, ordered, registered, treatment};
use crate::{RunRecord, Status};

/// The reference that reads the exact solution, left out of the ranking.
const REFERENCE: &str = "exact";

/// Whether a shape (its record description, such as `sector(centre=…)`) has an arc piece;
/// `None` for a kind this study does not know.
pub fn curved(shape: &str) -> Option<bool> {
    match shape.split('(').next().unwrap_or_default().trim() {
        "disc" | "sector" => Some(true),
        "rectangle" | "triangle" | "polygon" => Some(false),
        // A drawn shape has arcs when its `arcs` count is not zero.
        "random" => shape
            .split("arcs=")
            .nth(1)
            .and_then(|rest| rest.trim_end_matches(')').trim().parse::<usize>().ok())
            .map(|arcs| arcs > 0),
        _ => None,
    }
}

/// The kind of boundary data of a record's `bc` (`neumann`, or `piece: condition; …`).
pub fn data(bc: &str) -> &'static str {
    let conditions: Vec<&str> = bc
        .split("; ")
        .map(|p| p.rsplit(": ").next().unwrap_or(p).trim())
        .collect();
    if conditions.iter().all(|c| *c == "neumann") {
        "Neumann data"
    } else if conditions.iter().all(|c| *c == "dirichlet") {
        "Dirichlet data"
    } else {
        "mixed data"
    }
}

/// A situation, in words: `mps, noisy particles, straight walls, Neumann data`.
fn situation(r: &RunRecord, noisy: bool) -> String {
    let walls = match curved(&r.shape) {
        Some(true) => "curved walls",
        Some(false) => "straight walls",
        None => "walls of unknown kind",
    };
    let particles = if noisy {
        "perturbed particles"
    } else {
        "regular particles"
    };
    format!("`{}`, {particles}, {walls}, {}", r.interior, data(&r.bc))
}

/// One competitor in one situation.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The treatment.
    pub treatment: String,
    /// `treatment (layout)`, such as `adami (cell-centred)`.
    pub competitor: String,
    /// The comparison with lrbp on its natural layout; `None` without pairs.
    pub comparison: Option<Comparison>,
    /// The problems it declined in this situation.
    pub declined: Vec<String>,
}

/// Every competitor of one situation.
#[derive(Debug, Clone, PartialEq)]
pub struct Standing {
    /// The situation, in words.
    pub situation: String,
    /// Its problems, in study order.
    pub problems: Vec<String>,
    /// The competitors, in study order.
    pub entries: Vec<Entry>,
}

/// (problem, n, noise bits, seed): what pairs two runs of one situation and layout.
type PairKey = (String, u64, u64, u64);

/// The standings of every situation of the regular and the noisy records, in order of first
/// appearance, Holm-adjusted over every comparison; `natural` gives the layout each
/// registered treatment declares natural.
pub fn standings(
    regular: &[RunRecord],
    noisy: &[RunRecord],
    natural: &dyn Fn(&str) -> Layout,
) -> Vec<Standing> {
    let runs: Vec<(&RunRecord, bool)> = (regular.iter().map(|r| (r, false)))
        .chain(noisy.iter().map(|r| (r, true)))
        .filter(|(r, _)| registered(treatment(r)) != REFERENCE)
        .collect();
    let situations = ordered(
        runs.iter()
            .map(|(r, n)| situation(r, *n))
            .collect::<Vec<_>>()
            .iter()
            .map(String::as_str),
    )
    .into_iter()
    .map(str::to_string)
    .collect::<Vec<_>>();
    let mut out = Vec::new();
    for s in &situations {
        let mine: Vec<&RunRecord> = runs
            .iter()
            .filter(|(r, n)| situation(r, *n) == *s)
            .map(|(r, _)| *r)
            .collect();
        let problems = ordered(mine.iter().map(|r| r.problem.as_str()));
        let competitors = ordered(mine.iter().map(|r| treatment(r)));
        let errors = |t: &str, l: &str| -> BTreeMap<PairKey, f64> {
            mine.iter()
                .filter(|r| treatment(r) == t && r.layout == l && r.status == Status::Ok)
                .filter_map(|r| {
                    let e = r.l2.filter(|e| e.is_finite())?;
                    let key = (
                        r.problem.clone(),
                        r.n.unwrap_or(0),
                        r.noise.to_bits(),
                        r.seed,
                    );
                    Some((key, e))
                })
                .collect()
        };
        let base = errors(BASELINE, natural(BASELINE).as_str());
        let mut entries = Vec::new();
        for &t in competitors.iter().filter(|t| **t != BASELINE) {
            let l = natural(registered(t)).as_str();
            let runs_here: Vec<&&RunRecord> = mine
                .iter()
                .filter(|r| treatment(r) == t && r.layout == l)
                .collect();
            if runs_here.is_empty() {
                continue;
            }
            let declined = ordered(
                runs_here
                    .iter()
                    .filter(|r| r.status == Status::Skipped)
                    .map(|r| r.problem.as_str()),
            )
            .into_iter()
            .map(str::to_string)
            .collect();
            let (a, b): (Vec<f64>, Vec<f64>) = errors(t, l)
                .iter()
                .filter_map(|(k, x)| base.get(k).map(|y| (*x, *y)))
                .unzip();
            entries.push(Entry {
                treatment: t.to_string(),
                competitor: format!("{t} ({l})"),
                comparison: (!a.is_empty()).then(|| Comparison::of(&a, &b)),
                declined,
            });
        }
        out.push(Standing {
            situation: s.clone(),
            problems: problems.into_iter().map(str::to_string).collect(),
            entries,
        });
    }
    adjust(
        out.iter_mut()
            .flat_map(|s| s.entries.iter_mut())
            .filter_map(|e| e.comparison.as_mut()),
    );
    out
}

fn mention(e: &Entry, with_p: bool) -> String {
    let Some(c) = e.comparison else {
        return e.competitor.clone();
    };
    let extra = match c.p_holm {
        Some(p) if with_p => format!(", Holm p = {}", bcbench_report::format_number(p)),
        _ => format!(", {} pairs", c.pairs),
    };
    format!("{} ({}{extra})", e.competitor, c.ratio_text())
}

/// The ranking in words, as Markdown: what the verdicts mean, then one item per situation
/// naming the treatments that beat lrbp (with the median ratio, its interval and the adjusted
/// p), those lrbp beats (with the ratio), the ties and the declined pairs.
pub fn words(standings: &[Standing]) -> String {
    let mut out = String::new();
    let family = standings
        .iter()
        .flat_map(|s| &s.entries)
        .filter(|e| e.comparison.is_some_and(|c| c.p.is_some()))
        .count();
    let beaten: Vec<&Standing> = standings
        .iter()
        .filter(|s| s.entries.iter().any(|e| verdict(e) == Some(Verdict::Beats)))
        .collect();
    let _ = writeln!(
        out,
        "**Ranking, generated from the numbers.** In each situation (interior scheme × \
         regular/perturbed particles × straight/curved walls × Neumann/mixed data) every \
         treatment on the lattice layout it declares natural is paired with lrbp on its own \
         natural layout, over every problem, grid, noise radius and seed of the situation (the \
         same particles when the layouts agree, the same perturbation seed otherwise; the \
         tables below pair them on each layout). A treatment beats \
         lrbp when the 95% bootstrap interval of the median ratio of their L2 errors \
         (treatment / lrbp, shown as `ratio [low, high]`) lies below 1 and the signed-rank \
         p-value, Holm-adjusted over the {family} comparisons of this ranking, is below \
         {ALPHA}; lrbp wins when the interval lies above 1 with the same p; anything else is a \
         tie. The `exact` reference is left out. Some treatment beats lrbp in {} of the {} \
         situations.\n",
        beaten.len(),
        standings.len()
    );
    for s in standings {
        let pick = |v: Verdict| -> Vec<&Entry> {
            s.entries.iter().filter(|e| verdict(e) == Some(v)).collect()
        };
        let list = |es: &[&Entry], with_p: bool| {
            es.iter()
                .map(|e| mention(e, with_p))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (beats, loses, ties) = (
            pick(Verdict::Beats),
            pick(Verdict::Loses),
            pick(Verdict::Tie),
        );
        let mut parts = Vec::new();
        if beats.is_empty() {
            parts.push("no treatment beats lrbp".to_string());
        } else {
            parts.push(format!("**beat lrbp**: {}", list(&beats, true)));
        }
        if !loses.is_empty() {
            parts.push(format!("lrbp wins against {}", list(&loses, false)));
        }
        if !ties.is_empty() {
            parts.push(format!("ties: {}", list(&ties, false)));
        }
        // Treatments by the problems they declined.
        let mut declined: Vec<(String, Vec<&str>)> = Vec::new();
        for e in s.entries.iter().filter(|e| !e.declined.is_empty()) {
            let problems = e.declined.join(", ");
            match declined.iter_mut().find(|d| d.0 == problems) {
                Some(d) => d.1.push(&e.treatment),
                None => declined.push((problems, vec![&e.treatment])),
            }
        }
        for (problems, who) in &declined {
            parts.push(format!("{problems} declined by {}", who.join(", ")));
        }
        let _ = writeln!(
            out,
            "- {} ({}): {}.",
            s.situation,
            s.problems.join(", "),
            parts.join("; ")
        );
    }
    out.push('\n');
    out
}

fn verdict(e: &Entry) -> Option<Verdict> {
    e.comparison.and_then(|c| c.verdict())
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_harness::ShapeSpec;

    fn run(b: &str, shape: &str, layout: &str, n: u64, seed: u64, l2: f64) -> RunRecord {
        RunRecord {
            experiment: "treatments-noisy".into(),
            boundary: b.into(),
            interior: "mps".into(),
            label: format!("mps-{b}"),
            problem: shape.into(),
            shape: if shape == "disc" {
                "disc(centre=(0, 0), radius=1)".into()
            } else {
                "rectangle(x0=0, y0=0, x1=1, y1=1)".into()
            },
            bc: "neumann".into(),
            layout: layout.into(),
            n: Some(n),
            noise: 0.1,
            seed,
            l2: Some(l2),
            status: Status::Ok,
            ..RunRecord::default()
        }
    }

    #[test]
    fn every_shape_kind_is_classified_and_data_kinds_are_read() {
        for kind in ShapeSpec::KINDS.iter().filter(|k| **k != "random") {
            assert!(curved(&format!("{kind}(…)")).is_some(), "{kind}");
        }
        assert_eq!(curved("sector(centre=(0, 0), radius=1)"), Some(true));
        assert_eq!(curved("polygon((0, 0), (1, 0), (0, 1))"), Some(false));
        let drawn =
            |arcs| format!("random(seed=7, vertices=7, min_angle=30, min_gap=0.5, arcs={arcs})");
        assert_eq!(curved(&drawn(2)), Some(true));
        assert_eq!(curved(&drawn(0)), Some(false));
        assert_eq!(data("neumann"), "Neumann data");
        assert_eq!(data("edge 0: dirichlet; edge 1: neumann"), "mixed data");
        assert_eq!(data("dirichlet"), "Dirichlet data");
    }

    #[test]
    fn a_clear_winner_a_tie_a_loser_and_a_declined_pair() {
        let mut noisy = Vec::new();
        for seed in 1..=20 {
            let base = 0.01 * seed as f64;
            let wiggle = if seed % 2 == 0 { 1.1 } else { 0.9 };
            noisy.push(run("lrbp", "box", "cell-centred", 41, seed, base));
            noisy.push(run("adami", "box", "cell-centred", 41, seed, 0.5 * base));
            noisy.push(run(
                "mirror",
                "box",
                "cell-centred",
                41,
                seed,
                wiggle * base,
            ));
            noisy.push(run("vpm", "box", "cell-centred", 41, seed, 2.0 * base));
            noisy.push(run("exact", "box", "cell-centred", 41, seed, 1e-3 * base));
            let mut no = run("ghost", "box", "cell-centred", 41, seed, 0.0);
            no.status = Status::Skipped;
            noisy.push(no);
        }
        // A curved situation where nothing pairs but lrbp: no entry but lrbp's partner.
        noisy.push(run("lrbp", "disc", "cell-centred", 41, 1, 0.1));
        let s = standings(&[], &noisy, &|_| Layout::CellCentred);
        assert_eq!(s.len(), 2);
        assert_eq!(
            s[0].situation,
            "`mps`, perturbed particles, straight walls, Neumann data"
        );
        let names: Vec<&str> = s[0].entries.iter().map(|e| e.competitor.as_str()).collect();
        assert_eq!(
            names,
            [
                "adami (cell-centred)",
                "mirror (cell-centred)",
                "vpm (cell-centred)",
                "ghost (cell-centred)"
            ]
        );
        let v: Vec<Option<Verdict>> = s[0].entries.iter().map(verdict).collect();
        assert_eq!(
            v,
            [
                Some(Verdict::Beats),
                Some(Verdict::Tie),
                Some(Verdict::Loses),
                None
            ]
        );
        assert_eq!(s[0].entries[3].declined, ["box"]);
        // Three comparisons in the family: the floor 2/2^20 times 3.
        let p = s[0].entries[0].comparison.unwrap().p_holm.unwrap();
        assert_eq!(p, 3.0 * 2.0 / 2f64.powi(20));
        let text = words(&s);
        assert!(
            text.contains("Some treatment beats lrbp in 1 of the 2 situations"),
            "{text}"
        );
        assert!(
            text.contains(
                "**beat lrbp**: adami (cell-centred) (0.5000 [0.5000, 0.5000], Holm p = 5.722e-6)"
            ),
            "{text}"
        );
        assert!(
            text.contains("lrbp wins against vpm (cell-centred) (2.000 [2.000, 2.000], 20 pairs)"),
            "{text}"
        );
        assert!(text.contains("ties: mirror (cell-centred) ("), "{text}");
        assert!(text.contains("box declined by ghost"), "{text}");
        assert!(
            text.contains("curved walls, Neumann data (disc): no treatment beats lrbp."),
            "{text}"
        );
        assert!(!text.contains("exact ("), "{text}");
    }
}

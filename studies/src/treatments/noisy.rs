//! The perturbed-particle half of "Which wall treatment?": for one interior scheme, every
//! (treatment, layout) at every noise radius and grid of `treatments-noisy`, paired with
//! `lrbp` on the same particles (same seed, radius, grid and layout).
//!
//! Entry points: [`rows`] (the comparisons, Holm-adjusted over the interior's whole family),
//! [`full_table`] (one row per comparison, written to files) and [`summary_table`] (one row per
//! shape, treatment and layout, shown in the report).

use std::collections::BTreeMap;

use bcbench_core::Layout;
use bcbench_report::Table;

use super::paired::{ALPHA, Comparison, adjust};
use super::{BASELINE, ordered, registered, treatment};
use crate::stats::median;
use crate::{RunRecord, Status};

/// One (shape, treatment, layout, noise, grid) of the noisy study.
#[derive(Debug, Clone, PartialEq)]
pub struct NoisyRow {
    /// Problem name.
    pub shape: String,
    /// Treatment (a label variant such as `lrbp (paper)` included).
    pub treatment: String,
    /// Lattice layout.
    pub layout: String,
    /// Perturbation radius in units of dr.
    pub noise: f64,
    /// Nodes across.
    pub n: Option<u64>,
    /// Seeds that ran.
    pub seeds: usize,
    /// Seeds that failed.
    pub failed: usize,
    /// Median L2 error over the seeds that ran.
    pub median: Option<f64>,
    /// The paired comparison with lrbp (`None` for lrbp itself or without a partner).
    pub comparison: Option<Comparison>,
    /// Why the pair declined, if it did.
    pub note: String,
}

#[derive(Default)]
struct Group {
    errors: BTreeMap<u64, f64>,
    failed: usize,
    skipped: Option<String>,
}

/// (shape, noise bits, n, treatment, layout): what a comparison is about, in table order.
type Key = (usize, u64, u64, usize, usize);

/// The comparisons of `interior`, shapes in study order, then noise radius and grid
/// ascending, then treatments and layouts in study order; Holm's adjustment runs over every
/// comparison of the interior (the family of its table).
pub fn rows(interior: &str, noisy: &[RunRecord]) -> Vec<NoisyRow> {
    let mine: Vec<&RunRecord> = noisy.iter().filter(|r| r.interior == interior).collect();
    let shapes = ordered(mine.iter().map(|r| r.problem.as_str()));
    let treatments = ordered(mine.iter().map(|r| treatment(r)));
    let layouts = ordered(mine.iter().map(|r| r.layout.as_str()));
    let index = |list: &[&str], v: &str| list.iter().position(|x| *x == v).unwrap_or(0);
    let mut groups: BTreeMap<Key, Group> = BTreeMap::new();
    for r in &mine {
        let key = (
            index(&shapes, &r.problem),
            r.noise.to_bits(),
            r.n.unwrap_or(0),
            index(&treatments, treatment(r)),
            index(&layouts, &r.layout),
        );
        let g = groups.entry(key).or_default();
        match r.status {
            Status::Ok => {
                if let Some(e) = r.l2.filter(|e| e.is_finite()) {
                    g.errors.insert(r.seed, e);
                }
            }
            Status::Failed => g.failed += 1,
            Status::Skipped => g.skipped = Some(r.message.clone()),
        }
    }
    let base_index = treatments.iter().position(|t| *t == BASELINE);
    let mut out: Vec<NoisyRow> = Vec::new();
    for (&(s, noise, n, t, l), g) in &groups {
        let base = base_index.and_then(|b| groups.get(&(s, noise, n, b, l)));
        let comparison = match base {
            Some(base) if Some(t) != base_index => {
                let (a, b): (Vec<f64>, Vec<f64>) = g
                    .errors
                    .iter()
                    .filter_map(|(seed, x)| base.errors.get(seed).map(|y| (*x, *y)))
                    .unzip();
                (!a.is_empty()).then(|| Comparison::of(&a, &b))
            }
            _ => None,
        };
        let values: Vec<f64> = g.errors.values().copied().collect();
        out.push(NoisyRow {
            shape: shapes[s].to_string(),
            treatment: treatments[t].to_string(),
            layout: layouts[l].to_string(),
            noise: f64::from_bits(noise),
            n: (n > 0).then_some(n),
            seeds: values.len(),
            failed: g.failed,
            median: (!values.is_empty()).then(|| median(&values)),
            comparison,
            note: g
                .skipped
                .as_ref()
                .map(|m| format!("skipped: {m}"))
                .unwrap_or_default(),
        });
    }
    adjust(out.iter_mut().filter_map(|r| r.comparison.as_mut()));
    out
}

/// The number of comparisons in `rows` (the Holm family).
pub fn family_size(rows: &[NoisyRow]) -> usize {
    rows.iter()
        .filter(|r| r.comparison.is_some_and(|c| c.p.is_some()))
        .count()
}

fn note_family(table: Table, rows: &[NoisyRow]) -> Table {
    table.note(&format!(
        "paired with lrbp on the same particles (same seed, noise radius, grid and layout): \
         the median over the seeds of the ratio of the L2 errors (below 1: smaller than \
         lrbp's) with its 95% percentile bootstrap interval ({} resamples of the pairs, seed \
         {}), and the two-sided Wilcoxon signed-rank p-value adjusted by Holm's step-down \
         method over the {} comparisons of this interior scheme's table (its family; the \
         unadjusted p of 20 pairs of one sign is the test's floor 2/2^20 and is not shown); \
         `better` / `worse`: the interval lies below / above 1 and the adjusted p < {ALPHA}",
        crate::stats::BOOTSTRAP_RESAMPLES,
        crate::stats::BOOTSTRAP_SEED,
        family_size(rows)
    ))
}

/// Every comparison of one interior scheme (`treatments-noisy-<interior>`).
pub fn full_table(interior: &str, rows: &[NoisyRow], natural: &dyn Fn(&str) -> Layout) -> Table {
    let text = |f: &dyn Fn(&NoisyRow) -> String| rows.iter().map(f).collect::<Vec<_>>();
    let float = |f: &dyn Fn(&NoisyRow) -> Option<f64>| rows.iter().map(f).collect::<Vec<_>>();
    let count = |f: &dyn Fn(&NoisyRow) -> Option<u64>| rows.iter().map(f).collect::<Vec<_>>();
    let cmp = |r: &NoisyRow| r.comparison;
    let table = Table::new(
        &format!("treatments-noisy-{interior}"),
        &format!(
            "Which wall treatment? Perturbed particles, `{interior}` interior scheme: every \
             treatment against lrbp at every noise radius and grid"
        ),
    )
    .text("shape", text(&|r| r.shape.clone()))
    .text("treatment", text(&|r| r.treatment.clone()))
    .text("layout", text(&|r| r.layout.clone()))
    .text(
        "natural layout",
        text(&|r| if is_natural(r, natural) { "yes" } else { "" }.into()),
    )
    .float("noise dr", float(&|r| Some(r.noise)))
    .count("n", count(&|r| r.n))
    .count("seeds ok", count(&|r| Some(r.seeds as u64)))
    .count("seeds failed", count(&|r| Some(r.failed as u64)))
    .float("median L2", float(&|r| r.median))
    .count("pairs", count(&|r| cmp(r).map(|c| c.pairs as u64)))
    .count(
        "seeds beating lrbp",
        count(&|r| cmp(r).map(|c| c.wins as u64)),
    )
    .float(
        "median ratio vs lrbp",
        float(&|r| ratio(r).map(|x| x.median)),
    )
    .float("ratio 95% low", float(&|r| ratio(r).map(|x| x.low)))
    .float("ratio 95% high", float(&|r| ratio(r).map(|x| x.high)))
    .float("Holm p", float(&|r| cmp(r).and_then(|c| c.p_holm)))
    .text(
        "verdict",
        text(&|r| verdict(r).map(|v| v.as_str()).unwrap_or_default().into()),
    )
    .text("note", text(&|r| r.note.clone()));
    note_family(table, rows)
}

fn ratio(r: &NoisyRow) -> Option<crate::stats::RatioCi> {
    r.comparison.and_then(|c| c.ratio)
}

fn verdict(r: &NoisyRow) -> Option<super::paired::Verdict> {
    r.comparison.and_then(|c| c.verdict())
}

fn is_natural(r: &NoisyRow, natural: &dyn Fn(&str) -> Layout) -> bool {
    natural(registered(&r.treatment)).as_str() == r.layout
}

/// The cell the summary shows in full: the finest grid at the middle noise radius.
fn headline(rows: &[NoisyRow]) -> Option<(f64, Option<u64>)> {
    let n = rows.iter().filter_map(|r| r.n).max();
    let mut levels: Vec<f64> = rows.iter().map(|r| r.noise).collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup();
    let level = *levels.get(levels.len().saturating_sub(1) / 2)?;
    Some((level, n))
}

/// One row per (shape, treatment, layout) of one interior scheme
/// (`treatments-noisy-<interior>-summary`): the headline cell in full, and the verdict of
/// every cell in one column.
pub fn summary_table(
    interior: &str,
    rows: &[NoisyRow],
    natural: &dyn Fn(&str) -> Layout,
) -> Option<Table> {
    let (level, n) = headline(rows)?;
    let mut cells: Vec<(u64, Option<u64>)> =
        rows.iter().map(|r| (r.noise.to_bits(), r.n)).collect();
    cells.sort_by(|a, b| {
        f64::from_bits(a.0)
            .total_cmp(&f64::from_bits(b.0))
            .then(a.1.cmp(&b.1))
    });
    cells.dedup();
    let mut keys: Vec<(&str, &str, &str)> = Vec::new();
    for r in rows {
        let k = (r.shape.as_str(), r.treatment.as_str(), r.layout.as_str());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let find = |k: &(&str, &str, &str), noise: u64, n: Option<u64>| {
        rows.iter().find(|r| {
            (r.shape.as_str(), r.treatment.as_str(), r.layout.as_str()) == *k
                && r.noise.to_bits() == noise
                && r.n == n
        })
    };
    let head: Vec<Option<&NoisyRow>> = keys.iter().map(|k| find(k, level.to_bits(), n)).collect();
    let verdicts: Vec<String> = keys
        .iter()
        .map(|k| {
            cells
                .iter()
                .map(|&(noise, n)| match find(k, noise, n) {
                    Some(r) if !r.note.is_empty() => '·',
                    Some(r) => verdict(r).map_or(' ', |v| v.symbol()),
                    None => ' ',
                })
                .collect::<String>()
                .trim_end()
                .to_string()
        })
        .collect();
    let legend = cells
        .iter()
        .map(|&(noise, n)| {
            format!(
                "{} dr n={}",
                f64::from_bits(noise),
                n.map_or_else(|| "?".into(), |n| n.to_string())
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let n_text = n.map_or_else(|| "?".into(), |n| n.to_string());
    let level_text = format!("{}", level);
    let text = |f: &dyn Fn(usize) -> String| (0..keys.len()).map(f).collect::<Vec<_>>();
    let float = |f: &dyn Fn(&NoisyRow) -> Option<f64>| {
        head.iter().map(|r| r.and_then(f)).collect::<Vec<_>>()
    };
    let table = Table::new(
        &format!("treatments-noisy-{interior}-summary"),
        &format!(
            "Which wall treatment? Perturbed particles, `{interior}` interior scheme, against \
             lrbp: {level_text} dr at n = {n_text} in full, the verdict of every noise radius \
             and grid"
        ),
    )
    .text("shape", text(&|k| keys[k].0.into()))
    .text("treatment", text(&|k| keys[k].1.into()))
    .text("layout", text(&|k| keys[k].2.into()))
    .text(
        "natural layout",
        text(&|k| {
            let natural = natural(registered(keys[k].1)).as_str() == keys[k].2;
            String::from(if natural { "yes" } else { "" })
        }),
    )
    .float(
        &format!("median L2 {level_text} dr n={n_text}"),
        float(&|r| r.median),
    )
    .text(
        "median ratio vs lrbp [95% CI]",
        text(&|k| {
            head[k]
                .and_then(|r| r.comparison)
                .map(|c| c.ratio_text())
                .unwrap_or_else(|| "–".into())
        }),
    )
    .float("Holm p", float(&|r| r.comparison.and_then(|c| c.p_holm)))
    .text("verdicts", verdicts)
    .text(
        "note",
        text(&|k| head[k].map(|r| r.note.clone()).unwrap_or_default()),
    )
    .note(&format!(
        "verdicts: one character per cell ({legend}): `+` smaller errors than lrbp, `−` \
         larger, `=` a tie, `·` declined, blank: not compared (lrbp itself, or no partner); \
         every comparison is in `tables/treatments-noisy-{interior}.csv`"
    ));
    Some(note_family(table, rows))
}

//! The part "Which wall treatment?": every registered boundary treatment with every interior
//! scheme on the box, the triangle, the quarter disc and the pentagon
//! (`experiments/treatments.toml`, regular particles, n = 21, 41, 81) and on 20 perturbed
//! layouts at n = 41 (`experiments/treatments-noisy.toml`).
//!
//! Entry points: [`STUDIES`], [`load`], [`tables`], [`section`], and the figure
//! [`crate::figures::cost_figure`].
//!
//! # note
//! One table per interior scheme, one row per (shape, treatment, lattice layout), the rows of
//! a shape ranked by their fluid L2 error at the finest grid, with a mark on the layout the
//! treatment declares natural (the one it was designed for). The noisy columns pair each
//! treatment with `lrbp` on the same seeds and layout (same particles for a given seed), with
//! the two-sided Wilcoxon signed-rank test of [`crate::stats::paired`]. A declined pair keeps
//! its row, with the treatment's reason.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use bcbench_core::Layout;

use crate::ReportError;
use crate::stats::{median, paired};
use crate::{LogError, RunRecord, Status, decode_log};
use bcbench_report::{Chart, ChartSpec, Doc, FigureLink, Part, Table};

/// The added studies, in the order `reproduce` runs them: regular particles, then noisy.
pub const STUDIES: [&str; 2] = ["treatments", "treatments-noisy"];

/// The treatment every other one is compared with.
const BASELINE: &str = "lrbp";

/// The records of `results/<study>/runs.mcap` for each of [`STUDIES`] (empty when a log is
/// missing).
pub fn load(results: &Path) -> Result<[Vec<RunRecord>; 2], ReportError> {
    let mut out: [Vec<RunRecord>; 2] = Default::default();
    for (k, name) in STUDIES.iter().enumerate() {
        let path = results.join(name).join("runs.mcap");
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(source) => {
                return Err(ReportError::Log {
                    path: path.clone(),
                    source: LogError::Io { path, source },
                });
            }
        };
        let runs = decode_log(&bytes).map_err(|source| ReportError::Log {
            path: path.clone(),
            source,
        })?;
        if let Some(r) = runs.iter().find(|r| r.0.experiment != *name) {
            return Err(ReportError::Mismatch {
                path,
                message: format!(
                    "a run of experiment `{}` in the log of `{name}`; run \
                     experiments/{name}.toml (`bcbench reproduce`)",
                    r.0.experiment
                ),
            });
        }
        out[k] = runs.into_iter().map(|r| r.0).collect();
    }
    Ok(out)
}

/// Names in order of first appearance.
fn ordered<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for n in names {
        if !out.contains(&n) {
            out.push(n);
        }
    }
    out
}

/// (interior, boundary, problem, layout): what a row of the tables is about.
type Key<'a> = (&'a str, &'a str, &'a str, &'a str);

/// The treatment a record's row is about: its boundary treatment, or, for a variant the
/// manifest labels itself (`mps-lrbp (paper)`), the label without its `interior-` prefix.
fn treatment(r: &RunRecord) -> &str {
    r.label
        .strip_prefix(r.interior.as_str())
        .and_then(|rest| rest.strip_prefix('-'))
        .filter(|rest| *rest != r.boundary && rest.starts_with(r.boundary.as_str()))
        .unwrap_or(&r.boundary)
}

/// The registered boundary treatment of a row's treatment (`lrbp` for `lrbp (paper)`).
fn registered(treatment: &str) -> &str {
    treatment.split(' ').next().unwrap_or(treatment)
}

/// The key of a record.
fn key(r: &RunRecord) -> Key<'_> {
    (
        r.interior.as_str(),
        treatment(r),
        r.problem.as_str(),
        r.layout.as_str(),
    )
}

/// The finest-grid record of each key of the regular study.
fn finest(regular: &[RunRecord]) -> BTreeMap<Key<'_>, &RunRecord> {
    let mut out: BTreeMap<Key<'_>, &RunRecord> = BTreeMap::new();
    for r in regular {
        let key = key(r);
        let better = out.get(&key).is_none_or(|old| {
            // An ok run beats a skipped one; among ok runs the finest grid wins.
            (r.status == Status::Ok, r.n.unwrap_or(0))
                > (old.status == Status::Ok, old.n.unwrap_or(0))
        });
        if better {
            out.insert(key, r);
        }
    }
    out
}

/// Noisy L2 errors of each key, by seed.
fn noisy_by_seed(noisy: &[RunRecord]) -> BTreeMap<Key<'_>, BTreeMap<u64, f64>> {
    let mut out: BTreeMap<Key<'_>, BTreeMap<u64, f64>> = BTreeMap::new();
    for r in noisy.iter().filter(|r| r.status == Status::Ok) {
        if let Some(e) = r.l2.filter(|e| e.is_finite()) {
            out.entry(key(r)).or_default().insert(r.seed, e);
        }
    }
    out
}

/// One row of a table.
struct Row {
    shape: String,
    treatment: String,
    layout: String,
    natural: bool,
    l2: Option<f64>,
    boundary_l2: Option<f64>,
    order: Option<f64>,
    cost: Option<f64>,
    noisy_median: Option<f64>,
    noisy_failed: u64,
    wins: Option<u64>,
    seeds: Option<u64>,
    p_value: Option<f64>,
    note: String,
}

/// The rows of one interior scheme, shapes in study order, (treatment, layout) pairs ranked
/// by L2; `natural` gives the layout a treatment declares natural.
fn rows(
    interior: &str,
    regular: &[RunRecord],
    noisy: &[RunRecord],
    natural: &dyn Fn(&str) -> Layout,
) -> Vec<Row> {
    let fine = finest(regular);
    let seeds = noisy_by_seed(noisy);
    let shapes = ordered(regular.iter().map(|r| r.problem.as_str()));
    let treatments = ordered(regular.iter().map(treatment));
    let layouts = ordered(regular.iter().map(|r| r.layout.as_str()));
    let mut out = Vec::new();
    for shape in shapes {
        let mut block: Vec<Row> = Vec::new();
        for (&b, &layout) in treatments
            .iter()
            .flat_map(|b| layouts.iter().map(move |l| (b, l)))
        {
            let Some(r) = fine.get(&(interior, b, shape, layout)) else {
                continue;
            };
            let ok = r.status == Status::Ok;
            let mine = seeds.get(&(interior, b, shape, layout));
            let base = seeds.get(&(interior, BASELINE, shape, layout));
            let noisy_failed = noisy
                .iter()
                .filter(|&n| key(n) == (interior, b, shape, layout))
                .filter(|n| n.status == Status::Failed)
                .count() as u64;
            let noisy_median = mine.map(|m| median(&m.values().copied().collect::<Vec<_>>()));
            let (mut wins, mut count, mut p_value) = (None, None, None);
            if let (Some(m), Some(l)) = (mine, base)
                && b != BASELINE
            {
                let (a, c): (Vec<f64>, Vec<f64>) = m
                    .iter()
                    .filter_map(|(s, x)| l.get(s).map(|y| (*x, *y)))
                    .unzip();
                if !a.is_empty() {
                    let p = paired(&a, &c);
                    wins = Some(p.wins_a as u64);
                    count = Some(p.n as u64);
                    p_value = p.wilcoxon.map(|w| w.p_value);
                }
            }
            let note = if ok {
                String::new()
            } else {
                format!("{}: {}", r.status.as_str(), r.message)
            };
            block.push(Row {
                shape: shape.to_string(),
                treatment: b.to_string(),
                layout: layout.to_string(),
                natural: natural(registered(b)).as_str() == layout,
                l2: r.l2.filter(|_| ok),
                boundary_l2: r.boundary_l2.filter(|_| ok),
                order: r.order_l2.filter(|_| ok),
                cost: match (r.setup_s, r.solve_s) {
                    (Some(a), Some(b)) if ok => Some(a + b),
                    _ => None,
                },
                noisy_median,
                noisy_failed,
                wins,
                seeds: count,
                p_value,
                note,
            });
        }
        block.sort_by(|x, y| match (x.l2, y.l2) {
            (Some(a), Some(b)) => a.total_cmp(&b),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => (&x.treatment, &x.layout).cmp(&(&y.treatment, &y.layout)),
        });
        out.extend(block);
    }
    out
}

/// The interior schemes of the regular study, in order of first appearance.
pub fn interiors(regular: &[RunRecord]) -> Vec<String> {
    ordered(regular.iter().map(|r| r.interior.as_str()))
        .into_iter()
        .map(str::to_string)
        .collect()
}

/// The distinct node counts of `records`, ascending, as `21, 41, 81`.
fn node_counts(records: &[RunRecord]) -> String {
    let n: BTreeSet<u64> = records.iter().filter_map(|r| r.n).collect();
    n.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
}

/// One table per interior scheme (`treatments-<interior>`); none when the regular study has
/// no runs. `natural` gives the layout each treatment declares natural (the registry's
/// [`bcbench_harness::Registry::natural_layout`]).
pub fn tables(
    regular: &[RunRecord],
    noisy: &[RunRecord],
    natural: &dyn Fn(&str) -> Layout,
) -> Vec<Table> {
    let finest_n = regular.iter().filter_map(|r| r.n).max().unwrap_or(0);
    let (noisy_n, grids) = (node_counts(noisy), node_counts(regular));
    let natural_list = ordered(regular.iter().map(treatment))
        .iter()
        .map(|b| format!("`{b}` {}", natural(registered(b)).as_str()))
        .collect::<Vec<_>>()
        .join(", ");
    interiors(regular)
        .iter()
        .map(|interior| {
            let rows = rows(interior, regular, noisy, natural);
            let text = |f: fn(&Row) -> String| rows.iter().map(f).collect::<Vec<_>>();
            let float = |f: fn(&Row) -> Option<f64>| rows.iter().map(f).collect::<Vec<_>>();
            let count = |f: fn(&Row) -> Option<u64>| rows.iter().map(f).collect::<Vec<_>>();
            Table::new(
                &format!("treatments-{interior}"),
                &format!(
                    "Which wall treatment? Every treatment with the `{interior}` interior scheme, \
                     ranked per shape by the fluid L2 error"
                ),
            )
            .text("shape", text(|r| r.shape.clone()))
            .text("treatment", text(|r| r.treatment.clone()))
            .text("layout", text(|r| r.layout.clone()))
            .text(
                "natural layout",
                text(|r| if r.natural { "yes" } else { "" }.to_string()),
            )
            .float(&format!("L2 n={finest_n}"), float(|r| r.l2))
            .float(
                &format!("boundary L2 n={finest_n}"),
                float(|r| r.boundary_l2),
            )
            .float("order L2", float(|r| r.order))
            .float(&format!("setup+solve s n={finest_n}"), float(|r| r.cost))
            .float("noisy median L2", float(|r| r.noisy_median))
            .count("noisy failed", count(|r| Some(r.noisy_failed)))
            .count("seeds beating lrbp", count(|r| r.wins))
            .count("seeds paired", count(|r| r.seeds))
            .float("Wilcoxon p vs lrbp", float(|r| r.p_value))
            .text("note", text(|r| r.note.clone()))
            .note(&format!(
                "regular particles, n = {grids}: L2 and boundary L2 are the relative errors \
                 (Eqs. 29–30) at the finest grid, the order the least-squares slope of log L2 \
                 against log dr over the grids, setup+solve the wall time of that run"
            ))
            .note(&format!(
                "noisy: 20 seeds of 0.1 dr noise at n = {noisy_n}; the median L2 over the seeds, \
                 the seeds on which the treatment has a smaller L2 than lrbp on the same \
                 particles, and the two-sided Wilcoxon signed-rank p-value of the paired errors \
                 (exact for up to 25 pairs without ties)"
            ))
            .note(&format!(
                "layout: the lattice of the run, vertex-centred (nodes on the walls, removed) or \
                 cell-centred (walls half a spacing outside the outermost rows); `natural layout` \
                 marks the one the treatment declares it was designed for ({natural_list}), and \
                 the noisy columns pair each treatment with lrbp on the same layout"
            ))
            .note(
                "the `exact` rows are the reference, what the interior scheme alone gives: \
                 lattice wall sites carrying the exact pressure (methods/exact), so that every \
                 fluid particle of a regular lattice sees its complete support and nothing is \
                 lost at the wall; it reads the exact solution and is not a usable treatment",
            )
        })
        .collect()
}

/// The part, given its tables (one per interior scheme, each a section with its chart) and
/// its figure (`None`: not drawn).
pub fn section(
    tables: &[Table],
    figure: Option<FigureLink>,
    regular: &[RunRecord],
    noisy: &[RunRecord],
) -> Part {
    let mut out = Doc::new("treatments", "7. Which wall treatment?");
    if regular.is_empty() {
        out.push_str(
            "Not run: `results/treatments/runs.mcap` is missing (`bcbench reproduce` runs \
             `experiments/treatments.toml` and `experiments/treatments-noisy.toml`).\n\n",
        );
        return out.finish();
    }
    let count = |runs: &[RunRecord], s: Status| runs.iter().filter(|r| r.status == s).count();
    let _ = writeln!(
        out,
        "Every registered boundary treatment with every interior scheme, on the same particles, \
         solver and metrics: the Taylor–Green pressure (Section 3) with its exact Neumann data \
         on the box, the triangle, the quarter disc and the conformance battery's pentagon. \
         Regular particles: {} runs ({} ok, {} failed, {} declined); 20 perturbed layouts: {} \
         runs ({} ok, {} failed, {} declined). A declined pair names the capability the \
         treatment lacks; the known limitations are explained in the plugin READMEs. One \
         section per interior scheme.\n",
        regular.len(),
        count(regular, Status::Ok),
        count(regular, Status::Failed),
        count(regular, Status::Skipped),
        noisy.len(),
        count(noisy, Status::Ok),
        count(noisy, Status::Failed),
        count(noisy, Status::Skipped),
    );
    if let Some(f) = figure {
        out.figure(f);
    }
    for (k, t) in tables.iter().enumerate() {
        let interior = t.name.strip_prefix("treatments-").unwrap_or(&t.name);
        out.section(&format!(
            "7.{} With the `{interior}` interior scheme",
            k + 1
        ));
        out.table(t);
        let column = |prefix: &str| {
            (t.columns.iter().map(|c| c.0.as_str())).find(|name| name.starts_with(prefix))
        };
        if let (Some(l2), Some(cost)) = (column("L2 n="), column("setup+solve s")) {
            let spec = ChartSpec {
                x: (cost, true),
                y: (l2, true),
                series: &["treatment"],
                case: &["shape", "treatment", "layout"],
                lines: false,
            };
            let title = format!("{l2} against {cost}, {interior} interior scheme");
            if let Some(c) = Chart::from_table(t, &format!("cost-{interior}"), &title, spec) {
                out.chart(c);
            }
        }
    }
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_report::Block;

    /// Mirror particles on the cell-centred lattice, the others on the vertex-centred one.
    fn natural(b: &str) -> Layout {
        if b == "mirror" {
            Layout::CellCentred
        } else {
            Layout::VertexCentred
        }
    }

    fn record(b: &str, shape: &str, n: u64, seed: u64, l2: f64) -> RunRecord {
        RunRecord {
            experiment: "treatments".into(),
            boundary: b.into(),
            interior: "mps".into(),
            problem: shape.into(),
            layout: "vertex-centred".into(),
            n: Some(n),
            seed,
            l2: Some(l2),
            boundary_l2: Some(2.0 * l2),
            order_l2: Some(1.0),
            setup_s: Some(0.5),
            solve_s: Some(0.25),
            status: Status::Ok,
            ..RunRecord::default()
        }
    }

    #[test]
    fn rows_rank_by_l2_keep_declined_pairs_and_pair_seeds_with_lrbp() {
        let mut regular = vec![
            record("vpm", "box", 41, 0, 0.1),
            record("lrbp", "box", 41, 0, 0.01),
            record("vpm", "box", 21, 0, 0.2),
        ];
        let mut declined = record("mirror", "box", 41, 0, 0.0);
        declined.status = Status::Skipped;
        declined.message = "concave corner".into();
        regular.push(declined);
        let noisy: Vec<RunRecord> = (1..=5)
            .flat_map(|s| {
                [
                    record("lrbp", "box", 41, s, 0.0625 * s as f64),
                    record("vpm", "box", 41, s, 0.125 * s as f64),
                ]
            })
            .collect();
        let t = &tables(&regular, &noisy, &natural)[0];
        assert_eq!(t.name, "treatments-mps");
        assert_eq!(t.text_at("treatment", 0), Some("lrbp"));
        assert_eq!(t.text_at("treatment", 1), Some("vpm"));
        assert_eq!(t.text_at("treatment", 2), Some("mirror"));
        assert_eq!(t.number("L2 n=41", 1), Some(0.1));
        assert_eq!(t.number("setup+solve s n=41", 1), Some(0.75));
        assert_eq!(t.number("noisy median L2", 1), Some(0.375));
        assert_eq!(t.number("seeds beating lrbp", 1), Some(0.0));
        assert_eq!(t.number("seeds paired", 1), Some(5.0));
        // 5 pairs, all of one sign, no ties: the exact two-sided p-value is 2/2⁵.
        assert_eq!(t.number("Wilcoxon p vs lrbp", 1), Some(0.0625));
        assert_eq!(t.number("Wilcoxon p vs lrbp", 0), None);
        assert_eq!(t.number("L2 n=41", 2), None);
        assert_eq!(t.text_at("note", 2), Some("skipped: concave corner"));
        let part = section(std::slice::from_ref(t), None, &regular, &noisy);
        assert_eq!(part.title, "7. Which wall treatment?");
        assert_eq!(part.sections[0].title, "7.1 With the `mps` interior scheme");
        assert!(matches!(&part.sections[0].blocks[0], Block::Table(x) if x == t));
        let Some(Block::Chart(c)) = part.sections[0].blocks.get(1) else {
            panic!("a chart of the table: {:?}", part.sections[0].blocks);
        };
        assert_eq!(c.series[0].label, "lrbp");
        assert_eq!(
            c.series[0].points[0].case,
            "shape box, treatment lrbp, layout vertex-centred"
        );
        let empty = section(&[], None, &[], &[]);
        assert!(matches!(&empty.intro[0], Block::Text(t) if t.contains("Not run")));
    }

    #[test]
    fn each_layout_is_a_row_the_natural_one_is_marked_and_seeds_pair_within_a_layout() {
        let cell = |mut r: RunRecord| {
            r.layout = "cell-centred".into();
            r
        };
        let regular = vec![
            record("mirror", "box", 41, 0, 0.2),
            cell(record("mirror", "box", 41, 0, 0.02)),
            record("lrbp", "box", 41, 0, 0.01),
        ];
        // lrbp has no cell-centred noisy runs: the cell-centred mirror row pairs with nothing.
        let noisy: Vec<RunRecord> = (1..=5)
            .flat_map(|s| {
                [
                    record("lrbp", "box", 41, s, 0.1),
                    record("mirror", "box", 41, s, 0.2),
                    cell(record("mirror", "box", 41, s, 0.05)),
                ]
            })
            .collect();
        let t = &tables(&regular, &noisy, &natural)[0];
        let row = |k: usize| {
            (
                t.text_at("treatment", k).unwrap(),
                t.text_at("layout", k).unwrap(),
                t.text_at("natural layout", k).unwrap(),
            )
        };
        assert_eq!(row(0), ("lrbp", "vertex-centred", "yes"));
        assert_eq!(row(1), ("mirror", "cell-centred", "yes"));
        assert_eq!(row(2), ("mirror", "vertex-centred", ""));
        assert_eq!(t.number("seeds paired", 1), None);
        assert_eq!(t.number("seeds paired", 2), Some(5.0));
        assert!(t.notes.iter().any(|n| n.contains("`mirror` cell-centred")));
    }
}

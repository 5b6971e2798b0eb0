//! The part "Which wall treatment?": every registered boundary treatment with every interior
//! scheme on every shape of `experiments/treatments.toml` (regular particles, four grids) and
//! of `experiments/treatments-noisy.toml` (perturbed particles: three noise radii, two grids,
//! 20 seeds each), and the timing study `experiments/timing.toml` (repeated solves). Beside
//! the paper's Taylor–Green problems (box, triangle, quarter disc, the battery's pentagon), the
//! problems that separate treatments: a skew solution on the box, a convex off-lattice
//! hexagon, a disc and a sector, with Neumann and mixed data.
//!
//! Entry points: [`STUDIES`], [`load`], [`tables`], [`section`], and the figure
//! [`crate::figures::cost_figure`]. The modules: [`paired`] (one comparison with lrbp and its
//! verdict), [`noisy`] (the perturbed-particle tables), [`ranking`] (the ranking in words that
//! opens the part) and [`timing`] (the timing table).
//!
//! # note
//! One table per interior scheme, one row per (shape, treatment, lattice layout), the rows of
//! a shape ranked by their fluid L2 error at the finest grid, with a mark on the layout the
//! treatment declares natural (the one it was designed for), and the order as the
//! least-squares slope of log L2 against log dr over the grids with its Student-t fit
//! interval ([`crate::stats::order_fit`]). The perturbed-particle tables pair each treatment
//! with `lrbp` on the same seeds and layout (same particles for a given seed). A declined
//! pair keeps its row, with the treatment's reason.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use bcbench_core::Layout;

use crate::ReportError;
use crate::stats::{OrderFit, order_fit};
use crate::{LogError, RunRecord, Status, decode_log};

pub mod noisy;
pub mod paired;
pub mod ranking;
pub mod timing;
use bcbench_report::{Chart, ChartSpec, Doc, FigureLink, Part, Table};

/// The added studies, in the order `reproduce` runs them: regular particles, noisy ones, then
/// the timing study.
pub const STUDIES: [&str; 3] = ["treatments", "treatments-noisy", "timing"];

/// The fewest grids an order's interval is shown for.
pub const MIN_ORDER_GRIDS: usize = 4;

/// The treatment every other one is compared with.
const BASELINE: &str = "lrbp";

/// The records of `results/<study>/runs.mcap` for each of [`STUDIES`] (empty when a log is
/// missing).
pub fn load(results: &Path) -> Result<[Vec<RunRecord>; 3], ReportError> {
    let mut out: [Vec<RunRecord>; 3] = Default::default();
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

/// The order fit of every key of the regular study over its successful grids.
fn fits(regular: &[RunRecord]) -> BTreeMap<Key<'_>, OrderFit> {
    let mut points: BTreeMap<Key<'_>, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for r in regular.iter().filter(|r| r.status == Status::Ok) {
        if let (Some(dr), Some(e)) = (r.dr, r.l2) {
            let p = points.entry(key(r)).or_default();
            p.0.push(dr);
            p.1.push(e);
        }
    }
    points
        .into_iter()
        .filter_map(|(k, (dr, e))| order_fit(&dr, &e, 0.95).map(|f| (k, f)))
        .collect()
}

/// One row of a table.
struct Row {
    shape: String,
    treatment: String,
    layout: String,
    natural: bool,
    l2: Option<f64>,
    boundary_l2: Option<f64>,
    order: Option<OrderFit>,
    cost: Option<f64>,
    note: String,
}

/// The rows of one interior scheme, shapes in study order, (treatment, layout) pairs ranked
/// by L2; `natural` gives the layout a treatment declares natural.
fn rows(interior: &str, regular: &[RunRecord], natural: &dyn Fn(&str) -> Layout) -> Vec<Row> {
    let fine = finest(regular);
    let fits = fits(regular);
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
                order: fits
                    .get(&(interior, b, shape, layout))
                    .copied()
                    .filter(|_| ok),
                cost: match (r.setup_s, r.solve_s) {
                    (Some(a), Some(b)) if ok => Some(a + b),
                    _ => None,
                },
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

/// The noise radii of `records`, ascending, as `0.05, 0.1, 0.2`.
fn noise_levels(records: &[RunRecord]) -> String {
    let mut v: Vec<f64> = records.iter().map(|r| r.noise).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(", ")
}

/// The number of distinct seeds of `records`.
fn seed_count(records: &[RunRecord]) -> usize {
    records
        .iter()
        .map(|r| r.seed)
        .collect::<BTreeSet<_>>()
        .len()
}

/// The tables of every interior scheme: `treatments-<interior>` (regular particles), then,
/// with noisy runs, `treatments-noisy-<interior>` (every paired comparison) and
/// `treatments-noisy-<interior>-summary` (the one shown); none when the regular study has no
/// runs. `natural` gives the layout each treatment declares natural (the registry's
/// [`bcbench_harness::Registry::natural_layout`]).
pub fn tables(
    regular: &[RunRecord],
    noisy: &[RunRecord],
    natural: &dyn Fn(&str) -> Layout,
) -> Vec<Table> {
    let finest_n = regular.iter().filter_map(|r| r.n).max().unwrap_or(0);
    let grids = node_counts(regular);
    let natural_list = ordered(regular.iter().map(treatment))
        .iter()
        .map(|b| format!("`{b}` {}", natural(registered(b)).as_str()))
        .collect::<Vec<_>>()
        .join(", ");
    let mut out = Vec::new();
    for interior in interiors(regular) {
        let rows = rows(&interior, regular, natural);
        let text = |f: fn(&Row) -> String| rows.iter().map(f).collect::<Vec<_>>();
        let float = |f: &dyn Fn(&Row) -> Option<f64>| rows.iter().map(f).collect::<Vec<_>>();
        let count = |f: fn(&Row) -> Option<u64>| rows.iter().map(f).collect::<Vec<_>>();
        let interval = |r: &Row| {
            r.order
                .filter(|f| f.grids >= MIN_ORDER_GRIDS)
                .and_then(|f| f.interval)
        };
        out.push(
            Table::new(
                &format!("treatments-{interior}"),
                &format!(
                    "Which wall treatment? Every treatment with the `{interior}` interior \
                     scheme, ranked per shape by the fluid L2 error"
                ),
            )
            .text("shape", text(|r| r.shape.clone()))
            .text("treatment", text(|r| r.treatment.clone()))
            .text("layout", text(|r| r.layout.clone()))
            .text(
                "natural layout",
                text(|r| if r.natural { "yes" } else { "" }.to_string()),
            )
            .float(&format!("L2 n={finest_n}"), float(&|r| r.l2))
            .float(
                &format!("boundary L2 n={finest_n}"),
                float(&|r| r.boundary_l2),
            )
            .float("order L2", float(&|r| r.order.map(|f| f.order)))
            .float("order 95% low", float(&|r| interval(r).map(|i| i.0)))
            .float("order 95% high", float(&|r| interval(r).map(|i| i.1)))
            .count("grids", count(|r| r.order.map(|f| f.grids as u64)))
            .float(&format!("setup+solve s n={finest_n}"), float(&|r| r.cost))
            .text("note", text(|r| r.note.clone()))
            .note(&format!(
                "regular particles, n = {grids}: L2 and boundary L2 are the relative errors \
                 (Eqs. 29–30) at the finest grid; the order is the least-squares slope of \
                 log L2 against log dr over the grids that ran, with its 95% fit interval over \
                 those grids (slope ± t(0.95, k − 2) × its standard error from the residuals \
                 of k grids: it says how straight the points lie, not how the order varies \
                 over seeds or offsets; shown from {MIN_ORDER_GRIDS} grids); setup+solve is \
                 the wall time of the finest run, a single run: the repeated timings are the \
                 timing table's"
            ))
            .note(&format!(
                "layout: the lattice of the run, vertex-centred (nodes on the walls, removed) \
                 or cell-centred (walls half a spacing outside the outermost rows); `natural \
                 layout` marks the one the treatment declares it was designed for \
                 ({natural_list})"
            ))
            .note(
                "the `exact` rows are the reference, what the interior scheme alone gives: \
                 lattice wall sites carrying the exact pressure (methods/exact), so that every \
                 fluid particle of a regular lattice sees its complete support and nothing is \
                 lost at the wall; it reads the exact solution and is not a usable treatment",
            ),
        );
        let noisy_rows = noisy::rows(&interior, noisy);
        if !noisy_rows.is_empty() {
            out.push(noisy::full_table(&interior, &noisy_rows, natural));
            out.extend(noisy::summary_table(&interior, &noisy_rows, natural));
        }
    }
    out
}

/// The part, given its tables ([`tables`] and [`timing::table`]: per interior scheme a
/// section with its regular table and its chart and one with its perturbed-particle summary,
/// then the timing section) and its figure (`None`: not drawn). It opens with the ranking in words
/// ([`ranking::words`]).
pub fn section(
    tables: &[Table],
    figure: Option<FigureLink>,
    regular: &[RunRecord],
    noisy: &[RunRecord],
    natural: &dyn Fn(&str) -> Layout,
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
    let shapes = ordered(regular.iter().map(|r| r.problem.as_str())).join(", ");
    let _ = writeln!(
        out,
        "Every registered boundary treatment with every interior scheme, on the same particles, \
         solver and metrics, on the shapes {shapes} (their solutions and boundary data in \
         `experiments/treatments.toml`). Since Taylor–Green has q = 0 on every wall and is \
         even about each, the skew solution has non-zero Neumann data on every wall and no \
         symmetry about any, on the box, a convex hexagon off the lattice, a disc and a \
         sector. Regular particles at n = {}: {} runs ({} ok, {} \
         failed, {} declined); perturbed particles ({} seeds at each noise radius {} dr and \
         n = {}): {} runs ({} ok, {} failed, {} declined). A declined pair names the capability \
         the treatment lacks; the known limitations are explained in the plugin READMEs. Two \
         sections per interior scheme, regular then perturbed particles, and the timings.\n",
        node_counts(regular),
        regular.len(),
        count(regular, Status::Ok),
        count(regular, Status::Failed),
        count(regular, Status::Skipped),
        seed_count(noisy),
        noise_levels(noisy),
        node_counts(noisy),
        noisy.len(),
        count(noisy, Status::Ok),
        count(noisy, Status::Failed),
        count(noisy, Status::Skipped),
    );
    out.push_str(&ranking::words(&ranking::standings(
        regular, noisy, natural,
    )));
    if let Some(f) = figure {
        out.figure(f);
    }
    let mut k = 0;
    for t in tables {
        let Some(interior) = t.name.strip_prefix("treatments-") else {
            continue;
        };
        if interior.starts_with("noisy-") {
            continue;
        }
        k += 1;
        out.section(&format!("7.{k} With the `{interior}` interior scheme"));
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
        let summary = format!("treatments-noisy-{interior}-summary");
        if let Some(s) = tables.iter().find(|t| t.name == summary) {
            k += 1;
            out.section(&format!(
                "7.{k} Perturbed particles, `{interior}` interior scheme"
            ));
            out.table(s);
        }
    }
    if let Some(t) = tables.iter().find(|t| t.name == timing::TABLE) {
        k += 1;
        out.section(&format!("7.{k} Timings"));
        out.push_str(&timing::text(t));
        out.table(t);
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
            shape: "rectangle(x0=0, y0=0, x1=1, y1=1)".into(),
            bc: "neumann".into(),
            layout: "vertex-centred".into(),
            n: Some(n),
            dr: Some(1.0 / (n - 1) as f64),
            seed,
            l2: Some(l2),
            boundary_l2: Some(2.0 * l2),
            setup_s: Some(0.5),
            solve_s: Some(0.25),
            status: Status::Ok,
            ..RunRecord::default()
        }
    }

    #[test]
    fn rows_rank_by_l2_fit_orders_keep_declined_pairs_and_pair_seeds_with_lrbp() {
        // vpm on four grids with L2 = 160 dr² exactly: order 2 with a zero-width interval.
        let mut regular: Vec<RunRecord> = [11u64, 21, 31, 41]
            .iter()
            .map(|&n| record("vpm", "box", n, 0, 160.0 / ((n - 1) * (n - 1)) as f64))
            .collect();
        regular.push(record("lrbp", "box", 41, 0, 0.01));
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
        let all = tables(&regular, &noisy, &natural);
        let names: Vec<&str> = all.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "treatments-mps",
                "treatments-noisy-mps",
                "treatments-noisy-mps-summary"
            ]
        );
        let t = &all[0];
        assert_eq!(t.text_at("treatment", 0), Some("lrbp"));
        assert_eq!(t.text_at("treatment", 1), Some("vpm"));
        assert_eq!(t.text_at("treatment", 2), Some("mirror"));
        assert!((t.number("L2 n=41", 1).unwrap() - 0.1).abs() < 1e-15);
        assert_eq!(t.number("setup+solve s n=41", 1), Some(0.75));
        assert!((t.number("order L2", 1).unwrap() - 2.0).abs() < 1e-12);
        let (lo, hi) = (t.number("order 95% low", 1), t.number("order 95% high", 1));
        assert!(hi.unwrap() - lo.unwrap() < 1e-10, "{lo:?} {hi:?}");
        assert_eq!(t.number("grids", 1), Some(4.0));
        // One grid: no order, no interval.
        assert_eq!(t.number("order L2", 0), None);
        assert_eq!(t.number("L2 n=41", 2), None);
        assert_eq!(t.text_at("note", 2), Some("skipped: concave corner"));
        let full = &all[1];
        assert_eq!(full.text_at("treatment", 1), Some("vpm"));
        assert_eq!(full.number("pairs", 1), Some(5.0));
        assert_eq!(full.number("seeds beating lrbp", 1), Some(0.0));
        assert_eq!(full.number("median ratio vs lrbp", 1), Some(2.0));
        assert_eq!(full.number("median L2", 1), Some(0.375));
        // 5 pairs of one sign: p = 2/2⁵, alone in its family, so not below 0.05: a tie.
        assert_eq!(full.number("Holm p", 1), Some(0.0625));
        assert_eq!(full.text_at("verdict", 1), Some("tie"));
        assert_eq!(full.number("Holm p", 0), None);
        let summary = &all[2];
        assert_eq!(summary.text_at("verdicts", 1), Some("="));
        assert_eq!(
            summary.text_at("median ratio vs lrbp [95% CI]", 1),
            Some("2.000 [2.000, 2.000]")
        );
        let part = section(&all, None, &regular, &noisy, &natural);
        assert_eq!(part.title, "7. Which wall treatment?");
        assert!(
            part.intro
                .iter()
                .any(|b| matches!(b, Block::Text(x) if x.contains("Ranking, generated")))
        );
        assert_eq!(part.sections.len(), 2);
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
        assert_eq!(
            part.sections[1].title,
            "7.2 Perturbed particles, `mps` interior scheme"
        );
        assert!(matches!(&part.sections[1].blocks[0], Block::Table(x) if x == summary));
        let empty = section(&[], None, &[], &[], &natural);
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
        let all = tables(&regular, &noisy, &natural);
        let t = &all[0];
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
        assert!(t.notes.iter().any(|n| n.contains("`mirror` cell-centred")));
        let full = &all[1];
        let find = |layout: &str| {
            (0..3)
                .find(|&k| {
                    full.text_at("treatment", k) == Some("mirror")
                        && full.text_at("layout", k) == Some(layout)
                })
                .unwrap()
        };
        assert_eq!(full.number("pairs", find("vertex-centred")), Some(5.0));
        assert_eq!(full.number("pairs", find("cell-centred")), None);
        assert_eq!(
            full.text_at("natural layout", find("cell-centred")),
            Some("yes")
        );
    }
}

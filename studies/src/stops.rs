//! "Where each treatment stops": the corner-angle study (`experiments/corners.toml`), the
//! thin-domain study (`experiments/thin.toml`), one table each, and the pass rate on random
//! shapes (`experiments/generator.toml`).
//!
//! A row is a treatment with its interior and a kind of boundary data; a column is a shape
//! of the study (a wedge angle or a re-entrant corner, a channel height). A cell holds the
//! order of the median L2 error over the lattice offsets when every run solved, `skip` when
//! the treatment's declared capabilities exclude the shape (the harness skipped every run
//! with the treatment's reason), `declined k/m` when the treatment declined `k` of the `m`
//! runs itself, and `FAIL k/m` when `k` runs failed: a failure inside the declared
//! capabilities, a defect. The last column states where the treatment stops: the first shape,
//! from the mildest to the sharpest, on which not every run solved.
//!
//! On random shapes a row is a treatment with its interior and a kind of data, and a shape
//! *passes* when every run solves and the order of the median L2 error is at least
//! [`PASS_ORDER`]; the pass rate over the shapes inside the treatment's capabilities carries
//! its Wilson 95% interval.
//!
//! Entry point: [`build`]; each table is left out when its log is missing.

use std::collections::BTreeMap;
use std::path::Path;

use bcbench_core::global_order;
use bcbench_report::{Doc, Table, TableFiles};

use crate::{ReportError, RunRecord, Status, stats};

/// The experiments of this part, in the order they are shown.
pub const STOP_EXPERIMENTS: [&str; 3] = ["corners", "thin", "generator"];

/// The order of the median L2 error at which a random shape passes: the lower of the two
/// bounds the corner study sets for LRBP (1.7 with least squares, 1.5 with MPS), so that a
/// second-order method passes on a shape where it is still pre-asymptotic and a first-order
/// one does not.
pub const PASS_ORDER: f64 = 1.5;

/// The tables this part wrote.
pub struct Stops {
    /// Whether any of the logs was found (else nothing was written).
    pub found: bool,
    /// Its tables.
    pub tables: Vec<TableFiles>,
}

/// The records of `results/<name>/runs.mcap`, if it exists.
fn load(results: &Path, name: &str) -> Result<Option<Vec<RunRecord>>, ReportError> {
    Ok(crate::load_experiment(results, name)?
        .map(|(runs, _)| runs.into_iter().map(|r| r.0).collect()))
}

/// A problem name `family-parameter-data` (`wedge-45-mixed`) split into its parts.
fn parts(problem: &str) -> Option<(&str, &str, &str)> {
    let (rest, data) = problem.rsplit_once('-')?;
    let (family, parameter) = rest.rsplit_once('-')?;
    Some((family, parameter, data))
}

/// The column heading of a shape.
fn heading(family: &str, parameter: &str) -> String {
    match family {
        "wedge" => format!("{parameter}°"),
        "reentrant" => format!("{parameter}° re-entrant"),
        "channel" => format!("{parameter} dr₀"),
        _ => format!("{family} {parameter}"),
    }
}

/// What the runs of one method on one shape came to.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Outcome {
    /// `k` of `m` runs failed inside the declared capabilities.
    Failed(usize, usize),
    /// Every run was skipped as outside the declared capabilities.
    Outside,
    /// The treatment declined `k` of `m` runs itself.
    Declined(usize, usize),
    /// Every run inside the declared capabilities solved, and `outside` of the `m` runs
    /// were skipped as outside them (the coarse grids of a shape thinner than the treatment
    /// supports, say): the order of the median error over the offsets, over the grids
    /// inside, if it has one.
    Solved {
        /// The order of the median L2 error over the grids inside.
        order: Option<f64>,
        /// How many grids it is fitted over.
        grids: usize,
        /// Runs outside the declared capabilities.
        outside: usize,
        /// All runs.
        runs: usize,
    },
}

/// Whether a skipped run was skipped by the harness as outside the declared capabilities
/// (rather than declined by the treatment itself).
fn is_outside(r: &RunRecord) -> bool {
    r.status == Status::Skipped && r.message.contains("does not support")
}

/// The outcome of one shape's runs.
fn outcome(runs: &[&RunRecord]) -> Outcome {
    let m = runs.len();
    let failed = runs.iter().filter(|r| r.status == Status::Failed).count();
    if failed > 0 {
        return Outcome::Failed(failed, m);
    }
    let outside = runs.iter().filter(|r| is_outside(r)).count();
    if outside == m {
        return Outcome::Outside;
    }
    let declined = runs
        .iter()
        .filter(|r| r.status == Status::Skipped && !is_outside(r))
        .count();
    if declined > 0 {
        return Outcome::Declined(declined, m);
    }
    // Every run inside solved: the order of the median over the offsets, grid by grid.
    let mut by_dr: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    for r in runs.iter().filter(|r| !is_outside(r)) {
        if let (Some(dr), Some(e)) = (r.dr, r.l2) {
            by_dr.entry(dr.to_bits()).or_default().push(e);
        }
    }
    let (h, e): (Vec<f64>, Vec<f64>) = by_dr
        .into_iter()
        .map(|(dr, v)| (f64::from_bits(dr), crate::stats::median(&v)))
        .unzip();
    Outcome::Solved {
        order: global_order(&h, &e),
        grids: h.len(),
        outside,
        runs: m,
    }
}

/// The cell of one shape: its runs' statuses and the order of their median error; `true`
/// when every run solved.
fn cell(runs: &[&RunRecord]) -> (String, bool) {
    match outcome(runs) {
        Outcome::Failed(k, m) => (format!("FAIL {k}/{m}"), false),
        Outcome::Outside => ("skip".into(), false),
        Outcome::Declined(k, m) => (format!("declined {k}/{m}"), false),
        Outcome::Solved {
            order,
            outside,
            runs,
            ..
        } => {
            let order = order.map_or_else(|| "ok".into(), |o| format!("{o:.2}"));
            if outside == 0 {
                (order, true)
            } else {
                (
                    format!("outside {outside}/{runs}, {order} on the rest"),
                    false,
                )
            }
        }
    }
}

/// The fewest grids inside the declared capabilities on which a random shape is judged: an
/// order over fewer says little.
const PASS_GRIDS: usize = 3;

/// The label of a run's method: its manifest label, else `boundary/interior`.
fn method_label(r: &RunRecord) -> String {
    if r.label.is_empty() {
        format!("{}/{}", r.boundary, r.interior)
    } else {
        r.label.clone()
    }
}

/// One row of the random-shape table: how a method fared over the shapes under one kind of
/// data.
#[derive(Debug, Default)]
struct PassRow {
    shapes: usize,
    outside: usize,
    declined: usize,
    failed: usize,
    passed: usize,
    /// `(order, shape)` of every shape where all runs solved.
    orders: Vec<(f64, String)>,
}

impl PassRow {
    /// Shapes inside the declared capabilities: the denominator of the pass rate.
    fn inside(&self) -> usize {
        self.shapes - self.outside
    }
}

/// The random-shape table: per method and data, the shapes inside its capabilities, how many
/// pass, the rate with its Wilson 95% interval, and the median and lowest order; with the
/// rows, for the words.
fn pass_table(
    name: &str,
    title: &str,
    runs: &[RunRecord],
) -> (Table, Vec<(String, String, PassRow)>) {
    let mut groups: BTreeMap<(String, String), BTreeMap<String, Vec<&RunRecord>>> = BTreeMap::new();
    let mut order: Vec<(String, String)> = Vec::new();
    for r in runs {
        let Some((_, _, data)) = parts(&r.problem) else {
            continue;
        };
        let key = (method_label(r), data.to_string());
        if !order.contains(&key) {
            order.push(key.clone());
        }
        groups
            .entry(key)
            .or_default()
            .entry(r.problem.clone())
            .or_default()
            .push(r);
    }
    let mut rows = Vec::new();
    for key in order {
        let mut row = PassRow::default();
        for (shape, runs) in &groups[&key] {
            row.shapes += 1;
            match outcome(runs) {
                Outcome::Outside => row.outside += 1,
                Outcome::Solved { grids, .. } if grids < PASS_GRIDS => row.outside += 1,
                Outcome::Declined(..) => row.declined += 1,
                Outcome::Failed(..) => row.failed += 1,
                Outcome::Solved { order, .. } => {
                    if let Some(o) = order {
                        row.orders.push((o, shape.clone()));
                        if o >= PASS_ORDER {
                            row.passed += 1;
                        }
                    }
                }
            }
        }
        row.orders.sort_by(|a, b| a.0.total_cmp(&b.0));
        rows.push((key.0, key.1, row));
    }
    let text = |f: &dyn Fn(&PassRow) -> String| rows.iter().map(|r| f(&r.2)).collect::<Vec<_>>();
    let t = Table::new(name, title)
        .text("method", rows.iter().map(|r| r.0.clone()).collect())
        .text("data", rows.iter().map(|r| r.1.clone()).collect())
        .count("shapes", rows.iter().map(|r| Some(r.2.shapes as u64)).collect())
        .count("outside", rows.iter().map(|r| Some(r.2.outside as u64)).collect())
        .count("declined", rows.iter().map(|r| Some(r.2.declined as u64)).collect())
        .count("failed", rows.iter().map(|r| Some(r.2.failed as u64)).collect())
        .text("passed", text(&|r| format!("{}/{}", r.passed, r.inside())))
        .text(
            "pass rate [95% CI]",
            text(&|r| {
                stats::wilson_interval(r.passed as u64, r.inside() as u64, stats::Z95).map_or_else(
                    || "–".into(),
                    |(lo, hi)| {
                        format!(
                            "{:.0}% [{:.0}, {:.0}]",
                            100.0 * r.passed as f64 / r.inside() as f64,
                            100.0 * lo,
                            100.0 * hi
                        )
                    },
                )
            }),
        )
        .float(
            "median order",
            rows.iter()
                .map(|r| {
                    let o: Vec<f64> = r.2.orders.iter().map(|o| o.0).collect();
                    (!o.is_empty()).then(|| crate::stats::median(&o))
                })
                .collect(),
        )
        .text(
            "lowest order (shape)",
            text(&|r| {
                r.orders
                    .first()
                    .map_or_else(|| "–".into(), |(o, s)| format!("{o:.2} ({s})"))
            }),
        )
        .note(&format!("a shape passes when every run inside the treatment's declared capabilities solves and the order of the median L2 error over the offsets, fitted over those grids, is at least {PASS_ORDER}; a shape with fewer than {PASS_GRIDS} grids inside is outside; the rate is over the shapes inside (shapes − outside), and a declined or failed shape counts as not passing"))
        .note("95% CI: the Wilson score interval of the proportion");
    (t, rows)
}

/// The words under the random-shape table: each method's rate, lowest first.
fn pass_words(rows: &[(String, String, PassRow)]) -> String {
    let mut inside: Vec<&(String, String, PassRow)> =
        rows.iter().filter(|r| r.2.inside() > 0).collect();
    let outside: Vec<String> = rows
        .iter()
        .filter(|r| r.2.inside() == 0)
        .map(|r| format!("{} ({})", r.0, r.1))
        .collect();
    inside.sort_by(|a, b| {
        let rate = |r: &PassRow| r.passed as f64 / r.inside() as f64;
        rate(&a.2).total_cmp(&rate(&b.2))
    });
    let mut out = String::new();
    if !inside.is_empty() {
        out.push_str("Measured: ");
        let parts: Vec<String> = inside
            .iter()
            .map(|(m, d, r)| format!("{m} with {d} data passes {} of {}", r.passed, r.inside()))
            .collect();
        out.push_str(&parts.join("; "));
        out.push_str(". ");
    }
    if !outside.is_empty() {
        out.push_str(&format!(
            "Every shape is outside the declared capabilities of {} (the shapes are concave, \
             or thinner than the treatment supports), so the study says nothing about them.",
            outside.join(", ")
        ));
    }
    out.push_str("\n\n");
    out
}

/// The table of one study: rows per method and data, columns per shape in manifest order.
fn stop_table(name: &str, title: &str, runs: &[RunRecord]) -> Table {
    let mut shapes: Vec<(String, String)> = Vec::new();
    let mut rows: Vec<(String, String)> = Vec::new();
    let mut groups: BTreeMap<(String, String, String, String), Vec<&RunRecord>> = BTreeMap::new();
    for r in runs {
        let Some((family, parameter, data)) = parts(&r.problem) else {
            continue;
        };
        let shape = (family.to_string(), parameter.to_string());
        if !shapes.contains(&shape) {
            shapes.push(shape.clone());
        }
        let label = method_label(r);
        let row = (label.clone(), data.to_string());
        if !rows.contains(&row) {
            rows.push(row);
        }
        groups
            .entry((label, data.to_string(), shape.0, shape.1))
            .or_default()
            .push(r);
    }
    let mut columns: Vec<Vec<String>> = vec![Vec::new(); shapes.len()];
    let mut stops = Vec::new();
    for (label, data) in &rows {
        let mut stop = String::from("runs on every shape");
        let mut stopped = false;
        for (k, (family, parameter)) in shapes.iter().enumerate() {
            let key = (
                label.clone(),
                data.clone(),
                family.clone(),
                parameter.clone(),
            );
            let (text, solved) = groups.get(&key).map_or(("–".into(), true), |g| cell(g));
            if !solved && !stopped {
                stopped = true;
                stop = format!("{} ({text})", heading(family, parameter));
            }
            columns[k].push(text);
        }
        stops.push(stop);
    }
    let mut t = Table::new(name, title)
        .text("method", rows.iter().map(|r| r.0.clone()).collect())
        .text("data", rows.iter().map(|r| r.1.clone()).collect());
    for ((family, parameter), column) in shapes.iter().zip(columns) {
        t = t.text(&heading(family, parameter), column);
    }
    t.text("stops at", stops)
        .note("a number: every run solved, and it is the order of the median L2 error over the offsets")
        .note("skip: outside the treatment's declared capabilities; outside k/m: k of m runs are (a shape thinner than the treatment supports at the coarse grids), with the order over the rest; declined k/m: the treatment refused k of m runs; FAIL k/m: k runs failed inside its declared capabilities")
}

/// Writes the part's sections to `out` from the logs under `results`, and its tables under
/// `paper`.
pub fn build(out: &mut Doc, results: &Path, paper: &Path) -> Result<Stops, ReportError> {
    let corners = load(results, "corners")?;
    let thin = load(results, "thin")?;
    let generator = load(results, "generator")?;
    let mut stops = Stops {
        found: false,
        tables: Vec::new(),
    };
    if corners.is_none() && thin.is_none() && generator.is_none() {
        return Ok(stops);
    }
    stops.found = true;
    let dir = paper.join("tables");
    let studies = [
        (
            corners,
            "Corners",
            "Every treatment with the MPS and the LS interior on wedges from 90° down to 5° \
             and on re-entrant corners of 270° to 330° (`experiments/corners.toml`), under \
             Neumann and under mixed data, with a smooth manufactured pressure; five \
             resolutions over a factor 4 in dr and five lattice offsets.\n\n",
            "stops-corners",
            "Where each treatment stops at a corner: order of the median L2 error, or why not",
        ),
        (
            thin,
            "Thin channels",
            "Every treatment with the MPS and the LS interior in channels 4 to 12 coarse \
             spacings dr₀ = 2π/24 high (`experiments/thin.toml`), walls on the lattice rows \
             (offset [0, 0]) and between them (four other offsets), under Neumann and mixed \
             data; five resolutions over a factor 4 in dr.\n\n",
            "stops-thin",
            "Where each treatment stops in a thin channel: order of the median L2 error, or why not",
        ),
    ];
    for (runs, section, intro, name, title) in studies {
        let Some(runs) = runs else { continue };
        out.section(section);
        out.push_str(intro);
        let t = stop_table(name, title, &runs);
        out.table(&t);
        stops.tables.push(t.write(&dir)?);
    }
    if let Some(runs) = generator {
        out.section("Random shapes");
        out.push_str(
            "Every treatment with the MPS and the LS interior on sixteen random polygons drawn \
             by the shape generator (`experiments/generator.toml`: seeds 31 to 46, 5 to 8 \
             vertices, nearly all concave) and sixteen random convex ones (seeds 51 to 66, \
             4 to 6 vertices, for the treatments that decline concave corners), a quarter of \
             each with one arc, smallest angle 25°, gaps of at least 0.6, under Neumann and \
             mixed data, with a smooth manufactured pressure; five resolutions over a factor \
             4 in dr and three lattice offsets. Nobody chose these shapes, and other seeds \
             give others: the rate below is the one to check on seeds of your own.\n\n",
        );
        let (t, rows) = pass_table(
            "stops-generator",
            "Random shapes: how many each treatment solves at an order of at least 1.5",
            &runs,
        );
        out.table(&t);
        out.push_str(&pass_words(&rows));
        stops.tables.push(t.write(&dir)?);
    }
    Ok(stops)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(label: &str, problem: &str, dr: f64, l2: f64, status: Status) -> RunRecord {
        RunRecord {
            problem: problem.into(),
            label: label.into(),
            dr: Some(dr),
            l2: Some(l2),
            status,
            message: if status == Status::Skipped {
                "`m` does not support concave corners".into()
            } else {
                String::new()
            },
            ..RunRecord::default()
        }
    }

    #[test]
    fn cells_give_the_order_or_why_not_and_the_stop() {
        let mut runs = Vec::new();
        for dr in [0.1, 0.05] {
            // Second order on the 60° wedge, for both offsets.
            for _ in 0..2 {
                runs.push(run("A", "wedge-60-mixed", dr, 4.0 * dr * dr, Status::Ok));
            }
            runs.push(run("A", "wedge-10-mixed", dr, 0.1, Status::Ok));
            runs.push(run("A", "wedge-10-mixed", dr, 0.0, Status::Failed));
            runs.push(run("A", "reentrant-270-mixed", dr, 0.0, Status::Skipped));
        }
        // Outside the capabilities at the coarse grid only.
        runs.push(run("A", "channel-2-mixed", 0.1, 0.0, Status::Skipped));
        runs.push(run("A", "channel-2-mixed", 0.05, 0.01, Status::Ok));
        let t = stop_table("t", "t", &runs);
        assert_eq!(t.height(), 1);
        assert_eq!(t.text_at("60°", 0), Some("2.00"));
        assert_eq!(t.text_at("10°", 0), Some("FAIL 2/4"));
        assert_eq!(t.text_at("270° re-entrant", 0), Some("skip"));
        assert_eq!(t.text_at("stops at", 0), Some("10° (FAIL 2/4)"));
        assert_eq!(t.text_at("2 dr₀", 0), Some("outside 1/2, ok on the rest"));
        assert_eq!(
            parts("channel-4-neumann"),
            Some(("channel", "4", "neumann"))
        );
    }

    #[test]
    fn random_shapes_pass_on_order_and_count_only_shapes_inside_the_capabilities() {
        let mut runs = Vec::new();
        for dr in [0.1, 0.05, 0.025] {
            runs.push(run("A", "shape-1-mixed", dr, 4.0 * dr * dr, Status::Ok));
            // First order: solved, but does not pass.
            runs.push(run("A", "shape-2-mixed", dr, 0.3 * dr, Status::Ok));
            runs.push(run("A", "shape-3-mixed", dr, 0.0, Status::Failed));
            runs.push(run("A", "shape-4-mixed", dr, 0.0, Status::Skipped));
            runs.push(run("B", "shape-1-mixed", dr, 0.0, Status::Skipped));
        }
        // Outside at the coarsest of four grids, second order on the other three: inside;
        // outside at two of four: too few grids to judge, so outside.
        for (k, dr) in [0.2, 0.1, 0.05, 0.025].into_iter().enumerate() {
            let status = if k == 0 { Status::Skipped } else { Status::Ok };
            runs.push(run("C", "shape-5-mixed", dr, 2.0 * dr * dr, status));
            let status = if k < 2 { Status::Skipped } else { Status::Ok };
            runs.push(run("C", "shape-6-mixed", dr, 2.0 * dr * dr, status));
        }
        let (t, rows) = pass_table("t", "t", &runs);
        assert_eq!(t.height(), 3);
        assert_eq!(t.text_at("passed", 2), Some("1/1"));
        assert_eq!(t.number("outside", 2), Some(1.0));
        assert_eq!(
            t.text_at("lowest order (shape)", 2),
            Some("2.00 (shape-5-mixed)")
        );
        assert_eq!(t.text_at("passed", 0), Some("1/3"));
        assert_eq!(t.number("failed", 0), Some(1.0));
        assert_eq!(t.number("outside", 0), Some(1.0));
        assert_eq!(
            t.text_at("lowest order (shape)", 0),
            Some("1.00 (shape-2-mixed)")
        );
        assert!(
            t.text_at("pass rate [95% CI]", 0)
                .unwrap()
                .starts_with("33% [")
        );
        assert_eq!(t.text_at("passed", 1), Some("0/0"));
        assert_eq!(t.text_at("pass rate [95% CI]", 1), Some("–"));
        let words = pass_words(&rows);
        assert!(words.contains("A with mixed data passes 1 of 3"), "{words}");
        assert!(words.contains("capabilities of B (mixed)"), "{words}");
    }
}

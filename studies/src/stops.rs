//! "Where each treatment stops": the corner-angle study (`experiments/corners.toml`) and the
//! thin-domain study (`experiments/thin.toml`), one table each.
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
//! Entry point: [`build`]; each table is left out when its log is missing.

use std::collections::BTreeMap;
use std::path::Path;

use bcbench_core::global_order;
use bcbench_report::{Doc, Table, TableFiles};

use crate::{ReportError, RunRecord, Status};

/// The experiments of this part, in the order they are shown.
pub const STOP_EXPERIMENTS: [&str; 2] = ["corners", "thin"];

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

/// The cell of one shape: its runs' statuses and the order of their median error.
fn cell(runs: &[&RunRecord]) -> (String, bool) {
    let m = runs.len();
    let failed = runs.iter().filter(|r| r.status == Status::Failed).count();
    let skipped: Vec<&&RunRecord> = runs
        .iter()
        .filter(|r| r.status == Status::Skipped)
        .collect();
    if failed > 0 {
        return (format!("FAIL {failed}/{m}"), false);
    }
    if skipped.len() == m
        && skipped
            .iter()
            .all(|r| r.message.contains("does not support"))
    {
        return ("skip".into(), false);
    }
    if !skipped.is_empty() {
        return (format!("declined {}/{m}", skipped.len()), false);
    }
    // Every run solved: the order of the median over the offsets, grid by grid.
    let mut by_dr: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    for r in runs {
        if let (Some(dr), Some(e)) = (r.dr, r.l2) {
            by_dr.entry(dr.to_bits()).or_default().push(e);
        }
    }
    let (h, e): (Vec<f64>, Vec<f64>) = by_dr
        .into_iter()
        .map(|(dr, v)| (f64::from_bits(dr), crate::stats::median(&v)))
        .unzip();
    let text = global_order(&h, &e).map_or_else(|| "ok".into(), |o| format!("{o:.2}"));
    (text, true)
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
        let label = if r.label.is_empty() {
            format!("{}/{}", r.boundary, r.interior)
        } else {
            r.label.clone()
        };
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
        .note("skip: outside the treatment's declared capabilities; declined k/m: the treatment refused k of m runs; FAIL k/m: k runs failed inside its declared capabilities")
}

/// Writes the part's sections to `out` from the logs under `results`, and its tables under
/// `paper`.
pub fn build(out: &mut Doc, results: &Path, paper: &Path) -> Result<Stops, ReportError> {
    let corners = load(results, "corners")?;
    let thin = load(results, "thin")?;
    let mut stops = Stops {
        found: false,
        tables: Vec::new(),
    };
    if corners.is_none() && thin.is_none() {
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
        let t = stop_table("t", "t", &runs);
        assert_eq!(t.height(), 1);
        assert_eq!(t.text_at("60°", 0), Some("2.00"));
        assert_eq!(t.text_at("10°", 0), Some("FAIL 2/4"));
        assert_eq!(t.text_at("270° re-entrant", 0), Some("skip"));
        assert_eq!(t.text_at("stops at", 0), Some("10° (FAIL 2/4)"));
        assert_eq!(
            parts("channel-4-neumann"),
            Some(("channel", "4", "neumann"))
        );
    }
}

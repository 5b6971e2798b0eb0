//! A comparison (and its gates) as a terminal table, Markdown, CSV or JSON.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use super::{
    CaseKey, Change, Comparison, GateOutcome, Metric, MetricDiff, MetricKind, Side, short,
};

/// The output format of `bcbench compare`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum CompareFormat {
    /// Aligned columns for a terminal.
    #[default]
    Text,
    /// GitHub-flavoured Markdown.
    Markdown,
    /// One CSV table, a row per listed item (the `section` column says which list).
    Csv,
    /// The whole comparison and the gates' outcome as JSON.
    Json,
}

/// How many regressions the text and Markdown summaries list (JSON and CSV list all).
const WORST_SHOWN: usize = 20;

/// One table of a comparison as every format shows it: a title, a header and rows of
/// formatted cells.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Table {
    /// What the table lists (`changed metrics (3 of 40 judged values)`, …).
    pub title: String,
    /// The column names.
    pub header: Vec<&'static str>,
    /// The rows, a cell per column.
    pub rows: Vec<Vec<String>>,
}

fn num(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.4e}"))
}

/// A value of `metric`: errors in scientific notation, orders and seconds with four
/// decimals, counts whole.
fn value(metric: Metric, v: Option<f64>) -> String {
    match (metric.kind(), v) {
        (_, None) => "-".into(),
        (MetricKind::Error, _) => num(v),
        (MetricKind::Count, Some(v)) => format!("{v}"),
        (_, Some(v)) => format!("{v:.4}"),
    }
}

/// A ratio readable near 1: `1.0049`, or `1+1.2e-9` when within 1e-4 of 1.
fn ratio_text(r: Option<f64>) -> String {
    match r {
        None => "-".into(),
        Some(r) if r != 1.0 && (r - 1.0).abs() < 1e-4 => format!("1{:+.1e}", r - 1.0),
        Some(r) => format!("{r:.4}"),
    }
}

fn side_line(label: &str, side: &Side) -> String {
    let runs: Vec<String> = side
        .runs
        .iter()
        .map(|r| {
            format!(
                "{} ({} records, code {}{}{})",
                r.experiment,
                r.records,
                short(&r.code_version),
                r.tag
                    .as_ref()
                    .map_or_else(String::new, |t| format!(", tag {t}")),
                if r.host.is_empty() {
                    String::new()
                } else {
                    format!(", host {}", r.host)
                }
            )
        })
        .collect();
    format!("{label} {}: {}", side.name, runs.join("; "))
}

fn key_cells(k: &CaseKey) -> Vec<String> {
    vec![k.to_string()]
}

fn listed(m: &MetricDiff, all: bool) -> bool {
    all || matches!(m.change, Change::Regressed | Change::Improved)
}

/// The tables of a comparison, in order (one-sided cases, changed inputs, metrics, global
/// orders, timings apart, worst regressions, gate breaches); `all` lists every metric and
/// series, not only the changed ones.
pub fn tables(c: &Comparison, gates: Option<&GateOutcome>, all: bool) -> Vec<Table> {
    let mut out = Vec::new();
    for (title, keys) in [("only in BASE", &c.only_base), ("only in NEW", &c.only_new)] {
        if !keys.is_empty() {
            out.push(Table {
                title: format!("{title} ({} cases)", keys.len()),
                header: vec!["case"],
                rows: keys.iter().map(key_cells).collect(),
            });
        }
    }
    // Changed inputs, grouped: a parameter changed for every case is one row.
    let mut inputs: BTreeMap<(&str, &str, &str), Vec<&CaseKey>> = BTreeMap::new();
    for case in &c.cases {
        for i in &case.inputs {
            inputs
                .entry((&i.field, &i.base, &i.new))
                .or_default()
                .push(&case.key);
        }
    }
    if !inputs.is_empty() {
        out.push(Table {
            title: "changed inputs".into(),
            header: vec!["field", "base", "new", "cases"],
            rows: inputs
                .iter()
                .map(|((f, b, n), keys)| {
                    let cases = match keys.as_slice() {
                        [one] => one.to_string(),
                        many => format!("{} cases", many.len()),
                    };
                    vec![f.to_string(), b.to_string(), n.to_string(), cases]
                })
                .collect(),
        });
    }
    let mut rows = Vec::new();
    for case in &c.cases {
        if case.status[0] != case.status[1] {
            rows.push(vec![
                case.key.to_string(),
                "status".into(),
                case.status[0].as_str().into(),
                case.status[1].as_str().into(),
                "-".into(),
                case.change.as_str().into(),
            ]);
        }
        for m in case.metrics.iter().filter(|m| listed(m, all)) {
            rows.push(vec![
                case.key.to_string(),
                m.metric.name().into(),
                value(m.metric, m.base),
                value(m.metric, m.new),
                ratio_text(m.ratio),
                m.change.as_str().into(),
            ]);
        }
    }
    out.push(Table {
        title: format!(
            "{} ({} of {} judged values)",
            if all {
                "every metric"
            } else {
                "changed metrics"
            },
            c.summary.metrics.regressed + c.summary.metrics.improved,
            c.summary.metrics.regressed + c.summary.metrics.improved + c.summary.metrics.unchanged
        ),
        header: vec!["case", "metric", "base", "new", "new/base", "change"],
        rows,
    });
    let order = |v: Option<f64>| v.map_or_else(|| "-".into(), |v| format!("{v:.4}"));
    out.push(Table {
        title: format!(
            "global orders per series ({} changed of {})",
            c.summary.series.regressed + c.summary.series.improved,
            c.series.len()
        ),
        header: vec![
            "series", "metric", "grids", "base", "new", "new-base", "change",
        ],
        rows: c
            .series
            .iter()
            .filter(|s| all || matches!(s.change, Change::Regressed | Change::Improved))
            .map(|s| {
                vec![
                    s.key.to_string(),
                    s.metric.name().into(),
                    format!("{}/{}", s.grids[0], s.grids[1]),
                    order(s.base),
                    order(s.new),
                    s.delta.map_or_else(|| "-".into(), |d| format!("{d:+.2e}")),
                    s.change.as_str().into(),
                ]
            })
            .collect(),
    });
    out.push(Table {
        title: format!(
            "timings, apart ({}): NEW/BASE over the matched cases",
            if c.tolerances.timing_rtol.is_some() {
                "judged by the timing tolerance above"
            } else {
                "not judged"
            }
        ),
        header: vec!["timing", "cases", "geomean", "min", "max"],
        rows: c
            .timings
            .iter()
            .map(|t| {
                vec![
                    t.metric.name().into(),
                    t.cases.to_string(),
                    format!("{:.3}", t.geomean),
                    format!("{:.3}", t.min),
                    format!("{:.3}", t.max),
                ]
            })
            .collect(),
    });
    let worst = &c.summary.worst;
    let mut rows: Vec<Vec<String>> = worst
        .iter()
        .take(WORST_SHOWN)
        .map(|r| vec![r.key.to_string(), r.what.clone()])
        .collect();
    if worst.len() > WORST_SHOWN {
        rows.push(vec![
            format!("… and {} more", worst.len() - WORST_SHOWN),
            String::new(),
        ]);
    }
    out.push(Table {
        title: format!("worst regressions first ({})", worst.len()),
        header: vec!["case", "regression"],
        rows,
    });
    if let Some(g) = gates {
        out.push(Table {
            title: format!(
                "gate breaches ({} of {} values checked against {} gates of {})",
                g.breaches.len(),
                g.checked,
                g.gates.len(),
                g.file.display()
            ),
            header: vec!["case", "metric", "base", "new", "measured", "limit", "gate"],
            rows: g
                .breaches
                .iter()
                .map(|b| {
                    vec![
                        b.key.to_string(),
                        b.metric.name().into(),
                        value(b.metric, b.base),
                        b.new
                            .map_or_else(|| "lost".into(), |v| value(b.metric, Some(v))),
                        b.measured.map_or_else(|| "-".into(), |v| format!("{v:.4}")),
                        b.limit.to_string(),
                        format!("{} ({})", b.gate, b.at),
                    ]
                })
                .collect(),
        });
    }
    out
}

/// The summary counts in one line.
pub fn summary_line(c: &Comparison) -> String {
    let s = &c.summary;
    format!(
        "summary: cases {} regressed, {} improved, {} unchanged; values {} regressed, {} \
         improved, {} unchanged; global orders {} regressed, {} improved, {} unchanged; {} \
         cases only in BASE, {} only in NEW",
        s.cases.regressed,
        s.cases.improved,
        s.cases.unchanged,
        s.metrics.regressed,
        s.metrics.improved,
        s.metrics.unchanged,
        s.series.regressed,
        s.series.improved,
        s.series.unchanged,
        s.only_base,
        s.only_new
    )
}

fn gates_line(g: &GateOutcome) -> String {
    if g.passed() {
        format!(
            "gates: passed ({} gates, {} values checked)",
            g.gates.len(),
            g.checked
        )
    } else {
        format!(
            "gates: {} breaches of {} gates ({} values checked)",
            g.breaches.len(),
            g.gates.len(),
            g.checked
        )
    }
}

/// What the two sides are (tags, code versions, hosts), the tolerances and the notes.
pub fn header_lines(c: &Comparison, gates: Option<&GateOutcome>) -> Vec<String> {
    let mut lines = vec![side_line("BASE", &c.base), side_line("NEW ", &c.new)];
    lines.push(c.tolerances.describe());
    lines.extend(c.notes.iter().map(|n| format!("note: {n}")));
    if let Some(g) = gates {
        lines.extend(g.notes.iter().map(|n| format!("note: {n}")));
    }
    lines
}

fn text(c: &Comparison, gates: Option<&GateOutcome>, all: bool) -> String {
    let mut out = header_lines(c, gates).join("\n");
    out.push('\n');
    for t in tables(c, gates, all) {
        let _ = write!(out, "\n{}:\n", t.title);
        if t.rows.is_empty() {
            out.push_str("  (none)\n");
            continue;
        }
        let mut widths: Vec<usize> = t.header.iter().map(|h| h.chars().count()).collect();
        for row in &t.rows {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        let line = |cells: Vec<String>| {
            let mut s = String::from(" ");
            for (cell, w) in cells.iter().zip(&widths) {
                let _ = write!(s, "  {cell:<w$}");
            }
            s.trim_end().to_string()
        };
        let _ = writeln!(
            out,
            "{}",
            line(t.header.iter().map(|h| h.to_string()).collect())
        );
        for row in t.rows {
            let _ = writeln!(out, "{}", line(row));
        }
    }
    let _ = write!(out, "\n{}\n", summary_line(c));
    if let Some(g) = gates {
        let _ = writeln!(out, "{}", gates_line(g));
    }
    out
}

fn markdown(c: &Comparison, gates: Option<&GateOutcome>, all: bool) -> String {
    let escape = |s: &str| s.replace('|', "\\|").replace('\n', " ");
    let mut out = String::from("# Comparison\n\n");
    for line in header_lines(c, gates) {
        let _ = writeln!(out, "- {}", escape(&line));
    }
    for t in tables(c, gates, all) {
        let _ = write!(out, "\n## {}\n\n", escape(&t.title));
        if t.rows.is_empty() {
            out.push_str("(none)\n");
            continue;
        }
        let _ = writeln!(out, "| {} |", t.header.join(" | "));
        let _ = writeln!(out, "|{}", "---|".repeat(t.header.len()));
        for row in t.rows {
            let cells: Vec<String> = row.iter().map(|c| escape(c)).collect();
            let _ = writeln!(out, "| {} |", cells.join(" | "));
        }
    }
    let _ = write!(out, "\n{}\n", summary_line(c));
    if let Some(g) = gates {
        let _ = writeln!(out, "\n**{}**", gates_line(g));
    }
    out
}

/// One CSV field, quoted when needed.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn csv(c: &Comparison, gates: Option<&GateOutcome>, all: bool) -> String {
    let mut out = String::from("section,case,metric,base,new,ratio,change\n");
    let mut row = |cells: [&str; 7]| {
        let cells: Vec<String> = cells.iter().map(|s| field(s)).collect();
        let _ = writeln!(out, "{}", cells.join(","));
    };
    let opt = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:e}"));
    for k in &c.only_base {
        row(["only_base", &k.to_string(), "", "", "", "", ""]);
    }
    for k in &c.only_new {
        row(["only_new", &k.to_string(), "", "", "", "", ""]);
    }
    for case in &c.cases {
        let key = case.key.to_string();
        if all || case.status[0] != case.status[1] {
            row([
                "status",
                &key,
                "status",
                case.status[0].as_str(),
                case.status[1].as_str(),
                "",
                case.change.as_str(),
            ]);
        }
        for m in case.metrics.iter().filter(|m| listed(m, all)) {
            row([
                "case",
                &key,
                m.metric.name(),
                &opt(m.base),
                &opt(m.new),
                &opt(m.ratio),
                m.change.as_str(),
            ]);
        }
    }
    for s in &c.series {
        if all || matches!(s.change, Change::Regressed | Change::Improved) {
            row([
                "series",
                &s.key.to_string(),
                s.metric.name(),
                &opt(s.base),
                &opt(s.new),
                "",
                s.change.as_str(),
            ]);
        }
    }
    for b in gates.map(|g| g.breaches.as_slice()).unwrap_or_default() {
        row([
            "breach",
            &b.key.to_string(),
            b.metric.name(),
            &opt(b.base),
            &opt(b.new),
            &opt(b.measured),
            &format!("limit {} ({})", b.limit, b.at),
        ]);
    }
    out
}

/// What `--format json` writes.
#[derive(Serialize)]
struct Report<'a> {
    comparison: &'a Comparison,
    gates: Option<&'a GateOutcome>,
}

/// The comparison and the gates' outcome in `format`; `all` lists every metric and series,
/// not only the changed ones.
pub fn render(
    c: &Comparison,
    gates: Option<&GateOutcome>,
    format: CompareFormat,
    all: bool,
) -> String {
    match format {
        CompareFormat::Text => text(c, gates, all),
        CompareFormat::Markdown => markdown(c, gates, all),
        CompareFormat::Csv => csv(c, gates, all),
        CompareFormat::Json => {
            let report = Report {
                comparison: c,
                gates,
            };
            // The types hold only strings, numbers and lists: serialising cannot fail.
            serde_json::to_string_pretty(&report).unwrap_or_default() + "\n"
        }
    }
}

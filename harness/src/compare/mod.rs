//! `bcbench compare BASE NEW`: what moved between two runs, case by case and metric by
//! metric, and whether any regression gate is breached.
//!
//! Entry points: [`load_side`] (a run directory or a stored tag, verified), [`compare`]
//! (the two sides into a [`Comparison`]), [`Gates::load`] and [`Gates::evaluate`] (a gates
//! file judged against a comparison), and [`render`] (a terminal table, Markdown, CSV or
//! JSON). Every result type is serde-serialisable, for pages that show a comparison.
//!
//! # note
//! Cases are matched by name ([`CaseKey`], see `matching`), never by case id. A metric is
//! "changed" beyond a tolerance ([`Tolerances`]): round-off ([`ERROR_RTOL`]) for errors,
//! [`ORDER_ATOL`] for orders, exactly for iteration counts; timings are never judged unless a
//! timing tolerance is given, and are summarised apart. Cases present on one side only are
//! listed, not an error: a different manifest is a visible mismatch, not a failure.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::{RunRecord, Status, series};

pub use gates::{Breach, Gate, GateOutcome, Gates, GatesError};
pub use load::{CompareError, RunSource, Side, load_run_dir, load_side};
pub use matching::CaseKey;
pub use metrics::{
    Change, ERROR_RTOL, Metric, MetricKind, ORDER_ATOL, Tolerances, judge, median, ratio,
};
pub use render::{
    CompareFormat, Table as ComparisonTable, header_lines as comparison_header, render,
    summary_line as comparison_summary, tables as comparison_tables,
};

mod gates;
mod load;
mod matching;
mod metrics;
mod render;

/// One metric of one case on both sides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricDiff {
    /// The metric.
    pub metric: Metric,
    /// BASE's value (the median of its repeats).
    pub base: Option<f64>,
    /// NEW's value (the median of its repeats).
    pub new: Option<f64>,
    /// NEW / BASE.
    pub ratio: Option<f64>,
    /// NEW − BASE.
    pub delta: Option<f64>,
    /// How it moved.
    pub change: Change,
    /// For repeated timings: (max − min) / median of the repeats, BASE then NEW.
    pub spread: Option<[f64; 2]>,
}

/// An input of a case that differs between BASE and NEW (a plugin parameter, the solver).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputChange {
    /// The record column (`boundary_params`, `solver`, …; `case_id` when only the digest
    /// of the inputs differs).
    pub field: String,
    /// BASE's value.
    pub base: String,
    /// NEW's value.
    pub new: String,
}

/// One case present on both sides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseDiff {
    /// The case.
    pub key: CaseKey,
    /// Boundary treatment (NEW's).
    pub boundary: String,
    /// Interior scheme (NEW's).
    pub interior: String,
    /// How the case ended, BASE then NEW.
    pub status: [Status; 2],
    /// Records of the case, BASE then NEW (more than one: repeats).
    pub repeats: [usize; 2],
    /// Inputs that differ.
    pub inputs: Vec<InputChange>,
    /// Every metric, in [`Metric::ALL`] order.
    pub metrics: Vec<MetricDiff>,
    /// The case as a whole: regressed if its status or any judged metric regressed,
    /// improved if something improved and nothing regressed.
    pub change: Change,
}

/// The global order of one convergence series on both sides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesDiff {
    /// The series (a case key without resolution).
    pub key: CaseKey,
    /// `order_l2` or `order_linf`: the least-squares order of `l2` or `linf` over the series.
    pub metric: Metric,
    /// Grids of the series, BASE then NEW.
    pub grids: [usize; 2],
    /// BASE's global order.
    pub base: Option<f64>,
    /// NEW's global order.
    pub new: Option<f64>,
    /// NEW − BASE.
    pub delta: Option<f64>,
    /// How it moved (by [`Tolerances::order_atol`]).
    pub change: Change,
}

/// The ratios NEW/BASE of one timing over the matched cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimingSummary {
    /// The timing.
    pub metric: Metric,
    /// Cases with the timing on both sides.
    pub cases: usize,
    /// Geometric mean of the ratios.
    pub geomean: f64,
    /// Smallest ratio.
    pub min: f64,
    /// Largest ratio.
    pub max: f64,
}

/// Improved, regressed and unchanged counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counts {
    /// Worse beyond the tolerance.
    pub regressed: usize,
    /// Better beyond the tolerance.
    pub improved: usize,
    /// Within the tolerance.
    pub unchanged: usize,
}

impl Counts {
    fn add(&mut self, change: Change) {
        match change {
            Change::Regressed => self.regressed += 1,
            Change::Improved => self.improved += 1,
            Change::Unchanged => self.unchanged += 1,
            Change::Unjudged => {}
        }
    }
}

/// One regression, for the ranking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Regression {
    /// The case, or the series for a global order.
    pub key: CaseKey,
    /// The metric (`status` regressions have none).
    pub metric: Option<Metric>,
    /// What moved, in words (`l2 1.2e-3 -> 1.5e-3 (x1.25)`, `status ok -> failed`).
    pub what: String,
    /// How bad: ln(NEW/BASE), an order drop d as 2^d, a lost value or status as infinity.
    pub severity: f64,
}

/// The summary of a comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Matched cases by their overall change.
    pub cases: Counts,
    /// Judged (case, metric) pairs.
    pub metrics: Counts,
    /// (series, global order) pairs.
    pub series: Counts,
    /// Cases in BASE only.
    pub only_base: usize,
    /// Cases in NEW only.
    pub only_new: usize,
    /// Every regression, worst first.
    pub worst: Vec<Regression>,
}

/// What moved between two runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// What BASE is.
    pub base: Side,
    /// What NEW is.
    pub new: Side,
    /// What counts as changed.
    pub tolerances: Tolerances,
    /// Whether the two sides hold different sets of cases (then listed in `only_base` and
    /// `only_new`, and explained in `notes`).
    pub manifest_mismatch: bool,
    /// What a reader must know first: mismatched manifests, code versions, repeats.
    pub notes: Vec<String>,
    /// Cases in BASE only.
    pub only_base: Vec<CaseKey>,
    /// Cases in NEW only.
    pub only_new: Vec<CaseKey>,
    /// Every case on both sides, in BASE order.
    pub cases: Vec<CaseDiff>,
    /// The global orders of every series on both sides.
    pub series: Vec<SeriesDiff>,
    /// The timings, apart.
    pub timings: Vec<TimingSummary>,
    /// Counts and the ranking of regressions.
    pub summary: Summary,
}

fn status_rank(s: Status) -> u8 {
    match s {
        Status::Ok => 2,
        Status::Skipped => 1,
        Status::Failed => 0,
    }
}

/// The value of `metric` over repeated records: their median, and the spread of timings.
fn value(metric: Metric, records: &[&RunRecord]) -> (Option<f64>, Option<f64>) {
    let v: Vec<f64> = records.iter().filter_map(|r| metric.of(r)).collect();
    let m = median(&v);
    let spread = (metric.kind() == MetricKind::Timing && v.len() > 1)
        .then(|| {
            let (lo, hi) = v.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
            m.filter(|&m| m > 0.0).map(|m| (hi - lo) / m)
        })
        .flatten();
    (m, spread)
}

/// The inputs of `b` and `n` that differ.
fn input_changes(b: &RunRecord, n: &RunRecord) -> Vec<InputChange> {
    let mut out: Vec<InputChange> = matching::INPUTS
        .iter()
        .filter(|(_, get, _)| get(b) != get(n))
        .map(|(name, get, _)| InputChange {
            field: name.to_string(),
            base: get(b),
            new: get(n),
        })
        .collect();
    if out.is_empty() && b.case_id != n.case_id {
        out.push(InputChange {
            field: "case_id".into(),
            base: b.case_id.clone(),
            new: n.case_id.clone(),
        });
    }
    out
}

fn case_diff(key: CaseKey, b: &[&RunRecord], n: &[&RunRecord], tol: &Tolerances) -> CaseDiff {
    let status = [b[0].status, n[0].status];
    let status_change = match status_rank(status[1]).cmp(&status_rank(status[0])) {
        std::cmp::Ordering::Less => Change::Regressed,
        std::cmp::Ordering::Greater => Change::Improved,
        std::cmp::Ordering::Equal => Change::Unchanged,
    };
    let metrics: Vec<MetricDiff> = Metric::ALL
        .into_iter()
        .map(|metric| {
            let (base, sb) = value(metric, b);
            let (new, sn) = value(metric, n);
            MetricDiff {
                metric,
                base,
                new,
                ratio: base.zip(new).and_then(|(b, n)| ratio(b, n)),
                delta: base.zip(new).map(|(b, n)| n - b),
                change: judge(metric, base, new, tol),
                spread: (sb.is_some() || sn.is_some())
                    .then(|| [sb.unwrap_or(0.0), sn.unwrap_or(0.0)]),
            }
        })
        .collect();
    let mut change = status_change;
    for m in &metrics {
        change = match (change, m.change) {
            (Change::Regressed, _) | (_, Change::Regressed) => Change::Regressed,
            (Change::Improved, _) | (_, Change::Improved) => Change::Improved,
            _ => Change::Unchanged,
        };
    }
    CaseDiff {
        key,
        boundary: n[0].boundary.clone(),
        interior: n[0].interior.clone(),
        status,
        repeats: [b.len(), n.len()],
        inputs: input_changes(b[0], n[0]),
        metrics,
        change,
    }
}

/// Grids and global L2 and L∞ orders of a series.
type Orders = (usize, Option<f64>, Option<f64>);

/// The global orders of one side's series, by series key; `keys[i]` is record i's case.
fn global_orders(records: &[RunRecord], keys: &[Option<CaseKey>]) -> BTreeMap<CaseKey, Orders> {
    let mut out = BTreeMap::new();
    for s in series(records) {
        if let Some(Some(key)) = keys.get(s.runs[0]) {
            out.entry(key.series())
                .or_insert((s.runs.len(), s.global_l2, s.global_linf));
        }
    }
    out
}

/// Compares NEW against BASE with the tolerances `tol`.
pub fn compare(base: Side, new: Side, tol: &Tolerances) -> Comparison {
    let matched = matching::match_records(&base.records, &new.records);
    // Each record's case, per side.
    let mut keys = [
        vec![None; base.records.len()],
        vec![None; new.records.len()],
    ];
    for m in &matched {
        for &i in &m.base {
            keys[0][i] = Some(m.key.clone());
        }
        for &i in &m.new {
            keys[1][i] = Some(m.key.clone());
        }
    }
    let mut only_base = Vec::new();
    let mut only_new = Vec::new();
    let mut cases = Vec::new();
    let mut repeated = [0usize; 2];
    for m in matched {
        repeated[0] += usize::from(m.base.len() > 1);
        repeated[1] += usize::from(m.new.len() > 1);
        match (m.base.is_empty(), m.new.is_empty()) {
            (false, true) => only_base.push(m.key),
            (true, false) => only_new.push(m.key),
            _ => {
                let b: Vec<&RunRecord> = m.base.iter().map(|&i| &base.records[i]).collect();
                let n: Vec<&RunRecord> = m.new.iter().map(|&i| &new.records[i]).collect();
                cases.push(case_diff(m.key, &b, &n, tol));
            }
        }
    }
    let series = series_diffs(&base, &new, &keys, tol);
    let timings = timing_summaries(&cases);
    let mut notes = notes(&base, &new, &only_base, &only_new, repeated);
    if cases.iter().any(|c| !c.inputs.is_empty()) {
        let k = cases.iter().filter(|c| !c.inputs.is_empty()).count();
        notes.push(format!(
            "{k} matched cases have changed inputs (plugin parameters or others; listed per case)"
        ));
    }
    let summary = summarise(&cases, &series, only_base.len(), only_new.len());
    Comparison {
        manifest_mismatch: !only_base.is_empty() || !only_new.is_empty(),
        base,
        new,
        tolerances: *tol,
        notes,
        only_base,
        only_new,
        cases,
        series,
        timings,
        summary,
    }
}

fn series_diffs(
    base: &Side,
    new: &Side,
    keys: &[Vec<Option<CaseKey>>; 2],
    tol: &Tolerances,
) -> Vec<SeriesDiff> {
    let b = global_orders(&base.records, &keys[0]);
    let n = global_orders(&new.records, &keys[1]);
    let mut out = Vec::new();
    // In BASE's case order: each series present on both sides, once.
    let mut seen = std::collections::BTreeSet::new();
    for key in keys[0].iter().flatten() {
        let key = key.series();
        if !seen.insert(key.clone()) {
            continue;
        }
        let (Some(sb), Some(sn)) = (b.get(&key), n.get(&key)) else {
            continue;
        };
        for (metric, ob, on) in [
            (Metric::OrderL2, sb.1, sn.1),
            (Metric::OrderLinf, sb.2, sn.2),
        ] {
            out.push(SeriesDiff {
                key: key.clone(),
                metric,
                grids: [sb.0, sn.0],
                base: ob,
                new: on,
                delta: ob.zip(on).map(|(b, n)| n - b),
                change: judge(metric, ob, on, tol),
            });
        }
    }
    out
}

fn timing_summaries(cases: &[CaseDiff]) -> Vec<TimingSummary> {
    Metric::ALL
        .into_iter()
        .filter(|m| m.kind() == MetricKind::Timing)
        .filter_map(|metric| {
            let ratios: Vec<f64> = cases
                .iter()
                .filter_map(|c| c.metrics.iter().find(|d| d.metric == metric)?.ratio)
                .filter(|r| *r > 0.0)
                .collect();
            (!ratios.is_empty()).then(|| TimingSummary {
                metric,
                cases: ratios.len(),
                geomean: (ratios.iter().map(|r| r.ln()).sum::<f64>() / ratios.len() as f64).exp(),
                min: ratios.iter().copied().fold(f64::INFINITY, f64::min),
                max: ratios.iter().copied().fold(0.0, f64::max),
            })
        })
        .collect()
}

fn notes(
    base: &Side,
    new: &Side,
    only_base: &[CaseKey],
    only_new: &[CaseKey],
    repeated: [usize; 2],
) -> Vec<String> {
    let mut notes = Vec::new();
    let experiments = |s: &Side| -> std::collections::BTreeSet<String> {
        s.runs.iter().map(|r| r.experiment.clone()).collect()
    };
    let (eb, en) = (experiments(base), experiments(new));
    for e in eb.difference(&en) {
        notes.push(format!(
            "manifest mismatch: experiment `{e}` is in BASE only"
        ));
    }
    for e in en.difference(&eb) {
        notes.push(format!(
            "manifest mismatch: experiment `{e}` is in NEW only"
        ));
    }
    for e in eb.intersection(&en) {
        let count = |keys: &[CaseKey]| keys.iter().filter(|k| &k.experiment == e).count();
        let (b, n) = (count(only_base), count(only_new));
        if b + n > 0 {
            notes.push(format!(
                "manifest mismatch: experiment `{e}` has {b} cases in BASE only and {n} in NEW \
                 only (listed below); the other cases are compared"
            ));
        }
    }
    let versions = |s: &Side| -> Vec<String> {
        let mut v: Vec<String> = s.runs.iter().map(|r| r.code_version.clone()).collect();
        v.sort();
        v.dedup();
        v
    };
    let (vb, vn) = (versions(base), versions(new));
    if vb == vn {
        notes.push(format!(
            "same code version ({}): differences come from the inputs",
            vb.iter().map(|v| short(v)).collect::<Vec<_>>().join(", ")
        ));
    }
    notes.push(match repeated {
        [0, 0] => "timings: one run per case on each side, so a single timing is compared (no \
                   medians of repeats)"
            .to_string(),
        [b, n] => format!(
            "timings: medians of repeats are compared ({b} BASE and {n} NEW cases have more \
             than one run)"
        ),
    });
    notes
}

/// The first 12 characters of a code version.
pub(crate) fn short(version: &str) -> &str {
    version.get(..12).unwrap_or(version)
}

fn summarise(
    cases: &[CaseDiff],
    series: &[SeriesDiff],
    only_base: usize,
    only_new: usize,
) -> Summary {
    let mut summary = Summary {
        cases: Counts::default(),
        metrics: Counts::default(),
        series: Counts::default(),
        only_base,
        only_new,
        worst: Vec::new(),
    };
    let fmt = |m: Metric, v: Option<f64>| match (m.kind(), v) {
        (_, None) => "-".to_string(),
        (MetricKind::Error, Some(v)) => format!("{v:.4e}"),
        (_, Some(v)) => format!("{v:.4}"),
    };
    for c in cases {
        summary.cases.add(c.change);
        if c.status[0] != c.status[1] && status_rank(c.status[1]) < status_rank(c.status[0]) {
            summary.worst.push(Regression {
                key: c.key.clone(),
                metric: None,
                what: format!(
                    "status {} -> {}",
                    c.status[0].as_str(),
                    c.status[1].as_str()
                ),
                severity: f64::INFINITY,
            });
        }
        for m in &c.metrics {
            summary.metrics.add(m.change);
            if m.change == Change::Regressed {
                summary.worst.push(Regression {
                    key: c.key.clone(),
                    metric: Some(m.metric),
                    what: format!(
                        "{} {} -> {}{}",
                        m.metric.name(),
                        fmt(m.metric, m.base),
                        fmt(m.metric, m.new),
                        m.ratio.map_or_else(String::new, |r| format!(" (x{r:.4})"))
                    ),
                    severity: metrics::severity(m.metric, m.base, m.new),
                });
            }
        }
    }
    for s in series {
        summary.series.add(s.change);
        if s.change == Change::Regressed {
            summary.worst.push(Regression {
                key: s.key.clone(),
                metric: Some(s.metric),
                what: format!(
                    "global {} {} -> {}",
                    s.metric.name(),
                    s.base.map_or_else(|| "-".into(), |v| format!("{v:.3}")),
                    s.new.map_or_else(|| "-".into(), |v| format!("{v:.3}"))
                ),
                severity: metrics::severity(s.metric, s.base, s.new),
            });
        }
    }
    // Worst first; ties keep case order (a stable sort).
    summary
        .worst
        .sort_by(|a, b| b.severity.total_cmp(&a.severity));
    summary
}

#[cfg(test)]
mod tests;

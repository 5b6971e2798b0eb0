//! Regression gates: a TOML file of limits that a comparison must stay within.
//!
//! ```toml
//! [[gate]]
//! metric = "l2"                     # any compared metric (see `Metric::name`)
//! max_ratio = 1.05                  # NEW/BASE above this is a breach
//! where = { boundary = "lrbp" }     # optional: experiment, problem, label, layout,
//!                                   # boundary, interior; a name or a list of names
//!
//! [[gate]]
//! metric = "order_l2"               # order_l2 or order_linf: each series' global order
//! max_order_drop = 0.1              # BASE − NEW above this is a breach
//!
//! [[gate]]
//! metric = "solve_s"                # a timing: the medians of repeats are compared
//! max_ratio = 1.5
//! min_seconds = 0.05                # optional (default 0.05): faster cases are not gated
//! ```
//!
//! Entry points: [`Gates::load`] (errors name the file, line, column and key, and say what
//! is valid) and [`Gates::evaluate`].
//!
//! # note
//! A value that BASE has and NEW lost (the case failed) breaches any gate on it. A gate
//! that matches nothing is reported, not an error (its filter may name a plugin the runs do
//! not hold). A timing gate says what it compares (the medians of repeats, or a single
//! timing) and the noise it tolerates.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{CaseKey, Comparison, Metric, MetricKind, ratio};
use crate::document::{Document, Node, list};
use crate::{InputError, InputKind, ManifestError, read_text};

/// The most gates one file may hold.
const MAX_GATES: usize = 10_000;
/// The default `min_seconds` of a timing gate.
const MIN_SECONDS: f64 = 0.05;
/// The keys of a `where` table.
const WHERE_KEYS: [&str; 6] = [
    "experiment",
    "problem",
    "label",
    "layout",
    "boundary",
    "interior",
];
const GATE_KEYS: [&str; 5] = [
    "metric",
    "max_ratio",
    "max_order_drop",
    "where",
    "min_seconds",
];

/// A gates file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum GatesError {
    /// The file cannot be read, is too large, or is not UTF-8 text.
    #[error(transparent)]
    Read(#[from] InputError),
    /// The content is invalid. The error names the file, line, column and key and says what
    /// is valid; it is the manifest reader's located error, as the same TOML reader reads
    /// this file.
    #[error(transparent)]
    Invalid(#[from] ManifestError),
}

/// One gate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gate {
    /// Where it was written: `FILE:LINE`.
    pub at: String,
    /// The metric gated.
    pub metric: Metric,
    /// The largest NEW/BASE allowed (errors, counts, timings).
    pub max_ratio: Option<f64>,
    /// The largest drop of a global order allowed (orders).
    pub max_order_drop: Option<f64>,
    /// Timings: cases under this many seconds on both sides are not gated.
    pub min_seconds: f64,
    /// The cases it applies to: key → accepted names (all cases when empty).
    pub filter: BTreeMap<String, Vec<String>>,
}

impl Gate {
    fn applies(&self, key: &CaseKey, boundary: &str, interior: &str) -> bool {
        self.filter.iter().all(|(k, names)| {
            let v = match k.as_str() {
                "experiment" => &key.experiment,
                "problem" => &key.problem,
                "label" => &key.label,
                "layout" => &key.layout,
                "boundary" => boundary,
                _ => interior,
            };
            names.iter().any(|n| n == v)
        })
    }

    /// The gate in words: `l2 max_ratio 1.05 where boundary = lrbp`.
    pub fn describe(&self) -> String {
        let limit = match (self.max_ratio, self.max_order_drop) {
            (Some(r), _) => format!("max_ratio {r}"),
            (_, Some(d)) => format!("max_order_drop {d}"),
            _ => String::new(),
        };
        let filter: Vec<String> = self
            .filter
            .iter()
            .map(|(k, v)| format!("{k} = {}", v.join("|")))
            .collect();
        let mut s = format!("{} {limit}", self.metric.name());
        if !filter.is_empty() {
            s.push_str(&format!(" where {}", filter.join(", ")));
        }
        s
    }
}

/// A parsed gates file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gates {
    /// The file.
    pub file: PathBuf,
    /// Its gates, in file order.
    pub gates: Vec<Gate>,
}

/// One value over its gate's limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Breach {
    /// The gate, in words.
    pub gate: String,
    /// Where the gate was written: `FILE:LINE`.
    pub at: String,
    /// The case (or, for a global order, the series).
    pub key: CaseKey,
    /// The metric.
    pub metric: Metric,
    /// BASE's value.
    pub base: Option<f64>,
    /// NEW's value (`None`: lost).
    pub new: Option<f64>,
    /// NEW/BASE, or for an order the drop BASE − NEW.
    pub measured: Option<f64>,
    /// The limit it exceeds.
    pub limit: f64,
}

/// The gates judged against a comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GateOutcome {
    /// The gates file.
    pub file: PathBuf,
    /// Its gates.
    pub gates: Vec<Gate>,
    /// Values checked against a gate.
    pub checked: usize,
    /// The breaches, in gate order then case order.
    pub breaches: Vec<Breach>,
    /// What the gates compared and tolerated, and gates that matched nothing.
    pub notes: Vec<String>,
}

impl GateOutcome {
    /// Whether no gate is breached.
    pub fn passed(&self) -> bool {
        self.breaches.is_empty()
    }
}

impl Gates {
    /// Reads and validates the gates file at `path` (through the bounded reader, at most
    /// the cap of [`InputKind::GATES`]).
    pub fn load(path: &Path) -> Result<Self, GatesError> {
        let text = read_text(path, InputKind::GATES)?;
        Self::parse(path, text.strip_prefix('\u{feff}').unwrap_or(&text))
    }

    /// Validates gates text; `file` is used in messages.
    pub fn parse(file: &Path, text: &str) -> Result<Self, GatesError> {
        let doc = Document::parse(file, text)?;
        let root = doc.root(&["gate"])?;
        let Some(node) = root.get("gate") else {
            return Err(root
                .error("no gates: add `[[gate]]` tables with `metric` and a limit".into())
                .into());
        };
        let items = node.as_array("an array of `[[gate]]` tables")?;
        if items.len() > MAX_GATES {
            return Err(node
                .error(format!("{} gates; at most {MAX_GATES}", items.len()))
                .into());
        }
        let gates = items
            .iter()
            .map(|item| gate(file, item))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            file: file.to_path_buf(),
            gates,
        })
    }
}

fn gate(file: &Path, item: &Node<'_, '_>) -> Result<Gate, GatesError> {
    let t = item.as_table(&GATE_KEYS)?;
    let m = t.require("metric", "the metric gated, such as \"l2\"")?;
    let names: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
    let name = m.as_str("a metric name")?;
    let metric = Metric::from_name(name).ok_or_else(|| {
        m.error(format!(
            "unknown metric `{name}`; valid metrics: {}",
            list(&names)
        ))
    })?;
    let is_order = metric.kind() == MetricKind::Order;
    let positive = |key: &str, min: f64, what: &str| -> Result<Option<f64>, ManifestError> {
        t.get(key)
            .map(|n| {
                let v = n.as_number()?;
                if v < min {
                    return Err(n.error(format!("{what}, got {v}")));
                }
                Ok(v)
            })
            .transpose()
    };
    let max_ratio = positive("max_ratio", f64::MIN_POSITIVE, "must be > 0")?;
    let max_order_drop = positive("max_order_drop", 0.0, "must be >= 0")?;
    let min_seconds = positive("min_seconds", 0.0, "must be >= 0")?;
    let wrong = |key: &str, message: String| -> GatesError {
        match t.get(key) {
            Some(n) => n.error(message).into(),
            None => t.error(message).into(),
        }
    };
    match (is_order, max_ratio.is_some(), max_order_drop.is_some()) {
        (true, _, false) => {
            return Err(wrong(
                "max_ratio",
                format!("an order gate (`{name}`) takes `max_order_drop`, such as 0.1"),
            ));
        }
        (false, _, true) => {
            return Err(wrong(
                "max_order_drop",
                format!(
                    "`max_order_drop` is for `order_l2` and `order_linf`; `{name}` takes \
                     `max_ratio`"
                ),
            ));
        }
        (false, false, false) => {
            return Err(t
                .error(format!(
                    "missing key `max_ratio`: the largest NEW/BASE of `{name}`"
                ))
                .into());
        }
        (true, true, true) => {
            return Err(wrong(
                "max_ratio",
                format!("an order gate (`{name}`) takes only `max_order_drop`"),
            ));
        }
        _ => {}
    }
    if min_seconds.is_some() && metric.kind() != MetricKind::Timing {
        return Err(wrong(
            "min_seconds",
            "`min_seconds` is for timing gates (metrics ending in `_s`)".into(),
        ));
    }
    let mut filter = BTreeMap::new();
    if let Some(w) = t.get("where") {
        let wt = w.as_table(&WHERE_KEYS)?;
        for key in WHERE_KEYS {
            let Some(v) = wt.get(key) else { continue };
            let names = if v.is_array() {
                v.as_array("a name or a list of names")?
                    .iter()
                    .map(|n| n.as_str("a name").map(str::to_string))
                    .collect::<Result<Vec<_>, _>>()?
            } else {
                vec![v.as_str("a name or a list of names")?.to_string()]
            };
            filter.insert(key.to_string(), names);
        }
    }
    Ok(Gate {
        at: format!("{}:{}", file.display(), item.line()),
        metric,
        max_ratio,
        max_order_drop,
        min_seconds: min_seconds.unwrap_or(MIN_SECONDS),
        filter,
    })
}

impl Gates {
    /// Judges every gate against `comparison`.
    pub fn evaluate(&self, comparison: &Comparison) -> GateOutcome {
        // Each series' methods, from its cases.
        let mut methods: BTreeMap<CaseKey, (&str, &str)> = BTreeMap::new();
        for c in &comparison.cases {
            methods
                .entry(c.key.series())
                .or_insert((&c.boundary, &c.interior));
        }
        let mut outcome = GateOutcome {
            file: self.file.clone(),
            gates: self.gates.clone(),
            checked: 0,
            breaches: Vec::new(),
            notes: Vec::new(),
        };
        for g in &self.gates {
            let before = outcome.checked;
            if let Some(drop) = g.max_order_drop {
                for s in comparison.series.iter().filter(|s| s.metric == g.metric) {
                    let (b, i) = methods.get(&s.key).copied().unwrap_or(("", ""));
                    let Some(base) = s.base.filter(|_| g.applies(&s.key, b, i)) else {
                        continue;
                    };
                    outcome.checked += 1;
                    let measured = s.new.map(|n| base - n);
                    if measured.is_none_or(|d| d > drop) {
                        outcome
                            .breaches
                            .push(breach(g, &s.key, base, s.new, measured, drop));
                    }
                }
            } else if let Some(limit) = g.max_ratio {
                let timing = g.metric.kind() == MetricKind::Timing;
                let mut spread: f64 = 0.0;
                for c in &comparison.cases {
                    if !g.applies(&c.key, &c.boundary, &c.interior) {
                        continue;
                    }
                    let Some(m) = c.metrics.iter().find(|m| m.metric == g.metric) else {
                        continue;
                    };
                    let Some(base) = m.base else { continue };
                    if timing && base < g.min_seconds && m.new.is_none_or(|n| n < g.min_seconds) {
                        continue;
                    }
                    outcome.checked += 1;
                    if let Some([sb, sn]) = m.spread {
                        spread = spread.max(sb).max(sn);
                    }
                    let measured = m.new.and_then(|n| ratio(base, n));
                    if measured.is_none_or(|r| r > limit) {
                        outcome
                            .breaches
                            .push(breach(g, &c.key, base, m.new, measured, limit));
                    }
                }
                if timing {
                    outcome
                        .notes
                        .push(timing_note(g, limit, spread, comparison));
                }
            }
            if outcome.checked == before {
                outcome.notes.push(format!(
                    "gate `{}` ({}) matched no value: nothing was checked",
                    g.describe(),
                    g.at
                ));
            }
        }
        outcome
    }
}

fn breach(
    g: &Gate,
    key: &CaseKey,
    base: f64,
    new: Option<f64>,
    measured: Option<f64>,
    limit: f64,
) -> Breach {
    Breach {
        gate: g.describe(),
        at: g.at.clone(),
        key: key.clone(),
        metric: g.metric,
        base: Some(base),
        new,
        measured,
        limit,
    }
}

/// What a timing gate compared and the noise it tolerates.
fn timing_note(g: &Gate, limit: f64, spread: f64, comparison: &Comparison) -> String {
    let repeated = comparison
        .cases
        .iter()
        .any(|c| c.repeats[0] > 1 || c.repeats[1] > 1);
    let what = if repeated {
        format!(
            "compares the medians of the repeats (largest spread of the repeats, (max - min) / \
             median: {:.0}%)",
            100.0 * spread
        )
    } else {
        "compares a single timing per case (no repeats, so no median)".to_string()
    };
    let mut note = format!(
        "timing gate `{}` ({}) {what}; it tolerates NEW up to {:.0}% slower than BASE, and \
         does not gate cases under {} s on both sides (timer and scheduling noise)",
        g.describe(),
        g.at,
        100.0 * (limit - 1.0),
        g.min_seconds
    );
    if repeated && spread > limit - 1.0 {
        note.push_str(
            "; the repeats spread more than the gate tolerates, so it may breach on noise",
        );
    }
    note
}

//! Plain-text summaries of a run: one convergence table per problem and method, and the
//! per-run diagnostics printed with `-v`.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::{RunRecord, Status, series};

/// How many run records are ok, failed and skipped; displayed as `N ok, N failed, N skipped`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StatusCounts {
    /// Records with [`Status::Ok`].
    pub ok: usize,
    /// Records with [`Status::Failed`].
    pub failed: usize,
    /// Records with [`Status::Skipped`].
    pub skipped: usize,
}

impl StatusCounts {
    /// The counts of `records`.
    pub fn of<'a>(records: impl IntoIterator<Item = &'a RunRecord>) -> Self {
        let mut counts = Self::default();
        for r in records {
            match r.status {
                Status::Ok => counts.ok += 1,
                Status::Failed => counts.failed += 1,
                Status::Skipped => counts.skipped += 1,
            }
        }
        counts
    }
}

impl std::fmt::Display for StatusCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ok, {} failed, {} skipped",
            self.ok, self.failed, self.skipped
        )
    }
}

fn mean(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let v: Vec<f64> = values.flatten().filter(|x| x.is_finite()).collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn num(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or_else(|| "-".to_string(), f)
}

/// The records of one (experiment, problem, label) group, by resolution, coarsest first.
struct Group<'a> {
    records: Vec<(usize, &'a RunRecord)>,
}

/// The convergence tables: for each problem and method, one row per resolution with the
/// errors and local orders (means over seeds when there are several), then the global
/// least-squares orders, then the counts of ok, failed and skipped runs.
pub fn summary(records: &[RunRecord]) -> String {
    let mut out = String::new();
    let mut order: Vec<(&str, &str, &str)> = Vec::new();
    let mut groups: BTreeMap<(&str, &str, &str), Group<'_>> = BTreeMap::new();
    for (i, r) in records.iter().enumerate() {
        let key = (r.experiment.as_str(), r.problem.as_str(), r.label.as_str());
        groups
            .entry(key)
            .or_insert_with(|| {
                order.push(key);
                Group {
                    records: Vec::new(),
                }
            })
            .records
            .push((i, r));
    }
    let all_series = series(records);
    for key in order {
        let group = &groups[&key];
        let first = group.records[0].1;
        let seeds: std::collections::BTreeSet<u64> =
            group.records.iter().map(|(_, r)| r.seed).collect();
        let _ = writeln!(
            out,
            "\n{} · {} (boundary `{}`, interior `{}`) · {} seed{}",
            first.problem,
            first.label,
            first.boundary,
            first.interior,
            seeds.len(),
            if seeds.len() == 1 {
                ""
            } else {
                "s, means over seeds"
            }
        );
        let _ = writeln!(
            out,
            "  {:>6} {:>10} {:>11} {:>11} {:>9} {:>10}  status",
            "n", "dr", "L2", "Linf", "order L2", "order Linf"
        );
        // Rows keyed by the exact spacing; a case whose domain failed has none and sorts last.
        let mut rows: Vec<(Option<f64>, Option<u64>, Vec<&RunRecord>)> = Vec::new();
        for (_, r) in &group.records {
            match rows
                .iter_mut()
                .find(|row| row.0.map(f64::to_bits) == r.dr.map(f64::to_bits) && row.1 == r.n)
            {
                Some(row) => row.2.push(r),
                None => rows.push((r.dr, r.n, vec![r])),
            }
        }
        rows.sort_by(|a, b| {
            let da = a.0.unwrap_or(f64::NEG_INFINITY);
            let db = b.0.unwrap_or(f64::NEG_INFINITY);
            db.total_cmp(&da)
        });
        for (dr, n, runs) in &rows {
            let ok: Vec<&RunRecord> = runs
                .iter()
                .copied()
                .filter(|r| r.status == Status::Ok)
                .collect();
            let status = if ok.len() == runs.len() {
                "ok".to_string()
            } else {
                let bad = runs
                    .iter()
                    .find(|r| r.status != Status::Ok)
                    .map_or("", |r| r.message.as_str());
                let kind = runs
                    .iter()
                    .find(|r| r.status != Status::Ok)
                    .map_or("", |r| r.status.as_str());
                let mut msg: String = bad.chars().take(100).collect();
                if bad.chars().count() > 100 {
                    msg.push('…');
                }
                format!("{}/{} ok; {kind}: {msg}", ok.len(), runs.len())
            };
            let _ = writeln!(
                out,
                "  {:>6} {:>10} {:>11} {:>11} {:>9} {:>10}  {status}",
                n.map_or_else(|| "-".into(), |n| n.to_string()),
                num(*dr, |v| format!("{v:.5}")),
                num(mean(ok.iter().map(|r| r.l2)), |v| format!("{v:.4e}")),
                num(mean(ok.iter().map(|r| r.linf)), |v| format!("{v:.4e}")),
                num(mean(ok.iter().map(|r| r.order_l2)), |v| format!("{v:.3}")),
                num(mean(ok.iter().map(|r| r.order_linf)), |v| format!("{v:.3}")),
            );
        }
        let mine: Vec<_> = all_series
            .iter()
            .filter(|s| {
                let r = s.first(records);
                (r.experiment.as_str(), r.problem.as_str(), r.label.as_str()) == key
            })
            .collect();
        let g2 = mean(mine.iter().map(|s| s.global_l2));
        let gi = mean(mine.iter().map(|s| s.global_linf));
        let _ = writeln!(
            out,
            "  global order (least-squares slope of log e against log dr){}: L2 {}, Linf {}",
            if mine.len() > 1 {
                ", mean over series"
            } else {
                ""
            },
            num(g2, |v| format!("{v:.4}")),
            num(gi, |v| format!("{v:.4}")),
        );
    }
    let _ = writeln!(
        out,
        "\n{} runs: {}",
        records.len(),
        StatusCounts::of(records)
    );
    out
}

/// One line per run with its solve figures and diagnostics (for `-v`).
pub fn diagnostics(records: &[RunRecord]) -> String {
    let mut out = String::new();
    for r in records {
        let _ = write!(
            out,
            "{} {} n={} seed={} [{}]",
            r.problem,
            r.label,
            r.n.map_or_else(|| "-".into(), |n| n.to_string()),
            r.seed,
            r.status.as_str()
        );
        if r.status == Status::Ok {
            let _ = write!(
                out,
                " unknowns={} nnz={} residual={} multiplier={} shift={} setup={}s solve={}s",
                r.unknowns.unwrap_or_default(),
                r.nnz.unwrap_or_default(),
                num(r.residual, |v| format!("{v:.2e}")),
                num(r.multiplier, |v| format!("{v:.3e}")),
                num(r.shift, |v| format!("{v:.3e}")),
                num(r.setup_s, |v| format!("{v:.3}")),
                num(r.solve_s, |v| format!("{v:.3}")),
            );
            for (k, v) in &r.diagnostics {
                let _ = write!(out, " {k}={v}");
            }
        } else {
            let _ = write!(out, " {}", r.message);
        }
        out.push('\n');
    }
    out
}

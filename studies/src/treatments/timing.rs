//! The timing table of "Which wall treatment?", from `experiments/timing.toml`: every case run
//! several times (`[experiment] repeats`, each repeat a case of its own), the repeats checked
//! bit-identical by the harness; the median of the repeats' wall times with their minimum and
//! maximum.

use bcbench_report::Table;

use super::{ordered, treatment};
use crate::stats::median;
use crate::{RunRecord, Status};

/// The table's name.
pub const TABLE: &str = "timing";

/// The fewest repeats the study is meant to have: below, the table says so.
pub const MIN_REPEATS: usize = 5;

/// One case and its repeats.
struct Timed<'a> {
    first: &'a RunRecord,
    setup: Vec<f64>,
    solve: Vec<f64>,
    failed: Option<&'a RunRecord>,
}

/// (median, min, max) of a sample; all `None` when it is empty.
type Spread = (Option<f64>, Option<f64>, Option<f64>);

fn spread(v: &[f64]) -> Spread {
    if v.is_empty() {
        return (None, None, None);
    }
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (Some(median(v)), Some(lo), Some(hi))
}

/// The timing table (`timing`): one row per case, in study order; `None` without records.
pub fn table(timing: &[RunRecord]) -> Option<Table> {
    if timing.is_empty() {
        return None;
    }
    // The repeats of a case share every input but their index: the key of the case.
    let key = |r: &RunRecord| {
        format!(
            "{}\n{}\n{}\n{}\n{:?}\n{}\n{}",
            r.problem, r.label, r.boundary_params, r.layout, r.n, r.seed, r.noise
        )
    };
    let keys: Vec<String> = timing.iter().map(key).collect();
    let ids = ordered(keys.iter().map(String::as_str));
    let cases: Vec<Timed<'_>> = ids
        .iter()
        .filter_map(|id| {
            let runs: Vec<&RunRecord> = (timing.iter().zip(&keys))
                .filter(|(_, k)| k.as_str() == *id)
                .map(|(r, _)| r)
                .collect();
            let ok: Vec<&&RunRecord> = runs.iter().filter(|r| r.status == Status::Ok).collect();
            Some(Timed {
                first: runs.first()?,
                setup: ok.iter().filter_map(|r| r.setup_s).collect(),
                solve: ok.iter().filter_map(|r| r.solve_s).collect(),
                failed: runs.iter().find(|r| r.status != Status::Ok).copied(),
            })
        })
        .collect();
    let total: Vec<Vec<f64>> = cases
        .iter()
        .map(|c| c.setup.iter().zip(&c.solve).map(|(a, b)| a + b).collect())
        .collect();
    let text = |f: &dyn Fn(&Timed<'_>) -> String| cases.iter().map(f).collect::<Vec<_>>();
    // (median, min, max) of setup+solve, setup and solve, per case.
    let stats: Vec<[Spread; 3]> = cases
        .iter()
        .zip(&total)
        .map(|(c, t)| [spread(t), spread(&c.setup), spread(&c.solve)])
        .collect();
    let column = |which: usize, pick: fn(&Spread) -> Option<f64>| {
        stats.iter().map(|s| pick(&s[which])).collect::<Vec<_>>()
    };
    let (med, min, max) = (|s: &Spread| s.0, |s: &Spread| s.1, |s: &Spread| s.2);
    let repeats: Vec<usize> = cases.iter().map(|c| c.setup.len()).collect();
    let fewest = repeats.iter().copied().min().unwrap_or(0);
    let mut t = Table::new(
        TABLE,
        "Timings: the median wall time of repeated solves, with the fastest and slowest repeat",
    )
    .text("shape", text(&|c| c.first.problem.clone()))
    .text("interior", text(&|c| c.first.interior.clone()))
    .text("treatment", text(&|c| treatment(c.first).to_string()))
    .text("layout", text(&|c| c.first.layout.clone()))
    .count("n", cases.iter().map(|c| c.first.n).collect())
    .count("repeats", repeats.iter().map(|r| Some(*r as u64)).collect())
    .float("setup+solve s median", column(0, med))
    .float("setup+solve s min", column(0, min))
    .float("setup+solve s max", column(0, max))
    .float("setup s median", column(1, med))
    .float("solve s median", column(2, med))
    .float("solve s min", column(2, min))
    .float("solve s max", column(2, max))
    .text(
        "note",
        text(&|c| {
            c.failed
                .map(|r| format!("{}: {}", r.status.as_str(), r.message))
                .unwrap_or_default()
        }),
    )
    .note(
        "wall-clock seconds of each repeat of the case (setup: particles, the treatment's \
         setup and the assembly; solve: the sparse LU and the triangular solves), each repeat a \
         case of its own (`reproduce --no-cache` times every one afresh; a cached rerun reads \
         the repeats of the run that filled the cache, never one timing for all), with as many \
         cases running at once as the run has threads; the harness checks that every repeat \
         gives the same results to the bit, so the repeats time the same work",
    );
    if fewest < MIN_REPEATS {
        t = t.note(&format!(
            "some cases have fewer than {MIN_REPEATS} successful repeats ({fewest})"
        ));
    }
    Some(t)
}

/// The text before the table: what was timed and how.
pub fn text(table: &Table) -> String {
    let rows = match table.columns.first() {
        Some((_, bcbench_report::Cells::Text(v))) => v.len(),
        _ => 0,
    };
    format!(
        "The setup+solve times of the tables above are single runs. The timing study \
         (`experiments/timing.toml`) runs each of its {rows} cases several times, every repeat \
         a case of its own; the table gives the median of the repeats with the fastest and the \
         slowest one.\n\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(id: &str, b: &str, setup: f64, solve: f64) -> RunRecord {
        RunRecord {
            experiment: "timing".into(),
            case_id: format!("{id}{setup}"),
            label: format!("mps-{b}"),
            boundary: b.into(),
            interior: "mps".into(),
            problem: "box".into(),
            layout: "vertex-centred".into(),
            n: Some(81),
            setup_s: Some(setup),
            solve_s: Some(solve),
            status: Status::Ok,
            ..RunRecord::default()
        }
    }

    #[test]
    fn medians_and_ranges_of_the_repeats() {
        let mut runs: Vec<RunRecord> = [0.3, 0.1, 0.2, 0.5, 0.4]
            .iter()
            .map(|s| run("a", "lrbp", *s, 2.0 * s))
            .collect();
        runs.extend((1..=5).map(|k| run("b", "vpm", 0.01 * k as f64, 0.01)));
        let t = table(&runs).unwrap();
        assert_eq!(t.text_at("treatment", 0), Some("lrbp"));
        assert_eq!(t.number("repeats", 0), Some(5.0));
        assert_eq!(t.number("setup s median", 0), Some(0.3));
        assert!((t.number("setup+solve s median", 0).unwrap() - 0.9).abs() < 1e-15);
        assert!((t.number("setup+solve s min", 0).unwrap() - 0.3).abs() < 1e-15);
        assert!((t.number("setup+solve s max", 0).unwrap() - 1.5).abs() < 1e-15);
        assert_eq!(t.number("solve s max", 1), Some(0.01));
        assert!(!t.notes.iter().any(|n| n.contains("fewer than")));
        assert!(text(&t).contains("each of its 2 cases"));
        let mut short = runs[..3].to_vec();
        short[2].status = Status::Failed;
        short[2].message = "repeat 3 of 3 gave other results".into();
        let t = table(&short).unwrap();
        assert_eq!(t.number("repeats", 0), Some(2.0));
        assert!(t.notes.iter().any(|n| n.contains("fewer than 5")));
        assert!(
            t.text_at("note", 0)
                .unwrap()
                .starts_with("failed: repeat 3")
        );
        assert!(table(&[]).is_none());
    }
}

//! Convergence series and their orders.
//!
//! A series is the set of successful runs that share every input but the resolution (same
//! experiment and `series_id`: problem, particle layout, seed, method and parameters). Sorted
//! by `dr` descending, the local order of run k against run k−1 is
//! `log(e_{k−1}/e_k) / log(dr_{k−1}/dr_k)`; the global order is the least-squares slope of
//! `log e` against `log dr` over the whole series (both from [`bcbench_core`]).

use std::collections::BTreeMap;

use bcbench_core::{convergence_orders, global_order};

use crate::{RunRecord, Status};

/// One convergence series of a set of records: the indices of its runs and their global
/// orders. What the runs share (experiment, problem, method, seed, …) is read from any of
/// them, such as [`Series::first`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Indices of the series' successful records, coarsest first.
    pub runs: Vec<usize>,
    /// Least-squares order of the L2 error, if at least two grids have a positive error.
    pub global_l2: Option<f64>,
    /// Least-squares order of the L∞ error.
    pub global_linf: Option<f64>,
}

impl Series {
    /// The coarsest run of the series (every series has at least one run).
    pub fn first<'r>(&self, records: &'r [RunRecord]) -> &'r RunRecord {
        &records[self.runs[0]]
    }

    /// `pick` of every run of the series, coarsest first; `None` reads as NaN.
    fn column(&self, records: &[RunRecord], pick: fn(&RunRecord) -> Option<f64>) -> Vec<f64> {
        self.runs
            .iter()
            .map(|&i| pick(&records[i]).unwrap_or(f64::NAN))
            .collect()
    }
}

/// Groups the successful records into series, in order of first appearance.
pub fn series(records: &[RunRecord]) -> Vec<Series> {
    let mut index: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    let mut out: Vec<Series> = Vec::new();
    for (i, r) in records.iter().enumerate() {
        if r.status != Status::Ok || r.dr.is_none() {
            continue;
        }
        let k = *index
            .entry((&r.experiment, &r.series_id))
            .or_insert_with(|| {
                out.push(Series {
                    runs: Vec::new(),
                    global_l2: None,
                    global_linf: None,
                });
                out.len() - 1
            });
        out[k].runs.push(i);
    }
    for s in &mut out {
        let dr = |i: &usize| records[*i].dr.unwrap_or(f64::NAN);
        // Coarse to fine; ties keep record order so the result never depends on sorting.
        s.runs
            .sort_by(|a, b| dr(b).total_cmp(&dr(a)).then(a.cmp(b)));
        let h = s.column(records, |r| r.dr);
        s.global_l2 = global_order(&h, &s.column(records, |r| r.l2));
        s.global_linf = global_order(&h, &s.column(records, |r| r.linf));
    }
    out
}

/// Sets `order_l2` and `order_linf` of every record: against the next coarser run of its
/// series, `None` for the coarsest run and for runs that are not ok.
pub fn fill_orders(records: &mut [RunRecord]) {
    for r in records.iter_mut() {
        r.order_l2 = None;
        r.order_linf = None;
    }
    for s in series(records) {
        let h = s.column(records, |r| r.dr);
        let o2 = convergence_orders(&h, &s.column(records, |r| r.l2));
        let oi = convergence_orders(&h, &s.column(records, |r| r.linf));
        for (k, &i) in s.runs.iter().enumerate() {
            records[i].order_l2 = o2[k];
            records[i].order_linf = oi[k];
        }
    }
}

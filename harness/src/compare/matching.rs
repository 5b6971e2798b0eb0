//! Which record of BASE is "the same case" as which record of NEW.
//!
//! A case is named by what a person means by it: experiment, problem, method label,
//! resolution (`n`, or `dr` when the manifest gives spacings), lattice layout, lattice offset
//! and seed ([`CaseKey`]). The case id is not used: it digests the resolved plugin
//! parameters, so a changed parameter would make one case removed and another added.
//!
//! # note
//! Two records of one side may share those fields and differ in another input (a study that
//! varies `re_factor` or the noise under one label). The key of such a group then also holds
//! the inputs that differ within it, on both sides ([`CaseKey::variant`]), so the cases still
//! pair up. Records that share every input are repeats of one case: their timings are
//! compared by their medians.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::RunRecord;

/// What names a case across two runs.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct CaseKey {
    /// Experiment name.
    pub experiment: String,
    /// Problem name.
    pub problem: String,
    /// Method label.
    pub label: String,
    /// `n=41`, or `dr=0.1` when the resolution was given as a spacing.
    pub resolution: String,
    /// Lattice layout.
    pub layout: String,
    /// Lattice offset in units of `dr`, as `x,y`.
    pub offset: String,
    /// Perturbation seed.
    pub seed: u64,
    /// The other inputs that tell apart records sharing the fields above (such as
    /// `re_factor=3.1`); empty when none do.
    pub variant: String,
}

impl CaseKey {
    /// The key of `r` without a variant.
    fn of(r: &RunRecord) -> Self {
        let resolution = match (r.n, r.dr) {
            (Some(n), _) => format!("n={n}"),
            (None, Some(dr)) => format!("dr={dr}"),
            (None, None) => "n=?".into(),
        };
        Self {
            experiment: r.experiment.clone(),
            problem: r.problem.clone(),
            label: r.label.clone(),
            resolution,
            layout: r.layout.clone(),
            offset: format!("{},{}", r.offset_x, r.offset_y),
            seed: r.seed,
            variant: String::new(),
        }
    }

    /// The key of the case's convergence series: the same without the resolution.
    pub fn series(&self) -> CaseKey {
        CaseKey {
            resolution: String::new(),
            ..self.clone()
        }
    }
}

impl fmt::Display for CaseKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}/{}", self.experiment, self.problem, self.label)?;
        if !self.resolution.is_empty() {
            write!(f, " {}", self.resolution)?;
        }
        write!(f, " {}", self.layout)?;
        if self.offset != "0,0" {
            write!(f, " offset=({})", self.offset)?;
        }
        write!(f, " seed={}", self.seed)?;
        if !self.variant.is_empty() {
            write!(f, " [{}]", self.variant)?;
        }
        Ok(())
    }
}

/// Reads one input of a record as text.
pub(crate) type Read = fn(&RunRecord) -> String;

/// The inputs of a case beside its key, by column name, and whether they can tell apart
/// records sharing a [`CaseKey`] (without variant) on one side: a method's parameters cannot
/// (a label names one method of a manifest), so a changed parameter never splits a case.
pub(crate) const INPUTS: [(&str, Read, bool); 12] = [
    ("boundary", |r| r.boundary.clone(), true),
    ("interior", |r| r.interior.clone(), true),
    ("boundary_params", |r| r.boundary_params.clone(), false),
    ("interior_params", |r| r.interior_params.clone(), false),
    ("solver", |r| r.solver.clone(), true),
    ("shape", |r| r.shape.clone(), true),
    ("solution", |r| r.solution.clone(), true),
    ("bc", |r| r.bc.clone(), true),
    ("re_factor", |r| r.re_factor.to_string(), true),
    ("noise", |r| r.noise.to_string(), true),
    ("clearance", |r| r.clearance.to_string(), true),
    ("dr", |r| format!("{:?}", r.dr), false),
];

/// One case and the indices of its records on each side (several: repeats; none: that side
/// lacks it).
#[derive(Debug)]
pub(crate) struct Matched {
    /// The case.
    pub key: CaseKey,
    /// Its BASE records.
    pub base: Vec<usize>,
    /// Its NEW records.
    pub new: Vec<usize>,
}

/// Pairs the records of `base` and `new` by [`CaseKey`], in BASE order and then the cases
/// of NEW alone in NEW order.
pub(crate) fn match_records(base: &[RunRecord], new: &[RunRecord]) -> Vec<Matched> {
    let sides = [base, new];
    // Group both sides by the plain key, keeping first-appearance order.
    let mut groups: BTreeMap<CaseKey, usize> = BTreeMap::new();
    let mut order: Vec<(CaseKey, Vec<usize>, Vec<usize>)> = Vec::new();
    for (side, records) in sides.iter().enumerate() {
        for (i, r) in records.iter().enumerate() {
            let key = CaseKey::of(r);
            let k = *groups.entry(key.clone()).or_insert_with(|| {
                order.push((key, Vec::new(), Vec::new()));
                order.len() - 1
            });
            if side == 0 {
                order[k].1.push(i);
            } else {
                order[k].2.push(i);
            }
        }
    }
    let mut out = Vec::new();
    for (key, b, n) in order {
        // The fields that vary within one side of the group: a field that differs only
        // between the sides is a changed input, not what tells cases apart.
        let rb: Vec<&RunRecord> = b.iter().map(|&i| &base[i]).collect();
        let rn: Vec<&RunRecord> = n.iter().map(|&i| &new[i]).collect();
        let varies =
            |records: &[&RunRecord], get: Read| records.iter().any(|r| get(r) != get(records[0]));
        let varying: Vec<(&str, Read)> = INPUTS
            .iter()
            .filter(|(_, get, tells)| *tells && (varies(&rb, *get) || varies(&rn, *get)))
            .map(|&(name, get, _)| (name, get))
            .collect();
        let single = b.len() <= 1 && n.len() <= 1;
        if varying.is_empty() || single {
            out.push(Matched {
                key,
                base: b,
                new: n,
            });
            continue;
        }
        let variant = |r: &RunRecord| {
            varying
                .iter()
                .map(|(name, get)| format!("{name}={}", get(r)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let mut index: BTreeMap<String, usize> = BTreeMap::new();
        let first = out.len();
        for (side, indices) in [(0, &b), (1, &n)] {
            for &i in indices {
                let v = variant(&sides[side][i]);
                let k = *index.entry(v.clone()).or_insert_with(|| {
                    out.push(Matched {
                        key: CaseKey {
                            variant: v,
                            ..key.clone()
                        },
                        base: Vec::new(),
                        new: Vec::new(),
                    });
                    out.len() - 1 - first
                });
                let m = &mut out[first + k];
                if side == 0 {
                    m.base.push(i);
                } else {
                    m.new.push(i);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(label: &str, n: u64, re: f64) -> RunRecord {
        RunRecord {
            experiment: "e".into(),
            problem: "box".into(),
            label: label.into(),
            n: Some(n),
            re_factor: re,
            layout: "vertex-centred".into(),
            case_id: format!("{label}{n}{re}"),
            ..RunRecord::default()
        }
    }

    #[test]
    fn cases_pair_by_name_not_by_case_id() {
        let base = vec![
            record("A", 11, 2.1),
            record("A", 21, 2.1),
            record("B", 11, 2.1),
        ];
        let mut new = vec![
            record("A", 11, 2.1),
            record("A", 21, 2.1),
            record("C", 11, 2.1),
        ];
        new[0].case_id = "other parameters".into();
        let m = match_records(&base, &new);
        let shape: Vec<(String, usize, usize)> = m
            .iter()
            .map(|m| (m.key.to_string(), m.base.len(), m.new.len()))
            .collect();
        assert_eq!(
            shape,
            [
                ("e/box/A n=11 vertex-centred seed=0".to_string(), 1, 1),
                ("e/box/A n=21 vertex-centred seed=0".to_string(), 1, 1),
                ("e/box/B n=11 vertex-centred seed=0".to_string(), 1, 0),
                ("e/box/C n=11 vertex-centred seed=0".to_string(), 0, 1),
            ]
        );
    }

    #[test]
    fn records_sharing_the_key_are_told_apart_by_what_differs_and_repeats_group() {
        let base = vec![record("A", 11, 2.1), record("A", 11, 3.1)];
        let new = vec![
            record("A", 11, 3.1),
            record("A", 11, 2.1),
            record("A", 11, 2.1),
        ];
        let m = match_records(&base, &new);
        let shape: Vec<(&str, usize, usize)> = m
            .iter()
            .map(|m| (m.key.variant.as_str(), m.base.len(), m.new.len()))
            .collect();
        assert_eq!(shape, [("re_factor=2.1", 1, 2), ("re_factor=3.1", 1, 1)]);
        // A solver changed for every case between the sides does not split them.
        let mut changed = new.clone();
        for r in &mut changed {
            r.solver = "iterative:gmres+amg".into();
        }
        let m = match_records(&base, &changed);
        assert_eq!(m.len(), 2);
        assert!(m.iter().all(|m| !m.base.is_empty() && !m.new.is_empty()));
        // A change of re_factor for a case alone on each side is a changed input, not a
        // removed and an added case.
        let m = match_records(&base[..1], &new[..1]);
        assert_eq!(m.len(), 1);
        assert_eq!((m[0].base.len(), m[0].new.len()), (1, 1));
    }
}

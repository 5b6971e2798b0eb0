//! Splitting an experiment over machines: `bcbench run MANIFEST --shard K/N` runs a
//! deterministic share of the manifest's cases, and [`crate::merge_shards`] puts the shares
//! back together.
//!
//! The split balances an estimate of each case's cost, not the case count: the cost of a case
//! is its expected number of matrix non-zeros, `(domain area / dr²) · re_factor²` (particles
//! times neighbours per particle). Cases are ordered by decreasing cost, ties broken by case id
//! and label, and each goes to the shard with the least total cost so far (greedy
//! longest-processing-time assignment; ties to the lower shard). The result depends only on
//! the set of cases, never on the order of the manifest's lists, and every case is in exactly
//! one shard.
//!
//! A shard's output directory holds the usual `runs.csv`, `runs.parquet` and `runs.mcap`
//! (its cases only, orders computed over what it holds) and [`SHARD_FILE`], which records the
//! whole manifest's plan: every case id in manifest order, and which of them this shard ran.
//!
//! Entry points: [`Shard`] (parsed from `K/N`), [`case_cost`], [`assign_shards`], [`plan`],
//! [`run_shard`].

use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::runner::Prepared;
use crate::{
    CacheStats, Case, Error, LoggedRun, Manifest, OutputDir, Registry, Resolution, RunOptions,
    RunRecord, SetInfo, Store, digest, manifest_hash, output_error, run_cached,
};

/// Name of the plan file in a shard's output directory.
pub const SHARD_FILE: &str = "shard.json";

/// Version of the [`SHARD_FILE`] format (2: a plan entry's resolution is `nodes` or
/// `spacing`, as the manifest gave it).
pub const SHARD_FORMAT: u32 = 2;

/// The most shards a split may have (the most Slurm array tasks `bcbench slurm` writes): a
/// larger `N` is refused before anything is sized by it.
pub const MAX_SHARDS: usize = 100_000;

/// One share of an experiment: shard `index` (1-based) of `count`. In [`SHARD_FILE`] its
/// fields are `shard` and `shards`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// Which share, in `1..=count`.
    #[serde(rename = "shard")]
    pub index: usize,
    /// How many shares.
    #[serde(rename = "shards")]
    pub count: usize,
}

/// A `--shard` value that is not `K/N` with `1 <= K <= N <=` [`MAX_SHARDS`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "invalid shard `{text}`: {reason}; expected K/N with 1 <= K <= N <= {MAX_SHARDS}, such as \
     2/4"
)]
pub struct ShardSpecError {
    /// The text given.
    pub text: String,
    /// What is wrong with it.
    pub reason: String,
}

impl FromStr for Shard {
    type Err = ShardSpecError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let fail = |reason: &str| ShardSpecError {
            text: text.to_string(),
            reason: reason.to_string(),
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| fail("there is no `/`"))?;
        let number = |s: &str, what: &str| {
            let t = s.trim();
            if !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()) {
                // All digits: only too many of them fail to parse.
                t.parse::<usize>()
                    .ok()
                    .filter(|&v| v <= MAX_SHARDS)
                    .ok_or_else(|| fail(&format!("{what} `{t}` is too large")))
            } else {
                Err(fail(&format!("{what} `{s}` is not a whole number")))
            }
        };
        let (index, count) = (number(k, "K")?, number(n, "N")?);
        Self::new(index, count).map_err(|e| fail(&e))
    }
}

impl Shard {
    /// Shard `index` of `count`, if `1 <= index <= count <=` [`MAX_SHARDS`]; otherwise what
    /// is wrong.
    pub fn new(index: usize, count: usize) -> Result<Self, String> {
        if count == 0 {
            return Err("N must be at least 1".into());
        }
        if count > MAX_SHARDS {
            return Err(format!("N = {count} is too large"));
        }
        if index == 0 || index > count {
            return Err(format!("K must be in 1..={count}"));
        }
        Ok(Self { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The estimated cost of `case`: `(area / dr²) · re_factor²`, the order of the matrix's
/// non-zeros. A case whose domain or spacing cannot be built costs 1 (it fails at once).
pub fn case_cost(case: &Case) -> f64 {
    let Ok(domain) = case.problem.shape.domain() else {
        return 1.0;
    };
    let Ok(dr) = case.resolution.spacing(&domain) else {
        return 1.0;
    };
    let particles = domain.area() / (dr * dr);
    let cost = particles * case.particles.re_factor.powi(2).max(1.0);
    if cost.is_finite() && cost > 0.0 {
        cost.max(1.0)
    } else {
        1.0
    }
}

/// The case id of `case` as its record will carry it (see [`crate::RunRecord::case_id`]).
pub fn case_id(case: &Case, registry: &Registry) -> String {
    match Prepared::new(case, registry) {
        Ok(prepared) => prepared.case_id,
        Err(_) => {
            // As the runner does for a case whose plugins cannot be built.
            let raw = |t: &toml::Table| serde_json::to_value(t).unwrap_or_default();
            let (bp, ip) = (
                raw(&case.method.boundary_params),
                raw(&case.method.interior_params),
            );
            digest(&case.canonical(&bp, &ip, true))
        }
    }
}

/// The shard (0-based) of every case, given each case's cost and a sort key that identifies
/// it independently of its position (such as its case id and label). Greedy
/// longest-processing-time: by decreasing cost, then increasing key, each case goes to the
/// least loaded shard (the lowest one on a tie). `count` 0 is treated as 1.
/// `count` above [`MAX_SHARDS`] is treated as [`MAX_SHARDS`].
pub fn assign_shards(costs: &[f64], keys: &[String], count: usize) -> Vec<usize> {
    use std::cmp::Reverse;
    let count = count.clamp(1, MAX_SHARDS);
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| {
        costs[b]
            .total_cmp(&costs[a])
            .then_with(|| keys[a].cmp(&keys[b]))
            .then(a.cmp(&b))
    });
    // The least loaded shard, the lowest on a tie: a min-heap of (load, shard). Loads are
    // sums of positive costs, so their bit patterns order as the values do.
    let mut heap: std::collections::BinaryHeap<Reverse<(u64, usize)>> = (0..count)
        .map(|s| Reverse((0.0_f64.to_bits(), s)))
        .collect();
    let mut shard_of = vec![0; costs.len()];
    for i in order {
        let Some(Reverse((load, best))) = heap.pop() else {
            break;
        };
        shard_of[i] = best;
        heap.push(Reverse(((f64::from_bits(load) + costs[i]).to_bits(), best)));
    }
    shard_of
}

/// One case of a manifest's plan, as [`SHARD_FILE`] lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanEntry {
    /// The case id its record carries.
    pub case_id: String,
    /// Problem name.
    pub problem: String,
    /// Method label.
    pub label: String,
    /// The resolution as the manifest gave it (in the file, `nodes` or `spacing`).
    #[serde(flatten)]
    pub resolution: Resolution,
    /// Perturbation seed.
    pub seed: u64,
    /// The estimated cost ([`case_cost`]).
    pub cost: f64,
}

impl PlanEntry {
    /// A short description for messages: `problem label n=.. seed=.. (case id)`.
    pub fn describe(&self) -> String {
        let resolution = match self.resolution {
            Resolution::Nodes(n) => format!("n={n}"),
            Resolution::Spacing(dr) => format!("dr={dr}"),
        };
        format!(
            "{} {} {resolution} seed={} ({})",
            self.problem, self.label, self.seed, self.case_id
        )
    }
}

/// The plan of a manifest: every case in manifest order.
pub fn plan(cases: &[Case], registry: &Registry) -> Vec<PlanEntry> {
    cases
        .iter()
        .map(|case| PlanEntry {
            case_id: case_id(case, registry),
            problem: case.problem.name.clone(),
            label: case.method.label.clone(),
            resolution: case.resolution,
            seed: case.seed,
            cost: case_cost(case),
        })
        .collect()
}

/// The digest identifying a plan: the experiment name and every case's id and label, in
/// order. Shards of the same manifest (and code) share it.
pub fn plan_hash(experiment: &str, plan: &[PlanEntry]) -> String {
    let mut text = String::from(experiment);
    for e in plan {
        text.push('\n');
        text.push_str(&e.case_id);
        text.push(' ');
        text.push_str(&e.label);
    }
    digest(&text)
}

/// The content of [`SHARD_FILE`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardInfo {
    /// [`SHARD_FORMAT`].
    pub format: u32,
    /// Experiment name.
    pub experiment: String,
    /// [`plan_hash`] of `plan`.
    pub plan_hash: String,
    /// The code version that ran the shard.
    pub code_version: String,
    /// This shard of the split.
    #[serde(flatten)]
    pub shard: Shard,
    /// Every case of the manifest, in manifest order.
    pub plan: Vec<PlanEntry>,
    /// The plan indices of this shard's cases, in the order of its records.
    pub cases: Vec<usize>,
}

impl ShardInfo {
    /// The split of `cases` into `shard.count` shards, seen from `shard`.
    pub fn new(
        experiment: &str,
        cases: &[Case],
        registry: &Registry,
        shard: Shard,
    ) -> Result<Self, ShardSpecError> {
        Shard::new(shard.index, shard.count).map_err(|reason| ShardSpecError {
            text: shard.to_string(),
            reason,
        })?;
        let plan = plan(cases, registry);
        let costs: Vec<f64> = plan.iter().map(|e| e.cost).collect();
        let keys: Vec<String> = plan
            .iter()
            .map(|e| format!("{} {}", e.case_id, e.label))
            .collect();
        let shard_of = assign_shards(&costs, &keys, shard.count);
        let mine = (0..cases.len())
            .filter(|&i| shard_of[i] + 1 == shard.index)
            .collect();
        Ok(Self {
            format: SHARD_FORMAT,
            experiment: experiment.to_string(),
            plan_hash: plan_hash(experiment, &plan),
            code_version: registry.code_version().to_string(),
            shard,
            plan,
            cases: mine,
        })
    }

    /// The estimated cost of this shard's cases.
    pub fn cost(&self) -> f64 {
        self.cases.iter().map(|&i| self.plan[i].cost).sum()
    }

    /// [`crate::manifest_hash`] of the whole plan: what the shard's `outputs.json` records
    /// (and a single run of the manifest would).
    pub fn manifest_hash(&self) -> String {
        manifest_hash(self.plan.iter().map(|e| e.case_id.as_str()))
    }
}

/// Runs shard `shard` of `manifest` through the cache in `store` and writes
/// `dir/runs.csv`, `dir/runs.parquet`, `dir/runs.mcap` (its cases, in manifest order),
/// `dir/shard.json` (the plan) and last `dir/outputs.json`, through the same writer as a
/// whole run ([`OutputDir`]: the directory is checked and locked before any case is
/// computed). Returns the logged runs, what the cache did (with the writer's warnings) and
/// the plan.
pub fn run_shard(
    manifest: &Manifest,
    registry: &Registry,
    dir: &Path,
    store: Option<&Store>,
    progress: Option<&(dyn Fn(&RunRecord) + Sync)>,
    shard: Shard,
) -> Result<(Vec<LoggedRun>, CacheStats, ShardInfo), Error> {
    let out = OutputDir::open(dir)?;
    let all = manifest.cases();
    let info = ShardInfo::new(&manifest.experiment.name, &all, registry, shard)
        .map_err(|e| output_error(dir, e))?;
    let cases: Vec<Case> = info.cases.iter().map(|&i| all[i].clone()).collect();
    let options = RunOptions {
        keep_fields: true,
        progress,
        export_matrix: None,
    };
    let (runs, mut stats) = run_cached(&cases, registry, store, &options);
    let file = dir.join(SHARD_FILE);
    let text = serde_json::to_vec_pretty(&info).map_err(|e| output_error(&file, e))?;
    let set = SetInfo {
        experiment: &manifest.experiment.name,
        code_version: registry.code_version(),
        manifest_hash: info.manifest_hash(),
        partial: None,
    };
    out.write_set(&runs, &set, &[(SHARD_FILE, text)])?;
    let mut warnings = out.warnings.clone();
    warnings.append(&mut stats.warnings);
    stats.warnings = warnings;
    Ok((runs, stats, info))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_registry;

    const MANIFEST: &str = include_str!("../tests/data/split.toml");

    fn manifest(text: &str) -> Manifest {
        Manifest::parse(Path::new("split.toml"), text, &test_registry()).unwrap()
    }

    fn split(text: &str, count: usize) -> Vec<ShardInfo> {
        let m = manifest(text);
        let cases = m.cases();
        (1..=count)
            .map(|index| ShardInfo::new("split", &cases, &test_registry(), Shard { index, count }))
            .collect::<Result<_, _>>()
            .unwrap()
    }

    fn ids(info: &ShardInfo) -> Vec<String> {
        let mut v: Vec<String> = info
            .cases
            .iter()
            .map(|&i| info.plan[i].case_id.clone())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn parses_k_of_n_and_rejects_the_rest() {
        assert_eq!("2/4".parse::<Shard>(), Ok(Shard { index: 2, count: 4 }));
        assert_eq!("1/1".parse::<Shard>().unwrap().to_string(), "1/1");
        for bad in ["", "3", "0/2", "3/2", "a/2", "1/0", "1/-2", "1/2/3"] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.to_string().contains("expected K/N"), "{bad}: {e}");
        }
        // Too large: said so, with the cap, never "not a whole number" or an allocation.
        for (bad, what) in [
            ("1/1000000000", "N `1000000000` is too large"),
            ("1/100001", "N `100001` is too large"),
            ("1/99999999999999999999999", "is too large"),
            (
                "99999999999999999999/3",
                "K `99999999999999999999` is too large",
            ),
        ] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains(what) && e.contains("N <= 100000"), "{bad}: {e}");
        }
        assert_eq!(
            "3/100000".parse::<Shard>().unwrap().count,
            MAX_SHARDS,
            "the cap itself is allowed"
        );
    }

    #[test]
    fn every_case_is_in_exactly_one_shard() {
        let shards = split(MANIFEST, 3);
        let n = shards[0].plan.len();
        assert_eq!(n, 2 * 4 * 3 * 2);
        let mut seen = vec![0; n];
        for s in &shards {
            for &i in &s.cases {
                seen[i] += 1;
            }
            // Each shard lists its cases in manifest order.
            assert!(s.cases.windows(2).all(|w| w[0] < w[1]));
            assert_eq!(s.plan_hash, shards[0].plan_hash);
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
    }

    #[test]
    fn split_is_balanced_by_cost_not_by_count() {
        let shards = split(MANIFEST, 3);
        let costs: Vec<f64> = shards.iter().map(ShardInfo::cost).collect();
        let total: f64 = costs.iter().sum();
        let largest = shards[0].plan.iter().map(|e| e.cost).fold(0.0, f64::max);
        let (lo, hi) = costs
            .iter()
            .fold((f64::MAX, 0.0_f64), |(lo, hi), &c| (lo.min(c), hi.max(c)));
        // LPT: the spread is at most the largest single case.
        assert!(hi - lo <= largest, "{costs:?}");
        assert!(hi < 0.5 * total, "{costs:?}");
        // The fine grids dominate: the shards get very different case counts than by index.
        let counts: Vec<usize> = shards.iter().map(|s| s.cases.len()).collect();
        assert_eq!(counts.iter().sum::<usize>(), 48);
        // The cost grows with the area and with 1/dr².
        let p = &shards[0].plan;
        let cost = |problem: &str, n: usize| {
            p.iter()
                .find(|e| e.problem == problem && e.resolution == Resolution::Nodes(n))
                .unwrap()
                .cost
        };
        assert!(cost("box", 21) > 3.0 * cost("box", 11));
        // Same spacing (n across twice the width), twice the area: twice the cost.
        assert!((cost("wide", 41) / cost("box", 21) - 2.0).abs() < 1e-9);
    }

    #[test]
    fn split_is_deterministic_and_independent_of_list_order() {
        let a = split(MANIFEST, 4);
        let again = split(MANIFEST, 4);
        assert_eq!(a, again);
        let reordered = MANIFEST
            .replace("n = [11, 21, 41, 81]", "n = [81, 11, 41, 21]")
            .replace("seeds = [1, 2, 3]", "seeds = [3, 1, 2]");
        // Swap the two method tables and the two problems.
        let swapped = {
            let (head, methods) = reordered.split_once("[[method]]").unwrap();
            let (m1, m2) = methods.split_once("[[method]]").unwrap();
            let (pre, problems) = head.split_once("[[problem]]").unwrap();
            let (p1, rest) = problems.split_once("[[problem]]").unwrap();
            let (p2, particles) = rest.split_once("[particles]").unwrap();
            format!(
                "{pre}[[problem]]{p2}[[problem]]{p1}[particles]{particles}[[method]]{m2}\n[[method]]{m1}"
            )
        };
        let b = split(&swapped, 4);
        assert_ne!(a[0].plan, b[0].plan, "the manifest order did change");
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(ids(x), ids(y));
        }
    }

    #[test]
    fn the_heap_assigns_as_the_linear_scan_does() {
        // The straightforward O(cases x shards) scan, for reference.
        let scan = |costs: &[f64], count: usize| {
            let mut order: Vec<usize> = (0..costs.len()).collect();
            order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
            let mut load = vec![0.0_f64; count];
            let mut of = vec![0; costs.len()];
            for i in order {
                let best = (0..count).fold(0, |b, s| if load[s] < load[b] { s } else { b });
                load[best] += costs[i];
                of[i] = best;
            }
            of
        };
        let costs: Vec<f64> = (0..200)
            .map(|i| f64::from((i * 37) % 11 + 1) * 0.3)
            .collect();
        let keys: Vec<String> = (0..200).map(|i| format!("{i:03}")).collect();
        for count in [1, 2, 3, 7, 64, 300] {
            assert_eq!(
                assign_shards(&costs, &keys, count),
                scan(&costs, count),
                "{count}"
            );
        }
    }

    #[test]
    fn one_shard_holds_everything() {
        let s = split(MANIFEST, 1);
        assert_eq!(s[0].cases, (0..48).collect::<Vec<_>>());
    }

    #[test]
    fn more_shards_than_cases_leaves_some_empty() {
        let text = MANIFEST.replace("n = [11, 21, 41, 81]", "n = [11]");
        let shards = split(&text, 30);
        let total: usize = shards.iter().map(|s| s.cases.len()).sum();
        assert_eq!(total, 12);
        assert!(shards.iter().all(|s| s.cases.len() <= 1));
    }
}

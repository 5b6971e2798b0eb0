//! The interior schemes shared by the end-to-end tests and the examples.

#![allow(dead_code)]

use bcbench_core::Plugin;

/// The least-squares interior scheme (Eq. 10–17) with its default parameters.
pub fn ls() -> bcbench_ls::LeastSquares {
    bcbench_ls::LeastSquares::from_params(Default::default()).expect("default parameters")
}

/// The MPS interior scheme (Eq. 18–21) with its default parameters.
pub fn mps() -> bcbench_mps::Mps {
    bcbench_mps::Mps::from_params(Default::default()).expect("default parameters")
}

/// The interior scheme an example names: `mps` or `ls`, with its default parameters.
///
/// # Panics
/// On any other name, as an example may.
pub fn scheme(name: &str) -> Box<dyn bcbench_core::InteriorScheme> {
    match name {
        "mps" => Box::new(mps()),
        "ls" => Box::new(ls()),
        other => panic!("unknown scheme {other}"),
    }
}

/// The command line of an example past its `skip` leading words: the grids (plain numbers,
/// `default` if none) and the [`bcbench_lrbp::LrbpParams`] built from `KEY=VALUE` words
/// (JSON values, or strings).
///
/// # Panics
/// If the parameters are not valid, as an example may.
pub fn example_args(
    args: &[String],
    skip: usize,
    default: &[usize],
) -> (Vec<usize>, bcbench_lrbp::LrbpParams) {
    let mut ns: Vec<usize> = Vec::new();
    let mut overrides = serde_json::Map::new();
    for a in args.iter().skip(skip) {
        if let Some((k, v)) = a.split_once('=') {
            let value =
                serde_json::from_str(v).unwrap_or_else(|_| serde_json::Value::String(v.into()));
            overrides.insert(k.to_string(), value);
        } else if let Ok(n) = a.parse() {
            ns.push(n);
        }
    }
    if ns.is_empty() {
        ns = default.to_vec();
    }
    let params =
        serde_json::from_value(serde_json::Value::Object(overrides)).expect("valid parameters");
    (ns, params)
}

/// The lattice offsets of `experiments/placement.toml` (`offset = { random = 20, seed = 1 }`):
/// `count` points of `[0, 1)²` from the seeded generator, x then y.
pub fn seeded_offsets(count: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = bcbench_core::SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let fx = rng.next_f64();
            [fx, rng.next_f64()]
        })
        .collect()
}

/// Mixed data on a domain of `pieces` pieces: Neumann on the even pieces, Dirichlet on the
/// odd ones.
pub fn alternating_conditions(pieces: usize) -> Vec<bcbench_core::ConditionKind> {
    use bcbench_core::ConditionKind;
    (0..pieces)
        .map(|k| {
            if k % 2 == 0 {
                ConditionKind::Neumann
            } else {
                ConditionKind::Dirichlet
            }
        })
        .collect()
}

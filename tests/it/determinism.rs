//! Results do not depend on the thread count, and every method sees the same particles.

use bcbench_harness::{RunFields, RunOptions, RunRecord, run_cases};

use crate::common::{box_manifest, manifest, methods, registry};

/// The record without its timings, which are the only thing allowed to differ.
fn numbers(r: &RunRecord) -> String {
    let r = r.without_timings();
    // Debug prints the shortest representation that round-trips, so equal text means
    // bit-identical numbers.
    format!("{r:?}")
}

fn run(threads: usize, text: &str) -> Vec<(RunRecord, Option<RunFields>)> {
    let registry = registry();
    let cases = manifest(text, &registry).cases();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        run_cases(
            &cases,
            &registry,
            &RunOptions {
                keep_fields: true,
                ..Default::default()
            },
        )
    })
}

#[test]
fn one_and_two_threads_give_identical_numbers() {
    let text = box_manifest(
        "[11, 21]",
        "noise = 0.1\nseeds = { count = 2, first = 3 }",
        &methods(&[("vpm", "mps"), ("lrbp", "mps"), ("mirror", "ls")]),
    );
    let one = run(1, &text);
    let two = run(2, &text);
    assert_eq!(one.len(), 12);
    for ((a, fa), (b, fb)) in one.iter().zip(&two) {
        assert_eq!(numbers(a), numbers(b));
        assert_eq!(format!("{fa:?}"), format!("{fb:?}"));
    }

    // Same seed → same particles for every method; another seed → other particles.
    let fluid = |f: &Option<RunFields>| -> Vec<(u64, u64)> {
        let f = f.as_ref().expect("fields kept");
        (0..f.len())
            .filter(|&k| f.kind[k] == "fluid" || f.kind[k] == "band")
            .map(|k| (f.x[k].to_bits(), f.y[k].to_bits()))
            .collect()
    };
    for chunk in one.chunks(3) {
        assert!(
            chunk
                .iter()
                .all(|r| r.0.seed == chunk[0].0.seed && r.0.n == chunk[0].0.n)
        );
        assert_eq!(fluid(&chunk[0].1), fluid(&chunk[1].1));
        assert_eq!(fluid(&chunk[0].1), fluid(&chunk[2].1));
    }
    assert_eq!((one[0].0.seed, one[3].0.seed), (3, 4));
    assert_ne!(fluid(&one[0].1), fluid(&one[3].1));
}

//! Property tests over random manifests and random polygons: parsing never panics, and a
//! valid manifest's cases run to a record (ok, failed or skipped) in bounded time, never a
//! panic or a hang.

use std::path::Path;
use std::time::{Duration, Instant};

use bcbench_harness::{Manifest, RunOptions, run_cases};
use proptest::prelude::*;

use crate::common::registry;

/// One of a few values for a key, valid and invalid.
fn value() -> impl Strategy<Value = String> {
    // The fixed values, each as likely as one of the two generated kinds.
    let fixed = [
        "0", "1", "-1", "1e308", "nan", "\"2*pi\"", "\"1/0\"", "\"\"", "[]", "[7, 9]", "{}", "true",
    ];
    prop_oneof![
        12 => proptest::sample::select(fixed.to_vec()).prop_map(String::from),
        1 => "[a-z(){}\\[\\]*+/0-9.\" ,=]{0,12}",
        1 => (-1e3f64..1e3).prop_map(|x| format!("{x}")),
    ]
}

fn shape() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("{ kind = \"rectangle\", x0 = 0, y0 = 0, x1 = 1, y1 = 1 }".to_string()),
        Just("{ kind = \"disc\", centre = [0, 0], radius = 1 }".to_string()),
        Just(
            "{ kind = \"sector\", centre = [0, 0], radius = 1, theta0 = 0, theta1 = 1 }"
                .to_string()
        ),
        Just("{ kind = \"triangle\", a = [0, 0], b = [1, 0], c = [0, 1] }".to_string()),
        (value(), value()).prop_map(|(a, b)| format!(
            "{{ kind = \"rectangle\", x0 = {a}, y0 = 0, x1 = {b}, y1 = 1 }}"
        )),
        (value(), value())
            .prop_map(|(c, r)| format!("{{ kind = \"disc\", centre = [{c}, 0], radius = {r} }}")),
        value(),
    ]
}

/// A manifest assembled from random pieces: sections present or not, keys valid or not,
/// values of any type.
fn manifest() -> impl Strategy<Value = String> {
    let key = prop_oneof![
        Just("n"),
        Just("dr"),
        Just("noise"),
        Just("re_factor"),
        Just("seeds"),
        Just("clearance"),
        Just("bogus")
    ];
    (
        any::<bool>(),
        prop::collection::vec(
            (
                shape(),
                prop::option::of(value()),
                prop::option::of(value()),
            ),
            0..3,
        ),
        prop::collection::vec((key, value()), 0..4),
        prop::collection::vec(
            (
                prop_oneof![Just("vpm"), Just("lrbp"), Just("mirror"), Just("nope")],
                prop_oneof![Just("mps"), Just("ls"), Just("x")],
                prop::option::of(value()),
            ),
            0..3,
        ),
    )
        .prop_map(|(experiment, problems, particles, methods)| {
            let mut t = String::new();
            if experiment {
                t.push_str("[experiment]\nname = \"fuzz\"\n");
            }
            for (i, (shape, solution, bc)) in problems.iter().enumerate() {
                t.push_str(&format!("[[problem]]\nname = \"p{i}\"\nshape = {shape}\n"));
                if let Some(s) = solution {
                    t.push_str(&format!("solution = {s}\n"));
                }
                if let Some(b) = bc {
                    t.push_str(&format!("bc = {b}\n"));
                }
            }
            t.push_str("[particles]\n");
            let mut seen = std::collections::BTreeSet::new();
            for (k, v) in &particles {
                if seen.insert(*k) {
                    t.push_str(&format!("{k} = {v}\n"));
                }
            }
            for (b, i, p) in &methods {
                t.push_str(&format!(
                    "[[method]]\nboundary = \"{b}\"\ninterior = \"{i}\"\n"
                ));
                if let Some(p) = p {
                    t.push_str(&format!("boundary_params = {p}\n"));
                }
            }
            t
        })
}

/// Runs at most a few cases of a valid manifest whose grids are small; panics are recorded
/// by the runner as failed cases, so a record that says "panicked" is a bug.
fn run_small(m: &Manifest) {
    let registry = registry();
    let cases: Vec<_> = m.cases().into_iter().take(3).collect();
    let start = Instant::now();
    for (r, _) in run_cases(&cases, &registry, &RunOptions::default()) {
        assert!(
            !r.message.contains("panicked"),
            "{}: {}",
            r.label,
            r.message
        );
    }
    assert!(start.elapsed() < Duration::from_secs(30), "too slow");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_manifests_never_panic(text in manifest()) {
        let registry = registry();
        let start = Instant::now();
        if let Ok(m) = Manifest::parse(Path::new("fuzz.toml"), &text, &registry) {
            prop_assert!(m.cases().len() <= 1000, "{} cases", m.cases().len());
        }
        prop_assert!(start.elapsed() < Duration::from_secs(2), "slow on:\n{}", text);
    }

    #[test]
    fn random_bytes_never_panic(text in "\\PC{0,200}") {
        let registry = registry();
        let _ = Manifest::parse(Path::new("fuzz.toml"), &text, &registry);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_polygons_run_to_a_record(
        vertices in prop::collection::vec((-2.0f64..2.0, -2.0f64..2.0), 3..7),
        dirichlet in any::<bool>(),
    ) {
        let registry = registry();
        let v: Vec<String> = vertices.iter().map(|(x, y)| format!("[{x}, {y}]")).collect();
        let text = format!(
            "[experiment]\nname = \"poly\"\n[[problem]]\nname = \"p\"\n\
             shape = {{ kind = \"polygon\", vertices = [{}] }}\nbc = \"{}\"\n\
             solution = {{ expression = \"exp(x)*sin(y)\" }}\n[particles]\nn = [9]\n\
             [[method]]\nboundary = \"vpm\"\ninterior = \"mps\"\n\
             [[method]]\nboundary = \"lrbp\"\ninterior = \"ls\"\n",
            v.join(", "),
            if dirichlet { "dirichlet" } else { "neumann" }
        );
        if let Ok(m) = Manifest::parse(Path::new("poly.toml"), &text, &registry) {
            run_small(&m);
        }
    }
}

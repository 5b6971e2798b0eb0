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
    #![proptest_config(bcbench_core::testing::proptest_cases(0xf022_0126, 256))]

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
    #![proptest_config(bcbench_core::testing::proptest_cases(0xf022_0146, 24))]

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

/// Hostile strings for the values `bcbench slurm` writes into its scripts.
const HOSTILE: [&str; 28] = [
    "plain",
    "with space",
    "new\nline",
    "new\nline\n#SBATCH --array=1-9",
    "cr\rhere",
    "nul\0here",
    "tab\there",
    "esc\u{1b}[31m",
    "del\u{7f}",
    "next-line\u{85}",
    "quote'single",
    "quote\"double",
    "$(touch /tmp/pwned)",
    "`touch /tmp/pwned`",
    "${HOME}",
    "100%",
    "%a%j%%",
    "back\\slash",
    "semi;colon && echo",
    "#hash",
    "",
    "--dash",
    "ünïcödé",
    "*glob?[x]",
    "a,b",
    "1:00:00",
    "2-12:00:00",
    "UNLIMITED",
];

/// The `#SBATCH` option names of a script, in order, and its line count.
fn shape_of(script: &str) -> (Vec<String>, usize) {
    let names = script
        .lines()
        .skip_while(|l| !l.starts_with("#SBATCH"))
        .take_while(|l| l.starts_with("#SBATCH"))
        .map(|l| l.split('=').next().unwrap_or("").to_string())
        .collect();
    (names, script.lines().count())
}

/// Every hostile string in every value of the Slurm scripts is either refused with a message
/// naming the value, or gives scripts that `bash -n` accepts with the template's `#SBATCH`
/// block and line count.
#[test]
fn hostile_strings_never_change_the_shape_of_slurm_scripts() {
    use bcbench_harness::{SlurmOptions, slurm_scripts};
    let base = SlurmOptions {
        binary: "/opt/bcbench/bin/bcbench".into(),
        manifest: "/data/small.toml".into(),
        experiment: "small".into(),
        tasks: 4,
        parallel: Some(2),
        partition: Some("debug".into()),
        time: Some("0:10:00".into()),
        out: "/data/results/small".into(),
        cache: "/data/results/cache".into(),
        limits: Vec::new(),
    };
    let template = slurm_scripts(&base).expect("the template's values are valid");
    let shapes = |s: &bcbench_harness::SlurmScripts| {
        [shape_of(&s.array), shape_of(&s.merge), shape_of(&s.submit)]
    };
    let expected = shapes(&template);
    let dir = crate::common::scratch("slurm-fuzz");
    let (mut refused, mut accepted) = (0, 0);
    for s in HOSTILE {
        let path = std::path::PathBuf::from(format!("/data/x/{s}"));
        let variants: [(&str, SlurmOptions); 5] = [
            (
                "the manifest",
                SlurmOptions {
                    manifest: path.clone(),
                    ..base.clone()
                },
            ),
            (
                "the output directory",
                SlurmOptions {
                    out: path.clone(),
                    ..base.clone()
                },
            ),
            (
                "the cache directory",
                SlurmOptions {
                    cache: path.clone(),
                    ..base.clone()
                },
            ),
            (
                "--partition",
                SlurmOptions {
                    partition: Some(s.into()),
                    ..base.clone()
                },
            ),
            (
                "--time",
                SlurmOptions {
                    time: Some(s.into()),
                    ..base.clone()
                },
            ),
        ];
        for (what, o) in variants {
            match slurm_scripts(&o) {
                Err(e) => {
                    let text = e.to_string();
                    assert!(text.starts_with(what), "{what} {s:?}: {text}");
                    refused += 1;
                }
                Ok(scripts) => {
                    assert_eq!(shapes(&scripts), expected, "{what} = {s:?}");
                    for (name, text) in [
                        ("array", &scripts.array),
                        ("merge", &scripts.merge),
                        ("submit", &scripts.submit),
                    ] {
                        let file = dir.join(format!("{name}.sh"));
                        std::fs::write(&file, text).unwrap();
                        let check = std::process::Command::new("bash")
                            .arg("-n")
                            .arg(&file)
                            .output()
                            .expect("bash runs");
                        assert!(
                            check.status.success(),
                            "{what} = {s:?}: bash -n {name}: {}\n{text}",
                            String::from_utf8_lossy(&check.stderr)
                        );
                    }
                    accepted += 1;
                }
            }
        }
    }
    // Both outcomes occur: the corpus is not all refused.
    assert!(
        refused > 20 && accepted > 40,
        "{refused} refused, {accepted} accepted"
    );
}

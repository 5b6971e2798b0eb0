//! The tuning protocol's guarantees: the training set shares no shape, solution or offset
//! seed with any manifest the report judges by, every declaration is complete with valid
//! ranges, and the stored hashes match the training manifest and the logs.

use std::path::{Path, PathBuf};

use bcbench_harness::Manifest;
use bcbench_tune::{TUNING_DIR, TunedFile, check_hashes, heldout};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn manifests(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    out.sort();
    out
}

#[test]
fn no_judged_manifest_uses_a_training_shape_solution_or_offset_seed() {
    let registry = bcbench::registry().unwrap();
    let training = manifests(&root().join("experiments/tuning"));
    assert!(!training.is_empty(), "no training manifest");
    let judged = manifests(&root().join("experiments"));
    assert!(judged.len() >= 10, "judged manifests: {judged:?}");
    let mut overlaps = Vec::new();
    for t in &training {
        let tm = Manifest::load(t, &registry).unwrap();
        let tt = std::fs::read_to_string(t).unwrap();
        let seeds = heldout::offset_seeds(&tt);
        assert!(
            seeds.iter().all(|&s| s >= 1000),
            "{}: training offset seeds must be >= 1000, got {seeds:?}",
            t.display()
        );
        for j in &judged {
            let jm = Manifest::load(j, &registry).unwrap();
            let jt = std::fs::read_to_string(j).unwrap();
            overlaps.extend(heldout::overlaps(&tm, &tt, &jm, &jt));
        }
    }
    assert!(
        overlaps.is_empty(),
        "the training set overlaps judged data:\n{}",
        overlaps.join("\n")
    );
}

#[test]
fn the_overlap_check_catches_a_moved_scaled_shape_a_rewritten_solution_and_a_seed() {
    let registry = bcbench::registry().unwrap();
    let training = root().join("experiments/tuning/training.toml");
    let tm = Manifest::load(&training, &registry).unwrap();
    let tt = std::fs::read_to_string(&training).unwrap();
    // The training trapezoid scaled by 2 and moved, its vertices from the third; the first
    // training solution written another way; the training offset seed.
    let judged = r#"
[experiment]
name = "leak"
[[problem]]
name = "quad"
shape = { kind = "polygon", vertices = [[10.4, 9.2], [3.4, 9.2], [1, 1], [13, 1]] }
solution = { expression = "y^2/11 + exp(y/5)*cos(0.3 + 0.6*x)" }
bc = "neumann"
[particles]
n = [21]
offset = { random = 2, seed = 1000 }
[[method]]
boundary = "lrbp"
interior = "ls"
"#;
    let jm = Manifest::parse(Path::new("leak.toml"), judged, &registry).unwrap();
    let found = heldout::overlaps(&tm, &tt, &jm, judged);
    let has = |what: &str| found.iter().any(|l| l.contains(what));
    assert!(has("the shape of `trapezoid-neumann`"), "{found:?}");
    assert!(has("the solution of `slab-neumann`"), "{found:?}");
    assert!(has("offset seed 1000"), "{found:?}");
    assert!(has("lattice offset"), "{found:?}");
}

#[test]
fn the_stored_tuning_matches_its_training_manifest_and_logs() {
    let dir = root().join(TUNING_DIR);
    let file = TunedFile::load(&dir).unwrap();
    check_hashes(&root(), &dir, &file).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(file.treatments.len(), 6, "{:?}", file.treatments);
}

#[test]
fn every_tuning_declaration_covers_its_params_and_its_ranges_are_valid() {
    let registry = bcbench::registry().unwrap();
    let mut tuned = Vec::new();
    for (kind, info) in registry.plugins() {
        if kind != bcbench_harness::PluginKind::Boundary {
            continue;
        }
        let Some((tuning, keys)) = registry.boundary_tuning(info.name) else {
            continue;
        };
        tuned.push(info.name);
        tuning
            .validate(keys)
            .unwrap_or_else(|e| panic!("{}: {e}", info.name));
        for t in tuning.tuned {
            for k in [0, t.range.len() - 1] {
                let params = bcbench_tune::training::candidate_params(&[*t], &[k]);
                registry
                    .build_boundary(info.name, &params)
                    .unwrap_or_else(|e| panic!("{}: {params}: {e}", info.name));
            }
        }
    }
    for name in ["adami", "ghost", "lrbp", "mdbc", "mirror", "vpm"] {
        assert!(
            tuned.contains(&name),
            "`{name}` declares no tuning: {tuned:?}"
        );
    }
}

#[test]
fn reproduce_checks_the_defaults_against_the_stored_tuning_and_the_not_adopted_list() {
    let registry = bcbench::registry().unwrap();
    let judged: Vec<Manifest> = manifests(&root().join("experiments"))
        .iter()
        .map(|p| Manifest::load(p, &registry).unwrap())
        .collect();
    // The repository as it stands passes: adopted treatments at their tuned values, the
    // others at their stored previous defaults.
    let file = bcbench::tuning::check(&root().join("reference"), &registry, &judged)
        .unwrap_or_else(|e| panic!("{e}"));
    let changed = bcbench::tuning::changed_defaults(&file);
    assert!(
        changed
            .iter()
            .all(|c| bcbench::tuning::not_adopted(&c.treatment).is_none()),
        "{changed:?}"
    );
    // Held to the tuned values everywhere, every not-adopted treatment whose tuned values
    // differ is named; held to the previous ones everywhere, every adopted change is.
    let held_back: Vec<&str> = file
        .treatments
        .iter()
        .filter(|t| {
            t.params.iter().any(|p| p.value != p.previous)
                && bcbench::tuning::not_adopted(&t.name).is_some()
        })
        .map(|t| t.name.as_str())
        .collect();
    let all_tuned = bcbench_tune::check_defaults(&registry, &file);
    if held_back.is_empty() {
        all_tuned.unwrap_or_else(|e| panic!("{e}"));
    } else {
        let msg = all_tuned.unwrap_err().to_string();
        for name in &held_back {
            assert!(msg.contains(&format!("`{name}`.")), "{msg}");
        }
    }
    let all_previous = bcbench_tune::check_defaults_except(&registry, &file, &|_| true);
    if changed.is_empty() {
        all_previous.unwrap();
    } else {
        let msg = all_previous.unwrap_err().to_string();
        for c in &changed {
            assert!(
                msg.contains(&format!("`{}`.{}", c.treatment, c.param)),
                "{msg}"
            );
        }
    }
}

//! Lattice layouts and offsets in manifests: expansion, canonical form, records, errors.

use std::path::Path;

use bcbench_core::Layout;
use bcbench_harness::{Manifest, RunOptions, Status, run_cases};

use crate::common::{box_manifest, manifest, methods, registry};

fn error(text: &str) -> String {
    match Manifest::parse(Path::new("test.toml"), text, &registry()) {
        Ok(_) => panic!("manifest should be rejected:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn layouts_and_offsets_expand_in_order() {
    let text = box_manifest(
        "[11, 21]",
        "layout = [\"vertex-centred\", \"cell-centred\"]\noffset = [[0, 0], [0.25, 0.5]]",
        &methods(&[("vpm", "mps")]),
    );
    let m = manifest(&text, &registry());
    assert_eq!(m.layouts, Layout::ALL);
    let cases = m.cases();
    assert_eq!(cases.len(), 2 * 2 * 2);
    let lattice: Vec<(Layout, [f64; 2])> = cases[..4]
        .iter()
        .map(|c| (c.particles.layout, c.particles.offset))
        .collect();
    assert_eq!(
        lattice,
        [
            (Layout::VertexCentred, [0.0, 0.0]),
            (Layout::VertexCentred, [0.25, 0.5]),
            (Layout::CellCentred, [0.0, 0.0]),
            (Layout::CellCentred, [0.25, 0.5]),
        ]
    );
}

#[test]
fn random_offsets_are_seeded_and_in_the_unit_square() {
    let text = |seed: u64| {
        box_manifest(
            "[11]",
            &format!("offset = {{ random = 20, seed = {seed} }}"),
            &methods(&[("vpm", "mps")]),
        )
    };
    let a = manifest(&text(1), &registry()).offsets;
    let b = manifest(&text(1), &registry()).offsets;
    let c = manifest(&text(2), &registry()).offsets;
    assert_eq!(a.len(), 20);
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!(a.iter().flatten().all(|f| (0.0..1.0).contains(f)));
}

#[test]
fn random_offsets_from_several_seeds_are_each_seed_s_in_turn() {
    let vpm = methods(&[("vpm", "mps")]);
    let offsets = |o: &str| manifest(&box_manifest("[11]", o, &vpm), &registry()).offsets;
    let both = offsets("offset = { random = 3, seeds = [2, 5] }");
    let (two, five) = (
        offsets("offset = { random = 3, seed = 2 }"),
        offsets("offset = { random = 3, seed = 5 }"),
    );
    assert_eq!(both, [two, five].concat());
    for (extra, want) in [
        ("offset = { random = 3, seed = 2, seeds = [3] }", "not both"),
        (
            "offset = { random = 3, seeds = [] }",
            "give 1 to 3333 seeds",
        ),
        ("offset = { random = 3, seeds = [4, 4] }", "listed twice"),
        (
            "offset = { random = 5000, seeds = [1, 2, 3] }",
            "10000 offsets",
        ),
    ] {
        let err = error(&box_manifest("[11]", extra, &vpm));
        assert!(err.contains(want), "{extra}: {err}");
    }
}

#[test]
fn a_manifest_without_the_new_keys_keeps_its_case_ids() {
    // The ids of the default layout must not change: they key the result cache.
    let plain = box_manifest("[11]", "", &methods(&[("vpm", "mps")]));
    let explicit = box_manifest(
        "[11]",
        "layout = \"vertex-centred\"\noffset = [0, 0]",
        &methods(&[("vpm", "mps")]),
    );
    let reg = registry();
    let a = run_cases(
        &manifest(&plain, &reg).cases(),
        &reg,
        &RunOptions::default(),
    );
    let b = run_cases(
        &manifest(&explicit, &reg).cases(),
        &reg,
        &RunOptions::default(),
    );
    assert_eq!(a[0].0.case_id, b[0].0.case_id);
    assert_eq!(a[0].0.l2, b[0].0.l2);
    assert_eq!(a[0].0.layout, "vertex-centred");
}

#[test]
fn every_treatment_runs_on_the_cell_centred_layout() {
    let reg = registry();
    let pairs = [
        ("vpm", "mps"),
        ("mirror", "mps"),
        ("mirror", "ls"),
        ("lrbp", "mps"),
        ("lrbp", "ls"),
        ("exact", "mps"),
        ("example-ghost", "ls"),
    ];
    let text = box_manifest("[21]", "layout = \"cell-centred\"", &methods(&pairs));
    let runs = run_cases(&manifest(&text, &reg).cases(), &reg, &RunOptions::default());
    for (r, _) in &runs {
        assert_eq!(r.status, Status::Ok, "{}: {}", r.label, r.message);
        assert_eq!(r.layout, "cell-centred");
        let l2 = r.l2.unwrap();
        assert!(l2.is_finite() && l2 < 1.0, "{}: L2 {l2}", r.label);
    }
}

#[test]
fn shifted_lattices_are_recorded_and_solved() {
    let reg = registry();
    let pairs = [
        ("vpm", "mps"),
        ("mirror", "mps"),
        ("lrbp", "mps"),
        ("lrbp", "ls"),
    ];
    let text = box_manifest(
        "[21]",
        "layout = \"cell-centred\"\noffset = [0.3, 0.6]",
        &methods(&pairs),
    );
    let runs = run_cases(&manifest(&text, &reg).cases(), &reg, &RunOptions::default());
    for (r, _) in &runs {
        assert_eq!((r.offset_x, r.offset_y), (0.3, 0.6));
        if r.boundary == "mirror" {
            // Cell-centred and shifted by 0.3 dr: the first column sits 1.3 dr from the left
            // wall, too deep for its images to enter any support.
            assert_eq!(r.status, Status::Skipped, "{}", r.label);
            assert!(r.message.contains("first row"), "{}", r.message);
            continue;
        }
        assert_eq!(r.status, Status::Ok, "{}: {}", r.label, r.message);
        let l2 = r.l2.unwrap();
        assert!(l2.is_finite() && l2 < 2.0, "{}: L2 {l2}", r.label);
    }
}

#[test]
fn bad_layouts_and_offsets_are_located_errors() {
    let vpm = methods(&[("vpm", "mps")]);
    for (extra, want) in [
        ("layout = \"centred\"", "unknown layout `centred`"),
        (
            "layout = [\"cell-centred\", \"cell-centred\"]",
            "listed twice",
        ),
        ("offset = [0.5]", "two components"),
        ("offset = [0.5, 3]", "must lie in [-1, 1]"),
        ("offset = { random = 0 }", "`particles.offset.random`"),
        ("offset = { random = 5, sead = 1 }", "sead"),
    ] {
        let err = error(&box_manifest("[11]", extra, &vpm));
        assert!(err.contains(want), "{extra}: {err}");
        assert!(err.starts_with("test.toml:"), "{err}");
    }
}

#[test]
fn noise_radii_expand_inside_resolutions_and_are_checked() {
    let text = box_manifest(
        "[11, 21]",
        "noise = [0.05, 0.2]\nseeds = [1, 2]",
        &methods(&[("vpm", "mps")]),
    );
    let m = manifest(&text, &registry());
    assert_eq!(m.noises, [0.05, 0.2]);
    assert_eq!(m.particles.noise, 0.05);
    let cases = m.cases();
    assert_eq!(cases.len(), 2 * 2 * 2);
    let order: Vec<(f64, u64)> = cases[..4]
        .iter()
        .map(|c| (c.particles.noise, c.seed))
        .collect();
    assert_eq!(order, [(0.05, 1), (0.05, 2), (0.2, 1), (0.2, 2)]);
    // A scalar is a list of one.
    let one = manifest(
        &box_manifest("[11]", "noise = 0.1", &methods(&[("vpm", "mps")])),
        &registry(),
    );
    assert_eq!(one.noises, [0.1]);
    let vpm = methods(&[("vpm", "mps")]);
    for (extra, want) in [
        ("noise = [0.1, 0.1]", "listed twice"),
        ("noise = [0.1, -0.1]", "must be >= 0"),
        ("noise = [0.1, 0.6]", "below clearance"),
        ("noise = []", "the list is empty"),
    ] {
        let err = error(&box_manifest("[11]", extra, &vpm));
        assert!(err.contains(want), "{extra}: {err}");
        assert!(err.starts_with("test.toml:"), "{err}");
    }
}

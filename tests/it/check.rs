//! The conformance kit on registered pairs: the checks it produces, declined checks skipped
//! with their reason, thread-count independence, and the command's exit status.

use std::process::Command;

use bcbench_core::{
    BoundaryTreatment, Capabilities, Discretisation, Error, Plugin, PluginInfo, Setup,
};
use bcbench_harness::{
    Battery, CheckKind, Pair, ReportFormat, RunOptions, Scorecard, Verdict, run_checks,
};
use bcbench_vpm::{Vpm, VpmParams};

use crate::common::registry;

/// A battery small enough for debug builds: the same checks on the coarser grids `nodes`,
/// patch tests on 11 nodes, `seeds` robustness runs on `robustness_nodes`, the sharp checks
/// at 20 cells across and two offsets.
fn coarse(nodes: &[usize], robustness_nodes: usize, seeds: u64) -> Battery {
    Battery {
        nodes: nodes.to_vec(),
        patch_nodes: 11,
        robustness_nodes,
        seeds,
        sharp_cells: 20,
        sharp_offsets: vec![[0.0, 0.0], [0.5, 0.5]],
        ..Battery::default()
    }
}

/// The coarse battery of most tests.
fn small() -> Battery {
    coarse(&[11, 16, 21], 16, 3)
}

fn check(registry: &bcbench_harness::Registry, pair: &Pair, battery: &Battery) -> Scorecard {
    run_checks(
        registry,
        std::slice::from_ref(pair),
        battery,
        &RunOptions::default(),
    )
}

#[test]
fn a_registered_pair_gets_every_check_with_a_figure() {
    let pair = Pair::new("vpm", "mps");
    let card = check(&registry(), &pair, &small());
    let kinds: Vec<CheckKind> = card.results.iter().map(|r| r.kind).collect();
    let count = |k| kinds.iter().filter(|&&x| x == k).count();
    assert_eq!(
        (
            count(CheckKind::Patch),
            count(CheckKind::Convergence),
            count(CheckKind::Robustness)
        ),
        (6, 8, 2)
    );
    for r in &card.results {
        assert_eq!(r.pair, pair);
        // VPM declares every capability, so every check runs and solves.
        assert!(!matches!(r.judgement.verdict, Verdict::Skipped(_)), "{r:?}");
        assert!(
            r.judgement.figure.is_some_and(f64::is_finite),
            "every check of a solving pair has a figure: {r:?}"
        );
        if r.kind == CheckKind::Patch {
            assert!(matches!(
                r.judgement.verdict,
                Verdict::Exact | Verdict::Inexact
            ));
        }
    }
    let shapes: std::collections::BTreeSet<&str> =
        card.results.iter().map(|r| r.shape.as_str()).collect();
    assert_eq!(
        shapes.into_iter().collect::<Vec<_>>(),
        ["box", "channel", "polygon", "triangle", "wedge"]
    );
    let text = card.render(ReportFormat::Text);
    assert_eq!(text.matches("\n  patch ").count(), 6, "{text}");
    assert_eq!(text.matches("\n  convergence ").count(), 8, "{text}");
    let md = card.render(ReportFormat::Markdown);
    assert_eq!(
        md.matches("\n| ").count(),
        1 + 20,
        "header and one row per check: {md}"
    );
}

#[test]
fn a_consistent_pair_is_exact_on_every_patch_test() {
    // LRBP closes the boundary with second-order balances and LS is exact for quadratics:
    // the pair reproduces a quadratic pressure to round-off on any shape.
    let patch_only = coarse(&[11, 13], 11, 1);
    let card = check(&registry(), &Pair::new("lrbp", "ls"), &patch_only);
    let patch: Vec<_> = card
        .results
        .iter()
        .filter(|r| r.kind == CheckKind::Patch)
        .collect();
    assert_eq!(patch.len(), 6);
    for r in patch {
        assert_eq!(r.judgement.verdict, Verdict::Exact, "{r:?}");
    }
}

/// VPM that declines Dirichlet pieces by its capabilities and triangles by an error.
struct Picky(Vpm);

impl BoundaryTreatment for Picky {
    fn capabilities(&self) -> Capabilities {
        Capabilities {
            dirichlet: false,
            ..self.0.capabilities()
        }
    }
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        if setup.problem.domain.vertices().len() == 3 {
            return Err(Error::Unsupported {
                treatment: "picky".into(),
                message: "triangles are out of scope".into(),
            });
        }
        self.0.discretise(setup)
    }
}

impl Plugin for Picky {
    const INFO: PluginInfo = PluginInfo {
        name: "picky",
        summary: "test: VPM without Dirichlet pieces or triangles",
        reference: "-",
    };
    type Params = VpmParams;
    fn from_params(params: VpmParams) -> Result<Self, Error> {
        Vpm::from_params(params).map(Self)
    }
}

#[test]
fn declined_checks_are_skipped_with_the_reason() {
    let mut registry = registry();
    registry.add_boundary::<Picky>().unwrap();
    let card = check(&registry, &Pair::new("picky", "mps"), &small());
    assert_eq!(card.results.len(), 20);
    for r in &card.results {
        let reason = r.judgement.verdict.reason().unwrap_or_default();
        if r.bc == "dirichlet" {
            assert!(
                matches!(r.judgement.verdict, Verdict::Skipped(_))
                    && reason.contains("`picky` does not support Dirichlet pieces"),
                "{r:?}"
            );
        } else if r.shape == "triangle" || r.shape == "wedge" {
            assert_eq!(
                r.judgement.verdict,
                Verdict::Skipped("unsupported by `picky`: triangles are out of scope".into()),
                "an Error::Unsupported declines, it does not fail"
            );
        } else {
            assert!(!matches!(r.judgement.verdict, Verdict::Skipped(_)), "{r:?}");
            assert!(r.judgement.figure.is_some(), "{r:?}");
        }
    }
    let c = card.counts();
    assert_eq!(
        c.skipped,
        10 + 4,
        "every Dirichlet check, and the Neumann triangle and wedge ones"
    );
    let text = card.text();
    assert!(text.contains("reason: `picky` does not support Dirichlet pieces"));
}

#[test]
fn the_scorecard_does_not_depend_on_the_thread_count() {
    let registry = registry();
    let battery = coarse(&[11, 13], 11, 2);
    let pairs = [Pair::new("vpm", "mps"), Pair::new("mirror", "ls")];
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_checks(&registry, &pairs, &battery, &RunOptions::default()))
    };
    assert_eq!(run(1), run(3));
}

#[test]
fn the_command_rejects_bad_pairs_before_running() {
    let bin = env!("CARGO_BIN_EXE_bcbench");
    let out = Command::new(bin)
        .args(["check", "nope/mps"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no boundary plugin named `nope`") && stderr.contains("`vpm`"),
        "{stderr}"
    );
    assert!(out.stdout.is_empty(), "no scorecard for an invalid pair");

    let out = Command::new(bin).args(["check", "vpm"]).output().unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("expected BOUNDARY/INTERIOR"), "{stderr}");

    for args in [&["check"][..], &["check", "--all", "vpm/mps"]] {
        let out = Command::new(bin).args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?}");
    }
}

/// Every known limitation the built-in plugins declare names registered partners, and the
/// documented ones are there: the lookup finds them by pair, check and problem.
#[test]
fn declared_limitations_name_registered_partners() {
    use bcbench_harness::PluginKind;
    let registry = registry();
    for kind in [PluginKind::Boundary, PluginKind::Interior] {
        let other = match kind {
            PluginKind::Boundary => PluginKind::Interior,
            PluginKind::Interior => PluginKind::Boundary,
        };
        for name in registry.names(kind) {
            for l in registry.limitations(kind, &name) {
                assert!(
                    !l.reason.is_empty() && !l.numbers.is_empty(),
                    "{name}: {l:?}"
                );
                assert!(
                    l.check != CheckKind::Patch,
                    "{name}: the patch test is a grade"
                );
                for p in l.partners {
                    assert!(registry.contains(other, p), "{name} names `{p}`");
                }
            }
        }
    }
    let triangle = ("triangle", "exp-sin", "neumann");
    let mps = Pair::new("mirror", "mps");
    let found = registry
        .known_limitation(&mps, CheckKind::Convergence, triangle)
        .expect("mirror declares its flux error on the triangle with mps");
    assert_eq!(found.plugin, "mirror");
    // The declaration names its shape and its interiors: not the box, not least squares.
    assert!(
        registry
            .known_limitation(&mps, CheckKind::Convergence, ("box", "exp-sin", "neumann"))
            .is_none()
    );
    assert!(
        registry
            .known_limitation(&Pair::new("mirror", "ls"), CheckKind::Convergence, triangle)
            .is_none()
    );
    let sph = Pair::new("mirror", "sph");
    let found = registry
        .known_limitation(
            &sph,
            CheckKind::Convergence,
            ("triangle", "exp-sin", "dirichlet"),
        )
        .expect("mirror declares its first-row error with sph");
    assert_eq!(found.plugin, "mirror");
    assert!(
        registry
            .known_limitation(
                &Pair::new("lrbp", "sph"),
                CheckKind::Convergence,
                ("box", "exp-sin", "neumann")
            )
            .is_none()
    );
}

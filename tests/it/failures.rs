//! A failing, panicking or unsupported case is recorded and the others still run; a
//! treatment that declines a case (`Error::Unsupported`) is recorded as skipped.

use bcbench_core::{Affine, BoundaryTreatment, Discretisation, Error, NodeRef, Setup};
use bcbench_harness::{RunOptions, Status, run_cases};

use crate::common::{box_manifest, manifest, manifest_text, methods, problem, registry};

/// Ties a fluid particle to a particle that does not exist: assembly must reject it.
struct Broken;

impl BoundaryTreatment for Broken {
    fn capabilities(&self) -> bcbench_core::Capabilities {
        bcbench_core::Capabilities::all(
            bcbench_core::Layout::VertexCentred,
            "test stub",
            bcbench_core::Sharpness::ANY,
        )
    }
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let missing = NodeRef::Fluid(setup.particles.len() + 7);
        Ok(Discretisation {
            tied: vec![(0, Affine::node(missing))],
            ..Default::default()
        })
    }
}

bcbench_core::validated_plugin!(Broken {
    name: "broken",
    summary: "test: inconsistent discretisation",
    reference: "-",
});

/// Panics on the finer grid only.
struct Panicky;

impl BoundaryTreatment for Panicky {
    fn capabilities(&self) -> bcbench_core::Capabilities {
        bcbench_core::Capabilities::all(
            bcbench_core::Layout::VertexCentred,
            "test stub",
            bcbench_core::Sharpness::ANY,
        )
    }
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        if setup.particles.len() > 100 {
            panic!("deliberate failure at {} particles", setup.particles.len());
        }
        Err(Error::Unsupported {
            treatment: "panicky".into(),
            message: "coarse grid".into(),
        })
    }
}

bcbench_core::validated_plugin!(Panicky {
    name: "panicky",
    summary: "test: panics",
    reference: "-",
});

#[test]
fn failing_cases_do_not_stop_the_others() {
    let mut registry = registry();
    registry.add_boundary::<Broken>().unwrap();
    registry.add_boundary::<Panicky>().unwrap();
    let text = box_manifest(
        "[11, 21]",
        "",
        &methods(&[("broken", "mps"), ("vpm", "mps"), ("panicky", "mps")]),
    );
    let cases = manifest(&text, &registry).cases();
    let records: Vec<_> = run_cases(&cases, &registry, &RunOptions::default())
        .into_iter()
        .map(|r| r.0)
        .collect();
    let status: Vec<(&str, Status)> = records
        .iter()
        .map(|r| (r.boundary.as_str(), r.status))
        .collect();
    assert_eq!(
        status,
        [
            ("broken", Status::Failed),
            ("vpm", Status::Ok),
            // An `Error::Unsupported` from the treatment is a decline, not a failure.
            ("panicky", Status::Skipped),
            ("broken", Status::Failed),
            ("vpm", Status::Ok),
            ("panicky", Status::Failed),
        ]
    );
    assert!(
        records[0].message.contains("inconsistent discretisation"),
        "{}",
        records[0].message
    );
    assert!(
        records[2].message.contains("coarse grid"),
        "{}",
        records[2].message
    );
    assert!(
        records[5].message.contains("panicked: deliberate failure"),
        "{}",
        records[5].message
    );
    for r in records.iter().filter(|r| r.status == Status::Failed) {
        assert!(r.l2.is_none() && r.order_l2.is_none() && r.unknowns.is_none());
        assert!(
            r.dr.is_some(),
            "the spacing is known before the treatment runs"
        );
    }
    assert!(
        records[4].order_l2.is_some(),
        "the surviving series still gets its orders"
    );
}

#[test]
fn unsupported_problems_are_skipped_with_the_reason() {
    let registry = registry();
    let shape =
        r#"{ kind = "polygon", vertices = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]] }"#;
    let problems = [problem(
        "L",
        shape,
        r#"{ expression = "x^2 - y^2" }"#,
        "dirichlet",
    )];
    let text = manifest_text(
        "l-shape",
        &problems,
        "[11]",
        "",
        &methods(&[("mirror", "mps")]),
    );
    let cases = manifest(&text, &registry).cases();
    let records = run_cases(&cases, &registry, &RunOptions::default());
    let r = &records[0].0;
    assert_eq!(r.status, Status::Skipped);
    assert!(
        r.message.contains("mirror") && r.message.contains("concave corners"),
        "{}",
        r.message
    );
    assert!(r.l2.is_none() && records[0].1.is_none());
}

/// The error of the Dirichlet box manifest with `solution`, which must be refused.
fn refused_box(solution: &str) -> String {
    let registry = registry();
    let text = box_manifest("[11]", "", &methods(&[("vpm", "mps")]))
        .replace(
            "solution = \"taylor-green\"",
            &format!("solution = {solution}"),
        )
        .replace("bc = \"neumann\"", "bc = \"dirichlet\"");
    bcbench_harness::Manifest::parse(std::path::Path::new("box.toml"), &text, &registry)
        .expect_err(solution)
        .to_string()
}

#[test]
fn solutions_whose_errors_mean_nothing_are_refused_by_the_manifest() {
    // Zero everywhere: relative errors are undefined (the runner also fails such a case,
    // for solutions that reach it another way).
    for solution in ["{ expression = \"0\" }", "{ expression = \"x-x\" }"] {
        let e = refused_box(solution);
        assert!(e.contains("the solution is zero at all"), "{solution}: {e}");
    }
    let e = refused_box("{ kind = \"taylor-green\", rho = 0 }");
    assert!(e.contains("rho must be positive, got 0"), "{e}");
}

#[test]
fn a_pole_at_a_particle_is_refused_by_the_manifest() {
    // x = π is lattice column 5 of 11 on [0, 2π] and a boundary sample at that spacing.
    let e = refused_box("{ expression = \"1/(x-3.141592653589793)\" }");
    assert!(e.contains("`problem[0].solution`"), "{e}");
    assert!(e.contains("3.141592653589793") || e.contains("pole"), "{e}");
}

#[test]
fn a_registered_plugin_that_declines_a_case_is_skipped() {
    // The example ghost treatment supports zero normal gradient only: it declines a Neumann
    // problem with non-zero data (Error::Unsupported) and Dirichlet pieces (capabilities).
    let registry = registry();
    let square = r#"{ kind = "rectangle", x0 = 0, y0 = 0, x1 = 1, y1 = 1 }"#;
    let solution = r#"{ expression = "x^2 + y" }"#;
    let problems = [
        problem("flux", square, solution, "neumann"),
        problem("dirichlet", square, solution, "dirichlet"),
    ];
    let pair = methods(&[("example-ghost", "mps")]);
    let text = manifest_text("declines", &problems, "[11]", "", &pair);
    let cases = manifest(&text, &registry).cases();
    let records = run_cases(&cases, &registry, &RunOptions::default());
    for (r, fields) in &records {
        assert_eq!(r.status, Status::Skipped, "{}: {}", r.problem, r.message);
        assert!(r.message.contains("example-ghost"), "{}", r.message);
        assert!(fields.is_none());
    }
}

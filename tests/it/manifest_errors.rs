//! Manifest errors name the file, line, column and key, and say what would be valid.

use std::path::Path;

use bcbench_harness::{Manifest, Resolution};

use crate::common::{box_manifest, manifest, methods, registry};

fn error(text: &str) -> String {
    match Manifest::parse(Path::new("test.toml"), text, &registry()) {
        Ok(_) => panic!("manifest should be rejected:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// `test.toml:LINE:COLUMN` of the first occurrence of `needle` (one-based).
fn at(text: &str, needle: &str) -> String {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the text"));
    let line = text[..offset].matches('\n').count() + 1;
    let column = offset - text[..offset].rfind('\n').map_or(0, |i| i + 1) + 1;
    format!("test.toml:{line}:{column}:")
}

fn vpm() -> String {
    methods(&[("vpm", "mps")])
}

/// Asserts that the error of `text` starts at its first `needle` and contains every one of
/// `parts`.
#[track_caller]
fn rejected_at(text: &str, needle: &str, parts: &[&str]) {
    located(error(text), text, needle, parts);
}

/// [`rejected_at`] for the box manifest of [`box_manifest`] with the node counts `n`, the extra
/// `[particles]` keys `extra` and the VPM-MPS method.
#[track_caller]
fn box_rejected_at(n: &str, extra: &str, needle: &str, parts: &[&str]) {
    rejected_at(&box_manifest(n, extra, &vpm()), needle, parts);
}

/// Asserts that `err` starts at the first `needle` of `text` and contains every one of `parts`.
#[track_caller]
fn located(err: String, text: &str, needle: &str, parts: &[&str]) {
    assert!(err.starts_with(&at(text, needle)), "{err}");
    assert_has(&err, parts);
}

fn assert_has(err: &str, parts: &[&str]) {
    for p in parts {
        assert!(err.contains(p), "expected `{p}` in the error:\n{err}");
    }
}

#[test]
fn unknown_key_lists_the_valid_ones() {
    box_rejected_at(
        "[11]",
        "resolution = 3",
        "resolution",
        &[
            "`particles.resolution`",
            "unknown key",
            "`n`",
            "`dr`",
            "`re_factor`",
            "`noise`",
            "`seeds`",
            "`clearance`",
        ],
    );

    let text = "[experiment]\nname = \"x\"\ncolour = 1\n";
    let err = error(text);
    assert!(err.starts_with("test.toml:3:1:"), "{err}");
    assert_has(&err, &["`experiment.colour`", "`name`", "`description`"]);
}

#[test]
fn wrong_type_names_the_expected_one() {
    box_rejected_at(
        "[11]",
        "re_factor = true",
        "true",
        &[
            "`particles.re_factor`",
            "expected a number",
            "found boolean",
        ],
    );

    box_rejected_at(
        "[11, \"x\"]",
        "",
        "\"x\"",
        &["`particles.n[1]`", "expected an integer", "found string"],
    );
}

#[test]
fn unknown_method_lists_the_registered_ones() {
    let text = box_manifest("[11]", "", &methods(&[("vpm", "mps"), ("lbrp", "mps")]));
    rejected_at(
        &text,
        "\"lbrp\"",
        &[
            "`method[1].boundary`",
            "no boundary plugin named `lbrp`",
            "`lrbp`",
            "`mirror`",
            "`vpm`",
        ],
    );

    let text = box_manifest("[11]", "", &methods(&[("vpm", "fem")]));
    assert_has(
        &error(&text),
        &["`method[0].interior`", "`ls`", "`lsmps`", "`mps`", "`sph`"],
    );
}

#[test]
fn too_few_nodes_is_rejected_where_written() {
    box_rejected_at(
        "[21, 2]",
        "",
        "2]",
        &["`particles.n[1]`", "n = 2 is too small", "at least 5"],
    );
}

#[test]
fn resolutions_too_fine_to_lay_are_rejected_where_written() {
    box_rejected_at(
        "[21, 4000000000]",
        "",
        "4000000000",
        &[
            "`particles.n[1]`",
            "n = 4000000000",
            "problem `box`",
            "1.600e19 sites",
            "limit is 50000000",
        ],
    );
    for (dr, count) in [
        ("1e-100", "3.948e201 sites"),
        ("1e-300", "more than 1.8e308 sites"),
        ("5e-324", "more than 1.8e308 sites"),
    ] {
        let text = box_manifest("[11]", "", &vpm()).replace("n = [11]", &format!("dr = [{dr}]"));
        let err = error(&text);
        assert!(err.starts_with(&at(&text, dr)), "{err}");
        assert_has(&err, &["`particles.dr[0]`", "too fine", count]);
    }
}

#[test]
fn negative_noise_and_noise_beyond_clearance() {
    box_rejected_at(
        "[11]",
        "noise = -0.1",
        "-0.1",
        &["`particles.noise`", "must be >= 0", "-0.1"],
    );

    let text = box_manifest("[11]", "clearance = 0.4\nnoise = 0.4", &vpm());
    assert_has(
        &error(&text),
        &["`particles.noise`", "below clearance = 0.4"],
    );
}

#[test]
fn empty_lists_and_missing_tables() {
    let text = box_manifest("[]", "", &vpm());
    assert_has(&error(&text), &["`particles.n`", "the list is empty"]);
    let text = box_manifest("[11]", "seeds = []", &vpm());
    assert_has(&error(&text), &["`particles.seeds`", "the list is empty"]);
    let text = box_manifest("[11]", "", "");
    assert_has(&error(&text), &["`method`", "missing key", "[[method]]"]);
}

/// A boundary treatment whose parameters the tests control.
struct Tuned;

#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
struct TunedParams {
    width: f64,
    layers: usize,
}

impl bcbench_core::BoundaryTreatment for Tuned {
    fn capabilities(&self) -> bcbench_core::Capabilities {
        bcbench_core::Capabilities::all(
            bcbench_core::Layout::VertexCentred,
            "test stub",
            bcbench_core::Sharpness::ANY,
        )
    }
    fn discretise(
        &self,
        _: &bcbench_core::Setup<'_>,
    ) -> Result<bcbench_core::Discretisation, bcbench_core::Error> {
        Ok(bcbench_core::Discretisation::default())
    }
}

impl bcbench_core::Plugin for Tuned {
    const INFO: bcbench_core::PluginInfo = bcbench_core::PluginInfo {
        name: "tuned",
        summary: "test",
        reference: "-",
    };
    type Params = TunedParams;
    fn from_params(p: TunedParams) -> Result<Self, bcbench_core::Error> {
        if p.width < 0.0 {
            return Err(bcbench_core::Error::Parameter {
                name: "width".into(),
                message: "must be >= 0".into(),
            });
        }
        Ok(Self)
    }
}

fn tuned_error(text: &str) -> String {
    let mut registry = registry();
    registry.add_boundary::<Tuned>().unwrap();
    match Manifest::parse(Path::new("test.toml"), text, &registry) {
        Ok(_) => panic!("manifest should be rejected:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn plugin_parameters_are_checked_against_the_plugin() {
    let head = "[[method]]\nboundary = \"tuned\"\ninterior = \"mps\"\n";
    let text = box_manifest(
        "[11]",
        "",
        &format!("{head}boundary_params = {{ widht = 1.0 }}\n"),
    );
    located(
        tuned_error(&text),
        &text,
        "widht",
        &[
            "`method[0].boundary_params.widht`",
            "unknown field",
            "`width`",
            "`layers`",
        ],
    );

    let text = box_manifest(
        "[11]",
        "",
        &format!("{head}[method.boundary_params]\nlayers = \"two\"\n"),
    );
    located(
        tuned_error(&text),
        &text,
        "\"two\"",
        &[
            "`method[0].boundary_params.layers`",
            "invalid type",
            "valid keys of `tuned`",
        ],
    );

    let text = box_manifest(
        "[11]",
        "",
        &format!("{head}[method.boundary_params]\nwidth = -5.0\n"),
    );
    located(
        tuned_error(&text),
        &text,
        "-5.0",
        &[
            "`method[0].boundary_params.width`",
            "rejected",
            "must be >= 0",
        ],
    );

    // A real plugin: any key it does not know is refused and its keys are listed.
    let registry = registry();
    let keys = registry
        .param_keys(bcbench_harness::PluginKind::Boundary, "vpm")
        .expect("vpm is registered");
    let text = box_manifest(
        "[11]",
        "",
        &methods(&[("vpm", "mps")]).replace(
            "interior = \"mps\"",
            "interior = \"mps\"\nboundary_params = { no_such_key = 1 }",
        ),
    );
    let err = error(&text);
    assert_has(&err, &["`method[0].boundary_params.no_such_key`"]);
    for k in keys {
        assert!(err.contains(&format!("`{k}`")), "`{k}` missing in: {err}");
    }
}

#[test]
fn shapes_solutions_and_conditions() {
    let text = box_manifest("[11]", "", &vpm()).replace("\"2*pi\", y1", "\"2*p\", y1");
    assert_has(&error(&text), &["`problem[0].shape.x1`", "`p`", "`pi`"]);
    let text = box_manifest("[11]", "", &vpm()).replace("rectangle", "square");
    assert_has(
        &error(&text),
        &[
            "`problem[0].shape.kind`",
            "unknown shape `square`",
            "`sector`",
        ],
    );
    let text = box_manifest("[11]", "", &vpm()).replace("x0 = 0,", "radius = 1, x0 = 0,");
    assert_has(
        &error(&text),
        &["`problem[0].shape.radius`", "`x0`", "`y1`"],
    );
    let text = box_manifest("[11]", "", &vpm())
        .replace("bc = \"neumann\"", "bc = [\"neumann\", \"dirichlet\"]");
    assert_has(
        &error(&text),
        &["`problem[0].bc`", "2 conditions", "4 boundary pieces"],
    );
    let text = box_manifest("[11]", "", &vpm()).replace("bc = \"neumann\"", "bc = \"robin\"");
    assert_has(
        &error(&text),
        &["`problem[0].bc`", "`neumann`", "`dirichlet`"],
    );
    let text =
        box_manifest("[11]", "", &vpm()).replace("\"taylor-green\"", "{ expression = \"x + z\" }");
    assert_has(&error(&text), &["`problem[0].solution.expression`", "`z`"]);
}

#[test]
fn solutions_singular_on_the_boundary_or_malformed_are_rejected_where_written() {
    let with = |s: &str| box_manifest("[11]", "", &vpm()).replace("\"taylor-green\"", s);
    let text = with("{ expression = \"1/x\" }");
    rejected_at(
        &text,
        "{ expression",
        &["`problem[0].solution`", "p = inf at (0, 0)", "piece 0"],
    );
    let err = error(&with("{ expression = \"ln(y)\" }"));
    assert_has(&err, &["p = -inf at (0, 0)"]);
    let err = error(&with("{ expression = \"foo(x)\" }"));
    assert_has(&err, &["unknown function `foo`", "`sin`"]);
    let err = error(&with("{ expression = \"x +* y\" }"));
    assert_has(&err, &["`*` at position 4 has no value on its left"]);
    assert!(!err.contains("left:"), "{err}");
}

#[test]
fn syntax_errors_are_located() {
    let err = error("[experiment]\nname = \"x\"\nseeds == 3\n");
    assert!(err.starts_with("test.toml:3:"), "{err}");
    assert_has(&err, &["TOML syntax error"]);
}

#[test]
fn valid_manifest_expands_in_a_stable_order() {
    let registry = registry();
    let text = box_manifest(
        "[11, 21]",
        "seeds = { count = 2, first = 5 }",
        &methods(&[("vpm", "mps"), ("lrbp", "ls")]),
    );
    let m = manifest(&text, &registry);
    assert_eq!(
        m.resolutions,
        [Resolution::Nodes(11), Resolution::Nodes(21)]
    );
    assert_eq!(m.seeds, [5, 6]);
    let shape = &m.problems[0].shape;
    assert_eq!(
        *shape,
        bcbench_harness::ShapeSpec::Rectangle {
            x0: 0.0,
            y0: 0.0,
            x1: std::f64::consts::TAU,
            y1: std::f64::consts::TAU
        }
    );
    let cases = m.cases();
    let order: Vec<(usize, u64, &str)> = cases
        .iter()
        .map(|c| {
            (
                c.resolution.nodes().unwrap(),
                c.seed,
                c.method.label.as_str(),
            )
        })
        .collect();
    assert_eq!(
        order,
        [
            (11, 5, "mps-vpm"),
            (11, 5, "ls-lrbp"),
            (11, 6, "mps-vpm"),
            (11, 6, "ls-lrbp"),
            (21, 5, "mps-vpm"),
            (21, 5, "ls-lrbp"),
            (21, 6, "mps-vpm"),
            (21, 6, "ls-lrbp"),
        ]
    );
}

#[test]
fn shipped_experiments_are_valid() {
    let registry = registry();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).expect("experiments/") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            if let Err(e) = Manifest::load(&path, &registry) {
                panic!("{e}");
            }
            count += 1;
        }
    }
    assert!(count >= 1);
}

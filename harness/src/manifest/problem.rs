//! The `[[problem]]` tables: shape, exact solution and boundary conditions.

use bcbench_core::ConditionKind;

use crate::document::{Node, list, number};
use bcbench_core::{RandomShape, random};

use crate::{ManifestError, ProblemSpec, ShapeSpec, SolutionSpec};

pub(super) fn problem(node: &Node<'_, '_>) -> Result<ProblemSpec, ManifestError> {
    let t = node.as_table(&["name", "shape", "solution", "bc"])?;
    let name = t
        .require("name", "a string naming the problem")?
        .as_str("a string")?
        .to_string();
    let shape_node = t.require(
        "shape",
        &format!("a table with `kind` = {}", list(&ShapeSpec::KINDS)),
    )?;
    let shape = shape(&shape_node)?;
    let solution = match t.get("solution") {
        Some(s) => solution(&s)?,
        None => SolutionSpec::default(),
    };
    let bc_node = t.get("bc");
    let bc = match &bc_node {
        Some(b) => conditions(b)?,
        None => vec![ConditionKind::Neumann],
    };
    if let Some(msg) = far_from_origin(&shape) {
        return Err(shape_node.error(msg));
    }
    let domain = shape
        .domain()
        .map_err(|e| shape_node.error(format!("{e}")))?;
    let pieces = domain.pieces().len();
    if bc.len() != 1 && bc.len() != pieces {
        let msg = format!(
            "{} conditions given, but the {} has {pieces} boundary pieces: give one for all or \
             one per piece",
            bc.len(),
            shape.kind()
        );
        return Err(bc_node.map_or_else(|| t.error(msg.clone()), |b| b.error(msg.clone())));
    }
    // A singularity on the boundary (`1/x` on a wall at x = 0) is refused by the boundary
    // samples, one inside by the search for poles (see `pole`).
    let at_solution = || t.get("solution").unwrap_or_else(|| node.clone());
    let exact = solution
        .build()
        .map_err(|e| at_solution().error(e.to_string()))?;
    let spacing = domain.scale() / 64.0;
    let built = bcbench_core::Problem::new(domain, exact, bc.clone())
        .map_err(|e| at_solution().error(e.to_string()))?;
    built
        .check_solution(&[], spacing)
        .map_err(|e| at_solution().error(e.to_string()))?;
    if let Some(finding) = super::pole::find(&built.domain, &*built.solution) {
        return Err(at_solution().error(finding.to_string()));
    }
    Ok(ProblemSpec {
        name,
        shape,
        solution,
        bc,
    })
}

/// A point `[x, y]`.
fn point(node: &Node<'_, '_>) -> Result<[f64; 2], ManifestError> {
    let items = node.as_array("a point [x, y]")?;
    if items.len() != 2 {
        return Err(node.error(format!(
            "expected a point [x, y], got {} numbers",
            items.len()
        )));
    }
    Ok([items[0].as_number()?, items[1].as_number()?])
}

/// The keys of each shape kind, `kind` first.
const SHAPE_KEYS: [(&str, &[&str]); 6] = [
    ("rectangle", &["kind", "x0", "y0", "x1", "y1"]),
    ("triangle", &["kind", "a", "b", "c"]),
    ("polygon", &["kind", "vertices"]),
    ("disc", &["kind", "centre", "radius"]),
    ("sector", &["kind", "centre", "radius", "theta0", "theta1"]),
    (
        "random",
        &[
            "kind",
            "seed",
            "vertices",
            "min_angle",
            "min_gap",
            "arcs",
            "convex",
        ],
    ),
];

fn shape(node: &Node<'_, '_>) -> Result<ShapeSpec, ManifestError> {
    let kinds = list(&ShapeSpec::KINDS);
    // Every key of any kind, each once, in the order of the table.
    let mut any: Vec<&str> = Vec::new();
    for key in SHAPE_KEYS.iter().flat_map(|k| k.1.iter()) {
        if !any.contains(key) {
            any.push(key);
        }
    }
    let kind_node = node
        .as_table(&any)
        .map_err(|e| e.map_message(|m| format!("{m} (which apply depends on `kind`)")))?
        .require("kind", &format!("one of {kinds}"))?;
    let kind = kind_node.as_str("a string")?;
    let Some(&(_, keys)) = SHAPE_KEYS.iter().find(|k| k.0 == kind) else {
        return Err(kind_node.error(format!("unknown shape `{kind}`; valid kinds: {kinds}")));
    };
    let t = node.as_table(keys)?;
    let num = |k: &str| t.require(k, "a number")?.as_number();
    let pt = |k: &str| point(&t.require(k, "a point [x, y]")?);
    Ok(match kind {
        "rectangle" => ShapeSpec::Rectangle {
            x0: num("x0")?,
            y0: num("y0")?,
            x1: num("x1")?,
            y1: num("y1")?,
        },
        "triangle" => ShapeSpec::Triangle {
            a: pt("a")?,
            b: pt("b")?,
            c: pt("c")?,
        },
        "polygon" => {
            let v = t.require("vertices", "an array of points [[x, y], ...]")?;
            let items = v.as_array("an array of points [[x, y], ...]")?;
            if items.len() < 3 {
                return Err(v.error(format!(
                    "a polygon needs at least 3 vertices, got {}",
                    items.len()
                )));
            }
            let most = crate::limits().vertices;
            if items.len() as u64 > most {
                return Err(v.error(format!(
                    "the polygon has {} vertices, over the limit of {most}; simplify it, or \
                     raise the limit with `--limit vertices=N`",
                    items.len()
                )));
            }
            ShapeSpec::Polygon {
                vertices: items.iter().map(point).collect::<Result<_, _>>()?,
            }
        }
        "disc" => ShapeSpec::Disc {
            centre: pt("centre")?,
            radius: num("radius")?,
        },
        "random" => ShapeSpec::Random(random_shape(&t)?),
        _ => ShapeSpec::Sector {
            centre: pt("centre")?,
            radius: num("radius")?,
            theta0: num("theta0")?,
            theta1: num("theta1")?,
        },
    })
}

/// The keys of a `kind = "random"` shape, each checked against its range here, where the
/// error can name the key ([`bcbench_core::RandomShape`] checks them again).
fn random_shape(t: &crate::document::TableNode<'_, '_>) -> Result<RandomShape, ManifestError> {
    let most = random::MAX_VERTICES as i64;
    let vertices = t
        .require("vertices", &format!("the number of vertices, 3 to {most}"))?
        .as_integer(3, most)? as usize;
    let arcs = match t.get("arcs") {
        Some(a) => a.as_integer(0, vertices as i64)? as usize,
        None => 0,
    };
    let convex = match t.get("convex") {
        Some(c) => c.as_bool()?,
        None => false,
    };
    let ranged = |key: &str, lo: f64, hi: f64, what: &str| -> Result<f64, ManifestError> {
        let node = t.require(key, what)?;
        let v = node.as_number()?;
        if !(lo..=hi).contains(&v) {
            return Err(node.error(format!(
                "{key} must lie in [{lo}, {}] ({what}), got {}",
                number(hi),
                number(v)
            )));
        }
        Ok(v)
    };
    Ok(RandomShape {
        seed: t
            .require("seed", "the seed of the draw, an integer >= 0")?
            .as_integer(0, i64::MAX)? as u64,
        vertices,
        min_angle: ranged(
            "min_angle",
            1.0,
            150.0,
            "the smallest corner angle, degrees",
        )?,
        min_gap: ranged(
            "min_gap",
            0.0,
            std::f64::consts::FRAC_PI_2,
            "a lower bound on the thinnest gap, units of the square [0, 2π]²",
        )?,
        arcs,
        convex,
    })
}

fn solution(node: &Node<'_, '_>) -> Result<SolutionSpec, ManifestError> {
    let valid =
        "\"taylor-green\", { kind = \"taylor-green\", rho, nu, t } or { expression = \"...\" }";
    if node.is_str() {
        return match node.as_str("a string")? {
            "taylor-green" => Ok(SolutionSpec::default()),
            other => Err(node.error(format!("unknown solution `{other}`; valid: {valid}"))),
        };
    }
    if !node.is_table() {
        return Err(node.error(format!("expected a solution: {valid}")));
    }
    let probe = node.as_table(&["kind", "rho", "nu", "t", "expression"])?;
    if let Some(e) = probe.get("expression") {
        node.as_table(&["expression"])?;
        let text = e.as_str("a formula in x and y, such as \"exp(x)*sin(y)\"")?;
        bcbench_core::Expression::parse(text).map_err(|err| e.error(err.to_string()))?;
        return Ok(SolutionSpec::Expression {
            text: text.to_string(),
        });
    }
    let t = node.as_table(&["kind", "rho", "nu", "t"])?;
    let kind = t.require("kind", "\"taylor-green\" (or give `expression` instead)")?;
    if kind.as_str("a string")? != "taylor-green" {
        return Err(kind.error(format!("unknown solution kind; valid: {valid}")));
    }
    let SolutionSpec::TaylorGreen {
        mut rho,
        mut nu,
        t: mut time,
    } = SolutionSpec::default()
    else {
        unreachable!("the default solution is Taylor-Green")
    };
    for (key, slot, positive) in [
        ("rho", &mut rho, true),
        ("nu", &mut nu, false),
        ("t", &mut time, false),
    ] {
        if let Some(v) = t.get(key) {
            *slot = v.as_number()?;
            let valid = if positive { *slot > 0.0 } else { *slot >= 0.0 };
            if !valid {
                return Err(v.error(format!(
                    "{key} must be {}, got {}: {}",
                    if positive { "positive" } else { ">= 0" },
                    number(*slot),
                    match key {
                        "rho" => "the density scales the pressure (rho = 0 makes it zero)",
                        "nu" => "a kinematic viscosity",
                        _ => "a time",
                    }
                )));
            }
        }
    }
    Ok(SolutionSpec::TaylorGreen { rho, nu, t: time })
}

fn condition(node: &Node<'_, '_>) -> Result<ConditionKind, ManifestError> {
    match node.as_str("\"neumann\" or \"dirichlet\"")? {
        "neumann" => Ok(ConditionKind::Neumann),
        "dirichlet" => Ok(ConditionKind::Dirichlet),
        other => Err(node.error(format!(
            "unknown boundary condition `{other}`; valid: `neumann`, `dirichlet`"
        ))),
    }
}

fn conditions(node: &Node<'_, '_>) -> Result<Vec<ConditionKind>, ManifestError> {
    if node.is_array() {
        let items = node.as_array("an array of conditions")?;
        if items.is_empty() {
            return Err(node.error("the list of conditions is empty; give one per piece".into()));
        }
        return items.iter().map(condition).collect();
    }
    Ok(vec![condition(node)?])
}

/// How far from the origin, in units of its size, a shape may lie: an f64 carries about 16
/// significant digits, and a shape at 1e8 times its size from the origin keeps only about 8
/// of them for positions within it; below that the particle spacing and the errors lose
/// their meaning.
pub(crate) const MAX_OFFSET_OVER_SIZE: f64 = 1e8;

/// Why a shape is too far from the origin for its size, if it is.
fn far_from_origin(shape: &ShapeSpec) -> Option<String> {
    let (points, size): (Vec<[f64; 2]>, f64) = match shape {
        ShapeSpec::Rectangle { x0, y0, x1, y1 } => (
            vec![[*x0, *y0], [*x1, *y1]],
            (x1 - x0).abs().max((y1 - y0).abs()),
        ),
        ShapeSpec::Triangle { a, b, c } => bbox(&[*a, *b, *c]),
        ShapeSpec::Polygon { vertices } => bbox(vertices),
        ShapeSpec::Disc { centre, radius } | ShapeSpec::Sector { centre, radius, .. } => {
            (vec![*centre], 2.0 * radius.abs())
        }
        // Drawn inside the square [0, 2π]².
        ShapeSpec::Random(_) => return None,
    };
    let far = points
        .iter()
        .flatten()
        .map(|v| v.abs())
        .fold(0.0_f64, f64::max);
    // A zero or non-finite size is the geometry check's to report.
    if !(size > 0.0 && size.is_finite() && far.is_finite()) || far <= MAX_OFFSET_OVER_SIZE * size {
        return None;
    }
    Some(format!(
        "the shape lies {far:.3e} from the origin but is only {size:.3e} across ({:.1e} times \
         its size, at most {MAX_OFFSET_OVER_SIZE:.0e}): an f64 keeps about 16 significant \
         digits, so positions inside the shape would keep fewer than 8 and the particle \
         spacing and errors would be round-off; move the shape (and its solution) near the \
         origin",
        far / size
    ))
}

fn bbox(points: &[[f64; 2]]) -> (Vec<[f64; 2]>, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (points.to_vec(), (hi[0] - lo[0]).max(hi[1] - lo[1]))
}

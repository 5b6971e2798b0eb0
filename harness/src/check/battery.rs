//! The fixed battery of conformance checks, as [`Case`] values for one method pair.
//!
//! Every shape lies in the paper's square `[0, 2π]²` (Section 3), so `dr = 2π / (n − 1)` on
//! each of them and the manufactured solutions are used as written:
//!
//! - shapes: the box `[0, 2π]²`, the paper's triangle `(0, 0), (2π, 0), (0, 2π)` (Section
//!   3.3), and a pentagon with oblique edges and one concave vertex (a notch), which meets
//!   the lattice at no special angle;
//! - solutions: a quadratic in `ξ = x/π − 1`, `η = y/π − 1` (the patch test), the paper's
//!   Taylor–Green pressure (Section 3, from Eq. 25–26), and `exp(x/3)·sin(y/2) + x²/7`,
//!   which has no symmetry and non-zero Neumann data on every wall, unlike Taylor–Green
//!   whose normal derivative vanishes on the box and the triangle;
//! - boundary conditions: every piece Neumann (the bordered system), or every piece
//!   Dirichlet.
//!
//! The checks per pair are: the patch test on each shape with each condition (one grid),
//! convergence for both smooth solutions on the box and the triangle with each condition (one
//! series over [`Battery::nodes`]), and robustness on the box with Taylor–Green and each
//! condition ([`Battery::seeds`] perturbed layouts at [`Battery::robustness_nodes`]), and the
//! sharp-geometry check on a wedge and a channel at the treatment's declared limits (see
//! `sharp`).
//!
//! Each treatment runs on the lattice layout it declares as natural
//! ([`bcbench_core::Capabilities::natural_layout`], which every treatment states, with its
//! source): vertex-centred for the paper's treatments (LRBP, VPM), cell-centred for those whose
//! sources put the wall half a spacing outside the first row (mirror, adami, mdbc, ghost).
//!
//! # note
//! The default resolutions are chosen for time, not for asymptotics: the pure-Neumann solve
//! costs most, and the whole battery on ten pairs must finish in seconds. Orders measured on
//! 21–41 nodes are pre-asymptotic but separate first- from second-order treatments and from
//! a stalled error, which is all the convergence band asks.

use std::fmt;
use std::sync::Arc;

use bcbench_core::{ConditionKind, Layout, Sharpness};

use crate::{Case, MethodSpec, ParticleSpec, ProblemSpec, Resolution, ShapeSpec, SolutionSpec};

/// What a check measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum CheckKind {
    /// A quadratic pressure on one grid: graded by its L2 error.
    Patch,
    /// A smooth pressure on several grids: pass/fail on the global L2 order.
    Convergence,
    /// Perturbed particles over several seeds: pass/fail on the spread of the L2 error.
    Robustness,
    /// A wedge at the treatment's sharpest declared corner and a channel at its thinnest
    /// declared gap, over several lattice offsets: pass/fail on every run solving, with an
    /// L2 error below the solution's own size.
    Sharp,
}

impl CheckKind {
    /// The name printed in the scorecard.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Patch => "patch",
            Self::Convergence => "convergence",
            Self::Robustness => "robustness",
            Self::Sharp => "sharp",
        }
    }

    /// What the figure of this kind of check is.
    pub fn figure_name(&self) -> &'static str {
        match self {
            Self::Patch => "L2",
            Self::Convergence => "order",
            Self::Robustness => "max/median",
            Self::Sharp => "max L2",
        }
    }

    /// Whether the check is a grade (reported, never a failure once it solves).
    pub fn graded(&self) -> bool {
        matches!(self, Self::Patch)
    }
}

impl fmt::Display for CheckKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A boundary treatment and an interior scheme, by registered name.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Pair {
    /// Registered name of the boundary treatment.
    pub boundary: String,
    /// Registered name of the interior scheme.
    pub interior: String,
}

impl Pair {
    /// The pair `boundary/interior`.
    pub fn new(boundary: &str, interior: &str) -> Self {
        Self {
            boundary: boundary.into(),
            interior: interior.into(),
        }
    }

    /// Parses `BOUNDARY/INTERIOR`, as the command line writes it.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.split_once('/') {
            Some((b, i)) if !b.is_empty() && !i.is_empty() && !i.contains('/') => {
                Ok(Self::new(b.trim(), i.trim()))
            }
            _ => Err(format!(
                "expected BOUNDARY/INTERIOR (such as `lrbp/ls`), got `{text}`"
            )),
        }
    }
}

impl fmt::Display for Pair {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.boundary, self.interior)
    }
}

/// The resolutions, layouts and bands of the battery. [`Default`] is the fixed battery of
/// `bcbench check`; tests use smaller ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Battery {
    /// Lattice nodes across the width for the convergence series. Default `[21, 31, 41]`.
    pub nodes: Vec<usize>,
    /// Nodes for the patch test. Default `21`.
    pub patch_nodes: usize,
    /// Nodes for the robustness runs. Default `41` (the paper's Fig. 7 grid).
    pub robustness_nodes: usize,
    /// Perturbation radius of the robustness runs, in units of `dr`. Default `0.1` (paper
    /// Section 3.2).
    pub noise: f64,
    /// Seeds of the robustness runs: `0..seeds`. Default `10`.
    pub seeds: u64,
    /// Support radius in units of `dr`. Default `2.1` (paper Section 3).
    pub re_factor: f64,
    /// Spacings across the width `2π` of the sharp-geometry runs. Default `40`.
    pub sharp_cells: usize,
    /// Lattice offsets (units of `dr`) of the sharp-geometry runs. Default `[0, 0]`,
    /// `[0.5, 0.5]`, `[0.25, 0.75]`: on the walls, between them, and neither.
    pub sharp_offsets: Vec<[f64; 2]>,
    /// The bands the figures are judged against.
    pub bands: super::Bands,
}

impl Default for Battery {
    fn default() -> Self {
        Self {
            nodes: vec![21, 31, 41],
            patch_nodes: 21,
            robustness_nodes: 41,
            noise: 0.1,
            seeds: 10,
            re_factor: 2.1,
            sharp_cells: 40,
            sharp_offsets: vec![[0.0, 0.0], [0.5, 0.5], [0.25, 0.75]],
            bands: super::Bands::default(),
        }
    }
}

/// One check of the battery for one pair, with the cases it needs.
#[derive(Debug, Clone)]
pub(crate) struct PlannedCheck {
    pub kind: CheckKind,
    pub shape: &'static str,
    pub solution: &'static str,
    pub bc: ConditionKind,
    pub cases: Vec<Case>,
}

const TAU: f64 = std::f64::consts::TAU;
const PI: f64 = std::f64::consts::PI;

/// The battery's shapes, by scorecard name.
pub(crate) fn shape(name: &str) -> ShapeSpec {
    match name {
        "box" => ShapeSpec::Rectangle {
            x0: 0.0,
            y0: 0.0,
            x1: TAU,
            y1: TAU,
        },
        "triangle" => ShapeSpec::Triangle {
            a: [0.0, 0.0],
            b: [TAU, 0.0],
            c: [0.0, TAU],
        },
        // Counter-clockwise; the vertex (π, 3.6) is the concave one.
        _ => ShapeSpec::Polygon {
            vertices: vec![[0.0, 0.0], [TAU, 0.8], [5.0, TAU], [PI, 3.6], [0.9, TAU]],
        },
    }
}

/// The battery's solutions, by scorecard name.
pub(crate) fn solution(name: &str) -> SolutionSpec {
    match name {
        "quadratic" => {
            let (u, v) = (format!("({}*x-1)", 1.0 / PI), format!("({}*y-1)", 1.0 / PI));
            SolutionSpec::Expression {
                text: format!("{u}*{u} - 0.6*{u}*{v} + 0.4*{v}*{v} + 0.3*{u} - 0.2*{v}"),
            }
        }
        "exp-sin" => SolutionSpec::Expression {
            text: "exp(x/3)*sin(y/2) + x^2/7".into(),
        },
        _ => SolutionSpec::default(),
    }
}

fn bc_name(bc: ConditionKind) -> &'static str {
    match bc {
        ConditionKind::Neumann => "neumann",
        ConditionKind::Dirichlet => "dirichlet",
    }
}

pub(crate) const CONDITIONS: [ConditionKind; 2] =
    [ConditionKind::Neumann, ConditionKind::Dirichlet];

impl Battery {
    /// The experiment name written into the battery's run records.
    pub const EXPERIMENT: &'static str = "check";

    /// The checks for one pair, in scorecard order: patch tests, convergence, robustness, on
    /// the lattice `layout` (the treatment's natural one, [`crate::Registry::natural_layout`]).
    ///
    /// The sharp-geometry checks come last, at the limits `sharp` the treatment declares
    /// (see `sharp`).
    pub(crate) fn plan(&self, pair: &Pair, layout: Layout, sharp: Sharpness) -> Vec<PlannedCheck> {
        let method = Arc::new(MethodSpec::new(&pair.boundary, &pair.interior));
        let regular = ParticleSpec {
            re_factor: self.re_factor,
            layout,
            ..ParticleSpec::default()
        };
        let noisy = ParticleSpec {
            noise: self.noise,
            ..regular
        };
        let case = |kind: CheckKind, shape_name, solution_name, bc, n, particles, seed| {
            let problem = ProblemSpec {
                name: format!("{kind}-{shape_name}-{solution_name}-{}", bc_name(bc)),
                shape: shape(shape_name),
                solution: solution(solution_name),
                bc: vec![bc],
            };
            Case {
                experiment: Self::EXPERIMENT.into(),
                problem: Arc::new(problem),
                resolution: Resolution::Nodes(n),
                particles,
                seed,
                method: Arc::clone(&method),
                repeats: 1,
                repeat: 0,
            }
        };
        let mut out = Vec::new();
        for shape_name in ["box", "triangle", "polygon"] {
            for bc in CONDITIONS {
                let kind = CheckKind::Patch;
                let cases = vec![case(
                    kind,
                    shape_name,
                    "quadratic",
                    bc,
                    self.patch_nodes,
                    regular,
                    0,
                )];
                out.push(PlannedCheck {
                    kind,
                    shape: shape_name,
                    solution: "quadratic",
                    bc,
                    cases,
                });
            }
        }
        for shape_name in ["box", "triangle"] {
            for solution_name in ["taylor-green", "exp-sin"] {
                for bc in CONDITIONS {
                    let kind = CheckKind::Convergence;
                    let cases = self
                        .nodes
                        .iter()
                        .map(|&n| case(kind, shape_name, solution_name, bc, n, regular, 0))
                        .collect();
                    out.push(PlannedCheck {
                        kind,
                        shape: shape_name,
                        solution: solution_name,
                        bc,
                        cases,
                    });
                }
            }
        }
        for bc in CONDITIONS {
            let kind = CheckKind::Robustness;
            let n = self.robustness_nodes;
            let cases = (0..self.seeds)
                .map(|seed| case(kind, "box", "taylor-green", bc, n, noisy, seed))
                .collect();
            out.push(PlannedCheck {
                kind,
                shape: "box",
                solution: "taylor-green",
                bc,
                cases,
            });
        }
        out.extend(self.plan_sharp(&method, regular, sharp));
        out
    }
}

/// The scorecard name of a condition.
pub(crate) fn condition_name(bc: ConditionKind) -> &'static str {
    bc_name(bc)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::Vec2;

    #[test]
    fn plan_has_every_check_with_its_cases() {
        let b = Battery::default();
        let plan = b.plan(
            &Pair::new("vpm", "mps"),
            Layout::VertexCentred,
            Sharpness::ANY,
        );
        let count = |k| plan.iter().filter(|c| c.kind == k).count();
        assert_eq!(count(CheckKind::Patch), 6);
        assert_eq!(count(CheckKind::Convergence), 8);
        assert_eq!(count(CheckKind::Robustness), 2);
        assert_eq!(count(CheckKind::Sharp), 4);
        for c in &plan {
            let expected = match c.kind {
                CheckKind::Patch => 1,
                CheckKind::Convergence => b.nodes.len(),
                CheckKind::Robustness => b.seeds as usize,
                CheckKind::Sharp => b.sharp_offsets.len(),
            };
            assert_eq!(c.cases.len(), expected, "{c:?}");
            assert!(c.cases.iter().all(|k| k.method.boundary == "vpm"));
        }
        let seeds: Vec<u64> = plan[15].cases.iter().map(|c| c.seed).collect();
        assert_eq!(seeds, (0..10).collect::<Vec<_>>());
        assert_eq!(plan[15].cases[0].particles.noise, 0.1);
        // Both conditions appear for every (kind, shape, solution).
        let neumann = plan
            .iter()
            .filter(|c| c.bc == ConditionKind::Neumann)
            .count();
        assert_eq!(neumann, plan.len() / 2);
    }

    #[test]
    fn shapes_build_and_share_the_paper_width() {
        for name in ["box", "triangle", "polygon"] {
            let d = shape(name).domain().expect("a valid shape");
            let dr = Resolution::Nodes(21).spacing(&d).unwrap();
            assert!((dr - TAU / 20.0).abs() < 1e-12, "{name}: {dr}");
        }
        let poly = shape("polygon").domain().unwrap();
        let concave = poly
            .vertices()
            .iter()
            .filter(|v| v.interior_angle > PI)
            .count();
        assert_eq!(concave, 1, "the polygon has exactly one notch");
    }

    #[test]
    fn patch_solution_is_the_intended_quadratic() {
        let s = solution("quadratic").build().unwrap();
        let (xi, eta) = (0.5_f64, -0.25_f64);
        let at = Vec2::new(PI * (xi + 1.0), PI * (eta + 1.0));
        let p = xi * xi - 0.6 * xi * eta + 0.4 * eta * eta + 0.3 * xi - 0.2 * eta;
        assert!((s.value(at) - p).abs() < 1e-12);
        // Constant Laplacian: (2 + 0.8) / π².
        let lap = 2.8 / (PI * PI);
        assert!((s.laplacian(at) - lap).abs() < 1e-12);
        assert!((s.laplacian(Vec2::new(0.1, 5.0)) - lap).abs() < 1e-12);
    }

    #[test]
    fn pair_parses_boundary_slash_interior() {
        assert_eq!(Pair::parse("lrbp/ls"), Ok(Pair::new("lrbp", "ls")));
        assert_eq!(Pair::new("vpm", "mps").to_string(), "vpm/mps");
        for bad in ["lrbp", "/ls", "lrbp/", "a/b/c"] {
            assert!(Pair::parse(bad).is_err(), "{bad}");
        }
    }
}

//! The inputs of one benchmark case, as plain data: problem, resolution, particle layout,
//! seed and method pair.
//!
//! A [`Case`] is what the runner executes; [`crate::Manifest::cases`] expands a manifest into
//! cases, and other tools (a conformance checker, a report generator) may build them directly.
//! Its identity is [`Case::canonical`]: the inputs that determine the numbers, hashed into the
//! record's `case_id`.

use std::sync::Arc;

use bcbench_core::{
    ConditionKind, Domain, Error, ExactSolution, Expression, GeometryError, Layout, Particles,
    Problem, RandomShape, TaylorGreen, Vec2, shapes,
};
use serde::{Deserialize, Serialize};

/// A domain shape with its parameters evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum ShapeSpec {
    /// The rectangle `[x0, x1] × [y0, y1]`.
    Rectangle {
        /// Left edge.
        x0: f64,
        /// Bottom edge.
        y0: f64,
        /// Right edge.
        x1: f64,
        /// Top edge.
        y1: f64,
    },
    /// The triangle with vertices `a`, `b`, `c`.
    Triangle {
        /// First vertex.
        a: [f64; 2],
        /// Second vertex.
        b: [f64; 2],
        /// Third vertex.
        c: [f64; 2],
    },
    /// A polygon through its vertices (the closing edge implied).
    Polygon {
        /// Vertices in order.
        vertices: Vec<[f64; 2]>,
    },
    /// A full disc.
    Disc {
        /// Centre.
        centre: [f64; 2],
        /// Radius.
        radius: f64,
    },
    /// The circular sector between angles `theta0` and `theta1`.
    Sector {
        /// Centre.
        centre: [f64; 2],
        /// Radius.
        radius: f64,
        /// Start angle (radians).
        theta0: f64,
        /// End angle (radians).
        theta1: f64,
    },
    /// A seeded random polygon, with arcs, in the square `[0, 2π]²`
    /// ([`bcbench_core::RandomShape`]).
    Random(RandomShape),
}

fn point(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0], p[1])
}

impl ShapeSpec {
    /// The shape kinds a manifest may name.
    pub const KINDS: [&'static str; 6] = [
        "rectangle",
        "triangle",
        "polygon",
        "disc",
        "sector",
        "random",
    ];

    /// The kind, as written in manifests.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Rectangle { .. } => "rectangle",
            Self::Triangle { .. } => "triangle",
            Self::Polygon { .. } => "polygon",
            Self::Disc { .. } => "disc",
            Self::Sector { .. } => "sector",
            Self::Random(_) => "random",
        }
    }

    /// Builds the domain.
    pub fn domain(&self) -> Result<Domain, GeometryError> {
        match self {
            Self::Rectangle { x0, y0, x1, y1 } => shapes::rectangle(*x0, *y0, *x1, *y1),
            Self::Triangle { a, b, c } => shapes::triangle(point(*a), point(*b), point(*c)),
            Self::Polygon { vertices } => {
                let v: Vec<Vec2> = vertices.iter().copied().map(point).collect();
                shapes::polygon(&v)
            }
            Self::Disc { centre, radius } => shapes::disc(point(*centre), *radius),
            Self::Sector {
                centre,
                radius,
                theta0,
                theta1,
            } => shapes::sector(point(*centre), *radius, *theta0, *theta1),
            Self::Random(r) => r.generate(),
        }
    }

    /// A name for each boundary piece, in the order a per-piece `bc` list is given: the
    /// rectangle's `bottom`, `right`, `top`, `left`; a triangle's or polygon's edges by their
    /// end points in the order listed (`(0, 0)→(1, 0)` is the edge from vertex 0 to vertex 1,
    /// whichever way round the vertices run); the sector's `radius at theta0`, `arc`,
    /// `radius at theta1`; the disc's `circle`; a random shape's `edge 0`, `edge 1`, … in the
    /// order drawn.
    pub fn piece_names(&self) -> Vec<String> {
        let p = |v: [f64; 2]| format!("({}, {})", v[0], v[1]);
        let edges = |v: &[[f64; 2]]| -> Vec<String> {
            (0..v.len())
                .map(|i| format!("{}→{}", p(v[i]), p(v[(i + 1) % v.len()])))
                .collect()
        };
        match self {
            Self::Rectangle { .. } => ["bottom", "right", "top", "left"].map(String::from).into(),
            Self::Triangle { a, b, c } => edges(&[*a, *b, *c]),
            Self::Polygon { vertices } => edges(vertices),
            Self::Disc { .. } => vec!["circle".into()],
            Self::Sector { .. } => ["radius at theta0", "arc", "radius at theta1"]
                .map(String::from)
                .into(),
            Self::Random(r) => (0..r.vertices).map(|i| format!("edge {i}")).collect(),
        }
    }

    /// A compact description with every parameter at full precision, for tables.
    pub fn describe(&self) -> String {
        let p = |v: [f64; 2]| format!("({}, {})", v[0], v[1]);
        match self {
            Self::Rectangle { x0, y0, x1, y1 } => {
                format!("rectangle(x0={x0}, y0={y0}, x1={x1}, y1={y1})")
            }
            Self::Triangle { a, b, c } => format!("triangle({}, {}, {})", p(*a), p(*b), p(*c)),
            Self::Polygon { vertices } => {
                let v: Vec<String> = vertices.iter().map(|v| p(*v)).collect();
                format!("polygon({})", v.join(", "))
            }
            Self::Disc { centre, radius } => {
                format!("disc(centre={}, radius={radius})", p(*centre))
            }
            Self::Sector {
                centre,
                radius,
                theta0,
                theta1,
            } => format!(
                "sector(centre={}, radius={radius}, theta0={theta0}, theta1={theta1})",
                p(*centre)
            ),
            Self::Random(r) => r.describe(),
        }
    }
}

/// The manufactured solution of a problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SolutionSpec {
    /// The Taylor–Green pressure of the paper's Section 3.
    TaylorGreen {
        /// Density ρ.
        rho: f64,
        /// Kinematic viscosity ν.
        nu: f64,
        /// Time t.
        t: f64,
    },
    /// A closed-form `p(x, y)`.
    Expression {
        /// The formula, in exmex syntax.
        text: String,
    },
}

impl Default for SolutionSpec {
    fn default() -> Self {
        let tg = TaylorGreen::default();
        Self::TaylorGreen {
            rho: tg.rho,
            nu: tg.nu,
            t: tg.t,
        }
    }
}

impl SolutionSpec {
    /// Builds the exact solution.
    pub fn build(&self) -> Result<Arc<dyn ExactSolution>, Error> {
        Ok(match self {
            Self::TaylorGreen { rho, nu, t } => Arc::new(TaylorGreen {
                rho: *rho,
                nu: *nu,
                t: *t,
            }),
            Self::Expression { text } => Arc::new(Expression::parse(text)?),
        })
    }

    /// A compact description, for tables.
    pub fn describe(&self) -> String {
        match self {
            Self::TaylorGreen { rho, nu, t } => format!("taylor-green(rho={rho}, nu={nu}, t={t})"),
            Self::Expression { text } => format!("p = {text}"),
        }
    }
}

/// One problem: a shape, an exact solution and the boundary conditions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemSpec {
    /// Name, as written in the manifest.
    pub name: String,
    /// The domain.
    pub shape: ShapeSpec,
    /// The exact solution.
    pub solution: SolutionSpec,
    /// One condition for every piece, or one per piece in the order the shape lists its
    /// pieces ([`ShapeSpec::piece_names`]), whichever way round the shape runs.
    pub bc: Vec<ConditionKind>,
}

impl ProblemSpec {
    /// Builds the problem.
    pub fn build(&self) -> Result<Problem, Error> {
        Problem::new(
            self.shape.domain()?,
            self.solution.build()?,
            self.bc.clone(),
        )
    }

    /// The conditions as text: `neumann` or `dirichlet` when one is given for every piece,
    /// otherwise `piece: condition` per piece in the order given, separated by `; `, with the
    /// pieces named as in [`ShapeSpec::piece_names`] (such as
    /// `(0, 0)→(1, 0): dirichlet; (1, 0)→(1, 1): neumann; …`).
    pub fn describe_bc(&self) -> String {
        let name = |c: &ConditionKind| match c {
            ConditionKind::Neumann => "neumann",
            ConditionKind::Dirichlet => "dirichlet",
        };
        if let [only] = self.bc.as_slice() {
            return name(only).to_string();
        }
        let pieces = self.shape.piece_names();
        let entries: Vec<String> = self
            .bc
            .iter()
            .enumerate()
            .map(|(i, c)| match pieces.get(i) {
                Some(piece) => format!("{piece}: {}", name(c)),
                None => format!("piece {i}: {}", name(c)),
            })
            .collect();
        entries.join("; ")
    }
}

/// The lattice resolution of a case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Resolution {
    /// `n` lattice nodes across the domain's width: `dr = width / (n − 1)`.
    Nodes(usize),
    /// The spacing itself.
    Spacing(f64),
}

impl Resolution {
    /// The lattice spacing on `domain`.
    pub fn spacing(&self, domain: &Domain) -> Result<f64, Error> {
        match *self {
            Self::Nodes(n) => Particles::spacing_for_nodes(domain, n),
            Self::Spacing(dr) => Ok(dr),
        }
    }

    /// The node count, if the resolution was given as one.
    pub fn nodes(&self) -> Option<usize> {
        match *self {
            Self::Nodes(n) => Some(n),
            Self::Spacing(_) => None,
        }
    }
}

/// How the fluid particles are laid, apart from the resolution and the seed.
///
/// The layout and the offset are left out of the serialized form when they hold their
/// defaults, so that the canonical form (and the case id) of a case that does not use them is
/// what it was before they existed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParticleSpec {
    /// Support radius in units of `dr`: `r_e = re_factor · dr` (paper: 2.1).
    pub re_factor: f64,
    /// Perturbation radius in units of `dr` (paper Section 3.2: 0.1).
    pub noise: f64,
    /// Lattice sites closer than `clearance · dr` to the boundary get no particle.
    pub clearance: f64,
    /// Where the lattice sites sit (default vertex-centred: on the bounding box's walls).
    #[serde(default, skip_serializing_if = "is_default_layout")]
    pub layout: Layout,
    /// Shift of the lattice in units of `dr` (default none).
    #[serde(default, skip_serializing_if = "is_zero_offset")]
    pub offset: [f64; 2],
}

fn is_default_layout(l: &Layout) -> bool {
    *l == Layout::default()
}

/// Only `+0.0` counts as no offset: a `-0.0` written in a manifest is kept, since it is
/// another input even if it lays the same lattice.
fn is_zero_offset(o: &[f64; 2]) -> bool {
    o.iter().all(|f| f.to_bits() == 0)
}

impl Default for ParticleSpec {
    fn default() -> Self {
        Self {
            re_factor: 2.1,
            noise: 0.0,
            clearance: 0.5,
            layout: Layout::default(),
            offset: [0.0, 0.0],
        }
    }
}

impl ParticleSpec {
    /// The layout and the offset as text: `vertex-centred`, or with a non-zero offset
    /// `cell-centred+(0.25,0.5)`, for tables.
    pub fn describe_lattice(&self) -> String {
        if is_zero_offset(&self.offset) {
            self.layout.as_str().to_string()
        } else {
            format!(
                "{}+({},{})",
                self.layout.as_str(),
                self.offset[0],
                self.offset[1]
            )
        }
    }
}

/// A boundary treatment paired with an interior scheme, with their parameter tables as given.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodSpec {
    /// Registered name of the boundary treatment.
    pub boundary: String,
    /// Registered name of the interior scheme.
    pub interior: String,
    /// Parameters of the boundary treatment (empty: all defaults).
    pub boundary_params: toml::Table,
    /// Parameters of the interior scheme (empty: all defaults).
    pub interior_params: toml::Table,
    /// Label for tables; defaults to `interior-boundary` (such as `mps-lrbp`).
    pub label: String,
    /// The linear solver (default: sparse LU).
    pub solver: bcbench_core::Solver,
}

impl MethodSpec {
    /// A pair with default parameters and the default label.
    pub fn new(boundary: &str, interior: &str) -> Self {
        Self {
            boundary: boundary.to_string(),
            interior: interior.to_string(),
            boundary_params: toml::Table::new(),
            interior_params: toml::Table::new(),
            label: format!("{interior}-{boundary}"),
            solver: bcbench_core::Solver::Lu,
        }
    }
}

/// One case: everything needed to run one method on one problem at one resolution and seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Name of the experiment the case belongs to.
    pub experiment: String,
    /// The problem.
    pub problem: Arc<ProblemSpec>,
    /// The resolution.
    pub resolution: Resolution,
    /// The particle layout.
    pub particles: ParticleSpec,
    /// Seed of the particle perturbation.
    pub seed: u64,
    /// The method pair.
    pub method: Arc<MethodSpec>,
    /// How many times the experiment runs this case (`[experiment] repeats`; 1 for most).
    pub repeats: u32,
    /// Which of those runs this is, from 0. With more than one repeat it is part of the
    /// canonical form, so that every repeat is a case of its own (its own id, series and cache
    /// entry) whose record differs from the others' only in its timings.
    pub repeat: u32,
}

impl Case {
    /// The inputs that determine the case's numbers, as canonical JSON: the problem (without
    /// its name), the resolution (unless `with_resolution` is false, which identifies the
    /// convergence series), the particle spec, the seed, the method names and their resolved
    /// parameters, the solver unless it is the default LU (so the ids of LU cases stay those
    /// of before the solver choice), and the harness version. Labels and the experiment name
    /// are cosmetic and left out.
    pub fn canonical(
        &self,
        boundary_params: &serde_json::Value,
        interior_params: &serde_json::Value,
        with_resolution: bool,
    ) -> String {
        let mut v = serde_json::json!({
            "version": env!("CARGO_PKG_VERSION"),
            "shape": self.problem.shape,
            "solution": self.problem.solution,
            "bc": self.problem.bc,
            "particles": self.particles,
            "seed": self.seed,
            "boundary": self.method.boundary,
            "boundary_params": boundary_params,
            "interior": self.method.interior,
            "interior_params": interior_params,
        });
        if self.method.solver != bcbench_core::Solver::Lu {
            v["solver"] = serde_json::to_value(self.method.solver).unwrap_or_default();
        }
        if with_resolution {
            v["resolution"] = serde_json::to_value(self.resolution).unwrap_or_default();
        }
        if self.repeats > 1 {
            v["repeat"] = self.repeat.into();
        }
        v.to_string()
    }
}

/// A short hex digest (64 bits of SHA-256) of `text`.
pub fn digest(text: &str) -> String {
    use sha2::Digest as _;
    let hash = sha2::Sha256::digest(text.as_bytes());
    hash.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case() -> Case {
        Case {
            experiment: "e".into(),
            problem: Arc::new(ProblemSpec {
                name: "box".into(),
                shape: ShapeSpec::Rectangle {
                    x0: 0.0,
                    y0: 0.0,
                    x1: 1.0,
                    y1: 1.0,
                },
                solution: SolutionSpec::default(),
                bc: vec![ConditionKind::Neumann],
            }),
            resolution: Resolution::Nodes(11),
            particles: ParticleSpec::default(),
            seed: 0,
            method: Arc::new(MethodSpec::new("vpm", "mps")),
            repeats: 1,
            repeat: 0,
        }
    }

    #[test]
    fn canonical_form_ignores_cosmetics_and_tracks_inputs() {
        let p = serde_json::json!({});
        let a = case();
        let mut b = case();
        b.experiment = "other".into();
        Arc::make_mut(&mut b.problem).name = "renamed".into();
        Arc::make_mut(&mut b.method).label = "X".into();
        assert_eq!(a.canonical(&p, &p, true), b.canonical(&p, &p, true));
        b.resolution = Resolution::Nodes(21);
        assert_ne!(a.canonical(&p, &p, true), b.canonical(&p, &p, true));
        assert_eq!(a.canonical(&p, &p, false), b.canonical(&p, &p, false));
        let q = serde_json::json!({ "alpha": 1.0 });
        assert_ne!(a.canonical(&p, &p, true), a.canonical(&q, &p, true));
    }

    #[test]
    fn default_layout_and_offset_leave_the_canonical_form_unchanged() {
        let p = serde_json::json!({});
        let a = case();
        let text = a.canonical(&p, &p, true);
        assert!(
            !text.contains("layout") && !text.contains("offset"),
            "{text}"
        );
        assert_eq!(
            serde_json::to_value(a.particles).unwrap(),
            serde_json::json!({ "re_factor": 2.1, "noise": 0.0, "clearance": 0.5 })
        );
        let mut b = case();
        b.particles.layout = Layout::CellCentred;
        assert_ne!(text, b.canonical(&p, &p, true));
        let mut c = case();
        c.particles.offset = [0.25, 0.0];
        let text_c = c.canonical(&p, &p, true);
        assert!(text_c.contains("\"offset\":[0.25,0.0]"), "{text_c}");
        assert_eq!(c.particles.describe_lattice(), "vertex-centred+(0.25,0)");
        let back: ParticleSpec =
            serde_json::from_value(serde_json::to_value(c.particles).unwrap()).unwrap();
        assert_eq!(back, c.particles);
    }

    #[test]
    fn digest_is_stable_hex() {
        // First 8 bytes of SHA-256("abc").
        assert_eq!(digest("abc"), "ba7816bf8f01cfea");
    }

    #[test]
    fn per_piece_conditions_name_their_edges_in_the_order_listed() {
        use ConditionKind::{Dirichlet as D, Neumann as N};
        // Clockwise: the last edge, (1, 0) → (0, 0), is the bottom.
        let p = ProblemSpec {
            name: "cw".into(),
            shape: ShapeSpec::Polygon {
                vertices: vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]],
            },
            solution: SolutionSpec::default(),
            bc: vec![N, N, N, D],
        };
        assert_eq!(
            p.describe_bc(),
            "(0, 0)→(0, 1): neumann; (0, 1)→(1, 1): neumann; (1, 1)→(1, 0): neumann; \
             (1, 0)→(0, 0): dirichlet"
        );
        let problem = p.build().unwrap();
        let bottom = problem
            .domain
            .pieces()
            .iter()
            .position(|q| q.start().y == 0.0 && q.end().y == 0.0)
            .unwrap();
        assert_eq!(problem.condition(bottom), D);
        assert_eq!(case().problem.describe_bc(), "neumann");
    }

    #[test]
    fn descriptions_keep_full_precision() {
        let s = ShapeSpec::Rectangle {
            x0: 0.0,
            y0: 0.0,
            x1: std::f64::consts::TAU,
            y1: 1.0,
        };
        assert!(s.describe().contains("6.283185307179586"));
        assert_eq!(s.kind(), "rectangle");
    }
}

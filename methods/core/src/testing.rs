//! The test kit of the plugin crates (cargo feature `testing`; the core's own unit tests use
//! it too).
//!
//! A plugin crate enables it for its tests, examples and benches only:
//!
//! ```toml
//! [dev-dependencies]
//! bcbench-core = { workspace = true, features = ["testing"] }
//! ```
//!
//! - polynomial exact solutions: [`Quadratic`] and [`Cubic`], with seeded random
//!   coefficients;
//! - the paper's shapes ([`paper_box`], [`paper_triangle`], [`paper_quarter_disc`]), the
//!   conformance battery's notched pentagon ([`notched_pentagon`]) and an L-shape with one
//!   reflex corner ([`l_shape`]);
//! - [`Case`]: one case in one call, solved by [`crate::pipeline::run`] exactly as the
//!   harness solves it, and [`Series`], a refinement study of one case;
//! - [`assert_order!`](crate::assert_order): a two-sided band on the global order of
//!   convergence ([`crate::global_order`]);
//! - [`WallStudy`]: a wall treatment against several interior schemes on the paper's grids,
//!   with order bands per shape, and [`check_params`] for a plugin's parameter checks;
//! - neighbourhoods for stencil tests ([`lattice_where`], [`perturbed_offsets`], [`in_disc`]) and
//!   [`check_quadratic_exactness`] and [`check_taylor_refusals`] for least-squares Laplacians;
//! - for property tests, [`proptest_config`] and the strategy [`exactness_cases`].

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};
use std::ops::RangeInclusive;
use std::sync::Arc;

use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};

use crate::{
    BoundaryPlugin, ConditionKind, Discretisation, Domain, Error, ErrorNorms, ExactSolution,
    Expression, InteriorPlugin, InteriorScheme, LatticeSpec, Layout, Particles, Plugin, Problem,
    SchemeContext, Setup, SplitMix64, StencilError, TaylorGreen, Vec2, global_order, pipeline,
    shapes,
};

/// The paper's support radius in units of `dr` (Sun et al. 2023, Section 3): `r_e = 2.1 dr`.
pub const RE_FACTOR: f64 = 2.1;

/// `p = a0 + a1 x + a2 y + a3 x² + a4 xy + a5 y²`: reproduced exactly by every part of a
/// second-order consistent scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadratic(pub [f64; 6]);

impl Quadratic {
    /// The six monomials `1, x, y, x², xy, y²`, one coefficient 1 each, in that order.
    pub fn monomials() -> [Self; 6] {
        std::array::from_fn(|k| Self(std::array::from_fn(|j| if j == k { 1.0 } else { 0.0 })))
    }

    /// Coefficients drawn uniformly from `[−1, 1)`, in order, from `rng`.
    pub fn random(rng: &mut SplitMix64) -> Self {
        Self(std::array::from_fn(|_| 2.0 * rng.next_f64() - 1.0))
    }

    /// `Σ_k |a_k| |m_k(x)|` over the monomials `m_k`: the size of the terms summed into
    /// `p(x)`, which bounds its round-off.
    pub fn magnitude(&self, x: Vec2) -> f64 {
        let m = [1.0, x.x, x.y, x.x * x.x, x.x * x.y, x.y * x.y];
        self.0.iter().zip(m).map(|(a, m)| (a * m).abs()).sum()
    }
}

impl ExactSolution for Quadratic {
    fn label(&self) -> String {
        format!("quadratic {:?}", self.0)
    }
    fn value(&self, x: Vec2) -> f64 {
        let [a0, a1, a2, a3, a4, a5] = self.0;
        a0 + a1 * x.x + a2 * x.y + a3 * x.x * x.x + a4 * x.x * x.y + a5 * x.y * x.y
    }
    fn gradient(&self, x: Vec2) -> Vec2 {
        let [_, a1, a2, a3, a4, a5] = self.0;
        Vec2::new(
            a1 + 2.0 * a3 * x.x + a4 * x.y,
            a2 + a4 * x.x + 2.0 * a5 * x.y,
        )
    }
    fn laplacian(&self, _: Vec2) -> f64 {
        2.0 * (self.0[3] + self.0[5])
    }
}

/// `p = a0 + a1 x + a2 y + a3 x² + a4 xy + a5 y² + a6 x³ + a7 x²y + a8 xy² + a9 y³`: the
/// lowest degree a second-order scheme does not reproduce, so its error shows the leading
/// truncation term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cubic(pub [f64; 10]);

impl Cubic {
    /// Coefficients drawn uniformly from `[−1, 1)`, in order, from `rng`.
    pub fn random(rng: &mut SplitMix64) -> Self {
        Self(std::array::from_fn(|_| 2.0 * rng.next_f64() - 1.0))
    }

    /// The quadratic part `a0 … a5`.
    pub fn quadratic(&self) -> Quadratic {
        Quadratic(std::array::from_fn(|k| self.0[k]))
    }
}

impl ExactSolution for Cubic {
    fn label(&self) -> String {
        format!("cubic {:?}", self.0)
    }
    fn value(&self, x: Vec2) -> f64 {
        let [.., a6, a7, a8, a9] = self.0;
        let (u, v) = (x.x, x.y);
        self.quadratic().value(x)
            + a6 * u * u * u
            + a7 * u * u * v
            + a8 * u * v * v
            + a9 * v * v * v
    }
    fn gradient(&self, x: Vec2) -> Vec2 {
        let [.., a6, a7, a8, a9] = self.0;
        let (u, v) = (x.x, x.y);
        self.quadratic().gradient(x)
            + Vec2::new(
                3.0 * a6 * u * u + 2.0 * a7 * u * v + a8 * v * v,
                a7 * u * u + 2.0 * a8 * u * v + 3.0 * a9 * v * v,
            )
    }
    fn laplacian(&self, x: Vec2) -> f64 {
        let [.., a6, a7, a8, a9] = self.0;
        self.quadratic().laplacian(x) + (6.0 * a6 + 2.0 * a8) * x.x + (2.0 * a7 + 6.0 * a9) * x.y
    }
}

/// The paper's box `[0, 2π]²` (Section 3). Pieces: bottom, right, top, left.
pub fn paper_box() -> Domain {
    shapes::rectangle(0.0, 0.0, TAU, TAU).expect("the paper's box is valid")
}

/// The paper's triangle `(0, 0), (2π, 0), (0, 2π)` (Section 3.3).
pub fn paper_triangle() -> Domain {
    shapes::triangle(Vec2::zeros(), Vec2::new(TAU, 0.0), Vec2::new(0.0, TAU))
        .expect("the paper's triangle is valid")
}

/// The paper's quarter disc of centre 0 and radius 2π (Section 3.3). Pieces: the radius along
/// `x`, the arc, the radius along `y`.
pub fn paper_quarter_disc() -> Domain {
    shapes::sector(Vec2::zeros(), TAU, 0.0, FRAC_PI_2).expect("the paper's quarter disc is valid")
}

/// The paper's three shapes by name: `"box"`, `"triangle"`, `"quarter disc"`.
pub fn paper_shapes() -> [(&'static str, Domain); 3] {
    [
        ("box", paper_box()),
        ("triangle", paper_triangle()),
        ("quarter disc", paper_quarter_disc()),
    ]
}

/// Vertices of the conformance battery's pentagon, counter-clockwise: oblique edges that meet
/// the lattice at no special angle, and one concave vertex (the notch at `(π, 3.6)`), inside
/// the paper's square `[0, 2π]²`.
pub const NOTCHED_PENTAGON: [[f64; 2]; 5] =
    [[0.0, 0.0], [TAU, 0.8], [5.0, TAU], [PI, 3.6], [0.9, TAU]];

/// The conformance battery's pentagon ([`NOTCHED_PENTAGON`]).
pub fn notched_pentagon() -> Domain {
    let v = NOTCHED_PENTAGON.map(|[x, y]| Vec2::new(x, y));
    shapes::polygon(&v).expect("the notched pentagon is valid")
}

/// The vertices of the L-shape `[0, 2]² \ [1, 2]²`, counter-clockwise from the origin: one
/// reflex vertex, at `(1, 1)` (vertex 3).
pub const L_SHAPE: [(f64, f64); 6] = [
    (0.0, 0.0),
    (2.0, 0.0),
    (2.0, 1.0),
    (1.0, 1.0),
    (1.0, 2.0),
    (0.0, 2.0),
];

/// The L-shape `[0, 2a]² \ [a, 2a]²` of arm width `a` ([`L_SHAPE`] scaled by `a`).
///
/// # Panics
/// When `a` is not positive.
pub fn l_shape(a: f64) -> Domain {
    polygon(&L_SHAPE.map(|(x, y)| (a * x, a * y)))
}

/// The polygon through `vertices` (counter-clockwise `(x, y)` pairs).
///
/// # Panics
/// When the vertices do not make a valid simple polygon.
pub fn polygon(vertices: &[(f64, f64)]) -> Domain {
    let v: Vec<Vec2> = vertices.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    shapes::polygon(&v).unwrap_or_else(|e| panic!("invalid test polygon {vertices:?}: {e}"))
}

/// The isosceles triangle with its `degrees` corner at the origin, legs 2π long and its
/// bisector along the lattice diagonal (the corner study's and the conformance battery's
/// acute wedges): both walls are oblique to the lattice unless `degrees` is 90.
///
/// # Panics
/// When `degrees` is not in (0, 180).
pub fn diagonal_wedge(degrees: f64) -> Domain {
    let half = 0.5 * degrees.to_radians();
    let leg = |a: f64| (TAU * a.cos(), TAU * a.sin());
    polygon(&[(0.0, 0.0), leg(FRAC_PI_4 - half), leg(FRAC_PI_4 + half)])
}

/// How fine the lattice is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Grid {
    /// `n` lattice nodes across the domain's width ([`Particles::spacing_for_nodes`]).
    Nodes(usize),
    /// The spacing `dr` itself.
    Spacing(f64),
}

/// One case: a problem and how to lay its particles. Build it with [`Case::new`] and the
/// setters, then [`Case::run`] it with a treatment and a scheme.
#[derive(Debug, Clone)]
pub struct Case {
    /// The problem.
    pub problem: Problem,
    /// The lattice resolution. Default: 21 nodes across (the paper's coarsest grid).
    pub grid: Grid,
    /// Particle perturbation in units of `dr`. Default 0.
    pub noise: f64,
    /// Seed of the perturbation. Default 0.
    pub seed: u64,
    /// Wall clearance of the lattice in units of `dr`. Default 0.5, as
    /// [`LatticeSpec::regular`].
    pub clearance: f64,
    /// Support radius in units of `dr`. Default [`RE_FACTOR`].
    pub re_factor: f64,
    /// Where the lattice sites sit. Default [`Layout::VertexCentred`].
    pub layout: Layout,
    /// Shift of the lattice in units of `dr`. Default `[0, 0]`.
    pub offset: [f64; 2],
}

impl Case {
    /// The problem on `domain` with the exact solution `solution` and one condition per piece
    /// (or one for all), on the regular lattice of 21 nodes across.
    ///
    /// # Panics
    /// If the number of conditions fits neither 1 nor the number of pieces.
    pub fn new(
        domain: Domain,
        solution: Arc<dyn ExactSolution>,
        conditions: &[ConditionKind],
    ) -> Self {
        let problem = Problem::new(domain, solution, conditions.to_vec())
            .unwrap_or_else(|e| panic!("invalid test problem: {e}"));
        let regular = LatticeSpec::regular(1.0);
        Self {
            problem,
            grid: Grid::Nodes(21),
            noise: regular.noise,
            seed: regular.seed,
            clearance: regular.clearance,
            re_factor: RE_FACTOR,
            layout: regular.layout,
            offset: regular.offset,
        }
    }

    /// With `n` lattice nodes across the width.
    pub fn nodes(self, n: usize) -> Self {
        Self {
            grid: Grid::Nodes(n),
            ..self
        }
    }

    /// With the spacing `dr`.
    pub fn spacing(self, dr: f64) -> Self {
        Self {
            grid: Grid::Spacing(dr),
            ..self
        }
    }

    /// With particles perturbed by up to `noise · dr`, seeded by `seed`.
    pub fn noise(self, noise: f64, seed: u64) -> Self {
        Self {
            noise,
            seed,
            ..self
        }
    }

    /// With the wall clearance `clearance · dr`.
    pub fn clearance(self, clearance: f64) -> Self {
        Self { clearance, ..self }
    }

    /// With the support radius `re_factor · dr`.
    pub fn re_factor(self, re_factor: f64) -> Self {
        Self { re_factor, ..self }
    }

    /// With the lattice layout `layout`.
    pub fn layout(self, layout: Layout) -> Self {
        Self { layout, ..self }
    }

    /// With the lattice shifted by `offset · dr`.
    pub fn offset(self, offset: [f64; 2]) -> Self {
        Self { offset, ..self }
    }

    /// The spacing `dr`.
    ///
    /// # Panics
    /// If [`Grid::Nodes`] holds fewer than 3 nodes.
    pub fn dr(&self) -> f64 {
        match self.grid {
            Grid::Nodes(n) => Particles::spacing_for_nodes(&self.problem.domain, n)
                .unwrap_or_else(|e| panic!("invalid test grid: {e}")),
            Grid::Spacing(dr) => dr,
        }
    }

    /// The lattice of the case.
    pub fn lattice(&self) -> LatticeSpec {
        LatticeSpec {
            dr: self.dr(),
            clearance: self.clearance,
            noise: self.noise,
            seed: self.seed,
            layout: self.layout,
            offset: self.offset,
        }
    }

    /// Spacing and support radius.
    pub fn ctx(&self) -> SchemeContext {
        let dr = self.dr();
        SchemeContext {
            dr,
            re: self.re_factor * dr,
        }
    }

    /// The fluid particles.
    pub fn particles(&self) -> Result<Particles, Error> {
        Particles::lattice(&self.problem.domain, self.lattice())
    }

    /// The particles and what `boundary` makes of them, with no capability check: for
    /// testing what a treatment does, or refuses, when it is called directly.
    pub fn discretise<B: BoundaryPlugin>(
        &self,
        boundary: &B,
        interior: &dyn InteriorScheme,
    ) -> Result<(Particles, Discretisation), Error> {
        let particles = self.particles()?;
        let ctx = self.ctx();
        let stencil = interior.prepare(&ctx)?;
        let setup = Setup {
            problem: &self.problem,
            particles: &particles,
            interior: &*stencil,
            ctx,
        };
        let disc = boundary.discretise(&setup)?;
        Ok((particles, disc))
    }

    /// Solves the case as the harness does: an [`Error::Unsupported`] if the problem needs a
    /// capability `boundary` does not declare, else [`pipeline::run`].
    pub fn run<B: BoundaryPlugin>(
        &self,
        boundary: &B,
        interior: &dyn InteriorScheme,
    ) -> Result<Outcome, Error> {
        let ctx = self.ctx();
        let missing = boundary
            .capabilities()
            .missing_for(&self.problem, self.noise, ctx.dr);
        if !missing.is_empty() {
            return Err(Error::Unsupported {
                treatment: B::INFO.name.into(),
                message: format!("does not declare {}", missing.join(", ")),
            });
        }
        let case = pipeline::run(&self.problem, self.lattice(), ctx.re, boundary, interior)?;
        let ev = &case.evaluation;
        Ok(Outcome {
            grid: self.grid,
            dr: ctx.dr,
            l2: ev.fluid.l2,
            linf: ev.fluid.linf,
            boundary: ev.boundary,
            multiplier: case.report.multiplier,
            unknowns: case.report.unknowns,
            case,
        })
    }
}

/// What one [`Case`] measured.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The resolution it ran at.
    pub grid: Grid,
    /// Its spacing.
    pub dr: f64,
    /// Relative L2 error over the fluid particles (Eq. 29).
    pub l2: f64,
    /// Relative L∞ error over the fluid particles (Eq. 30).
    pub linf: f64,
    /// Relative errors over the boundary probes, if the treatment has any.
    pub boundary: Option<ErrorNorms>,
    /// The multiplier of the pure-Neumann border.
    pub multiplier: Option<f64>,
    /// Number of unknowns (the border excluded).
    pub unknowns: usize,
    /// Everything the pipeline produced.
    pub case: pipeline::Outcome,
}

impl Outcome {
    /// Relative L2 error over the boundary probes; NaN without probes.
    pub fn boundary_l2(&self) -> f64 {
        self.boundary.map_or(f64::NAN, |b| b.l2)
    }

    /// Relative L∞ error over the boundary probes; NaN without probes.
    pub fn boundary_linf(&self) -> f64 {
        self.boundary.map_or(f64::NAN, |b| b.linf)
    }

    /// The diagnostics: the node counts, then the treatment's own.
    pub fn diagnostics(&self) -> &[(String, f64)] {
        &self.case.diagnostics
    }

    /// The diagnostic named `name`.
    pub fn diagnostic(&self, name: &str) -> Option<f64> {
        self.diagnostics()
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| *v)
    }
}

/// A refinement study: one case on several grids.
#[derive(Debug, Clone)]
pub struct Series {
    /// What is studied, for messages.
    pub label: String,
    /// One outcome per grid, coarse to fine.
    pub rows: Vec<Outcome>,
}

impl Series {
    /// Runs `case` at every `n` of `nodes` and prints the table (shown with `--nocapture`).
    ///
    /// # Panics
    /// If a case fails, naming the label and the grid.
    pub fn run<B: BoundaryPlugin>(
        label: impl Into<String>,
        case: &Case,
        nodes: &[usize],
        boundary: &B,
        interior: &dyn InteriorScheme,
    ) -> Self {
        let label = label.into();
        let rows = nodes
            .iter()
            .map(|&n| {
                case.clone()
                    .nodes(n)
                    .run(boundary, interior)
                    .unwrap_or_else(|e| panic!("{label}, n = {n}: {e}"))
            })
            .collect();
        let s = Self { label, rows };
        s.print();
        s
    }

    /// The spacings.
    pub fn dr(&self) -> Vec<f64> {
        self.column(|o| o.dr)
    }

    /// The fluid L2 errors.
    pub fn l2(&self) -> Vec<f64> {
        self.column(|o| o.l2)
    }

    /// The fluid L∞ errors.
    pub fn linf(&self) -> Vec<f64> {
        self.column(|o| o.linf)
    }

    /// The boundary L2 errors (NaN without probes).
    pub fn boundary_l2(&self) -> Vec<f64> {
        self.column(Outcome::boundary_l2)
    }

    /// One value per grid.
    pub fn column(&self, pick: impl Fn(&Outcome) -> f64) -> Vec<f64> {
        self.rows.iter().map(pick).collect()
    }

    /// The global order ([`global_order`]) of `pick`; NaN when undefined.
    pub fn order(&self, pick: impl Fn(&Outcome) -> f64) -> f64 {
        global_order(&self.dr(), &self.column(pick)).unwrap_or(f64::NAN)
    }

    /// Whether every refinement lowered the L2 error.
    pub fn l2_decreases(&self) -> bool {
        self.rows.windows(2).all(|w| w[1].l2 < w[0].l2)
    }

    /// Prints the errors and the orders between successive grids.
    pub fn print(&self) {
        println!("{}", self.label);
        println!(
            "{:>9} {:>12} {:>12} {:>12} {:>7} {:>7}",
            "grid", "L2", "Linf", "bnd L2", "o(L2)", "o(Linf)"
        );
        for (k, o) in self.rows.iter().enumerate() {
            let grid = match o.grid {
                Grid::Nodes(n) => n.to_string(),
                Grid::Spacing(dr) => format!("{dr:.3e}"),
            };
            let (ol2, oinf) = match k.checked_sub(1).map(|j| &self.rows[j]) {
                None => (String::new(), String::new()),
                Some(p) => {
                    let r = (p.dr / o.dr).ln();
                    (
                        format!("{:.3}", (p.l2 / o.l2).ln() / r),
                        format!("{:.3}", (p.linf / o.linf).ln() / r),
                    )
                }
            };
            println!(
                "{grid:>9} {:>12.4e} {:>12.4e} {:>12.4e} {ol2:>7} {oinf:>7}",
                o.l2,
                o.linf,
                o.boundary_l2()
            );
        }
        println!(
            "global order: L2 {:.3}, Linf {:.3}, boundary L2 {:.3}",
            self.order(|o| o.l2),
            self.order(|o| o.linf),
            self.order(Outcome::boundary_l2)
        );
    }
}

/// The paper's three grids: 21, 41 and 81 nodes across (Section 3).
pub const PAPER_GRIDS: [usize; 3] = [21, 41, 81];

/// `exp(x/3) sin(y/2) + x²/7`: smooth, with non-zero normal derivative on every wall of the
/// paper's shapes.
pub fn exp_sin() -> Arc<dyn ExactSolution> {
    Arc::new(Expression::parse("exp(x/3)*sin(y/2) + x^2/7").expect("a valid expression"))
}

/// The Taylor–Green field of [`TaylorGreen::default`].
pub fn taylor_green() -> Arc<dyn ExactSolution> {
    Arc::new(TaylorGreen::default())
}

/// The plugin `P` with its default parameters.
///
/// # Panics
/// If the defaults are refused.
pub fn with_defaults<P: Plugin>() -> P {
    P::from_params(P::Params::default())
        .unwrap_or_else(|e| panic!("{}: default parameters refused: {e}", P::INFO.name))
}

/// A plugin's parameter checks: `{}` parses to the defaults, the key `unknown` is refused, and
/// each of `bad` is an [`Error::Parameter`] from `from_params`.
///
/// # Panics
/// If any of these fails.
#[track_caller]
pub fn check_params<P: Plugin>(unknown: &str, bad: impl IntoIterator<Item = P::Params>)
where
    P::Params: PartialEq,
{
    let parsed: P::Params = serde_json::from_str("{}").expect("{} parses to the defaults");
    assert_eq!(parsed, P::Params::default());
    let json = format!("{{\"{unknown}\": 1.0}}");
    assert!(
        serde_json::from_str::<P::Params>(&json).is_err(),
        "{json} was accepted"
    );
    for p in bad {
        let shown = format!("{p:?}");
        match P::from_params(p) {
            Err(Error::Parameter { .. }) => {}
            Err(e) => panic!("{shown}: {e}, not a parameter error"),
            Ok(_) => panic!("{shown} was accepted"),
        }
    }
}

/// Checks that `from_params` refuses each of `bad` with an [`Error::Parameter`] naming the
/// parameter given with it.
///
/// # Panics
/// If one is accepted, or refused for another reason or under another name.
#[track_caller]
pub fn check_param_names<P: Plugin>(bad: impl IntoIterator<Item = (P::Params, &'static str)>) {
    for (p, name) in bad {
        let shown = format!("{p:?}");
        match P::from_params(p) {
            Err(Error::Parameter { name: got, .. }) => assert_eq!(got, name, "{shown}"),
            Err(e) => panic!("{shown}: {e}, not a parameter error"),
            Ok(_) => panic!("{shown} was accepted"),
        }
    }
}

/// A wall treatment against several interior schemes, on the paper's grids by default: the
/// end-to-end study of a boundary plugin.
pub struct WallStudy<B> {
    /// The treatment.
    pub treatment: B,
    /// The interior schemes, by name.
    pub interiors: Vec<(&'static str, Box<dyn InteriorScheme>)>,
    /// The grids, in nodes across. Default [`PAPER_GRIDS`].
    pub grids: Vec<usize>,
}

impl<B: BoundaryPlugin> WallStudy<B> {
    /// `treatment` against `interiors` on [`PAPER_GRIDS`].
    pub fn new(treatment: B, interiors: Vec<(&'static str, Box<dyn InteriorScheme>)>) -> Self {
        Self {
            treatment,
            interiors,
            grids: PAPER_GRIDS.to_vec(),
        }
    }

    /// The treatment with its default parameters, with no interior scheme yet.
    pub fn defaults() -> Self {
        Self::new(with_defaults(), Vec::new())
    }

    /// With the interior scheme `I` at its default parameters, under its registered name.
    pub fn interior<I: InteriorPlugin>(mut self) -> Self {
        self.interiors
            .push((I::INFO.name, Box::new(with_defaults::<I>())));
        self
    }

    /// One [`Series`] per interior scheme of `case`, labelled `treatment/interior what`.
    pub fn series(&self, what: &str, case: &Case) -> Vec<Series> {
        self.interiors
            .iter()
            .map(|(name, scheme)| {
                Series::run(
                    format!("{}/{name} {what}", B::INFO.name),
                    case,
                    &self.grids,
                    &self.treatment,
                    scheme.as_ref(),
                )
            })
            .collect()
    }

    /// Asserts, on every shape and with every interior scheme, that the fluid L2 error of
    /// `solution` under `bc` on every wall converges at a global order inside `band`.
    ///
    /// # Panics
    /// If a case fails or an order lies outside the band, naming the shape and the scheme.
    #[track_caller]
    pub fn assert_l2_order<'s>(
        &self,
        shapes: impl IntoIterator<Item = (&'s str, Domain)>,
        (what, solution): (&str, Arc<dyn ExactSolution>),
        bc: ConditionKind,
        band: RangeInclusive<f64>,
    ) {
        for (shape, domain) in shapes {
            let case = Case::new(domain, solution.clone(), &[bc]);
            for s in self.series(&format!("{shape} {what} {bc:?}"), &case) {
                check_order(&s.dr(), &s.l2(), band.clone(), &s.label);
            }
        }
    }

    /// Taylor–Green with its (zero on the box and the triangle, non-zero on the arc) Neumann
    /// data on the paper's three shapes, for a treatment whose wall values are off by O(dr²)
    /// (the second-order remainder of a linear extrapolation): the interior stencils weigh
    /// that by 1/dr², an O(1) defect of the PPE in a layer of O(dr) width next to the wall, so
    /// the discrete flux is off by O(dr) and so is the solution. The band is first order: 0.8
    /// allows for pre-asymptotic grids, and anything above 1.3 would mean the boundary defect
    /// vanished, which it does not for this field (∂²p/∂n² ≠ 0 on the walls).
    #[track_caller]
    pub fn assert_taylor_green_neumann_first_order(&self) {
        self.assert_l2_order(
            paper_shapes(),
            ("Taylor–Green", taylor_green()),
            ConditionKind::Neumann,
            0.8..=1.3,
        );
    }

    /// Non-zero Neumann data ([`exp_sin`]) on every wall of the box and the triangle: the
    /// first-order argument of
    /// [`assert_taylor_green_neumann_first_order`](Self::assert_taylor_green_neumann_first_order),
    /// in the band `0.8..=1.4`.
    #[track_caller]
    pub fn assert_exp_sin_neumann_first_order(&self) {
        self.assert_l2_order(
            [("box", paper_box()), ("triangle", paper_triangle())],
            ("exp-sin", exp_sin()),
            ConditionKind::Neumann,
            0.8..=1.4,
        );
    }

    /// [`check_params`] of the treatment's plugin.
    #[track_caller]
    pub fn check_params(&self, unknown: &str, bad: impl IntoIterator<Item = B::Params>)
    where
        B::Params: PartialEq,
    {
        check_params::<B>(unknown, bad);
    }

    /// `case` solved with every interior scheme, by scheme name.
    ///
    /// # Panics
    /// If a case fails, naming the scheme.
    pub fn run_each(&self, case: &Case) -> Vec<(&'static str, Outcome)> {
        self.interiors
            .iter()
            .map(|(name, scheme)| {
                let out = case
                    .run(&self.treatment, scheme.as_ref())
                    .unwrap_or_else(|e| panic!("{}/{name}: {e}", B::INFO.name));
                (*name, out)
            })
            .collect()
    }
}

/// Defines the two Neumann convergence tests of a wall treatment whose wall values are off by
/// O(dr²), on the [`WallStudy`] that `$study` builds:
/// `taylor_green_neumann_converges_at_first_order_on_the_paper_shapes`
/// ([`WallStudy::assert_taylor_green_neumann_first_order`]) and
/// `non_zero_neumann_data_converge_at_first_order`
/// ([`WallStudy::assert_exp_sin_neumann_first_order`]). Invoke it at the top level of an
/// integration test file.
#[macro_export]
macro_rules! neumann_order_tests {
    ($study:expr) => {
        /// Taylor–Green Neumann data on the paper's three shapes converge at first order.
        #[test]
        fn taylor_green_neumann_converges_at_first_order_on_the_paper_shapes() {
            $study.assert_taylor_green_neumann_first_order();
        }

        /// Non-zero Neumann data on the box and the triangle converge at first order.
        #[test]
        fn non_zero_neumann_data_converge_at_first_order() {
            $study.assert_exp_sin_neumann_first_order();
        }
    };
}

/// Asserts that the global order of `err` against `dr` lies in `band`, and returns it. Use it
/// through [`assert_order!`](crate::assert_order).
///
/// # Panics
/// If the order is undefined or outside `band`, with `what` and the errors in the message.
#[track_caller]
pub fn check_order(dr: &[f64], err: &[f64], band: RangeInclusive<f64>, what: &str) -> f64 {
    let order = global_order(dr, err).unwrap_or(f64::NAN);
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:.4e}")).collect();
        items.join(", ")
    };
    assert!(
        band.contains(&order),
        "{what}: global order {order:.3} outside [{}, {}] (dr {}; errors {})",
        band.start(),
        band.end(),
        list(dr),
        list(err)
    );
    order
}

/// Asserts that the global order of convergence (least-squares slope of `log e` against
/// `log dr`, [`crate::global_order`]) lies in a band, and evaluates to it:
///
/// ```
/// use bcbench_core::assert_order;
///
/// let dr = [0.4, 0.2, 0.1];
/// let err: Vec<f64> = dr.iter().map(|h| 3.0 * h * h).collect();
/// let order = assert_order!(dr, err, 1.9..=2.1, "a power law, {}", "e = 3 dr²");
/// assert!((order - 2.0).abs() < 1e-12);
/// ```
///
/// With a [`Series`]: `assert_order!(s.dr(), s.l2(), 1.9..=2.2, "{} L2", s.label)`.
#[macro_export]
macro_rules! assert_order {
    ($dr:expr, $err:expr, $band:expr $(,)?) => {
        $crate::testing::check_order(&$dr, &$err, $band, "")
    };
    ($dr:expr, $err:expr, $band:expr, $($what:tt)+) => {
        $crate::testing::check_order(&$dr, &$err, $band, &format!($($what)+))
    };
}

/// A point uniformly distributed in the disc of radius `r` about the origin (two draws of
/// `rng`: the radius, then the angle).
pub fn in_disc(rng: &mut SplitMix64, r: f64) -> Vec2 {
    let rho = r * rng.next_f64().sqrt();
    let theta = TAU * rng.next_f64();
    Vec2::new(rho * theta.cos(), rho * theta.sin())
}

/// The perfect-lattice offsets within `ratio dr` kept by `keep`, in the order of
/// [`SchemeContext::lattice_offsets`], each moved by [`in_disc`] of radius `noise dr` drawn
/// from a [`SplitMix64`] seeded with `seed`.
pub fn perturbed_offsets(
    seed: u64,
    dr: f64,
    ratio: f64,
    noise: f64,
    keep: impl Fn(Vec2) -> bool,
) -> Vec<Vec2> {
    let mut rng = SplitMix64::new(seed);
    lattice_where(&SchemeContext { dr, re: ratio * dr }, keep)
        .into_iter()
        .map(|o| o + in_disc(&mut rng, noise * dr))
        .collect()
}

/// The offsets of [`SchemeContext::lattice_offsets`] kept by `keep`, in order: a half-lattice
/// beside a wall with `|o| o.y >= 0.0`.
pub fn lattice_where(ctx: &SchemeContext, keep: impl Fn(Vec2) -> bool) -> Vec<Vec2> {
    ctx.lattice_offsets()
        .into_iter()
        .filter(|o| keep(*o))
        .collect()
}

/// The configuration of the plugins' property tests: 256 cases drawn from the fixed seed
/// `seed` (so a run is reproducible), and no failure files written into the source tree.
pub fn proptest_config(seed: u64) -> ProptestConfig {
    proptest_cases(seed, 256)
}

/// [`proptest_config`] with `cases` cases instead of 256 (for properties whose cases are
/// expensive).
pub fn proptest_cases(seed: u64, cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// One case of the quadratic exactness property of an interior scheme: a quadratic, and a
/// perturbed lattice neighbourhood ([`perturbed_offsets`] of `seed` and `noise`) of spacing
/// `dr` about `centre`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactnessCase {
    /// The quadratic to reproduce.
    pub q: Quadratic,
    /// Perturbation seed.
    pub seed: u64,
    /// Perturbation radius in units of `dr`.
    pub noise: f64,
    /// Lattice spacing.
    pub dr: f64,
    /// Where the Laplacian is taken.
    pub centre: Vec2,
}

/// [`ExactnessCase`]s: coefficients in `[−1, 1)`, any seed, noise in `[0, 0.3)`, `dr` in
/// `[0.005, 1)`, the centre in `[0, 6.3)²` (a box of the paper's size).
pub fn exactness_cases() -> impl Strategy<Value = ExactnessCase> {
    (
        prop::array::uniform6(-1.0f64..1.0),
        any::<u64>(),
        0.0f64..0.3,
        0.005f64..1.0,
        (0.0f64..6.3, 0.0f64..6.3),
    )
        .prop_map(|(a, seed, noise, dr, (cx, cy))| ExactnessCase {
            q: Quadratic(a),
            seed,
            noise,
            dr,
            centre: Vec2::new(cx, cy),
        })
}

/// Checks that the Laplacian weights that `fit(nb, weights)` writes for the neighbours
/// `nb = centre + offsets` (returning the reciprocal condition number `rcond` of its fit)
/// reproduce `∇²q` of the quadratic `q` to round-off: `|Σ c_j (q_j − q_0) − ∇²q| <= 16 ε (1 + 1/rcond)
/// S`, with `rcond` the reciprocal condition number of the fit and `S` the size of what is
/// summed (the terms `|c_j| |q_j − q_0|` and the monomials entering each difference). The
/// forward error of a 5×5 least-squares solve is a modest multiple of `ε/rcond`; the factor 16
/// is a margin over the worst case measured for the least-squares schemes. The message of the
/// error says why the fit failed or by how much the check did.
pub fn check_quadratic_exactness(
    offsets: &[Vec2],
    centre: Vec2,
    q: &Quadratic,
    fit: impl FnOnce(&[Vec2], &mut Vec<f64>) -> Result<f64, StencilError>,
) -> Result<(), String> {
    let nb: Vec<Vec2> = offsets.iter().map(|o| centre + o).collect();
    let mut weights = Vec::new();
    let rcond = fit(&nb, &mut weights).map_err(|e| e.to_string())?;
    let f0 = q.value(centre);
    let got: f64 = weights
        .iter()
        .zip(&nb)
        .map(|(c, x)| c * (q.value(*x) - f0))
        .sum();
    let size: f64 = weights
        .iter()
        .zip(&nb)
        .map(|(c, x)| c.abs() * ((q.value(*x) - f0).abs() + q.magnitude(*x) + q.magnitude(centre)))
        .sum();
    let exact = q.laplacian(centre);
    let tol = 16.0 * f64::EPSILON * (1.0 + 1.0 / rcond) * size;
    if (got - exact).abs() <= tol {
        return Ok(());
    }
    Err(format!(
        "{got} vs {exact}, tolerance {tol}, rcond {rcond:e}, {} neighbours",
        nb.len()
    ))
}

/// The refusals of a five-unknown Taylor fit `fit(centre, neighbours, weights)` prepared with
/// `dr = 1`, `r_e = 2.1`: four neighbours (and a fifth beyond the support) are too few, eight
/// on a line (the x axis or a diagonal) are degenerate, and so is a neighbour at the centre;
/// each error names the centre.
///
/// # Panics
/// If a fit is accepted or refused for another reason.
#[track_caller]
pub fn check_taylor_refusals<T>(
    mut fit: impl FnMut(Vec2, &[Vec2], &mut Vec<f64>) -> Result<T, StencilError>,
) {
    let mut w = Vec::new();
    let mut refusal = |c: Vec2, nb: &[Vec2]| match fit(c, nb, &mut w) {
        Ok(_) => panic!("the fit at {c} with {} neighbours was accepted", nb.len()),
        Err(e) => e,
    };
    let c = Vec2::new(1.5, -0.25);
    let mut nb: Vec<Vec2> = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
        .iter()
        .map(|&(x, y)| c + Vec2::new(x, y))
        .collect();
    nb.push(c + Vec2::new(2.5, 0.0));
    let err = refusal(c, &nb);
    let too_few = matches!(
        err,
        StencilError::TooFewNeighbours {
            got: 4,
            needed: 5,
            ..
        }
    );
    assert!(too_few, "{err:?}");
    assert!(err.to_string().contains("(1.500000, -0.250000)"), "{err}");
    let c = Vec2::new(-3.0, 0.5);
    // Along the x axis the y columns vanish exactly; along a diagonal they cancel to round-off.
    for dir in [Vec2::new(1.0, 0.0), Vec2::new(0.6, 0.8)] {
        let line: Vec<Vec2> = [-2.0, -1.5, -1.0, -0.5, 0.5, 1.0, 1.5, 2.0]
            .iter()
            .map(|t| c + dir * *t)
            .collect();
        let err = refusal(c, &line);
        assert!(matches!(err, StencilError::Degenerate { .. }), "{err:?}");
        assert!(err.to_string().contains("(-3.000000, 0.500000)"), "{err}");
    }
    let c = Vec2::new(0.5, 0.5);
    let mut nb = perturbed_offsets(3, 1.0, 2.1, 0.0, |_| true);
    nb.iter_mut().for_each(|x| *x += c);
    nb.push(c);
    let err = refusal(c, &nb);
    assert!(err.to_string().contains("coincides"), "{err}");
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of `p` against its gradient and Laplacian: O(h²) truncation plus
    /// ε|p|/h² round-off in the Laplacian.
    fn fd_check(s: &dyn ExactSolution, x: Vec2) {
        let h = 1e-4;
        let (ex, ey) = (Vec2::new(h, 0.0), Vec2::new(0.0, h));
        let gx = (s.value(x + ex) - s.value(x - ex)) / (2.0 * h);
        let gy = (s.value(x + ey) - s.value(x - ey)) / (2.0 * h);
        let lap = (s.value(x + ex) + s.value(x - ex) + s.value(x + ey) + s.value(x - ey)
            - 4.0 * s.value(x))
            / (h * h);
        assert!((s.gradient(x) - Vec2::new(gx, gy)).norm() < 1e-6);
        assert!((s.laplacian(x) - lap).abs() < 1e-4, "{}", s.label());
    }

    #[test]
    fn polynomials_have_consistent_derivatives() {
        let mut rng = SplitMix64::new(3);
        for _ in 0..4 {
            let (q, c) = (Quadratic::random(&mut rng), Cubic::random(&mut rng));
            assert!(q.0.iter().chain(&c.0).all(|a| (-1.0..1.0).contains(a)));
            for x in [Vec2::new(0.3, -1.2), Vec2::new(2.0, 0.7)] {
                fd_check(&q, x);
                fd_check(&c, x);
                let padded = Cubic(std::array::from_fn(|k| if k < 6 { q.0[k] } else { 0.0 }));
                assert_eq!(padded.value(x), q.value(x));
                assert_eq!(padded.laplacian(x), q.laplacian(x));
            }
        }
        let same = Quadratic::random(&mut SplitMix64::new(9));
        assert_eq!(same, Quadratic::random(&mut SplitMix64::new(9)));
    }

    #[test]
    fn shapes_are_the_paper_ones() {
        use std::f64::consts::PI;
        assert!((paper_box().area() - TAU * TAU).abs() < 1e-12);
        assert!((paper_triangle().area() - TAU * TAU / 2.0).abs() < 1e-12);
        assert!((paper_quarter_disc().area() - PI * TAU * TAU / 4.0).abs() < 1e-12);
        let notches = notched_pentagon()
            .vertices()
            .iter()
            .filter(|v| v.interior_angle > PI)
            .count();
        assert_eq!(notches, 1);
        let l = l_shape(3.0);
        assert_eq!(l.area(), 27.0);
        assert!((l.vertices()[3].interior_angle - 1.5 * PI).abs() < 1e-12);
        assert_eq!(l.pieces()[3].start(), Vec2::new(3.0, 3.0));
    }

    #[test]
    fn case_defaults_follow_the_paper_and_the_lattice() {
        let case = Case::new(
            paper_box(),
            Arc::new(Quadratic([1.0; 6])),
            &[ConditionKind::Neumann],
        );
        assert_eq!(case.dr(), TAU / 20.0);
        assert_eq!(case.lattice(), LatticeSpec::regular(TAU / 20.0));
        assert_eq!(case.ctx().re, RE_FACTOR * case.dr());
        let case = case.spacing(0.5).noise(0.1, 4);
        assert_eq!(
            (case.dr(), case.lattice().noise, case.lattice().seed),
            (0.5, 0.1, 4)
        );
    }

    #[test]
    #[should_panic(expected = "outside [1.9, 2.1]")]
    fn an_order_outside_the_band_fails() {
        let dr = [0.4, 0.2, 0.1];
        let err: Vec<f64> = dr.iter().map(|h| h * h * h).collect();
        check_order(&dr, &err, 1.9..=2.1, "a cubic law");
    }
}

//! How a plugin describes itself to the harness's registry.

use std::ops::{Bound, RangeBounds};

use crate::{
    BoundaryTreatment, ConditionKind, Error, InteriorScheme, Layout, Piece, Problem, Sharpness,
    Tuning,
};

/// What the registry prints about a plugin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PluginInfo {
    /// Registered name, as written in manifests. Lower case, no spaces.
    pub name: &'static str,
    /// One-line description.
    pub summary: &'static str,
    /// Where the method comes from (a citation).
    pub reference: &'static str,
}

/// What a boundary treatment can handle, and where its authors place the fluid relative to
/// the wall. The harness skips (and reports) a case whose problem needs something the
/// treatment does not declare.
///
/// There is no default: [`Capabilities::all`] and [`Capabilities::convex`] take the natural
/// layout and its source, and the sharpest geometry the treatment supports ([`Sharpness`]:
/// [`Sharpness::ANY`] or measured limits with their reasons), so a treatment that does not
/// state where its method puts the fluid, or how sharp a domain it runs on, does not compile:
///
/// ```compile_fail
/// // No natural layout: the struct literal misses `natural_layout` and `layout_source`.
/// let c = bcbench_core::Capabilities {
///     neumann: true,
///     dirichlet: true,
///     curved: true,
///     concave_corners: true,
///     irregular_particles: true,
///     sharp: bcbench_core::Sharpness::ANY,
/// };
/// ```
///
/// ```compile_fail
/// // No inherited capabilities either: `capabilities` is a required method.
/// use bcbench_core::{BoundaryTreatment, Discretisation, Error, Setup};
/// struct Wall;
/// impl BoundaryTreatment for Wall {
///     fn discretise(&self, _: &Setup<'_>) -> Result<Discretisation, Error> {
///         Ok(Discretisation::default())
///     }
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capabilities {
    /// Neumann pieces.
    pub neumann: bool,
    /// Dirichlet pieces.
    pub dirichlet: bool,
    /// Curved (arc) pieces.
    pub curved: bool,
    /// Concave corners (interior angle above π).
    pub concave_corners: bool,
    /// Irregular (perturbed) fluid particles.
    pub irregular_particles: bool,
    /// The lattice layout the treatment's method is published with: where the conformance
    /// battery runs it. Every treatment must also run on the other layout (or decline a case
    /// with [`Error::Unsupported`]).
    pub natural_layout: Layout,
    /// Where the method's sources place the fluid relative to the wall (paper, figure or
    /// equation, and the example of the code that ships it), in one short line: what
    /// `bcbench methods` prints beside the layout.
    pub layout_source: &'static str,
    /// The sharpest corners and thinnest gaps the treatment runs on.
    pub sharp: Sharpness,
}

impl Capabilities {
    /// Every capability, on the natural layout `natural_layout` that `layout_source` cites,
    /// within the limits `sharp`.
    pub const fn all(
        natural_layout: Layout,
        layout_source: &'static str,
        sharp: Sharpness,
    ) -> Self {
        Self {
            neumann: true,
            dirichlet: true,
            curved: true,
            concave_corners: true,
            irregular_particles: true,
            natural_layout,
            layout_source,
            sharp,
        }
    }

    /// Every capability but concave corners: what a treatment declares whose mirror rules
    /// near a notch have not been measured.
    pub const fn convex(
        natural_layout: Layout,
        layout_source: &'static str,
        sharp: Sharpness,
    ) -> Self {
        Self {
            concave_corners: false,
            ..Self::all(natural_layout, layout_source, sharp)
        }
    }

    /// What `problem`, laid with particles of spacing `dr` perturbed by `noise · dr`, needs
    /// that these capabilities do not declare, as phrases for a message (`"curved pieces"`,
    /// `"corners of 15° (the sharpest supported is 20°: …)"`, …); empty when the case is
    /// supported.
    pub fn missing_for(&self, problem: &Problem, noise: f64, dr: f64) -> Vec<String> {
        let mut missing = self.missing_kinds(problem, noise);
        missing.extend(self.sharp.missing_for(&problem.domain, dr));
        missing
    }

    /// The kinds of pieces, corners and particles of [`Capabilities::missing_for`].
    fn missing_kinds(&self, problem: &Problem, noise: f64) -> Vec<String> {
        let mut missing: Vec<&'static str> = Vec::new();
        if !self.neumann && problem.conditions().contains(&ConditionKind::Neumann) {
            missing.push("Neumann pieces");
        }
        if !self.dirichlet && problem.has_dirichlet() {
            missing.push("Dirichlet pieces");
        }
        if !self.curved
            && problem
                .domain
                .pieces()
                .iter()
                .any(|p| matches!(p, Piece::Arc(_)))
        {
            missing.push("curved pieces");
        }
        // A straight junction has angle π exactly; the margin only absorbs round-off.
        let concave = problem
            .domain
            .vertices()
            .iter()
            .any(|v| v.interior_angle > std::f64::consts::PI + 1e-9);
        if !self.concave_corners && concave {
            missing.push("concave corners");
        }
        if !self.irregular_particles && noise > 0.0 {
            missing.push("irregular (perturbed) particles");
        }
        missing.into_iter().map(String::from).collect()
    }
}

/// Checks that the parameter `name` lies in `range` (of which `units` names the units, e.g.
/// `" (units of r_e)"`, or is empty): an [`Error::Parameter`] saying
/// `must lie in (0.5, 3] (units of r_e), got 4` otherwise. NaN lies in no range.
pub fn check_param(
    name: &str,
    value: f64,
    range: impl RangeBounds<f64>,
    units: &str,
) -> Result<(), Error> {
    if range.contains(&value) {
        return Ok(());
    }
    let lo = match range.start_bound() {
        Bound::Included(a) => format!("[{a}"),
        Bound::Excluded(a) => format!("({a}"),
        Bound::Unbounded => "(-inf".to_string(),
    };
    let hi = match range.end_bound() {
        Bound::Included(b) => format!("{b}]"),
        Bound::Excluded(b) => format!("{b})"),
        Bound::Unbounded => "inf)".to_string(),
    };
    Err(Error::Parameter {
        name: name.into(),
        message: format!("must lie in {lo}, {hi}{units}, got {value}"),
    })
}

/// Implements [`Plugin`] for a struct `{ params: P }` whose parameters check themselves
/// (`P::validate(&self) -> Result<(), Error>`): `from_params` validates, then keeps them.
/// Without `(P)`, for a unit struct without parameters (`Params = ()`). An optional last
/// entry `tuning: &TUNING` registers the [`Tuning`] declared beside `P` ([`Plugin::TUNING`]).
///
/// ```
/// # use bcbench_core::{BoundaryTreatment, Discretisation, Error, Setup};
/// #[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
/// pub struct WallParams {
///     pub depth: f64,
/// }
/// impl WallParams {
///     fn validate(&self) -> Result<(), Error> {
///         bcbench_core::check_param("depth", self.depth, 0.0..=1.0, "")
///     }
/// }
/// pub struct Wall {
///     params: WallParams,
/// }
/// bcbench_core::validated_plugin!(Wall(WallParams) {
///     name: "wall",
///     summary: "a wall",
///     reference: "none",
/// });
/// # impl BoundaryTreatment for Wall {
/// #     fn capabilities(&self) -> bcbench_core::Capabilities {
/// #         bcbench_core::Capabilities::all(
/// #             bcbench_core::Layout::VertexCentred,
/// #             "none",
/// #             bcbench_core::Sharpness::ANY,
/// #         )
/// #     }
/// #     fn discretise(&self, _: &Setup<'_>) -> Result<Discretisation, Error> {
/// #         Ok(Discretisation::default())
/// #     }
/// # }
/// use bcbench_core::Plugin;
/// assert_eq!(Wall::INFO.name, "wall");
/// assert!(Wall::from_params(WallParams { depth: 2.0 }).is_err());
/// ```
#[macro_export]
macro_rules! validated_plugin {
    ($ty:ident $(($params:ty))? {
        name: $name:expr,
        summary: $summary:expr,
        reference: $reference:expr
        $(, tuning: $tuning:expr)? $(,)?
    }) => {
        impl $crate::Plugin for $ty {
            const INFO: $crate::PluginInfo = $crate::PluginInfo {
                name: $name,
                summary: $summary,
                reference: $reference,
            };
            type Params = $crate::validated_plugin!(@params $($params)?);
            $(const TUNING: ::std::option::Option<&'static $crate::Tuning> = Some($tuning);)?

            fn from_params(params: Self::Params) -> ::std::result::Result<Self, $crate::Error> {
                $crate::validated_plugin!(@build params $($params)?)
            }
        }
    };
    (@params) => { () };
    (@params $params:ty) => { $params };
    (@build $p:ident) => {{
        let () = $p;
        Ok(Self)
    }};
    (@build $p:ident $params:ty) => {{
        $p.validate()?;
        Ok(Self { params: $p })
    }};
}

/// [`validated_plugin!`] for a boundary treatment, plus its [`BoundaryTreatment`] impl: the
/// declared `capabilities` and `discretise`, a closure `|treatment: &Self, setup| -> Result<
/// Discretisation, Error>` (the treatment is passed in, as `self` cannot be).
///
/// ```
/// # use bcbench_core::{Capabilities, Discretisation, Error, Layout, Sharpness};
/// #[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
/// pub struct WallParams {
///     pub depth: f64,
/// }
/// impl WallParams {
///     fn validate(&self) -> Result<(), Error> {
///         bcbench_core::check_param("depth", self.depth, 0.0..=1.0, "")
///     }
/// }
/// pub struct Wall {
///     params: WallParams,
/// }
/// bcbench_core::boundary_plugin!(Wall(WallParams) {
///     name: "wall",
///     summary: "a wall",
///     reference: "none",
///     capabilities: Capabilities::convex(
///         Layout::CellCentred,
///         "a wall half a spacing out",
///         Sharpness::ANY,
///     ),
///     discretise: |_wall: &Self, _setup| Ok(Discretisation::default()),
/// });
/// use bcbench_core::{BoundaryTreatment, Plugin};
/// let wall = Wall::from_params(WallParams::default()).unwrap();
/// assert_eq!(wall.capabilities().natural_layout, Layout::CellCentred);
/// assert!(!wall.capabilities().concave_corners);
/// assert!(Wall::from_params(WallParams { depth: 2.0 }).is_err());
/// ```
#[macro_export]
macro_rules! boundary_plugin {
    ($ty:ident $(($params:ty))? {
        name: $name:expr,
        summary: $summary:expr,
        reference: $reference:expr,
        $(tuning: $tuning:expr,)?
        capabilities: $capabilities:expr,
        discretise: $discretise:expr $(,)?
    }) => {
        $crate::validated_plugin!($ty $(($params))? {
            name: $name,
            summary: $summary,
            reference: $reference
            $(, tuning: $tuning)?
        });

        impl $crate::BoundaryTreatment for $ty {
            fn capabilities(&self) -> $crate::Capabilities {
                $capabilities
            }

            fn discretise(
                &self,
                setup: &$crate::Setup<'_>,
            ) -> ::std::result::Result<$crate::Discretisation, $crate::Error> {
                ($discretise)(self, setup)
            }
        }
    };
}

/// A plugin the registry can build from manifest parameters: a [`BoundaryTreatment`] (then
/// it is a [`BoundaryPlugin`]) or an [`InteriorScheme`] (an [`InteriorPlugin`]).
///
/// Implementors write the numerics trait, a [`PluginInfo`] constant, a `Params` struct
/// (serde, with `Default` and `#[serde(deny_unknown_fields)]`) and `from_params`. The
/// registered name is `INFO.name`.
pub trait Plugin: Sized + Send + Sync + 'static {
    /// Name, summary and reference.
    const INFO: PluginInfo;
    /// Tuning parameters; every field has a documented default.
    type Params: serde::de::DeserializeOwned + serde::Serialize + Default + std::fmt::Debug;
    /// Which parameters the tuning protocol searches (and over what range) and which the
    /// method's source fixes, declared beside `Params`; `None` for a plugin that is not
    /// tuned (an interior scheme keeps its published definition; a treatment without
    /// parameters has nothing to tune).
    const TUNING: Option<&'static Tuning> = None;
    /// Validates the parameters and builds the plugin.
    fn from_params(params: Self::Params) -> Result<Self, Error>;
}

/// A boundary treatment that is a [`Plugin`]; implemented for every such type.
pub trait BoundaryPlugin: Plugin + BoundaryTreatment {}

impl<T: Plugin + BoundaryTreatment> BoundaryPlugin for T {}

/// An interior scheme that is a [`Plugin`]; implemented for every such type.
pub trait InteriorPlugin: Plugin + InteriorScheme {}

impl<T: Plugin + InteriorScheme> InteriorPlugin for T {}

//! How a plugin describes itself to the harness's registry.

use crate::{BoundaryTreatment, ConditionKind, Error, InteriorScheme, Layout, Piece, Problem};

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

/// What a boundary treatment can handle. The harness skips (and reports) a case whose problem
/// needs something the treatment does not declare.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// The lattice layout the treatment is designed for: where the conformance battery runs
    /// it. Every treatment must also run on the other layout (or decline a case with
    /// [`Error::Unsupported`]). Default [`Layout::VertexCentred`].
    pub natural_layout: Layout,
}

impl Default for Capabilities {
    fn default() -> Self {
        Self {
            neumann: true,
            dirichlet: true,
            curved: true,
            concave_corners: true,
            irregular_particles: true,
            natural_layout: Layout::VertexCentred,
        }
    }
}

impl Capabilities {
    /// What `problem`, laid with particles perturbed by `noise · dr`, needs that these
    /// capabilities do not declare, as phrases for a message (`"curved pieces"`, …); empty
    /// when the case is supported.
    pub fn missing_for(&self, problem: &Problem, noise: f64) -> Vec<&'static str> {
        let mut missing = Vec::new();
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
        missing
    }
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
    /// Validates the parameters and builds the plugin.
    fn from_params(params: Self::Params) -> Result<Self, Error>;
}

/// A boundary treatment that is a [`Plugin`]; implemented for every such type.
pub trait BoundaryPlugin: Plugin + BoundaryTreatment {}

impl<T: Plugin + BoundaryTreatment> BoundaryPlugin for T {}

/// An interior scheme that is a [`Plugin`]; implemented for every such type.
pub trait InteriorPlugin: Plugin + InteriorScheme {}

impl<T: Plugin + InteriorScheme> InteriorPlugin for T {}

//! The registered boundary treatment `"lrbp"`.

use bcbench_core::{
    BoundaryTreatment, Capabilities, Discretisation, Error, Plugin, PluginInfo, Setup,
};

use crate::LrbpParams;

/// Local regular-distributed background particles. See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct Lrbp {
    params: LrbpParams,
}

impl Lrbp {
    /// The parameters in use.
    pub fn params(&self) -> &LrbpParams {
        &self.params
    }
}

impl Plugin for Lrbp {
    const INFO: PluginInfo = PluginInfo {
        name: "lrbp",
        summary: "local regular background particles closed by weak-form balances on Q2 cells",
        reference: "Sun et al., J. Mar. Sci. Eng. 11 (2023) 2183, Section 2",
    };
    type Params = LrbpParams;

    fn from_params(params: LrbpParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self { params })
    }
}

impl BoundaryTreatment for Lrbp {
    /// Neumann and Dirichlet pieces, curved pieces, concave corners (the balance regions
    /// are cut exactly, without assuming convexity) and perturbed particles.
    fn capabilities(&self) -> Capabilities {
        Capabilities {
            neumann: true,
            dirichlet: true,
            curved: true,
            concave_corners: true,
            irregular_particles: true,
            natural_layout: bcbench_core::Layout::VertexCentred,
        }
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        crate::closure::discretise(&self.params, setup)
    }
}

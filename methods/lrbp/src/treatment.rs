//! The registered boundary treatment `"lrbp"`.

use bcbench_core::Capabilities;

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

bcbench_core::boundary_plugin!(Lrbp(LrbpParams) {
    name: "lrbp",
    summary: "local regular background particles closed by weak-form balances on Q2 cells",
    reference: "Sun et al., J. Mar. Sci. Eng. 11 (2023) 2183, Section 2",
    // Neumann and Dirichlet pieces, curved pieces, concave corners (the balance regions
    // are cut exactly, without assuming convexity) and perturbed particles.
    capabilities: Capabilities::ALL,
    discretise: |lrbp: &Self, setup| crate::closure::discretise(&lrbp.params, setup),
});

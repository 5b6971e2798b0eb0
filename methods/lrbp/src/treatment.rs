//! The registered boundary treatment `"lrbp"`.

use bcbench_core::{Capabilities, Layout, Sharpness};

use crate::LrbpParams;

/// The sharpest corner LRBP runs on (README, "Sharp corners and thin gaps"): the training
/// triangles (`experiments/tuning/acute.toml`) run down to 8°, where the boundary probe at the
/// tip searches up to 13 lattice steps for its nearest D node (`d_search` allows 24).
const SHARPNESS: Sharpness = Sharpness::min_angle(
    8.0,
    "the sharpest training triangle (README, Sharp corners): below it the tip's boundary \
     probe may find no background D node within `d_search` steps",
);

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
    // Its natural layout is the paper's: background nodes on the box's walls, the first fluid
    // row a spacing inside (Figs. 4, 6 and 9).
    tuning: &crate::params::TUNING,
    capabilities: Capabilities::all(
        Layout::VertexCentred,
        "Sun et al. 2023, Figs. 4, 6, 9: background nodes on the walls, fluid from dr inside",
        SHARPNESS,
    ),
    discretise: |lrbp: &Self, setup| crate::closure::discretise(&lrbp.params, setup),
});

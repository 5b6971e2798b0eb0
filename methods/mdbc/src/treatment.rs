//! Boundary particles valued from their ghost nodes.

use bcbench_core::{Capabilities, Layout, Plugin, Sharpness};

use crate::MdbcParams;
use crate::interpolation::CorrectedSph;
use bcbench_wall_sites::{MirrorSites, mirror_sites};

/// The sharpest corner and the thinnest gap mDBC runs on (README, "Sharp corners and thin
/// gaps").
const SHARPNESS: Sharpness = Sharpness::min_angle(
    20.0,
    "a mirrored node near a tip of 15° or less has no fluid particle within the kernel \
     radius (declined on Neumann walls at 15°, 10° and 5°)",
)
.with_min_gap(
    4.0,
    "in a channel 2 spacings high the Neumann solve returns an error 5 to 7 times the \
     solution at the offset [0.25, 0.75] (conformance battery); 4 spacings solve (thin study)",
);

/// The modified dynamic boundary condition of English et al. (2022). See the crate
/// documentation.
#[derive(Debug, Clone, Default)]
pub struct Mdbc {
    params: MdbcParams,
}

bcbench_core::boundary_plugin!(Mdbc(MdbcParams) {
    name: "mdbc",
    summary: "boundary particles valued by corrected SPH at mirrored ghost nodes, plus the Neumann datum",
    reference: "English, Dominguez, Vacondio et al., Comp. Part. Mech. 9 (2022) 1-15, doi:10.1007/s40571-021-00403-3",
    // Concave corners are untested: the mirror rules and the dummy averages near a notch
    // have not been measured, so they are not declared.
    // The natural layout: the boundary interface half a spacing from the first fluid layer
    // (see the README, "Placement").
    tuning: &crate::params::TUNING,
    capabilities: Capabilities::convex(
        Layout::CellCentred,
        "English et al. 2022: interface dp/2 from the first fluid layer; DualSPHysics examples/flexstruc/01_DamBreak/CaseDambreak2D_FSI_mDBC_Def.xml",
        SHARPNESS,
    ),
    discretise: |mdbc: &Self, setup| {
        let p = &mdbc.params;
        let spec = MirrorSites::new(
            Self::INFO.name,
            "boundary",
            "boundary_particles",
            (p.support, p.min_rcond),
            p.plane,
            p.min_image,
        );
        mirror_sites(setup, &spec, &CorrectedSph)
    },
});

//! Fixed ghost particles valued at their mirror points.

use bcbench_core::{Capabilities, Layout, Plugin, Sharpness};

use crate::FixedGhostParams;
use crate::interpolation::Mls;
use bcbench_wall_sites::{MirrorSites, mirror_sites};

/// The sharpest corner and the thinnest gap the fixed ghosts run on (README, "Sharp corners
/// and thin gaps").
const SHARPNESS: Sharpness = Sharpness::min_angle(
    20.0,
    "a mirror point near a tip of 15° or less has no fluid particle within the kernel radius \
     (declined on Neumann walls at 15°, 10° and 5°)",
)
.with_min_gap(
    4.0,
    "in a channel 2 spacings high the Neumann solve returns an error 5 to 7 times the \
     solution at the offset [0.25, 0.75] (conformance battery); 4 spacings solve (thin study)",
);

/// The fixed ghost particles of Marrone et al. (2011). See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct FixedGhost {
    params: FixedGhostParams,
}

bcbench_core::boundary_plugin!(FixedGhost(FixedGhostParams) {
    name: "ghost",
    summary: "fixed ghost particles valued by MLS interpolation at their mirror points, plus the Neumann datum",
    reference: "Marrone, Antuono, Colagrossi, Colicchio, Le Touze & Graziani, Comput. Methods Appl. Mech. Engrg. 200 (2011) 1526-1542, doi:10.1016/j.cma.2010.12.016",
    // Concave corners are untested: the mirror rules and the dummy averages near a notch
    // have not been measured, so they are not declared.
    // The natural layout: the wall half a spacing from the first fluid and ghost layers (see
    // the README, "Placement").
    tuning: &crate::params::TUNING,
    capabilities: Capabilities::convex(
        Layout::CellCentred,
        "Marrone et al. 2011: ghosts mirror the fluid across the wall, half a spacing from the first fluid layer",
        SHARPNESS,
    ),
    discretise: |ghost: &Self, setup| {
        let p = &ghost.params;
        let spec = MirrorSites::new(
            Self::INFO.name,
            "ghost",
            "ghosts",
            (p.support, p.min_rcond),
            p.plane,
            p.min_image,
        );
        mirror_sites(setup, &spec, &Mls)
    },
});

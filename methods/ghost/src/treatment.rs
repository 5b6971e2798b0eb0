//! Fixed ghost particles valued at their mirror points.

use bcbench_core::{BoundaryTreatment, Capabilities, Discretisation, Error, Plugin, Setup};

use crate::FixedGhostParams;
use crate::interpolation::Mls;
use bcbench_wall_sites::{MirrorSites, mirror_sites};

/// The fixed ghost particles of Marrone et al. (2011). See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct FixedGhost {
    params: FixedGhostParams,
}

bcbench_core::validated_plugin!(FixedGhost(FixedGhostParams) {
    name: "ghost",
    summary: "fixed ghost particles valued by MLS interpolation at their mirror points, plus the Neumann datum",
    reference: "Marrone, Antuono, Colagrossi, Colicchio, Le Touze & Graziani, Comput. Methods Appl. Mech. Engrg. 200 (2011) 1526-1542, doi:10.1016/j.cma.2010.12.016",
});

impl BoundaryTreatment for FixedGhost {
    fn capabilities(&self) -> Capabilities {
        // Concave corners are untested: the mirror rules and the dummy averages near a notch
        // have not been measured, so they are not declared.
        Capabilities::CONVEX
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let spec = MirrorSites {
            treatment: Self::INFO.name,
            class: "ghost",
            sites: "ghosts",
            support: self.params.support,
            min_rcond: self.params.min_rcond,
            plane: self.params.plane,
        };
        mirror_sites(setup, &spec, &Mls)
    }
}

//! The registered treatment `"mirror"`.

use bcbench_core::{
    BoundaryTreatment, Capabilities, Discretisation, Error, Plugin, Setup, Sharpness,
};

use crate::MirrorParams;
use crate::consistency;
use crate::images::mirror_images;
use crate::probes::wall_probes;

/// The thinnest gap mirror runs on (README, "Sharp corners and thin gaps"). No corner limit:
/// the failures at acute corners are the LS-type interiors' (a known limitation in the
/// battery), MPS runs or declines at every angle.
const SHARPNESS: Sharpness = Sharpness::min_gap(
    4.0,
    "in a channel 2 spacings high the LS and LSMPS stencils near the walls are degenerate \
     (conformance battery); 4 spacings solve (thin study)",
);

/// The mirror-particle method. See the crate documentation.
///
/// Adds no unknown: its whole contribution is ghosts (the images) and boundary probes.
#[derive(Debug, Clone, Default)]
pub struct Mirror {
    params: MirrorParams,
}

impl Mirror {
    /// The parameters it was built with.
    pub fn params(&self) -> &MirrorParams {
        &self.params
    }
}

bcbench_core::validated_plugin!(Mirror(MirrorParams) {
    name: "mirror",
    summary: "mirror particles: images of near-wall particles across the wall, plus corner images",
    reference: "Xie, H.; Koshizuka, S.; Oka, Y. Modelling of a single drop impact onto liquid \
                film using particle method. Int. J. Numer. Methods Fluids 2004, 45, 1009–1023",
    tuning: &crate::params::TUNING,
});

impl BoundaryTreatment for Mirror {
    /// Everything but concave corners, where the reflection across one wall lands in the
    /// fluid next to the other. Its natural layout is cell-centred: the wall half a spacing
    /// outside the first row, so that the images of the first row land on the lattice
    /// continued across the wall. On the vertex-centred box the first row at depth `dr`
    /// faces images at `−dr` across an empty row of wall sites, and the wall condition is
    /// then met only to first order.
    fn capabilities(&self) -> Capabilities {
        Capabilities::convex(
            bcbench_core::Layout::CellCentred,
            "Xie, Koshizuka & Oka 2004: images mirrored across the wall, which lies half a spacing outside the first row",
            SHARPNESS,
        )
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let images = mirror_images(setup, self.params.reach, Self::INFO.name)?;
        consistency::check(setup, &images, Self::INFO.name)?;
        let vertex = images.vertex_images();
        let diagnostics = vec![
            (
                "imaged_particles".to_string(),
                images.imaged_particles as f64,
            ),
            (
                "wall_images".to_string(),
                (images.ghosts.len() - vertex) as f64,
            ),
            ("vertex_images".to_string(), vertex as f64),
            (
                "multi_wall_particles".to_string(),
                images.multi_wall_particles as f64,
            ),
        ];
        Ok(Discretisation {
            ghosts: images.ghosts,
            probes: wall_probes(setup),
            diagnostics,
            ..Discretisation::default()
        })
    }
}

//! End-to-end checks of `ghost` with the MPS and LS interiors: consistency, convergence on
//! the paper's shapes, Dirichlet walls, parameters.

use bcbench_core::testing::WallStudy;
use bcbench_ghost::{FixedGhost, FixedGhostParams};
use bcbench_ls::LeastSquares;
use bcbench_mps::Mps;

/// `ghost` against the MPS and LS interiors on the paper's grids.
fn study() -> WallStudy<FixedGhost> {
    WallStudy::defaults()
        .interior::<Mps>()
        .interior::<LeastSquares>()
}

// The claims and their arguments: `bcbench_wall_sites::testing`.
bcbench_wall_sites::mirror_site_tests!(study(), FixedGhostParams);

//! End-to-end checks of `mdbc` with the MPS and LS interiors: consistency, convergence on
//! the paper's shapes, Dirichlet walls, parameters.

use bcbench_core::testing::WallStudy;
use bcbench_ls::LeastSquares;
use bcbench_mdbc::{Mdbc, MdbcParams};
use bcbench_mps::Mps;

/// `mdbc` against the MPS and LS interiors on the paper's grids.
fn study() -> WallStudy<Mdbc> {
    WallStudy::defaults()
        .interior::<Mps>()
        .interior::<LeastSquares>()
}

// The claims and their arguments: `bcbench_wall_sites::testing`.
bcbench_wall_sites::mirror_site_tests!(study(), MdbcParams);

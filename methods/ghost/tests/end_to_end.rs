//! End-to-end checks of `ghost` with the MPS and LS interiors: consistency, convergence on
//! the paper's shapes, Dirichlet walls, parameters.

use bcbench_core::testing::WallStudy;
use bcbench_ghost::{FixedGhost, FixedGhostParams};
use bcbench_ls::LeastSquares;
use bcbench_mps::Mps;

/// `ghost` against the MPS and LS interiors on the grids n = 41, 81, 161: the paper's grids
/// refined once. At the tuned support (1.45 r_e, a kernel radius of 3.05 dr) the fit at a
/// mirror point reaches three spacings into the fluid, a sixth of the box at n = 21, and the
/// order over n = 21, 41, 81 is still pre-asymptotic: on the vertex-centred box with non-zero
/// Neumann data the local L2 orders are 0.52, 0.78, 0.90, 0.95 over n = 21 … 321 (MPS; LS
/// alike), rising to the first order of the argument in `bcbench_wall_sites::testing`. The
/// bands are the same as for every treatment with O(dr²) wall values.
fn study() -> WallStudy<FixedGhost> {
    let mut study = WallStudy::defaults()
        .interior::<Mps>()
        .interior::<LeastSquares>();
    study.grids = vec![41, 81, 161];
    study
}

// The claims and their arguments: `bcbench_wall_sites::testing`.
bcbench_wall_sites::mirror_site_tests!(study(), FixedGhostParams);

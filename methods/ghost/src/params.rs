//! Tuning parameters of the fixed ghost particles.

use bcbench_core::Error;
use bcbench_wall_sites::fit::check_fit_params;

/// Parameters of [`crate::FixedGhost`], as written in a manifest (every field optional).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FixedGhostParams {
    /// Radius of the Wendland C2 kernel of the MLS interpolation, in units of `r_e`. Default
    /// 1.5 (3.15 dr at the paper's `r_e = 2.1 dr`): the interpolation point of a corner ghost
    /// then still has fluid particles on two rows in each direction, enough for a well
    /// conditioned linear fit. Must lie in (0.5, 3].
    pub support: f64,
    /// A fit whose moment matrix has a reciprocal condition number below this is refused
    /// (`Unsupported`, naming the point). Default 1e-10: the paper's shapes stay above 1e-3,
    /// so only degenerate (collinear) neighbourhoods are caught. Must lie in [0, 1).
    pub min_rcond: f64,
    /// Inward shift of the plane the Neumann interpolation points are mirrored across, in
    /// units of `dr`. Default 0.5: the lattice puts no fluid particle on a lattice-aligned
    /// wall, so the ghosts on the wall (`s = 0`) and the first fluid row (`s = dr`) are the
    /// two layers that the fixed-ghost wall separates, half a spacing from each. Must lie in
    /// [0, 1]; at 0 a ghost on the wall interpolates at itself and carries no Neumann datum
    /// (see the README).
    pub plane: f64,
}

impl Default for FixedGhostParams {
    fn default() -> Self {
        Self {
            support: 1.25,
            min_rcond: 1e-10,
            plane: 0.5,
        }
    }
}

impl FixedGhostParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), Error> {
        check_fit_params(self.support, self.min_rcond, self.plane)
    }
}

//! Tuning parameters of the modified dynamic boundary condition.

use bcbench_core::Error;
use bcbench_wall_sites::fit::check_fit_params;

/// Parameters of [`crate::Mdbc`], as written in a manifest (every field optional).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MdbcParams {
    /// Radius of the Wendland C2 kernel of the ghost-node interpolation, in units of `r_e`.
    /// Default 1.5 (3.15 dr at the paper's `r_e = 2.1 dr`): the ghost node of a corner
    /// particle then still has fluid particles on two rows in each direction, enough for the
    /// 3 × 3 system to be well conditioned. Must lie in (0.5, 3].
    pub support: f64,
    /// Below this reciprocal condition number of the scaled 3 × 3 system the ghost node takes
    /// the Shepard (zeroth-order) value instead. Default 1e-6: far below the values of the
    /// paper's shapes (the smallest, at a 45° corner, is about 1e-2), so it only catches
    /// degenerate neighbourhoods. Must lie in [0, 1).
    pub min_rcond: f64,
    /// Inward shift of the plane the Neumann ghost nodes are mirrored across, in units of
    /// `dr`. Default 0.5: the lattice puts no fluid particle on a lattice-aligned wall, so the
    /// boundary particles on the wall (`s = 0`) and the first fluid row (`s = dr`) are the two
    /// layers that mDBC separates by its boundary interface, half a spacing from each. Must
    /// lie in [0, 1]; at 0 the ghost node of a particle on the wall is the particle itself and
    /// its value carries no Neumann datum (see the README).
    pub plane: f64,
}

impl Default for MdbcParams {
    fn default() -> Self {
        Self {
            support: 1.25,
            min_rcond: 1e-6,
            plane: 0.5,
        }
    }
}

impl MdbcParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), Error> {
        check_fit_params(self.support, self.min_rcond, self.plane)
    }
}

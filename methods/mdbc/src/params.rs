//! Tuning parameters of the modified dynamic boundary condition.

use bcbench_core::{Error, Tuning};
use bcbench_wall_sites::Plane;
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
    /// Where the plane the Neumann ghost nodes are mirrored across lies: `"auto"` (the
    /// default) or an inward shift of the wall in units of `dr`, in [0, 1]. `"auto"` is the
    /// wall itself, where it lies relative to the lattice, with the smallest image distance
    /// `min_image`: on the cell-centred layout (the wall half a spacing outside the first
    /// row) every site is mirrored across the true wall. A fixed shift moves the line for
    /// every site; 0.5 was the rule before the plane followed the layout, and at 0 a site on
    /// the wall is its own image and carries no Neumann datum (see the README).
    pub plane: Plane,
    /// With `plane = "auto"`, no site comes closer than `min_image · dr` to its Neumann
    /// ghost node: a site nearer the wall than `min_image · dr / 2` (or inside Ω) has its
    /// point moved along the normal to that distance. Default 1: a site on a vertex-centred
    /// wall row then interpolates at the first fluid row. Must lie in (0, 2].
    pub min_image: f64,
}

/// What the tuning protocol searches: the interpolation kernel's support and the smallest
/// image distance `min_image`, both left open by the source; the plane is fixed (the wall
/// where it lies, derived from the layout: the README, "Placement"), and `min_rcond` is a
/// degeneracy guard, not an accuracy knob.
pub const TUNING: Tuning = Tuning {
    tuned: &[
        bcbench_wall_sites::fit::support_tuned(
            "English et al. 2022 (Sect. 2.2) interpolate at the ghost node over the kernel \
             of the SPH scheme, whose radius is the user's choice; from just under r_e \
             to about twice it",
        ),
        bcbench_wall_sites::fit::MIN_IMAGE_TUNED,
    ],
    fixed: &bcbench_wall_sites::fit::FIT_FIXED,
};

impl Default for MdbcParams {
    fn default() -> Self {
        Self {
            support: 1.25,
            min_rcond: 1e-6,
            plane: Plane::Auto,
            min_image: 1.0,
        }
    }
}

impl MdbcParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), Error> {
        check_fit_params(self.support, self.min_rcond, &self.plane, self.min_image)
    }
}

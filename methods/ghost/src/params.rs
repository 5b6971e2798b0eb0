//! Tuning parameters of the fixed ghost particles.

use bcbench_core::{Error, Tuning};
use bcbench_wall_sites::Plane;
use bcbench_wall_sites::fit::check_fit_params;

/// Parameters of [`crate::FixedGhost`], as written in a manifest (every field optional).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FixedGhostParams {
    /// Radius of the Wendland C2 kernel of the MLS interpolation, in units of `r_e`. Default
    /// 1.45 (3.05 dr at the paper's `r_e = 2.1 dr`), chosen by the tuning protocol
    /// (`reference/tuning/`): the interpolation point of a corner ghost then still has fluid
    /// particles on two rows in each direction, enough for a well conditioned linear fit.
    /// Must lie in (0.5, 3].
    pub support: f64,
    /// A fit whose moment matrix has a reciprocal condition number below this is refused
    /// (`Unsupported`, naming the point). Default 1e-10: the paper's shapes stay above 1e-3,
    /// so only degenerate (collinear) neighbourhoods are caught. Must lie in [0, 1).
    pub min_rcond: f64,
    /// Where the plane the Neumann interpolation points are mirrored across lies: `"auto"` (the
    /// default) or an inward shift of the wall in units of `dr`, in [0, 1]. `"auto"` is the
    /// wall itself, where it lies relative to the lattice, with the smallest image distance
    /// `min_image`: on the cell-centred layout (the wall half a spacing outside the first
    /// row) every site is mirrored across the true wall. A fixed shift moves the line for
    /// every site; 0.5 was the rule before the plane followed the layout, and at 0 a site on
    /// the wall is its own image and carries no Neumann datum (see the README).
    pub plane: Plane,
    /// With `plane = "auto"`, no site comes closer than `min_image · dr` to its Neumann
    /// interpolation point: a site nearer the wall than `min_image · dr / 2` (or inside Ω) has its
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
            "Marrone et al. 2011 (Sect. 3) interpolate the ghost value by MLS over a kernel \
             whose radius is the user's choice; from just under r_e to about twice it",
        ),
        bcbench_wall_sites::fit::MIN_IMAGE_TUNED,
    ],
    fixed: &bcbench_wall_sites::fit::FIT_FIXED,
};

impl Default for FixedGhostParams {
    fn default() -> Self {
        Self {
            support: 1.45,
            min_rcond: 1e-10,
            plane: Plane::Auto,
            min_image: 1.0,
        }
    }
}

impl FixedGhostParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), Error> {
        check_fit_params(self.support, self.min_rcond, &self.plane, self.min_image)
    }
}

//! Tuning parameters of the dummy-particle wall.

use std::ops::Bound::{Excluded, Included};

use bcbench_core::{Error, SearchRange, TunedParam, Tuning, check_param};

/// Parameters of [`crate::Adami`], as written in a manifest (every field optional).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdamiParams {
    /// Radius of the Wendland C2 kernel that averages the fluid pressures onto a dummy, in
    /// units of `r_e`. Default 1.05 (2.2 dr at the paper's `r_e = 2.1 dr`), the tuning
    /// protocol's choice (`reference/tuning/tuned.json`) at the low end of its range: a dummy
    /// is kept only if a fluid particle lies within `r_e` of it, so any radius above `r_e`
    /// gives a positive kernel sum; each dummy's error is the second-order remainder of the
    /// extrapolation averaged over the kernel, which grows with the radius squared, so the
    /// smallest radius safely above `r_e` is the most accurate (see the README). Must lie in
    /// (1, 3]: at 1 or below a dummy could have no fluid particle in its kernel.
    pub support: f64,
}

/// What the tuning protocol searches: the kernel support, which the paper leaves to the
/// user (Adami et al. 2012, Sect. 2.3, give the kernel, not its radius relative to `r_e`).
pub const TUNING: Tuning = Tuning {
    tuned: &[TunedParam {
        name: "support",
        range: SearchRange::Real {
            lo: 1.05,
            hi: 2.0,
            step: 0.05,
        },
        why: "the kernel radius is the user's choice in the source; above 1 (a dummy always \
              has fluid in its kernel) up to about twice r_e",
    }],
    fixed: &[],
};

impl Default for AdamiParams {
    fn default() -> Self {
        Self { support: 1.05 }
    }
}

impl AdamiParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), Error> {
        check_param(
            "support",
            self.support,
            (Excluded(1.0), Included(3.0)),
            " (units of r_e)",
        )
    }
}

//! Tuning parameters of the mirror-particle treatment.

use std::ops::Bound::{Excluded, Included};

use bcbench_core::{Error, SearchRange, TunedParam, Tuning, check_param};

/// Parameters of [`crate::Mirror`]. Every field has a default; a manifest may set any of them.
///
/// Corner images are not optional: they are part of the method.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MirrorParams {
    /// Fluid particles closer to the wall than `reach · r_e` get images (and those closer
    /// than `reach · r_e` to a convex corner get corner images). Default 1: an image of a
    /// particle at depth `s ≥ r_e` lies farther than `r_e` from every fluid particle, so 1 is
    /// the smallest value that completes every support; larger values only add unused images.
    pub reach: f64,
}

/// What the tuning protocol searches: the reach of the images, which the source leaves open
/// (Xie, Koshizuka & Oka 2004 mirror the particles "near" the wall).
pub const TUNING: Tuning = Tuning {
    tuned: &[TunedParam {
        name: "reach",
        range: SearchRange::Real {
            lo: 0.8,
            hi: 1.5,
            step: 0.05,
        },
        why: "the source mirrors the particles near the wall without a distance; below 1 \
              some supports are incomplete, so from 0.8 to 1.5 r_e",
    }],
    fixed: &[],
};

impl Default for MirrorParams {
    fn default() -> Self {
        Self { reach: 1.0 }
    }
}

impl MirrorParams {
    /// Checks the ranges: `reach` must lie in (0, 2].
    pub fn validate(&self) -> Result<(), Error> {
        check_param(
            "reach",
            self.reach,
            (Excluded(0.0), Included(2.0)),
            " (units of r_e)",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_unknown_fields() {
        let p: MirrorParams = serde_json::from_str("{}").unwrap();
        assert_eq!(p, MirrorParams::default());
        assert_eq!(p.reach, 1.0);
        let p: MirrorParams = serde_json::from_str(r#"{"reach": 1.5}"#).unwrap();
        assert_eq!(p.reach, 1.5);
        assert!(serde_json::from_str::<MirrorParams>(r#"{"rech": 1.5}"#).is_err());
    }

    #[test]
    fn reach_out_of_range_is_a_parameter_error() {
        for bad in [0.0, -1.0, 2.5, f64::NAN, f64::INFINITY] {
            let err = MirrorParams { reach: bad }.validate().unwrap_err();
            assert!(
                matches!(err, Error::Parameter { ref name, .. } if name == "reach"),
                "{err}"
            );
        }
        assert!(MirrorParams { reach: 2.0 }.validate().is_ok());
    }
}

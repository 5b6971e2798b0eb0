//! The sharpest geometry a boundary treatment supports: its smallest corner angle and its
//! thinnest gap, each with the reason, as part of its [`crate::Capabilities`].
//!
//! Every treatment states them: [`Sharpness::ANY`] when it has no limit, or the measured
//! limits. The harness compares them with the domain of each run
//! ([`crate::Domain::smallest_corner_angle`], [`crate::Domain::gap_within`]) and skips a run
//! outside them with the reason; a failure inside them is a defect of the treatment.

use crate::Domain;

/// One limit on the geometry, with its reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharpLimit {
    /// The limit, in the units of the field that holds it.
    pub value: f64,
    /// Why, in one short line: what fails beyond the limit, and where that was measured.
    pub reason: &'static str,
}

/// The sharpest corners and thinnest gaps a treatment runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sharpness {
    /// The smallest interior angle of a corner, in degrees; `None`: any angle.
    pub min_angle: Option<SharpLimit>,
    /// The thinnest gap (the distance between two pieces that do not share a vertex, see
    /// [`crate::Domain::smallest_gap`]), in spacings `dr` of the run; `None`: any gap.
    pub min_gap: Option<SharpLimit>,
}

/// Slack on the comparisons, relative: a domain built at a limit is inside it.
const SLACK: f64 = 1e-9;

impl Sharpness {
    /// No limit on corners or gaps.
    pub const ANY: Self = Self {
        min_angle: None,
        min_gap: None,
    };

    /// Corners down to `degrees`, for `reason`; any gap.
    pub const fn min_angle(degrees: f64, reason: &'static str) -> Self {
        Self {
            min_angle: Some(SharpLimit {
                value: degrees,
                reason,
            }),
            min_gap: None,
        }
    }

    /// Also a thinnest gap of `spacings · dr`, for `reason`.
    pub const fn with_min_gap(self, spacings: f64, reason: &'static str) -> Self {
        Self {
            min_gap: Some(SharpLimit {
                value: spacings,
                reason,
            }),
            ..self
        }
    }

    /// Gaps down to `spacings · dr`, for `reason`; any corner.
    pub const fn min_gap(spacings: f64, reason: &'static str) -> Self {
        Self::ANY.with_min_gap(spacings, reason)
    }

    /// What `domain`, at spacing `dr`, has beyond these limits, as phrases for a message;
    /// empty when it is inside them.
    pub fn missing_for(&self, domain: &Domain, dr: f64) -> Vec<String> {
        let mut missing = Vec::new();
        if let (Some(limit), Some(angle)) = (self.min_angle, domain.smallest_corner_angle()) {
            let degrees = angle.to_degrees();
            if degrees < limit.value * (1.0 - SLACK) {
                missing.push(format!(
                    "corners of {degrees:.3}° (the sharpest it supports is {}°: {})",
                    limit.value, limit.reason
                ));
            }
        }
        if let Some(limit) = self.min_gap {
            let reach = limit.value * dr * (1.0 - SLACK);
            if let Some(gap) = domain.gap_within(reach).filter(|g| *g < reach) {
                missing.push(format!(
                    "gaps of {:.3} spacings (the thinnest it supports is {} dr: {})",
                    gap / dr,
                    limit.value,
                    limit.reason
                ));
            }
        }
        missing
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Vec2, shapes};

    #[test]
    fn limits_skip_sharper_corners_and_thinner_gaps_only() {
        let limits = Sharpness::min_angle(20.0, "no background node").with_min_gap(3.0, "rows");
        let wedge = |deg: f64| {
            let t = deg.to_radians();
            shapes::triangle(Vec2::zeros(), Vec2::new(1.0, 0.0), Vec2::new(1.0, t.tan())).unwrap()
        };
        assert!(limits.missing_for(&wedge(20.0), 0.01).is_empty());
        let m = limits.missing_for(&wedge(15.0), 0.01);
        assert_eq!(m.len(), 1);
        assert!(m[0].contains("corners of 15.000°") && m[0].contains("20°: no background"));
        let channel = shapes::rectangle(0.0, 0.0, 4.0, 0.3).unwrap();
        assert!(limits.missing_for(&channel, 0.1).is_empty());
        let m = limits.missing_for(&channel, 0.11);
        assert_eq!(m.len(), 1, "{m:?}");
        assert!(m[0].contains("gaps of 2.727 spacings"), "{m:?}");
        assert!(Sharpness::ANY.missing_for(&wedge(1.0), 1e-3).is_empty());
        assert!(Sharpness::min_gap(3.0, "r").min_angle.is_none());
    }
}

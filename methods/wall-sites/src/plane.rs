//! Where the Neumann mirror plane of a mirror-site treatment lies ([`Plane`]), and the
//! per-site shift of the reflection line it gives ([`Plane::shift`]).
//!
//! A site `x` at the outward distance `s` from its foot on Γ (negative for a site inside Ω
//! closer than the clearance) has its true mirror image at depth `s` inside, `2 s` from it.
//! Reflecting across the line moved `c` inwards puts the interpolation point at depth
//! `s + 2c`, `2 (s + c)` from the site.
//!
//! - [`Plane::Auto`] (the default): the plane is the wall, where it actually lies relative to
//!   the lattice (`c = 0`), except that no site comes closer than `min_image · dr` to its
//!   interpolation point: `c = max(0, (min_image · dr − 2 s) / 2)`. A site on or next to the
//!   wall would otherwise be its own image, and its value would carry no datum.
//! - [`Plane::Shift`]: the line moved a fixed `c = shift · dr` inwards for every site.

use std::fmt;

use bcbench_core::{Error, check_param};

/// Where the Neumann mirror plane lies, as a manifest writes it: `plane = "auto"` (the
/// default) or `plane = <shift in units of dr>`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Plane {
    /// The wall itself, with the minimum image distance rule (see the module documentation).
    #[default]
    Auto,
    /// The wall moved this far inwards for every site, in units of `dr`; [0, 1].
    Shift(f64),
}

impl Plane {
    /// Checks a fixed shift's range.
    pub fn validate(&self) -> Result<(), Error> {
        match *self {
            Self::Auto => Ok(()),
            Self::Shift(c) => check_param("plane", c, 0.0..=1.0, " (units of dr)"),
        }
    }

    /// The inward shift of the reflection line for a site at the outward distance
    /// `outward` from the wall (negative inside Ω), with the smallest image distance
    /// `min_image` (both lengths, not units of `dr`) and the spacing `dr`.
    pub fn shift(&self, outward: f64, min_image: f64, dr: f64) -> f64 {
        match *self {
            Self::Auto => (0.5 * (min_image - 2.0 * outward)).max(0.0),
            Self::Shift(c) => c * dr,
        }
    }
}

impl serde::Serialize for Plane {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Self::Auto => s.serialize_str("auto"),
            Self::Shift(c) => s.serialize_f64(c),
        }
    }
}

impl<'de> serde::Deserialize<'de> for Plane {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Plane;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("\"auto\" or an inward shift in units of dr (a number in [0, 1])")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Plane, E> {
                if v == "auto" {
                    Ok(Plane::Auto)
                } else {
                    Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
                }
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Plane, E> {
                Ok(Plane::Shift(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Plane, E> {
                Ok(Plane::Shift(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Plane, E> {
                Ok(Plane::Shift(v as f64))
            }
        }
        d.deserialize_any(Visitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_auto_and_numbers_and_refuses_other_words() {
        #[derive(serde::Deserialize, serde::Serialize)]
        struct P {
            plane: Plane,
        }
        let auto: P = serde_json::from_str(r#"{"plane": "auto"}"#).unwrap();
        assert_eq!(auto.plane, Plane::Auto);
        let half: P = serde_json::from_str(r#"{"plane": 0.5}"#).unwrap();
        assert_eq!(half.plane, Plane::Shift(0.5));
        let zero: P = serde_json::from_str(r#"{"plane": 0}"#).unwrap();
        assert_eq!(zero.plane, Plane::Shift(0.0));
        let err = serde_json::from_str::<P>(r#"{"plane": "wall"}"#)
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("\"auto\""), "{err}");
        assert_eq!(serde_json::to_string(&auto).unwrap(), r#"{"plane":"auto"}"#);
        assert_eq!(serde_json::to_string(&half).unwrap(), r#"{"plane":0.5}"#);
        assert!(Plane::Shift(1.5).validate().is_err());
        assert!(Plane::Shift(f64::NAN).validate().is_err());
        assert!(Plane::Auto.validate().is_ok());
    }

    #[test]
    fn auto_mirrors_across_the_wall_unless_the_image_comes_too_close() {
        let dr = 0.1;
        let min = dr;
        // Cell-centred rows at dr/2 and 3 dr/2 outside: the true mirror, 2 s >= dr.
        assert_eq!(Plane::Auto.shift(0.5 * dr, min, dr), 0.0);
        assert_eq!(Plane::Auto.shift(1.5 * dr, min, dr), 0.0);
        // A site on the wall: its image is moved a full dr inside (the line by dr/2).
        assert!((Plane::Auto.shift(0.0, min, dr) - 0.5 * dr).abs() < 1e-15);
        // A site inside, 0.3 dr deep: image distance 2 (s + c) = dr.
        let c = Plane::Auto.shift(-0.3 * dr, min, dr);
        assert!((2.0 * (-0.3 * dr + c) - dr).abs() < 1e-15);
        assert!((Plane::Shift(0.5).shift(1.5 * dr, min, dr) - 0.5 * dr).abs() < 1e-15);
    }
}

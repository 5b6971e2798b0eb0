//! The registered interior scheme `"lsmps"`.

use bcbench_core::{
    Error, InteriorScheme, Plugin, PluginInfo, SchemeContext, Stencil, StencilError, check_param,
};
use serde::{Deserialize, Serialize};
use std::ops::Bound;

use crate::Prepared;
use crate::stencil::SCHEME;

/// Parameters of the LSMPS scheme, as written in a manifest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LsmpsParams {
    /// Exponent `k` of the weight `w(r) = (1 − r/r_e)^k` (README, Eq. L2). Default 2, the
    /// choice of Tamai & Koshizuka; 0 gives the unweighted fit. Must be finite and `>= 0`.
    pub weight_exponent: f64,
    /// The scaling length `r_s` of the monomials (Eq. L1–L5) in units of `dr`. Default 1:
    /// Tamai & Koshizuka scale by the particle spacing, which keeps every entry of the moment
    /// matrix of order one. It changes the conditioning only, not the weights (in exact
    /// arithmetic). Must lie in `(0, 10]`.
    pub rs_factor: f64,
    /// Smallest accepted reciprocal condition number (1-norm) of the moment matrix `M_i`.
    /// Default `1e-12`, so that the weights keep at least about four significant digits.
    /// Measured with `r_e = 2.1 dr`, `r_s = dr` and the default weight: see the README. Must
    /// lie in `[0, 1)`; 0 accepts every positive-definite matrix.
    pub min_rcond: f64,
}

impl Default for LsmpsParams {
    fn default() -> Self {
        Self {
            weight_exponent: 2.0,
            rs_factor: 1.0,
            min_rcond: 1e-12,
        }
    }
}

/// The LSMPS type A Laplacian of Tamai & Koshizuka (2014), second order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lsmps {
    params: LsmpsParams,
}

impl Lsmps {
    /// The validated parameters.
    pub fn params(&self) -> &LsmpsParams {
        &self.params
    }

    /// The scheme prepared for one spacing and support radius, as a concrete type (its
    /// [`Prepared::fit`] also returns the conditioning of each fit).
    pub fn stencil(&self, ctx: &SchemeContext) -> Result<Prepared, StencilError> {
        Prepared::new(&self.params, ctx)
    }
}

impl InteriorScheme for Lsmps {
    /// Fails when `dr` or `r_e` is not a positive finite number.
    fn prepare(&self, ctx: &SchemeContext) -> Result<Box<dyn Stencil + '_>, Error> {
        Ok(Box::new(self.stencil(ctx)?))
    }
}

impl Plugin for Lsmps {
    const INFO: PluginInfo = PluginInfo {
        name: SCHEME,
        summary: "LSMPS type A: least-squares Laplacian on monomials scaled by r_s = dr, weight (1 − r/r_e)^2",
        reference: "Tamai, T.; Koshizuka, S. Least squares moving particle semi-implicit method. \
                    Comp. Part. Mech. 2014, 1, 277–305, doi:10.1007/s40571-014-0027-2",
    };
    type Params = LsmpsParams;

    fn from_params(params: LsmpsParams) -> Result<Self, Error> {
        check_param(
            "weight_exponent",
            params.weight_exponent,
            0.0..f64::INFINITY,
            "",
        )?;
        let above_zero = (Bound::Excluded(0.0), Bound::Included(10.0));
        check_param("rs_factor", params.rs_factor, above_zero, " (units of dr)")?;
        check_param("min_rcond", params.min_rcond, 0.0..1.0, "")?;
        Ok(Self { params })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::testing::{check_param_names, check_params};

    #[test]
    fn from_params_rejects_out_of_range_values() {
        assert!(Lsmps::from_params(LsmpsParams::default()).is_ok());
        let d = LsmpsParams::default();
        check_param_names::<Lsmps>([
            (
                LsmpsParams {
                    weight_exponent: -1.0,
                    ..d
                },
                "weight_exponent",
            ),
            (
                LsmpsParams {
                    weight_exponent: f64::NAN,
                    ..d
                },
                "weight_exponent",
            ),
            (
                LsmpsParams {
                    rs_factor: 0.0,
                    ..d
                },
                "rs_factor",
            ),
            (
                LsmpsParams {
                    rs_factor: 11.0,
                    ..d
                },
                "rs_factor",
            ),
            (
                LsmpsParams {
                    min_rcond: 1.0,
                    ..d
                },
                "min_rcond",
            ),
            (
                LsmpsParams {
                    min_rcond: f64::NAN,
                    ..d
                },
                "min_rcond",
            ),
        ]);
    }

    #[test]
    fn params_default_and_reject_unknown_fields() {
        check_params::<Lsmps>("rs", []);
    }

    #[test]
    fn the_plugin_names_itself_and_refuses_a_bad_context_when_prepared() {
        let s = Lsmps::from_params(LsmpsParams::default()).unwrap();
        assert_eq!(Lsmps::INFO.name, "lsmps");
        let ctx = SchemeContext { dr: 0.0, re: 0.0 };
        let err = s.prepare(&ctx).err().expect("a zero spacing is refused");
        assert!(err.to_string().contains("must be positive"), "{err}");
        let ok = SchemeContext { dr: 0.1, re: 0.21 };
        assert!(s.prepare(&ok).is_ok());
    }
}

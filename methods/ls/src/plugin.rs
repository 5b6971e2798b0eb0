//! The registered interior scheme `"ls"`.

use bcbench_core::{
    Error, InteriorScheme, Plugin, PluginInfo, SchemeContext, Stencil, StencilError, Vec2,
    check_param,
};
use serde::{Deserialize, Serialize};

use crate::laplacian;
use crate::laplacian::SCHEME;

/// Parameters of the least-squares scheme, as written in a manifest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LeastSquaresParams {
    /// Exponent `p` of the fit weight `ω_j = w_j^p`, `w = r_e/r − 1`. Default 2, the square
    /// of Eq. 14; 0 gives the unweighted fit. Must be finite and non-negative.
    pub weight_power: f64,
    /// Smallest accepted reciprocal condition number (1-norm) of the normal matrix built
    /// from the offsets scaled by `r_e`. Default `1e-12`, so that the weights keep at least
    /// about four significant digits. Measured with `r_e = 2.1 dr` and the default weight: the
    /// full perfect lattice gives 4.2e-2 (at least 1e-2 with 0.3 dr noise); the half-plane
    /// lattice 1.5e-4, falling to about 1e-10 in rare 0.3 dr-perturbed configurations whose
    /// dominant neighbours nearly lie on two lines; collinear or conic neighbourhoods fail
    /// the Cholesky factorisation or fall to round-off. Must lie in `[0, 1)`; 0 accepts every
    /// positive-definite matrix.
    pub min_rcond: f64,
}

impl Default for LeastSquaresParams {
    fn default() -> Self {
        Self {
            weight_power: 2.0,
            min_rcond: 1e-12,
        }
    }
}

/// The weighted least-squares Laplacian of a second-order Taylor fit (Eq. 10–17 of Sun et
/// al. 2023).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastSquares {
    params: LeastSquaresParams,
}

impl LeastSquares {
    /// The validated parameters.
    pub fn params(&self) -> &LeastSquaresParams {
        &self.params
    }
}

impl InteriorScheme for LeastSquares {
    fn prepare(&self, ctx: &SchemeContext) -> Result<Box<dyn Stencil + '_>, Error> {
        Ok(Box::new(Prepared {
            params: &self.params,
            re: ctx.re,
        }))
    }
}

/// [`LeastSquares`] prepared for one support radius.
struct Prepared<'a> {
    params: &'a LeastSquaresParams,
    re: f64,
}

impl Stencil for Prepared<'_> {
    fn laplacian(&self, x: Vec2, n: &[Vec2], w: &mut Vec<f64>) -> Result<(), StencilError> {
        laplacian(self.params, x, n, self.re, w).map(|_| ())
    }
}

impl Plugin for LeastSquares {
    const INFO: PluginInfo = PluginInfo {
        name: SCHEME,
        summary: "Laplacian of a weighted least-squares second-order Taylor fit, weight (r_e/r − 1)^2",
        reference: "Koh, C.G.; Gao, M.; Luo, C. A new particle method for simulation of \
                    incompressible free surface flow problems. Int. J. Numer. Methods Eng. 2012, \
                    89, 1582–1604; as written in Sun, Z. et al. J. Mar. Sci. Eng. 2023, 11, 2183, \
                    Section 2.5.1",
    };
    type Params = LeastSquaresParams;

    fn from_params(params: LeastSquaresParams) -> Result<Self, Error> {
        check_param("weight_power", params.weight_power, 0.0..f64::INFINITY, "")?;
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
        let params = |weight_power, min_rcond| LeastSquaresParams {
            weight_power,
            min_rcond,
        };
        assert!(LeastSquares::from_params(LeastSquaresParams::default()).is_ok());
        assert!(LeastSquares::from_params(params(0.0, 0.0)).is_ok());
        check_param_names::<LeastSquares>([
            (params(-1.0, 1e-8), "weight_power"),
            (params(f64::NAN, 1e-8), "weight_power"),
            (params(f64::INFINITY, 1e-8), "weight_power"),
            (params(2.0, -1e-3), "min_rcond"),
            (params(2.0, 1.0), "min_rcond"),
            (params(2.0, f64::NAN), "min_rcond"),
        ]);
    }

    #[test]
    fn params_default_and_reject_unknown_fields() {
        check_params::<LeastSquares>("rcond", []);
    }

    #[test]
    fn the_plugin_is_registered_as_ls() {
        assert_eq!(LeastSquares::INFO.name, "ls");
        assert_eq!(LeastSquares::INFO.name, SCHEME);
    }

    #[test]
    fn the_prepared_scheme_uses_the_support_radius_of_its_context() {
        let ls = LeastSquares::from_params(LeastSquaresParams::default()).unwrap();
        let c = Vec2::new(0.2, -0.4);
        let nb: Vec<Vec2> = SchemeContext { dr: 1.0, re: 2.1 }
            .lattice_offsets()
            .iter()
            .map(|o| c + o)
            .collect();
        for re in [2.1, 3.5] {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            ls.prepare(&SchemeContext { dr: 1.0, re })
                .unwrap()
                .laplacian(c, &nb, &mut a)
                .unwrap();
            laplacian(ls.params(), c, &nb, re, &mut b).unwrap();
            assert_eq!(a, b);
        }
    }
}

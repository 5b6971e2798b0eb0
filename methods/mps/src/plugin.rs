//! The registered interior scheme `"mps"`.
//!
//! [`Mps`] is prepared once per case: [`InteriorScheme::prepare`] sums the perfect-lattice
//! moments of Eq. 21 into the [`Kernel`] of the case's [`SchemeContext`], and the prepared
//! stencil evaluates [`laplacian`] (Eq. 20) with it, one pass over the neighbours per row and
//! no allocation beyond the output vector.

use bcbench_core::{
    Error, InteriorScheme, Plugin, PluginInfo, SchemeContext, Stencil, StencilError, Vec2,
};
use serde::{Deserialize, Serialize};

use crate::kernel::{SCHEME, no_lattice};
use crate::{Kernel, Lambda, laplacian};

/// Parameters of the MPS scheme, as written in a manifest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MpsParams {
    /// Where `λ` of Eq. 20 comes from: `"lattice"` (default, Eq. 21 over the perfect lattice)
    /// or `"local"` (Eq. 21 over each point's actual neighbours).
    pub lambda: Lambda,
}

/// The MPS Laplacian of Koshizuka & Oka (Eq. 19–21 of Sun et al. 2023), `d = 2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mps {
    lambda: Lambda,
}

impl Mps {
    /// The scheme with the given choice of `λ`.
    pub fn new(lambda: Lambda) -> Self {
        Self { lambda }
    }
}

/// [`Mps`] prepared for one context: its kernel and its choice of `λ`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Prepared {
    kernel: Kernel,
    lambda: Lambda,
}

impl Stencil for Prepared {
    fn laplacian(&self, x: Vec2, n: &[Vec2], w: &mut Vec<f64>) -> Result<(), StencilError> {
        laplacian(&self.kernel, self.lambda, x, n, w)
    }
}

impl InteriorScheme for Mps {
    /// Fails when the perfect lattice has no site within `r_e`, where `n0` would vanish.
    fn prepare(&self, ctx: &SchemeContext) -> Result<Box<dyn Stencil + '_>, Error> {
        let kernel = Kernel::lattice(ctx).ok_or_else(|| no_lattice(ctx))?;
        Ok(Box::new(Prepared {
            kernel,
            lambda: self.lambda,
        }))
    }
}

impl Plugin for Mps {
    const INFO: PluginInfo = PluginInfo {
        name: SCHEME,
        summary: "MPS Laplacian 2d/(n0 λ) Σ w_j (p_j − p_i), kernel r_e/r − 1, n0 and λ of the perfect lattice",
        reference: "Koshizuka, S.; Oka, Y. Moving-particle semi-implicit method for fragmentation \
                    of incompressible fluid. Nucl. Sci. Eng. 1996, 123, 421–434",
    };
    type Params = MpsParams;

    /// Every value of [`MpsParams`] is valid: `λ` is a closed choice checked by serde.
    fn from_params(params: MpsParams) -> Result<Self, Error> {
        Ok(Self::new(params.lambda))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::IntoDeserializer;
    use serde::de::value::{Error as DeError, MapDeserializer};

    fn parse(fields: &[(&'static str, &'static str)]) -> Result<MpsParams, DeError> {
        let map = MapDeserializer::<_, DeError>::new(
            fields.iter().map(|&(k, v)| (k, v.into_deserializer())),
        );
        MpsParams::deserialize(map)
    }

    #[test]
    fn params_default_to_the_lattice_lambda_and_reject_unknowns() {
        assert_eq!(parse(&[]).unwrap(), MpsParams::default());
        assert_eq!(MpsParams::default().lambda, Lambda::Lattice);
        assert_eq!(parse(&[("lambda", "local")]).unwrap().lambda, Lambda::Local);
        assert!(parse(&[("lambda", "global")]).is_err());
        assert!(parse(&[("lamda", "local")]).is_err());
    }

    #[test]
    fn each_context_is_prepared_with_its_own_kernel() {
        let mps = Mps::from_params(MpsParams::default()).unwrap();
        assert_eq!(Mps::INFO.name, "mps");
        let c = Vec2::new(0.0, 0.0);
        let coarse = SchemeContext { dr: 1.0, re: 2.1 };
        let fine = SchemeContext { dr: 0.5, re: 1.05 };
        let nb = [Vec2::new(0.5, 0.0)];
        let prepared = |ctx: &SchemeContext| {
            let mut w = Vec::new();
            mps.prepare(ctx).unwrap().laplacian(c, &nb, &mut w).unwrap();
            w[0]
        };
        let direct = |ctx: &SchemeContext| {
            let mut w = Vec::new();
            laplacian(
                &Kernel::lattice(ctx).unwrap(),
                Lambda::Lattice,
                c,
                &nb,
                &mut w,
            )
            .unwrap();
            w[0]
        };
        assert_eq!(prepared(&coarse), direct(&coarse));
        assert_eq!(prepared(&fine), direct(&fine));
        assert_ne!(prepared(&coarse), prepared(&fine));
    }

    #[test]
    fn a_support_without_lattice_neighbours_is_an_error_not_a_division_by_zero() {
        let mps = Mps::new(Lambda::Lattice);
        let ctx = SchemeContext { dr: 1.0, re: 0.9 };
        let err = mps.prepare(&ctx).err().expect("no lattice site within r_e");
        assert!(matches!(err, Error::Parameter { .. }), "{err}");
        assert!(err.to_string().contains("n0 = 0"), "{err}");
    }
}

//! The registered interior scheme `"sph"`.

use bcbench_core::{
    Error, InteriorScheme, Plugin, PluginInfo, SchemeContext, Stencil, StencilError, check_param,
};
use serde::{Deserialize, Serialize};

use crate::stencil::SCHEME;
use crate::{Kernel, Prepared};

/// Whether the weights are scaled so that the Laplacian of `|x|²` is exact on the perfect
/// lattice (README, Eq. S5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Normalisation {
    /// `s = 2d / Σ_o c(|o|) |o|²` over the perfect lattice of the case (the default), as MPS
    /// normalises with `n0` and `λ` of the perfect lattice.
    #[default]
    Lattice,
    /// The textbook weights of Eq. S1, with their lattice bias.
    None,
}

/// Parameters of the SPH scheme, as written in a manifest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SphParams {
    /// The smoothing kernel: `"wendland-c2"` (default), `"cubic-spline"` or `"gaussian"`.
    /// Its smoothing length is `h = r_e/κ` with `κ = 2` (Wendland, cubic spline) or 3
    /// (Gaussian, truncated at `3h`).
    pub kernel: Kernel,
    /// `η` of Eq. S1 in units of `h`, which keeps the denominator away from zero. Default
    /// `0.01`: no neighbour comes closer than about `0.5 dr`, so any `η` well below `h` only
    /// guards the division, and at `0.01 h` it changes the weights by `1e-4`. The common
    /// `η² = 0.01 h²` (`eta = 0.1`) lowers every weight by about 1 % (README). Must lie in
    /// `[0, 1]`.
    pub eta: f64,
    /// `"lattice"` (default): every weight times the constant of Eq. S5, which makes the
    /// operator exact for quadratics on the perfect lattice; `"none"`: Eq. S1 as published,
    /// whose lattice sum misses `∇²` by `1 − c` (2 % for Wendland C2 at `r_e = 2.1 dr`).
    pub normalisation: Normalisation,
}

impl Default for SphParams {
    fn default() -> Self {
        Self {
            kernel: Kernel::default(),
            eta: 0.01,
            normalisation: Normalisation::default(),
        }
    }
}

/// The SPH Laplacian of incompressible SPH projection solvers (Eq. S1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sph {
    params: SphParams,
}

impl Sph {
    /// The validated parameters.
    pub fn params(&self) -> &SphParams {
        &self.params
    }

    /// The scheme prepared for one spacing and support radius, as a concrete type.
    pub fn stencil(&self, ctx: &SchemeContext) -> Result<Prepared, StencilError> {
        Prepared::new(&self.params, ctx)
    }
}

impl InteriorScheme for Sph {
    /// Fails when `dr` or `r_e` is not a positive finite number.
    fn prepare(&self, ctx: &SchemeContext) -> Result<Box<dyn Stencil + '_>, Error> {
        Ok(Box::new(self.stencil(ctx)?))
    }
}

impl Plugin for Sph {
    const INFO: PluginInfo = PluginInfo {
        name: SCHEME,
        summary: "SPH Laplacian Σ 2V_j (p_i − p_j) x_ij·∇W_ij/(r² + η²), Wendland C2 of support r_e, V = dr², normalised on the perfect lattice",
        reference: "Morris, J.P.; Fox, P.J.; Zhu, Y. Modeling low Reynolds number incompressible \
                    flows using SPH. J. Comput. Phys. 1997, 136, 214–226; Cummins, S.J.; \
                    Rudman, M. An SPH projection method. J. Comput. Phys. 1999, 152, 584–607",
    };
    type Params = SphParams;

    fn from_params(params: SphParams) -> Result<Self, Error> {
        check_param("eta", params.eta, 0.0..=1.0, " (units of h)")?;
        Ok(Self { params })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_params_checks_eta_and_the_kernel_names_parse() {
        assert!(Sph::from_params(SphParams::default()).is_ok());
        for eta in [-0.1, 1.5, f64::NAN] {
            let p = SphParams {
                eta,
                ..SphParams::default()
            };
            assert!(matches!(
                Sph::from_params(p),
                Err(Error::Parameter { ref name, .. }) if name == "eta"
            ));
        }
        #[derive(Deserialize)]
        struct Wrap {
            kernel: Kernel,
        }
        for (text, k) in [
            ("\"wendland-c2\"", Kernel::WendlandC2),
            ("\"cubic-spline\"", Kernel::CubicSpline),
            ("\"gaussian\"", Kernel::Gaussian),
        ] {
            let json = format!("{{\"kernel\": {text}}}");
            let w: Result<Wrap, _> = serde_json_like(&json);
            assert_eq!(w.map(|w| w.kernel), Ok(k));
        }
    }

    /// A minimal parser for `{"kernel": "<name>"}`, enough to check the serde names without a
    /// JSON dependency.
    fn serde_json_like<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
        use serde::de::IntoDeserializer;
        use serde::de::value::{Error as DeError, MapDeserializer};
        let value = text
            .split(':')
            .nth(1)
            .ok_or("no value")?
            .trim()
            .trim_end_matches('}')
            .trim()
            .trim_matches('"')
            .to_string();
        let map =
            MapDeserializer::<_, DeError>::new([("kernel", value.into_deserializer())].into_iter());
        T::deserialize(map).map_err(|e| e.to_string())
    }

    #[test]
    fn the_plugin_names_itself() {
        let s = Sph::from_params(SphParams::default()).unwrap();
        assert_eq!(Sph::INFO.name, "sph");
        assert!(s.prepare(&SchemeContext { dr: 0.1, re: 0.21 }).is_ok());
        assert!(s.prepare(&SchemeContext { dr: 0.0, re: 0.21 }).is_err());
    }
}

//! The registered treatment `"exact"`.

use bcbench_core::{
    Affine, BoundaryTreatment, Capabilities, Discretisation, Error, Ghost, Layout, Setup,
    Sharpness, SolutionError, check_param,
};

/// Parameters, as written in a manifest (every field optional).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExactParams {
    /// Lattice sites without a fluid particle down to `depth · r_e` outside the wall are
    /// ghosts. Default 1: a fluid particle lies inside Ω, so its support reaches at most
    /// `r_e` beyond the wall, and every stencil is complete.
    pub depth: f64,
}

impl Default for ExactParams {
    fn default() -> Self {
        Self { depth: 1.0 }
    }
}

/// Exact values on the lattice outside the fluid. See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct Exact {
    params: ExactParams,
}

impl ExactParams {
    /// `depth` must lie in `[1, 3]` (units of `r_e`).
    pub fn validate(&self) -> Result<(), Error> {
        check_param("depth", self.depth, 1.0..=3.0, " (units of r_e)")
    }
}

bcbench_core::validated_plugin!(Exact(ExactParams) {
    name: "exact",
    summary: "reference: the lattice continued past the wall with exact values (the interior scheme's own error)",
    reference: "bcbench reference treatment (no wall model: exact ghost values)",
});

impl BoundaryTreatment for Exact {
    /// Everything. It models no wall, so its layout is the paper's (Sun et al. 2023, Fig. 4),
    /// where the comparisons it is the floor of are run.
    fn capabilities(&self) -> Capabilities {
        Capabilities::all(
            Layout::VertexCentred,
            "no wall model; the paper's lattice (Sun et al. 2023, Fig. 4), where its floor is compared",
            // No wall model: nothing to break at a corner or in a gap.
            Sharpness::ANY,
        )
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let problem = setup.problem;
        let domain = &problem.domain;
        let particles = setup.particles;
        let dr = setup.ctx.dr;
        let depth = self.params.depth * setup.ctx.re;
        let mut disc = Discretisation::default();
        let mut inside = 0usize;
        for (x, s) in particles.empty_sites(domain, -depth - 1e-9 * dr) {
            let value = problem.solution.value(x);
            if !value.is_finite() {
                return Err(SolutionError::NotFinite {
                    quantity: "p",
                    value,
                    at: x,
                    place: "an exact ghost outside the domain".into(),
                }
                .into());
            }
            inside += usize::from(s > 0.0);
            disc.ghosts.push(Ghost {
                position: x,
                class: "exact",
                value: Affine {
                    terms: Vec::new(),
                    constant: value,
                },
            });
        }
        disc.diagnostics = vec![
            ("exact_ghosts".into(), disc.ghosts.len() as f64),
            ("exact_ghosts_inside".into(), inside as f64),
        ];
        Ok(disc)
    }
}

//! One layer of zero-gradient ghosts.
//!
//! Every fluid particle `i` closer than `width · dr` to the wall, with nearest boundary point
//! `x_b`, outward normal `n` there and distance `s_i`, gets one ghost
//!
//! ```text
//! x' = x_i + 2 s_i n,    p' = p_i.
//! ```
//!
//! The pair `(x_i, x')` is symmetric about `x_b`, so `(p' − p_i) / (2 s_i) = 0` is a central
//! difference of `∂p/∂n` at the wall: the Neumann condition of Eq. 2 with `q = 0`. The
//! ghosts add no unknown; the interior scheme simply sees them as neighbours.
//!
//! # note
//! Only homogeneous Neumann data are honoured: a problem with `q ≠ 0` or a Dirichlet piece is
//! [`Error::Unsupported`]. At a concave corner the mirror position may fall in the fluid, so
//! concave corners are not declared either.

use std::ops::Bound::{Excluded, Included};

use bcbench_core::{
    Affine, BoundaryProbe, BoundaryTreatment, Capabilities, Discretisation, Error, Ghost, Layout,
    NodeRef, Plugin, Setup, Sharpness, check_param,
};

/// Parameters, as written in a manifest (every field optional).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZeroGradientParams {
    /// Particles closer to the wall than `width · dr` get a ghost. Default 1.5: on a lattice
    /// aligned with the wall, exactly the first row of particles (at depth `dr`).
    pub width: f64,
}

impl Default for ZeroGradientParams {
    fn default() -> Self {
        Self { width: 1.5 }
    }
}

/// The zero-gradient ghost treatment. See the module documentation.
#[derive(Debug, Clone, Default)]
pub struct ZeroGradientGhost {
    params: ZeroGradientParams,
}

impl ZeroGradientParams {
    /// Checks the ranges: `width` must lie in (0, 3]. The registry calls it once, through
    /// `from_params`, so `discretise` may then trust its parameters.
    pub fn validate(&self) -> Result<(), Error> {
        check_param(
            "width",
            self.width,
            (Excluded(0.0), Included(3.0)),
            " (units of dr)",
        )
    }
}

// `Plugin` for a struct holding its validated parameters: `from_params` calls `validate`.
bcbench_core::validated_plugin!(ZeroGradientGhost(ZeroGradientParams) {
    name: "example-ghost",
    summary: "example: one layer of mirror ghosts copying the particle's pressure (dp/dn = 0)",
    reference: "bcbench plugin walkthrough; the mirror idea is Xie, Koshizuka & Oka 2004",
});

impl BoundaryTreatment for ZeroGradientGhost {
    fn capabilities(&self) -> Capabilities {
        // The harness skips, and reports, any case that needs an undeclared capability.
        // There is no default layout: every treatment says where its method puts the fluid.
        // This example runs on the paper's lattice, the first row a spacing from the wall.
        Capabilities {
            dirichlet: false,
            concave_corners: false,
            ..Capabilities::all(
                Layout::VertexCentred,
                "walkthrough example on the paper's lattice (Sun et al. 2023, Fig. 4)",
                // Its one layer of ghosts is laid the same way at any corner and in any gap.
                Sharpness::ANY,
            )
        }
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let problem = setup.problem;
        let unsupported = |message: String| Error::Unsupported {
            treatment: Self::INFO.name.into(),
            message,
        };
        if problem.has_dirichlet() {
            return Err(unsupported(
                "Dirichlet pieces: only dp/dn = 0 is imposed".into(),
            ));
        }
        let width = self.params.width * setup.ctx.dr;
        let mut disc = Discretisation::default();
        // Largest |q| and |∇p| seen at the wall: q must vanish to round-off.
        let (mut flux, mut gradient) = (0.0f64, 0.0f64);
        for (i, &x) in setup.particles.positions.iter().enumerate() {
            let wall = problem.domain.nearest(x);
            if wall.distance >= width {
                continue;
            }
            flux = flux.max(problem.flux(wall.point, wall.normal).abs());
            gradient = gradient.max(problem.solution.gradient(wall.point).norm());
            // Ghost values are affine in the unknowns: here just "the value of particle i".
            let value = Affine::node(NodeRef::Fluid(i));
            let position = x + 2.0 * wall.distance * wall.normal;
            disc.ghosts.push(Ghost {
                position,
                class: "ghost",
                value: value.clone(),
            });
            // The wall pressure is the mean of the pair, p_i again, read at the foot point.
            disc.probes.push(BoundaryProbe {
                position: wall.point,
                arc_length: wall.arc_length,
                value,
            });
        }
        // A zero datum evaluates to a few ulps of |∇p|; any genuine datum is far above 1e-8.
        if flux > 1e-8 * gradient {
            return Err(unsupported(format!(
                "non-zero Neumann data (|q| up to {flux:.3e})"
            )));
        }
        // Probes must be in arc-length order; the stable sort keeps particle order on ties.
        disc.probes
            .sort_by(|a, b| a.arc_length.total_cmp(&b.arc_length));
        disc.diagnostics
            .push(("ghosts".into(), disc.ghosts.len() as f64));
        Ok(disc)
    }
}

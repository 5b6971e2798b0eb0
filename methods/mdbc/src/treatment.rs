//! Boundary particles valued from their ghost nodes.

use bcbench_core::{
    Affine, BoundaryProbe, BoundaryTreatment, Capabilities, CellList, Discretisation, Error, Ghost,
    Plugin, Setup, Vec2,
};

use crate::MdbcParams;
use crate::interpolation::weights;
use bcbench_wall_sites::{Datum, boundary_datum, dummy_sites, foot};

/// The modified dynamic boundary condition of English et al. (2022). See the crate
/// documentation.
#[derive(Debug, Clone, Default)]
pub struct Mdbc {
    params: MdbcParams,
}

bcbench_core::validated_plugin!(Mdbc(MdbcParams) {
    name: "mdbc",
    summary: "boundary particles valued by corrected SPH at mirrored ghost nodes, plus the Neumann datum",
    reference: "English, Dominguez, Vacondio et al., Comp. Part. Mech. 9 (2022) 1-15, doi:10.1007/s40571-021-00403-3",
});

impl BoundaryTreatment for Mdbc {
    fn capabilities(&self) -> Capabilities {
        // Concave corners are untested: the mirror rules and the dummy averages near a notch
        // have not been measured, so they are not declared.
        Capabilities::CONVEX
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let problem = setup.problem;
        let particles = setup.particles;
        let dr = setup.ctx.dr;
        let radius = self.params.support * setup.ctx.re;
        let plane = self.params.plane * dr;
        let cells = CellList::new(&particles.positions, radius);
        let mut near = Vec::new();
        let interpolate = |x: Vec2, near: &mut Vec<usize>| {
            weights(&cells, x, radius, self.params.min_rcond, near).ok_or_else(|| {
                Error::Unsupported {
                    treatment: Self::INFO.name.into(),
                    message: format!(
                        "no fluid particle within the kernel radius {radius:.4e} of ({:.6}, {:.6})",
                        x.x, x.y
                    ),
                }
            })
        };
        let mut disc = Discretisation::default();
        let (mut vertex_feet, mut shepard, mut skipped) = (0usize, 0usize, 0usize);

        for x in dummy_sites(problem, particles, setup.ctx.re) {
            let foot = foot(problem, x, dr, plane);
            vertex_feet += usize::from(foot.vertex);
            let value = match foot.datum {
                // p_b = p_g + (x_b − x_g) · ∇p_g with the gradient along x_b − x_g (the
                // normal, or both normals at a vertex) taken from the data.
                Datum::Neumann { gradient } => {
                    let w = interpolate(foot.shifted, &mut near)?;
                    shepard += usize::from(w.shepard);
                    w.affine(1.0, gradient.dot(&(x - foot.shifted)))
                }
                // The foot is the midpoint of the particle and its ghost node.
                Datum::Dirichlet { value } => {
                    let w = interpolate(foot.mirror, &mut near)?;
                    shepard += usize::from(w.shepard);
                    w.affine(-1.0, 2.0 * value)
                }
            };
            disc.ghosts.push(Ghost {
                position: x,
                class: "boundary",
                value,
            });
        }

        // Wall pressure: the interpolated value at the boundary point, or the Dirichlet value.
        for b in problem.domain.sample_boundary(dr) {
            let value = match boundary_datum(problem, &b) {
                Datum::Dirichlet { value } => Affine {
                    terms: Vec::new(),
                    constant: value,
                },
                // A boundary point with no fluid particle in reach, or only a degenerate fit (the
                // triangle's 45° vertices), has no first-order pressure to report.
                Datum::Neumann { .. } => match interpolate(b.position, &mut near) {
                    Ok(w) if !w.shepard => w.affine(1.0, 0.0),
                    _ => {
                        skipped += 1;
                        continue;
                    }
                },
            };
            disc.probes.push(BoundaryProbe {
                position: b.position,
                arc_length: b.arc_length,
                value,
            });
        }
        disc.diagnostics = vec![
            ("boundary_particles".into(), disc.ghosts.len() as f64),
            ("boundary_particles_at_vertices".into(), vertex_feet as f64),
            ("shepard_fallbacks".into(), shepard as f64),
            ("probes_without_fit".into(), skipped as f64),
            ("kernel_radius_over_dr".into(), radius / dr),
        ];
        Ok(disc)
    }
}

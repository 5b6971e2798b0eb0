//! Fixed ghost particles valued at their mirror points.

use bcbench_core::{
    Affine, BoundaryProbe, BoundaryTreatment, Capabilities, CellList, Discretisation, Error, Ghost,
    Plugin, Setup, Vec2,
};

use crate::FixedGhostParams;
use crate::interpolation::weights;
use bcbench_wall_sites::{Datum, boundary_datum, dummy_sites, foot};

/// The fixed ghost particles of Marrone et al. (2011). See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct FixedGhost {
    params: FixedGhostParams,
}

bcbench_core::validated_plugin!(FixedGhost(FixedGhostParams) {
    name: "ghost",
    summary: "fixed ghost particles valued by MLS interpolation at their mirror points, plus the Neumann datum",
    reference: "Marrone, Antuono, Colagrossi, Colicchio, Le Touze & Graziani, Comput. Methods Appl. Mech. Engrg. 200 (2011) 1526-1542, doi:10.1016/j.cma.2010.12.016",
});

impl BoundaryTreatment for FixedGhost {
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
            weights(&cells, x, radius, self.params.min_rcond, near)
        };
        let none_near = |x: Vec2| Error::Unsupported {
            treatment: Self::INFO.name.into(),
            message: format!(
                "no fluid particle within the kernel radius {radius:.4e} of ({:.6}, {:.6})",
                x.x, x.y
            ),
        };
        let mut disc = Discretisation::default();
        let (mut vertex_feet, mut shepard, mut skipped) = (0usize, 0usize, 0usize);

        for x in dummy_sites(problem, particles, setup.ctx.re) {
            let foot = foot(problem, x, dr, plane);
            vertex_feet += usize::from(foot.vertex);
            let at = match foot.datum {
                Datum::Neumann { .. } => foot.shifted,
                Datum::Dirichlet { .. } => foot.mirror,
            };
            let w = interpolate(at, &mut near).ok_or_else(|| none_near(at))?;
            shepard += usize::from(w.shepard);
            let value = match foot.datum {
                // On a piece x − x_m is along the normal, so g · (x − x_m) = |x − x_m| q.
                Datum::Neumann { gradient } => w.affine(1.0, gradient.dot(&(x - at))),
                // The foot is the midpoint of the ghost and its mirror point.
                Datum::Dirichlet { value } => w.affine(-1.0, 2.0 * value),
            };
            disc.ghosts.push(Ghost {
                position: x,
                class: "ghost",
                value,
            });
        }

        // Wall pressure: the MLS value at the boundary point, or the Dirichlet value.
        for b in problem.domain.sample_boundary(dr) {
            let value = match boundary_datum(problem, &b) {
                Datum::Dirichlet { value } => Affine {
                    terms: Vec::new(),
                    constant: value,
                },
                // A boundary point with no fluid particle in reach, or only a degenerate fit (the
                // triangle's 45° vertices), has no first-order pressure to report.
                Datum::Neumann { .. } => match interpolate(b.position, &mut near) {
                    Some(w) if !w.shepard => w.affine(1.0, 0.0),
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
            ("ghosts".into(), disc.ghosts.len() as f64),
            ("ghosts_at_vertices".into(), vertex_feet as f64),
            ("shepard_fallbacks".into(), shepard as f64),
            ("probes_without_fit".into(), skipped as f64),
            ("kernel_radius_over_dr".into(), radius / dr),
        ];
        Ok(disc)
    }
}

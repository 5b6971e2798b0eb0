//! Dummy particles with Adami's pressure: a kernel average of extrapolated fluid pressures.

use bcbench_core::{
    Affine, BoundaryTreatment, Capabilities, CellList, Discretisation, Error, Ghost, Layout,
    Plugin, Setup, Sharpness, Vec2,
};

use crate::AdamiParams;
use bcbench_wall_sites::fit::shepard;
use bcbench_wall_sites::{Datum, dummy_sites, probes, site_datum};

/// The dummy-particle wall of Adami, Hu & Adams (2012). See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct Adami {
    params: AdamiParams,
}

bcbench_core::validated_plugin!(Adami(AdamiParams) {
    name: "adami",
    summary: "dummy particles: kernel average of fluid pressures extrapolated with the Neumann datum",
    reference: "Adami, Hu & Adams, J. Comput. Phys. 231 (2012) 7057-7075, doi:10.1016/j.jcp.2012.05.005",
    tuning: &crate::params::TUNING,
});

/// The kernel average of the fluid pressures around `x`, each extrapolated to `x` with
/// `gradient` (Eq. 27 with `∇p` for the momentum term): the Shepard weights `c_f = W_f / Σ W`
/// and the constant `Σ_f c_f g · (x − x_f)`, as an affine function of the fluid unknowns.
/// `None` when no fluid particle lies inside the kernel.
fn extrapolated_average(
    cells: &CellList,
    x: Vec2,
    gradient: Vec2,
    radius: f64,
    near: &mut Vec<usize>,
) -> Option<Affine> {
    let w = shepard(cells, x, radius, near)?;
    let pts = cells.points();
    let constant = w
        .terms
        .iter()
        .map(|&(f, c)| c * gradient.dot(&(x - pts[f])))
        .sum();
    Some(w.affine(1.0, constant))
}

/// Where Adami et al. place the fluid, as `bcbench methods` prints it.
const ADAMI_PLACEMENT: &str = "Adami et al. 2012, Sec. 6 (hydrostatic tank): fluid dx/2 from the wall; PySPH pysph/examples/hydrostatic_tank.py";

impl BoundaryTreatment for Adami {
    fn capabilities(&self) -> Capabilities {
        // Concave corners are untested: the mirror rules and the dummy averages near a notch
        // have not been measured, so they are not declared. The placement is the one of the
        // paper's hydrostatic tank as PySPH ships it (see the README, "Placement").
        // Dummy particles are laid and valued the same way at any corner and in any gap
        // (README, "Sharp corners and thin gaps").
        Capabilities::convex(Layout::CellCentred, ADAMI_PLACEMENT, Sharpness::ANY)
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let problem = setup.problem;
        let particles = setup.particles;
        let dr = setup.ctx.dr;
        let radius = self.params.support * setup.ctx.re;
        let cells = CellList::new(&particles.positions, radius);
        let mut near = Vec::new();
        let mut disc = Discretisation::default();
        let (mut vertex_feet, mut dirichlet) = (0usize, 0usize);

        for x in dummy_sites(problem, particles, setup.ctx.re) {
            let foot = site_datum(problem, x, dr);
            vertex_feet += usize::from(foot.vertex);
            let value = match foot.datum {
                Datum::Dirichlet { value } => {
                    dirichlet += 1;
                    Affine::constant(value)
                }
                Datum::Neumann { gradient } => extrapolated_average(
                    &cells, x, gradient, radius, &mut near,
                )
                .ok_or_else(|| Error::Unsupported {
                    treatment: Self::INFO.name.into(),
                    message: format!(
                        "dummy at ({:.6}, {:.6}) has no fluid particle within the \
                                 kernel radius {radius:.4e}",
                        x.x, x.y
                    ),
                })?,
            };
            disc.ghosts.push(Ghost {
                position: x,
                class: "dummy",
                value,
            });
        }

        // Wall pressure: the same average at the boundary point, or the Dirichlet value. A
        // boundary point with no fluid in reach (a sharp corner on a coarse lattice) has no
        // pressure to report.
        (disc.probes, _) = probes(problem, dr, |b, gradient| {
            extrapolated_average(&cells, b.position, gradient, radius, &mut near)
        });
        disc.diagnostics = vec![
            ("dummies".into(), disc.ghosts.len() as f64),
            ("dummies_at_vertices".into(), vertex_feet as f64),
            ("dummies_dirichlet".into(), dirichlet as f64),
            ("kernel_radius_over_dr".into(), radius / dr),
        ];
        Ok(disc)
    }
}

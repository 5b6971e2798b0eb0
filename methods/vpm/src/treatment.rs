//! Wall and dummy particles on the fluid lattice, and their closures.

use bcbench_core::{
    Affine, BoundaryProbe, BoundaryTreatment, Capabilities, CellList, Closure, ConditionKind,
    Discretisation, Error, ExtraNode, Ghost, Layout, NodeRef, Row, Setup, Sharpness, Vec2,
};

use crate::{DummyRule, VpmParams};

/// The virtual particle method. See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct Vpm {
    params: VpmParams,
}

bcbench_core::validated_plugin!(Vpm(VpmParams) {
    name: "vpm",
    summary: "virtual particles: PPE wall particles plus dummy layers copying the wall pressure",
    reference: "Koshizuka & Oka, Nucl. Sci. Eng. 123 (1996) 421-434",
    tuning: &crate::params::TUNING,
});

/// A lattice site next to the wall.
struct Site {
    position: Vec2,
    signed_distance: f64,
}

impl BoundaryTreatment for Vpm {
    /// Everything. Its natural layout is Koshizuka and Oka's: wall particles on the wall, on
    /// the fluid lattice continued across it, and dummy particles behind them.
    fn capabilities(&self) -> Capabilities {
        Capabilities::all(
            Layout::VertexCentred,
            "Koshizuka & Oka 1996: wall particles on the wall, dummy particles behind, on the fluid lattice",
            // Wall and dummy particles are laid the same way at any corner and in any gap
            // (README, "Sharp corners and thin gaps").
            Sharpness::ANY,
        )
    }

    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let problem = setup.problem;
        let domain = &problem.domain;
        let particles = setup.particles;
        let dr = setup.ctx.dr;
        let depth = self.params.dummy_depth * setup.ctx.re;
        let wall_limit = -self.params.wall_depth * dr - 1e-9 * dr;

        // Every lattice site within the dummy depth of Γ that carries no fluid particle.
        let mut walls = Vec::new();
        let mut dummies = Vec::new();
        let dummy_limit = -depth - 1e-9 * dr;
        for (x, s) in particles.empty_sites(domain, wall_limit.min(dummy_limit)) {
            let site = Site {
                position: x,
                signed_distance: s,
            };
            if s >= wall_limit {
                walls.push(site);
            } else if s >= dummy_limit {
                dummies.push(site);
            }
        }

        // Wall particles: unknowns closed by the PPE on Neumann walls, p̄ on Dirichlet walls.
        let mut disc = Discretisation::default();
        let mut wall_flux = Vec::with_capacity(walls.len());
        let mut wall_normal = Vec::with_capacity(walls.len());
        let mut probes = Vec::with_capacity(walls.len());
        for (k, w) in walls.iter().enumerate() {
            let foot = domain.nearest(w.position);
            let (closure, q) = match problem.condition(foot.piece) {
                ConditionKind::Neumann => {
                    (Closure::Interior, problem.flux(foot.point, foot.normal))
                }
                ConditionKind::Dirichlet => (
                    Closure::Equation(Row {
                        terms: vec![(NodeRef::Extra(k), 1.0)],
                        rhs: problem.dirichlet(w.position),
                    }),
                    0.0,
                ),
            };
            wall_flux.push(q);
            wall_normal.push(foot.normal);
            probes.push(BoundaryProbe {
                position: w.position,
                arc_length: foot.arc_length,
                value: Affine::node(NodeRef::Extra(k)),
            });
            disc.extra.push(ExtraNode {
                position: w.position,
                class: "wall",
                visible: true,
                closure,
            });
        }
        probes.sort_by(|a, b| a.arc_length.total_cmp(&b.arc_length));
        disc.probes = probes;

        // Dummy particles: the nearest wall (or fluid) particle's pressure plus q δ.
        // Equidistant sources (a dummy beyond a 45° wall has two wall particles) are
        // averaged: breaking the tie to one side would copy a tangentially shifted value and
        // bias the wall flux by O(1).
        let wall_pos: Vec<Vec2> = walls.iter().map(|w| w.position).collect();
        let wall_radius = depth + 2.0 * dr;
        let from_wall = |d: &Site, k: usize| {
            let delta = (d.position - walls[k].position).dot(&wall_normal[k]);
            (NodeRef::Extra(k), wall_flux[k], delta)
        };
        let all: Vec<&Site> = dummies.iter().collect();
        let mut dummies_from_walls = 0;
        disc.ghosts = match self.params.dummy_rule {
            DummyRule::Wall => dummy_ghosts(&all, &wall_pos, wall_radius, dr, from_wall).0,
            DummyRule::Fluid => {
                // The normal and the datum at the dummy's own foot on Γ; q = 0 on Dirichlet.
                let positions = &particles.positions;
                let (mut ghosts, orphans) =
                    dummy_ghosts(&all, positions, depth + 3.0 * dr, dr, |d, k| {
                        let foot = domain.nearest(d.position);
                        let q = match problem.condition(foot.piece) {
                            ConditionKind::Neumann => problem.flux(foot.point, foot.normal),
                            ConditionKind::Dirichlet => 0.0,
                        };
                        let delta = (d.position - positions[k]).dot(&foot.normal);
                        (NodeRef::Fluid(k), q, delta)
                    });
                // A dummy with no fluid particle within reach (near the tip of an acute
                // wedge, where the fluid ends many spacings from the wall) copies its
                // nearest wall particle, Koshizuka and Oka's rule: without it the wall
                // particles at the tip lose their neighbours.
                let (from_walls, _) = dummy_ghosts(&orphans, &wall_pos, wall_radius, dr, from_wall);
                dummies_from_walls = from_walls.len();
                ghosts.extend(from_walls);
                ghosts
            }
        };
        let on_boundary = walls
            .iter()
            .filter(|w| w.signed_distance.abs() <= 1e-9 * dr)
            .count();
        disc.diagnostics = vec![
            ("wall_particles".into(), walls.len() as f64),
            ("wall_particles_on_boundary".into(), on_boundary as f64),
            ("dummy_particles".into(), disc.ghosts.len() as f64),
            ("dummies_from_walls".into(), dummies_from_walls as f64),
        ];
        Ok(disc)
    }
}

/// One ghost per dummy that has a source within `radius`: the average over its nearest
/// sources `k` (within 1e-9 dr of the nearest) of `p(node) + q δ`, where
/// `(node, q, δ) = copy(dummy, k)`; and the dummies that have none, in order.
fn dummy_ghosts<'a>(
    dummies: &[&'a Site],
    sources: &[Vec2],
    radius: f64,
    dr: f64,
    copy: impl Fn(&Site, usize) -> (NodeRef, f64, f64),
) -> (Vec<Ghost>, Vec<&'a Site>) {
    let cells = CellList::new(sources, dr);
    let mut near = Vec::new();
    let mut tied = Vec::new();
    let mut ghosts = Vec::new();
    let mut orphans = Vec::new();
    for &d in dummies {
        nearest(&cells, d.position, radius, 1e-9 * dr, &mut near, &mut tied);
        if tied.is_empty() {
            orphans.push(d);
            continue;
        }
        let share = 1.0 / tied.len() as f64;
        let mut value = Affine::default();
        for &k in &tied {
            let (node, q, delta) = copy(d, k);
            value.terms.push((node, share));
            value.constant += share * q * delta;
        }
        ghosts.push(Ghost {
            position: d.position,
            class: "dummy",
            value,
        });
    }
    (ghosts, orphans)
}

/// Writes into `out` the points of `cells` nearest to `x`, within `tol` of the smallest
/// distance, searching within `radius`; in ascending index order.
fn nearest(
    cells: &CellList,
    x: Vec2,
    radius: f64,
    tol: f64,
    buf: &mut Vec<usize>,
    out: &mut Vec<usize>,
) {
    out.clear();
    cells.within(x, radius, buf);
    let pts = cells.points();
    let best = buf
        .iter()
        .map(|&k| (pts[k] - x).norm())
        .fold(f64::INFINITY, f64::min);
    out.extend(
        buf.iter()
            .copied()
            .filter(|&k| (pts[k] - x).norm() <= best + tol),
    );
}

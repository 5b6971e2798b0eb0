//! bcbench-exact: the reference boundary treatment `"exact"`, which gives every wall site the
//! exact pressure, so that the solved error is the interior scheme's alone (README).
//!
//! The wall sites are those of [`bcbench_wall_sites::dummy_sites`]: the lattice nodes without
//! a fluid particle, no deeper than `r_e` outside Γ, with a fluid particle within `r_e`. Each
//! is a ghost (a visible point that adds no unknown) with the value
//!
//! ```text
//! Dirichlet pieces present:  p_g = p_exact(x_g)
//! pure Neumann problem:      p_g = p_i + p_exact(x_g) − p_exact(x_i)
//! ```
//!
//! where `i` is the fluid particle nearest to the site (lowest index on ties). In the
//! pure-Neumann case the pressure is fixed only up to a constant, and the discrete operator
//! must keep `A·1 = 0` for the core's bordered solve: tying each site to its nearest particle
//! keeps that, and the tie carries the exact difference, so the wall closure is exact for every
//! field (a Neumann condition with exact data of every order). Tying every site to one
//! particle instead would impose Dirichlet data offset by that particle's error, which the
//! discrete problem cannot satisfy (the bordered solve's multiplier absorbs the mismatch and
//! pollutes the solution: measured order 1.6 instead of 2).
//!
//! # note
//! This treatment reads the exact solution away from the boundary data: it is a reference for
//! the report ("what the interior scheme alone gives"), not a method a particle code can use.

#![deny(missing_docs)]

use bcbench_core::{
    Affine, BoundaryProbe, BoundaryTreatment, CellList, Discretisation, Error, Ghost, NodeRef,
    Plugin, PluginInfo, Setup, Vec2,
};

/// Parameters: none (an empty table).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExactParams {}

/// The exact-wall reference treatment. See the crate documentation.
#[derive(Debug, Clone, Default)]
pub struct ExactWall;

impl Plugin for ExactWall {
    const INFO: PluginInfo = PluginInfo {
        name: "exact",
        summary: "reference: lattice wall sites carrying the exact pressure (the interior scheme alone)",
        reference: "bcbench reference treatment; not a published wall treatment",
    };
    type Params = ExactParams;

    fn from_params(_: ExactParams) -> Result<Self, Error> {
        Ok(Self)
    }
}

impl ExactWall {
    /// The value of a point `x` in terms of the unknowns (see the crate documentation).
    fn value(setup: &Setup<'_>, cells: &CellList, x: Vec2) -> Affine {
        let exact = &setup.problem.solution;
        if setup.problem.is_pure_neumann() {
            let positions = &setup.particles.positions;
            let mut near = Vec::new();
            let mut r = setup.ctx.re;
            cells.within(x, r, &mut near);
            while near.is_empty() {
                // A probe can lie farther than r_e from every particle only on thin features.
                r *= 2.0;
                cells.within(x, r, &mut near);
            }
            let i = near
                .iter()
                .copied()
                .min_by(|&a, &b| {
                    let (da, db) = ((positions[a] - x).norm(), (positions[b] - x).norm());
                    da.total_cmp(&db).then(a.cmp(&b))
                })
                .unwrap_or(0);
            Affine {
                terms: vec![(NodeRef::Fluid(i), 1.0)],
                constant: exact.value(x) - exact.value(positions[i]),
            }
        } else {
            Affine {
                terms: Vec::new(),
                constant: exact.value(x),
            }
        }
    }
}

impl BoundaryTreatment for ExactWall {
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        if setup.particles.positions.is_empty() {
            return Err(Error::Unsupported {
                treatment: Self::INFO.name.into(),
                message: "no fluid particle".into(),
            });
        }
        let mut disc = Discretisation::default();
        let cells = CellList::new(&setup.particles.positions, setup.ctx.re);
        let sites = bcbench_wall_sites::dummy_sites(setup.problem, setup.particles, setup.ctx.re);
        for x in sites {
            disc.ghosts.push(Ghost {
                position: x,
                class: "exact",
                value: Self::value(setup, &cells, x),
            });
        }
        for b in setup.problem.domain.sample_boundary(setup.ctx.dr) {
            disc.probes.push(BoundaryProbe {
                position: b.position,
                arc_length: b.arc_length,
                value: Self::value(setup, &cells, b.position),
            });
        }
        disc.diagnostics
            .push(("exact sites".into(), disc.ghosts.len() as f64));
        Ok(disc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plugin_names_itself_and_takes_no_parameter() {
        assert_eq!(ExactWall::INFO.name, "exact");
        assert!(ExactWall::from_params(ExactParams::default()).is_ok());
    }
}

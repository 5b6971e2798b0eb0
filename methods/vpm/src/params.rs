//! Tuning parameters of the virtual particle method.

use bcbench_core::{Error, ParamValue, SearchRange, TunedParam, Tuning, check_param};

/// Parameters of [`crate::Vpm`]. Every field has a default; a manifest may set any of them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VpmParams {
    /// Lattice sites that carry no fluid particle and lie no further than
    /// `wall_depth · dr` outside Γ are wall particles. Default 0.5 (also the tuning protocol's value):
    /// on the paper's box the wall particles are exactly the lattice nodes on the walls; on a
    /// slanted or curved wall they form the usual lattice staircase. With the default
    /// clearance 0.5, at least 0.5 leaves every straight wall a row of wall particles.
    pub wall_depth: f64,
    /// Depth of the dummy region outside the wall, in units of `r_e`. Default 1: every fluid or
    /// wall particle's support is full (the tuning protocol's 1.25 is not adopted).
    pub dummy_depth: f64,
    /// Whose pressure a dummy particle copies. Default [`DummyRule::Wall`].
    pub dummy_rule: DummyRule,
}

/// Whose pressure a dummy particle copies (plus the Neumann correction `q δ`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DummyRule {
    /// The nearest wall particle (Koshizuka and Oka; the default).
    #[default]
    Wall,
    /// The nearest fluid particle (Sun et al. 2023, Introduction; the tuning protocol's
    /// choice, not adopted: see the crate README).
    Fluid,
}

/// What the tuning protocol searches: the dummy rule (the sources differ: Koshizuka & Oka
/// copy the wall particle, Sun et al. 2023's Introduction the fluid particle), the depth of
/// the dummy layers and the depth below which an empty site is a wall particle.
pub const TUNING: Tuning = Tuning {
    tuned: &[
        TunedParam {
            name: "dummy_rule",
            range: SearchRange::Choice(&[ParamValue::Name("wall"), ParamValue::Name("fluid")]),
            why: "the two sources copy different particles' pressures into the dummies",
        },
        TunedParam {
            name: "dummy_depth",
            range: SearchRange::Real {
                lo: 0.5,
                hi: 1.5,
                step: 0.05,
            },
            why: "the sources fill 'enough' dummy layers; half to one and a half r_e",
        },
        TunedParam {
            name: "wall_depth",
            range: SearchRange::Real {
                lo: 0.5,
                hi: 0.75,
                step: 0.05,
            },
            why: "the sources place wall particles on the wall of a box; off the lattice the \
                  depth of the staircase is open, but below 1 - clearance (0.5 at the default \
                  clearance) a straight wall can have no wall particle at all, and its \
                  Dirichlet datum is lost (a first search from 0.25 chose 0.4, singular on the \
                  cell-centred Dirichlet box)",
        },
    ],
    fixed: &[],
};

impl Default for VpmParams {
    fn default() -> Self {
        Self {
            wall_depth: 0.5,
            dummy_depth: 1.0,
            dummy_rule: DummyRule::Wall,
        }
    }
}

impl VpmParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), Error> {
        check_param("wall_depth", self.wall_depth, 0.0..1.0, " (units of dr)")?;
        check_param(
            "dummy_depth",
            self.dummy_depth,
            0.0..=3.0,
            " (units of r_e)",
        )
    }
}

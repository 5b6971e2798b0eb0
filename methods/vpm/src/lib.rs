//! The virtual particle method (VPM) of Koshizuka and Oka (1996), the paper's reference
//! wall treatment (Sun et al. 2023, Section 1 and 3.1), as a bcbench boundary plugin.
//!
//! - *Wall particles* are the lattice sites on (or just outside) the boundary that carry no
//!   fluid particle. On Neumann pieces each carries an unknown closed by the interior
//!   scheme's PPE row (Eq. 1 discretised by Eq. 20 for MPS); on Dirichlet pieces its value is
//!   prescribed.
//! - *Dummy particles* fill the lattice outside the wall to a depth `r_e`. They carry no
//!   unknown: each copies the pressure of its nearest wall particle `w` (the average of the
//!   equally near ones), plus `q_w δ` where `δ = (x_d − x_w)·n_w` is its normal offset, so
//!   that non-zero Neumann data enter. With `dummy_rule = "fluid"` a dummy copies its
//!   nearest fluid particle instead, as the paper's introduction describes VPM.
//!
//! The dummies make the support of near-wall particles complete, but the wall condition
//! enters only through the copy rule, which is first-order accurate in `dr`: this is the
//! limitation the paper measures (MPS-VPM orders ≈ 1 in Table 1).
//!
//! Layouts. Wall and dummy particles are lattice sites of the fluid lattice (its origin and
//! offset included), so the treatment follows any shift of the lattice. On the vertex-centred
//! box they are the nodes on the walls. On the cell-centred lattice no site lies on a
//! lattice-aligned wall: the wall particles are then the first row outside, at `s = −dr/2`
//! (within `wall_depth`), which is the staircase VPM builds on every oblique wall anyway. Off-
//! lattice wall particles on the wall line itself would not be VPM: its dummies and the
//! wall particles' own PPE rows assume the lattice. The order stays one (measured on cubics:
//! 0.6–1.2, `experiments/boundary-order.toml`).
#![deny(missing_docs)]

pub use params::{DummyRule, VpmParams};
pub use treatment::Vpm;

mod params;
mod treatment;

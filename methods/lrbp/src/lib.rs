//! Local regular-distributed background particles (LRBP, Sun et al. 2023, Section 2) as a
//! bcbench boundary plugin, usable with any interior scheme (LS-LRBP, MPS-LRBP).
//!
//! A regular lattice of *background particles* straddles the wall Γ (Section 2.2). Their
//! pressures are extra unknowns, closed by one equation each (Section 2.4.1):
//!
//! - G nodes (on or just outside Γ): the weak-form balance of Eq. 6 over the disc sector
//!   centred at the node's anchor on Γ (Fig. 1a, 1d), or Dirichlet collocation;
//! - D nodes (inside, near Γ): the balance of Eq. 6 over the disc around the node, cut by Γ
//!   where it reaches it (Fig. 1b, 1e);
//! - M nodes (overlapping the fluid): the interior scheme over the fluid particles (Fig. 1c).
//!
//! Gradients in the balances come from the biquadratic 9-node cell ([`Q2Cell`], Fig. 2);
//! line and area integrals use Gauss–Legendre rules ([`GaussLegendre`], Eq. 7–9). Fluid
//! particles in the band near the wall carry no unknown: their pressure is interpolated
//! from the background, and the interior scheme sees them as ordinary neighbours.
//!
//! Entry point: [`Lrbp`], configured by [`LrbpParams`]. The crate README states every
//! equation and choice.
#![deny(missing_docs)]

pub use params::LrbpParams;
pub use quadrature::GaussLegendre;
pub use shape::Q2Cell;
pub use treatment::Lrbp;

mod anchors;
mod balance;
mod closure;
mod cluster;
mod lattice;
mod params;
mod quadrature;
mod region;
mod shape;
mod treatment;

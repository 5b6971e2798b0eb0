//! bcbench-adami: the dummy-particle wall of Adami, Hu & Adams, J. Comput. Phys. 231 (2012)
//! 7057–7075, for the pressure Poisson equation.
//!
//! Dummy particles fill the lattice in the wall region (the nodes that
//! carry no fluid particle and are seen by some fluid stencil). Each dummy `w` takes the
//! kernel-weighted average of the fluid pressures around it, each extrapolated to the dummy
//! with the part of the gradient the boundary data fix (their Eq. 27 with the momentum term
//! read as `∇p`):
//!
//! ```text
//! p_w = Σ_f W_wf [p_f + g_w · (x_w − x_f)] / Σ_f W_wf,    g_w = q n  (Neumann foot)
//! p_w = p̄(x_foot)                                            (Dirichlet foot)
//! ```
//!
//! The dummy sites, their feet and the data there come from `bcbench-wall-sites` (the lattice
//! wall region shared with `mdbc` and `ghost`).
//!
//! Every dummy is a ghost: an affine function of fluid unknowns, no unknown of its own. It is
//! configured by [`AdamiParams`] and registered as `"adami"`. See the crate README for the
//! mapping onto the paper and the measured orders.
#![deny(missing_docs)]

pub use params::AdamiParams;
pub use treatment::Adami;

mod params;
mod treatment;

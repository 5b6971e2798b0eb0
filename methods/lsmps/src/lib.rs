//! bcbench-lsmps: the least squares moving particle semi-implicit (LSMPS) interior scheme of
//! Tamai & Koshizuka (2014), type A (every neighbour is a plain data point), second order.
//!
//! - [`Prepared`]: the scheme prepared for one spacing and support radius; its
//!   [`Prepared::fit`] writes the weights of `∂²f/∂x² + ∂²f/∂y²` from the weighted
//!   least-squares fit on the scaled monomials `p(x_ij / r_s)` (README, Eq. L1–L6);
//! - [`Lsmps`]: the registered interior scheme `"lsmps"`, configured by [`LsmpsParams`].
#![deny(missing_docs)]

pub use plugin::{Lsmps, LsmpsParams};
pub use stencil::Prepared;

mod plugin;
mod stencil;

//! bcbench-sph: the SPH Laplacian of incompressible SPH projection methods (Morris, Fox & Zhu
//! 1997; Cummins & Rudman 1999).
//!
//! - [`Kernel`]: the smoothing kernel (Wendland C2 by default, cubic spline, Gaussian) with its
//!   smoothing length tied to the support radius `r_e`;
//! - [`Prepared`]: the scheme prepared for one spacing and support radius; its
//!   [`Prepared::laplacian`] writes the weights of
//!   `Σ_j 2 V_j (p_i − p_j) (x_ij·∇_i W_ij)/(|x_ij|² + η²)` (README, Eq. S1);
//!   with the lattice normalisation of [`Normalisation`] (README, Eq. S5);
//! - [`Sph`]: the registered interior scheme `"sph"`, configured by [`SphParams`].
#![deny(missing_docs)]

pub use kernel::Kernel;
pub use plugin::{Normalisation, Sph, SphParams};
pub use stencil::Prepared;

mod kernel;
mod plugin;
mod stencil;

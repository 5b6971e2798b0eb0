//! The mirror-particle wall treatment of Xie, Koshizuka and Oka (2004), the paper's ref. 16
//! (Sun et al. 2023, Section 1), as a bcbench boundary plugin.
//!
//! Every fluid particle near the wall gets *images*: copies reflected across the wall whose
//! pressure is an affine function of the particle's own pressure and the boundary data of
//! Eq. 2. Images carry no unknown; they are visible neighbours of the interior scheme's
//! stencils, so near-wall particles see a full support. At convex corners a particle also
//! gets its image across the other piece and its point image through the vertex.
//!
//! - [`Mirror`]: the registered treatment `"mirror"`, configured by [`MirrorParams`];
//! - the geometry of reflections lives in `reflection`, the image values in `images`, the
//!   wall read-back in `probes`, and the test that declines an interior scheme which cannot
//!   use off-lattice images (MPS or SPH next to an arc) in `consistency`.
#![deny(missing_docs)]

pub use params::MirrorParams;
pub use treatment::Mirror;

mod consistency;
mod images;
mod params;
mod probes;
mod reflection;
mod treatment;

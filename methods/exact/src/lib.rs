//! bcbench-exact: the reference boundary treatment `"exact"`.
//!
//! The fluid lattice is continued outside the domain as far as the interior scheme's support
//! reaches. Every site of that extension that carries no fluid particle (the sites on and
//! beyond the wall, and those removed by the wall clearance) becomes a ghost whose value is
//! the exact solution there: a known constant, no unknown. Every fluid particle then sees a
//! complete lattice stencil, and no boundary condition is discretised at all.
//!
//! The error of a run is therefore the interior scheme's alone: its truncation error on the
//! lattice and the propagation of that error through the solve. Dividing another treatment's
//! error by it (the *exact floor*) shows how much the wall treatment adds.
//!
//! Because the ghosts fix the pressure level, a pure-Neumann problem needs no border: the
//! rows do not annihilate constants, and the core solves the plain system.
#![deny(missing_docs)]

pub use treatment::{Exact, ExactParams};

mod treatment;

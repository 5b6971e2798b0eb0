//! End-to-end tests of LRBP through the core's assemble / solve / evaluate pipeline.

mod support;

mod acute;
mod concave;
mod convergence;
mod mixed;
mod patch;
mod placement;
mod plumbing;

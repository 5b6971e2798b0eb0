//! End-to-end tests of the mirror treatment: discretise, assemble, solve, evaluate.

mod consistency;
mod convergence;
mod declines;
mod natural_layout;
mod support;

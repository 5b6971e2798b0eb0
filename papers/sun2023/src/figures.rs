//! The paper's figures, drawn with the report machinery ([`bcbench_report::figure`]).
//!
//! | file | paper | what |
//! |---|---|---|
//! | `fig4-layout` | Fig. 4 | particle kinds of the box at the coarsest grid, per treatment |
//! | `fig5-convergence` | Fig. 5 | L2 and L∞ errors against dr, log-log, with slopes 1 and 2 |
//! | `fig6-layout-irregular` | Fig. 6 | a perturbed layout, per treatment |
//! | `fig7-seeds` | Fig. 7 | L2 error per seed, and box plots next to the paper's ranges |
//! | `fig8-maps` | Fig. 8 | pressure and error maps of one perturbed layout, VPM and LRBP |
//! | `fig9-layout-shapes` | Fig. 9 | particle kinds of the triangle and the quarter disc |
//! | `fig10-boundary` | Fig. 10 | boundary pressure against boundary-point index, with the exact one |
//! | `fig11-error-maps` | Fig. 11 | error maps of the two shapes, VPM and LRBP |
//!
//! Entry point: [`draw_figures`].
//!
//! # note
//! A figure whose runs are missing from the logs is left out.

use std::path::Path;

use crate::LoggedRun;

pub use bcbench_report::figure::*;
pub use boundary::boundary_figure;
pub use convergence::convergence_figure;
pub use maps::{error_maps_figure, layout_figure, pressure_maps_figure};
pub use seeds::seeds_figure;

mod boundary;
mod convergence;
mod maps;
mod seeds;

/// Draws every figure whose runs are in the logs into `dir`.
pub fn draw_figures(
    convergence: &[LoggedRun],
    irregular: &[LoggedRun],
    shapes: &[LoggedRun],
    levels: &[(&crate::tables::PaperMethod, crate::tables::PaperLevels)],
    dir: &Path,
) -> Result<Vec<FigureFile>, FigureError> {
    let mut out = Vec::new();
    let mut push = |f: Option<FigureFile>| {
        if let Some(f) = f {
            out.push(f);
        }
    };
    push(layout_figure(convergence, LayoutStudy::Box, dir)?);
    push(convergence_figure(convergence, dir)?);
    push(layout_figure(irregular, LayoutStudy::Irregular, dir)?);
    push(seeds_figure(irregular, levels, dir)?);
    push(pressure_maps_figure(irregular, dir)?);
    push(layout_figure(shapes, LayoutStudy::Shapes, dir)?);
    push(boundary_figure(shapes, dir)?);
    push(error_maps_figure(shapes, dir)?);
    Ok(out)
}

/// Which layout figure to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutStudy {
    /// Fig. 4: the box at its coarsest grid.
    Box,
    /// Fig. 6: the box with perturbed particles, first seed.
    Irregular,
    /// Fig. 9: the triangle and the quarter disc.
    Shapes,
}

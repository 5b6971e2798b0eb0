//! Fig. 10: the pressure read back at the treatment's boundary points, in arc-length order,
//! against the exact pressure there.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    Backend, Drawn, FigureError, FigureFile, Page, Plot, TickFormat, colour, find, frame,
    labelled_line, legend, mesh, render,
};
use crate::{LoggedRun, RunRecord, Status};

struct Panel {
    title: String,
    exact: Vec<f64>,
    numerical: Vec<f64>,
    colour: RGBColor,
}

struct Boundary {
    panels: Vec<Panel>,
    cols: usize,
}

impl Panel {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let values = self
            .exact
            .iter()
            .chain(&self.numerical)
            .filter(|v| v.is_finite());
        let (lo, hi) = values.fold((f64::MAX, f64::MIN), |a, v| (a.0.min(*v), a.1.max(*v)));
        let pad = 0.08 * (hi - lo).max(1e-12);
        let n = self.exact.len().max(1) as f64;
        let mut chart = frame(area, &self.title, (17, 10), (40, 60))
            .build_cartesian_2d(0.0..n + 1.0, lo - pad..hi + pad)?;
        let desc = ("boundary point (in arc-length order)", "pressure");
        let ticks: (TickFormat<'_>, TickFormat<'_>) =
            (&|v| format!("{v:.0}"), &|v| format!("{v:.3}"));
        mesh(&mut chart, desc, ticks, (12, 14)).draw()?;
        let exact: Vec<(f64, f64)> = self
            .exact
            .iter()
            .enumerate()
            .map(|(i, v)| (i as f64 + 1.0, *v))
            .collect();
        labelled_line(&mut chart, exact, (BLACK, 2, 0), "exact")?;
        let col = self.colour;
        chart
            .draw_series(
                self.numerical
                    .iter()
                    .enumerate()
                    .map(|(i, v)| Circle::new((i as f64 + 1.0, *v), 3, col.filled())),
            )?
            .label("numerical")
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
        legend(&mut chart, SeriesLabelPosition::UpperRight, 0.85, 12)
    }
}

impl Plot for Boundary {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        let rows = self.panels.len().div_ceil(self.cols);
        for (panel, area) in self
            .panels
            .iter()
            .zip(&root.split_evenly((rows, self.cols)))
        {
            panel.draw(area)?;
        }
        Ok(())
    }
}

/// Fig. 10 from the shapes runs: per problem, MPS-VPM and MPS-LRBP (`None` if no run has
/// boundary probes).
pub fn boundary_figure(runs: &[LoggedRun], dir: &Path) -> Result<Option<FigureFile>, FigureError> {
    let mut problems: Vec<&str> = Vec::new();
    for (r, _) in runs.iter().filter(|(r, _)| r.status == Status::Ok) {
        if !problems.contains(&r.problem.as_str()) {
            problems.push(&r.problem);
        }
    }
    let mut panels = Vec::new();
    for p in problems {
        for (k, b) in ["vpm", "lrbp"].iter().enumerate() {
            let pick = |r: &RunRecord| r.problem == p && r.boundary == *b && r.interior == "mps";
            let Some((r, Some(f))) = find(runs, pick) else {
                continue;
            };
            if f.probes.p_num.is_empty() {
                continue;
            }
            panels.push(Panel {
                title: format!(
                    "{} · {} ({} points)",
                    r.problem,
                    r.label,
                    f.probes.p_num.len()
                ),
                exact: f.probes.p_exact.clone(),
                numerical: f.probes.p_num.clone(),
                colour: colour::series(k * 3),
            });
        }
    }
    if panels.is_empty() {
        return Ok(None);
    }
    let cols = 2;
    let rows = panels.len().div_ceil(cols) as u32;
    let title = "Fig. 10: pressure at the boundary points, numerical and exact";
    render(
        &Boundary { panels, cols },
        Page::new((720 * cols as u32, 460 * rows + 40), title, 21),
        dir,
        "fig10-boundary",
        "Pressure at the boundary points of the triangle (top) and the quarter disc (bottom), \
         numbered in arc-length order, against the exact pressure: MPS-VPM (left) and MPS-LRBP \
         (right).",
    )
    .map(Some)
}

//! Fig. 5: the relative L2 and L∞ errors (Eq. 29–30) of every method against dr, on log-log
//! axes, with reference lines of slope 1 and 2.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    Backend, Drawn, FigureError, FigureFile, Page, Plot, colour, extent, frame, labelled_line,
    legend, mesh, render, sci, tick,
};
use crate::{LoggedRun, RunRecord, series};

/// One method's curve: label and (dr, L2, L∞) points, coarsest first.
struct Curve {
    label: String,
    points: Vec<(f64, f64, f64)>,
}

struct Convergence {
    curves: Vec<Curve>,
}

impl Convergence {
    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, linf: bool) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let value = |p: &(f64, f64, f64)| if linf { p.2 } else { p.1 };
        let all: Vec<(f64, f64)> = self
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| (p.0, value(p))))
            .filter(|(h, e)| *h > 0.0 && *e > 0.0)
            .collect();
        let ((hmin, hmax), (emin, emax)) = extent(all);
        let name = if linf { "L∞" } else { "L2" };
        let caption = format!("relative {name} error against dr");
        let mut chart = frame(area, &caption, (20, 12), (45, 70)).build_cartesian_2d(
            (hmin / 1.15..hmax * 1.15).log_scale(),
            (emin / 3.0..emax * 3.0).log_scale(),
        )?;
        let y_desc = format!("{name} error (Eq. {})", if linf { 30 } else { 29 });
        mesh(&mut chart, ("dr", &y_desc), (&tick, &sci), (14, 15)).draw()?;
        // Reference slopes through the geometric middle of the error range at the coarsest dr.
        let mid = (emin * emax).sqrt();
        for (order, dash, what) in [(1.0, 10, "dashed"), (2.0, 4, "dotted")] {
            let line = [(hmax, mid), (hmin, mid * (hmin / hmax).powf(order))];
            let style = ShapeStyle::from(&RGBColor(80, 80, 80)).stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new(line, dash, 5, style))?
                .label(format!("slope {order} ({what})"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(80, 80, 80))
                });
        }
        for (i, c) in self.curves.iter().enumerate() {
            let col = colour::series(i);
            let pts: Vec<(f64, f64)> = c
                .points
                .iter()
                .map(|p| (p.0, value(p)))
                .filter(|(h, e)| *h > 0.0 && *e > 0.0)
                .collect();
            labelled_line(&mut chart, pts, (col, 2, 4), c.label.clone())?;
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight, 0.9, 13)
    }
}

impl Plot for Convergence {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        let panels = root.split_evenly((1, 2));
        self.panel(&panels[0], false)?;
        self.panel(&panels[1], true)
    }
}

/// Fig. 5 from the convergence runs (`None` if no series has two grids).
pub fn convergence_figure(
    runs: &[LoggedRun],
    dir: &Path,
) -> Result<Option<FigureFile>, FigureError> {
    let records: Vec<RunRecord> = runs.iter().map(|r| r.0.clone()).collect();
    let curves: Vec<Curve> = series(&records)
        .into_iter()
        .filter(|s| s.runs.len() >= 2)
        .map(|s| Curve {
            label: s.first(&records).label.clone(),
            points: s
                .runs
                .iter()
                .filter_map(|&i| {
                    let r = &records[i];
                    Some((r.dr?, r.l2?, r.linf?))
                })
                .collect(),
        })
        .collect();
    if curves.is_empty() {
        return Ok(None);
    }
    let title = "Fig. 5: convergence on the Neumann box, regular particles";
    render(
        &Convergence { curves },
        Page::new((1400, 650), title, 24),
        dir,
        "fig5-convergence",
        "Convergence of the relative L2 and L∞ errors with dr on the Neumann box (regular \
         particles, n = 21 … 201), every method, with reference slopes 1 and 2.",
    )
    .map(Some)
}

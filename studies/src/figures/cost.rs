//! "Which wall treatment?": fluid L2 error against setup + solve time at the finest grid of
//! the treatment study, one panel per interior scheme, one colour per treatment and one
//! marker per shape (log-log).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    Backend, Drawn, FONT, FigureError, FigureFile, Page, Plot, colour, extent, frame, mesh, render,
    sci, tick,
};
use bcbench_core::Layout;

use crate::{RunRecord, Status};

/// One measured point: treatment index, shape index, cost in seconds, L2 error.
type Point = (usize, usize, f64, f64);

struct Cost {
    interiors: Vec<String>,
    treatments: Vec<String>,
    shapes: Vec<String>,
    /// Points per interior scheme.
    points: Vec<Vec<Point>>,
}

impl Cost {
    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, i: usize) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let pts = &self.points[i];
        let ((xmin, xmax), (ymin, ymax)) = extent(pts.iter().map(|p| (p.2, p.3)));
        let caption = format!("interior scheme `{}`", self.interiors[i]);
        let mut chart = frame(area, &caption, (18, 10), (40, 65)).build_cartesian_2d(
            (xmin / 1.5..xmax * 1.5).log_scale(),
            (ymin / 2.0..ymax * 2.0).log_scale(),
        )?;
        let desc = ("setup + solve time (s)", "fluid L2 error (Eq. 29)");
        mesh(&mut chart, desc, (&tick, &sci), (13, 14)).draw()?;
        // One series per marker (shape) and colour (treatment).
        for &(b, k, x, y) in pts {
            let (c, col) = ((x, y), colour::series(b));
            match k % 4 {
                0 => chart.draw_series(std::iter::once(Circle::new(c, 5, col.filled())))?,
                1 => chart.draw_series(std::iter::once(TriangleMarker::new(c, 7, col.filled())))?,
                2 => chart.draw_series(std::iter::once(Cross::new(c, 6, col.stroke_width(2))))?,
                _ => chart.draw_series(std::iter::once(
                    EmptyElement::at(c) + Rectangle::new([(-5, -5), (5, 5)], col.filled()),
                ))?,
            };
        }
        Ok(())
    }

    fn legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let font = (FONT, 15).into_font();
        let mut x = 20;
        for (b, name) in self.treatments.iter().enumerate() {
            let col = colour::series(b);
            area.draw(&Rectangle::new([(x, 12), (x + 14, 26)], col.filled()))?;
            area.draw(&Text::new(name.clone(), (x + 20, 11), font.clone()))?;
            x += 40 + 9 * name.len() as i32;
        }
        x += 30;
        for (k, name) in self.shapes.iter().enumerate() {
            let c = (x + 7, 19);
            let grey = RGBColor(60, 60, 60);
            match k % 4 {
                0 => area.draw(&Circle::new(c, 5, grey.filled()))?,
                1 => area.draw(&TriangleMarker::new(c, 7, grey.filled()))?,
                2 => area.draw(&Cross::new(c, 6, grey.stroke_width(2)))?,
                _ => area.draw(&Rectangle::new([(x + 2, 14), (x + 12, 24)], grey.filled()))?,
            }
            area.draw(&Text::new(name.clone(), (x + 20, 11), font.clone()))?;
            x += 40 + 9 * name.len() as i32;
        }
        Ok(())
    }
}

impl Plot for Cost {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        let (legend, body) = root.split_vertically(40);
        self.legend(&legend)?;
        let cols = 2;
        let rows = self.interiors.len().div_ceil(cols);
        let panels = body.split_evenly((rows, cols));
        for (i, area) in panels.iter().enumerate().take(self.interiors.len()) {
            if !self.points[i].is_empty() {
                self.panel(area, i)?;
            }
        }
        Ok(())
    }
}

/// Names in order of first appearance.
fn ordered(names: impl Iterator<Item = String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for n in names {
        if !out.contains(&n) {
            out.push(n);
        }
    }
    out
}

/// The error-against-cost figure from the treatment study's regular runs, each treatment on
/// the layout `natural` gives for it, the one it declares natural (`None` when no such run
/// solved).
pub fn cost_figure(
    regular: &[RunRecord],
    natural: &dyn Fn(&str) -> Layout,
    dir: &Path,
) -> Result<Option<FigureFile>, FigureError> {
    let finest = regular.iter().filter_map(|r| r.n).max();
    let ok: Vec<&RunRecord> = regular
        .iter()
        .filter(|r| r.status == Status::Ok && r.n == finest)
        .filter(|r| r.layout == natural(&r.boundary).as_str())
        .collect();
    if ok.is_empty() {
        return Ok(None);
    }
    let interiors = ordered(regular.iter().map(|r| r.interior.clone()));
    let treatments = ordered(regular.iter().map(|r| r.boundary.clone()));
    let shapes = ordered(regular.iter().map(|r| r.problem.clone()));
    let index = |v: &[String], s: &str| v.iter().position(|x| x == s).unwrap_or(0);
    let points = interiors
        .iter()
        .map(|i| {
            ok.iter()
                .filter(|r| &r.interior == i)
                .filter_map(|r| {
                    let cost = r.setup_s? + r.solve_s?;
                    let l2 = r.l2?;
                    (cost > 0.0 && l2 > 0.0).then(|| {
                        (
                            index(&treatments, &r.boundary),
                            index(&shapes, &r.problem),
                            cost,
                            l2,
                        )
                    })
                })
                .collect()
        })
        .collect();
    let plot = Cost {
        interiors,
        treatments,
        shapes,
        points,
    };
    let title = "Which wall treatment? Error against cost at the finest grid, regular particles";
    render(
        &plot,
        Page::new((1400, 1000), title, 22),
        dir,
        "fig-treatments-cost",
        &format!(
            "Fluid L2 error against setup + solve time of every treatment (colour) on every shape \
             (marker) at n = {}, regular particles, each treatment on its natural lattice \
             layout, one panel per interior scheme (experiments/treatments.toml); declined pairs \
             have no marker.",
            finest.unwrap_or(0)
        ),
    )
    .map(Some)
}

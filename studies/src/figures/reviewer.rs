//! The figures of the reviewer's studies ("Beyond the paper"): panels of curves, each point
//! optionally with a band (a bootstrap interval of the mean over seeds), on linear or
//! logarithmic axes. One drawing routine serves every study; the data come from
//! `report::reviewer`.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;

use super::{
    Backend, Drawn, FONT, FigureError, FigureFile, Page, Plot, colour, frame, mesh, render, sci,
    tick,
};

/// A point `(x, y)` with an optional band `(lo, hi)`.
pub type BandPoint = (f64, f64, Option<(f64, f64)>);

/// One curve: its legend, its points `(x, y)` and, per point, an optional band `(lo, hi)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend entry.
    pub label: String,
    /// `(x, y, band)` points in drawing order.
    pub points: Vec<BandPoint>,
}

/// One panel of a figure: its title, the axes' descriptions and whether each is logarithmic
/// (`axes = [(x_desc, log_x), (y_desc, log_y)]`), the curves, and horizontal reference lines
/// (value, legend).
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// `[(x description, logarithmic), (y description, logarithmic)]`.
    pub axes: [(String, bool); 2],
    /// The curves.
    pub curves: Vec<Curve>,
    /// Horizontal reference lines.
    pub levels: Vec<(f64, String)>,
}

/// A figure of panels side by side.
#[derive(Debug, Clone, PartialEq)]
pub struct Lines {
    /// Figure title.
    pub title: String,
    /// The panels, left to right.
    pub panels: Vec<Panel>,
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::MAX, f64::MIN), |a, v| (a.0.min(v), a.1.max(v)));
    if lo > hi {
        return None;
    }
    Some(if log {
        (lo / 1.5, hi * 1.5)
    } else {
        let pad = ((hi - lo) * 0.08).max(hi.abs() * 0.05).max(1e-12);
        (lo - pad, hi + pad)
    })
}

impl Panel {
    /// Draws the panel on `area`; nothing if it has no finite point.
    fn draw_on<DB>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        let xs = self
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.0));
        let ys = self.curves.iter().flat_map(|c| {
            c.points.iter().flat_map(|p| {
                let (lo, hi) = p.2.unwrap_or((p.1, p.1));
                [p.1, lo, hi]
            })
        });
        let levels = self.levels.iter().map(|l| l.0);
        let (Some(x), Some(y)) = (
            range(xs, self.axes[0].1),
            range(ys.chain(levels), self.axes[1].1),
        ) else {
            return Ok(());
        };
        let mut chart = frame(area, &self.title, (18, 12), (45, 70));
        // The four axis combinations are four coordinate types.
        match (self.axes[0].1, self.axes[1].1) {
            (true, true) => {
                let mut c =
                    chart.build_cartesian_2d((x.0..x.1).log_scale(), (y.0..y.1).log_scale())?;
                self.fill(&mut c)
            }
            (true, false) => {
                let mut c = chart.build_cartesian_2d((x.0..x.1).log_scale(), y.0..y.1)?;
                self.fill(&mut c)
            }
            (false, true) => {
                let mut c = chart.build_cartesian_2d(x.0..x.1, (y.0..y.1).log_scale())?;
                self.fill(&mut c)
            }
            (false, false) => {
                let mut c = chart.build_cartesian_2d(x.0..x.1, y.0..y.1)?;
                self.fill(&mut c)
            }
        }
    }

    fn fill<'a, DB, X, Y>(&self, chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>) -> Drawn
    where
        DB: DrawingBackend + 'a,
        DB::ErrorType: 'static,
        X: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let y_fmt = |v: &f64| if self.axes[1].1 { sci(v) } else { tick(v) };
        let desc = (self.axes[0].0.as_str(), self.axes[1].0.as_str());
        mesh(chart, desc, (&tick, &y_fmt), (13, 14)).draw()?;
        let (x_lo, x_hi) = (chart.x_range().start, chart.x_range().end);
        for (k, (value, label)) in self.levels.iter().enumerate() {
            let grey = RGBColor(90 + 50 * k as u8 % 150, 90, 90);
            let style = ShapeStyle::from(&grey).stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new(
                    [(x_lo, *value), (x_hi, *value)],
                    8,
                    5,
                    style,
                ))?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        }
        for (i, c) in self.curves.iter().enumerate() {
            let col = colour::series(i);
            let band: Vec<(f64, f64, f64)> = c
                .points
                .iter()
                .filter_map(|p| p.2.map(|(lo, hi)| (p.0, lo, hi)))
                .collect();
            if band.len() >= 2 {
                let mut poly: Vec<(f64, f64)> = band.iter().map(|b| (b.0, b.2)).collect();
                poly.extend(band.iter().rev().map(|b| (b.0, b.1)));
                chart.draw_series(std::iter::once(Polygon::new(poly, col.mix(0.18).filled())))?;
            }
            for b in &band {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(b.0, b.1), (b.0, b.2)],
                    col.stroke_width(1),
                )))?;
            }
            let line = LineSeries::new(c.points.iter().map(|p| (p.0, p.1)), col.stroke_width(2));
            let legend =
                move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2));
            chart
                .draw_series(line.point_size(3))?
                .label(c.label.clone())
                .legend(legend);
        }
        let mut labels = chart.configure_series_labels();
        labels.label_font((FONT, 12).into_font());
        labels.border_style(BLACK).background_style(WHITE.mix(0.9));
        labels.position(SeriesLabelPosition::LowerRight).draw()?;
        Ok(())
    }
}

impl Plot for Lines {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        let areas = root.split_evenly((1, self.panels.len().max(1)));
        for (panel, area) in self.panels.iter().zip(&areas) {
            panel.draw_on(area)?;
        }
        Ok(())
    }
}

/// Draws `lines` into `dir/<name>.{png,svg}`; `None` if no panel has a curve.
pub fn lines_figure(
    lines: &Lines,
    dir: &Path,
    name: &str,
    caption: &str,
) -> Result<Option<FigureFile>, FigureError> {
    if lines
        .panels
        .iter()
        .all(|p| p.curves.iter().all(|c| c.points.is_empty()))
    {
        return Ok(None);
    }
    let size = (560 * lines.panels.len().max(1) as u32 + 40, 560);
    render(lines, Page::new(size, &lines.title, 22), dir, name, caption).map(Some)
}

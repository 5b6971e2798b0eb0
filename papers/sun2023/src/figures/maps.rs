//! Scatter maps of the particles: coloured by kind (the layouts of Figs. 4, 6 and 9) or by
//! value with a colour bar (the pressure and error maps of Figs. 8 and 11).
//!
//! # note
//! Axes are square around the points, so the domain keeps its shape. The boundary outline is
//! the polyline through the treatment's boundary probes, in arc-length order.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{
    Backend, Drawn, FONT, FigureError, FigureFile, LayoutStudy, Page, Plot, colour, find, render,
    tick,
};
use crate::tables::is_fluid;
use crate::{LoggedRun, RunFields, RunRecord, Status};

/// Square x and y ranges holding every point, with a small margin.
fn square(
    points: impl Iterator<Item = (f64, f64)>,
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return (0.0..1.0, 0.0..1.0);
    }
    let half = 0.5 * (x1 - x0).max(y1 - y0) * 1.04 + 1e-12;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (cx - half..cx + half, cy - half..cy + half)
}

/// A chart on `area` titled `title`, with the square ranges of `points` and a bare mesh of
/// five ticks an axis; and the span of its axes.
fn square_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    points: impl Iterator<Item = (f64, f64)>,
) -> Result<(SquareChart<'a, DB>, f64), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let (xr, yr) = square(points);
    let span = xr.end - xr.start;
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 17).into_font())
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(45)
        .build_cartesian_2d(xr, yr)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(5)
        .y_labels(5)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 12).into_font())
        .draw()?;
    Ok((chart, span))
}

/// The chart of [`square_chart`].
type SquareChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The closed boundary polyline of a run.
fn outline(fields: &RunFields) -> Vec<(f64, f64)> {
    let p = &fields.probes;
    let mut line: Vec<(f64, f64)> = p.x.iter().copied().zip(p.y.iter().copied()).collect();
    if let Some(&first) = line.first() {
        line.push(first);
    }
    line
}

/// Marker radius in pixels for a lattice of spacing `dr` on an axis of `span` over `pixels`.
fn radius(dr: f64, span: f64, pixels: u32, fraction: f64) -> i32 {
    ((fraction * dr / span * pixels as f64).round() as i32).clamp(1, 9)
}

/// One panel of points coloured by value.
pub(crate) struct MapPanel {
    title: String,
    points: Vec<(f64, f64, f64)>,
    outline: Vec<(f64, f64)>,
    dr: f64,
    diverging: bool,
    bar: String,
}

impl MapPanel {
    fn limits(&self) -> (f64, f64) {
        let values = self.points.iter().map(|p| p.2).filter(|v| v.is_finite());
        if self.diverging {
            let m = values.fold(0.0f64, |a, v| a.max(v.abs()));
            let m = if m > 0.0 { m } else { 1.0 };
            (-m, m)
        } else {
            let (lo, hi) = values.fold((f64::MAX, f64::MIN), |a, v| (a.0.min(v), a.1.max(v)));
            if lo < hi {
                (lo, hi)
            } else {
                (lo - 1.0, lo + 1.0)
            }
        }
    }

    fn colour(&self, v: f64, (lo, hi): (f64, f64)) -> RGBColor {
        let t = (v - lo) / (hi - lo);
        if self.diverging {
            colour::diverging(t)
        } else {
            colour::sequential(t)
        }
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let (w, _) = area.dim_in_pixel();
        let (map, bar) = area.split_horizontally(w.saturating_sub(110));
        let (mut chart, span) = square_chart(
            &map,
            &self.title,
            self.points
                .iter()
                .map(|p| (p.0, p.1))
                .chain(self.outline.iter().copied()),
        )?;
        let limits = self.limits();
        let (pw, _) = chart.plotting_area().dim_in_pixel();
        let r = radius(self.dr, span, pw, 0.55);
        chart.draw_series(
            self.points
                .iter()
                .map(|p| Circle::new((p.0, p.1), r, self.colour(p.2, limits).filled())),
        )?;
        if self.outline.len() > 2 {
            chart.draw_series([PathElement::new(
                self.outline.clone(),
                BLACK.stroke_width(2),
            )])?;
        }
        let (lo, hi) = limits;
        let mut scale = ChartBuilder::on(&bar)
            .caption(&self.bar, (FONT, 13).into_font())
            .margin_top(12)
            .margin_bottom(40)
            .margin_left(6)
            .margin_right(4)
            .right_y_label_area_size(62)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(7)
            .y_label_formatter(&|v| {
                // Ticks that should be zero come out of the axis as ±1e-17.
                let v = if v.abs() < 1e-9 * (hi - lo) { 0.0 } else { *v };
                tick(&v)
            })
            .label_style((FONT, 12).into_font())
            .draw()?;
        let steps = 120;
        scale.draw_series((0..steps).map(|k| {
            let a = lo + (hi - lo) * k as f64 / steps as f64;
            let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                self.colour(0.5 * (a + b), limits).filled(),
            )
        }))?;
        Ok(())
    }
}

/// Lines reserved for the legend of a layout panel.
const LEGEND_ROWS: usize = 5;

/// One panel of points coloured by kind.
pub(crate) struct LayoutPanel {
    title: String,
    groups: Vec<(String, Vec<(f64, f64)>)>,
    outline: Vec<(f64, f64)>,
    dr: f64,
}

impl LayoutPanel {
    fn of(title: String, fields: &RunFields, dr: f64) -> Self {
        let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for i in 0..fields.len() {
            let kind = &fields.kind[i];
            let point = (fields.x[i], fields.y[i]);
            match groups.iter_mut().find(|g| &g.0 == kind) {
                Some(g) => g.1.push(point),
                None => groups.push((kind.clone(), vec![point])),
            }
        }
        Self {
            title,
            groups,
            outline: outline(fields),
            dr,
        }
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let (_, h) = area.dim_in_pixel();
        // A legend of fixed height, so every panel of a figure has the same scale.
        let rows = LEGEND_ROWS.max(self.groups.len()) as u32;
        let (plot, legend) = area.split_vertically(h.saturating_sub(20 * rows + 12));
        let (mut chart, span) = square_chart(
            &plot,
            &self.title,
            self.groups.iter().flat_map(|g| g.1.iter().copied()),
        )?;
        let (pw, _) = chart.plotting_area().dim_in_pixel();
        let r = radius(self.dr, span, pw, 0.36);
        if self.outline.len() > 2 {
            chart.draw_series([PathElement::new(
                self.outline.clone(),
                RGBColor(150, 150, 150).stroke_width(1),
            )])?;
        }
        // Fluid particles are discs; the treatment's nodes are rings drawn over them, so a
        // background node at a particle's site leaves the particle visible.
        let fluid = |k: &str| is_fluid(k);
        let mut order: Vec<usize> = (0..self.groups.len()).collect();
        order.sort_by_key(|&k| !fluid(&self.groups[k].0));
        for k in order {
            let (kind, points) = &self.groups[k];
            let col = colour::kind(kind, k);
            if fluid(kind) {
                let inner = (r * 3 / 4).max(1);
                chart.draw_series(points.iter().map(|p| Circle::new(*p, inner, col.filled())))?;
            } else {
                chart.draw_series(
                    points
                        .iter()
                        .map(|p| Circle::new(*p, r, col.stroke_width(2))),
                )?;
            }
        }
        for (k, (kind, points)) in self.groups.iter().enumerate() {
            let col = colour::kind(kind, k);
            let (x, y) = (50, 6 + k as u32 * 20);
            let style = if fluid(kind) {
                col.filled()
            } else {
                col.stroke_width(2)
            };
            legend.draw(&Circle::new((x, y as i32 + 7), 6, style))?;
            legend.draw(&Text::new(
                format!("{} ({})", colour::kind_label(kind), points.len()),
                (x + 14, y as i32),
                (FONT, 13).into_font(),
            ))?;
        }
        Ok(())
    }
}

/// A grid of panels with a title.
struct Grid<P> {
    title: String,
    panels: Vec<P>,
    cols: usize,
    cell: (u32, u32),
}

/// A panel type of [`Grid`].
trait Panel {
    fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static;
}

impl Panel for MapPanel {
    fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        self.draw(area)
    }
}

impl Panel for LayoutPanel {
    fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        self.draw(area)
    }
}

impl<P: Panel> Grid<P> {
    /// Draws the grid into `dir/<name>.{png,svg}`: `cols` panels of `cell` pixels a row.
    fn render(&self, dir: &Path, name: &str, caption: &str) -> Result<FigureFile, FigureError> {
        let rows = self.panels.len().div_ceil(self.cols) as u32;
        let size = (self.cell.0 * self.cols as u32, self.cell.1 * rows + 40);
        render(self, Page::new(size, &self.title, 21), dir, name, caption)
    }
}

impl<P: Panel> Plot for Grid<P> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        let rows = self.panels.len().div_ceil(self.cols);
        let areas = root.split_evenly((rows, self.cols));
        for (panel, area) in self.panels.iter().zip(&areas) {
            panel.draw_on(area)?;
        }
        Ok(())
    }
}

/// Boundary treatments in order of first appearance, each with its first successful run that
/// satisfies `pred` (preferring the MPS interior, the paper's choice).
fn per_boundary(runs: &[LoggedRun], pred: impl Fn(&RunRecord) -> bool) -> Vec<&LoggedRun> {
    let mut names: Vec<&str> = Vec::new();
    for (r, _) in runs {
        if !names.contains(&r.boundary.as_str()) {
            names.push(&r.boundary);
        }
    }
    names
        .into_iter()
        .filter_map(|b| {
            find(runs, |r| r.boundary == b && r.interior == "mps" && pred(r))
                .or_else(|| find(runs, |r| r.boundary == b && pred(r)))
        })
        .collect()
}

fn problems(runs: &[LoggedRun]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for (r, _) in runs {
        if !out.contains(&r.problem) {
            out.push(r.problem.clone());
        }
    }
    out
}

/// Figs. 4, 6 and 9: the point kinds of one run per boundary treatment.
pub fn layout_figure(
    runs: &[LoggedRun],
    study: LayoutStudy,
    dir: &Path,
) -> Result<Option<FigureFile>, FigureError> {
    let ok = |r: &RunRecord| r.status == Status::Ok;
    let (name, title, caption, chosen): (&str, String, &str, Vec<&LoggedRun>) = match study {
        LayoutStudy::Box => {
            let n = runs.iter().filter(|r| ok(&r.0)).filter_map(|r| r.0.n).min();
            (
                "fig4-layout",
                format!("Fig. 4: particles of the box, n = {}", n.unwrap_or(0)),
                "Point kinds of the Neumann box at the coarsest grid, one panel per boundary \
                 treatment.",
                per_boundary(runs, |r| r.n == n),
            )
        }
        LayoutStudy::Irregular => {
            let seed = runs.iter().filter(|r| ok(&r.0)).map(|r| r.0.seed).min();
            (
                "fig6-layout-irregular",
                format!("Fig. 6: perturbed particles, seed {}", seed.unwrap_or(0)),
                "Point kinds of one perturbed 41 × 41 layout of the box, one panel per boundary \
                 treatment.",
                per_boundary(runs, |r| Some(r.seed) == seed),
            )
        }
        LayoutStudy::Shapes => (
            "fig9-layout-shapes",
            "Fig. 9: particles of the triangle and the quarter disc".to_string(),
            "Point kinds of the triangle and the quarter disc (dr = π/20), one panel per shape \
             and boundary treatment.",
            problems(runs)
                .iter()
                .flat_map(|p| per_boundary(runs, |r| &r.problem == p))
                .collect(),
        ),
    };
    let panels: Vec<LayoutPanel> = chosen
        .iter()
        .filter_map(|(r, f)| {
            let f = f.as_ref()?;
            let title = format!("{} · {}", r.problem, r.label);
            Some(LayoutPanel::of(title, f, r.dr.unwrap_or(1.0)))
        })
        .collect();
    if panels.is_empty() {
        return Ok(None);
    }
    let per_problem = match study {
        LayoutStudy::Shapes => panels.len().div_ceil(problems(runs).len().max(1)),
        _ => panels.len(),
    };
    let grid = Grid {
        title,
        cols: per_problem.clamp(1, 3),
        panels,
        cell: (620, 740),
    };
    grid.render(dir, name, caption).map(Some)
}

fn map_panel(record: &RunRecord, fields: &RunFields, error: bool) -> MapPanel {
    let points = (0..fields.len())
        .filter(|&i| is_fluid(&fields.kind[i]))
        .map(|i| {
            let v = if error {
                fields.error[i]
            } else {
                fields.p_num[i]
            };
            (fields.x[i], fields.y[i], v)
        })
        .collect();
    MapPanel {
        title: format!(
            "{} · {}: {}",
            record.problem,
            record.label,
            if error {
                "error p_num − p_exact"
            } else {
                "pressure p_num"
            }
        ),
        points,
        outline: outline(fields),
        dr: record.dr.unwrap_or(1.0),
        diverging: error,
        bar: if error {
            "error".into()
        } else {
            "pressure".into()
        },
    }
}

/// The first MPS-VPM and MPS-LRBP runs satisfying `pred` (the paper's pair), else the first
/// two boundary treatments.
fn paper_pair(runs: &[LoggedRun], pred: impl Fn(&RunRecord) -> bool) -> Vec<&LoggedRun> {
    let pick = |b: &str| find(runs, |r| r.boundary == b && r.interior == "mps" && pred(r));
    match (pick("vpm"), pick("lrbp")) {
        (Some(v), Some(l)) => vec![v, l],
        _ => per_boundary(runs, pred).into_iter().take(2).collect(),
    }
}

/// Fig. 8: pressure and error maps of the first perturbed layout, MPS-VPM and MPS-LRBP.
pub fn pressure_maps_figure(
    runs: &[LoggedRun],
    dir: &Path,
) -> Result<Option<FigureFile>, FigureError> {
    let Some(seed) = runs
        .iter()
        .filter(|r| r.0.status == Status::Ok)
        .map(|r| r.0.seed)
        .min()
    else {
        return Ok(None);
    };
    let mut panels = Vec::new();
    for (r, f) in paper_pair(runs, |r| r.seed == seed) {
        if let Some(f) = f {
            panels.push(map_panel(r, f, false));
            panels.push(map_panel(r, f, true));
        }
    }
    two_column_maps(
        format!("Fig. 8: pressure and error of the perturbed layout of seed {seed}"),
        panels,
        dir,
        "fig8-maps",
        "Pressure (left) and error p_num − p_exact (right) at the fluid particles of one \
         perturbed layout: MPS-VPM (top) and MPS-LRBP (bottom). Each panel has its own colour \
         scale.",
    )
}

/// The map panels in two columns of 720 × 620 pixels, rendered as `name` with `caption`;
/// `None` without panels.
fn two_column_maps(
    title: String,
    panels: Vec<MapPanel>,
    dir: &Path,
    name: &str,
    caption: &str,
) -> Result<Option<FigureFile>, FigureError> {
    if panels.is_empty() {
        return Ok(None);
    }
    let grid = Grid {
        title,
        panels,
        cols: 2,
        cell: (720, 620),
    };
    grid.render(dir, name, caption).map(Some)
}

/// Fig. 11: error maps of the triangle and the quarter disc, MPS-VPM and MPS-LRBP.
pub fn error_maps_figure(
    runs: &[LoggedRun],
    dir: &Path,
) -> Result<Option<FigureFile>, FigureError> {
    let mut panels = Vec::new();
    for p in problems(runs) {
        for (r, f) in paper_pair(runs, |r| r.problem == p) {
            if let Some(f) = f {
                panels.push(map_panel(r, f, true));
            }
        }
    }
    two_column_maps(
        "Fig. 11: error maps of the triangle and the quarter disc".into(),
        panels,
        dir,
        "fig11-error-maps",
        "Error p_num − p_exact at the fluid particles of the triangle (top) and the quarter disc \
         (bottom): MPS-VPM (left) and MPS-LRBP (right). Each panel has its own colour scale.",
    )
}

//! Fig. 7: the L2 error (Eq. 29) of every perturbed layout, per method: (a) against the
//! seed, (b) as box plots (quartiles, median, whiskers to the extremes) beside the range and
//! mean the paper gives in Section 3.2.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    Backend, Drawn, FigureError, FigureFile, Page, Plot, colour, frame, labelled_line, legend,
    mesh, render, sci,
};
use crate::stats::describe;
use crate::tables::{PaperLevels, PaperMethod};
use crate::{LoggedRun, Status};

struct Method {
    label: String,
    /// (seed, L2) in seed order.
    errors: Vec<(u64, f64)>,
    /// The paper's (low, high, mean), where Section 3.2 gives them.
    paper: Option<(f64, f64, f64)>,
}

/// The description of every error axis.
const L2: &str = "L2 error (Eq. 29)";

struct Seeds {
    methods: Vec<Method>,
}

/// A log range around the values, with `head` decades of room above for the legend.
fn log_range(values: impl Iterator<Item = f64>, head: f64) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::MAX, f64::MIN), |a, v| (a.0.min(v), a.1.max(v)));
    lo / 1.5..hi * 1.5 * 10f64.powf(head)
}

impl Seeds {
    fn all_values(&self) -> impl Iterator<Item = f64> + '_ {
        self.methods.iter().flat_map(|m| {
            m.errors
                .iter()
                .map(|e| e.1)
                .chain(m.paper.iter().flat_map(|p| [p.0, p.1]))
        })
    }

    fn per_seed<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let seeds: Vec<u64> = self
            .methods
            .iter()
            .flat_map(|m| m.errors.iter().map(|e| e.0))
            .collect();
        let lo = seeds.iter().min().copied().unwrap_or(0) as f64;
        let hi = seeds.iter().max().copied().unwrap_or(1) as f64;
        let mut chart = frame(area, "(a) L2 error of each layout", (20, 12), (45, 70))
            .build_cartesian_2d(
                lo - 1.0..hi + 1.0,
                log_range(self.all_values(), 0.8).log_scale(),
            )?;
        let whole = |v: &f64| format!("{v:.0}");
        mesh(&mut chart, ("seed", L2), (&whole, &sci), (14, 15)).draw()?;
        for (i, m) in self.methods.iter().enumerate() {
            let pts: Vec<(f64, f64)> = m.errors.iter().map(|e| (e.0 as f64, e.1)).collect();
            labelled_line(&mut chart, pts, (colour::series(i), 1, 3), m.label.clone())?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight, 0.9, 13)
    }

    fn boxes<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let m = self.methods.len() as f64;
        let labels: Vec<String> = self.methods.iter().map(|m| m.label.clone()).collect();
        let caption = "(b) distribution over the layouts; hatched: the paper";
        let mut chart = frame(area, caption, (20, 12), (45, 70))
            .build_cartesian_2d(-0.6..m - 0.4, log_range(self.all_values(), 0.0).log_scale())?;
        let method = |v: &f64| {
            let k = v.round();
            if (v - k).abs() < 1e-6 && k >= 0.0 {
                labels.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        mesh(&mut chart, ("", L2), (&method, &sci), (13, 15))
            .disable_x_mesh()
            .x_labels(self.methods.len() * 2 + 1)
            .draw()?;
        for (i, method) in self.methods.iter().enumerate() {
            let x = i as f64;
            let col = colour::series(i);
            let values: Vec<f64> = method.errors.iter().map(|e| e.1).collect();
            if values.is_empty() {
                continue;
            }
            let d = describe(&values);
            let w = 0.18;
            chart.draw_series([
                Rectangle::new([(x - w, d.q1), (x + w, d.q3)], col.mix(0.35).filled()),
                Rectangle::new([(x - w, d.q1), (x + w, d.q3)], col.stroke_width(2)),
            ])?;
            let stroke = col.stroke_width(2);
            chart.draw_series([
                PathElement::new(
                    vec![(x - w, d.median), (x + w, d.median)],
                    BLACK.stroke_width(3),
                ),
                PathElement::new(vec![(x, d.q3), (x, d.max)], stroke),
                PathElement::new(vec![(x, d.q1), (x, d.min)], stroke),
                PathElement::new(vec![(x - w / 2.0, d.max), (x + w / 2.0, d.max)], stroke),
                PathElement::new(vec![(x - w / 2.0, d.min), (x + w / 2.0, d.min)], stroke),
            ])?;
            chart.draw_series([Cross::new((x, d.mean), 6, BLACK.stroke_width(2))])?;
            if let Some((lo, hi, mean)) = method.paper {
                let (a, b) = (x + w + 0.04, x + w + 0.2);
                let grey = RGBColor(110, 110, 110);
                chart.draw_series([
                    Rectangle::new([(a, lo), (b, hi)], grey.mix(0.25).filled()),
                    Rectangle::new([(a, lo), (b, hi)], grey.stroke_width(2)),
                ])?;
                // Hatching, so the paper's bar reads apart from ours in grey print.
                let steps = 8;
                let ratio = (hi / lo).powf(1.0 / steps as f64);
                chart.draw_series((0..steps).map(|k| {
                    let y0 = lo * ratio.powi(k);
                    PathElement::new(vec![(a, y0), (b, y0 * ratio)], grey.stroke_width(1))
                }))?;
                chart.draw_series([PathElement::new(
                    vec![(a - 0.02, mean), (b + 0.02, mean)],
                    BLACK.stroke_width(3),
                )])?;
            }
        }
        Ok(())
    }
}

impl Plot for Seeds {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        let (left, right) = root.split_horizontally(700);
        self.per_seed(&left)?;
        self.boxes(&right)
    }
}

/// Fig. 7 from the irregular runs (`None` if there are none).
pub fn seeds_figure(
    runs: &[LoggedRun],
    levels: &[(&PaperMethod, PaperLevels)],
    dir: &Path,
) -> Result<Option<FigureFile>, FigureError> {
    let mut methods: Vec<Method> = Vec::new();
    for (r, _) in runs.iter().filter(|(r, _)| r.status == Status::Ok) {
        let Some(l2) = r.l2.filter(|v| v.is_finite()) else {
            continue;
        };
        let k = match methods.iter().position(|m| m.label == r.label) {
            Some(k) => k,
            None => {
                let paper = levels
                    .iter()
                    .find(|(m, _)| m.boundary == r.boundary && m.interior == r.interior)
                    .map(|(_, l)| (l.low, l.high, l.mean));
                methods.push(Method {
                    label: r.label.clone(),
                    errors: Vec::new(),
                    paper,
                });
                methods.len() - 1
            }
        };
        methods[k].errors.push((r.seed, l2));
    }
    if methods.is_empty() {
        return Ok(None);
    }
    for m in &mut methods {
        m.errors.sort_by_key(|e| e.0);
    }
    let title = "Fig. 7: L2 errors over the perturbed layouts (box: quartiles, bar: median, ×: mean, \
                 whiskers: min and max)";
    render(
        &Seeds { methods },
        Page::new((1500, 650), title, 20),
        dir,
        "fig7-seeds",
        "L2 error of every perturbed 41 × 41 layout, per method: (a) per seed, (b) box plots \
         with the paper's range (hatched bar) and mean (black bar) from Section 3.2.",
    )
    .map(Some)
}

//! An interactive chart of the site: points drawn from a [`Table`]'s columns, one series per
//! value of a grouping column, each point carrying the case it stands for (shown on hover).
//!
//! Entry point: [`Chart::from_table`]. The chart is data only; the site draws it
//! ([`crate::site`]).

use serde::Serialize;

use crate::{Cells, Table};

/// One axis: its label and whether it is logarithmic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// The label (the table's column name).
    pub label: String,
    /// Logarithmic.
    pub log: bool,
}

/// One point: where it is and which case it stands for.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// The case, as shown on hover (the label columns' values).
    pub case: String,
}

/// One series: its legend and its points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The points, in the table's row order.
    pub points: Vec<Point>,
}

/// A chart: a title, two axes, the series, and the static figure it stands beside, if any.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chart {
    /// A name unique in its page (the element id).
    pub name: String,
    /// The title.
    pub title: String,
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// Draw lines between a series' points (else points only).
    pub lines: bool,
    /// The series.
    pub series: Vec<Series>,
}

/// The columns a chart reads: `x` and `y` (numbers), `series` (the grouping text column)
/// and `case` (text or count columns naming a point), and how it draws them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartSpec<'a> {
    /// The x column and whether its axis is logarithmic.
    pub x: (&'a str, bool),
    /// The y column and whether its axis is logarithmic.
    pub y: (&'a str, bool),
    /// The grouping columns: one series per distinct combination, in order of first row.
    pub series: &'a [&'a str],
    /// The columns that name a point on hover.
    pub case: &'a [&'a str],
    /// Draw lines between a series' points.
    pub lines: bool,
}

/// The text of a cell for a label: text as it is, a count or a number as Markdown shows it.
fn label(cells: &Cells, row: usize) -> String {
    match cells {
        Cells::Text(v) => v[row].clone(),
        Cells::Count(v) => v[row].map_or_else(|| "–".into(), |c| c.to_string()),
        Cells::Float(v) => v[row].map_or_else(|| "–".into(), crate::format_number),
    }
}

impl Chart {
    /// The chart of `table` that `spec` describes, named `name` and titled `title`. Rows
    /// whose x or y is missing or not finite (or not positive on a log axis) are left out;
    /// `None` when a column is missing or no point remains.
    pub fn from_table(table: &Table, name: &str, title: &str, spec: ChartSpec<'_>) -> Option<Self> {
        let (x, y) = (table.column(spec.x.0)?, table.column(spec.y.0)?);
        let groups: Vec<&Cells> = spec
            .series
            .iter()
            .map(|c| table.column(c))
            .collect::<Option<_>>()?;
        let cases: Vec<&Cells> = spec
            .case
            .iter()
            .map(|c| table.column(c))
            .collect::<Option<_>>()?;
        let number = |c: &Cells, row: usize| match c {
            Cells::Float(v) => v[row],
            Cells::Count(v) => v[row].map(|n| n as f64),
            Cells::Text(_) => None,
        };
        let ok = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
        let mut series: Vec<Series> = Vec::new();
        for row in 0..table.height() {
            let (Some(px), Some(py)) = (number(x, row), number(y, row)) else {
                continue;
            };
            if !ok(px, spec.x.1) || !ok(py, spec.y.1) {
                continue;
            }
            let group = groups
                .iter()
                .map(|c| label(c, row))
                .collect::<Vec<_>>()
                .join(" ");
            let case = cases
                .iter()
                .zip(spec.case)
                .map(|(c, name)| format!("{name} {}", label(c, row)))
                .collect::<Vec<_>>()
                .join(", ");
            let point = Point { x: px, y: py, case };
            match series.iter_mut().find(|s| s.label == group) {
                Some(s) => s.points.push(point),
                None => series.push(Series {
                    label: group,
                    points: vec![point],
                }),
            }
        }
        if series.is_empty() {
            return None;
        }
        Some(Self {
            name: name.into(),
            title: title.into(),
            x: Axis {
                label: spec.x.0.into(),
                log: spec.x.1,
            },
            y: Axis {
                label: spec.y.0.into(),
                log: spec.y.1,
            },
            lines: spec.lines,
            series,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_group_by_series_keep_their_case_and_skip_what_a_log_axis_cannot_show() {
        let t = Table::new("t", "T")
            .text(
                "method",
                vec!["a".into(), "b".into(), "a".into(), "a".into()],
            )
            .count("n", vec![Some(21), Some(21), Some(41), Some(81)])
            .float("l2", vec![Some(0.1), Some(0.2), Some(0.05), Some(0.0)]);
        let spec = ChartSpec {
            x: ("n", true),
            y: ("l2", true),
            series: &["method"],
            case: &["method", "n"],
            lines: true,
        };
        let c = Chart::from_table(&t, "c", "C", spec).unwrap();
        assert_eq!(c.series.len(), 2);
        assert_eq!(c.series[0].label, "a");
        assert_eq!(c.series[0].points.len(), 2, "l2 = 0 is off a log axis");
        assert_eq!(c.series[0].points[1].case, "method a, n 41");
        assert_eq!(c.series[1].points[0].y, 0.2);
        let missing = ChartSpec {
            x: ("dr", false),
            ..spec
        };
        assert!(Chart::from_table(&t, "c", "C", missing).is_none());
    }
}

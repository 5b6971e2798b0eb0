//! Figures drawn with plotters into PNG and SVG, with the DejaVu Sans font embedded (no
//! system font is needed): the [`Plot`] a figure implements, [`render`] that draws it once per
//! backend and writes both files atomically, and the common pieces of a chart (its [`frame`],
//! [`mesh`], [`legend`], tick formats and the series colours of [`colour`]).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;

use crate::LoggedRun;

pub use colour::series as series_colour;

pub mod colour;

/// A figure that could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[error("figure {}: {message}", path.display())]
pub struct FigureError {
    /// The file being produced.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// One figure on disk.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFile {
    /// File stem, such as `fig5-convergence`.
    pub name: String,
    /// What it shows, for the report.
    pub caption: String,
    /// The PNG file.
    pub png: PathBuf,
    /// The SVG file.
    pub svg: PathBuf,
}

/// The result of drawing onto an area.
pub type Drawn = Result<(), Box<dyn std::error::Error>>;

/// A plotters backend whose errors can be boxed into [`Drawn`]: the bitmap and the SVG one.
pub trait Backend: DrawingBackend<ErrorType: 'static> {}

impl<DB: DrawingBackend<ErrorType: 'static>> Backend for DB {}

/// A figure, drawable on any plotters backend.
pub trait Plot {
    /// Draws the figure on `root` (already filled white, below the title of its [`Page`]).
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn;
}

/// The page a [`Plot`] is drawn on: its size in pixels, and the title drawn at its top with
/// the title's font size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Page<'a> {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// The title.
    pub title: &'a str,
    /// The title's font size.
    pub title_size: u32,
}

impl<'a> Page<'a> {
    /// A page of `size` pixels titled `title` at font size `title_size`.
    pub fn new(size: (u32, u32), title: &'a str, title_size: u32) -> Self {
        Self {
            size,
            title,
            title_size,
        }
    }
}

/// The font family every text uses.
pub const FONT: &str = "sans-serif";

/// Draws the series legend of `chart` at `position`: a white box of opacity `opacity` with a
/// black border, labels in [`FONT`] at `size`.
pub fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    opacity: f64,
    size: u32,
) -> Drawn
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(opacity))
        .border_style(BLACK)
        .label_font((FONT, size).into_font())
        .draw()?;
    Ok(())
}

/// A chart on `area` with `caption` in [`FONT`] at `caption_size`, a margin of `margin` pixels
/// and label areas of `label_areas` (x, y) pixels; the caller builds its coordinates.
pub fn frame<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    (caption_size, margin): (u32, u32),
    (x_area, y_area): (u32, u32),
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(caption, (FONT, caption_size).into_font())
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    builder
}

/// A tick-label format: the text of a tick at a value.
pub type TickFormat<'b> = &'b dyn Fn(&f64) -> String;

/// The mesh of `chart`: axis descriptions `desc` (x, y; an empty one is left out), tick
/// formats `ticks` (x, y), tick labels and descriptions in [`FONT`] at `sizes`, light grey
/// minor lines. The caller may add to it before drawing.
pub fn mesh<'a, 'b, DB, X, Y>(
    chart: &'b mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    desc: (&str, &str),
    ticks: (TickFormat<'b>, TickFormat<'b>),
    (label_size, desc_size): (u32, u32),
) -> MeshStyle<'a, 'b, X, Y, DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut style = chart.configure_mesh();
    if !desc.0.is_empty() {
        style.x_desc(desc.0);
    }
    if !desc.1.is_empty() {
        style.y_desc(desc.1);
    }
    style
        .x_label_formatter(ticks.0)
        .y_label_formatter(ticks.1)
        .label_style((FONT, label_size).into_font())
        .axis_desc_style((FONT, desc_size).into_font())
        .light_line_style(RGBColor(235, 235, 235));
    style
}

/// The smallest and largest x and y of `points`: `((xmin, xmax), (ymin, ymax))`.
pub fn extent(points: impl IntoIterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    points
        .into_iter()
        .fold(((f64::MAX, f64::MIN), (f64::MAX, f64::MIN)), |(x, y), p| {
            ((x.0.min(p.0), x.1.max(p.0)), (y.0.min(p.1), y.1.max(p.1)))
        })
}

/// A tick label in scientific notation with no digit after the point, for log axes.
pub fn sci(v: &f64) -> String {
    format!("{v:.0e}")
}

/// Draws a line through `points` in `colour` at `width` with a filled circle of `radius` on
/// each point (none for 0), and a legend entry `label` (a line of width 2).
pub fn labelled_line<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    points: Vec<(f64, f64)>,
    (colour, width, radius): (RGBColor, u32, u32),
    label: impl Into<String>,
) -> Drawn
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    chart
        .draw_series(LineSeries::new(points.clone(), colour.stroke_width(width)))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    if radius > 0 {
        chart.draw_series(
            points
                .iter()
                .map(|p| Circle::new(*p, radius, colour.filled())),
        )?;
    }
    Ok(())
}

/// Fills `root` white, titles it as `page` says, draws `plot` below and presents it.
fn draw_on<DB: Backend>(
    plot: &impl Plot,
    page: Page<'_>,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let drawn: Drawn = (|| {
        root.fill(&WHITE)?;
        plot.draw(&root.titled(page.title, (FONT, page.title_size).into_font())?)?;
        root.present()?;
        Ok(())
    })();
    drawn.map_err(|e| e.to_string())
}

/// Registers the embedded DejaVu Sans as the `sans-serif` family, once.
fn register_fonts() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let fail = |_| "the embedded DejaVu font is not a valid font".to_string();
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .map_err(fail)?;
        plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold()).map_err(fail)
    })
    .clone()
}

/// PNG bytes of an RGB buffer.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Draws `plot` on `page` into `dir/<name>.png` and `dir/<name>.svg`.
pub fn render(
    plot: &impl Plot,
    page: Page<'_>,
    dir: &Path,
    name: &str,
    caption: &str,
) -> Result<FigureFile, FigureError> {
    let png_path = dir.join(format!("{name}.png"));
    let svg_path = dir.join(format!("{name}.svg"));
    let fail = |path: &Path| {
        let path = path.to_path_buf();
        move |message: String| FigureError {
            path: path.clone(),
            message,
        }
    };
    register_fonts().map_err(fail(&png_path))?;
    let size = page.size;
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        draw_on(plot, page, &root).map_err(fail(&png_path))?;
    }
    let png = encode_png(&rgb, size).map_err(fail(&png_path))?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_on(plot, page, &root).map_err(fail(&svg_path))?;
    }
    for (path, bytes) in [(&png_path, png), (&svg_path, svg.into_bytes())] {
        crate::write_atomic(path, &bytes).map_err(|e| fail(path)(e.to_string()))?;
    }
    Ok(FigureFile {
        name: name.into(),
        caption: caption.into(),
        png: png_path,
        svg: svg_path,
    })
}

/// A tick label: four significant digits at most, scientific for very small or large values.
pub fn tick(v: &f64) -> String {
    let a = v.abs();
    if *v == 0.0 {
        "0".into()
    } else if (1e-3..1e4).contains(&a) {
        // Four significant digits, trailing zeros dropped.
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.0e}")
    }
}

/// The first run matching `pred`.
pub fn find(runs: &[LoggedRun], pred: impl Fn(&crate::RunRecord) -> bool) -> Option<&LoggedRun> {
    runs.iter()
        .find(|(r, f)| r.status == crate::Status::Ok && f.is_some() && pred(r))
}

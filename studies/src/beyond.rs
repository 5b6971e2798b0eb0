//! "Beyond the paper": what the paper's study cannot show, from three experiments of our own.
//!
//! - `exact-floor`: the paper's problems under the `exact` treatment (exact ghost values past
//!   the wall), the interior scheme's own error; every comparison-table error is divided by
//!   it, same interior and grid.
//! - `boundary-order`: a cubic solution, reproduced exactly by both interior Laplacians on a
//!   regular lattice, so every error is the wall treatment's and its slope is the
//!   treatment's own order; on both lattice layouts and four shapes.
//! - `placement`: 20 seeded random lattice offsets per spacing on two shapes with concave
//!   corners and a convex hexagon: the spread of the error with where the lattice sits.
//!
//! Entry point: [`build`]. Each part is left out when its log is missing, and the whole
//! section when all three are: the report is then what it was without them.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ReportError;
use crate::figures::{
    Backend, Drawn, FigureFile, Page, Plot, extent, frame, legend, mesh, render, sci, tick,
};
use crate::{RunRecord, Status};
use bcbench_core::{Layout, global_order};
use bcbench_report::{Doc, FigureLink};
use bcbench_report::{Table, TableFiles};

/// The experiments of this section, in the order they are shown.
pub const BEYOND_EXPERIMENTS: [&str; 3] = ["exact-floor", "boundary-order", "placement"];

/// Points `(x, y)` of one plotted series.
type Points = Vec<(f64, f64)>;

/// One panel of a figure: its title and its series (label, colour index, dashed, points).
type Panel = (String, Vec<(String, usize, bool, Points)>);

/// The SPH-community treatments: their runs of the treatments study, on their natural layout,
/// are set against the exact floor too.
const SPH_COMMUNITY: [&str; 4] = ["adami", "mdbc", "ghost", "mirror"];

/// Relative errors below this are round-off: the solution is reproduced.
const ROUND_OFF: f64 = 1e-12;

/// The done-when of the placement study: LRBP's max/median L2 ratio over the offsets.
const PLACEMENT_RATIO: f64 = 3.0;
/// The done-when of the placement study: the order of LRBP's median error.
const PLACEMENT_ORDER: f64 = 1.8;

/// What the studies wrote besides their text (their part of "Beyond the paper").
pub struct Beyond {
    /// Whether any of the three logs was found (else nothing was written).
    pub found: bool,
    /// Its tables.
    pub tables: Vec<TableFiles>,
    /// Its figures.
    pub figures: Vec<FigureFile>,
}

/// The records of `results/<name>/runs.mcap`, if it exists (checked as the paper's logs are,
/// see [`crate::load_experiment`]).
fn load(results: &Path, name: &str) -> Result<Option<Vec<RunRecord>>, ReportError> {
    Ok(crate::load_experiment(results, name)?
        .map(|(runs, _)| runs.into_iter().map(|r| r.0).collect()))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Why a run was not solved, for a table's status column: a declined run (the treatment does
/// not support the problem) says so with its reason, apart from failures.
fn not_solved(r: &RunRecord) -> String {
    match r.status {
        Status::Skipped => format!("declined: {}", r.message),
        _ => format!("{}: {}", r.status.as_str(), r.message),
    }
}

fn same_dr(a: Option<f64>, b: Option<f64>) -> bool {
    matches!((a, b), (Some(a), Some(b)) if (a - b).abs() <= 1e-12 * a.abs())
}

fn fmt_f(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "–".into()
    }
}

impl Beyond {
    /// Shows the figure `f`, if drawn, in `out` and keeps it.
    fn figure(&mut self, out: &mut Doc, f: Option<FigureFile>) {
        if let Some(f) = f {
            out.figure(FigureLink {
                name: f.name.clone(),
                caption: f.caption.clone(),
                png: format!("figures/{}.png", f.name),
                svg: format!("figures/{}.svg", f.name),
            });
            self.figures.push(f);
        }
    }
}

/// Writes the part's introduction and its first three sections (8.1 to 8.3) to `out` from
/// the logs under `results`, and their tables and figures under `paper`. `natural` gives the
/// layout each boundary treatment declares natural
/// ([`bcbench_harness::Registry::natural_layout`]).
pub fn build(
    out_doc: &mut Doc,
    results: &Path,
    paper: &Path,
    natural: &dyn Fn(&str) -> Layout,
) -> Result<Beyond, ReportError> {
    let floor = load(results, "exact-floor")?;
    let order = load(results, "boundary-order")?;
    let placement = load(results, "placement")?;
    let mut out = Beyond {
        found: false,
        tables: Vec::new(),
        figures: Vec::new(),
    };
    if floor.is_none() && order.is_none() && placement.is_none() {
        return Ok(out);
    }
    let tables_dir = paper.join("tables");
    let figures_dir = paper.join("figures");
    out.found = true;
    let text = out_doc;
    text.push_str(
        "Studies the paper does not make. The first three answer questions its own numbers \
         cannot: how much of an error the wall treatment adds to the interior scheme's, what \
         order the wall treatment itself has, and how much its error depends on where the \
         lattice sits (manifests `experiments/exact-floor.toml`, `boundary-order.toml`, \
         `placement.toml`). The rest (8.4 to 8.9) are the questions a reviewer of a wall \
         treatment asks: convergence under perturbation, sensitivity to LRBP's free \
         parameters, the pressure gradient at the wall, the matrices, VPM's dummy rule, a \
         pentagon with mixed data and the pure-Neumann convention.\n\n",
    );
    if let Some(floor) = &floor {
        let conv = load(results, "convergence")?.unwrap_or_default();
        let shapes = load(results, "shapes")?.unwrap_or_default();
        let treatments = load(results, "treatments")?.unwrap_or_default();
        let t = floor_table(floor, &[&conv, &shapes], &treatments, natural);
        text.section("8.1 The exact floor");
        text.push_str(
            "The `exact` treatment continues the lattice past the wall with ghosts carrying the \
             exact solution: no wall condition is discretised, and its error is the interior \
             scheme's alone. Each error of the comparison tables (the Neumann box of Table 1, \
             the triangle and the quarter disc of Section 3.3) is divided by this floor, same \
             interior and grid: a ratio near 1 means the wall adds nothing. The SPH-community \
             treatments (adami, mdbc, ghost, mirror) enter with their runs of the treatments \
             study (Section 7) on the same problems, on their natural layout, against the \
             floor on that layout (that study's `exact` runs for the cell-centred one).\n\n",
        );
        text.table(&t);
        out.tables.push(t.write(&tables_dir)?);
    }
    if let Some(order) = &order {
        let (t, groups) = order_table(order);
        text.section("8.2 The boundary treatment's own order");
        text.push_str(
            "On a regular lattice both interior Laplacians reproduce every cubic exactly (the \
             stencils are point-symmetric: the odd Taylor terms cancel and the quadratic ones \
             are reproduced; the `exact` pairs below, and the `exact` crate's test, show it to \
             round-off). With a cubic solution every error is therefore made at the wall, and \
             the slope of the L2 error against dr is the wall treatment's own order. \
             Vertex-centred: walls through lattice nodes (the paper's layout); cell-centred: \
             walls half a spacing outside the outermost rows.\n\n",
        );
        text.table(&t);
        text.push_str(&order_verdicts(&groups));
        out.tables.push(t.write(&tables_dir)?);
        out.figure(text, order_figure(&groups, &figures_dir)?);
    }
    if let Some(placement) = &placement {
        let (t, stats) = placement_table(placement);
        text.section("8.3 Where the lattice sits");
        text.push_str(
            "The lattice is shifted by 20 seeded random offsets in [0, 1)² (units of dr, the \
             same offsets at every spacing) on the conformance battery's pentagon, on an \
             L-shape and on a convex hexagon with every edge oblique, with Neumann and with \
             mixed data. The SPH-community treatments (adami, mdbc, ghost, mirror) decline the \
             concave corners of the first two and meet LRBP on the hexagon. Per treatment, \
             shape and spacing: the median relative L2 error over the offsets and the ratio of \
             the largest to the median; per treatment and shape, the order of the median. A \
             treatment that declines a shape has one row, with its reason.\n\n\
             Held out: the offsets are 4 from each of the offset seeds 2 to 6 \
             (`experiments/placement.toml`), none of which tuning saw; seed 1, on which \
             LRBP's added rules were first designed, is not among them. Every treatment runs \
             at its defaults, `LRBP (paper)` at the paper's construction, which is not tuned; \
             the page \"What tuned each default\" says which defaults are the tuning's choice \
             and which are not adopted, and why.\n\n",
        );
        text.table(&t);
        text.push_str(&placement_findings(&stats));
        out.tables.push(t.write(&tables_dir)?);
        out.figure(text, placement_figure(placement, &figures_dir)?);
    }
    Ok(out)
}

/// One row per comparison-table run with a floor (`e / e_exact`): the runs of `tables`, and
/// those of the SPH-community treatments in the treatments study on the floor study's
/// problems and interiors and on each one's natural layout.
fn floor_table(
    floor: &[RunRecord],
    tables: &[&[RunRecord]],
    treatments: &[RunRecord],
    natural: &dyn Fn(&str) -> Layout,
) -> Table {
    let ok = |r: &&RunRecord| r.status == Status::Ok && r.l2.is_some();
    let in_floor = |r: &&RunRecord| {
        floor.iter().any(|f| {
            f.shape == r.shape
                && f.solution == r.solution
                && f.bc == r.bc
                && f.interior == r.interior
        })
    };
    let sph = treatments
        .iter()
        .filter(|r| SPH_COMMUNITY.contains(&r.boundary.as_str()))
        .filter(|r| natural(&r.boundary).as_str() == r.layout)
        .filter(in_floor);
    let floors: Vec<&RunRecord> = floor
        .iter()
        .chain(treatments.iter().filter(|r| r.boundary == "exact"))
        .filter(ok)
        .collect();
    let (mut problem, mut method, mut layout, mut n) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut e, mut ef, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for r in tables.iter().copied().flatten().chain(sph).filter(ok) {
        let Some(f) = floors.iter().find(|f| {
            f.shape == r.shape
                && f.solution == r.solution
                && f.bc == r.bc
                && f.interior == r.interior
                && f.layout == r.layout
                && f.noise == r.noise
                && same_dr(f.dr, r.dr)
        }) else {
            continue;
        };
        let (a, b) = (r.l2.unwrap_or(f64::NAN), f.l2.unwrap_or(f64::NAN));
        problem.push(r.problem.clone());
        method.push(r.label.clone());
        layout.push(r.layout.clone());
        n.push(r.n.or(f.n));
        e.push(Some(a));
        ef.push(Some(b));
        ratio.push(Some(a / b));
    }
    Table::new(
        "beyond-exact-floor",
        "The comparison tables' errors over the exact floor (same interior, same grid)",
    )
    .text("problem", problem)
    .text("method", method)
    .text("layout", layout)
    .count("n", n)
    .float("L2", e)
    .float("L2 exact floor", ef)
    .float("L2 / floor", ratio)
    .note("floor: the `exact` treatment with the same interior scheme on the same particles")
}

/// A convergence series of the boundary-order study.
struct OrderGroup {
    problem: String,
    label: String,
    boundary: String,
    bc: String,
    layout: String,
    /// `(n, dr, l2)`, coarsest first, solved runs only.
    points: Vec<(u64, f64, f64)>,
    /// Why the runs were skipped or failed, if none was solved.
    message: String,
    order: f64,
}

fn order_table(runs: &[RunRecord]) -> (Table, Vec<OrderGroup>) {
    let mut groups: Vec<OrderGroup> = Vec::new();
    for r in runs {
        let at = groups
            .iter()
            .position(|g| g.problem == r.problem && g.label == r.label && g.layout == r.layout);
        let k = match at {
            Some(k) => k,
            None => {
                groups.push(OrderGroup {
                    problem: r.problem.clone(),
                    label: r.label.clone(),
                    boundary: r.boundary.clone(),
                    bc: r.bc.clone(),
                    layout: r.layout.clone(),
                    points: Vec::new(),
                    message: String::new(),
                    order: f64::NAN,
                });
                groups.len() - 1
            }
        };
        match (r.status, r.n, r.dr, r.l2) {
            (Status::Ok, Some(n), Some(dr), Some(l2)) => groups[k].points.push((n, dr, l2)),
            _ => groups[k].message = not_solved(r),
        }
    }
    let mut ns: Vec<u64> = groups
        .iter()
        .flat_map(|g| g.points.iter().map(|p| p.0))
        .collect();
    ns.sort_unstable();
    ns.dedup();
    for g in &mut groups {
        g.points.sort_by_key(|p| p.0);
        let dr: Vec<f64> = g.points.iter().map(|p| p.1).collect();
        let e: Vec<f64> = g.points.iter().map(|p| p.2).collect();
        g.order = global_order(&dr, &e).unwrap_or(f64::NAN);
    }
    let mut cols: Vec<Vec<Option<f64>>> = vec![Vec::new(); ns.len()];
    let (mut problem, mut label, mut layout, mut order, mut note) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for g in &groups {
        problem.push(g.problem.clone());
        label.push(g.label.clone());
        layout.push(g.layout.clone());
        for (c, n) in cols.iter_mut().zip(&ns) {
            c.push(g.points.iter().find(|p| p.0 == *n).map(|p| p.2));
        }
        order.push(g.order.is_finite().then_some(g.order));
        note.push(g.message.clone());
    }
    let mut t = Table::new(
        "beyond-boundary-order",
        "Cubic solutions: relative L2 error and the wall treatment's own order",
    )
    .text("problem", problem)
    .text("method", label)
    .text("layout", layout);
    for (c, n) in cols.into_iter().zip(&ns) {
        t = t.float(&format!("L2 n={n}"), c);
    }
    let t = t
        .float("order", order)
        .text("status", note)
        .note("order: least-squares slope of log L2 against log dr over the solved grids")
        .note("an `exact` pair gives round-off (a cubic is reproduced): its order is meaningless");
    (t, groups)
}

/// Orders of one boundary treatment over the groups with condition `bc`, as
/// `(min, median, max, count)`.
fn order_range(groups: &[OrderGroup], boundary: &str, bc: &str, layout: Option<&str>) -> [f64; 4] {
    let mut v: Vec<f64> = groups
        .iter()
        .filter(|g| g.boundary == boundary && g.bc == bc)
        .filter(|g| layout.is_none_or(|l| g.layout == l))
        // A series at round-off (the cubic reproduced: LRBP's Dirichlet box, whose walls
        // carry the collocated nodes) has no order.
        .filter(|g| g.points.iter().any(|p| p.2 > ROUND_OFF))
        .map(|g| g.order)
        .filter(|o| o.is_finite())
        .collect();
    let count = v.len() as f64;
    let med = median(&mut v);
    let (lo, hi) = (v.first().copied(), v.last().copied());
    [lo.unwrap_or(f64::NAN), med, hi.unwrap_or(f64::NAN), count]
}

fn order_verdicts(groups: &[OrderGroup]) -> String {
    let mut out = String::from(
        "Orders per treatment over the shapes and interiors (min, median, max of the series):\n\n\
         | treatment | data | layout | series | order min | order median | order max |\n\
         |:---|:---|:---|---:|---:|---:|---:|\n",
    );
    for b in ["lrbp", "vpm", "mirror", "adami", "mdbc", "ghost"] {
        for bc in ["neumann", "dirichlet"] {
            for layout in ["vertex-centred", "cell-centred"] {
                let [lo, med, hi, count] = order_range(groups, b, bc, Some(layout));
                let _ = writeln!(
                    out,
                    "| {b} | {bc} | {layout} | {count} | {} | {} | {} |",
                    fmt_f(lo),
                    fmt_f(med),
                    fmt_f(hi)
                );
            }
        }
    }
    let verdict = |bc: &str| {
        let [lo, med, hi, count] = order_range(groups, "lrbp", bc, None);
        if !med.is_finite() {
            format!("{bc} data: not checked (no LRBP series solved)")
        } else if med >= 2.5 {
            format!(
                "{bc} data: third order (median {med:.2} over {count} series, range \
                 {lo:.2}–{hi:.2})"
            )
        } else {
            format!(
                "{bc} data: second order, not third (median {med:.2} over {count} series, \
                 range {lo:.2}–{hi:.2})"
            )
        }
    };
    let _ = writeln!(
        out,
        "\nThe paper's claim of \"third-order convergence accuracy\" for LRBP, checked on the \
         boundary's own order with the interior error removed: **{}; {}**. The claim holds \
         only where the wall value is collocated (Dirichlet: the Q2 interpolant is O(h³) in \
         values); with Neumann data the balance rows integrate the Q2 gradient, which is \
         O(h²), and the treatment is second order. On the paper's own Neumann problems the \
         claim is therefore not reproduced.\n",
        verdict("neumann"),
        verdict("dirichlet")
    );
    out
}

/// The order figure: L2 against dr per shape and condition, one colour per method, solid for
/// vertex-centred and dashed for cell-centred lattices.
struct Panels {
    title: String,
    /// Panel titles and curves: `(label, colour, dashed, points (dr, e))`.
    panels: Vec<Panel>,
    /// Scatter points per panel: `(colour, points)`.
    scatter: Vec<Vec<(usize, Points)>>,
    grid: (usize, usize),
}

impl Panels {
    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, k: usize) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        let (title, curves) = &self.panels[k];
        let pts: Vec<(f64, f64)> = curves
            .iter()
            .flat_map(|c| c.3.iter().copied())
            .chain(
                self.scatter
                    .get(k)
                    .into_iter()
                    .flatten()
                    .flat_map(|s| s.1.iter().copied()),
            )
            .filter(|(h, e)| *h > 0.0 && *e > 0.0 && e.is_finite())
            .collect();
        if pts.is_empty() {
            return Ok(());
        }
        let ((hmin, hmax), (emin, emax)) = extent(pts);
        let mut chart = frame(area, title, (16, 8), (35, 60)).build_cartesian_2d(
            (hmin / 1.15..hmax * 1.15).log_scale(),
            (emin / 2.0..emax * 2.0).log_scale(),
        )?;
        let desc = ("dr", "relative L2 error");
        mesh(&mut chart, desc, (&tick, &sci), (12, 13)).draw()?;
        for (c, p) in self.scatter.get(k).into_iter().flatten() {
            let col = crate::figures::series_colour(*c).mix(0.5);
            chart.draw_series(p.iter().map(|q| Circle::new(*q, 2, col.filled())))?;
        }
        for (label, c, dashed, p) in curves {
            let col = crate::figures::series_colour(*c);
            let style = col.stroke_width(2);
            let pts: Vec<(f64, f64)> = p
                .iter()
                .copied()
                .filter(|(h, e)| *h > 0.0 && *e > 0.0 && e.is_finite())
                .collect();
            let legend = move |(x, y): (i32, i32)| {
                PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
            };
            if *dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts.clone(), 6, 4, style))?
                    .label(label.clone())
                    .legend(legend);
            } else {
                chart
                    .draw_series(LineSeries::new(pts.clone(), style))?
                    .label(label.clone())
                    .legend(legend);
            }
            chart.draw_series(pts.iter().map(|q| Circle::new(*q, 3, col.filled())))?;
        }
        if !curves.is_empty() {
            legend(&mut chart, SeriesLabelPosition::LowerRight, 0.9, 11)?;
        }
        Ok(())
    }
}

impl Panels {
    /// The page: `grid` (rows, columns) of 430 × 400-pixel panels, titled.
    fn page(&self) -> Page<'_> {
        let size = (430 * self.grid.1 as u32, 400 * self.grid.0 as u32 + 40);
        Page::new(size, &self.title, 22)
    }
}

impl Plot for Panels {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        let areas = root.split_evenly(self.grid);
        for (k, area) in areas.iter().enumerate().take(self.panels.len()) {
            self.panel(area, k)?;
        }
        Ok(())
    }
}

fn order_figure(groups: &[OrderGroup], dir: &Path) -> Result<Option<FigureFile>, ReportError> {
    let mut problems: Vec<&str> = Vec::new();
    for g in groups {
        if !problems.contains(&g.problem.as_str()) {
            problems.push(&g.problem);
        }
    }
    let mut labels: Vec<&str> = Vec::new();
    for g in groups.iter().filter(|g| g.boundary != "exact") {
        if !labels.contains(&g.label.as_str()) {
            labels.push(&g.label);
        }
    }
    let panels: Vec<Panel> = problems
        .iter()
        .map(|p| {
            let curves = groups
                .iter()
                .filter(|g| g.problem == *p && g.boundary != "exact" && g.points.len() >= 2)
                .map(|g| {
                    let c = labels.iter().position(|l| *l == g.label).unwrap_or(0);
                    let dashed = g.layout != "vertex-centred";
                    let short = if dashed { "cell" } else { "vertex" };
                    (
                        format!("{} {short}", g.label),
                        c,
                        dashed,
                        g.points.iter().map(|q| (q.1, q.2)).collect(),
                    )
                })
                .collect();
            (p.to_string(), curves)
        })
        .collect();
    if panels.iter().all(|p| p.1.is_empty()) {
        return Ok(None);
    }
    let cols = 4.min(panels.len()).max(1);
    let rows = panels.len().div_ceil(cols);
    let plot = Panels {
        title: "The wall treatments' own order: cubic solutions (solid vertex-centred, dashed \
                cell-centred)"
            .into(),
        panels,
        scatter: Vec::new(),
        grid: (rows, cols),
    };
    Ok(Some(render(
        &plot,
        plot.page(),
        dir,
        "beyond-boundary-order",
        "Relative L2 error against dr for a cubic solution, which both interior schemes \
         reproduce: the slope is the wall treatment's own order.",
    )?))
}

/// Placement statistics of one treatment on one problem: per grid
/// `(n, dr, median, max, solved, of)`.
struct Placement {
    problem: String,
    label: String,
    boundary: String,
    grids: Vec<(u64, f64, f64, f64, usize, usize)>,
    order: f64,
    message: String,
}

impl Placement {
    /// The largest max/median ratio over the solved grids, with its grid's `n`.
    fn worst(&self) -> Option<(f64, u64)> {
        self.grids
            .iter()
            .filter(|g| g.4 > 0)
            .map(|g| (g.3 / g.2, g.0))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// Whether every run of every grid solved.
    fn complete(&self) -> bool {
        self.grids.iter().all(|g| g.4 == g.5)
    }

    /// Where the study's done-when fails: the worst ratio above the bound, the order below
    /// it, runs unsolved; empty when it holds.
    fn misses(&self) -> Vec<String> {
        let mut why = Vec::new();
        if let Some((r, n)) = self.worst()
            && r > PLACEMENT_RATIO
        {
            why.push(format!("max/median {} at n = {n}", fmt_f(r)));
        }
        if self.order.is_nan() || self.order < PLACEMENT_ORDER {
            why.push(format!("order {}", fmt_f(self.order)));
        }
        if !self.complete() {
            why.push("not every run solved".to_string());
        }
        why
    }
}

fn placement_stats(runs: &[RunRecord]) -> Vec<Placement> {
    let mut keys: Vec<(String, String, String)> = Vec::new();
    for r in runs {
        let k = (r.problem.clone(), r.label.clone(), r.boundary.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(problem, label, boundary)| {
            let mine: Vec<&RunRecord> = runs
                .iter()
                .filter(|r| r.problem == problem && r.label == label)
                .collect();
            let mut by_n: BTreeMap<u64, (f64, Vec<f64>, usize)> = BTreeMap::new();
            let mut message = String::new();
            for r in &mine {
                let Some(n) = r.n else { continue };
                let e = by_n
                    .entry(n)
                    .or_insert((r.dr.unwrap_or(f64::NAN), Vec::new(), 0));
                e.2 += 1;
                match (r.status, r.l2) {
                    (Status::Ok, Some(l2)) => e.1.push(l2),
                    _ => {
                        if message.is_empty() {
                            message = not_solved(r);
                        }
                    }
                }
            }
            let grids: Vec<(u64, f64, f64, f64, usize, usize)> = by_n
                .into_iter()
                .map(|(n, (dr, mut v, of))| {
                    let max = v.iter().copied().fold(f64::NAN, f64::max);
                    let solved = v.len();
                    (n, dr, median(&mut v), max, solved, of)
                })
                .collect();
            let dr: Vec<f64> = grids.iter().filter(|g| g.4 > 0).map(|g| g.1).collect();
            let med: Vec<f64> = grids.iter().filter(|g| g.4 > 0).map(|g| g.2).collect();
            Placement {
                problem,
                label,
                boundary,
                grids,
                order: global_order(&dr, &med).unwrap_or(f64::NAN),
                message,
            }
        })
        .collect()
}

fn placement_table(runs: &[RunRecord]) -> (Table, Vec<Placement>) {
    let stats = placement_stats(runs);
    let (mut problem, mut label, mut n) = (Vec::new(), Vec::new(), Vec::new());
    let (mut med, mut ratio, mut solved, mut order, mut status) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for s in &stats {
        // A treatment that declines the problem gets one row with its reason, not one per grid.
        if s.grids.iter().all(|g| g.4 == 0) {
            let runs: usize = s.grids.iter().map(|g| g.5).sum();
            problem.push(s.problem.clone());
            label.push(s.label.clone());
            n.push(None);
            med.push(None);
            ratio.push(None);
            solved.push(format!("0/{runs}"));
            order.push(None);
            status.push(s.message.clone());
            continue;
        }
        for g in &s.grids {
            problem.push(s.problem.clone());
            label.push(s.label.clone());
            n.push(Some(g.0));
            let some = g.4 > 0;
            med.push(some.then_some(g.2));
            ratio.push(some.then_some(g.3 / g.2));
            solved.push(format!("{}/{}", g.4, g.5));
            order.push(s.order.is_finite().then_some(s.order));
            status.push(if g.4 < g.5 {
                s.message.clone()
            } else {
                String::new()
            });
        }
    }
    let t = Table::new(
        "beyond-placement",
        "Random lattice offsets: median L2 error, max/median ratio and the order of the median",
    )
    .text("problem", problem)
    .text("method", label)
    .count("n", n)
    .float("median L2", med)
    .float("max / median", ratio)
    .text("solved", solved)
    .float("order of the median", order)
    .text("status", status)
    .note("20 offsets per grid, seeded, the same at every grid; statistics over the solved runs")
    .note("order of the median: least-squares slope of log(median L2) against log dr");
    (t, stats)
}

fn placement_findings(stats: &[Placement]) -> String {
    let mut out = String::from(
        "| problem | method | max/median, worst grid | order of the median | done-when |\n\
         |:---|:---|---:|---:|:---|\n",
    );
    // Every treatment that solved the problem; the done-when is LRBP's.
    for s in stats.iter().filter(|s| s.grids.iter().any(|g| g.4 > 0)) {
        let worst = s.worst().map_or(f64::NAN, |w| w.0);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            s.problem,
            s.label,
            fmt_f(worst),
            fmt_f(s.order),
            match (s.boundary == "lrbp", s.misses().is_empty()) {
                (false, _) => "–",
                (true, true) => "met",
                (true, false) => "not met",
            }
        );
    }
    let _ = writeln!(
        out,
        "\nDone-when of the study: for LRBP, a max/median ratio of at most {PLACEMENT_RATIO} at \
         every grid and an order of the median of at least {PLACEMENT_ORDER}, every run \
         solved.\n"
    );
    out.push_str(&placement_in_words(stats));
    out
}

/// The done-when's verdict in words, per LRBP label: on how many problems it holds, and
/// where it does not, with the worst ratio and its grid, or the order.
fn placement_in_words(stats: &[Placement]) -> String {
    let mut labels: Vec<&str> = Vec::new();
    for s in stats.iter().filter(|s| s.boundary == "lrbp") {
        if !labels.contains(&s.label.as_str()) {
            labels.push(&s.label);
        }
    }
    let mut out = String::new();
    for label in labels {
        let mine: Vec<&Placement> = stats.iter().filter(|s| s.label == label).collect();
        let misses: Vec<String> = mine
            .iter()
            .filter_map(|s| {
                let why = s.misses();
                (!why.is_empty()).then(|| format!("{} ({})", s.problem, why.join(", ")))
            })
            .collect();
        let met = mine.len() - misses.len();
        let _ = write!(out, "{label} meets it on {met} of {} problems", mine.len());
        if misses.is_empty() {
            out.push_str(".\n\n");
        } else {
            let _ = write!(out, "; not on {}.\n\n", misses.join("; "));
        }
    }
    out
}

fn placement_figure(runs: &[RunRecord], dir: &Path) -> Result<Option<FigureFile>, ReportError> {
    let stats = placement_stats(runs);
    let mut problems: Vec<&str> = Vec::new();
    let mut labels: Vec<&str> = Vec::new();
    for s in &stats {
        if !problems.contains(&s.problem.as_str()) {
            problems.push(&s.problem);
        }
        if !labels.contains(&s.label.as_str()) {
            labels.push(&s.label);
        }
    }
    let colour_of = |l: &str| labels.iter().position(|x| *x == l).unwrap_or(0);
    let panels = problems
        .iter()
        .map(|p| {
            let curves = stats
                .iter()
                .filter(|s| s.problem == *p && s.grids.iter().filter(|g| g.4 > 0).count() >= 2)
                .map(|s| {
                    let pts = s
                        .grids
                        .iter()
                        .filter(|g| g.4 > 0)
                        .map(|g| (g.1, g.2))
                        .collect();
                    (
                        format!("{} median", s.label),
                        colour_of(&s.label),
                        false,
                        pts,
                    )
                })
                .collect();
            (p.to_string(), curves)
        })
        .collect::<Vec<_>>();
    let scatter = problems
        .iter()
        .map(|p| {
            labels
                .iter()
                .map(|l| {
                    let pts = runs
                        .iter()
                        .filter(|r| r.problem == *p && r.label == *l && r.status == Status::Ok)
                        .filter_map(|r| Some((r.dr?, r.l2?)))
                        .collect();
                    (colour_of(l), pts)
                })
                .collect()
        })
        .collect();
    if panels.iter().all(|p: &(String, Vec<_>)| p.1.is_empty()) {
        return Ok(None);
    }
    let cols = 4.min(panels.len()).max(1);
    let rows = panels.len().div_ceil(cols);
    let plot = Panels {
        title: "Random lattice offsets: every run (dots) and the median (line)".into(),
        panels,
        scatter,
        grid: (rows, cols),
    };
    Ok(Some(render(
        &plot,
        plot.page(),
        dir,
        "beyond-placement",
        "Relative L2 error against dr over 20 random lattice offsets per grid: each run as a \
         dot, the median as a line.",
    )?))
}

#[cfg(test)]
#[path = "beyond_tests.rs"]
mod tests;

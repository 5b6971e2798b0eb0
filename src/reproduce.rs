//! `bcbench reproduce` and `bcbench report`: every result of Sun et al. (2023) and of the
//! benchmark's own studies from one command, and the report that puts them together.
//!
//! Runs the manifests `experiments/<name>.toml` of [`EXPERIMENTS`], then those of the added
//! studies [`STUDIES`] and [`REVIEWER_EXPERIMENTS`] that exist, through the result cache
//! ([`run_experiment`]), writes `results/<name>/{runs.csv, runs.parquet, runs.mcap}`, then
//! rebuilds the report under `paper/` from those logs ([`build_report`]): the paper's part
//! ([`bcbench_sun2023`]), then the benchmark's own parts ([`bcbench_studies`]).
//!
//! Entry points: [`reproduce`], [`report`], [`build_report`].
//!
//! # note
//! The cache lives in `results/cache` and is keyed by the inputs and the code version, so a
//! second `reproduce` with unchanged code solves nothing, and an interrupted one resumes with
//! the cases it had not finished.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use bcbench_harness::{
    Error, Manifest, PluginKind, Profile, REPORT_INDEX, REPORT_SET_FILE, Registry, RunRecord,
    Status, Store, progress_bar, run_experiment, with_threads,
};
use bcbench_report::{
    Doc, FigureFile, FigureLink, Report, ReportError, TableFiles, write_markdown, write_site,
};
use bcbench_studies::{BEYOND_EXPERIMENTS, STOP_EXPERIMENTS, beyond, reviewer, stops, treatments};
use bcbench_sun2023::{PAPER_EXPERIMENTS, Reference, Studies, draw_figures, report_tables};

use bcbench_studies::Reviewer;
pub use bcbench_studies::{REVIEWER_EXPERIMENTS, STUDIES};

/// Where `reproduce` reads and writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReproduceOptions {
    /// Directory of the manifests (`experiments`).
    pub experiments: PathBuf,
    /// Directory of the run outputs and the cache (`results`).
    pub results: PathBuf,
    /// Directory of the paper's numbers (`reference`).
    pub reference: PathBuf,
    /// Directory of the report (`paper`).
    pub paper: PathBuf,
    /// Use the result cache (`results/cache`).
    pub cache: bool,
    /// Worker threads (`None`: one per core); results do not depend on it.
    pub threads: Option<u16>,
    /// Keep every study's outputs as this stored baseline (`results/runs/<tag>`).
    pub tag: Option<bcbench_harness::Tag>,
    /// Also write the report as a static site (`paper/site`).
    pub html: bool,
    /// The stored tags (BASE, NEW) the site's compare page compares [default: the two newest
    /// by their recorded time, the older as BASE].
    pub compare: Option<[String; 2]>,
    /// How much of each manifest runs ([`Profile::FULL`]: all of it).
    pub profile: Profile,
}

impl Default for ReproduceOptions {
    fn default() -> Self {
        Self {
            experiments: "experiments".into(),
            results: "results".into(),
            reference: "reference".into(),
            paper: "paper".into(),
            cache: true,
            threads: None,
            tag: None,
            html: false,
            compare: None,
            profile: Profile::FULL,
        }
    }
}

/// The experiments of the reproduction: the paper's three in its order (Section 3.1, 3.2,
/// 3.3), then the three of "Beyond the paper" (`exact-floor`, `boundary-order`,
/// `placement`).
pub const EXPERIMENTS: [&str; 6] = [
    PAPER_EXPERIMENTS[0],
    PAPER_EXPERIMENTS[1],
    PAPER_EXPERIMENTS[2],
    BEYOND_EXPERIMENTS[0],
    BEYOND_EXPERIMENTS[1],
    BEYOND_EXPERIMENTS[2],
];

/// The file under the results directory where [`reproduce`] writes each study's case count
/// and wall time (CSV: experiment, cases, computed, cache_hits, wall_s).
pub const TIMES_FILE: &str = "reproduce-times.csv";

/// The title of the report's last part, the studies the paper does not make; each study
/// module writes its own sections in it.
const BEYOND_TITLE: &str = "8. Beyond the paper";

/// What [`build_report`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFiles {
    /// The index, `REPRODUCTION.md`.
    pub report: PathBuf,
    /// Every Markdown page, the index first.
    pub pages: Vec<PathBuf>,
    /// Every page of the site (`site/*.html`, the index first), if it was asked for.
    pub site: Vec<PathBuf>,
    /// The tables.
    pub tables: Vec<TableFiles>,
    /// The figures.
    pub figures: Vec<FigureFile>,
}

/// Rebuilds the report from the logs under `results` and the reference numbers in
/// `reference`, writing everything under `paper`: the index `REPRODUCTION.md`, the pages of
/// its parts under `reproduction/` (the paper's claims, then the benchmark's own parts), and
/// with `html` the same pages as a site under `site/` (with `compare`, its compare page).
/// `natural` gives the lattice layout
/// each boundary treatment declares natural ([`bcbench_harness::Registry::natural_layout`]).
pub fn build_report(
    results: &Path,
    reference: &Path,
    paper: &Path,
    code_version: &str,
    natural: &dyn Fn(&str) -> bcbench_core::Layout,
    html: bool,
    compare: Option<&bcbench_harness::Comparison>,
) -> Result<ReportFiles, ReportError> {
    let tuned = crate::tuning::stored(reference)?;
    let tuned_defaults = tuned
        .as_ref()
        .map(crate::tuning::changed_defaults)
        .unwrap_or_default();
    let reference = Reference::load(reference)?;
    let studies = Studies::load(results)?;
    let tables = report_tables(&studies, &reference);
    let [regular, noisy, timing] = treatments::load(results)?;
    let mut treatment_tables = treatments::tables(&regular, &noisy, natural);
    treatment_tables.extend(treatments::timing::table(&timing));
    let mut tables = tables;
    tables.extend(treatment_tables.iter().cloned());
    let table_dir = paper.join("tables");
    let mut table_files = Vec::new();
    for t in &tables {
        table_files.push(t.write(&table_dir)?);
    }
    let mut figures = draw_figures(
        &studies.convergence,
        &studies.irregular,
        &studies.shapes,
        &reference.levels()?,
        &paper.join("figures"),
    )?;
    let cost = bcbench_studies::cost_figure(&regular, natural, &paper.join("figures"))?;
    let link = cost.as_ref().map(|f| FigureLink::of(f, paper));
    figures.extend(cost);
    let treatments = treatments::section(&treatment_tables, link, &regular, &noisy, natural);
    let reviewer = Reviewer::load(results)?;
    figures.extend(reviewer::figures(
        &reviewer,
        &studies,
        &reference.level("mps_vpm")?,
        &paper.join("figures"),
    )?);
    let claims = bcbench_sun2023::render(&bcbench_sun2023::Inputs {
        studies: &studies,
        reference: &reference,
        tables: &tables,
        figures: &figures,
        paper_dir: paper,
        code_version,
        tuned: &tuned_defaults,
    })?;
    // The part of our own studies comes last, so the paper's sections stay as they were.
    let mut beyond_doc = Doc::new("beyond", BEYOND_TITLE);
    let beyond = beyond::build(&mut beyond_doc, results, paper, natural)?;
    reviewer::section(&mut beyond_doc, &reviewer, &studies, &reference, &figures)?;
    let beyond_part = beyond_doc.finish();
    table_files.extend(beyond.tables);
    figures.extend(beyond.figures);
    let mut parts = vec![claims.part, treatments];
    if let Some(file) = &tuned {
        let (part, table) = crate::tuning::part(file);
        table_files.push(table.write(&table_dir)?);
        parts.push(part);
    }
    if !beyond_part.is_empty() {
        parts.push(beyond_part);
    }
    let mut stops_doc = Doc::new("stops", "Where each treatment stops");
    let stops = stops::build(&mut stops_doc, results, paper)?;
    table_files.extend(stops.tables);
    let stops_part = stops_doc.finish();
    if !stops_part.is_empty() {
        parts.push(stops_part);
    }
    let report = Report {
        index: "REPRODUCTION".into(),
        pages_dir: "reproduction".into(),
        title: claims.title,
        intro: claims.intro,
        parts,
    };
    let pages = write_markdown(&report, paper)?;
    let site = if html {
        write_site(&report, &paper.join("site"), compare)?
    } else {
        Vec::new()
    };
    Ok(ReportFiles {
        report: paper.join("REPRODUCTION.md"),
        pages,
        site,
        tables: table_files,
        figures,
    })
}

/// Runs the three experiments and the added studies whose manifests exist (through the cache
/// unless `options.cache` is off), then writes the report. Prints one line per experiment and the report's files to `out`.
pub fn reproduce(
    options: &ReproduceOptions,
    registry: &Registry,
    out: &mut dyn Write,
) -> Result<(), Error> {
    let store = options
        .cache
        .then(|| Store::new(options.results.join("cache")));
    // The paper's experiments and ours must exist; the added studies run where their manifest
    // is present.
    let path = |name: &str| options.experiments.join(format!("{name}.toml"));
    let manifests = EXPERIMENTS
        .iter()
        .copied()
        .chain(
            STUDIES
                .iter()
                .chain(REVIEWER_EXPERIMENTS.iter())
                .chain(STOP_EXPERIMENTS.iter())
                .copied()
                .filter(|name| path(name).is_file()),
        )
        .map(|name| Manifest::load(&path(name), registry).map(|m| m.profiled(&options.profile)))
        .collect::<Result<Vec<_>, _>>()?;
    if !options.profile.is_full() {
        writeln!(out, "{}", options.profile.describe())?;
    }
    // The defaults in use are the tuned ones and the training set is held out, or nothing
    // runs.
    let tuned = crate::tuning::check(&options.reference, registry, &manifests)?;
    writeln!(
        out,
        "defaults checked against {}/tuning/{} ({} treatments; {} manifests held out from its training set)",
        options.reference.display(),
        bcbench_tune::TUNED_FILE,
        tuned.treatments.len(),
        manifests.len()
    )?;
    // An existing tag stops the run before any case.
    let tags = options.results.join(bcbench_harness::TAGS_DIR);
    let mut stage = (options.tag.as_ref())
        .map(|t| bcbench_harness::TagStage::begin(&tags, t))
        .transpose()?;
    let start = Instant::now();
    let mut beyond_s = 0.0;
    let mut times = String::from("experiment,cases,computed,cache_hits,wall_s\n");
    for manifest in &manifests {
        let name = &manifest.experiment.name;
        let dir = options.results.join(name);
        let bar = progress_bar(manifest.cases().len(), name, "cases");
        let tick = |r: &RunRecord| {
            bar.set_message(format!(
                "{} {} n={}",
                r.problem,
                r.label,
                r.n.map_or_else(|| "-".into(), |n| n.to_string())
            ));
            bar.inc(1);
        };
        let t = Instant::now();
        let (runs, stats) = with_threads(options.threads, || {
            run_experiment(manifest, registry, &dir, store.as_ref(), Some(&tick))
        })??;
        bar.finish_and_clear();
        if REVIEWER_EXPERIMENTS.contains(&name.as_str())
            || STOP_EXPERIMENTS.contains(&name.as_str())
        {
            beyond_s += t.elapsed().as_secs_f64();
        }
        for w in &stats.warnings {
            eprintln!("warning: {w}");
        }
        if let Some(stage) = &mut stage {
            stage.add(&dir)?;
        }
        let ok = runs.iter().filter(|r| r.0.status == Status::Ok).count();
        times.push_str(&format!(
            "{name},{},{},{},{:.2}\n",
            runs.len(),
            stats.computed,
            stats.hits,
            t.elapsed().as_secs_f64()
        ));
        writeln!(
            out,
            "{name:<12} {:>4} cases ({ok} ok): {:>4} computed, {:>4} from the cache, {:>7.2} s -> {}",
            runs.len(),
            stats.computed,
            stats.hits,
            t.elapsed().as_secs_f64(),
            dir.display()
        )?;
    }
    writeln!(
        out,
        "experiments: {:.2} s in all, {beyond_s:.2} s of them for the studies beyond the paper",
        start.elapsed().as_secs_f64()
    )?;
    // The wall time of each study, for paper/PERFORMANCE.md (cache hits make a study fast:
    // the `computed` column says how much of it was solved).
    let times_file = options.results.join(TIMES_FILE);
    std::fs::create_dir_all(&options.results)
        .and_then(|()| std::fs::write(&times_file, times))
        .map_err(|source| {
            Error::Output(bcbench_harness::OutputError::Io {
                path: times_file,
                source,
            })
        })?;
    if let (Some(stage), Some(tag)) = (stage, &options.tag) {
        let at = stage.commit(registry.code_version())?;
        writeln!(out, "tagged `{tag}`: {}", at.display())?;
    }
    report(options, registry, out)
}

/// Rebuilds the report from the logs and prints where it went; `registry` is that of the
/// binary writing it (its code version, and the layout each treatment declares natural).
pub fn report(
    options: &ReproduceOptions,
    registry: &Registry,
    out: &mut dyn Write,
) -> Result<(), Error> {
    let t = Instant::now();
    // Each treatment's natural layout, read once (building a plugin per lookup is wasted work).
    let natural: std::collections::BTreeMap<&str, bcbench_core::Layout> = registry
        .plugins()
        .into_iter()
        .filter(|(kind, _)| *kind == PluginKind::Boundary)
        .map(|(_, info)| (info.name, registry.natural_layout(info.name)))
        .collect();
    let (paper, code) = (&options.paper, registry.code_version());
    let comparison = if options.html {
        crate::compare::site_comparison(&options.results, options.compare.as_ref())?
    } else {
        None
    };
    let files = bcbench_harness::write_tree(
        paper,
        REPORT_SET_FILE,
        "report",
        code,
        &[REPORT_INDEX],
        |dir| {
            let names: Vec<&str> = EXPERIMENTS
                .iter()
                .chain(&STUDIES)
                .chain(&REVIEWER_EXPERIMENTS)
                .chain(&STOP_EXPERIMENTS)
                .copied()
                .collect();
            bcbench_harness::check_results(
                &options.experiments,
                &options.results,
                &names,
                registry,
            )?
            .iter()
            .for_each(|w| eprintln!("warning: {w}"));
            build_report(
                &options.results,
                &options.reference,
                dir,
                code,
                &|b: &str| natural.get(b).copied().unwrap_or_default(),
                options.html,
                comparison.as_ref(),
            )
            .map_err(Error::from)
        },
    )?;
    let site = if files.site.is_empty() {
        String::new()
    } else {
        format!(", site {}", paper.join("site").display())
    };
    writeln!(
        out,
        "report: {} tables, {} figures, {} and {} more pages{site} ({:.2} s)",
        files.tables.len(),
        files.figures.len(),
        paper.join(REPORT_INDEX).display(),
        files.pages.len().saturating_sub(1),
        t.elapsed().as_secs_f64()
    )?;
    Ok(())
}

/// The Markdown pages of the report under `paper`: `REPRODUCTION.md`, then every page of
/// `reproduction/` in name order, each after a line naming it; empty where there is none.
pub fn read_report(paper: &Path) -> String {
    let mut files = vec![paper.join("REPRODUCTION.md")];
    let mut pages: Vec<PathBuf> = std::fs::read_dir(paper.join("reproduction"))
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    pages.sort();
    files.extend(pages);
    let mut out = String::new();
    for f in files {
        if let Ok(text) = std::fs::read_to_string(&f) {
            let name = f.strip_prefix(paper).unwrap_or(&f);
            out.push_str(&format!("<!-- {} -->\n", name.display()));
            out.push_str(&text);
        }
    }
    out
}

/// For tests of a filled cache: reproduces again, asserts that every experiment line reports
/// no computed case and that the report's pages read `report` ([`read_report`]) again.
///
/// # Panics
/// When the run fails, prints no experiment line, computes a case or rewrites another report.
pub fn assert_cached_rerun(options: &ReproduceOptions, registry: &Registry, report: &str) {
    let mut out = Vec::new();
    reproduce(options, registry, &mut out).expect("the rerun succeeds");
    let text = String::from_utf8(out).expect("the rerun prints text");
    let experiments: Vec<&str> = text.lines().filter(|l| l.contains(" cases (")).collect();
    assert!(!experiments.is_empty(), "{text}");
    assert!(
        experiments.iter().all(|l| l.contains(" 0 computed")),
        "{text}"
    );
    let again = read_report(&options.paper);
    assert!(!again.is_empty(), "the rerun writes the report");
    assert_eq!(report, again, "the report depends only on the logs");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduce_writes_logs_tables_figures_and_report_then_hits_the_cache() {
        let root = std::env::temp_dir().join(format!("bcbench-reproduce-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let options = ReproduceOptions {
            // Tiny versions of the three experiments: the whole pipeline in seconds.
            experiments: Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny"),
            results: root.join("results"),
            reference: Path::new(env!("CARGO_MANIFEST_DIR")).join("reference"),
            paper: root.join("paper"),
            cache: true,
            threads: Some(2),
            tag: None,
            html: true,
            compare: None,
            profile: Profile::FULL,
        };
        let registry = crate::registry().unwrap();
        let mut out = Vec::new();
        reproduce(&options, &registry, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("0 from the cache"), "{text}");
        for name in EXPERIMENTS.iter().chain(&STUDIES) {
            for file in ["runs.csv", "runs.parquet", "runs.mcap"] {
                assert!(
                    options.results.join(name).join(file).is_file(),
                    "{name}/{file}"
                );
            }
        }
        let report = read_report(&options.paper);
        // Every page is short and every link between pages resolves.
        let mut pages = vec![options.paper.join("REPRODUCTION.md")];
        pages.extend(
            std::fs::read_dir(options.paper.join("reproduction"))
                .unwrap()
                .map(|e| e.unwrap().path()),
        );
        assert!(pages.len() >= 4, "{pages:?}");
        for p in &pages {
            let len = std::fs::metadata(p).unwrap().len() as usize;
            assert!(
                len < bcbench_report::MAX_PAGE_BYTES,
                "{}: {len} bytes",
                p.display()
            );
        }
        let broken = bcbench_report::check_links(&pages).unwrap();
        assert!(broken.is_empty(), "{broken:#?}");
        let index = std::fs::read_to_string(&pages[0]).unwrap();
        assert!(index.contains("| source | claim | verdict |"), "{index}");
        assert!(index.contains("](reproduction/treatments.md)"), "{index}");
        // The site: a page per Markdown page, the same numbers as the tables.
        let site = options.paper.join("site");
        assert!(site.join("index.html").is_file());
        assert!(site.join("assets/uPlot.iife.min.js").is_file());
        let html = std::fs::read_to_string(site.join("treatments.html")).unwrap();
        assert!(
            html.contains("<figure class=\"chart\""),
            "a chart of the treatments"
        );
        for needle in [
            "1. Convergence on the Neumann box",
            "2. Irregular particles",
            "3. Other boundary shapes",
            "5. Errata",
            "Eqs. 27–28",
            "Does LRBP beat VPM over the 3 perturbed layouts?",
            registry.code_version(),
            "figures/fig5-convergence.png",
            "# 7. Which wall treatment?",
            "**The solver does not move Table 1.** Over the 9 cases",
            "- solver: `iterative:gmres+amg` (iterative runs: at most",
            "tables/treatments-mps.csv",
            "figures/fig-treatments-cost.png",
            "# 8. Beyond the paper",
            "8.1 The exact floor",
            "8.2 The boundary treatment's own order",
            "8.3 Where the lattice sits",
            "figures/beyond-placement.png",
        ] {
            assert!(report.contains(needle), "missing `{needle}` in the report");
        }
        assert!(
            !report.contains(&root.display().to_string()),
            "no absolute paths"
        );
        // The summary's counts add up to the number of statements checked, all of which ran.
        let summary = report
            .lines()
            .find(|l| l.contains("statements of the paper checked"))
            .expect("a summary line");
        let numbers: Vec<usize> = summary
            .split(|c: char| !c.is_ascii_digit())
            .filter_map(|w| w.parse().ok())
            .collect();
        assert_eq!(numbers[..4], [19, numbers[1], numbers[2], 0], "{summary}");
        assert_eq!(
            numbers[1] + numbers[2] + numbers[3],
            numbers[0],
            "{summary}"
        );
        // Three seeds cannot make a Wilcoxon test significant: the comparison differs.
        let row = "| Section 3.2, Fig. 7 | MPS-LRBP is more accurate than MPS-VPM on irregular \
                   particles | **differs**: LRBP wins on only 3 of 3 seeds |";
        assert!(report.contains(row), "{report}");
        for fig in [
            "fig5-convergence",
            "fig7-seeds",
            "fig10-boundary",
            "fig11-error-maps",
            "fig-treatments-cost",
        ] {
            let png =
                std::fs::read(options.paper.join("figures").join(format!("{fig}.png"))).unwrap();
            assert_eq!(&png[1..4], b"PNG", "{fig}");
        }
        assert!(options.paper.join("tables/table1.parquet").is_file());
        assert!(
            options
                .paper
                .join("tables/treatments-mps.parquet")
                .is_file()
        );

        // A second run computes nothing and rewrites the same report.
        assert_cached_rerun(&options, &registry, &report);
        let _ = std::fs::remove_dir_all(&root);
    }
}

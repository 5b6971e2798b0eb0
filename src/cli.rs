//! The command line: `bcbench run MANIFEST [--shard K/N]`, `bcbench merge OUT SHARD…`,
//! `bcbench slurm MANIFEST --tasks N`, `bcbench check PAIR…|--all`, `bcbench reproduce`,
//! `bcbench report`, `bcbench inspect LOG`, `bcbench export-vtk LOG`, `bcbench methods`,
//! `bcbench cache prune` and `bcbench compare BASE NEW`.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::ReproduceOptions;
use bcbench_harness::Profile;
use bcbench_harness::{
    Error, LimitSetting, Limits, LogError, Manifest, OutputError, Pair, PluginKind, ReportFormat,
    RunOptions, RunRecord, Shard, Store, check_command, diagnostics, input_error, inspect,
    log_notes, progress_bar, prune_cache, run_experiment_with, run_shard, set_limits, summary,
    with_threads,
};
use bcbench_harness::{TAGS_DIR, Tag, TagStage};
use clap::{Parser, Subcommand};

/// Reproducible benchmark of wall boundary treatments for the pressure Poisson equation.
#[derive(Debug, Parser)]
#[command(name = "bcbench", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// Raise a cap on a size that input controls, for this invocation: NAME=VALUE, repeatable
    /// (such as `--limit input-bytes=100000000`); every refusal names the limit to raise.
    #[arg(long = "limit", value_name = "NAME=VALUE", global = true)]
    pub limits: Vec<LimitSetting>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run every case of a manifest (through the result cache); write DIR/runs.csv,
    /// DIR/runs.parquet and DIR/runs.mcap and print the convergence tables.
    Run {
        /// The experiment manifest (TOML).
        manifest: PathBuf,
        /// Output directory [default: results/<experiment name>].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Also print every run's diagnostics (node counts, residual, multiplier).
        #[arg(short, long)]
        verbose: bool,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        threads: Option<u16>,
        /// Compute every case, ignoring and not filling the result cache (DIR/../cache).
        #[arg(long)]
        no_cache: bool,
        /// The result cache directory [default: DIR/../cache].
        #[arg(long, value_name = "DIR", conflicts_with = "no_cache")]
        cache: Option<PathBuf>,
        /// Run only shard K of N: a share of the cases balanced by estimated cost; DIR also
        /// gets shard.json, for `bcbench merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<Shard>,
        /// Also write each solved case's matrix, right-hand side and solution in Matrix Market
        /// format under DIR/<case_id>/ (such cases are computed, not read from the cache).
        #[arg(long, value_name = "DIR", conflicts_with = "shard")]
        export_matrix: Option<PathBuf>,
        /// Keep the run's outputs as the stored baseline NAME in DIR/../runs/NAME (with the
        /// code version and host), for `bcbench compare`; an existing tag is refused.
        #[arg(long, value_name = "NAME", value_parser = parse_tag, conflicts_with = "shard")]
        tag: Option<Tag>,
    },
    /// Merge the output directories of `run --shard` into OUT/runs.{csv,parquet,mcap}, in the
    /// manifest's case order; fails, listing them, if some cases are in no shard.
    Merge {
        /// Output directory of the merged run.
        out: PathBuf,
        /// Shard output directories (a case in several is kept once).
        #[arg(value_name = "SHARD_DIR", required = true)]
        shards: Vec<PathBuf>,
        /// Write what the shards delivered even if some cases are missing (they are listed).
        #[arg(long)]
        allow_missing: bool,
    },
    /// Write a Slurm job array running a manifest in N shards, and a merge job that waits for
    /// it; print how to submit, watch and resubmit.
    Slurm(crate::commands::SlurmArgs),
    /// Export the runs of a run log (runs.mcap) as VTK files for ParaView: one .vtp per run
    /// with point fields, and OUT/runs.pvd.
    ExportVtk {
        /// The log.
        log: PathBuf,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Run the paper's three experiments (through the result cache), write
    /// results/EXPERIMENT/{runs.csv,runs.parquet,runs.mcap}, then the report in paper/.
    Reproduce {
        /// Where to read and write.
        #[command(flatten)]
        dirs: ReproduceDirs,
        /// Compute every case, ignoring and not filling the result cache (results/cache).
        #[arg(long)]
        no_cache: bool,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        threads: Option<u16>,
        /// Keep every study's outputs as the stored baseline NAME in RESULTS/runs/NAME.
        #[arg(long, value_name = "NAME", value_parser = parse_tag)]
        tag: Option<Tag>,
        /// How much of each manifest to run: `full`, or `ci` (the 4 coarsest resolutions, 3
        /// offsets and 3 seeds per manifest, a subset of the full run's cases). With `ci`, the
        /// results and the report go to RESULTS/ci and RESULTS/ci/paper unless --results or
        /// --paper is given.
        #[arg(long, value_enum, default_value_t = ProfileArg::Full)]
        profile: ProfileArg,
    },
    /// Rebuild the tables, figures and paper/REPRODUCTION.md with its pages (and with --html
    /// the site paper/site) from the stored run logs, without solving anything.
    Report {
        /// Where to read and write.
        #[command(flatten)]
        dirs: ReproduceDirs,
    },
    /// Compare two runs case by case (matched by experiment, problem, label, resolution,
    /// layout, offset and seed): cases on one side only, every changed metric with NEW/BASE,
    /// the change of each series' global order, and a summary, worst regressions first.
    /// Exits 0, or 1 when a gate of --gates is breached, or 2 when an input cannot be read.
    Compare(crate::compare::CompareArgs),
    /// List the runs of a run log (runs.mcap): one line per run.
    Inspect {
        /// The log.
        file: PathBuf,
    },
    /// List the registered plugins: kind, name, summary (and, for a boundary treatment, the
    /// lattice layout it declares natural).
    Methods,
    /// Manage the result cache.
    Cache {
        /// What to do with it.
        #[command(subcommand)]
        action: CacheAction,
    },
    /// Run the conformance battery (patch tests, convergence, robustness) on method pairs and
    /// print the scorecard; exits non-zero iff a supported check fails.
    Check {
        /// Pairs to check, as BOUNDARY/INTERIOR (such as `lrbp/ls`).
        #[arg(
            value_name = "BOUNDARY/INTERIOR",
            value_parser = Pair::parse,
            required_unless_present = "all",
            conflicts_with = "all"
        )]
        pairs: Vec<Pair>,
        /// Check every registered boundary treatment with every interior scheme.
        #[arg(long)]
        all: bool,
        /// Scorecard format.
        #[arg(long, value_enum, default_value_t)]
        format: ReportFormat,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        threads: Option<u16>,
    },
}

/// `bcbench cache` actions.
#[derive(Debug, Subcommand)]
pub enum CacheAction {
    /// Remove the entries of code versions other than this binary's (they can never be hit
    /// again), and unreadable entries; print how many entries and bytes were removed.
    Prune {
        /// The cache directory.
        #[arg(long, value_name = "DIR", default_value = "results/cache")]
        cache: PathBuf,
    },
}

/// The directories `reproduce` and `report` use.
#[derive(Debug, Clone, clap::Args)]
pub struct ReproduceDirs {
    /// Directory of the experiment manifests.
    #[arg(long, value_name = "DIR", default_value = "experiments")]
    pub experiments: PathBuf,
    /// Directory of the run outputs and the cache.
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,
    /// Directory of the paper's reference numbers.
    #[arg(long, value_name = "DIR", default_value = "reference")]
    pub reference: PathBuf,
    /// Directory of the report.
    #[arg(long, value_name = "DIR", default_value = "paper")]
    pub paper: PathBuf,
    /// Also write the report as a static site, DIR/site/index.html (no server, no network).
    #[arg(long)]
    pub html: bool,
    /// With --html: the two stored tags (in RESULTS/runs) the site's compare page compares
    /// [default: the two newest by their recorded time, the older as BASE].
    #[arg(long, num_args = 2, value_names = ["BASE", "NEW"], requires = "html")]
    pub compare: Option<Vec<String>>,
}

/// The run profiles of `reproduce --profile`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProfileArg {
    /// Every case of every manifest.
    Full,
    /// A continuous-integration size ([`Profile::CI`]).
    Ci,
}

impl ProfileArg {
    /// The harness profile.
    pub fn profile(self) -> Profile {
        match self {
            Self::Full => Profile::FULL,
            Self::Ci => Profile::CI,
        }
    }
}

/// A tag name from the command line.
fn parse_tag(text: &str) -> Result<Tag, String> {
    Tag::parse(text).map_err(|e| e.to_string())
}

impl ReproduceDirs {
    fn options(&self, cache: bool) -> ReproduceOptions {
        ReproduceOptions {
            experiments: self.experiments.clone(),
            results: self.results.clone(),
            reference: self.reference.clone(),
            paper: self.paper.clone(),
            cache,
            threads: None,
            tag: None,
            html: self.html,
            compare: self
                .compare
                .as_ref()
                .and_then(|p| <[String; 2]>::try_from(p.clone()).ok()),
            profile: Profile::FULL,
        }
    }
}

/// Runs a parsed command line, printing to `out` (progress goes to stderr).
pub fn execute(cli: &Cli, out: &mut dyn Write) -> Result<(), Error> {
    set_limits(cli.limits.iter().fold(Limits::DEFAULT, |l, s| l.with(s)));
    let registry = crate::registry()?;
    match &cli.command {
        Command::Check {
            pairs,
            all,
            format,
            threads,
        } => check_command(&registry, pairs, *all, *format, *threads, out),
        Command::Cache {
            action: CacheAction::Prune { cache },
        } => {
            let stats = prune_cache(cache, registry.code_version())?;
            writeln!(
                out,
                "{}: removed {} entries ({} unreadable), {} bytes; kept {} of the current code \
                 version",
                cache.display(),
                stats.removed,
                stats.unreadable,
                stats.bytes,
                stats.kept
            )?;
            Ok(())
        }
        Command::Methods => {
            for (kind, info) in registry.plugins() {
                write!(out, "{kind:<9} {:<10} {}", info.name, info.summary)?;
                if kind == PluginKind::Boundary
                    && let Some((layout, source)) = registry.natural_placement(info.name)
                {
                    write!(
                        out,
                        " [natural layout: {}; source: {source}]",
                        layout.as_str()
                    )?;
                }
                writeln!(out)?;
            }
            Ok(())
        }
        Command::Reproduce {
            dirs,
            no_cache,
            threads,
            tag,
            profile,
        } => {
            let mut options = ReproduceOptions {
                threads: *threads,
                tag: tag.clone(),
                profile: profile.profile(),
                ..dirs.options(!*no_cache)
            };
            // A smaller profile never writes over the full run's results and report.
            if *profile != ProfileArg::Full {
                let sub = options.results.join(profile.profile().name);
                if options.paper == Path::new("paper") {
                    options.paper = sub.join("paper");
                }
                if options.results == Path::new("results") {
                    options.results = sub;
                }
            }
            crate::reproduce(&options, &registry, out)
        }
        Command::Report { dirs } => crate::report(&dirs.options(true), &registry, out),
        Command::Inspect { file } => {
            let notes = log_notes(file, registry.code_version())?;
            let text = inspect(file).map_err(|e| match e {
                LogError::Io { path, source } => Error::Input(OutputError::Io { path, source }),
                e => input_error(file, e),
            })?;
            write!(out, "{text}")?;
            notes.iter().try_for_each(|n| writeln!(out, "note: {n}"))?;
            Ok(())
        }
        Command::Compare(args) => crate::compare::run(args, out),
        Command::Merge {
            out: dir,
            shards,
            allow_missing,
        } => crate::commands::merge(dir, shards, *allow_missing, out),
        Command::Slurm(args) => crate::commands::slurm(args, &registry, out),
        Command::ExportVtk { log, out: dir } => crate::commands::export_vtk(log, dir, out),
        Command::Run {
            manifest,
            out: dir,
            verbose,
            threads,
            no_cache,
            cache,
            shard,
            export_matrix,
            tag,
        } => {
            let manifest = Manifest::load(manifest, &registry)?;
            let dir = dir
                .clone()
                .unwrap_or_else(|| PathBuf::from("results").join(&manifest.experiment.name));
            // Tags sit beside the cache: results/<name> -> results/runs/<tag>. An existing
            // tag stops the run before any case.
            let tags = dir.parent().unwrap_or(&dir).join(TAGS_DIR);
            let mut stage = tag
                .as_ref()
                .map(|t| TagStage::begin(&tags, t))
                .transpose()?;
            let bar = progress_bar(
                crate::commands::case_count(&manifest, &registry, *shard),
                "",
                "cases",
            );
            let tick = |r: &RunRecord| {
                bar.set_message(format!(
                    "{} n={}",
                    r.label,
                    r.n.map_or_else(|| "-".into(), |n| n.to_string())
                ));
                bar.inc(1);
            };
            // The cache sits beside the output directory: results/<name> -> results/cache.
            let store = (!*no_cache).then(|| {
                Store::new(
                    cache
                        .clone()
                        .unwrap_or_else(|| dir.parent().unwrap_or(&dir).join("cache")),
                )
            });
            let mut plan = None;
            let (results, stats) = with_threads(*threads, || match shard {
                None => run_experiment_with(
                    &manifest,
                    &registry,
                    &dir,
                    store.as_ref(),
                    &RunOptions {
                        keep_fields: true,
                        progress: Some(&tick),
                        export_matrix: export_matrix.as_deref(),
                    },
                ),
                Some(shard) => run_shard(
                    &manifest,
                    &registry,
                    &dir,
                    store.as_ref(),
                    Some(&tick),
                    *shard,
                )
                .map(|(runs, stats, info)| {
                    plan = Some(info);
                    (runs, stats)
                }),
            })??;
            bar.finish_and_clear();
            for w in &stats.warnings {
                eprintln!("warning: {w}");
            }
            let records: Vec<RunRecord> = results.iter().map(|r| r.0.clone()).collect();
            let log = dir.join("runs.mcap");
            writeln!(
                out,
                "experiment `{}`: {} cases{}",
                manifest.experiment.name,
                records.len(),
                shard.map_or_else(String::new, |s| format!(" (shard {s})"))
            )?;
            if let Some(info) = &plan {
                crate::commands::describe_shard(info, out)?;
            }
            if *verbose {
                writeln!(out)?;
                write!(out, "{}", diagnostics(&records))?;
            }
            write!(out, "{}", summary(&records))?;
            writeln!(
                out,
                "{} computed, {} from the cache",
                stats.computed, stats.hits
            )?;
            writeln!(
                out,
                "wrote {}, {}, {} and {}",
                dir.join("runs.csv").display(),
                dir.join("runs.parquet").display(),
                log.display(),
                dir.join(bcbench_harness::OUTPUTS_FILE).display()
            )?;
            if let (Some(mut stage), Some(tag)) = (stage.take(), tag) {
                stage.add(&dir)?;
                let at = stage.commit(registry.code_version())?;
                writeln!(out, "tagged `{tag}`: {}", at.display())?;
            }
            Ok(())
        }
    }
}

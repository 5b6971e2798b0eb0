//! The commands that spread an experiment over machines (`merge`, `slurm`) and export its
//! log (`export-vtk`), and the shard helpers of `run`.

use std::io::Write;
use std::path::{Path, PathBuf};

use bcbench_harness::{
    Error, Manifest, Registry, Shard, ShardInfo, SlurmOptions, export_vtk as export, merge_shards,
    output_error, slurm_instructions, write_slurm,
};

/// `bcbench slurm`: where and how the job array runs.
#[derive(Debug, Clone, clap::Args)]
pub struct SlurmArgs {
    /// The experiment manifest (TOML).
    pub manifest: PathBuf,
    /// Array tasks: the manifest runs in this many shards, one per task.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub tasks: u32,
    /// At most K tasks at once (`--array=1-N%K`) [default: no limit].
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
    pub parallel: Option<u32>,
    /// Slurm partition [default: the cluster's default].
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each task and of the merge, in Slurm syntax (such as 1:00:00).
    #[arg(long, value_name = "T")]
    pub time: Option<String>,
    /// Output directory: shards in DIR/shard-K, the merged run in DIR, scripts and logs in
    /// DIR/slurm [default: results/<experiment name>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The result cache shared by the tasks [default: DIR/../cache].
    #[arg(long, value_name = "DIR")]
    pub cache: Option<PathBuf>,
}

/// The number of cases `run` will compute: all, or the shard's.
pub fn case_count(manifest: &Manifest, registry: &Registry, shard: Option<Shard>) -> usize {
    let cases = manifest.cases();
    match shard.and_then(|s| ShardInfo::new(&manifest.experiment.name, &cases, registry, s).ok()) {
        Some(info) => info.cases.len(),
        None => cases.len(),
    }
}

/// One line about a shard's share of the plan.
pub fn describe_shard(info: &ShardInfo, out: &mut dyn Write) -> Result<(), Error> {
    let total: f64 = info.plan.iter().map(|e| e.cost).sum();
    let share = if total > 0.0 {
        100.0 * info.cost() / total
    } else {
        0.0
    };
    writeln!(
        out,
        "shard {}: {} of {} cases, {share:.1}% of the estimated cost",
        info.shard,
        info.cases.len(),
        info.plan.len()
    )?;
    Ok(())
}

/// `bcbench merge OUT SHARD_DIR…`.
pub fn merge(
    dir: &Path,
    shards: &[PathBuf],
    allow_missing: bool,
    out: &mut dyn Write,
) -> Result<(), Error> {
    let report = merge_shards(shards, dir, allow_missing)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    if report.code_version != crate::CODE_VERSION {
        eprintln!(
            "warning: the shards' runs are of code version `{}`; this binary is code version \
             `{}` (the merge keeps theirs)",
            report.code_version,
            crate::CODE_VERSION
        );
    }
    writeln!(
        out,
        "experiment `{}`: merged {} of {} cases from {} shard directories ({} duplicates dropped)",
        report.experiment,
        report.merged,
        report.total,
        report.shards.len(),
        report.duplicates
    )?;
    if !report.missing.is_empty() {
        eprintln!(
            "warning: {} cases were delivered by no shard (--allow-missing); the merged set \
             is marked partial in {}:",
            report.missing.len(),
            dir.join(bcbench_harness::OUTPUTS_FILE).display()
        );
        for m in &report.missing {
            eprintln!("  {}", m.describe());
        }
    }
    writeln!(
        out,
        "wrote {}, {}, {} and {}",
        dir.join("runs.csv").display(),
        dir.join("runs.parquet").display(),
        dir.join("runs.mcap").display(),
        dir.join(bcbench_harness::OUTPUTS_FILE).display()
    )?;
    Ok(())
}

fn absolute(path: &Path) -> Result<PathBuf, Error> {
    std::path::absolute(path).map_err(|e| output_error(path, format!("no absolute path: {e}")))
}

/// `bcbench slurm MANIFEST --tasks N …`.
pub fn slurm(args: &SlurmArgs, registry: &Registry, out: &mut dyn Write) -> Result<(), Error> {
    let manifest = Manifest::load(&args.manifest, registry)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&manifest.experiment.name));
    let dir = absolute(&dir)?;
    let cache = match &args.cache {
        Some(c) => absolute(c)?,
        None => dir.parent().unwrap_or(&dir).join("cache"),
    };
    let binary = std::env::current_exe().map_err(|e| {
        output_error(
            Path::new("bcbench"),
            format!("cannot locate the binary: {e}"),
        )
    })?;
    let options = SlurmOptions {
        binary,
        manifest: absolute(&args.manifest)?,
        experiment: manifest.experiment.name.clone(),
        tasks: args.tasks as usize,
        parallel: args.parallel.map(|k| k as usize),
        partition: args.partition.clone(),
        time: args.time.clone(),
        out: dir.clone(),
        cache,
        limits: bcbench_harness::limits().settings(),
    };
    let files = write_slurm(&options)?;
    let cases = manifest.cases().len();
    if args.tasks as usize > cases {
        eprintln!(
            "warning: --tasks {} is more than the {cases} cases of the manifest: {} tasks will \
             have no case to run; --tasks {cases} gives every task one",
            args.tasks,
            args.tasks as usize - cases
        );
    }
    writeln!(
        out,
        "experiment `{}`: {} cases in {} shards\nwrote {}, {} and {}\n",
        manifest.experiment.name,
        cases,
        args.tasks,
        files.array.display(),
        files.merge.display(),
        files.submit.display()
    )?;
    write!(out, "{}", slurm_instructions(&options, &files))?;
    Ok(())
}

/// `bcbench export-vtk LOG --out DIR`.
pub fn export_vtk(log: &Path, dir: &Path, out: &mut dyn Write) -> Result<(), Error> {
    let files = export(log, dir)?;
    writeln!(
        out,
        "wrote {} runs to {} and the collection {}{}",
        files.pieces.len(),
        dir.display(),
        files.pvd.display(),
        if files.without_fields > 0 {
            format!(
                " ({} runs without point fields left out)",
                files.without_fields
            )
        } else {
            String::new()
        }
    )?;
    Ok(())
}

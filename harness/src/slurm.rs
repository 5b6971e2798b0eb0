//! Slurm job scripts for a sharded experiment: a job array whose task K runs shard K/N of a
//! manifest ([`crate::run_shard`]), and a merge job that waits for the whole array
//! (`--dependency=afterany`) and merges whatever the tasks delivered
//! ([`crate::merge_shards`]), listing the cases of failed tasks.
//!
//! Files, under `OUT/slurm/`: `array.sbatch`, `merge.sbatch` and `submit.sh` (submits both,
//! chaining the merge to the array's job id). Task K writes `OUT/shard-K`; logs go to
//! `OUT/slurm/logs/`. Every path in the scripts is absolute, so they run from any directory
//! on any node that shares the file system.
//!
//! Entry points: [`SlurmOptions`], [`slurm_scripts`], [`write_slurm`].

use std::path::{Path, PathBuf};

/// What the scripts run, and how Slurm should schedule it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmOptions {
    /// Absolute path of the `bcbench` binary.
    pub binary: PathBuf,
    /// Absolute path of the manifest.
    pub manifest: PathBuf,
    /// Experiment name (for job names).
    pub experiment: String,
    /// Array tasks, one shard each (at least 1).
    pub tasks: usize,
    /// At most this many tasks at once (`--array=1-N%K`); `None`: no limit.
    pub parallel: Option<usize>,
    /// Slurm partition; `None`: the cluster's default.
    pub partition: Option<String>,
    /// Time limit of each task and of the merge (Slurm syntax, such as `1:00:00`).
    pub time: Option<String>,
    /// Absolute output directory: shards in `OUT/shard-K`, the merged run in `OUT`.
    pub out: PathBuf,
    /// Absolute result-cache directory, shared by the tasks.
    pub cache: PathBuf,
}

/// The generated scripts' text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmScripts {
    /// The job array (`array.sbatch`).
    pub array: String,
    /// The merge job (`merge.sbatch`).
    pub merge: String,
    /// Submits both (`submit.sh`).
    pub submit: String,
}

/// The files [`write_slurm`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmFiles {
    /// `OUT/slurm/array.sbatch`.
    pub array: PathBuf,
    /// `OUT/slurm/merge.sbatch`.
    pub merge: PathBuf,
    /// `OUT/slurm/submit.sh`.
    pub submit: PathBuf,
    /// `OUT/slurm/logs`.
    pub logs: PathBuf,
}

impl SlurmFiles {
    /// The files of the scripts under `OUT/slurm/` for the output directory `out`.
    pub fn under(out: &Path) -> Self {
        let dir = slurm_dir(out);
        Self {
            array: dir.join("array.sbatch"),
            merge: dir.join("merge.sbatch"),
            submit: dir.join("submit.sh"),
            logs: dir.join("logs"),
        }
    }
}

/// `text` as one single-quoted shell word.
pub fn shell_quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

fn quote(path: &Path) -> String {
    shell_quote(&path.to_string_lossy())
}

/// The directory of the scripts and logs: `OUT/slurm`.
pub fn slurm_dir(out: &Path) -> PathBuf {
    out.join("slurm")
}

fn job_name(experiment: &str) -> String {
    let clean: String = experiment
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("bcbench-{clean}")
}

fn directives(o: &SlurmOptions, name: &str, log: &Path) -> String {
    let mut s = format!(
        "#SBATCH --job-name={name}\n#SBATCH --output={}\n#SBATCH --ntasks=1\n",
        log.display()
    );
    if let Some(p) = &o.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &o.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    s
}

/// The scripts for `options`.
pub fn slurm_scripts(o: &SlurmOptions) -> SlurmScripts {
    let tasks = o.tasks.max(1);
    let name = job_name(&o.experiment);
    let logs = slurm_dir(&o.out).join("logs");
    let array_spec = match o.parallel {
        Some(k) => format!("1-{tasks}%{k}"),
        None => format!("1-{tasks}"),
    };
    let bin = quote(&o.binary);
    let out = quote(&o.out);
    let array = format!(
        "#!/bin/bash\n\
         # Shard $SLURM_ARRAY_TASK_ID/{tasks} of {manifest}: written by `bcbench slurm`.\n\
         {directives}#SBATCH --array={array_spec}\n\
         set -euo pipefail\n\
         # Threads: the CPUs Slurm gave the task, else one per core.\n\
         threads=()\n\
         if [ -n \"${{SLURM_CPUS_PER_TASK:-}}\" ]; then threads=(--threads \"$SLURM_CPUS_PER_TASK\"); fi\n\
         exec {bin} run {manifest_q} --shard \"$SLURM_ARRAY_TASK_ID/{tasks}\" \\\n  \
         --out {out}/shard-\"$SLURM_ARRAY_TASK_ID\" --cache {cache} \"${{threads[@]}}\"\n",
        manifest = o.manifest.display(),
        directives = directives(o, &name, &logs.join("shard-%a.out")),
        manifest_q = quote(&o.manifest),
        cache = quote(&o.cache),
    );
    let merge = format!(
        "#!/bin/bash\n\
         # Merges the shards of {manifest} into {out_plain}: written by `bcbench slurm`.\n\
         # Runs after the whole array (afterany); lists the cases of failed tasks.\n\
         {directives}\
         set -euo pipefail\n\
         dirs=()\n\
         for k in $(seq 1 {tasks}); do\n  \
         if [ -f {out}/shard-\"$k\"/shard.json ]; then dirs+=({out}/shard-\"$k\"); \
         else echo \"shard $k/{tasks} delivered nothing\" >&2; fi\n\
         done\n\
         if [ \"${{#dirs[@]}}\" -eq 0 ]; then echo 'no shard delivered anything' >&2; exit 1; fi\n\
         exec {bin} merge {out} \"${{dirs[@]}}\"\n",
        manifest = o.manifest.display(),
        out_plain = o.out.display(),
        directives = directives(o, &format!("{name}-merge"), &logs.join("merge.out")),
    );
    let dir = slurm_dir(&o.out);
    let submit = format!(
        "#!/bin/bash\n\
         # Submits the job array and the merge job that waits for it: written by `bcbench slurm`.\n\
         set -euo pipefail\n\
         array=$(sbatch --parsable {array})\n\
         array=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterany:\"$array\" {merge})\n\
         merge=${{merge%%;*}}\n\
         echo \"array job $array, merge job $merge\"\n",
        array = quote(&dir.join("array.sbatch")),
        merge = quote(&dir.join("merge.sbatch")),
    );
    SlurmScripts {
        array,
        merge,
        submit,
    }
}

/// Writes the scripts of `options` under `OUT/slurm/` (creating it and its `logs/`), each
/// atomically and executable.
pub fn write_slurm(o: &SlurmOptions) -> std::io::Result<SlurmFiles> {
    let files = SlurmFiles::under(&o.out);
    std::fs::create_dir_all(&files.logs)?;
    let scripts = slurm_scripts(o);
    for (path, text) in [
        (&files.array, &scripts.array),
        (&files.merge, &scripts.merge),
        (&files.submit, &scripts.submit),
    ] {
        crate::write_atomic(path, text.as_bytes())?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))?;
        }
    }
    Ok(files)
}

/// What to type to submit, watch and repair the jobs.
pub fn instructions(o: &SlurmOptions, files: &SlurmFiles) -> String {
    let array = quote(&files.array);
    let merge = quote(&files.merge);
    let tasks = o.tasks.max(1);
    format!(
        "Submit (the merge job waits for the whole array):\n  \
         bash {submit}\n\
         or by hand:\n  \
         ARRAY=$(sbatch --parsable {array})\n  \
         sbatch --dependency=afterany:$ARRAY {merge}\n\
         \n\
         Watch:\n  \
         squeue -j $ARRAY\n  \
         sacct -j $ARRAY --format=JobID,State,ExitCode,Elapsed\n  \
         tail {logs}/shard-*.out\n\
         \n\
         Resubmit the failed tasks, then merge again:\n  \
         FAILED=$(sacct -j $ARRAY -X -n -P -o JobID,State | awk -F'|' '$2 != \"COMPLETED\" {{ sub(/.*_/, \"\", $1); print $1 }}' | paste -sd,)\n  \
         RETRY=$(sbatch --parsable --array=$FAILED {array})\n  \
         sbatch --dependency=afterany:$RETRY {merge}\n\
         \n\
         Task K of {tasks} writes {out}/shard-K; the merge writes {out}/runs.{{csv,parquet,mcap}}.\n",
        submit = quote(&files.submit),
        logs = files.logs.display(),
        out = o.out.display(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options() -> SlurmOptions {
        SlurmOptions {
            binary: "/opt/bcbench/bin/bcbench".into(),
            manifest: "/data/exp's/small.toml".into(),
            experiment: "small run".into(),
            tasks: 4,
            parallel: Some(2),
            partition: Some("debug".into()),
            time: Some("0:10:00".into()),
            out: "/data/results/small".into(),
            cache: "/data/results/cache".into(),
        }
    }

    #[test]
    fn array_runs_one_shard_per_task_with_absolute_paths() {
        let s = slurm_scripts(&options());
        assert!(s.array.contains("#SBATCH --array=1-4%2\n"), "{}", s.array);
        assert!(s.array.contains("#SBATCH --partition=debug\n"));
        assert!(s.array.contains("#SBATCH --time=0:10:00\n"));
        assert!(s.array.contains("#SBATCH --job-name=bcbench-small_run\n"));
        assert!(s.array.contains("--shard \"$SLURM_ARRAY_TASK_ID/4\""));
        assert!(
            s.array.contains("'/data/exp'\\''s/small.toml'"),
            "quoted manifest"
        );
        assert!(
            s.array
                .contains("--out '/data/results/small'/shard-\"$SLURM_ARRAY_TASK_ID\"")
        );
        assert!(s.array.contains("--cache '/data/results/cache'"));
        assert!(s.array.starts_with("#!/bin/bash\n"));
        assert!(
            s.merge
                .contains("merge '/data/results/small' \"${dirs[@]}\"")
        );
        assert!(s.merge.contains("seq 1 4"));
        assert!(s.submit.contains("--dependency=afterany:\"$array\""));
    }

    #[test]
    fn optional_directives_are_left_out() {
        let mut o = options();
        (o.parallel, o.partition, o.time) = (None, None, None);
        let s = slurm_scripts(&o);
        assert!(s.array.contains("#SBATCH --array=1-4\n"));
        assert!(!s.array.contains("--partition") && !s.array.contains("--time"));
    }

    #[test]
    fn instructions_cover_submit_watch_and_resubmit() {
        let o = options();
        let files = SlurmFiles::under(&o.out);
        let text = instructions(&o, &files);
        for needle in [
            "sbatch --parsable",
            "afterany",
            "squeue",
            "sacct",
            "--array=$FAILED",
        ] {
            assert!(text.contains(needle), "{needle}: {text}");
        }
    }
}

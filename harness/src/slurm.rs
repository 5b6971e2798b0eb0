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
    /// Raised limits the tasks and the merge run with (`NAME=VALUE`, see
    /// [`crate::Limits::settings`]), so that they accept what `bcbench slurm` accepted.
    pub limits: Vec<String>,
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

/// Options that cannot be written into a script safely.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    /// A value is refused; nothing was written.
    #[error("{what} {shown}: {message}")]
    Invalid {
        /// Which value (`--partition`, `the output directory`).
        what: &'static str,
        /// The value, with control characters escaped (`"a\nb"`).
        shown: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// The scripts could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

fn invalid(what: &'static str, value: &str, message: impl Into<String>) -> SlurmError {
    SlurmError::Invalid {
        what,
        shown: format!("{value:?}"),
        message: message.into(),
    }
}

/// `path` as UTF-8 text without control characters, absolute.
fn checked_path<'p>(what: &'static str, path: &'p Path) -> Result<&'p str, SlurmError> {
    let Some(text) = path.to_str() else {
        return Err(invalid(
            what,
            &path.to_string_lossy(),
            "is not UTF-8 text; Slurm scripts need a path they can spell",
        ));
    };
    no_control(what, text)?;
    if !path.is_absolute() {
        return Err(invalid(
            what,
            text,
            "is relative; the scripts run on other nodes, so give an absolute path",
        ));
    }
    Ok(text)
}

/// Refuses control characters (newline, carriage return, NUL, tab, escape...): in a script
/// they end a line or a word where the template does not.
fn no_control(what: &'static str, text: &str) -> Result<(), SlurmError> {
    match text.char_indices().find(|(_, c)| c.is_control()) {
        Some((at, c)) => Err(invalid(
            what,
            text,
            format!(
                "holds the control character {:?} at byte {at}; control characters (newline, \
                 carriage return, NUL, tab...) are refused in generated scripts",
                c
            ),
        )),
        None => Ok(()),
    }
}

/// A Slurm partition name (or comma-separated list): letters, digits, `-`, `_`, `.`, `,`.
fn checked_partition(text: &str) -> Result<&str, SlurmError> {
    let what = "--partition";
    no_control(what, text)?;
    let valid = !text.is_empty()
        && text.split(',').all(|p| {
            !p.is_empty()
                && p.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        });
    if !valid {
        return Err(invalid(
            what,
            text,
            "is not a partition name: use letters, digits, `-`, `_` and `.`, several names \
             separated by `,`; leave the option out for the cluster's default partition",
        ));
    }
    Ok(text)
}

/// A Slurm time limit: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S` (whole numbers), or
/// `UNLIMITED` / `INFINITE`.
fn checked_time(text: &str) -> Result<&str, SlurmError> {
    let what = "--time";
    no_control(what, text)?;
    let numbers = |s: &str, most: usize| {
        let parts: Vec<&str> = s.split(':').collect();
        parts.len() <= most
            && parts
                .iter()
                .all(|p| !p.is_empty() && p.len() <= 9 && p.bytes().all(|b| b.is_ascii_digit()))
    };
    let valid = matches!(text, "UNLIMITED" | "INFINITE")
        || match text.split_once('-') {
            Some((days, rest)) => numbers(days, 1) && numbers(rest, 3),
            None => numbers(text, 3),
        };
    if !valid {
        return Err(invalid(
            what,
            text,
            "is not a Slurm time limit: give minutes (`30`), `H:M:S` (`1:00:00`), \
             `D-H:M:S` (`2-12:00:00`) or `UNLIMITED`",
        ));
    }
    Ok(text)
}

/// `text` as one single-quoted shell word.
pub fn shell_quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// A file name for an `#SBATCH --output=` line: `%` doubled (a literal `%` in Slurm's file
/// name patterns) except in the pattern `%a` the caller appends, then in double quotes with
/// `\` and `"` escaped (sbatch's own quoting of `#SBATCH` arguments).
fn sbatch_file(dir: &str, pattern: &str) -> String {
    let literal = format!("{}/", dir.replace('%', "%%"));
    format!(
        "\"{}{pattern}\"",
        literal.replace('\\', r"\\").replace('"', "\\\"")
    )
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

/// The options' values, checked: every path UTF-8, absolute and free of control characters,
/// the partition and time in Slurm's syntax.
struct Checked<'o> {
    binary: &'o str,
    manifest: &'o str,
    out: &'o str,
    cache: &'o str,
    partition: Option<&'o str>,
    time: Option<&'o str>,
}

impl<'o> Checked<'o> {
    fn new(o: &'o SlurmOptions) -> Result<Self, SlurmError> {
        let out = checked_path("the output directory", &o.out)?;
        if out.contains('\\') {
            // A backslash in an --output file name turns off Slurm's `%a` pattern.
            return Err(invalid(
                "the output directory",
                out,
                "holds a backslash, which turns off Slurm's file name patterns (`%a`) in the \
                 log paths; choose a directory without one",
            ));
        }
        Ok(Self {
            binary: checked_path("the bcbench binary", &o.binary)?,
            manifest: checked_path("the manifest", &o.manifest)?,
            out,
            cache: checked_path("the cache directory", &o.cache)?,
            partition: o.partition.as_deref().map(checked_partition).transpose()?,
            time: o.time.as_deref().map(checked_time).transpose()?,
        })
    }

    fn directives(&self, name: &str, log: &str) -> String {
        let mut s = format!(
            "#SBATCH --job-name={name}\n#SBATCH --output={}\n#SBATCH --ntasks=1\n",
            sbatch_file(&format!("{}/slurm/logs", self.out), log)
        );
        if let Some(p) = self.partition {
            s.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = self.time {
            s.push_str(&format!("#SBATCH --time={t}\n"));
        }
        s
    }
}

/// The scripts for `options`, or why a value cannot go into them. The scripts' text is fixed
/// but for the checked values: every path single-quoted on a command line (never in a
/// comment), the partition and time only in their `#SBATCH` lines.
pub fn slurm_scripts(o: &SlurmOptions) -> Result<SlurmScripts, SlurmError> {
    let c = Checked::new(o)?;
    let tasks = o.tasks.max(1);
    let name = job_name(&o.experiment);
    let array_spec = match o.parallel {
        Some(k) => format!("1-{tasks}%{k}"),
        None => format!("1-{tasks}"),
    };
    for l in &o.limits {
        no_control("--limit", l)?;
    }
    let limits: String = o
        .limits
        .iter()
        .map(|l| format!(" --limit {}", shell_quote(l)))
        .collect();
    let bin = format!("{}{limits}", shell_quote(c.binary));
    let out = shell_quote(c.out);
    let array = format!(
        "#!/bin/bash\n\
         # One shard of the manifest per array task: written by `bcbench slurm`.\n\
         {directives}#SBATCH --array={array_spec}\n\
         set -euo pipefail\n\
         # Threads: the CPUs Slurm gave the task, else one per core.\n\
         threads=()\n\
         if [ -n \"${{SLURM_CPUS_PER_TASK:-}}\" ]; then threads=(--threads \"$SLURM_CPUS_PER_TASK\"); fi\n\
         exec {bin} run {manifest} --shard \"$SLURM_ARRAY_TASK_ID/{tasks}\" \\\n  \
         --out {out}/shard-\"$SLURM_ARRAY_TASK_ID\" --cache {cache} \"${{threads[@]}}\"\n",
        directives = c.directives(&name, "shard-%a.out"),
        manifest = shell_quote(c.manifest),
        cache = shell_quote(c.cache),
    );
    let merge = format!(
        "#!/bin/bash\n\
         # Merges the shards into the output directory: written by `bcbench slurm`.\n\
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
        directives = c.directives(&format!("{name}-merge"), "merge.out"),
    );
    let dir = format!("{}/slurm", c.out);
    let submit = format!(
        "#!/bin/bash\n\
         # Submits the job array and the merge job that waits for it: written by `bcbench slurm`.\n\
         set -euo pipefail\n\
         array=$(sbatch --parsable {array})\n\
         array=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterany:\"$array\" {merge})\n\
         merge=${{merge%%;*}}\n\
         echo \"array job $array, merge job $merge\"\n",
        array = shell_quote(&format!("{dir}/array.sbatch")),
        merge = shell_quote(&format!("{dir}/merge.sbatch")),
    );
    Ok(SlurmScripts {
        array,
        merge,
        submit,
    })
}

/// Writes the scripts of `options` under `OUT/slurm/` (creating it and its `logs/`), each
/// atomically and executable; the values are checked ([`slurm_scripts`]) before anything is
/// created.
pub fn write_slurm(o: &SlurmOptions) -> Result<SlurmFiles, SlurmError> {
    let scripts = slurm_scripts(o)?;
    let files = SlurmFiles::under(&o.out);
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| SlurmError::Io { path, source }
    };
    std::fs::create_dir_all(&files.logs).map_err(io(&files.logs))?;
    for (path, text) in [
        (&files.array, &scripts.array),
        (&files.merge, &scripts.merge),
        (&files.submit, &scripts.submit),
    ] {
        crate::write_atomic(path, text.as_bytes()).map_err(io(path))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
                .map_err(io(path))?;
        }
    }
    Ok(files)
}

/// What to type to submit, watch and repair the jobs (for options [`slurm_scripts`] accepted).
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
        logs = quote(&files.logs),
        out = quote(&o.out),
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
            limits: vec!["cases=200000".into()],
        }
    }

    #[test]
    fn array_runs_one_shard_per_task_with_absolute_paths() {
        let s = slurm_scripts(&options()).unwrap();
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
            s.array
                .contains("'/opt/bcbench/bin/bcbench' --limit 'cases=200000' run ")
        );
        assert!(
            s.merge
                .contains("merge '/data/results/small' \"${dirs[@]}\"")
        );
        assert!(s.merge.contains("seq 1 4"));
        assert!(s.submit.contains("--dependency=afterany:\"$array\""));
        assert!(
            s.array
                .contains("#SBATCH --output=\"/data/results/small/slurm/logs/shard-%a.out\"\n"),
            "{}",
            s.array
        );
    }

    #[test]
    fn log_paths_keep_percent_and_quotes_literal() {
        let mut o = options();
        o.out = "/data/100% \"done\"".into();
        let s = slurm_scripts(&o).unwrap();
        assert!(
            s.merge
                .contains("#SBATCH --output=\"/data/100%% \\\"done\\\"/slurm/logs/merge.out\"\n"),
            "{}",
            s.merge
        );
    }

    #[test]
    fn unsafe_values_are_refused_with_what_is_valid() {
        type Change = fn(&mut SlurmOptions);
        let cases: [(Change, &str); 7] = [
            (|o| o.out = "/data/a\nb".into(), "control character '\\n'"),
            (
                |o| o.manifest = "/data/a\rb.toml".into(),
                "control character '\\r'",
            ),
            (|o| o.cache = "/data/a\0b".into(), "control character '\\0'"),
            (
                |o| o.partition = Some(String::new()),
                "not a partition name",
            ),
            (|o| o.partition = Some("a b".into()), "not a partition name"),
            (
                |o| o.time = Some("1:00:00\n#SBATCH".into()),
                "control character",
            ),
            (
                |o| o.time = Some("$(reboot)".into()),
                "not a Slurm time limit",
            ),
        ];
        for (change, needle) in cases {
            let mut o = options();
            change(&mut o);
            let e = slurm_scripts(&o).unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
        let mut o = options();
        o.out = "relative/out".into();
        assert!(
            slurm_scripts(&o)
                .unwrap_err()
                .to_string()
                .contains("absolute")
        );
        for good in ["30", "1:00:00", "2-12", "2-12:00:00", "UNLIMITED"] {
            o = options();
            o.time = Some(good.into());
            assert!(slurm_scripts(&o).is_ok(), "{good}");
        }
    }

    #[test]
    fn optional_directives_are_left_out() {
        let mut o = options();
        (o.parallel, o.partition, o.time) = (None, None, None);
        let s = slurm_scripts(&o).unwrap();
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

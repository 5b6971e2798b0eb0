//! The two sides of a comparison, read and verified: a run directory (an output set,
//! checked against its `outputs.json`) or a stored tag (every run of it).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::tags::{TAG_FILE, Tag, TagError, read_tag, stored_tags, tag_dir};
use crate::{InputError, InputKind, OUTPUTS_FILE, OutDirError, OutputError, RunRecord, read_runs};

/// The most records one run directory may hold.
pub const MAX_RECORDS: usize = 10_000_000;

/// A side of a comparison cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// The argument names neither a run directory nor a stored tag.
    #[error(
        "`{spec}` is neither a run directory (with runs.parquet and outputs.json) nor a tag \
         stored in {} ({})",
        tags.display(),
        if stored.is_empty() { "no tags are stored there".to_string() }
        else { format!("stored tags: {}", stored.join(", ")) }
    )]
    NotFound {
        /// The argument.
        spec: String,
        /// Where tags were looked for.
        tags: PathBuf,
        /// The tags stored there (at most 20).
        stored: Vec<String>,
    },
    /// An input file is missing, damaged, too large or not what it should be.
    #[error("input file: {}: {message}", path.display())]
    Input {
        /// The file (or directory).
        path: PathBuf,
        /// What is wrong, and what would be valid.
        message: String,
    },
    /// A stored tag cannot be read.
    #[error("input file: {0}")]
    Tag(#[from] TagError),
}

fn input(path: &Path, message: impl Into<String>) -> CompareError {
    CompareError::Input {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// One run directory read into a side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSource {
    /// The directory.
    pub path: PathBuf,
    /// Its experiment.
    pub experiment: String,
    /// Its manifest hash (a digest of its case ids, see [`crate::manifest_hash`]).
    pub manifest_hash: String,
    /// The code version that wrote it.
    pub code_version: String,
    /// Its records.
    pub records: usize,
    /// The tag it is stored under, if any.
    pub tag: Option<String>,
    /// The hosts that computed its records (comma-separated), or that stored the tag.
    pub host: String,
}

/// One side of a comparison: the runs it was read from and their records.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Side {
    /// What was given (a directory or a tag).
    pub name: String,
    /// The run directories read.
    pub runs: Vec<RunSource>,
    /// Every record of those runs, in their order (not serialised).
    #[serde(skip)]
    pub records: Vec<RunRecord>,
}

impl Side {
    /// Adds `other`'s runs and records (repeats of the same cases, or other experiments).
    pub fn merge(&mut self, other: Side) {
        self.name = format!("{} + {}", self.name, other.name);
        self.runs.extend(other.runs);
        self.records.extend(other.records);
    }
}

/// Reads the output set in `dir`, verified against its `outputs.json`.
pub fn load_run_dir(dir: &Path) -> Result<(RunSource, Vec<RunRecord>), CompareError> {
    if !dir.is_dir() {
        return Err(input(dir, "not a directory; give a run directory or a tag"));
    }
    // The output-set check reads each file whole to hash it: each size is checked first
    // against the cap of its kind of input.
    let kinds = [
        ("runs.csv", InputKind::RUN_TABLE),
        ("runs.parquet", InputKind::RUN_TABLE),
        ("runs.mcap", InputKind::RUN_LOG),
        (OUTPUTS_FILE, InputKind::OUTPUT_SET),
    ];
    for (file, kind) in kinds {
        let path = dir.join(file);
        if let Ok(meta) = std::fs::metadata(&path)
            && meta.len() > kind.cap()
        {
            let e = InputError::TooLarge {
                what: kind.what,
                file: path.clone(),
                size: Some(meta.len()),
                cap: kind.cap(),
            };
            return Err(input(&path, e.to_string()));
        }
    }
    let set = match crate::verify_output_set(dir) {
        Ok(Some(set)) => set,
        Ok(None) => {
            return Err(input(
                dir,
                "holds no run outputs (runs.parquet and outputs.json); give the output \
                 directory of `bcbench run` or a tag",
            ));
        }
        Err(OutDirError::Inconsistent { path, message }) => return Err(input(&path, message)),
        Err(OutDirError::Io { path, source }) => return Err(input(&path, source.to_string())),
        Err(e) => return Err(input(dir, e.to_string())),
    };
    let outputs = dir.join(OUTPUTS_FILE);
    let parquet = dir.join("runs.parquet");
    let rows = set
        .files
        .iter()
        .find(|f| f.file == "runs.parquet")
        .map(|f| f.rows)
        .ok_or_else(|| input(&outputs, "lists no runs.parquet; rerun the experiment"))?;
    if rows > MAX_RECORDS {
        return Err(input(
            &outputs,
            format!("lists {rows} records; compare reads at most {MAX_RECORDS}"),
        ));
    }
    let records = read_runs(&parquet).map_err(|e| match e {
        OutputError::Io { path, source } => input(&path, source.to_string()),
        OutputError::Table { path, source } => input(&path, source.to_string()),
        OutputError::Format { path, message } => input(&path, message),
    })?;
    if records.len() != rows {
        return Err(input(
            &parquet,
            format!("{} records, outputs.json says {rows}", records.len()),
        ));
    }
    if let Some(r) = records.iter().find(|r| r.experiment != set.experiment) {
        return Err(input(
            &parquet,
            format!(
                "holds a record of experiment `{}` in the set of `{}`",
                r.experiment, set.experiment
            ),
        ));
    }
    let mut hosts: Vec<&str> = records.iter().map(|r| r.host.as_str()).collect();
    hosts.sort_unstable();
    hosts.dedup();
    let source = RunSource {
        path: dir.to_path_buf(),
        experiment: set.experiment,
        manifest_hash: set.manifest_hash,
        code_version: set.source_hash,
        records: records.len(),
        tag: None,
        host: hosts.join(","),
    };
    Ok((source, records))
}

/// Reads every run of the tag directory `dir`.
fn load_tag_dir(name: &str, dir: &Path) -> Result<Side, CompareError> {
    let info = read_tag(dir)?;
    let mut side = Side {
        name: name.to_string(),
        ..Side::default()
    };
    for run in &info.runs {
        let (mut source, records) = load_run_dir(&dir.join(&run.experiment))?;
        if source.code_version != info.code_version {
            return Err(input(
                &dir.join(TAG_FILE),
                format!(
                    "says code version {}, but run `{}` was written by {}",
                    info.code_version, run.experiment, source.code_version
                ),
            ));
        }
        source.tag = Some(info.tag.clone());
        source.host = info.host.clone();
        side.runs.push(source);
        side.records.extend(records);
    }
    if side.runs.is_empty() {
        return Err(input(&dir.join(TAG_FILE), "lists no runs"));
    }
    Ok(side)
}

/// Reads one side: `spec` is a run directory, a tag directory, or the name of a tag stored
/// in the tags directory `tags` (`results/runs`).
pub fn load_side(spec: &str, tags: &Path) -> Result<Side, CompareError> {
    let path = Path::new(spec);
    if path.is_dir() {
        if path.join(TAG_FILE).is_file() {
            return load_tag_dir(spec, path);
        }
        let (source, records) = load_run_dir(path)?;
        return Ok(Side {
            name: spec.to_string(),
            runs: vec![source],
            records,
        });
    }
    if path.exists() {
        return Err(input(
            path,
            "is a file; give a run directory (with runs.parquet and outputs.json) or a tag",
        ));
    }
    if let Ok(tag) = Tag::parse(spec) {
        let dir = tag_dir(tags, &tag);
        if dir.is_dir() {
            return load_tag_dir(spec, &dir);
        }
    }
    let mut stored = stored_tags(tags);
    stored.truncate(20);
    Err(CompareError::NotFound {
        spec: spec.to_string(),
        tags: tags.to_path_buf(),
        stored,
    })
}

//! Stored baselines: a run's outputs kept under a name, `results/runs/<tag>/`, so that
//! `compare` can name them after the cache has moved on.
//!
//! Entry points: [`Tag::parse`] (a validated name), [`TagStage`] (begin before the run,
//! [`TagStage::add`] each finished output directory, [`TagStage::commit`]), [`read_tag`] and
//! [`stored_tags`].
//!
//! # note
//! A tag directory holds [`TAG_FILE`] (the tag, the code version, the host, the time and its
//! runs) and one subdirectory per experiment, a copy of that run's output set
//! (`runs.csv`, `runs.parquet`, `runs.mcap`, `outputs.json`), verified after copying. The
//! whole tag is staged under a hidden name in the tags directory and renamed into place in
//! one step, so a tag is either complete or absent. An existing tag is never overwritten:
//! a baseline that changed under its name would make every later comparison wrong.
//! `cache prune` skips any directory holding [`TAG_FILE`].

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::{
    InputError, InputKind, OUTPUTS_FILE, RUN_FILES, host_name, read_input, verify_output_set,
};

/// The file naming a tag directory's content.
pub const TAG_FILE: &str = "tag.json";
/// The directory of the tags, beside the cache: `results/runs`.
pub const TAGS_DIR: &str = "runs";
/// The longest tag name, in bytes.
pub const MAX_TAG_BYTES: usize = 64;
/// [`TAG_FILE`] as an input: a few lines per run, at most 1 MiB.
pub const TAG_INPUT: InputKind = InputKind {
    what: "tag file",
    default_cap: 1 << 20,
};
/// The most runs (experiments) one tag holds.
pub const MAX_TAG_RUNS: usize = 1000;

/// A tag cannot be made or read.
#[derive(Debug, thiserror::Error)]
pub enum TagError {
    /// The name is not a valid tag.
    #[error(
        "tag `{}`: {message}; a tag is 1 to {MAX_TAG_BYTES} bytes without `/`, `\\`, control \
         characters or a leading `.`",
        name.escape_debug()
    )]
    Name {
        /// The name given.
        name: String,
        /// What is wrong with it.
        message: String,
    },
    /// The tag already exists.
    #[error(
        "tag `{tag}` already exists ({}, code version {code_version}); a stored baseline is \
         never replaced: choose another name, or delete that directory",
        dir.display()
    )]
    Exists {
        /// The tag.
        tag: String,
        /// Its directory.
        dir: PathBuf,
        /// The code version stored under it (empty if unreadable).
        code_version: String,
    },
    /// A file-system operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A tag file cannot be read (missing, not a file, too large).
    #[error(transparent)]
    Read(#[from] InputError),
    /// A tag directory or the run to tag is not what it should be.
    #[error("{}: {message}", path.display())]
    Invalid {
        /// The file or directory.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> TagError + '_ {
    move |source| TagError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A validated tag name.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Tag(String);

impl Tag {
    /// Validates `name`: 1 to [`MAX_TAG_BYTES`] bytes, no path separator, no control
    /// character, no leading `.` (hidden names are the tags directory's temporaries).
    pub fn parse(name: &str) -> Result<Self, TagError> {
        let bad = |message: &str| {
            Err(TagError::Name {
                name: name.chars().take(2 * MAX_TAG_BYTES).collect(),
                message: message.into(),
            })
        };
        if name.is_empty() {
            return bad("it is empty");
        }
        if name.len() > MAX_TAG_BYTES {
            return bad(&format!("it is {} bytes long", name.len()));
        }
        if name.contains(['/', '\\']) {
            return bad("it holds a path separator");
        }
        if name.chars().any(char::is_control) {
            return bad("it holds a control character");
        }
        if name.starts_with('.') {
            return bad("it starts with `.`");
        }
        Ok(Self(name.to_string()))
    }

    /// The name.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl std::str::FromStr for Tag {
    type Err = TagError;
    fn from_str(s: &str) -> Result<Self, TagError> {
        Self::parse(s)
    }
}

impl std::fmt::Display for Tag {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// One run stored under a tag.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaggedRun {
    /// Its experiment, also its subdirectory.
    pub experiment: String,
    /// The manifest hash of its output set.
    pub manifest_hash: String,
    /// Its records.
    pub records: usize,
}

/// [`TAG_FILE`]: what a tag holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TagInfo {
    /// The tag.
    pub tag: String,
    /// The code version of the binary that stored it.
    pub code_version: String,
    /// The host that stored it.
    pub host: String,
    /// When, in seconds since the Unix epoch (UTC).
    pub created_unix_s: u64,
    /// Its runs, in the order they were added.
    pub runs: Vec<TaggedRun>,
}

/// The directory of `tag` under the tags directory `tags`.
pub fn tag_dir(tags: &Path, tag: &Tag) -> PathBuf {
    tags.join(tag.as_str())
}

/// Reads and checks `dir/`[`TAG_FILE`] (size-capped), and that each run it lists is there.
pub fn read_tag(dir: &Path) -> Result<TagInfo, TagError> {
    let file = dir.join(TAG_FILE);
    let invalid = |message: String| TagError::Invalid {
        path: file.clone(),
        message,
    };
    let bytes = read_input(&file, TAG_INPUT)?;
    let info: TagInfo = serde_json::from_slice(&bytes)
        .map_err(|e| invalid(format!("not a valid {TAG_FILE}: {e}")))?;
    if info.runs.len() > MAX_TAG_RUNS {
        return Err(invalid(format!(
            "lists {} runs; a tag holds at most {MAX_TAG_RUNS}",
            info.runs.len()
        )));
    }
    for run in &info.runs {
        let ok = Tag::parse(&run.experiment).is_ok() && dir.join(&run.experiment).is_dir();
        if !ok {
            return Err(invalid(format!(
                "lists run `{}`, which is not a directory of the tag",
                run.experiment.escape_debug()
            )));
        }
    }
    Ok(info)
}

/// The tags stored in the tags directory `tags`, by name (none if it does not exist).
pub fn stored_tags(tags: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(tags)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().join(TAG_FILE).is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A tag being assembled: created before the runs (so an existing tag stops them before any
/// case), filled with [`TagStage::add`], and put in place by [`TagStage::commit`]. Dropped
/// uncommitted, it removes its staging directory.
#[derive(Debug)]
pub struct TagStage {
    tags: PathBuf,
    tag: Tag,
    staging: PathBuf,
    runs: Vec<TaggedRun>,
    committed: bool,
}

impl TagStage {
    /// Starts `tag` in the tags directory `tags` (created if missing); an existing tag is
    /// an error.
    pub fn begin(tags: &Path, tag: &Tag) -> Result<Self, TagError> {
        let dir = tag_dir(tags, tag);
        refuse_existing(&dir, tag)?;
        std::fs::create_dir_all(tags).map_err(io(tags))?;
        remove_dead_stagings(tags);
        let staging = tags.join(format!(".staging-{}-{}", std::process::id(), tag.as_str()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(io(&staging))?;
        Ok(Self {
            tags: tags.to_path_buf(),
            tag: tag.clone(),
            staging,
            runs: Vec::new(),
            committed: false,
        })
    }

    /// Copies the output set in `run` (verified before and after copying) into the tag, as
    /// the subdirectory named after its experiment.
    pub fn add(&mut self, run: &Path) -> Result<(), TagError> {
        let invalid = |path: &Path, message: String| TagError::Invalid {
            path: path.to_path_buf(),
            message,
        };
        let set = verify_output_set(run)
            .map_err(|e| invalid(run, e.to_string()))?
            .ok_or_else(|| invalid(run, "holds no run outputs to tag".into()))?;
        let name = &set.experiment;
        if Tag::parse(name).is_err() || self.runs.iter().any(|r| &r.experiment == name) {
            return Err(invalid(
                run,
                format!(
                    "experiment `{}` cannot be added to the tag twice",
                    name.escape_debug()
                ),
            ));
        }
        let target = self.staging.join(name);
        std::fs::create_dir(&target).map_err(io(&target))?;
        for file in RUN_FILES.iter().chain([&OUTPUTS_FILE]) {
            let (from, to) = (run.join(file), target.join(file));
            if from.exists() {
                std::fs::copy(&from, &to).map_err(io(&from))?;
            }
        }
        // The copy is the set that was verified (a run writing there meanwhile is caught).
        verify_output_set(&target).map_err(|e| invalid(run, e.to_string()))?;
        let records = set
            .files
            .iter()
            .find(|f| f.file == "runs.parquet")
            .map_or(0, |f| f.rows);
        self.runs.push(TaggedRun {
            experiment: name.clone(),
            manifest_hash: set.manifest_hash,
            records,
        });
        Ok(())
    }

    /// Writes [`TAG_FILE`] and renames the staged tag into place; returns its directory.
    pub fn commit(mut self, code_version: &str) -> Result<PathBuf, TagError> {
        let info = TagInfo {
            tag: self.tag.to_string(),
            code_version: code_version.to_string(),
            host: host_name(),
            created_unix_s: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
            runs: self.runs.clone(),
        };
        let file = self.staging.join(TAG_FILE);
        let text = serde_json::to_vec_pretty(&info).map_err(|e| TagError::Invalid {
            path: file.clone(),
            message: e.to_string(),
        })?;
        crate::write_atomic(&file, &text).map_err(io(&file))?;
        let dir = tag_dir(&self.tags, &self.tag);
        refuse_existing(&dir, &self.tag)?;
        std::fs::rename(&self.staging, &dir).map_err(io(&dir))?;
        self.committed = true;
        Ok(dir)
    }
}

impl Drop for TagStage {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Removes the staging directories that processes no longer alive left in `tags`.
fn remove_dead_stagings(tags: &Path) {
    for entry in std::fs::read_dir(tags).into_iter().flatten().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let pid = name
            .strip_prefix(".staging-")
            .and_then(|rest| rest.split_once('-'))
            .and_then(|(pid, _)| pid.parse::<u32>().ok());
        if pid.is_some_and(|p| !crate::pid_alive(p)) {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

fn refuse_existing(dir: &Path, tag: &Tag) -> Result<(), TagError> {
    if dir.exists() {
        return Err(TagError::Exists {
            tag: tag.to_string(),
            dir: dir.to_path_buf(),
            code_version: read_tag(dir).map(|i| i.code_version).unwrap_or_default(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tag_names_are_validated() {
        for good in ["v1", "paper-2023", "main@abc123", "é"] {
            assert!(Tag::parse(good).is_ok(), "{good}");
        }
        for (bad, why) in [
            ("", "empty"),
            ("a/b", "path separator"),
            ("a\\b", "path separator"),
            ("..", "starts with `.`"),
            (".hidden", "starts with `.`"),
            ("a\nb", "control character"),
            (&"x".repeat(65), "65 bytes"),
        ] {
            let e = Tag::parse(bad).unwrap_err().to_string();
            assert!(e.contains(why), "{bad:?}: {e}");
        }
    }
}

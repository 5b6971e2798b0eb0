//! The output directory of a command as one unit: its lock, a staging directory, and the set
//! of files it writes, listed last in a set manifest. Every command that writes a set uses
//! it: `run` and `run --shard` (`runs.csv` + `runs.parquet` + `runs.mcap` [+ `shard.json`],
//! listed in `outputs.json`), `merge` (the same), `export-vtk` (the `.vtp` pieces and
//! `runs.pvd`, listed in `vtk-outputs.json`) and `report` (the tables, figures and
//! `REPRODUCTION.md`, listed in `report-outputs.json`).
//!
//! Entry points: [`OutputDir::open`] (check or create the directory and lock it, before any
//! work), [`OutputDir::stage`] and [`OutputDir::commit`] (write the files under a staging
//! directory, then put them in place, the set manifest last), [`OutputDir::write_set`] (a run
//! set) and [`write_tree`] (any command that writes a tree of files into a directory).
//! Readers check a set with [`crate::verify_output_set`].
//!
//! # note
//! - **Lock.** See [`crate::DirLock`]: one writer per directory; a stale lock is taken over.
//! - **One unit.** The files are first written complete under `DIR/.staging.<pid>/`. Then
//!   the old set manifest is removed, and the old index files (the set's entry point, such as
//!   `runs.pvd` or `REPRODUCTION.md`), so that nothing points at a mix of old and new files;
//!   the files are renamed into place, the index last; files of the old set that the new one
//!   does not have are removed (no stale `.vtp`); and the new set manifest, with each file's
//!   SHA-256 and size, is written last. A reader that finds no set manifest beside the files,
//!   or a file that does not match it, knows the set is incomplete or mixed and says so.
//! - **Temporaries.** At [`OutputDir::open`], temporaries and staging directories left in
//!   `DIR` by dead processes are removed; a failed write removes its own staging directory.
//! - **Fault injection.** For the fault tests only. `BCBENCH_FAULT_AT` set to `staged` or
//!   `renamed` ends the process at once (like `kill -9`) at that point of
//!   [`OutputDir::commit`] (every file staged; the first file renamed into place).
//!   `BCBENCH_FAULT_ENOSPC_AFTER=N` makes the writer fail as a full disk does (`No space left
//!   on device`) once the files it has committed in this process pass N bytes.

use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

use crate::{DirLock, FileSet, LoggedRun, OutputEntry, OutputSet, RunRecord, SetInfo};

/// Name of the set manifest of a run set (`run`, `run --shard`, `merge`), written last.
pub const OUTPUTS_FILE: &str = "outputs.json";
/// The run files of an output set, in the order they are listed in `outputs.json`.
pub const RUN_FILES: [&str; 3] = ["runs.csv", "runs.parquet", "runs.mcap"];
/// Metadata key of the experiment name in `runs.mcap`.
pub const EXPERIMENT_KEY: &str = "experiment";
/// Metadata key of the manifest hash in `runs.mcap`.
pub const MANIFEST_HASH_KEY: &str = "manifest_hash";
/// Name of the set manifest of a report directory (`report`), written last.
pub const REPORT_SET_FILE: &str = "report-outputs.json";
/// The entry point of a report directory, put in place last.
pub const REPORT_INDEX: &str = "REPRODUCTION.md";
/// Environment variable of the simulated full disk (see the module note).
pub const FAULT_ENOSPC_ENV: &str = "BCBENCH_FAULT_ENOSPC_AFTER";

/// The output directory cannot be used, or an output set read back is not one unit.
#[derive(Debug, thiserror::Error)]
pub enum OutDirError {
    /// `--out` names something that is not a directory.
    #[error(
        "output directory {}: {what}; give a directory (it is created if missing)",
        path.display()
    )]
    NotADirectory {
        /// The path given.
        path: PathBuf,
        /// What is there instead.
        what: String,
    },
    /// Another process holds the directory's lock.
    #[error(
        "output directory {} is in use by another run (pid {pid} on host `{host}`, lock file \
         {}); wait for it to finish, or give another output directory. If that run is gone \
         (another host cannot be checked), delete the lock file",
        dir.display(),
        lock.display()
    )]
    Locked {
        /// The directory.
        dir: PathBuf,
        /// The lock file.
        lock: PathBuf,
        /// The holder's pid.
        pid: u32,
        /// The holder's host.
        host: String,
    },
    /// The lock file is not one bcbench wrote, or not yet.
    #[error("lock file {}: {message}", lock.display())]
    LockUnreadable {
        /// The lock file.
        lock: PathBuf,
        /// What is there and what to do.
        message: String,
    },
    /// A file-system operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path involved.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An output file could not be written.
    #[error("output file: {}: {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A file of the set cannot be read (missing, not a regular file, over its size cap).
    #[error("input file: {0}")]
    Input(#[from] crate::InputError),
    /// The set in a directory is incomplete, mixed from two runs, or not the one asked for.
    #[error("input file: {}: {message}", path.display())]
    Inconsistent {
        /// The file that disagrees.
        path: PathBuf,
        /// How.
        message: String,
    },
}

/// An [`OutDirError::Write`] of `path`.
fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> OutDirError + '_ {
    move |e| OutDirError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Bytes committed by this process, for [`FAULT_ENOSPC_ENV`].
static COMMITTED: AtomicU64 = AtomicU64::new(0);

/// Counts `bytes` more for `path` against the simulated disk of [`FAULT_ENOSPC_ENV`].
fn charge(path: &Path, bytes: u64) -> Result<(), OutDirError> {
    let Some(budget) = std::env::var(FAULT_ENOSPC_ENV)
        .ok()
        .and_then(|v| v.trim().parse::<u64>().ok())
    else {
        return Ok(());
    };
    let used = COMMITTED.fetch_add(bytes, Ordering::Relaxed) + bytes;
    if used > budget {
        return Err(OutDirError::Write {
            path: path.to_path_buf(),
            message: format!(
                "No space left on device (os error 28; simulated by {FAULT_ENOSPC_ENV}={budget})"
            ),
        });
    }
    Ok(())
}

fn fault_point(stage: &str) {
    if std::env::var("BCBENCH_FAULT_AT").is_ok_and(|s| s == stage) {
        // Like `kill -9`: no destructor runs, so the lock and the temporaries stay.
        std::process::exit(137);
    }
}

fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// A staging directory, removed when dropped (whether or not its files were committed).
#[derive(Debug)]
pub struct Staging {
    path: PathBuf,
}

impl Staging {
    /// Where to write the files of the set.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// A locked output directory; the lock is released when it is dropped.
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    _lock: DirLock,
    /// What was noticed while opening it: a stale lock taken over, temporaries removed.
    pub warnings: Vec<String>,
}

impl OutputDir {
    /// Checks that `dir` is (or can be created as) a directory, creates it, takes its lock
    /// and removes temporaries of dead processes. Call it before computing anything.
    pub fn open(dir: &Path) -> Result<Self, OutDirError> {
        if let Some(what) = not_a_directory(dir) {
            return Err(OutDirError::NotADirectory {
                path: dir.to_path_buf(),
                what,
            });
        }
        std::fs::create_dir_all(dir).map_err(|source| match not_a_directory(dir) {
            Some(what) => OutDirError::NotADirectory {
                path: dir.to_path_buf(),
                what,
            },
            None => OutDirError::Io {
                path: dir.to_path_buf(),
                source,
            },
        })?;
        let (lock, mut warnings) = DirLock::acquire(dir)?;
        let removed = crate::clean_dead_temporaries(dir);
        if removed > 0 {
            warnings.push(format!(
                "{}: removed {removed} temporary file(s) left by a run that was killed",
                dir.display()
            ));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            _lock: lock,
            warnings,
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// A fresh, empty staging directory `DIR/.staging.<pid>`.
    pub fn stage(&self) -> Result<Staging, OutDirError> {
        let path = self.dir.join(format!(".staging.{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir(&path).map_err(write_error(&path))?;
        Ok(Staging { path })
    }

    /// Puts the files under `staging` in place as one set (see the module note): the files,
    /// the `index` files last (in that order), then the set manifest `manifest` made by
    /// `make` from the entries of the files. Files of the old set (from the old manifest)
    /// that the new one lacks, and top-level files for which `stale` holds, are removed.
    pub fn commit<T: Serialize>(
        &self,
        staging: Staging,
        manifest: &str,
        index: &[&str],
        stale: &dyn Fn(&str) -> bool,
        make: impl FnOnce(Vec<OutputEntry>) -> T,
    ) -> Result<T, OutDirError> {
        let mut names = Vec::new();
        list_files(staging.path(), "", &mut names)?;
        names.sort();
        names.retain(|n| !index.contains(&n.as_str()));
        names.extend(
            index
                .iter()
                .filter(|i| staging.path().join(i).is_file())
                .map(|i| i.to_string()),
        );
        let mut entries = Vec::with_capacity(names.len());
        for name in &names {
            let path = staging.path().join(name);
            let bytes = std::fs::read(&path).map_err(write_error(&path))?;
            charge(&self.dir.join(name), bytes.len() as u64)?;
            entries.push(OutputEntry {
                file: name.clone(),
                sha256: crate::sha256_hex(&bytes),
                bytes: bytes.len() as u64,
                rows: 0,
            });
        }
        let set = make(entries);
        let target = self.dir.join(manifest);
        let json = serde_json::to_vec_pretty(&set).map_err(|e| OutDirError::Write {
            path: target.clone(),
            message: e.to_string(),
        })?;
        charge(&target, json.len() as u64)?;
        let old = old_files(&target);
        fault_point("staged");
        // Nothing may point at a mix: the old manifest and the old index files go first.
        for name in std::iter::once(manifest).chain(index.iter().copied()) {
            let path = self.dir.join(name);
            match std::fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(write_error(&path)(e)),
            }
        }
        sync_dir(&self.dir);
        for (i, name) in names.iter().enumerate() {
            let to = self.dir.join(name);
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent).map_err(write_error(parent))?;
            }
            std::fs::rename(staging.path().join(name), &to).map_err(write_error(&to))?;
            if i == 0 {
                fault_point("renamed");
            }
        }
        let mut gone: Vec<String> = old.into_iter().filter(|o| !names.contains(o)).collect();
        if let Ok(entries) = std::fs::read_dir(&self.dir) {
            gone.extend(
                entries
                    .flatten()
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| stale(n) && !names.contains(n)),
            );
        }
        for name in gone {
            let path = self.dir.join(&name);
            if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
                let _ = std::fs::remove_file(&path);
            }
        }
        crate::write_atomic(&target, &json).map_err(write_error(&target))?;
        sync_dir(&self.dir);
        drop(staging);
        Ok(set)
    }

    /// Writes `runs` as `runs.csv`, `runs.parquet` and `runs.mcap` (with the experiment name
    /// and manifest hash in its metadata), and each of `extra` (name, bytes), then
    /// `outputs.json` (see the module note).
    pub fn write_set(
        &self,
        runs: &[LoggedRun],
        info: &SetInfo<'_>,
        extra: &[(&str, Vec<u8>)],
    ) -> Result<OutputSet, OutDirError> {
        let staging = self.stage()?;
        let records: Vec<RunRecord> = runs.iter().map(|r| r.0.clone()).collect();
        crate::write_runs(staging.path(), &records).map_err(|e| OutDirError::Write {
            path: self.dir.join("runs.*"),
            message: e.to_string(),
        })?;
        let mut meta = std::collections::BTreeMap::new();
        meta.insert(EXPERIMENT_KEY.to_string(), info.experiment.to_string());
        meta.insert(MANIFEST_HASH_KEY.to_string(), info.manifest_hash.clone());
        let log = staging.path().join("runs.mcap");
        let bytes = crate::encode_log_with(runs, info.code_version, &meta).map_err(|e| {
            OutDirError::Write {
                path: self.dir.join("runs.mcap"),
                message: e.to_string(),
            }
        })?;
        // Errors name the file the set would hold, not its staged copy.
        let in_place = |name: &str| self.dir.join(name);
        crate::write_atomic(&log, &bytes).map_err(write_error(&in_place("runs.mcap")))?;
        for (name, bytes) in extra {
            let path = staging.path().join(name);
            crate::write_atomic(&path, bytes).map_err(write_error(&in_place(name)))?;
        }
        let order = |file: &str| RUN_FILES.iter().position(|f| *f == file).unwrap_or(3);
        self.commit(staging, OUTPUTS_FILE, &[], &|_| false, |mut files| {
            files.sort_by_key(|f| order(&f.file));
            for f in &mut files {
                if RUN_FILES.contains(&f.file.as_str()) {
                    f.rows = records.len();
                }
            }
            OutputSet {
                experiment: info.experiment.to_string(),
                manifest_hash: info.manifest_hash.clone(),
                source_hash: info.code_version.to_string(),
                partial: info.partial,
                files,
            }
        })
    }
}

/// Writes the tree of files that `build` writes into the directory it is given as one set of
/// `dir` (see the module note), listed in the [`FileSet`] `manifest` of kind `kind`. `dir` is
/// checked, created and locked before `build` runs; `index` are the set's entry points, put
/// in place last. Returns what `build` returned.
pub fn write_tree<T, E: From<OutDirError>>(
    dir: &Path,
    manifest: &str,
    kind: &str,
    code_version: &str,
    index: &[&str],
    build: impl FnOnce(&Path) -> Result<T, E>,
) -> Result<T, E> {
    let out = OutputDir::open(dir)?;
    for w in &out.warnings {
        eprintln!("warning: {w}");
    }
    let staging = out.stage()?;
    let value = build(staging.path())?;
    out.commit(staging, manifest, index, &|_| false, |files| FileSet {
        kind: kind.to_string(),
        source_hash: code_version.to_string(),
        files,
    })?;
    Ok(value)
}

/// The relative paths of the regular files under `dir` (recursively), with `/` between
/// components, prefixed by `prefix`.
fn list_files(dir: &Path, prefix: &str, out: &mut Vec<String>) -> Result<(), OutDirError> {
    let entries = std::fs::read_dir(dir).map_err(write_error(dir))?;
    for entry in entries {
        let entry = entry.map_err(write_error(dir))?;
        let name = format!("{prefix}{}", entry.file_name().to_string_lossy());
        let kind = entry.file_type().map_err(write_error(&entry.path()))?;
        if kind.is_dir() {
            list_files(&entry.path(), &format!("{name}/"), out)?;
        } else if kind.is_file() {
            out.push(name);
        }
    }
    Ok(())
}

/// Whether `name` is a plain relative path inside a directory (no `..`, no root).
pub(crate) fn is_inside(name: &str) -> bool {
    !name.is_empty()
        && Path::new(name)
            .components()
            .all(|c| matches!(c, Component::Normal(_)))
}

/// The files listed by the set manifest at `path`, if it parses (any set kind).
fn old_files(path: &Path) -> Vec<String> {
    #[derive(Deserialize)]
    struct Listing {
        files: Vec<OutputEntry>,
    }
    crate::read_input(path, crate::InputKind::OUTPUT_SET)
        .ok()
        .and_then(|b| serde_json::from_slice::<Listing>(&b).ok())
        .map(|l| {
            l.files
                .into_iter()
                .map(|f| f.file)
                .filter(|f| is_inside(f))
                .collect()
        })
        .unwrap_or_default()
}

/// Why `dir` cannot be an output directory: it, or one of its ancestors, is not a directory.
fn not_a_directory(dir: &Path) -> Option<String> {
    if dir.exists() && !dir.is_dir() {
        return Some("it is a file, not a directory".into());
    }
    dir.ancestors()
        .skip(1)
        .find(|a| !a.as_os_str().is_empty() && a.exists() && !a.is_dir())
        .map(|a| format!("its parent {} is a file, not a directory", a.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LOCK_FILE, host_name, manifest_hash, verify_output_set};

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("bcbench-outdir-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn info(experiment: &str) -> SetInfo<'_> {
        SetInfo {
            experiment,
            code_version: "v",
            manifest_hash: manifest_hash([]),
            partial: None,
        }
    }

    #[test]
    fn a_second_open_is_refused_and_the_lock_is_released_on_drop() {
        let dir = scratch("lock");
        let first = OutputDir::open(&dir).unwrap();
        // Same process, same pid: still refused, the lock is per run.
        let e = OutputDir::open(&dir).unwrap_err().to_string();
        assert!(e.contains("in use by another run"), "{e}");
        assert!(e.contains(&format!("pid {}", std::process::id())), "{e}");
        drop(first);
        assert!(!dir.join(LOCK_FILE).exists());
        let again = OutputDir::open(&dir).unwrap();
        assert!(again.warnings.is_empty());
        drop(again);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_stale_lock_is_taken_over_with_a_warning_and_dead_temporaries_go() {
        let dir = scratch("stale");
        std::fs::create_dir_all(&dir).unwrap();
        // A pid that cannot be running: above the kernel's maximum.
        let dead = 4_194_304 + 17;
        std::fs::write(
            dir.join(LOCK_FILE),
            format!("pid={dead}\nhost={}\n", host_name()),
        )
        .unwrap();
        std::fs::write(dir.join(format!(".runs.csv.{dead}.tmp")), b"half").unwrap();
        std::fs::create_dir_all(dir.join(format!(".staging.{dead}"))).unwrap();
        std::fs::write(dir.join("keep.txt"), b"x").unwrap();
        let out = OutputDir::open(&dir).unwrap();
        assert_eq!(out.warnings.len(), 2, "{:?}", out.warnings);
        assert!(out.warnings[0].contains("stale lock"), "{:?}", out.warnings);
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, [LOCK_FILE, "keep.txt"]);
        drop(out);
        // A lock of another host is never judged stale.
        std::fs::write(dir.join(LOCK_FILE), format!("pid={dead}\nhost=elsewhere\n")).unwrap();
        let e = OutputDir::open(&dir).unwrap_err().to_string();
        assert!(e.contains("host `elsewhere`"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_file_is_not_an_output_directory() {
        let dir = scratch("file");
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("f");
        std::fs::write(&file, b"x").unwrap();
        let e = OutputDir::open(&file).unwrap_err().to_string();
        assert!(e.contains("it is a file"), "{e}");
        let e = OutputDir::open(&file.join("sub")).unwrap_err().to_string();
        assert!(e.contains("its parent") && e.contains("is a file"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_set_verifies_and_a_mixed_or_partial_one_does_not() {
        let dir = scratch("set");
        let out = OutputDir::open(&dir).unwrap();
        assert!(
            verify_output_set(&dir).unwrap().is_none(),
            "nothing written yet"
        );
        let set = out.write_set(&[], &info("exp"), &[]).unwrap();
        assert_eq!(set.files.len(), 3);
        assert_eq!(verify_output_set(&dir).unwrap(), Some(set.clone()));
        assert!(
            !dir.join(format!(".staging.{}", std::process::id()))
                .exists()
        );
        // A file from another run.
        std::fs::write(dir.join("runs.csv"), b"other").unwrap();
        let e = verify_output_set(&dir).unwrap_err().to_string();
        assert!(
            e.contains("runs.csv") && e.contains("does not match"),
            "{e}"
        );
        // An outputs.json that lists only the log leaves the tables unchecked: refused.
        let mut only_log = set.clone();
        only_log.files.retain(|f| f.file == "runs.mcap");
        std::fs::write(
            dir.join(OUTPUTS_FILE),
            serde_json::to_vec(&only_log).unwrap(),
        )
        .unwrap();
        let e = verify_output_set(&dir).unwrap_err().to_string();
        assert!(e.contains("does not list runs.csv, runs.parquet"), "{e}");
        // No outputs.json beside the files.
        std::fs::remove_file(dir.join(OUTPUTS_FILE)).unwrap();
        let e = verify_output_set(&dir).unwrap_err().to_string();
        assert!(
            e.contains("outputs.json") && e.contains("did not finish"),
            "{e}"
        );
        drop(out);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_commit_replaces_the_old_set_and_removes_its_stale_files() {
        let dir = scratch("tree");
        let out = OutputDir::open(&dir).unwrap();
        let write = |files: &[&str]| {
            let staging = out.stage().unwrap();
            for f in files {
                let p = staging.path().join(f);
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(p, f.as_bytes()).unwrap();
            }
            out.commit(
                staging,
                "set.json",
                &["index"],
                &|n| n.starts_with("piece"),
                |files| FileSet {
                    kind: "test".into(),
                    source_hash: "v".into(),
                    files,
                },
            )
            .unwrap()
        };
        std::fs::write(dir.join("piece-9"), b"from before the sets").unwrap();
        std::fs::write(dir.join("other"), b"not ours").unwrap();
        let first = write(&["piece-1", "piece-2", "sub/a", "index"]);
        assert_eq!(first.files.last().unwrap().file, "index");
        assert!(!dir.join("piece-9").exists(), "a stale piece goes");
        let second = write(&["piece-1", "index"]);
        assert_eq!(second.files.len(), 2);
        assert!(!dir.join("piece-2").exists() && !dir.join("sub/a").exists());
        assert!(dir.join("other").exists(), "files not of a set stay");
        let listed: FileSet =
            serde_json::from_slice(&std::fs::read(dir.join("set.json")).unwrap()).unwrap();
        assert_eq!(listed, second);
        drop(out);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

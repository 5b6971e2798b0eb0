//! Reading an output set back: is it one unit ([`verify_output_set`], [`verify_log_in_set`]),
//! and is it the run of the manifest it is filed under, by the code that reads it
//! ([`check_results`] for `report`, [`log_notes`] for `inspect`).
//!
//! # note
//! A run set is bound to its manifest by the manifest hash: SHA-256 of the case ids in
//! manifest order ([`crate::manifest_hash`]). Each case id is a digest of the case's
//! canonical inputs, so a changed noise level or seed list changes the hash, while comments,
//! formatting and labels do not. `outputs.json` and the log's metadata both carry it, with
//! the code version of the runs. A hash that differs from the manifest's is an error naming
//! both; a code version that differs from the reader's is a warning naming both (the report
//! states the code version of its runs); a partial merge is a warning.

use std::path::{Path, PathBuf};

use crate::{
    EXPERIMENT_KEY, Error, InputError, InputKind, MANIFEST_HASH_KEY, Manifest, OUTPUTS_FILE,
    OutDirError, OutputSet, Profile, RUN_FILES, Registry, SHARD_FILE, manifest_hash, plan,
    read_input,
};

/// The kind of input a file of a run set is, by its name.
fn kind_of(file: &str) -> InputKind {
    match file {
        "runs.mcap" => InputKind::RUN_LOG,
        SHARD_FILE => InputKind::SHARD_INFO,
        _ => InputKind::RUN_TABLE,
    }
}

/// Whether the reader's error is that the file does not exist.
fn not_found(e: &InputError) -> bool {
    matches!(e, InputError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound)
}

fn inconsistent(path: PathBuf, message: impl Into<String>) -> OutDirError {
    OutDirError::Inconsistent {
        path,
        message: message.into(),
    }
}

/// Reads `dir/outputs.json` and checks every file it lists against its size and SHA-256; it
/// must list each of [`RUN_FILES`] (and may list [`SHARD_FILE`]). `Ok(None)` if the directory
/// holds none of the run files (nothing was written there). A set without `outputs.json`, or
/// with a file that does not match it, is an error naming the file and saying what to do.
pub fn verify_output_set(dir: &Path) -> Result<Option<OutputSet>, OutDirError> {
    let outputs = dir.join(OUTPUTS_FILE);
    let text = match read_input(&outputs, InputKind::OUTPUT_SET) {
        Ok(t) => t,
        Err(e) if not_found(&e) => {
            let present: Vec<&str> = RUN_FILES
                .into_iter()
                .filter(|f| dir.join(f).exists())
                .collect();
            if present.is_empty() {
                return Ok(None);
            }
            return Err(inconsistent(
                outputs,
                format!(
                    "missing beside {}: the run that wrote them did not finish (or predates \
                     outputs.json), so they may be incomplete or from different runs; rerun \
                     the experiment",
                    present.join(", ")
                ),
            ));
        }
        Err(e) => return Err(e.into()),
    };
    let set: OutputSet = serde_json::from_slice(&text)
        .map_err(|e| inconsistent(outputs.clone(), format!("not a valid outputs.json: {e}")))?;
    let allowed = || RUN_FILES.iter().copied().chain([SHARD_FILE]);
    for (k, entry) in set.files.iter().enumerate() {
        if !allowed().any(|f| f == entry.file) {
            return Err(inconsistent(
                outputs.clone(),
                format!(
                    "lists `{}`, expected only {} and {SHARD_FILE}",
                    entry.file,
                    RUN_FILES.join(", ")
                ),
            ));
        }
        if set.files[..k].iter().any(|e| e.file == entry.file) {
            return Err(inconsistent(
                outputs.clone(),
                format!("lists `{}` twice", entry.file),
            ));
        }
    }
    let unlisted: Vec<&str> = RUN_FILES
        .into_iter()
        .filter(|f| !set.files.iter().any(|e| e.file == *f))
        .collect();
    if !unlisted.is_empty() {
        return Err(inconsistent(
            outputs,
            format!(
                "does not list {}: every run set lists {}, so the files beside it cannot be \
                 checked; rerun the experiment",
                unlisted.join(", "),
                RUN_FILES.join(", ")
            ),
        ));
    }
    for entry in &set.files {
        let path = dir.join(&entry.file);
        let bytes = match read_input(&path, kind_of(&entry.file)) {
            Ok(b) => b,
            Err(e) if not_found(&e) => {
                return Err(inconsistent(
                    path,
                    "listed in outputs.json but missing; rerun the experiment",
                ));
            }
            Err(e) => return Err(e.into()),
        };
        let sha = crate::sha256_hex(&bytes);
        if bytes.len() as u64 != entry.bytes || sha != entry.sha256 {
            return Err(inconsistent(
                path,
                format!(
                    "does not match outputs.json ({} bytes, SHA-256 {}; outputs.json says {} \
                     bytes, {}): the files are from different runs or were changed; rerun the \
                     experiment",
                    bytes.len(),
                    &sha[..16],
                    entry.bytes,
                    entry.sha256.get(..16).unwrap_or(&entry.sha256)
                ),
            ));
        }
    }
    Ok(Some(set))
}

/// For a reader given one log: if `log` sits in an output set (a `runs.mcap` with an
/// `outputs.json` or other run files beside it), checks that set, and that the log's
/// metadata names the set's experiment, manifest hash and code version. A lone log is not
/// checked here (its CRCs are, when it is read).
pub fn verify_log_in_set(log: &Path) -> Result<Option<OutputSet>, OutDirError> {
    let Some(dir) = log.parent() else {
        return Ok(None);
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let in_a_set = [OUTPUTS_FILE, "runs.csv", "runs.parquet"]
        .iter()
        .any(|f| dir.join(f).exists());
    if log.file_name().is_none_or(|n| n != "runs.mcap") || !in_a_set {
        return Ok(None);
    }
    let Some(set) = verify_output_set(dir)? else {
        return Ok(None);
    };
    let bytes = read_input(log, InputKind::RUN_LOG)?;
    let meta = crate::decode_metadata(&bytes)
        .map_err(|e| inconsistent(log.to_path_buf(), e.to_string()))?;
    for (key, listed) in [
        (EXPERIMENT_KEY, &set.experiment),
        (MANIFEST_HASH_KEY, &set.manifest_hash),
        ("source_hash", &set.source_hash),
    ] {
        let found = meta.get(key).map_or("(none)", String::as_str);
        if found != listed {
            return Err(inconsistent(
                log.to_path_buf(),
                format!(
                    "its metadata says {key} `{found}` but {} says `{listed}`: the set was \
                     edited or assembled from two runs; rerun the experiment",
                    dir.join(OUTPUTS_FILE).display()
                ),
            ));
        }
    }
    Ok(Some(set))
}

/// What a reader should be told about a checked set: a partial merge, and runs of another
/// code version than `current`.
fn notes(dir: &Path, set: &OutputSet, current: &str) -> Vec<String> {
    let mut notes = Vec::new();
    if let Some(p) = set.partial {
        notes.push(format!(
            "{}: a partial merge (`merge --allow-missing`): {} of the {} cases of experiment \
             `{}` are missing",
            dir.display(),
            p.missing,
            p.total,
            set.experiment
        ));
    }
    if set.source_hash != current {
        notes.push(format!(
            "{}: the runs are of code version `{}`; this binary is code version `{current}`",
            dir.display(),
            set.source_hash
        ));
    }
    notes
}

/// `inspect LOG`: checks the set `log` sits in ([`verify_log_in_set`]) and returns the notes
/// a reader should see (a partial merge; runs of another code version than `current`).
pub fn log_notes(log: &Path, current: &str) -> Result<Vec<String>, OutDirError> {
    let Some(set) = verify_log_in_set(log)? else {
        return Ok(Vec::new());
    };
    Ok(notes(log.parent().unwrap_or(log), &set, current))
}

/// For `report`: each output set `results/<name>` of `names` whose manifest
/// `experiments/<name>.toml` exists is checked ([`verify_output_set`], then the log in it)
/// and bound to that manifest: the experiment name and the manifest hash must be the
/// manifest's (an error naming both otherwise). Returns the warnings: partial merges, and
/// runs of another code version than `registry`'s.
pub fn check_results(
    experiments: &Path,
    results: &Path,
    names: &[&str],
    registry: &Registry,
) -> Result<Vec<String>, Error> {
    let mut warnings = Vec::new();
    for name in names {
        let file = experiments.join(format!("{name}.toml"));
        let dir = results.join(name);
        if !file.is_file() || !dir.join(OUTPUTS_FILE).is_file() {
            continue;
        }
        let Some(set) = verify_log_in_set(&dir.join("runs.mcap"))? else {
            continue;
        };
        let manifest = Manifest::load(&file, registry)?;
        let cases = manifest.cases();
        let expected = manifest_hash(plan(&cases, registry).iter().map(|e| e.case_id.as_str()));
        // Runs of a smaller profile of the manifest (`reproduce --profile`) are bound to it.
        let profiled = (set.manifest_hash != expected)
            .then(|| {
                Profile::SMALLER.iter().find(|p| {
                    let cases = manifest.profiled(p).cases();
                    let hash =
                        manifest_hash(plan(&cases, registry).iter().map(|e| e.case_id.as_str()));
                    set.manifest_hash == hash
                })
            })
            .flatten();
        if let Some(p) = profiled {
            warnings.push(format!(
                "{}: the runs are of {} at {}",
                dir.display(),
                file.display(),
                p.describe()
            ));
        }
        let outputs = dir.join(OUTPUTS_FILE);
        if set.experiment != manifest.experiment.name {
            return Err(inconsistent(
                outputs,
                format!(
                    "holds runs of experiment `{}`, but {} is experiment `{}`; run that \
                     manifest into {}",
                    set.experiment,
                    file.display(),
                    manifest.experiment.name,
                    dir.display()
                ),
            )
            .into());
        }
        if set.manifest_hash != expected && profiled.is_none() {
            return Err(inconsistent(
                outputs,
                format!(
                    "the runs are of manifest hash {}, but {} now has manifest hash {expected} \
                     ({} cases): the manifest was changed after the run, or these runs come \
                     from another manifest; rerun it (`bcbench run {}` or `bcbench reproduce`)",
                    set.manifest_hash,
                    file.display(),
                    cases.len(),
                    file.display()
                ),
            )
            .into());
        }
        warnings.extend(notes(&dir, &set, registry.code_version()));
    }
    Ok(warnings)
}

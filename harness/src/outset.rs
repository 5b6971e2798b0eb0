//! The set manifests that the output-set writer ([`crate::OutputDir`]) writes last:
//! [`OutputSet`] (`outputs.json` of a run, shard or merge) and [`FileSet`] (`export-vtk`,
//! `report`), their [`OutputEntry`] per file, and the [`manifest_hash`] that binds a run set
//! to its manifest.

use serde::{Deserialize, Serialize};

/// One file of an output set, as its set manifest lists it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct OutputEntry {
    /// File name, relative to the directory (`/` between components).
    pub file: String,
    /// SHA-256 of its bytes (hex).
    pub sha256: String,
    /// Size in bytes.
    pub bytes: u64,
    /// Rows (runs) it holds (0 for files that are not run tables or logs).
    #[serde(default)]
    pub rows: usize,
}

/// A merge that lacks some cases of its plan (`merge --allow-missing`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Partial {
    /// Cases of the plan that no shard delivered.
    pub missing: usize,
    /// Cases of the plan.
    pub total: usize,
}

/// `outputs.json`: what one run, shard or merge wrote, written after its files.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct OutputSet {
    /// The experiment's name.
    pub experiment: String,
    /// SHA-256 of the experiment's case ids in manifest order ([`manifest_hash`]); for a
    /// shard or a partial merge, of the whole plan's.
    pub manifest_hash: String,
    /// The code version that wrote the set.
    pub source_hash: String,
    /// Set when the set lacks some cases of its manifest (a merge with `--allow-missing`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub partial: Option<Partial>,
    /// The files: [`crate::RUN_FILES`] in that order, then `shard.json` for a shard.
    pub files: Vec<OutputEntry>,
}

/// The set manifest of a set that is not a run set (`export-vtk`, `report`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileSet {
    /// What wrote it (`vtk`, `report`).
    pub kind: String,
    /// The code version that wrote it.
    pub source_hash: String,
    /// The files, in the order they were put in place (the index last).
    pub files: Vec<OutputEntry>,
}

/// What [`crate::OutputDir::write_set`] records about a run set besides its files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SetInfo<'a> {
    /// The experiment's name.
    pub experiment: &'a str,
    /// The code version of the runs.
    pub code_version: &'a str,
    /// [`manifest_hash`] of the whole manifest (for a shard or a partial merge, of its plan).
    pub manifest_hash: String,
    /// Whether cases are missing.
    pub partial: Option<Partial>,
}

/// The hash of an experiment's content: SHA-256 of its case ids (each a digest of a case's
/// canonical inputs), in case order. Comments, formatting, names and labels do not change it.
pub fn manifest_hash<'a>(case_ids: impl IntoIterator<Item = &'a str>) -> String {
    let ids: Vec<&str> = case_ids.into_iter().collect();
    crate::sha256_hex(ids.join("\n").as_bytes())
}

//! `bcbench cache prune`: removes the result-cache entries of other code versions.
//!
//! Entry point: [`prune_cache`].
//!
//! # note
//! An entry's code version is the `source_hash` of its MCAP metadata. An entry of another
//! code version can never be hit again (the version is part of its key), so removing it loses
//! nothing. Entries that cannot be read (corrupt, or without the metadata) are removed too:
//! they would be recomputed anyway. Temporaries of dead processes go as well. Files that are
//! not cache entries are left alone.

use std::path::{Path, PathBuf};

/// What [`prune_cache`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PruneStats {
    /// Entries kept (of the current code version).
    pub kept: usize,
    /// Entries removed.
    pub removed: usize,
    /// Bytes removed.
    pub bytes: u64,
    /// Of the removed entries, those that could not be read.
    pub unreadable: usize,
}

/// The cache cannot be pruned.
#[derive(Debug, thiserror::Error)]
pub enum PruneError {
    /// The cache directory is missing or unreadable.
    #[error("cache directory {}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

fn is_entry(path: &Path) -> bool {
    let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
        return false;
    };
    name.strip_suffix(".mcap")
        .is_some_and(|key| key.len() == 64 && key.bytes().all(|b| b.is_ascii_hexdigit()))
}

fn is_dead_temporary(path: &Path) -> bool {
    let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
        return false;
    };
    let Some(stem) = name.strip_prefix('.').and_then(|s| s.strip_suffix(".tmp")) else {
        return false;
    };
    let parts: Vec<&str> = stem.rsplitn(3, '.').collect();
    match parts.as_slice() {
        [_, pid, _] => pid
            .parse::<u32>()
            .is_ok_and(|p| !crate::outdir::pid_alive(p)),
        _ => false,
    }
}

/// Removes from the cache in `dir` every entry whose code version is not `current`, and
/// every unreadable entry. A missing directory is an error.
pub fn prune_cache(dir: &Path, current: &str) -> Result<PruneStats, PruneError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PruneError::Io { path, source }
    };
    let mut stats = PruneStats::default();
    let mut shards: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io(dir))?
        .flatten()
        .map(|e| e.path())
        // A stored tag (results/runs/<tag>) is never a cache shard.
        .filter(|p| p.is_dir() && !p.join(crate::TAG_FILE).exists())
        .collect();
    shards.sort();
    for shard in shards {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&shard)
            .map_err(io(&shard))?
            .flatten()
            .map(|e| e.path())
            .collect();
        files.sort();
        for file in files {
            let size = std::fs::metadata(&file).map_or(0, |m| m.len());
            if is_dead_temporary(&file) {
                if std::fs::remove_file(&file).is_ok() {
                    stats.bytes += size;
                }
                continue;
            }
            if !is_entry(&file) {
                continue;
            }
            let version = std::fs::read(&file)
                .ok()
                .and_then(|b| crate::decode_metadata(&b).ok())
                .and_then(|m| m.get("source_hash").cloned());
            if version.as_deref() == Some(current) {
                stats.kept += 1;
                continue;
            }
            std::fs::remove_file(&file).map_err(io(&file))?;
            stats.removed += 1;
            stats.bytes += size;
            stats.unreadable += usize::from(version.is_none());
        }
        // An emptied shard goes too (fails harmlessly if it is not empty).
        let _ = std::fs::remove_dir(&shard);
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RunOptions, Store, run_cached};

    #[test]
    fn prune_removes_other_versions_and_keeps_the_current_one() {
        let dir = std::env::temp_dir().join(format!("bcbench-prune-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let registry = crate::test_registry();
        let text = "[experiment]\nname = \"p\"\n[[problem]]\nname = \"b\"\nshape = { kind = \"rectangle\", x0 = 0, y0 = 0, x1 = 1, y1 = 1 }\n[particles]\nn = [11]\n[[method]]\nboundary = \"vpm\"\ninterior = \"mps\"\n";
        let cases = crate::Manifest::parse(Path::new("p.toml"), text, &registry)
            .unwrap()
            .cases();
        let store = Store::new(&dir);
        run_cached(&cases, &registry, Some(&store), &RunOptions::default());
        // The same case under another code version.
        let mut old = crate::Registry::new("an older code version");
        old.add_boundary::<bcbench_vpm::Vpm>().unwrap();
        old.add_interior::<bcbench_mps::Mps>().unwrap();
        run_cached(&cases, &old, Some(&store), &RunOptions::default());
        std::fs::create_dir_all(dir.join("ab")).unwrap();
        std::fs::write(
            dir.join("ab").join(format!("{}.mcap", "ab".repeat(32))),
            b"junk",
        )
        .unwrap();
        std::fs::write(dir.join("README"), b"not an entry").unwrap();
        let stats = prune_cache(&dir, registry.code_version()).unwrap();
        assert_eq!(
            (stats.kept, stats.removed, stats.unreadable),
            (1, 2, 1),
            "{stats:?}"
        );
        assert!(stats.bytes > 4);
        let again = prune_cache(&dir, registry.code_version()).unwrap();
        assert_eq!((again.kept, again.removed), (1, 0));
        assert!(dir.join("README").exists());
        let e = prune_cache(&dir.join("missing"), "x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cache directory"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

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
//!
//! Only a bcbench cache is pruned: a directory holding at least one entry
//! `XX/<key>.mcap` (`XX` the key's first two hex digits, the key 64 hex digits). Another
//! directory is refused before anything in it is touched, and only the two-hex-digit
//! subdirectories of a cache are looked into (and removed once emptied).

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
    /// The directory is not a bcbench result cache.
    #[error(
        "cache directory {}: not a bcbench result cache (no entry XX/<key>.mcap in it), so \
         nothing in it is touched; give the cache directory (such as results/cache)",
        path.display()
    )]
    NotACache {
        /// The directory given.
        path: PathBuf,
    },
}

/// Whether `name` is a shard directory of the cache: two lowercase hex digits.
fn is_shard_name(name: &str) -> bool {
    name.len() == 2
        && name
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

/// Whether `path` is a cache entry: `XX/<key>.mcap` inside a shard directory `XX` that
/// begins its 64-hex-digit key.
fn is_entry(path: &Path) -> bool {
    let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
        return false;
    };
    let shard = path
        .parent()
        .and_then(Path::file_name)
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    name.strip_suffix(".mcap").is_some_and(|key| {
        key.len() == 64 && key.bytes().all(|b| b.is_ascii_hexdigit()) && key.starts_with(shard)
    })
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
        [_, pid, _] => pid.parse::<u32>().is_ok_and(|p| !crate::pid_alive(p)),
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
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .filter(|e| is_shard_name(&e.file_name().to_string_lossy()))
        .map(|e| e.path())
        // A stored tag (results/runs/<tag>) is never a cache shard.
        .filter(|p| p.is_dir() && !p.join(crate::TAG_FILE).exists())
        .collect();
    shards.sort();
    let holds_an_entry = shards.iter().any(|s| {
        std::fs::read_dir(s)
            .into_iter()
            .flatten()
            .flatten()
            .any(|e| is_entry(&e.path()))
    });
    if !holds_an_entry {
        let empty = std::fs::read_dir(dir).map_err(io(dir))?.next().is_none();
        if empty {
            return Ok(stats);
        }
        return Err(PruneError::NotACache {
            path: dir.to_path_buf(),
        });
    }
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

    #[test]
    fn a_directory_that_is_not_a_cache_is_refused_and_left_alone() {
        let dir = std::env::temp_dir().join(format!("bcbench-prune-not-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // What a user's directory may hold: an empty folder, a dead temporary, a file named
        // like an entry outside a shard directory, and one in a folder of another name.
        for sub in ["photos", "ab", "src"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
        }
        let dead = 4_194_304 + 23;
        std::fs::write(dir.join("src").join(format!(".main.rs.{dead}.1.tmp")), b"x").unwrap();
        std::fs::write(
            dir.join("src").join(format!("{}.mcap", "cd".repeat(32))),
            b"x",
        )
        .unwrap();
        std::fs::write(dir.join("ab").join("notes.txt"), b"x").unwrap();
        let before = |d: &Path| {
            let mut v: Vec<PathBuf> = std::fs::read_dir(d)
                .unwrap()
                .flatten()
                .flat_map(|e| {
                    let p = e.path();
                    let mut v = vec![p.clone()];
                    if p.is_dir() {
                        v.extend(std::fs::read_dir(&p).unwrap().flatten().map(|e| e.path()));
                    }
                    v
                })
                .collect();
            v.sort();
            v
        };
        let listing = before(&dir);
        let e = prune_cache(&dir, "x").unwrap_err().to_string();
        assert!(e.contains("not a bcbench result cache"), "{e}");
        assert_eq!(before(&dir), listing, "nothing touched");
        // An empty directory: nothing to do.
        let empty = dir.join("photos");
        assert_eq!(prune_cache(&empty, "x").unwrap(), PruneStats::default());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

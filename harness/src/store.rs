//! The result cache: finished cases stored by a hash of their inputs, so that an unchanged
//! case is never computed twice and an interrupted experiment resumes where it stopped.
//!
//! key = SHA-256( [`Case::canonical`] with the plugins' resolved parameters ‖ code version ),
//! where the code version ([`Registry::code_version`]) is the binary's hash of every source
//! file that can change a result. A case is stored as `DIR/<first two hex digits>/<key>.mcap`, a one-run
//! log in the format of [`crate::write_log`], written as soon as the case finishes.
//!
//! Entry points: [`run_cached`] (the runner with the cache), [`Store`], [`write_atomic`].
//!
//! # note
//! Every file is written to a unique temporary name beside its target and renamed into place,
//! so a killed run leaves either the complete old file, the complete new one, or a stray
//! `.tmp` file that nothing reads. Failed cases are not stored: they are cheap to rerun and a
//! failure may come from the environment. Names and labels are cosmetic (not in the key) and
//! are set from the current case when an entry is loaded.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;
use sha2::Digest as _;

use crate::runner::{Prepared, run_prepared};
use crate::{Case, Registry, RunFields, RunOptions, RunRecord, Status, fill_orders, run_case};

/// A cache entry that cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// A file-system operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path involved.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The entry is not a readable one-run log.
    #[error("{}: {source}", path.display())]
    Entry {
        /// The entry.
        path: PathBuf,
        /// What is wrong with it.
        source: crate::LogError,
    },
}

/// The metadata key of a cache entry's content hash: the SHA-256 of its record's JSON
/// ([`crate::record_digest`]), checked on every load.
pub const RECORD_DIGEST_KEY: &str = "record_sha256";

static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` through a temporary file in the same directory (unique per process
/// and call), synced and then renamed over `path`. Creates the parent directory.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir)?;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(
        ".{name}.{}.{}.tmp",
        std::process::id(),
        TMP_COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The cache directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Store {
    dir: PathBuf,
}

/// What [`run_cached`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Cases read from the cache.
    pub hits: usize,
    /// Cases computed.
    pub computed: usize,
    /// Entries that could not be read (then recomputed) or written.
    pub warnings: Vec<String>,
}

impl Store {
    /// A cache in `dir` (created on the first write).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The cache directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The key of `case`: its canonical inputs with the resolved plugin parameters, and the
    /// code version. `None` if a plugin is not registered or rejects its parameters (the case
    /// then runs uncached and fails).
    pub fn key(case: &Case, registry: &Registry) -> Option<String> {
        let prepared = Prepared::new(case, registry).ok()?;
        Some(key_of(&prepared.canonical, registry.code_version()))
    }

    fn path(&self, key: &str) -> PathBuf {
        let shard = key.get(..2).unwrap_or("00");
        self.dir.join(shard).join(format!("{key}.mcap"))
    }

    /// The stored result of `key`, if any.
    pub fn load(&self, key: &str) -> Result<Option<(RunRecord, Option<RunFields>)>, StoreError> {
        let path = self.path(key);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => return Err(StoreError::Io { path, source }),
        };
        let mut runs = crate::decode_log(&bytes).map_err(|source| StoreError::Entry {
            path: path.clone(),
            source,
        })?;
        if runs.len() != 1 {
            return Err(StoreError::Entry {
                path,
                source: crate::LogError::Format(format!("{} runs, expected one", runs.len())),
            });
        }
        // The CRCs were checked by decode_log; the digest also catches an entry whose record
        // was altered and re-encoded, or written by a different encoder.
        let meta = crate::decode_metadata(&bytes).map_err(|source| StoreError::Entry {
            path: path.clone(),
            source,
        })?;
        let stored = meta.get(RECORD_DIGEST_KEY).map(String::as_str);
        let actual = runs.first().map(|r| crate::record_digest(&r.0));
        if stored != actual.as_deref() {
            let message = match stored {
                None => format!("no `{RECORD_DIGEST_KEY}` content hash in its metadata"),
                Some(s) => format!(
                    "content hash mismatch: metadata `{RECORD_DIGEST_KEY}` is {s}, the record \
                     hashes to {}",
                    actual.unwrap_or_default()
                ),
            };
            return Err(StoreError::Entry {
                path,
                source: crate::LogError::Format(message),
            });
        }
        Ok(runs.pop())
    }

    /// Stores the result of `key`.
    pub fn save(
        &self,
        key: &str,
        record: &RunRecord,
        fields: Option<&RunFields>,
        code_version: &str,
    ) -> Result<(), StoreError> {
        let path = self.path(key);
        let run = [(record.clone(), fields.cloned())];
        let mut extra = std::collections::BTreeMap::new();
        extra.insert(RECORD_DIGEST_KEY.to_string(), crate::record_digest(record));
        let bytes = crate::encode_log_with(&run, code_version, &extra).map_err(|source| {
            StoreError::Entry {
                path: path.clone(),
                source,
            }
        })?;
        write_atomic(&path, &bytes).map_err(|source| StoreError::Io { path, source })
    }
}

/// SHA-256 (hex) of a case's canonical text and the code version.
pub fn key_of(canonical: &str, code_version: &str) -> String {
    let mut h = sha2::Sha256::new();
    h.update(canonical.as_bytes());
    h.update(b"\n");
    h.update(code_version.as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Sets the cosmetic fields of a stored record from the case that asked for it, and the
/// provenance from this process.
fn relabel(record: &mut RunRecord, case: &Case) {
    record.experiment = case.experiment.clone();
    record.problem = case.problem.name.clone();
    record.label = case.method.label.clone();
    crate::Provenance::current().stamp(record);
}

/// Loads a prepared case from the store if its entry is there and is the same case.
fn lookup(
    store: &Store,
    key: &str,
    prepared: &Prepared<'_>,
    case: &Case,
    warnings: &Mutex<Vec<String>>,
) -> Option<(RunRecord, Option<RunFields>)> {
    match store.load(key) {
        // The case id is a digest of the same canonical text the key hashes.
        Ok(Some((mut record, fields))) if record.case_id == prepared.case_id => {
            relabel(&mut record, case);
            Some((record, fields))
        }
        Ok(_) => None,
        Err(e) => {
            if let Ok(mut w) = warnings.lock() {
                w.push(format!("unreadable cache entry, recomputed: {e}"));
            }
            None
        }
    }
}

/// Runs every case on the current rayon pool, reading each case whose key is in `store` and
/// storing each computed case (not failed ones) as soon as it finishes. Each case's plugins
/// are built once, and its id is computed once. The repeats of a case ([`Case::repeats`] > 1)
/// must agree to the bit ([`crate::runner::check_repeats`]). Returns the results in case order with the
/// orders filled in; fields are kept when `options.keep_fields` is set.
pub fn run_cached(
    cases: &[Case],
    registry: &Registry,
    store: Option<&Store>,
    options: &RunOptions<'_>,
) -> (Vec<(RunRecord, Option<RunFields>)>, CacheStats) {
    let warnings = Mutex::new(Vec::new());
    let hits = AtomicU64::new(0);
    let keep = options.keep_fields || store.is_some();
    let results: Vec<(RunRecord, Option<RunFields>)> = cases
        .par_iter()
        .map(|case| {
            let (record, fields) = match Prepared::new(case, registry) {
                Err(_) => run_case(case, registry, keep),
                Ok(prepared) => {
                    let key = store.map(|_| key_of(&prepared.canonical, registry.code_version()));
                    let cached = match (store, &key) {
                        (Some(s), Some(k)) if options.export_matrix.is_none() => {
                            lookup(s, k, &prepared, case, &warnings)
                        }
                        _ => None,
                    };
                    match cached {
                        Some(hit) => {
                            hits.fetch_add(1, Ordering::Relaxed);
                            hit
                        }
                        None => {
                            let (record, fields) =
                                run_prepared(&prepared, keep, options.export_matrix);
                            if let (Some(s), Some(k)) = (store, &key)
                                && record.status != Status::Failed
                                && let Err(e) =
                                    s.save(k, &record, fields.as_ref(), registry.code_version())
                                && let Ok(mut w) = warnings.lock()
                            {
                                w.push(format!("cannot store a result: {e}"));
                            }
                            (record, fields)
                        }
                    }
                }
            };
            if let Some(progress) = options.progress {
                progress(&record);
            }
            (record, fields.filter(|_| options.keep_fields))
        })
        .collect();
    let (mut records, fields): (Vec<RunRecord>, Vec<Option<RunFields>>) =
        results.into_iter().unzip();
    crate::runner::check_repeats(cases, &mut records, &fields);
    fill_orders(&mut records);
    let hits = hits.into_inner() as usize;
    let stats = CacheStats {
        hits,
        computed: cases.len() - hits,
        warnings: warnings.into_inner().unwrap_or_default(),
    };
    (records.into_iter().zip(fields).collect(), stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Manifest, Registry};

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bcbench-store-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    /// The test registry, its cases, and an empty store in the scratch directory `name`.
    fn fixture(name: &str) -> (Registry, Vec<Case>, PathBuf, Store) {
        let registry = crate::test_registry();
        let cases = cases(&registry);
        let dir = scratch(name);
        let store = Store::new(&dir);
        (registry, cases, dir, store)
    }

    fn cases(registry: &Registry) -> Vec<Case> {
        let text = r#"
[experiment]
name = "cache"
[[problem]]
name = "box"
shape = { kind = "rectangle", x0 = 0, y0 = 0, x1 = "2*pi", y1 = "2*pi" }
[particles]
n = [11, 13]
[[method]]
boundary = "vpm"
interior = "mps"
"#;
        Manifest::parse(Path::new("cache.toml"), text, registry)
            .expect("valid manifest")
            .cases()
    }

    #[test]
    fn atomic_write_replaces_whole_file_and_leaves_no_temporary() {
        let dir = scratch("atomic");
        let path = dir.join("sub").join("out.txt");
        write_atomic(&path, b"first version").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        let names: Vec<String> = std::fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["out.txt"]);
        // A target that cannot be replaced (a directory) fails and cleans up its temporary.
        std::fs::create_dir_all(dir.join("blocked")).unwrap();
        std::fs::write(dir.join("blocked").join("x"), b"x").unwrap();
        assert!(write_atomic(&dir.join("blocked"), b"data").is_err());
        let stray = std::fs::read_dir(&dir)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .ends_with(".tmp")
            })
            .count();
        assert_eq!(stray, 0);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn second_run_hits_and_matches_first() {
        let (registry, cases, dir, store) = fixture("hits");
        let options = RunOptions {
            keep_fields: true,
            progress: None,
            export_matrix: None,
        };
        let (first, s1) = run_cached(&cases, &registry, Some(&store), &options);
        assert_eq!((s1.hits, s1.computed), (0, 2), "{:?}", s1.warnings);
        assert!(first.iter().all(|r| r.0.status == Status::Ok));
        let (second, s2) = run_cached(&cases, &registry, Some(&store), &options);
        assert_eq!((s2.hits, s2.computed), (2, 0), "{:?}", s2.warnings);
        assert_eq!(first, second, "a hit returns exactly what was computed");
        assert!(
            second[1].0.order_l2.is_some(),
            "orders are filled after loading"
        );

        // A renamed experiment and label still hit, and the names follow the new case.
        let mut renamed = cases.clone();
        for c in &mut renamed {
            c.experiment = "other".into();
            std::sync::Arc::make_mut(&mut c.method).label = "X".into();
        }
        let (third, s3) = run_cached(&renamed, &registry, Some(&store), &options);
        assert_eq!(s3.hits, 2);
        assert!(
            third
                .iter()
                .all(|r| r.0.experiment == "other" && r.0.label == "X")
        );

        // Changed inputs miss.
        let mut changed = cases.clone();
        changed[0].seed = 99;
        let (_, s4) = run_cached(&changed, &registry, Some(&store), &options);
        assert_eq!((s4.hits, s4.computed), (1, 1));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn key_tracks_inputs_and_code_version() {
        let registry = crate::test_registry();
        let cases = cases(&registry);
        let a = Store::key(&cases[0], &registry).unwrap();
        let b = Store::key(&cases[1], &registry).unwrap();
        assert_ne!(a, b);
        assert_eq!(a.len(), 64);
        // Another code version gives another key for the same case; the same version, the
        // same key.
        let mut other = crate::test_registry();
        assert_eq!(Store::key(&cases[0], &other).unwrap(), a);
        other = Registry::new("another code version");
        other.add_boundary::<bcbench_vpm::Vpm>().unwrap();
        other.add_interior::<bcbench_mps::Mps>().unwrap();
        assert_ne!(Store::key(&cases[0], &other).unwrap(), a);
        // Unregistered plugins have no key.
        assert_eq!(Store::key(&cases[0], &Registry::new("empty")), None);
    }

    #[test]
    fn no_single_byte_flip_of_an_entry_is_served() {
        let (registry, cases, dir, store) = fixture("flip");
        let options = RunOptions::default();
        let (first, _) = run_cached(&cases[..1], &registry, Some(&store), &options);
        let key = Store::key(&cases[0], &registry).unwrap();
        let path = store.path(&key);
        let good = std::fs::read(&path).unwrap();
        for i in 0..good.len() {
            let mut bad = good.clone();
            bad[i] ^= 0x10;
            std::fs::write(&path, &bad).unwrap();
            assert!(
                store.load(&key).is_err(),
                "byte {i} of {} flipped is served as a valid entry",
                good.len()
            );
        }
        // A flipped entry is recomputed with a warning, and the result is the computed one.
        let mut bad = good.clone();
        let last = bad.len() / 2;
        bad[last] ^= 0x01;
        std::fs::write(&path, &bad).unwrap();
        let (again, stats) = run_cached(&cases[..1], &registry, Some(&store), &options);
        assert_eq!((stats.hits, stats.computed), (0, 1));
        assert_eq!(stats.warnings.len(), 1, "{:?}", stats.warnings);
        assert!(stats.warnings[0].contains("unreadable cache entry"));
        assert_eq!(again[0].0.linf, first[0].0.linf);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_entry_with_a_wrong_content_hash_is_not_served() {
        let (registry, cases, dir, store) = fixture("digest");
        let (runs, _) = run_cached(&cases[..1], &registry, Some(&store), &RunOptions::default());
        let key = Store::key(&cases[0], &registry).unwrap();
        // A well-formed entry (valid CRCs) whose record is not the one its hash names.
        let mut altered = runs[0].0.clone();
        altered.linf = altered.linf.map(|v| v * 2.0);
        let mut extra = std::collections::BTreeMap::new();
        extra.insert(
            RECORD_DIGEST_KEY.to_string(),
            crate::record_digest(&runs[0].0),
        );
        let bytes = crate::encode_log_with(&[(altered, None)], "test", &extra).unwrap();
        write_atomic(&store.path(&key), &bytes).unwrap();
        let e = store.load(&key).unwrap_err().to_string();
        assert!(e.contains("content hash mismatch"), "{e}");
        // No hash at all is refused too.
        let bytes = crate::encode_log(&[(runs[0].0.clone(), None)], "test").unwrap();
        write_atomic(&store.path(&key), &bytes).unwrap();
        let e = store.load(&key).unwrap_err().to_string();
        assert!(e.contains("no `record_sha256`"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn corrupt_entry_is_recomputed_with_a_warning() {
        let (registry, cases, dir, store) = fixture("corrupt");
        let key = Store::key(&cases[0], &registry).unwrap();
        write_atomic(&store.path(&key), b"not an mcap file").unwrap();
        let options = RunOptions::default();
        let (runs, stats) = run_cached(&cases[..1], &registry, Some(&store), &options);
        assert_eq!((stats.hits, stats.computed), (0, 1));
        assert_eq!(stats.warnings.len(), 1, "{:?}", stats.warnings);
        assert!(runs[0].1.is_none(), "fields are dropped unless asked for");
        // The recomputed result replaced the corrupt entry.
        assert!(store.load(&key).unwrap().is_some());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

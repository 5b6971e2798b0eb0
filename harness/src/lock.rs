//! The lock of an output directory, and the temporaries that killed processes leave there.
//!
//! Entry points: [`DirLock::acquire`], [`clean_dead_temporaries`], [`host_name`],
//! [`pid_alive`].
//!
//! # note
//! - `DIR/.bcbench.lock` holds the pid and host of the process that owns the directory. It is
//!   created atomically (a hard link of a complete temporary file, so nobody ever reads a
//!   half-written lock). A second owner is refused with the holder's pid and host; a lock
//!   whose pid is dead on this host is stale and taken over with a warning. So is a lock that
//!   bcbench cannot have written as a lock: a symbolic link, or a file without a pid (empty)
//!   that is older than [`UNREADABLE_LOCK_GRACE_S`]; a younger one is refused with a message
//!   saying so (a lock being created on a file system without hard links is briefly empty).
//! - The lock is removed when the [`DirLock`] is dropped, on success and on error, and on
//!   Ctrl-C (SIGINT) or SIGTERM, which then end the process with status 130 or 143; a process
//!   killed with SIGKILL leaves a stale lock that the next owner takes over.
//! - Temporaries are `.NAME.PID.N.tmp`, `.NAME.PID.tmp` and `.staging.PID`; those of dead
//!   processes are removed by [`clean_dead_temporaries`].

use std::path::{Path, PathBuf};

use crate::OutDirError;

/// Name of the lock file in an output directory.
pub const LOCK_FILE: &str = ".bcbench.lock";

/// Age in seconds after which a lock file without a pid (empty, or not written by bcbench) is
/// taken over.
pub const UNREADABLE_LOCK_GRACE_S: f64 = 60.0;

/// This machine's host name (empty if unknown).
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| {
            std::process::Command::new("hostname")
                .output()
                .ok()
                .and_then(|o| String::from_utf8(o.stdout).ok())
        })
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

/// Whether process `pid` is alive on this host (when unsure: alive).
pub fn pid_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if Path::new("/proc/self").exists() {
        return Path::new(&format!("/proc/{pid}")).exists();
    }
    std::process::Command::new("kill")
        .args(["-0", &pid.to_string()])
        .stderr(std::process::Stdio::null())
        .status()
        .map_or(true, |s| s.success())
}

/// The pid in a temporary's name: `.NAME.PID.N.tmp`, `.NAME.PID.tmp` or `.staging.PID`.
pub(crate) fn temporary_pid(name: &str) -> Option<u32> {
    if let Some(pid) = name.strip_prefix(".staging.") {
        return pid.parse().ok();
    }
    let stem = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let parts: Vec<&str> = stem.rsplitn(3, '.').collect();
    // parts = [N, PID, NAME] or [PID, NAME, ...]
    match parts.as_slice() {
        [n, pid, _] if n.parse::<u64>().is_ok() && pid.parse::<u32>().is_ok() => pid.parse().ok(),
        [pid, ..] => pid.parse().ok(),
        [] => None,
    }
}

/// Removes the temporaries and staging directories of dead processes from `dir` (not from
/// its subdirectories); returns how many went. Errors (a read-only directory) are ignored.
pub fn clean_dead_temporaries(dir: &Path) -> usize {
    let me = std::process::id();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_pid(&name) else {
            continue;
        };
        if pid == me || pid_alive(pid) {
            continue;
        }
        let path = entry.path();
        let is_dir = std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir());
        let ok = if is_dir {
            std::fs::remove_dir_all(&path).is_ok()
        } else {
            std::fs::remove_file(&path).is_ok()
        };
        removed += usize::from(ok);
    }
    removed
}

/// The locks this process holds (path, content), released on SIGINT and SIGTERM.
static HELD: std::sync::Mutex<Vec<(PathBuf, String)>> = std::sync::Mutex::new(Vec::new());

/// Removes the locks in [`HELD`] that are still this process's.
fn release_held() {
    if let Ok(held) = HELD.lock() {
        for (lock, token) in held.iter() {
            if std::fs::read_to_string(lock).is_ok_and(|t| &t == token) {
                let _ = std::fs::remove_file(lock);
            }
        }
    }
}

/// Starts, once, a thread that on SIGINT or SIGTERM releases the held locks and ends the
/// process with the conventional status (128 + signal).
fn watch_signals() {
    #[cfg(unix)]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            use signal_hook::consts::{SIGINT, SIGTERM};
            let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
                return;
            };
            let _ = std::thread::Builder::new()
                .name("bcbench-signals".into())
                .spawn(move || {
                    if let Some(signal) = signals.forever().next() {
                        release_held();
                        eprintln!("interrupted: the output directory's lock is released");
                        std::process::exit(128 + signal);
                    }
                });
        });
    }
}

/// What is at the lock's path, when it is not a free place for a new lock.
enum Holder {
    /// A lock written by bcbench: the pid and host.
    Process(u32, String),
    /// A symbolic link (bcbench never makes one).
    Symlink,
    /// A regular file without a pid line, and its age in seconds.
    NoPid(f64),
    /// A directory or another kind of file: never removed.
    Other(String),
}

fn holder(lock: &Path) -> Option<Holder> {
    let meta = std::fs::symlink_metadata(lock).ok()?;
    let kind = meta.file_type();
    if kind.is_symlink() {
        return Some(Holder::Symlink);
    }
    if !kind.is_file() {
        let what = if kind.is_dir() {
            "a directory"
        } else {
            "not a regular file"
        };
        return Some(Holder::Other(what.into()));
    }
    let text = std::fs::read_to_string(lock).unwrap_or_default();
    let (pid, host) = parse_lock(&text);
    Some(match pid {
        Some(p) => Holder::Process(p, host),
        None => Holder::NoPid(lock_age_s(&meta)),
    })
}

/// An output directory's lock; released when dropped.
#[derive(Debug)]
pub struct DirLock {
    lock: PathBuf,
    token: String,
}

impl DirLock {
    /// Takes the lock of the existing directory `dir`, taking over a stale one (the warnings
    /// say so).
    pub fn acquire(dir: &Path) -> Result<(Self, Vec<String>), OutDirError> {
        let lock = dir.join(LOCK_FILE);
        let pid = std::process::id();
        let host = host_name();
        let token = format!("pid={pid}\nhost={host}\n");
        let mut warnings = Vec::new();
        let locked = |pid, host: String| OutDirError::Locked {
            dir: dir.to_path_buf(),
            lock: lock.clone(),
            pid,
            host,
        };
        for _attempt in 0..3 {
            match create_exclusive(dir, &lock, &token) {
                Ok(()) => {
                    watch_signals();
                    if let Ok(mut held) = HELD.lock() {
                        held.push((lock.clone(), token.clone()));
                    }
                    return Ok((Self { lock, token }, warnings));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let taken_over = match holder(&lock) {
                        None => continue,
                        Some(Holder::Process(p, h)) if h != host || pid_alive(p) => {
                            return Err(locked(p, h));
                        }
                        Some(Holder::Process(p, h)) => {
                            format!("stale lock of pid {p} on host `{h}` (not running)")
                        }
                        Some(Holder::Symlink) => {
                            "a symbolic link where the lock should be (bcbench never makes one)"
                                .to_string()
                        }
                        Some(Holder::NoPid(age)) if age <= UNREADABLE_LOCK_GRACE_S => {
                            return Err(OutDirError::LockUnreadable {
                                lock: lock.clone(),
                                message: format!(
                                    "holds no pid (it is empty or was not written by \
                                     bcbench) and is {age:.0} s old; a lock being created is \
                                     briefly empty, so it is taken over only after \
                                     {UNREADABLE_LOCK_GRACE_S:.0} s. If no run uses the \
                                     directory, delete the lock file"
                                ),
                            });
                        }
                        Some(Holder::NoPid(age)) => {
                            format!("stale lock without a pid ({age:.0} s old)")
                        }
                        Some(Holder::Other(what)) => {
                            return Err(OutDirError::LockUnreadable {
                                lock: lock.clone(),
                                message: format!(
                                    "is {what}, not a lock file; remove it to use the directory"
                                ),
                            });
                        }
                    };
                    warnings.push(format!("{}: {taken_over} taken over", lock.display()));
                    match std::fs::remove_file(&lock) {
                        Ok(()) => {}
                        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                        Err(source) => return Err(OutDirError::Io { path: lock, source }),
                    }
                }
                Err(source) => return Err(OutDirError::Io { path: lock, source }),
            }
        }
        Err(OutDirError::Io {
            path: lock,
            source: std::io::Error::other("the lock keeps changing hands; try again"),
        })
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        if let Ok(mut held) = HELD.lock() {
            held.retain(|(lock, _)| lock != &self.lock);
        }
        // Only our own lock: never one a later run took over.
        if std::fs::read_to_string(&self.lock).is_ok_and(|t| t == self.token) {
            let _ = std::fs::remove_file(&self.lock);
        }
    }
}

/// Creates `lock` with `content`, failing with `AlreadyExists` if it exists. The content is
/// written to a temporary first and hard-linked into place, so the lock is never seen empty.
fn create_exclusive(dir: &Path, lock: &Path, content: &str) -> std::io::Result<()> {
    use std::io::Write as _;
    let tmp = dir.join(format!(".bcbench.lock.{}.tmp", std::process::id()));
    let mut file = std::fs::File::create(&tmp)?;
    file.write_all(content.as_bytes())?;
    file.sync_all()?;
    drop(file);
    let linked = std::fs::hard_link(&tmp, lock);
    let _ = std::fs::remove_file(&tmp);
    match linked {
        Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => {
            // A file system without hard links: exclusive creation, then the content.
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(lock)?;
            file.write_all(content.as_bytes())?;
            file.sync_all()
        }
        other => other,
    }
}

fn parse_lock(text: &str) -> (Option<u32>, String) {
    let mut pid = None;
    let mut host = String::new();
    for line in text.lines() {
        if let Some(v) = line.strip_prefix("pid=") {
            pid = v.trim().parse().ok();
        } else if let Some(v) = line.strip_prefix("host=") {
            host = v.trim().to_string();
        }
    }
    (pid, host)
}

fn lock_age_s(meta: &std::fs::Metadata) -> f64 {
    meta.modified()
        .ok()
        .and_then(|t| t.elapsed().ok())
        .map_or(0.0, |d| d.as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bcbench-lock-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn temporary_names_give_their_pid() {
        assert_eq!(temporary_pid(".runs.csv.123.tmp"), Some(123));
        assert_eq!(temporary_pid(".runs.mcap.77.4.tmp"), Some(77));
        assert_eq!(temporary_pid(".staging.9"), Some(9));
        assert_eq!(temporary_pid(".bcbench.lock.5.tmp"), Some(5));
        assert_eq!(temporary_pid("runs.csv"), None);
        assert_eq!(temporary_pid(".bcbench.lock"), None);
    }

    #[test]
    fn an_empty_lock_is_explained_and_a_symlinked_one_is_taken_over() {
        let dir = scratch("odd");
        let lock = dir.join(LOCK_FILE);
        // Empty and fresh: refused, saying why and when it is taken over; never "pid 0".
        std::fs::write(&lock, b"").unwrap();
        let e = DirLock::acquire(&dir).unwrap_err().to_string();
        assert!(
            e.contains("holds no pid") && e.contains("60 s") && !e.contains("pid 0"),
            "{e}"
        );
        // Empty and old: taken over.
        let old = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
        std::fs::File::options()
            .write(true)
            .open(&lock)
            .unwrap()
            .set_modified(old)
            .unwrap();
        let (held, warnings) = DirLock::acquire(&dir).unwrap();
        assert!(warnings[0].contains("without a pid"), "{warnings:?}");
        drop(held);
        // A dangling symbolic link: taken over at once, the link removed, not its target.
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.join("nowhere"), &lock).unwrap();
            let (held, warnings) = DirLock::acquire(&dir).unwrap();
            assert!(warnings[0].contains("symbolic link"), "{warnings:?}");
            drop(held);
            assert!(std::fs::symlink_metadata(&lock).is_err());
        }
        // A directory: refused, never removed.
        std::fs::create_dir(&lock).unwrap();
        let e = DirLock::acquire(&dir).unwrap_err().to_string();
        assert!(e.contains("is a directory, not a lock file"), "{e}");
        assert!(lock.is_dir());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

//! Bounded reading of the files the tool reads: manifests, shard descriptions, output-set
//! manifests, run logs and tables, reference and gates files.
//!
//! Every input goes through [`read_input`] (bytes) or [`read_text`] (UTF-8 text), which
//!
//! - refuse anything but a regular file before opening it (a directory, a FIFO, which would
//!   block the open, a character device such as `/dev/zero`, which never ends, a socket),
//!   naming what was found;
//! - refuse a file whose size is over the cap of its [`InputKind`] before reading it, and read
//!   at most cap + 1 bytes of one that grows or misreports its size (`/proc` files), so no
//!   input sizes an allocation beyond its cap;
//! - name the file, the cap and how to raise it (`--limit input-bytes=BYTES`, see
//!   [`crate::Limits`]) in every refusal.
//!
//! Caps are fixed per kind of file, never derived from the host's free memory, so the same
//! input is accepted or refused on every machine.

use std::io::Read as _;
use std::path::{Path, PathBuf};

/// A kind of input file and its default size cap.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputKind {
    /// What the file is, for messages (`manifest`, `run log`).
    pub what: &'static str,
    /// The largest size accepted, in bytes, unless [`crate::Limits::input_bytes`] overrides it.
    pub default_cap: u64,
}

impl InputKind {
    /// An experiment manifest (TOML): 16 MiB, far above any real experiment, and small
    /// enough to parse in well under a second.
    pub const MANIFEST: Self = Self {
        what: "manifest",
        default_cap: 16 << 20,
    };
    /// A shard's description (`shard.json`): it lists every case's id and cost, a few
    /// hundred bytes each; 256 MiB holds far more cases than the case cap allows.
    pub const SHARD_INFO: Self = Self {
        what: "shard description",
        default_cap: 256 << 20,
    };
    /// An output set's manifest (`outputs.json`): a few file names and digests.
    pub const OUTPUT_SET: Self = Self {
        what: "output-set manifest",
        default_cap: 1 << 20,
    };
    /// A run log (`runs.mcap`) with its point fields: 8 GiB.
    pub const RUN_LOG: Self = Self {
        what: "run log",
        default_cap: 8 << 30,
    };
    /// A run table (`runs.csv`, `runs.parquet`): 1 GiB.
    pub const RUN_TABLE: Self = Self {
        what: "run table",
        default_cap: 1 << 30,
    };
    /// A file of reference numbers (the paper's tables): 16 MiB.
    pub const REFERENCE: Self = Self {
        what: "reference file",
        default_cap: 16 << 20,
    };
    /// A file of gates (thresholds a comparison must meet): 1 MiB.
    pub const GATES: Self = Self {
        what: "gates file",
        default_cap: 1 << 20,
    };

    /// The cap in force: the `input-bytes` limit if it was set, else [`Self::default_cap`].
    pub fn cap(&self) -> u64 {
        crate::limits().input_bytes.unwrap_or(self.default_cap)
    }
}

/// An input file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file does not exist or cannot be opened or read.
    #[error("cannot read {what} {}: {source}", file.display())]
    Io {
        /// What the file should be.
        what: &'static str,
        /// The file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The path names something other than a regular file.
    #[error(
        "cannot read {what} {}: it is {found}, not a regular file; give a {what} file",
        file.display()
    )]
    NotAFile {
        /// What the file should be.
        what: &'static str,
        /// The path.
        file: PathBuf,
        /// What it is (`a directory`, `a FIFO (named pipe)`, ...).
        found: &'static str,
    },
    /// The file is over its size cap.
    #[error(
        "cannot read {what} {}: it is {} bytes, and a {what} is at most {cap} bytes ({}); if \
         the file is genuine, raise the limit with `--limit input-bytes=BYTES`",
        file.display(),
        size.map_or_else(|| format!("more than {cap}"), |s| s.to_string()),
        human_bytes(*cap)
    )]
    TooLarge {
        /// What the file should be.
        what: &'static str,
        /// The file.
        file: PathBuf,
        /// Its size, when the file system reports one over the cap.
        size: Option<u64>,
        /// The cap in force.
        cap: u64,
    },
    /// The file is not UTF-8 text.
    #[error("cannot read {what} {}: {reason}", file.display())]
    NotText {
        /// What the file should be.
        what: &'static str,
        /// The file.
        file: PathBuf,
        /// What was found instead (UTF-16, binary, an invalid byte at an offset).
        reason: String,
    },
}

/// `bytes` in the largest binary unit that keeps it at least 1 (`16 MiB`, `1.5 GiB`).
pub fn human_bytes(bytes: u64) -> String {
    const UNITS: [&str; 6] = ["bytes", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} bytes")
    } else if value.fract() == 0.0 {
        format!("{value:.0} {}", UNITS[unit])
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

/// What a non-regular file is.
fn file_type_name(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device (such as /dev/zero)";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// The bytes of the regular file `path`, at most the cap of `kind` (see the module doc).
pub fn read_input(path: &Path, kind: InputKind) -> Result<Vec<u8>, InputError> {
    let io = |source| InputError::Io {
        what: kind.what,
        file: path.to_path_buf(),
        source,
    };
    let not_a_file = |meta: &std::fs::Metadata| InputError::NotAFile {
        what: kind.what,
        file: path.to_path_buf(),
        found: file_type_name(meta),
    };
    let cap = kind.cap();
    let too_large = |size| InputError::TooLarge {
        what: kind.what,
        file: path.to_path_buf(),
        size,
        cap,
    };
    // Checked before the open: opening a FIFO blocks until a writer comes.
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(not_a_file(&meta));
    }
    if meta.len() > cap {
        return Err(too_large(Some(meta.len())));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    // Checked again on the open file, in case the path was replaced in between.
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(not_a_file(&meta));
    }
    let mut bytes = Vec::with_capacity(meta.len().min(cap) as usize + 1);
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > cap {
        return Err(too_large(None));
    }
    Ok(bytes)
}

/// The text of the regular file `path`, read by [`read_input`]; a file that is not UTF-8
/// (UTF-16, binary, Latin-1) is refused with what was found.
pub fn read_text(path: &Path, kind: InputKind) -> Result<String, InputError> {
    let bytes = read_input(path, kind)?;
    String::from_utf8(bytes).map_err(|e| {
        let b = e.as_bytes();
        let reason = if b.starts_with(&[0xff, 0xfe]) || b.starts_with(&[0xfe, 0xff]) {
            "it is UTF-16 text; save it as UTF-8".to_string()
        } else if b.contains(&0) {
            format!("it is a binary file, not {} text", kind.what)
        } else {
            format!(
                "it is not UTF-8 text (invalid byte at offset {}); save it as UTF-8",
                e.utf8_error().valid_up_to()
            )
        };
        InputError::NotText {
            what: kind.what,
            file: path.to_path_buf(),
            reason,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: InputKind = InputKind {
        what: "test file",
        default_cap: 10,
    };

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bcbench-input-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn reads_up_to_the_cap_and_refuses_past_it() {
        let dir = scratch("cap");
        let f = dir.join("f");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read_input(&f, SMALL).unwrap(), b"0123456789");
        std::fs::write(&f, b"0123456789a").unwrap();
        let e = read_input(&f, SMALL).unwrap_err().to_string();
        assert!(e.contains("it is 11 bytes"), "{e}");
        assert!(e.contains("at most 10 bytes"), "{e}");
        assert!(e.contains("--limit input-bytes="), "{e}");
        assert!(e.contains(&f.display().to_string()), "{e}");
    }

    #[test]
    fn refuses_directories_and_devices_without_reading() {
        let dir = scratch("types");
        let e = read_input(&dir, SMALL).unwrap_err().to_string();
        assert!(e.contains("it is a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_input(Path::new("/dev/zero"), InputKind::MANIFEST)
                .unwrap_err()
                .to_string();
            assert!(e.contains("a character device"), "{e}");
        }
        let e = read_input(&dir.join("missing"), SMALL)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("cannot read test file"), "{e}");
    }

    #[test]
    fn a_file_that_misreports_its_size_is_cut_at_the_cap() {
        // /proc files report size 0 and may be longer than the cap.
        let p = Path::new("/proc/self/maps");
        if p.exists() {
            let tiny = InputKind {
                what: "test file",
                default_cap: 1,
            };
            let e = read_input(p, tiny).unwrap_err().to_string();
            assert!(e.contains("more than 1 bytes"), "{e}");
        }
    }

    #[test]
    fn text_that_is_not_utf8_is_named() {
        let dir = scratch("text");
        let f = dir.join("f");
        std::fs::write(&f, [0xff, 0xfe, b'a', 0]).unwrap();
        assert!(
            read_text(&f, SMALL)
                .unwrap_err()
                .to_string()
                .contains("UTF-16")
        );
        std::fs::write(&f, [b'a', 0, 0x80]).unwrap();
        assert!(
            read_text(&f, SMALL)
                .unwrap_err()
                .to_string()
                .contains("binary")
        );
        std::fs::write(&f, b"caf\xe9").unwrap();
        assert!(
            read_text(&f, SMALL)
                .unwrap_err()
                .to_string()
                .contains("offset 3")
        );
    }

    #[test]
    fn sizes_are_shown_in_binary_units() {
        assert_eq!(human_bytes(16 << 20), "16 MiB");
        assert_eq!(human_bytes(1536 << 20), "1.5 GiB");
        assert_eq!(human_bytes(100), "100 bytes");
    }
}

//! Shared fixtures: registries, small manifests, scratch directories.

use std::path::{Path, PathBuf};

use bcbench_harness::{Manifest, Registry};

/// A fresh scratch directory under cargo's per-target temporary directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bcbench-it")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

/// Writes `bytes` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let file = dir.join(name);
    std::fs::write(&file, bytes).expect("scratch file");
    file
}

/// Every plugin the harness is built with.
pub fn registry() -> Registry {
    bcbench::registry().expect("the built-in registry is consistent")
}

/// Parses manifest text that must be valid.
pub fn manifest(text: &str, registry: &Registry) -> Manifest {
    match Manifest::parse(Path::new("test.toml"), text, registry) {
        Ok(m) => m,
        Err(e) => panic!("manifest should be valid, got: {e}"),
    }
}

/// A `[[problem]]` table; `shape` and `solution` are TOML values.
pub fn problem(name: &str, shape: &str, solution: &str, bc: &str) -> String {
    format!(
        "[[problem]]\nname = \"{name}\"\nshape = {shape}\nsolution = {solution}\nbc = \"{bc}\"\n"
    )
}

/// A whole manifest: the experiment `name`, its `problems` (from [`problem`]), `[particles]`
/// with `n` and the `particles_extra` lines, then `methods` (from [`methods`]).
pub fn manifest_text(
    name: &str,
    problems: &[String],
    n: &str,
    particles_extra: &str,
    methods: &str,
) -> String {
    format!(
        "[experiment]\nname = \"{name}\"\n\n{}\n[particles]\nn = {n}\n{particles_extra}\n\n{methods}\n",
        problems.join("\n")
    )
}

/// The box of the paper, Neumann, Taylor–Green, on coarse grids; `methods` is appended.
pub fn box_manifest(n: &str, particles_extra: &str, methods: &str) -> String {
    let shape = r#"{ kind = "rectangle", x0 = 0, y0 = 0, x1 = "2*pi", y1 = "2*pi" }"#;
    let problems = [problem("box", shape, "\"taylor-green\"", "neumann")];
    manifest_text("it", &problems, n, particles_extra, methods)
}

/// The names of the entries of `dir` that `keep` accepts, in directory order.
pub fn entries(dir: &Path, keep: impl Fn(&str) -> bool) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("directory reads")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| keep(n))
        .collect()
}

/// Runs `command`, asserts it exits with status 1, and returns its standard error.
pub fn fails(command: &mut std::process::Command) -> String {
    let out = command.output().expect("the command runs");
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// `[[method]]` tables for `(boundary, interior)` pairs.
pub fn methods(pairs: &[(&str, &str)]) -> String {
    pairs
        .iter()
        .map(|(b, i)| format!("[[method]]\nboundary = \"{b}\"\ninterior = \"{i}\"\n"))
        .collect::<Vec<_>>()
        .join("\n")
}

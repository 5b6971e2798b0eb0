//! The code version follows every source that can change a result, wherever its crate lives,
//! and nothing else.

use std::path::Path;

#[allow(dead_code)]
#[path = "../../src/sources.rs"]
mod sources;

use crate::common::scratch;

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// A root with a plugin outside its directory tree, a core reached through
/// `[workspace.dependencies]` and only through the plugin, and a crate it does not use.
fn tree(dir: &Path) {
    write(
        &dir.join("root/Cargo.toml"),
        "[workspace.dependencies]\ncore = { path = \"core\" }\n\n[package]\nname = \"root\"\n\n\
         [dependencies]\nplug = { path = \"../elsewhere/plug\" }\nserde = \"1\"\n",
    );
    write(&dir.join("root/src/main.rs"), "fn main() {}\n");
    write(&dir.join("root/Cargo.lock"), "# lock\n");
    write(
        &dir.join("elsewhere/plug/Cargo.toml"),
        "[package]\nname = \"plug\"\n[dependencies]\ncore = { path = \"../../root/core\" }\n",
    );
    write(&dir.join("elsewhere/plug/src/lib.rs"), "pub fn f() {}\n");
    write(
        &dir.join("elsewhere/plug/tests/t.rs"),
        "#[test] fn t() {}\n",
    );
    write(
        &dir.join("root/core/Cargo.toml"),
        "[package]\nname = \"core\"\n",
    );
    write(&dir.join("root/core/src/lib.rs"), "pub fn g() {}\n");
    write(&dir.join("root/unused/src/lib.rs"), "pub fn h() {}\n");
}

/// The edits, one file each, that must each change the code version.
const EDITS: [(&str, &str); 6] = [
    ("elsewhere/plug/src/lib.rs", "pub fn f2() {}\n"),
    ("elsewhere/plug/src/new.rs", "\n"),
    (
        "elsewhere/plug/Cargo.toml",
        "[package]\nname = \"plug\"\n[dependencies]\ncore = { path = \"../../root/core\" }\n# edited\n",
    ),
    ("root/core/src/lib.rs", "pub fn g2() {}\n"),
    ("root/src/main.rs", "fn main() { }\n"),
    ("root/Cargo.lock", "# lock 2\n"),
];

#[test]
fn a_plugin_source_change_changes_the_code_version() {
    let dir = scratch("code-version");
    tree(&dir);
    let root = dir.join("root");
    let v0 = sources::code_version(&root).unwrap();
    assert_eq!(v0.len(), 64);
    assert_eq!(sources::code_version(&root).unwrap(), v0, "deterministic");

    // Tests and unused crates are not part of it.
    write(
        &dir.join("elsewhere/plug/tests/t.rs"),
        "#[test] fn u() {}\n",
    );
    write(&dir.join("root/unused/src/lib.rs"), "pub fn k() {}\n");
    assert_eq!(sources::code_version(&root).unwrap(), v0);

    // A plugin outside the tree, its own dependency, the root and the lock file are.
    let mut seen = vec![v0];
    for (file, text) in EDITS {
        write(&dir.join(file), text);
        let v = sources::code_version(&root).unwrap();
        assert!(
            !seen.contains(&v),
            "editing {file} must change the code version"
        );
        seen.push(v);
    }

    // Moving the whole tree elsewhere keeps the version.
    let moved = scratch("code-version-moved");
    tree(&moved);
    for (file, text) in EDITS {
        write(&moved.join(file), text);
    }
    assert_eq!(
        &sources::code_version(&moved.join("root")).unwrap(),
        seen.last().unwrap()
    );
}

#[test]
fn the_binary_carries_the_version_of_this_tree() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    assert_eq!(sources::code_version(root).unwrap(), bcbench::CODE_VERSION);
    assert_eq!(
        bcbench::registry().unwrap().code_version(),
        bcbench::CODE_VERSION
    );
}

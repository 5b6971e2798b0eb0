//! The binary reports a bad manifest with its location and exits non-zero.

use std::process::Command;

use crate::common::{fails, scratch, write};

#[test]
fn bad_manifest_fails_with_a_located_message() {
    let dir = scratch("binary");
    let no_problem = "[experiment]\nname = \"x\"\n\n[particles]\nn = [11]\nnoise = -1\n";
    let file = write(&dir, "bad.toml", no_problem);
    let bin = || Command::new(env!("CARGO_BIN_EXE_bcbench"));
    let stderr = fails(
        bin()
            .args(["run", file.to_str().unwrap(), "--out"])
            .arg(dir.join("out")),
    );
    // The first problem in file order: [[problem]] is missing before [particles] is read.
    assert!(stderr.contains("bad.toml:"), "{stderr}");
    assert!(
        stderr.contains("`problem`") && stderr.contains("missing key"),
        "{stderr}"
    );
    assert!(
        !dir.join("out").exists(),
        "nothing is written for an invalid manifest"
    );

    std::fs::write(&file, "[experiment]\nname = \"x\"\n[[problem]]\nname = \"b\"\nshape = { kind = \"disc\", centre = [0, 0], radius = 1 }\n[particles]\nn = [11]\nnoise = -1\n[[method]]\nboundary = \"vpm\"\ninterior = \"mps\"\n").unwrap();
    let stderr = fails(bin().args(["run", file.to_str().unwrap()]));
    assert!(
        stderr.contains("bad.toml:8:9: `particles.noise`: noise must be >= 0"),
        "{stderr}"
    );
}

//! The binary reports a bad manifest with its location and exits non-zero.

use std::path::Path;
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
    // The plugin names are checked before any geometry (a misspelt name is reported without
    // waiting for a large polygon's validation), so the missing [[method]] comes first.
    assert!(stderr.contains("bad.toml:"), "{stderr}");
    assert!(
        stderr.contains("`method`") && stderr.contains("missing key"),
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

/// A claim missing from the reference files stops the report with its file, section and key,
/// rather than dropping the finding that needs it.
#[test]
fn a_missing_claim_fails_the_report_naming_it() {
    let dir = scratch("missing-claim");
    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference");
    let copy = dir.join("reference");
    std::fs::create_dir_all(&copy).unwrap();
    for file in ["table1.csv", "table1-summary.csv", "README.md"] {
        std::fs::copy(reference.join(file), copy.join(file)).unwrap();
    }
    let claims = std::fs::read_to_string(reference.join("claims.toml")).unwrap();
    let kept: Vec<&str> = claims
        .lines()
        .filter(|l| !l.starts_with("mps_vpm_l2_mean"))
        .collect();
    assert_eq!(kept.len() + 1, claims.lines().count(), "one line removed");
    write(&copy, "claims.toml", kept.join("\n"));
    std::fs::create_dir_all(dir.join("results")).unwrap();
    let report = |reference: &Path| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_bcbench"));
        c.arg("report")
            .arg("--results")
            .arg(dir.join("results"))
            .arg("--paper")
            .arg(dir.join("paper"))
            .arg("--reference")
            .arg(reference);
        c
    };
    let stderr = fails(&mut report(&copy));
    assert!(
        stderr.contains("claims.toml")
            && stderr.contains("`mps_vpm_l2_mean` of section [irregular] is missing")
            && stderr.contains("expected a number"),
        "{stderr}"
    );
    let ok = report(&reference).output().unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}

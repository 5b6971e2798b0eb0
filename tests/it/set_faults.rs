//! Fault tests of every command that writes a set (`run --shard`, `merge`, `export-vtk`,
//! `report`) with the real binary: killed (`kill -9`, through the `BCBENCH_FAULT_AT` hook) in
//! the middle of putting a set in place over an earlier one, and a full disk (the
//! `BCBENCH_FAULT_ENOSPC_AFTER` hook, and a real small tmpfs where the machine allows it).
//! After each, the earlier set is intact or visibly incomplete, never mixed, no staging is
//! left behind, and a rerun writes a whole set.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bcbench_harness::{FileSet, LOCK_FILE, OUTPUTS_FILE, VTK_SET_FILE, verify_output_set};

use crate::common::{entries, scratch, write};
use crate::faults::ok;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bcbench"))
}

/// VPM/MPS on the unit square at the grids `n`, as `dir/NAME.toml`.
pub fn tiny_manifest(dir: &Path, name: &str, n: &str) -> PathBuf {
    let text = format!(
        "[experiment]\nname = \"sets\"\n[[problem]]\nname = \"box\"\n\
         shape = {{ kind = \"rectangle\", x0 = 0, y0 = 0, x1 = 1, y1 = 1 }}\n\
         [particles]\nn = {n}\n[[method]]\nboundary = \"vpm\"\ninterior = \"mps\"\n"
    );
    write(dir, &format!("{name}.toml"), text)
}

/// Runs the binary with `args` and the environment `env`.
pub fn bcbench(args: &[&str], paths: &[&Path], env: &[(&str, &str)]) -> Output {
    let mut c = bin();
    c.args(args).args(paths);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("the binary runs")
}

/// Asserts failure and returns stderr.
fn failed(o: &Output) -> String {
    assert!(!o.status.success(), "it succeeded: {o:?}");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn staging_left(dir: &Path) -> Vec<String> {
    entries(dir, |n| n.starts_with(".staging") || n.ends_with(".tmp"))
}

/// A full disk after 2000 bytes of the command's output.
const ENOSPC: (&str, &str) = ("BCBENCH_FAULT_ENOSPC_AFTER", "2000");

/// Asserts the message of a full disk: an output file named, the cause said.
fn full_disk_message(stderr: &str) {
    assert!(
        stderr.contains("output file:") && stderr.contains("No space left on device"),
        "{stderr}"
    );
}

/// Every file a [`FileSet`] manifest lists is there with its SHA-256.
fn file_set(dir: &Path, manifest: &str) -> FileSet {
    let set: FileSet =
        serde_json::from_slice(&std::fs::read(dir.join(manifest)).expect("a set manifest"))
            .expect("a valid set manifest");
    for f in &set.files {
        let bytes = std::fs::read(dir.join(&f.file)).expect("a listed file");
        assert_eq!(bcbench_harness::sha256_hex(&bytes), f.sha256, "{}", f.file);
    }
    set
}

fn shard(manifest: &Path, k: &str, out: &Path, env: &[(&str, &str)]) -> Output {
    let m = manifest.to_str().unwrap();
    bcbench(
        &["run", m, "--no-cache", "--shard", k, "--out"],
        &[out],
        env,
    )
}

#[test]
fn a_shard_killed_or_out_of_space_over_an_earlier_one_is_never_merged_mixed() {
    let dir = scratch("sets-shard");
    let old = tiny_manifest(&dir, "old", "[7, 9]");
    let new = tiny_manifest(&dir, "new", "[7, 9, 11]");
    let out = dir.join("shard-1");
    ok(&shard(&old, "1/2", &out, &[]));
    let before = std::fs::read(out.join("shard.json")).unwrap();

    // Killed with every file staged: the earlier shard is intact.
    failed(&shard(&new, "1/2", &out, &[("BCBENCH_FAULT_AT", "staged")]));
    assert_eq!(std::fs::read(out.join("shard.json")).unwrap(), before);
    assert!(verify_output_set(&out).unwrap().is_some());

    // Out of space: said so, naming the file; nothing staged stays, the earlier shard holds.
    let stderr = failed(&shard(&new, "1/2", &out, &[ENOSPC]));
    full_disk_message(&stderr);
    assert!(staging_left(&out).is_empty(), "{:?}", staging_left(&out));
    assert_eq!(std::fs::read(out.join("shard.json")).unwrap(), before);

    // Killed after the first file is in place: the merge refuses the shard.
    failed(&shard(
        &new,
        "1/2",
        &out,
        &[("BCBENCH_FAULT_AT", "renamed")],
    ));
    let merged = dir.join("merged");
    let stderr = failed(&bcbench(
        &["merge", "--allow-missing"],
        &[&merged, &out],
        &[],
    ));
    assert!(
        stderr.contains("outputs.json") && stderr.contains("did not finish"),
        "{stderr}"
    );
    // The merge removed the killed shard's temporaries; the rerun takes over its dead lock
    // and completes the shard.
    let o = shard(&new, "1/2", &out, &[]);
    ok(&o);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("stale lock"), "{stderr}");
    ok(&bcbench(
        &["merge", "--allow-missing"],
        &[&merged, &out],
        &[],
    ));
    assert!(entries(&out, |n| n.starts_with('.')).is_empty());
}

#[test]
fn a_merge_killed_or_out_of_space_leaves_the_earlier_merge_whole() {
    let dir = scratch("sets-merge");
    let m = tiny_manifest(&dir, "m", "[7, 9]");
    let (a, b) = (dir.join("s1"), dir.join("s2"));
    ok(&shard(&m, "1/2", &a, &[]));
    ok(&shard(&m, "2/2", &b, &[]));
    let merged = dir.join("merged");
    ok(&bcbench(&["merge", "--allow-missing"], &[&merged, &a], &[]));
    let partial = verify_output_set(&merged).unwrap().unwrap();
    assert!(partial.partial.is_some());

    failed(&bcbench(
        &["merge"],
        &[&merged, &a, &b],
        &[("BCBENCH_FAULT_AT", "staged")],
    ));
    assert_eq!(verify_output_set(&merged).unwrap().unwrap(), partial);
    let stderr = failed(&bcbench(&["merge"], &[&merged, &a, &b], &[ENOSPC]));
    full_disk_message(&stderr);
    assert!(staging_left(&merged).is_empty());
    assert_eq!(verify_output_set(&merged).unwrap().unwrap(), partial);

    ok(&bcbench(&["merge"], &[&merged, &a, &b], &[]));
    let whole = verify_output_set(&merged).unwrap().unwrap();
    assert!(whole.partial.is_none());
    assert!(whole.files.iter().take(3).all(|f| f.rows == 2));
    assert!(!merged.join(LOCK_FILE).exists());
}

#[test]
fn an_export_killed_or_out_of_space_never_leaves_a_pvd_over_mixed_pieces() {
    let dir = scratch("sets-vtk");
    let big = tiny_manifest(&dir, "big", "[7, 9, 11]");
    let small = tiny_manifest(&dir, "small", "[7]");
    let (rb, rs) = (dir.join("big"), dir.join("small"));
    ok(&bcbench(
        &["run", big.to_str().unwrap(), "--no-cache", "--out"],
        &[&rb],
        &[],
    ));
    ok(&bcbench(
        &["run", small.to_str().unwrap(), "--no-cache", "--out"],
        &[&rs],
        &[],
    ));
    let vtk = dir.join("vtk");
    let export = |log: &Path, env: &[(&str, &str)]| {
        bcbench(
            &["export-vtk"],
            &[&log.join("runs.mcap"), Path::new("--out"), &vtk],
            env,
        )
    };
    ok(&export(&rb, &[]));
    let pvd = std::fs::read(vtk.join("runs.pvd")).unwrap();
    assert_eq!(file_set(&vtk, VTK_SET_FILE).files.len(), 4);

    // Killed before anything is replaced: the earlier export is whole.
    failed(&export(&rs, &[("BCBENCH_FAULT_AT", "staged")]));
    assert_eq!(std::fs::read(vtk.join("runs.pvd")).unwrap(), pvd);
    file_set(&vtk, VTK_SET_FILE);
    // Out of space: said so; the earlier export is whole, no staging stays.
    full_disk_message(&failed(&export(&rs, &[ENOSPC])));
    assert_eq!(std::fs::read(vtk.join("runs.pvd")).unwrap(), pvd);
    assert!(staging_left(&vtk).is_empty());
    // Killed with a new piece in place: no runs.pvd points at the mix.
    failed(&export(&rs, &[("BCBENCH_FAULT_AT", "renamed")]));
    assert!(!vtk.join("runs.pvd").exists() && !vtk.join(VTK_SET_FILE).exists());

    // The rerun of the smaller log: one piece, the stale ones of the larger export gone.
    ok(&export(&rs, &[]));
    let set = file_set(&vtk, VTK_SET_FILE);
    let names: Vec<&str> = set.files.iter().map(|f| f.file.as_str()).collect();
    assert_eq!(names, ["run-0000.vtp", "runs.pvd"]);
    let mut pieces = entries(&vtk, |n| n.ends_with(".vtp"));
    pieces.sort();
    assert_eq!(pieces, ["run-0000.vtp"]);
}

/// The report's options over an empty results directory (every section "not run").
fn report(results: &Path, paper: &Path, env: &[(&str, &str)]) -> Output {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let experiments = root.join("tests/data/tiny");
    let reference = root.join("reference");
    let args = ["report", "--experiments"];
    let mut c = bin();
    c.args(args)
        .arg(&experiments)
        .arg("--reference")
        .arg(&reference)
        .arg("--results")
        .arg(results)
        .arg("--paper")
        .arg(paper);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("the binary runs")
}

#[test]
fn a_report_killed_or_out_of_space_never_leaves_a_mixed_paper_directory() {
    let dir = scratch("sets-report");
    let results = dir.join("results");
    std::fs::create_dir_all(&results).unwrap();
    let paper = dir.join("paper");
    // A file of the paper directory that the report does not write stays.
    write(&dir, "paper-notes.md", "mine");
    std::fs::create_dir_all(&paper).unwrap();
    std::fs::copy(dir.join("paper-notes.md"), paper.join("PERFORMANCE.md")).unwrap();
    ok(&report(&results, &paper, &[]));
    let set = file_set(&paper, bcbench_harness::REPORT_SET_FILE);
    assert_eq!(set.files.last().unwrap().file, "REPRODUCTION.md");
    let text = std::fs::read(paper.join("REPRODUCTION.md")).unwrap();

    failed(&report(&results, &paper, &[("BCBENCH_FAULT_AT", "staged")]));
    assert_eq!(std::fs::read(paper.join("REPRODUCTION.md")).unwrap(), text);
    file_set(&paper, bcbench_harness::REPORT_SET_FILE);
    full_disk_message(&failed(&report(&results, &paper, &[ENOSPC])));
    assert!(staging_left(&paper).is_empty());
    file_set(&paper, bcbench_harness::REPORT_SET_FILE);
    // Killed with the first file in place: no REPRODUCTION.md over a mix, no set manifest.
    failed(&report(
        &results,
        &paper,
        &[("BCBENCH_FAULT_AT", "renamed")],
    ));
    assert!(!paper.join("REPRODUCTION.md").exists());
    assert!(!paper.join(bcbench_harness::REPORT_SET_FILE).exists());
    ok(&report(&results, &paper, &[]));
    let names = |s: &FileSet| s.files.iter().map(|f| f.file.clone()).collect::<Vec<_>>();
    assert_eq!(
        names(&file_set(&paper, bcbench_harness::REPORT_SET_FILE)),
        names(&set)
    );
    assert_eq!(std::fs::read(paper.join("REPRODUCTION.md")).unwrap(), text);
    assert_eq!(
        std::fs::read(paper.join("PERFORMANCE.md")).unwrap(),
        b"mine"
    );
    assert!(entries(&paper, |n| n.starts_with('.')).is_empty());

    // A file as the paper directory is refused before the report is built.
    let file = write(&dir, "not-a-dir", "x");
    let stderr = failed(&report(&results, &file, &[]));
    assert!(stderr.contains("it is a file, not a directory"), "{stderr}");
}

/// Mounts a tmpfs of `size` at `dir`; false (with a message) where the machine does not allow
/// it (not root, no mount command, a container without the capability).
fn mount_tmpfs(dir: &Path, size: &str) -> bool {
    std::fs::create_dir_all(dir).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
        .arg(dir)
        .output()
        .is_ok_and(|o| o.status.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN)");
    }
    mounted
}

#[test]
fn a_real_full_disk_says_which_file_and_leaves_no_staging() {
    let dir = scratch("sets-tmpfs");
    let disk = dir.join("disk");
    if !mount_tmpfs(&disk, "64k") {
        return;
    }
    let m = tiny_manifest(&dir, "m", "[7, 9, 11, 13, 15, 17, 19, 21]");
    let out = disk.join("out");
    let o = bcbench(
        &["run", m.to_str().unwrap(), "--no-cache", "--out"],
        &[&out],
        &[],
    );
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let listing = staging_left(&out);
    let set_written = out.join(OUTPUTS_FILE).exists();
    let _ = Command::new("umount").arg(&disk).status();
    assert!(
        !o.status.success(),
        "the set fitted in 64 KiB: make it larger"
    );
    assert!(stderr.contains("output file:"), "{stderr}");
    assert!(listing.is_empty(), "{listing:?}");
    assert!(!set_written);
}

#[test]
fn export_refuses_a_mixed_set_and_a_file_that_is_not_mcap() {
    let dir = scratch("sets-vtk-inputs");
    let m = tiny_manifest(&dir, "m", "[7]");
    let run = dir.join("run");
    ok(&bcbench(
        &["run", m.to_str().unwrap(), "--no-cache", "--out"],
        &[&run],
        &[],
    ));
    let vtk = dir.join("vtk");
    // runs.csv of another run beside the log: the set is mixed.
    std::fs::write(run.join("runs.csv"), b"other").unwrap();
    let o = bcbench(
        &["export-vtk"],
        &[&run.join("runs.mcap"), Path::new("--out"), &vtk],
        &[],
    );
    let stderr = failed(&o);
    assert!(
        stderr.contains("runs.csv") && stderr.contains("does not match"),
        "{stderr}"
    );
    assert!(!vtk.join("runs.pvd").exists());
    // A CSV given as the log.
    let csv = write(&dir, "table.csv", "a,b\n1,2\n");
    let stderr = failed(&bcbench(
        &["export-vtk"],
        &[&csv, Path::new("--out"), &vtk],
        &[],
    ));
    assert!(
        stderr.contains("not an MCAP file") && stderr.contains("table.csv"),
        "{stderr}"
    );
    assert!(!stderr.contains("middle of a record"), "{stderr}");
    // A device that never ends is refused before it is read.
    #[cfg(unix)]
    {
        let zero = dir.join("zero.mcap");
        std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
        let stderr = failed(&bcbench(
            &["export-vtk"],
            &[&zero, Path::new("--out"), &vtk],
            &[],
        ));
        assert!(stderr.contains("not a regular file"), "{stderr}");
    }
}

#[test]
fn labels_with_nul_or_newline_give_a_valid_pvd() {
    let dir = scratch("sets-vtk-label");
    let registry = crate::common::registry();
    let m = tiny_manifest(&dir, "m", "[7]");
    let manifest = bcbench_harness::Manifest::load(&m, &registry).unwrap();
    let options = bcbench_harness::RunOptions {
        keep_fields: true,
        ..Default::default()
    };
    let mut runs = bcbench_harness::run_cases(&manifest.cases(), &registry, &options);
    runs[0].0.label = "evil\nlabel\0with <nul> & \"quotes\"\r".into();
    let log = dir.join("lone.mcap");
    bcbench_harness::write_log(&log, &runs, registry.code_version()).unwrap();
    let vtk = dir.join("vtk");
    bcbench_harness::export_vtk(&log, &vtk).unwrap();
    let pvd = std::fs::read_to_string(vtk.join("runs.pvd")).unwrap();
    // No character XML 1.0 forbids, and the data set stays one element on one line.
    assert!(
        pvd.chars().all(|c| c == '\n' || c >= ' '),
        "a raw control character: {pvd:?}"
    );
    let line = pvd.lines().find(|l| l.starts_with("<DataSet")).unwrap();
    assert!(line.ends_with("/>"), "{line}");
    assert!(
        line.contains("evil&#10;label\\u{0000}with &lt;nul&gt; &amp; &quot;quotes&quot;&#13;"),
        "{line}"
    );
    assert_eq!(pvd.matches('<').count(), pvd.matches('>').count());
}

#[test]
fn an_unwritable_export_matrix_directory_is_refused_before_any_case() {
    let dir = scratch("sets-export-matrix");
    let m = tiny_manifest(&dir, "m", "[7, 9]");
    let out = dir.join("out");
    // /proc/self: an existing directory nobody can create files in (root neither).
    let unwritable = Path::new("/proc/self");
    if !unwritable.is_dir() {
        eprintln!("skipped: no /proc on this system");
        return;
    }
    let o = bcbench(
        &["run", m.to_str().unwrap(), "--no-cache", "--export-matrix"],
        &[unwritable, Path::new("--out"), &out],
        &[],
    );
    let stderr = failed(&o);
    assert!(
        stderr.contains("/proc/self") && stderr.contains("--export-matrix"),
        "{stderr}"
    );
    assert!(!out.join(OUTPUTS_FILE).exists(), "no case was run");
}

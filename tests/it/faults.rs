//! Fault tests of the real binary: `kill -9` during the compute and during the final writes,
//! SIGINT, and two runs on one output directory. After each, a rerun loses nothing (finished
//! cases come from the cache) and the output set is never mixed.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use bcbench_harness::{LOCK_FILE, OUTPUTS_FILE, read_runs, verify_output_set};

use crate::common::{entries, fails, scratch, write};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bcbench"))
}

/// `name` in `dir`: VPM/MPS on the unit square, with `particles` as its `[particles]` table.
fn square_manifest(dir: &Path, name: &str, particles: &str) -> PathBuf {
    let text = format!(
        "[experiment]\nname = \"faults\"\n[[problem]]\nname = \"box\"\n\
         shape = {{ kind = \"rectangle\", x0 = 0, y0 = 0, x1 = 1, y1 = 1 }}\n\
         [particles]\n{particles}\n[[method]]\nboundary = \"vpm\"\ninterior = \"mps\"\n"
    );
    write(dir, name, text)
}

/// Many small cases (perturbed layouts), so that a run lasts long enough to be interrupted.
fn long_manifest(dir: &Path, seeds: u32) -> PathBuf {
    let particles = format!("n = [25]\nnoise = 0.1\nseeds = {{ count = {seeds} }}");
    square_manifest(dir, "long.toml", &particles)
}

fn small_manifest(dir: &Path, n: &str) -> PathBuf {
    square_manifest(dir, &format!("small-{}.toml", n.len()), &format!("n = {n}"))
}

fn spawn_run(manifest: &Path, out: &Path, extra: &[&str]) -> Child {
    bin()
        .args(["run", manifest.to_str().unwrap(), "--threads", "1", "--out"])
        .arg(out)
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts")
}

fn run(manifest: &Path, out: &Path, env: &[(&str, &str)]) -> Output {
    let mut c = bin();
    c.args(["run", manifest.to_str().unwrap(), "--out"])
        .arg(out);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("the binary runs")
}

fn cache_entries(cache: &Path) -> usize {
    let Ok(shards) = std::fs::read_dir(cache) else {
        return 0;
    };
    shards
        .flatten()
        .filter_map(|s| std::fs::read_dir(s.path()).ok())
        .flat_map(|d| d.flatten())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".mcap"))
        .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
        .count()
}

/// Waits until `done()` or the time runs out; true if it became done.
fn wait_for(limit: Duration, mut done: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    done()
}

/// `N computed, M from the cache` of a run's stdout.
fn counts(stdout: &str) -> (usize, usize) {
    let line = stdout
        .lines()
        .find(|l| l.contains("from the cache"))
        .unwrap_or_else(|| panic!("no cache line in {stdout}"));
    let nums: Vec<usize> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    (nums[0], nums[1])
}

/// Asserts that the command succeeded and returns its standard output.
pub fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "exit {:?}\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Starts a run of `seeds` cases under `name`, hands it to `stop` (with the output directory)
/// once `finished` cases are cached, then reruns: every case is there, each case stored before
/// the rerun is a cache hit, the set is whole and the lock is released.
fn stopped_then_rerun(name: &str, seeds: u32, finished: usize, stop: impl FnOnce(Child, &Path)) {
    let dir = scratch(name);
    let manifest = long_manifest(&dir, seeds);
    let out = dir.join("results").join("faults");
    let cache = dir.join("results").join("cache");
    let child = spawn_run(&manifest, &out, &[]);
    assert!(
        wait_for(Duration::from_secs(60), || cache_entries(&cache)
            >= finished),
        "no case finished"
    );
    stop(child, &out);
    let stored = cache_entries(&cache);
    assert!(
        stored < seeds as usize,
        "the run finished before it was stopped"
    );
    let text = ok(&run(&manifest, &out, &[]));
    let (computed, hits) = counts(&text);
    assert_eq!(computed + hits, seeds as usize);
    assert!(
        hits >= stored,
        "{hits} hits, {stored} stored before the stop"
    );
    let set = verify_output_set(&out).unwrap().expect("a set");
    assert!(set.files.iter().all(|f| f.rows == seeds as usize));
    assert!(!out.join(LOCK_FILE).exists(), "the lock is released");
}

#[test]
fn kill_9_during_the_compute_loses_no_finished_case() {
    stopped_then_rerun("fault-compute", 60, 3, |mut child, out| {
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        // Nothing was written under the final names.
        assert!(!out.join(OUTPUTS_FILE).exists());
    });
}

#[test]
fn a_crash_during_the_writes_never_leaves_a_mixed_set() {
    let dir = scratch("fault-writes");
    let old = small_manifest(&dir, "[7]");
    let new = small_manifest(&dir, "[7, 9]");
    let out = dir.join("results").join("faults");
    ok(&run(&old, &out, &[]));
    let before = std::fs::read(out.join("runs.csv")).unwrap();

    // Killed with every new file staged: the old set is intact and consistent.
    let o = run(&new, &out, &[("BCBENCH_FAULT_AT", "staged")]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read(out.join("runs.csv")).unwrap(), before);
    let set = verify_output_set(&out).unwrap().unwrap();
    assert!(set.files.iter().all(|f| f.rows == 1));

    // Killed after the first rename: a new csv beside an old log. No outputs.json, so
    // readers refuse the set.
    let o = run(&new, &out, &[("BCBENCH_FAULT_AT", "renamed")]);
    assert!(!o.status.success());
    assert_ne!(std::fs::read(out.join("runs.csv")).unwrap(), before);
    let e = verify_output_set(&out).unwrap_err().to_string();
    assert!(e.contains("did not finish"), "{e}");
    let stderr = fails(bin().arg("inspect").arg(out.join("runs.mcap")));
    assert!(
        stderr.contains("input file:") && stderr.contains("outputs.json"),
        "{stderr}"
    );

    // The rerun cleans the temporaries and the stale lock of the killed runs and writes a
    // whole new set; both cases come from the cache.
    let o = run(&new, &out, &[]);
    let text = ok(&o);
    assert_eq!(counts(&text), (0, 2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("stale lock"), "{stderr}");
    assert!(stderr.contains("temporary"), "{stderr}");
    let set = verify_output_set(&out).unwrap().unwrap();
    assert!(set.files.iter().all(|f| f.rows == 2));
    assert_eq!(read_runs(&out.join("runs.parquet")).unwrap().len(), 2);
    let leftovers = entries(&out, |n| n.starts_with('.'));
    assert!(leftovers.is_empty(), "{leftovers:?}");

    // A first run killed after its first rename: a csv and no log. The report and inspect
    // say the set is incomplete.
    let first = dir.join("results").join("fresh");
    let o = run(&new, &first, &[("BCBENCH_FAULT_AT", "renamed")]);
    assert!(!o.status.success());
    assert!(first.join("runs.csv").exists() && !first.join("runs.mcap").exists());
    let e = verify_output_set(&first).unwrap_err().to_string();
    assert!(e.contains("runs.csv"), "{e}");
}

#[test]
fn sigint_then_a_rerun_resumes() {
    stopped_then_rerun("fault-sigint", 40, 2, |mut child, out| {
        let status = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "interrupted");
        assert!(!out.join(LOCK_FILE).exists(), "Ctrl-C releases the lock");
    });
}

#[test]
fn a_second_run_on_the_same_out_is_refused_naming_the_holder() {
    let dir = scratch("fault-concurrent");
    let manifest = long_manifest(&dir, 200);
    let out = dir.join("results").join("faults");
    let mut first = spawn_run(&manifest, &out, &["--no-cache"]);
    assert!(wait_for(Duration::from_secs(30), || out
        .join(LOCK_FILE)
        .exists()));
    let o = run(&manifest, &out, &[]);
    let still_running = first.try_wait().unwrap().is_none();
    first.kill().unwrap();
    first.wait().unwrap();
    assert!(still_running, "the first run ended too soon for the test");
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("in use by another run") && stderr.contains(&format!("pid {}", first.id())),
        "{stderr}"
    );
    // The refused run computed nothing.
    assert_eq!(cache_entries(&dir.join("results").join("cache")), 0);
}

//! The catalogue of bad (and some good) inputs, `tests/bad_inputs/cases.toml`: each case runs
//! the real binary on one input file with a time limit (5 s) and a memory limit (1 GB of
//! address space), and checks its exit code and message fragments.
//!
//! A case is `[[case]]` with `name`, the input (`file`, in `tests/bad_inputs/`, or `generate`,
//! made at test time: large or binary inputs are never committed), optional `args` (default
//! `run {input} --out {out} --no-cache`), the expected `exit` code, and fragments that must
//! appear in `stderr` / `stdout`. A case with `pending = "why"` documents a fix that is not
//! in this tree yet: it runs, and is reported, but does not fail the test.

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde::Deserialize;

use crate::common::{scratch, write};

/// Per-case wall-clock limit.
const TIME_LIMIT: Duration = Duration::from_secs(5);
/// Per-case address-space limit, in KiB (1 GB).
const MEMORY_LIMIT_KIB: u64 = 1 << 20;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Catalogue {
    case: Vec<Case>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    #[serde(default)]
    file: Option<String>,
    #[serde(default)]
    generate: Option<String>,
    #[serde(default)]
    args: Option<Vec<String>>,
    exit: i32,
    #[serde(default)]
    stderr: Vec<String>,
    #[serde(default)]
    stdout: Vec<String>,
    #[serde(default)]
    pending: Option<String>,
}

fn catalogue_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_bcbench")
}

/// The outcome of one run of the binary.
struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    elapsed: Duration,
    timed_out: bool,
}

/// Runs the binary with `args` in `cwd` under the time and memory limits.
fn run_limited(args: &[String], cwd: &Path) -> Outcome {
    let script = format!("ulimit -v {MEMORY_LIMIT_KIB} 2>/dev/null; exec \"$0\" \"$@\"");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(bin())
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let reader_out = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out.read_to_end(&mut s);
        s
    });
    let reader_err = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err.read_to_end(&mut s);
        s
    });
    let start = Instant::now();
    let mut timed_out = false;
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > TIME_LIMIT {
            timed_out = true;
            let _ = child.kill();
            break child.wait().expect("wait after kill");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let elapsed = start.elapsed();
    let text = |v: Vec<u8>| String::from_utf8_lossy(&v).into_owned();
    Outcome {
        code: status.code(),
        stdout: text(reader_out.join().unwrap_or_default()),
        stderr: text(reader_err.join().unwrap_or_default()),
        elapsed,
        timed_out,
    }
}

const SMALL: &str = "[experiment]\nname = \"cat\"\n[[problem]]\nname = \"box\"\nshape = { kind = \"rectangle\", x0 = 0, y0 = 0, x1 = 1, y1 = 1 }\n[particles]\nn = [7]\n[[method]]\nboundary = \"vpm\"\ninterior = \"mps\"\n";

/// Runs the small manifest into `work/set` and returns the set's directory.
fn small_set(work: &Path) -> PathBuf {
    let manifest = work.join("small.toml");
    std::fs::write(&manifest, SMALL).unwrap();
    let set = work.join("set");
    let out = Command::new(bin())
        .args(["run", manifest.to_str().unwrap(), "--no-cache", "--out"])
        .arg(&set)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    set
}

/// The small manifest after `mib` MiB of comment lines.
fn after_comments(mib: usize) -> Vec<u8> {
    let line = format!("# {}\n", "x".repeat(1021));
    let mut text = line.repeat(mib << 10);
    text.push_str(SMALL);
    text.into_bytes()
}

/// The small manifest with `solution = { expression = "expr" }` on its problem.
fn with_solution(expr: &str) -> Vec<u8> {
    SMALL
        .replace(
            "[particles]",
            &format!("solution = {{ expression = \"{expr}\" }}\n[particles]"),
        )
        .into_bytes()
}

/// A manifest whose one problem is a star-shaped polygon of `vertices` vertices.
fn polygon(vertices: usize, boundary: &str) -> Vec<u8> {
    let points: Vec<String> = (0..vertices)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / vertices as f64;
            let r = 1.0 + 0.1 * (7.0 * t).cos();
            format!("[{:.15}, {:.15}]", r * t.cos(), r * t.sin())
        })
        .collect();
    format!(
        "[experiment]\nname = \"poly\"\n[[problem]]\nname = \"p\"\n\
         shape = {{ kind = \"polygon\", vertices = [{}] }}\n[particles]\nn = [9]\n\
         [[method]]\nboundary = \"{boundary}\"\ninterior = \"mps\"\n",
        points.join(", ")
    )
    .into_bytes()
}

/// Makes the input of a `generate` case in `work`; returns the path to pass as `{input}`.
fn generate(kind: &str, work: &Path) -> PathBuf {
    match kind {
        "directory" => {
            let d = work.join("a-directory.toml");
            std::fs::create_dir_all(&d).unwrap();
            d
        }
        "missing" => work.join("no-such-file.toml"),
        "fifo" => {
            let f = work.join("fifo.toml");
            let made = Command::new("mkfifo")
                .arg(&f)
                .status()
                .expect("mkfifo runs");
            assert!(made.success(), "mkfifo {}", f.display());
            f
        }
        "binary" => {
            let bytes: Vec<u8> = (0..4096u32)
                .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
                .collect();
            write(work, "binary.toml", &bytes)
        }
        "utf16" => {
            let mut bytes = vec![0xff, 0xfe];
            for u in SMALL.encode_utf16() {
                bytes.extend_from_slice(&u.to_le_bytes());
            }
            write(work, "utf16.toml", &bytes)
        }
        "latin1" => {
            let mut bytes = SMALL.as_bytes().to_vec();
            bytes.extend_from_slice(b"# caf\xe9\n");
            write(work, "latin1.toml", &bytes)
        }
        // 20 MiB of comments before a valid manifest: over the 16 MiB cap.
        "huge" => write(work, "huge.toml", after_comments(20)),
        // 8 MiB of comments: under the cap, parsed quickly.
        "big-but-allowed" => write(work, "big.toml", after_comments(8)),
        "long-expression" => {
            let expr = vec!["x"; 200_000].join("+");
            write(work, "long-expression.toml", with_solution(&expr))
        }
        "deep-nesting" => {
            let expr = format!("{}x{}", "(".repeat(50_000), ")".repeat(50_000));
            write(work, "deep.toml", with_solution(&expr))
        }
        // A wobbly polygon of 10^4 (or 10^5) vertices with a misspelt boundary plugin.
        "polygon-10k-misspelt" => write(work, "p.toml", polygon(10_000, "vmp")),
        "polygon-100k-misspelt" => write(work, "p.toml", polygon(100_000, "vmp")),
        "polygon-10k" => write(work, "p.toml", polygon(10_000, "vpm")),
        "polygon-100k" => write(work, "p.toml", polygon(100_000, "vpm")),
        "run-log" => small_set(work).join("runs.mcap"),
        "flipped-log" => {
            let set = small_set(work);
            let log = set.join("runs.mcap");
            let mut bytes = std::fs::read(&log).unwrap();
            let mid = bytes.len() / 2;
            bytes[mid] ^= 0x04;
            std::fs::write(&log, bytes).unwrap();
            // A lone log: only the CRCs can tell.
            for f in ["runs.csv", "runs.parquet", "outputs.json"] {
                std::fs::remove_file(set.join(f)).unwrap();
            }
            log
        }
        "mixed-set" => {
            let set = small_set(work);
            std::fs::write(set.join("runs.csv"), "from another run\n").unwrap();
            set.join("runs.mcap")
        }
        "unfinished-set" => {
            let set = small_set(work);
            std::fs::remove_file(set.join("outputs.json")).unwrap();
            set.join("runs.mcap")
        }
        "text-as-log" => write(work, "runs.mcap", b"not an MCAP file\n"),
        "foreign-results" => {
            // Another experiment's set filed under a paper experiment's name.
            let manifest = work.join("small.toml");
            std::fs::write(&manifest, SMALL).unwrap();
            let out = Command::new(bin())
                .args(["run", manifest.to_str().unwrap(), "--no-cache", "--out"])
                .arg(work.join("results").join("convergence"))
                .output()
                .unwrap();
            assert!(out.status.success());
            work.join("results")
        }
        "out-is-file" => {
            let f = work.join("out-file");
            std::fs::write(&f, "x").unwrap();
            std::fs::write(work.join("small.toml"), SMALL).unwrap();
            f
        }
        "out-parent-is-file" => {
            let f = work.join("parent-file");
            std::fs::write(&f, "x").unwrap();
            std::fs::write(work.join("small.toml"), SMALL).unwrap();
            f.join("out")
        }
        "locked-out" => {
            let d = work.join("locked");
            std::fs::create_dir_all(&d).unwrap();
            // Held by this (live) test process.
            std::fs::write(
                d.join(".bcbench.lock"),
                format!("pid={}\nhost={}\n", std::process::id(), host()),
            )
            .unwrap();
            std::fs::write(work.join("small.toml"), SMALL).unwrap();
            d
        }
        "stale-lock" => {
            let d = work.join("stale");
            std::fs::create_dir_all(&d).unwrap();
            std::fs::write(
                d.join(".bcbench.lock"),
                format!("pid={}\nhost={}\n", 4_194_304 + 99, host()),
            )
            .unwrap();
            std::fs::write(work.join("small.toml"), SMALL).unwrap();
            d
        }
        "empty-cache" => {
            let d = work.join("cache");
            std::fs::create_dir_all(&d).unwrap();
            d
        }
        other => panic!("unknown generator `{other}` in cases.toml"),
    }
}

fn host() -> String {
    bcbench_harness::host_name()
}

fn check(case: &Case, work: &Path) -> Result<Duration, String> {
    let input = match (&case.file, &case.generate) {
        (Some(f), None) => catalogue_dir().join(f),
        (None, Some(g)) => generate(g, work),
        (None, None) => PathBuf::new(),
        (Some(_), Some(_)) => return Err("give `file` or `generate`, not both".into()),
    };
    if case.file.is_some() && !input.is_file() {
        return Err(format!("{} is missing", input.display()));
    }
    let out = work.join("out");
    let default = ["run", "{input}", "--out", "{out}", "--no-cache"];
    let args: Vec<String> = case
        .args
        .clone()
        .unwrap_or_else(|| default.iter().map(|s| s.to_string()).collect())
        .iter()
        .map(|a| {
            a.replace("{input}", &input.display().to_string())
                .replace("{out}", &out.display().to_string())
                .replace("{work}", &work.display().to_string())
                .replace("{root}", env!("CARGO_MANIFEST_DIR"))
        })
        .collect();
    let o = run_limited(&args, work);
    let show = || {
        format!(
            "exit {:?} in {:.2} s\n--- stderr\n{}\n--- stdout\n{}",
            o.code,
            o.elapsed.as_secs_f64(),
            o.stderr.trim_end(),
            o.stdout.chars().take(2000).collect::<String>()
        )
    };
    if o.timed_out {
        return Err(format!("did not finish within {TIME_LIMIT:?}; {}", show()));
    }
    if o.stderr.contains("panicked") {
        return Err(format!("panicked; {}", show()));
    }
    if o.code != Some(case.exit) {
        return Err(format!("expected exit {}; {}", case.exit, show()));
    }
    for f in &case.stderr {
        if !o.stderr.contains(f.as_str()) {
            return Err(format!("stderr lacks `{f}`; {}", show()));
        }
    }
    for f in &case.stdout {
        if !o.stdout.contains(f.as_str()) {
            return Err(format!("stdout lacks `{f}`; {}", show()));
        }
    }
    Ok(o.elapsed)
}

#[test]
fn catalogue_of_bad_inputs() {
    let text = std::fs::read_to_string(catalogue_dir().join("cases.toml")).unwrap();
    let catalogue: Catalogue = toml::from_str(&text).expect("cases.toml is valid");
    assert!(
        catalogue.case.len() >= 60,
        "{} cases in the catalogue",
        catalogue.case.len()
    );
    let mut names = std::collections::BTreeSet::new();
    for c in &catalogue.case {
        assert!(names.insert(c.name.clone()), "case `{}` twice", c.name);
    }
    // Every committed input is in the index.
    for entry in std::fs::read_dir(catalogue_dir()).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if name != "cases.toml" && name != "README.md" {
            assert!(
                catalogue
                    .case
                    .iter()
                    .any(|c| c.file.as_deref() == Some(&name)),
                "{name} is not in cases.toml"
            );
        }
    }
    let root = scratch("bad-inputs");
    let mut failures = Vec::new();
    let mut pending_failing = Vec::new();
    let mut pending_passing = Vec::new();
    let mut slowest = (Duration::ZERO, String::new());
    for case in &catalogue.case {
        let work = root.join(&case.name);
        std::fs::create_dir_all(&work).unwrap();
        match (check(case, &work), &case.pending) {
            (Ok(t), None) => {
                if t > slowest.0 {
                    slowest = (t, case.name.clone());
                }
            }
            (Ok(_), Some(_)) => pending_passing.push(case.name.clone()),
            (Err(e), None) => failures.push(format!("case `{}`: {e}", case.name)),
            (Err(e), Some(why)) => pending_failing.push(format!(
                "{} ({why}): {}",
                case.name,
                e.lines().next().unwrap_or("")
            )),
        }
    }
    eprintln!(
        "catalogue: {} cases, slowest {} ({:.2} s)",
        catalogue.case.len(),
        slowest.1,
        slowest.0.as_secs_f64()
    );
    for p in &pending_failing {
        eprintln!("pending, not fixed in this tree yet: {p}");
    }
    for p in &pending_passing {
        eprintln!("pending case now passes, remove its `pending`: {p}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

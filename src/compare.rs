//! `bcbench compare BASE NEW`: the arguments, and printing what the harness's comparison
//! engine ([`bcbench_harness::compare`](mod@bcbench_harness::compare)) found.

use std::io::Write;
use std::path::{Path, PathBuf};

use bcbench_harness::{
    CompareFormat, Comparison, Error, Gates, TAGS_DIR, Tolerances, compare, load_side, read_tag,
    render_comparison, stored_tags,
};

/// `bcbench compare`: the two sides, the tolerances, the gates and the format.
#[derive(Debug, Clone, clap::Args)]
pub struct CompareArgs {
    /// The baseline: a run directory (runs.parquet + outputs.json), a tag directory, or the
    /// name of a tag stored in RESULTS/runs.
    pub base: String,
    /// The run compared against it (same forms).
    pub new: String,
    /// More runs of BASE's cases (repeats: their timings are compared by medians).
    #[arg(long, value_name = "DIR|TAG")]
    pub base_repeat: Vec<String>,
    /// More runs of NEW's cases.
    #[arg(long, value_name = "DIR|TAG")]
    pub new_repeat: Vec<String>,
    /// Directory of the stored tags' `runs/` (and of the cache).
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,
    /// A gates file (TOML): exit with status 1 if a gate is breached.
    #[arg(long, value_name = "FILE")]
    pub gates: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: CompareFormat,
    /// List every metric and series, not only the changed ones.
    #[arg(long)]
    pub all: bool,
    /// Relative tolerance of the errors (l2, linf, boundary_*, grad_l2) [default: 1e-9,
    /// round-off].
    #[arg(long, value_name = "X", value_parser = tolerance)]
    pub error_rtol: Option<f64>,
    /// Absolute tolerance of the orders, local and global [default: 1e-7].
    #[arg(long, value_name = "X", value_parser = tolerance)]
    pub order_atol: Option<f64>,
    /// Judge the timings too, with this relative tolerance [default: timings are not
    /// judged, only reported apart].
    #[arg(long, value_name = "X", value_parser = tolerance)]
    pub timing_rtol: Option<f64>,
}

/// A tolerance: a finite number >= 0.
fn tolerance(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "`{text}` is not a tolerance: give a finite number >= 0"
        )),
    }
}

/// Runs `bcbench compare`: prints the comparison; a breached gate is an error (status 1),
/// an unreadable input or gates file too (status 2).
pub fn run(args: &CompareArgs, out: &mut dyn Write) -> Result<(), Error> {
    let tags = args.results.join(TAGS_DIR);
    // The gates file first: a bad one is reported before any run is read.
    let gates = args.gates.as_deref().map(Gates::load).transpose()?;
    let side = |first: &str, more: &[String]| -> Result<_, Error> {
        let mut side = load_side(first, &tags)?;
        for m in more {
            side.merge(load_side(m, &tags)?);
        }
        Ok(side)
    };
    let base = side(&args.base, &args.base_repeat)?;
    let new = side(&args.new, &args.new_repeat)?;
    let defaults = Tolerances::default();
    let tolerances = Tolerances {
        error_rtol: args.error_rtol.unwrap_or(defaults.error_rtol),
        order_atol: args.order_atol.unwrap_or(defaults.order_atol),
        timing_rtol: args.timing_rtol,
    };
    let comparison = compare(base, new, &tolerances);
    let outcome = gates.as_ref().map(|g| g.evaluate(&comparison));
    write!(
        out,
        "{}",
        render_comparison(&comparison, outcome.as_ref(), args.format, args.all)
    )?;
    match outcome {
        Some(o) if !o.passed() => Err(Error::GatesBreached {
            breaches: o.breaches.len(),
            gates: o.gates.len(),
        }),
        _ => Ok(()),
    }
}

/// The comparison of the report site's compare page: the tags `pair` (BASE, NEW) stored in
/// `results`/runs, or by default the two newest stored tags by the time recorded in their
/// `tag.json` (the older is BASE; equal times go by name), with the default tolerances.
/// `None` when no pair is given and fewer than two tags are stored. A tag that cannot be
/// read is an error naming its file.
pub fn site_comparison(
    results: &Path,
    pair: Option<&[String; 2]>,
) -> Result<Option<Comparison>, Error> {
    let tags = results.join(TAGS_DIR);
    let [base, new] = match pair {
        Some(pair) => pair.clone(),
        None => {
            let mut dated = Vec::new();
            for name in stored_tags(&tags) {
                dated.push((read_tag(&tags.join(&name))?.created_unix_s, name));
            }
            dated.sort();
            match dated.as_slice() {
                [.., (_, base), (_, new)] => [base.clone(), new.clone()],
                _ => return Ok(None),
            }
        }
    };
    let base = load_side(&base, &tags)?;
    let new = load_side(&new, &tags)?;
    Ok(Some(compare(base, new, &Tolerances::default())))
}

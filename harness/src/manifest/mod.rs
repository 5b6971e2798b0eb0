//! Experiment manifests: a TOML file naming problems, resolutions, particle layout, seeds and
//! method pairs, expanded into [`Case`]s.
//!
//! ```toml
//! [experiment]
//! name = "convergence"
//! description = "optional"
//! repeats = 1                        # optional: run every case this many times (timings)
//!
//! [[problem]]
//! name = "box"
//! shape = { kind = "rectangle", x0 = 0, y0 = 0, x1 = "2*pi", y1 = "2*pi" }
//! solution = "taylor-green"          # or { kind = "taylor-green", rho = 1, nu = 1, t = 1e-4 }
//!                                    # or { expression = "exp(x)*sin(y)" }
//! bc = "neumann"                     # or "dirichlet", or one per boundary piece, in the
//!                                    # order listed (polygon edge i: vertex i → i + 1)
//!
//! [particles]
//! n = [21, 41, 81]                   # or dr = [0.1, 0.05]
//! re_factor = 2.1
//! noise = 0.0                        # in units of dr, or a list: [0.05, 0.1, 0.2]
//! seeds = [0]                        # or { count = 50, first = 1 }
//! clearance = 0.5
//! layout = "vertex-centred"          # or "cell-centred", or both: ["vertex-centred", "cell-centred"]
//! offset = [0, 0]                    # lattice shift in units of dr, a list of them,
//!                                    # or { random = 20, seed = 1 } (seeded, in [0, 1)²)
//!                                    # or { random = 4, seeds = [2, 3, 4, 5, 6] } (4 per seed)
//!
//! [[method]]
//! boundary = "vpm"
//! interior = "mps"
//! boundary_params = { }              # optional
//! interior_params = { }              # optional
//! label = "MPS-VPM"                  # optional
//! solver = "iterative"               # optional: "lu" (default) or "iterative"
//! solver_params = { rtol = 1e-10 }   # optional, with "iterative" (see `solver`)
//! ```
//!
//! `solver` and `[solver_params]` may also stand at the top (before the first table header for
//! `solver`) as the default of every method.
//!
//! Entry point: [`Manifest::load`]. Every error names the file, line, column and key, and says
//! what would be valid.
//!
//! # note
//! Cases are ordered problems × resolutions × noise radii × layouts × offsets × seeds ×
//! methods, in manifest order, each repeated `repeats` times in a row: every repeat is a case
//! of its own (its index is part of its canonical form, so its own id and cache entry), and
//! [`crate::run_cached`] checks that the repeats' results are bit-identical, so that their
//! records differ only in their timings.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::document::{Document, Node, TableNode, list};
use crate::input::{InputError, InputKind, read_text};
use crate::registry::BuildError;
use crate::{Case, MethodSpec, ParticleSpec, PluginKind, ProblemSpec, Registry, Resolution};

mod particles;
mod pole;
mod problem;
mod profile;
mod size;
mod solver;

use particles::particles;
use problem::problem;
use solver::solver;

pub use profile::Profile;

/// A manifest that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    /// The file cannot be read (missing, not a regular file, over its size cap, not UTF-8).
    #[error(transparent)]
    Read(#[from] InputError),
    /// The content is invalid.
    #[error("{}:{line}:{column}: {}{message}", file.display(), key_prefix(key))]
    Invalid {
        /// The file.
        file: PathBuf,
        /// One-based line.
        line: usize,
        /// One-based column, in characters.
        column: usize,
        /// Dotted key path (`particles.noise`, `method[1].boundary`); empty for a syntax error.
        key: String,
        /// What is wrong and what would be valid.
        message: String,
    },
}

impl ManifestError {
    /// The same error with the message of an [`ManifestError::Invalid`] rewritten by `f`
    /// (file, line, column and key kept); any other error unchanged.
    pub(crate) fn map_message(self, f: impl FnOnce(String) -> String) -> Self {
        match self {
            Self::Invalid {
                file,
                line,
                column,
                key,
                message,
            } => Self::Invalid {
                file,
                line,
                column,
                key,
                message: f(message),
            },
            other => other,
        }
    }
}

fn key_prefix(key: &str) -> String {
    if key.is_empty() {
        String::new()
    } else {
        format!("`{key}`: ")
    }
}

/// The `[experiment]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentInfo {
    /// Name; also the default output directory `results/<name>`.
    pub name: String,
    /// Free text.
    pub description: String,
    /// How many times every case runs (1 to [`MAX_REPEATS`]; 1 unless the manifest says).
    pub repeats: u32,
}

/// The most repeats `[experiment] repeats` may ask for.
pub const MAX_REPEATS: i64 = 100;

/// A validated manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// The file it was read from.
    pub file: PathBuf,
    /// Name and description.
    pub experiment: ExperimentInfo,
    /// The problems, in manifest order.
    pub problems: Vec<Arc<ProblemSpec>>,
    /// The resolutions, in manifest order.
    pub resolutions: Vec<Resolution>,
    /// The particle layout; its `layout` and `offset` are the defaults, the cases take theirs
    /// from [`Manifest::layouts`] and [`Manifest::offsets`].
    pub particles: ParticleSpec,
    /// The lattice layouts, in manifest order.
    pub layouts: Vec<bcbench_core::Layout>,
    /// The lattice offsets in units of `dr`, in manifest order (random ones expanded).
    pub offsets: Vec<[f64; 2]>,
    /// The perturbation seeds.
    pub seeds: Vec<u64>,
    /// The perturbation radii in units of `dr`, in manifest order; the first is
    /// [`Manifest::particles`]' `noise`, the cases take theirs from this list.
    pub noises: Vec<f64>,
    /// The method pairs, in manifest order.
    pub methods: Vec<Arc<MethodSpec>>,
}

/// The largest manifest file [`Manifest::load`] reads by default: 16 MiB, far above any real
/// experiment, and small enough to parse in well under a second (see [`InputKind::MANIFEST`]).
pub const MAX_MANIFEST_BYTES: u64 = InputKind::MANIFEST.default_cap;

impl Manifest {
    /// Reads and validates the manifest at `path` against the registered plugins. The file is
    /// read by [`read_text`]: anything but a regular file, a file over the manifest's size cap
    /// and a file that is not UTF-8 text (UTF-16, binary) are refused with what was found.
    pub fn load(path: &Path, registry: &Registry) -> Result<Self, ManifestError> {
        let text = read_text(path, InputKind::MANIFEST)?;
        // A UTF-8 byte order mark is not part of the TOML.
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        Self::parse(path, text, registry)
    }

    /// Validates manifest text; `file` is used in error messages.
    pub fn parse(file: &Path, text: &str, registry: &Registry) -> Result<Self, ManifestError> {
        let doc = Document::parse(file, text)?;
        let root = doc.root(&[
            "experiment",
            "problem",
            "particles",
            "method",
            "solver",
            "solver_params",
        ])?;
        let experiment = experiment(&root)?;
        let default_solver = solver(&root, bcbench_core::Solver::Lu)?;
        // The methods first: a misspelt plugin name is reported before any geometry is built.
        let methods_node = root.require("method", "one or more [[method]] tables")?;
        let mut methods: Vec<Arc<MethodSpec>> = Vec::new();
        for node in tables(&methods_node, "[[method]]")? {
            let m = method(&node, registry, default_solver)?;
            if methods.iter().any(|q| q.label == m.label) {
                return Err(node.error(format!(
                    "method label `{}` is used twice; give this method a distinct `label`",
                    m.label
                )));
            }
            methods.push(Arc::new(m));
        }
        let problems_node = root.require("problem", "one or more [[problem]] tables")?;
        let mut problems: Vec<Arc<ProblemSpec>> = Vec::new();
        for node in tables(&problems_node, "[[problem]]")? {
            let p = problem(&node)?;
            if problems.iter().any(|q| q.name == p.name) {
                return Err(node.error(format!(
                    "problem name `{}` is used twice; give each problem a distinct `name`",
                    p.name
                )));
            }
            problems.push(Arc::new(p));
        }
        let particles_node = root.require("particles", "a [particles] table with `n` or `dr`")?;
        let lattice = particles(&particles_node, &problems)?;
        let manifest = Self {
            file: file.to_path_buf(),
            experiment,
            problems,
            resolutions: lattice.resolutions,
            particles: lattice.spec,
            layouts: lattice.layouts,
            offsets: lattice.offsets,
            seeds: lattice.seeds,
            noises: lattice.noises,
            methods,
        };
        size::check(&manifest, &particles_node)?;
        Ok(manifest)
    }

    /// Every case: problems × resolutions × noise radii × layouts × offsets × seeds ×
    /// methods, in that nesting order, each `experiment.repeats` times in a row.
    pub fn cases(&self) -> Vec<Case> {
        let mut out = Vec::new();
        for problem in &self.problems {
            for resolution in &self.resolutions {
                for (&noise, &layout) in self
                    .noises
                    .iter()
                    .flat_map(|n| self.layouts.iter().map(move |l| (n, l)))
                {
                    for &offset in &self.offsets {
                        let particles = ParticleSpec {
                            layout,
                            offset,
                            noise,
                            ..self.particles
                        };
                        for &seed in &self.seeds {
                            for method in &self.methods {
                                let case = Case {
                                    experiment: self.experiment.name.clone(),
                                    problem: Arc::clone(problem),
                                    resolution: *resolution,
                                    particles,
                                    seed,
                                    method: Arc::clone(method),
                                    repeats: self.experiment.repeats,
                                    repeat: 0,
                                };
                                for repeat in 0..self.experiment.repeats {
                                    out.push(Case {
                                        repeat,
                                        ..case.clone()
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        out
    }
}

/// The items of an array of tables (`[[name]]`).
fn tables<'d, 'i>(node: &Node<'d, 'i>, header: &str) -> Result<Vec<Node<'d, 'i>>, ManifestError> {
    if node.is_table() {
        return Err(node.error(format!("expected an array of tables: write `{header}`")));
    }
    let items = node.as_array(&format!("an array of tables (`{header}`)"))?;
    if items.is_empty() {
        return Err(node.error(format!("needs at least one `{header}` table")));
    }
    Ok(items)
}

fn experiment(root: &TableNode<'_, '_>) -> Result<ExperimentInfo, ManifestError> {
    let t = root
        .require("experiment", "an [experiment] table with a `name`")?
        .as_table(&["name", "description", "repeats"])?;
    let name_node = t.require(
        "name",
        "the experiment's name (letters, digits, `-`, `_`, `.`)",
    )?;
    let name = name_node.as_str("a string")?.to_string();
    let valid = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if !valid {
        return Err(name_node.error(format!(
            "`{name}` is not a usable name: it names the output directory, so use letters, \
             digits, `-`, `_` and `.` (not first)"
        )));
    }
    let description = match t.get("description") {
        Some(d) => d.as_str("a string")?.to_string(),
        None => String::new(),
    };
    let repeats = match t.get("repeats") {
        Some(r) => r.as_integer(1, MAX_REPEATS)? as u32,
        None => 1,
    };
    Ok(ExperimentInfo {
        name,
        description,
        repeats,
    })
}

fn method(
    node: &Node<'_, '_>,
    registry: &Registry,
    default_solver: bcbench_core::Solver,
) -> Result<MethodSpec, ManifestError> {
    let t = node.as_table(&[
        "boundary",
        "interior",
        "boundary_params",
        "interior_params",
        "label",
        "solver",
        "solver_params",
    ])?;
    let solver = solver(&t, default_solver)?;
    let mut names = Vec::new();
    let mut tables = Vec::new();
    for (kind, key) in [
        (PluginKind::Boundary, "boundary"),
        (PluginKind::Interior, "interior"),
    ] {
        let valid = list(
            &registry
                .names(kind)
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>(),
        );
        let n = t.require(
            key,
            &format!("the name of a registered {kind} plugin: {valid}"),
        )?;
        let name = n.as_str("a plugin name")?.to_string();
        if !registry.contains(kind, &name) {
            return Err(n.error(format!(
                "no {kind} plugin named `{name}`; registered {kind} plugins: {}",
                if valid.is_empty() {
                    "(none)".to_string()
                } else {
                    valid
                }
            )));
        }
        let params_key = format!("{key}_params");
        let table = match t.get(&params_key) {
            None => toml::Table::new(),
            Some(p) => {
                let table = p.to_table()?;
                if let Err(e) = registry.check_spanned(kind, &name, p.deserializer()) {
                    return Err(params_error(&p, e, registry, kind, &name));
                }
                table
            }
        };
        names.push(name);
        tables.push(table);
    }
    let [boundary, interior] =
        <[String; 2]>::try_from(names).map_err(|_| t.error("internal".into()))?;
    let [boundary_params, interior_params] =
        <[toml::Table; 2]>::try_from(tables).map_err(|_| t.error("internal".into()))?;
    let label = match t.get("label") {
        Some(l) => {
            let s = l.as_str("a string")?.to_string();
            if s.is_empty() {
                return Err(l.error("the label is empty".into()));
            }
            s
        }
        None => format!("{interior}-{boundary}"),
    };
    Ok(MethodSpec {
        boundary,
        interior,
        boundary_params,
        interior_params,
        label,
        solver,
    })
}

/// Locates an error about plugin parameters and lists the valid keys.
fn params_error(
    node: &Node<'_, '_>,
    e: BuildError,
    registry: &Registry,
    kind: PluginKind,
    name: &str,
) -> ManifestError {
    let keys = registry.param_keys(kind, name).unwrap_or_default();
    let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
    let valid = if keys.is_empty() {
        "(it takes none)".to_string()
    } else {
        list(&keys)
    };
    match e {
        // serde lists the fields itself for an unknown one; other errors get the list here.
        BuildError::Deserialize(e) => node.located(&e).map_message(|message| {
            if message.contains("expected one of") {
                message
            } else {
                format!("{message}; valid keys of `{name}`: {valid}")
            }
        }),
        BuildError::Rejected(err) => {
            let key = match &err {
                bcbench_core::Error::Parameter { name, .. } => Some(name.clone()),
                _ => None,
            };
            let at = key
                .as_ref()
                .and_then(|k| node.as_table(&keys).ok().and_then(|t| t.get(k)))
                .unwrap_or_else(|| node.clone());
            at.error(format!(
                "{kind} plugin `{name}` rejected its parameters: {err}"
            ))
        }
    }
}

//! The stored outcome of the tuning protocol (`reference/tuning/tuned.json`) and the checks
//! against it: the code defaults are the tuned values, and the stored hashes match the
//! training manifest and the logs.

use std::path::Path;

use bcbench_harness::{InputKind, Registry, read_text, sha256_hex};

use crate::TuneError;
use crate::protocol::Objective;

/// Where `just tune` writes, relative to the repository root.
pub const TUNING_DIR: &str = "reference/tuning";

/// The tuned-values file in [`TUNING_DIR`].
pub const TUNED_FILE: &str = "tuned.json";

/// The training manifest of the protocol, relative to the repository root.
pub const TRAINING_MANIFEST: &str = "experiments/tuning/training.toml";

/// The format version of [`TunedFile`].
pub const FORMAT: u32 = 1;

/// The protocol's fixed choices, as stored.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProtocolInfo {
    /// The objective, in words.
    pub objective: String,
    /// Evaluations per treatment.
    pub budget: usize,
    /// Latin-hypercube points.
    pub latin_points: usize,
    /// The seed of the Latin hypercube.
    pub seed: u64,
    /// The search, in words.
    pub search: String,
}

/// The training manifest, as stored.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrainingInfo {
    /// Its path, relative to the repository root.
    pub manifest: String,
    /// SHA-256 of its bytes.
    pub sha256: String,
}

/// One tuned parameter's outcome.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ParamOutcome {
    /// The key.
    pub name: String,
    /// The chosen value: what the code default must be.
    pub value: serde_json::Value,
    /// The code default before the tuning chose `value`.
    pub previous: serde_json::Value,
    /// The searched range, in words.
    pub range: String,
}

/// One treatment's outcome.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TreatmentOutcome {
    /// The registered name.
    pub name: String,
    /// The interior schemes it was trained with.
    pub interiors: Vec<String>,
    /// Training cases (before the capability filter).
    pub cases: usize,
    /// Evaluations the search used (at most the budget).
    pub evaluations: usize,
    /// The objective of the chosen values.
    pub objective: Objective,
    /// The objective of the previous defaults (the reference evaluation).
    pub previous_objective: Objective,
    /// The tuned parameters.
    pub params: Vec<ParamOutcome>,
    /// The parameters fixed, with what fixes them: `(name, source)`.
    pub fixed: Vec<(String, String)>,
    /// The evaluation log, a file in [`TUNING_DIR`].
    pub log: String,
    /// SHA-256 of the log.
    pub log_sha256: String,
}

/// `reference/tuning/tuned.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TunedFile {
    /// [`FORMAT`].
    pub format: u32,
    /// The protocol.
    pub protocol: ProtocolInfo,
    /// The training manifest.
    pub training: TrainingInfo,
    /// Wall time of the tuning run, in seconds (machine-dependent; informative).
    pub wall_time_s: f64,
    /// Every tuned treatment, in training-manifest order.
    pub treatments: Vec<TreatmentOutcome>,
}

impl TunedFile {
    /// Reads `dir/tuned.json` (relative paths in it are relative to `root`).
    pub fn load(dir: &Path) -> Result<Self, TuneError> {
        let path = dir.join(TUNED_FILE);
        let text = read_text(&path, InputKind::REFERENCE)?;
        let file: Self = serde_json::from_str(&text).map_err(|e| TuneError::Stored {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        if file.format != FORMAT {
            return Err(TuneError::Stored {
                file: path.display().to_string(),
                message: format!("format {} (this build reads {FORMAT})", file.format),
            });
        }
        Ok(file)
    }

    /// The treatment `name`'s outcome.
    pub fn treatment(&self, name: &str) -> Option<&TreatmentOutcome> {
        self.treatments.iter().find(|t| t.name == name)
    }

    /// The tuned parameters whose value differs from the previous default, as
    /// `treatment.param previous → value`, for the report's flag on changed numbers.
    pub fn changed(&self) -> Vec<String> {
        let mut out = Vec::new();
        for t in &self.treatments {
            for p in &t.params {
                if p.value != p.previous {
                    out.push(format!(
                        "{}.{} {} → {}",
                        t.name, p.name, p.previous, p.value
                    ));
                }
            }
        }
        out
    }
}

/// Checks that the default parameters of every tuned treatment in `registry` are the values
/// stored in `file`, that every treatment declaring a tuning was tuned, and that nothing
/// stored is unknown: one error listing every mismatch.
pub fn check_defaults(registry: &Registry, file: &TunedFile) -> Result<(), TuneError> {
    check_defaults_except(registry, file, &|_| false)
}

/// [`check_defaults`], except that a treatment for which `held` is true (its tuned values
/// are not adopted) must have the stored *previous* defaults instead of the tuned values.
pub fn check_defaults_except(
    registry: &Registry,
    file: &TunedFile,
    held: &dyn Fn(&str) -> bool,
) -> Result<(), TuneError> {
    let mut problems: Vec<String> = Vec::new();
    for (_, info) in registry
        .plugins()
        .into_iter()
        .filter(|(k, _)| *k == bcbench_harness::PluginKind::Boundary)
    {
        if registry.boundary_tuning(info.name).is_some() && file.treatment(info.name).is_none() {
            problems.push(format!(
                "`{}` declares a tuning but was not tuned (run `just tune`)",
                info.name
            ));
        }
    }
    for t in &file.treatments {
        let built = match registry.build_boundary(&t.name, &toml::Table::new()) {
            Ok(b) => b,
            Err(e) => {
                problems.push(format!("`{}`: {e}", t.name));
                continue;
            }
        };
        let held = held(&t.name);
        for p in &t.params {
            let (want, what) = if held {
                (
                    &p.previous,
                    "its tuned values are not adopted, so it must be the stored previous default",
                )
            } else {
                (&p.value, "it must be the tuned value")
            };
            match built.params.get(&p.name) {
                Some(v) if v == want => {}
                Some(v) => problems.push(format!(
                    "`{}`.{}: the default is {v}; {what}, {want}",
                    t.name, p.name
                )),
                None => problems.push(format!("`{}` has no parameter `{}`", t.name, p.name)),
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(TuneError::Defaults {
            problems: problems.join("; "),
        })
    }
}

/// Checks the stored hashes: the training manifest at `root/<training.manifest>` and every
/// log in `dir`.
pub fn check_hashes(root: &Path, dir: &Path, file: &TunedFile) -> Result<(), TuneError> {
    let check = |path: &Path, expected: &str| -> Result<(), TuneError> {
        let text = read_text(path, InputKind::REFERENCE)?;
        let got = sha256_hex(text.as_bytes());
        if got == expected {
            Ok(())
        } else {
            Err(TuneError::Stale {
                file: path.display().to_string(),
                expected: expected.to_string(),
                got,
            })
        }
    };
    check(&root.join(&file.training.manifest), &file.training.sha256)?;
    for t in &file.treatments {
        check(&dir.join(&t.log), &t.log_sha256)?;
    }
    Ok(())
}

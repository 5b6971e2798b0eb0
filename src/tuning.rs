//! The tuning protocol's outcome as `reproduce` and the report use it: the check that the
//! defaults in use are the tuned ones and that no judged manifest shares data with the
//! training set, and the report's page on what tuned each parameter.

use std::fmt::Write as _;
use std::path::Path;

use bcbench_harness::{Error, Manifest, Registry};
use bcbench_report::{Doc, Part, ReportError, Table};
use bcbench_sun2023::TunedDefault;
use bcbench_tune::{TUNED_FILE, TreatmentOutcome, TunedFile, heldout};

/// The directory of the stored tuning under a reference directory.
const TUNING_SUBDIR: &str = "tuning";

fn tuning_error(e: bcbench_tune::TuneError) -> Error {
    Error::Tuning(Box::new(e))
}

/// The treatments whose tuned values are not the defaults, each with why. A treatment enters
/// this list only with a measured reason (a conformance test whose band comes from theory
/// that the protocol's choice fails); `reproduce` checks that its defaults are the stored
/// previous ones, and that every other tuned treatment's defaults are the tuned values.
pub const NOT_ADOPTED: &[(&str, &str)] = &[(
    "vpm",
    "the tuned fluid dummy rule (dummies 1.25 r_e deep) fails the pair-order test: LS-VPM on \
     the cell-centred quarter disc (Taylor-Green, Neumann) converges at a global L2 order of \
     0.79 over n = 21, 31, 41, 81 (band 0.8), and on the vertex-centred quarter disc its \
     local orders swing from -1.9 to 1.2 over n = 21 ... 321 (the likely cause, not isolated: \
     on a curved wall a dummy's nearest fluid particle lies off its normal, an offset the \
     normal correction ignores)",
)];

/// The reason `treatment`'s tuned values are not its defaults, if they are not.
pub fn not_adopted(treatment: &str) -> Option<&'static str> {
    NOT_ADOPTED
        .iter()
        .find(|(t, _)| *t == treatment)
        .map(|(_, why)| *why)
}

/// Loads `reference/tuning/tuned.json` and checks it before any case runs: the stored
/// hashes match the training manifest and the logs (the manifest path is relative to the
/// parent of `reference`, the repository root); every tuned treatment's default is the tuned
/// value, or, for a treatment of [`NOT_ADOPTED`], the stored previous default; and no
/// manifest of `judged` shares a shape, a solution, a lattice offset or an offset seed with
/// the training manifest. Returns the file.
pub fn check(
    reference: &Path,
    registry: &Registry,
    judged: &[Manifest],
) -> Result<TunedFile, Error> {
    let dir = reference.join(TUNING_SUBDIR);
    let file = TunedFile::load(&dir).map_err(tuning_error)?;
    let root = reference.parent().unwrap_or(Path::new("."));
    bcbench_tune::check_hashes(root, &dir, &file).map_err(tuning_error)?;
    bcbench_tune::check_defaults_except(registry, &file, &|name| not_adopted(name).is_some())
        .map_err(tuning_error)?;
    let training_path = root.join(&file.training.manifest);
    let training_text = read(&training_path)?;
    let training = Manifest::load(&training_path, registry)?;
    let mut shared = Vec::new();
    for m in judged {
        let text = read(&m.file)?;
        shared.extend(heldout::overlaps(&training, &training_text, m, &text));
    }
    if shared.is_empty() {
        Ok(file)
    } else {
        Err(Error::Tuning(
            format!(
                "the training set is not held out from the judged manifests: {}; change the \
                 training manifest and rerun `just tune`",
                shared.join("; ")
            )
            .into(),
        ))
    }
}

fn read(path: &Path) -> Result<String, Error> {
    bcbench_harness::read_text(path, bcbench_harness::InputKind::MANIFEST)
        .map_err(|e| Error::Tuning(Box::new(e)))
}

/// The stored tuning under `reference`, if there is one (`None` when the file is absent).
pub fn stored(reference: &Path) -> Result<Option<TunedFile>, ReportError> {
    let dir = reference.join(TUNING_SUBDIR);
    if !dir.join(TUNED_FILE).is_file() {
        return Ok(None);
    }
    TunedFile::load(&dir)
        .map(Some)
        .map_err(|e| ReportError::Reference(Box::new(e)))
}

/// Every parameter whose tuned value differs from the default before the tuning and is the
/// default now (its treatment is not in [`NOT_ADOPTED`]).
pub fn changed_defaults(file: &TunedFile) -> Vec<TunedDefault> {
    file.treatments
        .iter()
        .filter(|t| not_adopted(&t.name).is_none())
        .flat_map(|t| {
            t.params
                .iter()
                .filter(|p| p.value != p.previous)
                .map(|p| TunedDefault {
                    treatment: t.name.clone(),
                    param: p.name.clone(),
                    previous: p.previous.clone(),
                    value: p.value.clone(),
                })
        })
        .collect()
}

/// The report's page on the tuning: the protocol, the training set and its hash, per
/// treatment every parameter with its range, its default before the tuning, the tuned value
/// and the default in use (or what fixes it), the objective before and after, the
/// treatments whose tuned values are not adopted and why, and what is held out.
pub fn part(file: &TunedFile) -> (Part, Table) {
    let mut doc = Doc::new("tuning", "What tuned each default");
    doc.push_str(&format!(
        "Every free parameter of every boundary treatment is searched by one protocol \
         (`just tune`, `tune/README.md`) on a training set that no judged manifest shares. \
         `reproduce` refuses to run when a stored hash is stale, when a judged manifest shares \
         data with the training set, or when a default in the code is neither the tuned value \
         nor, for a treatment whose tuned values are not adopted (below, with why), the stored \
         previous default. Interior schemes keep their published definitions. `LRBP (paper)` \
         is not tuned: it switches off every rule LRBP adds to the paper and keeps the \
         construction parameters fixed.\n\n\
         - **Training set** (what tuning saw): `{}` (SHA-256 `{}`).\n\
         - **Objective**: {}.\n\
         - **Search**: {}; the same budget and seed ({}) for every treatment.\n\
         - **Stored outcome**: `reference/tuning/{TUNED_FILE}`, with one evaluation log per \
         treatment and its hash (tuning took {:.0} s).\n\n",
        file.training.manifest,
        file.training.sha256,
        file.protocol.objective,
        file.protocol.search,
        file.protocol.seed,
        file.wall_time_s,
    ));
    let (mut treatment, mut param, mut how) = (Vec::new(), Vec::new(), Vec::new());
    let (mut range, mut before, mut after) = (Vec::new(), Vec::new(), Vec::new());
    let mut in_use = Vec::new();
    let (mut j_before, mut j_after) = (Vec::new(), Vec::new());
    for t in &file.treatments {
        for p in &t.params {
            treatment.push(t.name.clone());
            param.push(p.name.clone());
            let held = not_adopted(&t.name).is_some();
            how.push(if p.value == p.previous {
                "tuned (unchanged)".to_string()
            } else if held {
                "tuned, not adopted".to_string()
            } else {
                "tuned (changed)".to_string()
            });
            range.push(p.range.clone());
            before.push(p.previous.to_string());
            after.push(p.value.to_string());
            in_use.push(if held {
                p.previous.to_string()
            } else {
                p.value.to_string()
            });
            j_before.push(Some(t.previous_objective.value));
            j_after.push(Some(t.objective.value));
        }
        for (name, source) in &t.fixed {
            treatment.push(t.name.clone());
            param.push(name.clone());
            how.push("fixed".to_string());
            range.push(source.clone());
            before.push(String::new());
            after.push(String::new());
            in_use.push(String::new());
            j_before.push(None);
            j_after.push(None);
        }
    }
    let table = Table::new(
        "tuning",
        "Per treatment and parameter: tuned or fixed, the searched range (or what fixes it), \
         the default before the tuning, the tuned value, the default in use, and the objective \
         J of the previous and of the tuned values on the training set",
    )
    .text("treatment", treatment)
    .text("parameter", param)
    .text("how", how)
    .text("range_or_source", range)
    .text("previous_default", before)
    .text("tuned_value", after)
    .text("default_in_use", in_use)
    .float("objective_previous", j_before)
    .float("objective_tuned", j_after)
    .note("objective: lower is better (the protocol's J above), over the training set only");
    doc.table(&table);
    doc.push_str(
        "**Held out** (what judges): every study of this report, the paper's three experiments \
         included, runs on manifests that share no shape, no solution, no lattice offset and no \
         offset seed with the training set; `reproduce` checks this before it runs a case. \
         §8.3's offsets are those of the offset seeds 2 to 6; the training set's seeds are 1000 \
         and up.\n\n",
    );
    let held: Vec<&TreatmentOutcome> = file
        .treatments
        .iter()
        .filter(|t| not_adopted(&t.name).is_some())
        .collect();
    if !held.is_empty() {
        doc.push_str(
            "**Not adopted.** For these treatments the protocol's choice fails a conformance \
             test whose band comes from theory, so their defaults stay the ones before the \
             tuning (the objective does not yet see those tests):\n\n",
        );
        for t in held {
            let why = not_adopted(&t.name).unwrap_or_default();
            let _ = writeln!(doc, "- `{}`: {why}.", t.name);
        }
        doc.push('\n');
    }
    (doc.finish(), table)
}

//! The size of a manifest's run, checked before any case is built: the number of cases and
//! the memory the run keeps until its log is written, against [`crate::Limits`].
//!
//! The memory estimate counts what a run holds for every case until the end: the point
//! fields of the log (x, y, p, p̄, error and the kind's name per lattice site, at most
//! [`POINT_BYTES`] bytes each over the lattice's bounding box) and the record
//! ([`RECORD_BYTES`]). It is fixed by the manifest alone, the same on every machine.

use crate::document::Node;
use bcbench_core::Particles;

use crate::{Manifest, ManifestError, human_bytes};

/// Bytes kept per point of a case's fields: five f64 columns and the kind's `String` with
/// its heap block (at least 8 bytes).
pub(crate) const POINT_BYTES: u64 = 5 * 8 + std::mem::size_of::<String>() as u64 + 16;
/// Bytes kept per case for its record: the struct and its strings (label, names, message,
/// solver, diagnostics), about 1 KiB.
pub(crate) const RECORD_BYTES: u64 = std::mem::size_of::<crate::RunRecord>() as u64 + 1024;

/// Refuses a manifest whose cases or estimated memory exceed the limits; `at` locates the
/// message (the `[particles]` table, where the counts multiply).
pub(super) fn check(m: &Manifest, at: &Node<'_, '_>) -> Result<(), ManifestError> {
    let limits = crate::limits();
    let factors = [
        (m.problems.len(), "problems"),
        (m.resolutions.len(), "resolutions"),
        (m.noises.len(), "noise radii"),
        (m.layouts.len(), "layouts"),
        (m.offsets.len(), "offsets"),
        (m.seeds.len(), "seeds"),
        (m.methods.len(), "methods"),
        (m.experiment.repeats as usize, "repeats"),
    ];
    let cases = factors
        .iter()
        .try_fold(1u64, |acc, (n, _)| acc.checked_mul(*n as u64))
        .unwrap_or(u64::MAX);
    let product = factors
        .iter()
        .map(|(n, what)| format!("{n} {what}"))
        .collect::<Vec<_>>()
        .join(" × ");
    if cases > limits.cases {
        return Err(at.error(format!(
            "the manifest expands to {cases} cases ({product}), over the limit of {} cases; \
             fewer seeds, offsets or resolutions, or raise the limit with `--limit cases=N`",
            limits.cases
        )));
    }
    // Cases per (problem, resolution) pair.
    let per_pair = cases / (m.problems.len() * m.resolutions.len()).max(1) as u64;
    let mut points = 0u64;
    for p in &m.problems {
        let Ok(domain) = p.shape.domain() else {
            continue;
        };
        for r in &m.resolutions {
            let sites = r
                .spacing(&domain)
                .and_then(|dr| Particles::lattice_size(&domain, dr))
                .map_or(0, |(c, r)| (c as u64).saturating_mul(r as u64));
            points = points.saturating_add(sites.saturating_mul(per_pair));
        }
    }
    let bytes = points
        .saturating_mul(POINT_BYTES)
        .saturating_add(cases.saturating_mul(RECORD_BYTES));
    if bytes > limits.memory {
        return Err(at.error(format!(
            "the run would keep about {} in memory ({cases} cases, {points} points of fields \
             at {POINT_BYTES} bytes and {RECORD_BYTES} bytes of record per case), over the \
             limit of {}; fewer or coarser cases, or raise the limit with `--limit memory=BYTES`",
            human_bytes(bytes),
            human_bytes(limits.memory)
        )));
    }
    Ok(())
}

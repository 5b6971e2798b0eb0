//! `bcbench run --export-matrix DIR`: each solved case's linear system and solution in Matrix
//! Market format, for checking the solve with another library (SciPy, Julia, MATLAB).
//!
//! For each case, `DIR/<case_id>/` holds `matrix.mtx` (the assembled matrix, the pure-Neumann
//! border included), `rhs.mtx` and `solution.mtx` (dense columns; for a bordered system the
//! solution ends with the multiplier μ) and `case.json` (label, problem, n, seed, solver,
//! unknowns, bordered). Files are written to a temporary name and renamed into place.

use std::io::Write;
use std::path::Path;

use bcbench_core::{LinearSystem, pipeline};

use crate::RunRecord;

/// Writes the system and the solution of one solved case under `dir`.
pub(crate) fn write_case(
    dir: &Path,
    record: &RunRecord,
    out: &pipeline::Outcome,
) -> Result<(), bcbench_core::Error> {
    let fail = |e: std::io::Error| bcbench_core::Error::Parameter {
        name: "--export-matrix".into(),
        message: format!("cannot write under {}: {e}", dir.display()),
    };
    let case_dir = dir.join(&record.case_id);
    std::fs::create_dir_all(&case_dir).map_err(fail)?;
    let system = &out.assembled.system;
    let mut solution = out.solution.clone();
    if let Some(mu) = out.report.multiplier {
        solution.push(mu);
    }
    let write = |name: &str, f: &dyn Fn(&mut dyn Write) -> std::io::Result<()>| {
        let tmp = case_dir.join(format!(".{name}.tmp"));
        let mut w = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        f(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, case_dir.join(name))
    };
    write("matrix.mtx", &|w| system.write_matrix_market(w)).map_err(fail)?;
    write("rhs.mtx", &|w| {
        LinearSystem::write_vector_market(&system.rhs, w)
    })
    .map_err(fail)?;
    write("solution.mtx", &|w| {
        LinearSystem::write_vector_market(&solution, w)
    })
    .map_err(fail)?;
    let info = serde_json::json!({
        "case_id": record.case_id,
        "label": record.label,
        "problem": record.problem,
        "n": record.n,
        "seed": record.seed,
        "solver": record.solver,
        "unknowns": out.report.unknowns,
        "bordered": system.bordered,
    });
    write("case.json", &|w| writeln!(w, "{info:#}")).map_err(fail)?;
    Ok(())
}

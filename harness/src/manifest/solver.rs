//! The linear solver of a manifest: a manifest-wide `solver` / `[solver_params]` default,
//! overridden per `[[method]]`.
//!
//! ```toml
//! solver = "iterative"                       # or "lu" (the default)
//! [solver_params]                            # only with "iterative"; every key optional
//! method = "gmres"                           # or "bicgstab"
//! preconditioner = "amg"                     # or "ilu0", "jacobi", "none"
//! rtol = 1e-10                               # stop at ‖f − Ax‖₂ ≤ rtol ‖f‖₂
//! max_iter = 2000                            # more is a failed run
//! restart = 50                               # GMRES restart length (not with bicgstab)
//! ```
//!
//! A `[[method]]`'s `solver_params` keys override the manifest-wide ones, key by key.

use bcbench_core::{IterativeParams, KrylovMethod, Preconditioner, Solver};

use crate::document::{Node, TableNode, list, number};
use crate::manifest::ManifestError;

/// The keys of a `solver_params` table.
const KEYS: [&str; 5] = ["method", "preconditioner", "rtol", "max_iter", "restart"];

/// The solver named by `solver` and `solver_params` of a table (the manifest root or a
/// `[[method]]`), on top of `default`.
pub(crate) fn solver(table: &TableNode<'_, '_>, default: Solver) -> Result<Solver, ManifestError> {
    let base = match table.get("solver") {
        None => default,
        Some(node) => match node.as_str("a solver name: `lu` or `iterative`")? {
            "lu" => Solver::Lu,
            "iterative" => match default {
                Solver::Iterative(p) => Solver::Iterative(p),
                Solver::Lu => Solver::Iterative(IterativeParams::default()),
            },
            other => {
                return Err(node.error(format!(
                    "unknown solver `{other}`; valid solvers: {}",
                    list(&["lu", "iterative"])
                )));
            }
        },
    };
    let Some(params) = table.get("solver_params") else {
        return Ok(base);
    };
    let Solver::Iterative(mut p) = base else {
        return Err(params.error(
            "`solver_params` only apply to `solver = \"iterative\"`; the solver here is `lu`"
                .into(),
        ));
    };
    let t = params.as_table(&KEYS)?;
    if let Some(n) = t.get("method") {
        p.method = match n.as_str("a Krylov method name")? {
            "gmres" => KrylovMethod::Gmres,
            "bicgstab" => KrylovMethod::Bicgstab,
            other => return Err(unknown(&n, "Krylov method", other, &["gmres", "bicgstab"])),
        };
    }
    if let Some(n) = t.get("preconditioner") {
        p.preconditioner = match n.as_str("a preconditioner name")? {
            "amg" => Preconditioner::Amg,
            "ilu0" => Preconditioner::Ilu0,
            "jacobi" => Preconditioner::Jacobi,
            "none" => Preconditioner::None,
            other => {
                return Err(unknown(
                    &n,
                    "preconditioner",
                    other,
                    &["amg", "ilu0", "jacobi", "none"],
                ));
            }
        };
    }
    if let Some(n) = t.get("rtol") {
        let v = n.as_number()?;
        if !(v > 0.0 && v < 1.0) {
            return Err(n.error(format!(
                "rtol must lie strictly between 0 and 1 (such as 1e-10), got {}",
                number(v)
            )));
        }
        p.rtol = v;
    }
    if let Some(n) = t.get("max_iter") {
        p.max_iter = n.as_integer(1, 1_000_000)? as usize;
    }
    if let Some(n) = t.get("restart") {
        p.restart = n.as_integer(1, 1000)? as usize;
    }
    // BiCGSTAB does not restart: a restart length given with it would be silently ignored.
    // (A manifest-wide restart for the GMRES methods, with one method switched to BiCGSTAB,
    // is fine.)
    if let (Some(n), KrylovMethod::Bicgstab) = (t.get("restart"), p.method) {
        return Err(n.error(format!(
            "`restart` applies to GMRES only, and the method here is `bicgstab`, which does not \
             restart; drop `restart` or use `method = \"gmres\"` (got restart = {})",
            p.restart
        )));
    }
    Ok(Solver::Iterative(p))
}

fn unknown(node: &Node<'_, '_>, what: &str, got: &str, valid: &[&str]) -> ManifestError {
    node.error(format!("unknown {what} `{got}`; valid: {}", list(valid)))
}

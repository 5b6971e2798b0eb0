//! The paper's numbers, read from the project's `reference/` directory: Table 1 per grid
//! (`table1.csv`), its printed mean and global rows (`table1-summary.csv`), the other
//! quantitative statements and every statement the report checks, with its source
//! (`claims.toml`).
//!
//! Entry point: [`Reference::load`]; then [`Reference::statement`], [`Reference::level`] and
//! the `claim_*` readers.
//!
//! # note
//! The CSV files are plain (no quoting); an empty cell is a value the paper does not give.
//! A claim the report asks for and does not find, or finds of another type, is a
//! [`ClaimError`]: the report stops rather than drop the finding.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A column group of the paper's Table 1 and the method pair it stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperMethod {
    /// Column prefix in the reference CSV files (`ls`, `mps_lrbp`, `mps_vpm`).
    pub key: &'static str,
    /// The paper's name for it.
    pub name: &'static str,
    /// Our boundary treatment.
    pub boundary: &'static str,
    /// Our interior scheme.
    pub interior: &'static str,
}

/// The three method columns of Table 1. The paper's "LS" is least-squares interpolation with
/// LRBP at the boundary (Section 3.1).
pub const PAPER_METHODS: [PaperMethod; 3] = [
    PaperMethod {
        key: "ls",
        name: "LS (LS-LRBP)",
        boundary: "lrbp",
        interior: "ls",
    },
    PaperMethod {
        key: "mps_lrbp",
        name: "MPS-LRBP",
        boundary: "lrbp",
        interior: "mps",
    },
    PaperMethod {
        key: "mps_vpm",
        name: "MPS-VPM",
        boundary: "vpm",
        interior: "mps",
    },
];

impl PaperMethod {
    /// The paper column pair `(boundary, interior)` belongs to, if any.
    pub fn of(boundary: &str, interior: &str) -> Option<&'static PaperMethod> {
        PAPER_METHODS
            .iter()
            .find(|m| m.boundary == boundary && m.interior == interior)
    }
}

/// The reference files cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// A file cannot be read.
    #[error("cannot read reference file {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file is malformed.
    #[error("reference file {}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A claim the report needs is missing or of the wrong type.
    #[error(transparent)]
    Claim(#[from] ClaimError),
}

/// A claim of `claims.toml` that is missing or not of the type its reader expects: the
/// report refuses to go on rather than drop the finding that needs it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "reference file {}: claim `{key}` of section [{section}] {}, expected {expected}",
    path.display(),
    found.as_ref().map_or_else(|| "is missing".to_string(), |f| format!("is {f}"))
)]
pub struct ClaimError {
    /// The claims file.
    pub path: PathBuf,
    /// The section (a dotted TOML table path, such as `statement.table1_orders`).
    pub section: String,
    /// The key within it.
    pub key: String,
    /// What the reader expects, such as `a number`.
    pub expected: &'static str,
    /// What the file holds instead (its TOML type and value); `None` when the key, or its
    /// section, is missing.
    pub found: Option<String>,
}

/// The paper's Fig. 7 levels of one method: the range and the mean of its L2 errors over the
/// perturbed layouts (Section 3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperLevels {
    /// The smallest error of the range.
    pub low: f64,
    /// The largest error of the range.
    pub high: f64,
    /// The mean error.
    pub mean: f64,
}

/// One statement of the paper that the report checks, as `claims.toml` words it.
#[derive(Debug, Clone, PartialEq)]
pub struct Statement {
    /// Where the paper makes it, such as `Section 3.1, Fig. 5`.
    pub source: String,
    /// The statement as the report quotes it; `{method}`, `{norm}` and `{shape}` stand for
    /// what it is checked on (see [`Statement::claim_for`]).
    pub claim: String,
}

impl Statement {
    /// The claim with each `{name}` of `values` replaced by its value.
    pub fn claim_for(&self, values: &[(&str, &str)]) -> String {
        values
            .iter()
            .fold(self.claim.clone(), |text, (name, value)| {
                text.replace(&format!("{{{name}}}"), value)
            })
    }
}

/// The paper's numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The directory they were read from.
    pub dir: PathBuf,
    /// Table 1 rows: node count `nx` and each column's value (`ls_l2`, …; `None` if empty).
    pub table1: Vec<(u64, BTreeMap<String, Option<f64>>)>,
    /// The printed "Mean value" (`mean`) and "Global value" (`global`) rows, by column.
    pub summary: BTreeMap<String, BTreeMap<String, f64>>,
    /// `claims.toml`.
    pub claims: toml::Table,
}

/// Rows of a plain CSV file as header → cell maps.
fn csv_rows(path: &Path) -> Result<Vec<BTreeMap<String, String>>, ReferenceError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReferenceError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| ReferenceError::Parse {
            path: path.to_path_buf(),
            message: "empty file".into(),
        })?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    lines
        .enumerate()
        .map(|(i, line)| {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != header.len() {
                return Err(ReferenceError::Parse {
                    path: path.to_path_buf(),
                    message: format!(
                        "row {} has {} cells, the header {}",
                        i + 1,
                        cells.len(),
                        header.len()
                    ),
                });
            }
            Ok(header
                .iter()
                .cloned()
                .zip(cells.iter().map(|c| c.to_string()))
                .collect())
        })
        .collect()
}

fn number(path: &Path, cell: &str) -> Result<Option<f64>, ReferenceError> {
    if cell.is_empty() {
        return Ok(None);
    }
    cell.parse::<f64>()
        .map(Some)
        .map_err(|e| ReferenceError::Parse {
            path: path.to_path_buf(),
            message: format!("`{cell}` is not a number: {e}"),
        })
}

impl Reference {
    /// Reads `dir/table1.csv`, `dir/table1-summary.csv` and `dir/claims.toml`.
    pub fn load(dir: &Path) -> Result<Self, ReferenceError> {
        let path = dir.join("table1.csv");
        let mut table1 = Vec::new();
        for row in csv_rows(&path)? {
            let nx = row
                .get("nx")
                .and_then(|v| v.parse::<u64>().ok())
                .ok_or_else(|| ReferenceError::Parse {
                    path: path.clone(),
                    message: "a row without a numeric `nx`".into(),
                })?;
            let mut values = BTreeMap::new();
            for (k, v) in &row {
                if !matches!(k.as_str(), "grid" | "nx" | "ny") {
                    values.insert(k.clone(), number(&path, v)?);
                }
            }
            table1.push((nx, values));
        }
        let path = dir.join(SUMMARY_FILE);
        let mut summary = BTreeMap::new();
        for row in csv_rows(&path)? {
            let name = row.get("row").cloned().unwrap_or_default();
            let mut values = BTreeMap::new();
            for (k, v) in &row {
                if k != "row"
                    && let Some(x) = number(&path, v)?
                {
                    values.insert(k.clone(), x);
                }
            }
            summary.insert(name, values);
        }
        let path = dir.join(CLAIMS_FILE);
        let text = std::fs::read_to_string(&path).map_err(|source| ReferenceError::Io {
            path: path.clone(),
            source,
        })?;
        let claims = text
            .parse::<toml::Table>()
            .map_err(|e| ReferenceError::Parse {
                path: path.clone(),
                message: e.to_string(),
            })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            table1,
            summary,
            claims,
        })
    }

    /// The paper's order for `key` (`ls`, `mps_lrbp`, `mps_vpm`) and `norm` (`l2`, `linf`)
    /// between the grid with `nx` nodes and the previous one.
    pub fn order(&self, nx: u64, key: &str, norm: &str) -> Option<f64> {
        let column = format!("{key}_{norm}");
        self.table1
            .iter()
            .find(|(n, _)| *n == nx)
            .and_then(|(_, v)| v.get(&column).copied().flatten())
    }

    /// A value of the printed summary rows: `row` is `mean` or `global`.
    pub fn summary(&self, row: &str, key: &str, norm: &str) -> Option<f64> {
        self.summary
            .get(row)?
            .get(&format!("{key}_{norm}"))
            .copied()
    }

    /// A value of the printed summary rows that the report needs: as [`Reference::summary`],
    /// a missing one a [`ClaimError`] (its section the row, its key the column).
    pub fn printed(&self, row: &str, key: &str, norm: &str) -> Result<f64, ClaimError> {
        self.summary(row, key, norm).ok_or_else(|| ClaimError {
            path: self.dir.join(SUMMARY_FILE),
            section: row.into(),
            key: format!("{key}_{norm}"),
            expected: "a number",
            found: None,
        })
    }

    /// A claim: `claims.<section>.<key>`, the section a dotted table path. A missing section
    /// or key is a [`ClaimError`] naming `expected`.
    pub fn claim(
        &self,
        section: &str,
        key: &str,
        expected: &'static str,
    ) -> Result<&toml::Value, ClaimError> {
        let table = section
            .split('.')
            .try_fold(&self.claims, |t, name| t.get(name)?.as_table());
        table
            .and_then(|t| t.get(key))
            .ok_or_else(|| self.claim_error(section, key, expected, None))
    }

    /// A numeric claim (a TOML float or integer).
    pub fn claim_number(&self, section: &str, key: &str) -> Result<f64, ClaimError> {
        const EXPECTED: &str = "a number";
        let v = self.claim(section, key, EXPECTED)?;
        toml_number(v).ok_or_else(|| self.claim_error(section, key, EXPECTED, Some(v)))
    }

    /// A text claim.
    pub fn claim_text(&self, section: &str, key: &str) -> Result<&str, ClaimError> {
        const EXPECTED: &str = "a string";
        let v = self.claim(section, key, EXPECTED)?;
        v.as_str()
            .ok_or_else(|| self.claim_error(section, key, EXPECTED, Some(v)))
    }

    /// A `[low, high]` claim.
    pub fn claim_range(&self, section: &str, key: &str) -> Result<(f64, f64), ClaimError> {
        const EXPECTED: &str = "a [low, high] array of two numbers";
        let v = self.claim(section, key, EXPECTED)?;
        match v.as_array().map(Vec::as_slice) {
            Some([lo, hi]) => toml_number(lo).zip(toml_number(hi)),
            _ => None,
        }
        .ok_or_else(|| self.claim_error(section, key, EXPECTED, Some(v)))
    }

    /// The Fig. 7 levels of the Table 1 column `key` (`mps_lrbp`, `mps_vpm`):
    /// `[irregular] <key>_l2_range` and `<key>_l2_mean`.
    pub fn level(&self, key: &str) -> Result<PaperLevels, ClaimError> {
        let (low, high) = self.claim_range("irregular", &format!("{key}_l2_range"))?;
        let mean = self.claim_number("irregular", &format!("{key}_l2_mean"))?;
        Ok(PaperLevels { low, high, mean })
    }

    /// The Fig. 7 levels of every paper method that `[irregular] methods` lists (by its
    /// Table 1 column key), in that order.
    pub fn levels(&self) -> Result<Vec<(&'static PaperMethod, PaperLevels)>, ClaimError> {
        const EXPECTED: &str = "an array of Table 1 column keys (ls, mps_lrbp, mps_vpm)";
        let v = self.claim("irregular", "methods", EXPECTED)?;
        let methods = v
            .as_array()
            .and_then(|a| {
                a.iter()
                    .map(|k| PAPER_METHODS.iter().find(|m| Some(m.key) == k.as_str()))
                    .collect::<Option<Vec<_>>>()
            })
            .ok_or_else(|| self.claim_error("irregular", "methods", EXPECTED, Some(v)))?;
        methods
            .into_iter()
            .map(|m| Ok((m, self.level(m.key)?)))
            .collect()
    }

    /// The statement `[statement.<id>]`: its `source` and `claim`.
    pub fn statement(&self, id: &str) -> Result<Statement, ClaimError> {
        let section = format!("statement.{id}");
        Ok(Statement {
            source: self.claim_text(&section, "source")?.to_string(),
            claim: self.claim_text(&section, "claim")?.to_string(),
        })
    }

    /// A text field of the statement `[statement.<id>]`, such as the paper's value `paper`.
    pub fn statement_text(&self, id: &str, key: &str) -> Result<&str, ClaimError> {
        self.claim_text(&format!("statement.{id}"), key)
    }

    /// A numeric field of the statement `[statement.<id>]`, such as the `order` it states.
    pub fn statement_number(&self, id: &str, key: &str) -> Result<f64, ClaimError> {
        self.claim_number(&format!("statement.{id}"), key)
    }

    fn claim_error(
        &self,
        section: &str,
        key: &str,
        expected: &'static str,
        found: Option<&toml::Value>,
    ) -> ClaimError {
        ClaimError {
            path: self.dir.join(CLAIMS_FILE),
            section: section.into(),
            key: key.into(),
            expected,
            found: found.map(|v| format!("{} `{v}`", v.type_str())),
        }
    }
}

/// The claims file of a reference directory.
const CLAIMS_FILE: &str = "claims.toml";
/// The file of Table 1's printed summary rows.
const SUMMARY_FILE: &str = "table1-summary.csv";

/// A TOML float or integer as a float.
fn toml_number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project_reference() -> Reference {
        Reference::load(&crate::reference_dir()).expect("the project's reference files load")
    }

    #[test]
    fn reads_the_project_reference() {
        let r = project_reference();
        assert_eq!(r.table1.len(), 10);
        assert_eq!(
            r.order(21, "ls", "l2"),
            None,
            "no order on the coarsest grid"
        );
        assert_eq!(r.order(41, "mps_vpm", "l2"), Some(1.2605));
        assert_eq!(r.summary("global", "mps_lrbp", "l2"), Some(2.4752));
        assert_eq!(r.claim_number("irregular", "seeds"), Ok(50.0));
        assert_eq!(
            r.claim_range("irregular", "mps_vpm_l2_range"),
            Ok((0.27, 0.35))
        );
        let levels = r.levels().unwrap();
        let keys: Vec<&str> = levels.iter().map(|(m, _)| m.key).collect();
        assert_eq!(keys, ["mps_lrbp", "mps_vpm"]);
        assert_eq!(levels[1].1.mean, 0.32);
        let s = r.statement("conclusion_lrbp_order").unwrap();
        assert_eq!(s.source, "Section 4");
        assert!(s.claim.contains("third-order"), "{}", s.claim);
        assert_eq!(
            r.statement_number("conclusion_lrbp_order", "order"),
            Ok(3.0)
        );
        let t1 = r.statement("table1_orders").unwrap();
        assert_eq!(
            t1.claim_for(&[("method", "MPS-VPM"), ("norm", "L2")]),
            "MPS-VPM order of convergence, L2 (mean / global)"
        );
    }

    /// Removes `claims.<section>.<key>` (the section a dotted path) from `r`.
    fn without(mut r: Reference, section: &str, key: &str) -> Reference {
        let table = section.split('.').fold(&mut r.claims, |t, name| {
            t.get_mut(name).and_then(toml::Value::as_table_mut).unwrap()
        });
        assert!(table.remove(key).is_some(), "{section}.{key}");
        r
    }

    #[test]
    fn a_missing_claim_is_an_error_naming_the_file_section_key_and_type() {
        let r = without(project_reference(), "irregular", "mps_vpm_l2_mean");
        let e = r.level("mps_vpm").unwrap_err();
        assert_eq!(e.section, "irregular");
        assert_eq!(e.key, "mps_vpm_l2_mean");
        assert_eq!(e.expected, "a number");
        assert_eq!(e.found, None);
        assert!(e.path.ends_with("claims.toml"), "{}", e.path.display());
        let text = e.to_string();
        assert!(
            text.contains("claims.toml")
                && text.contains("`mps_vpm_l2_mean` of section [irregular] is missing")
                && text.contains("expected a number"),
            "{text}"
        );
        assert_eq!(r.levels().unwrap_err(), e, "every listed level is required");
        let r = without(project_reference(), "statement", "mps_vpm_order");
        let e = r.statement("mps_vpm_order").unwrap_err();
        assert_eq!(
            (e.section.as_str(), e.key.as_str()),
            ("statement.mps_vpm_order", "source")
        );
        assert_eq!(
            project_reference()
                .claim_text("nowhere", "key")
                .unwrap_err()
                .section,
            "nowhere"
        );
    }

    #[test]
    fn a_mistyped_claim_is_an_error_naming_what_it_found() {
        let mut r = project_reference();
        let statement = r.claims["statement"]["ls_lrbp_order"].as_table_mut();
        statement.unwrap().insert("order".into(), "2.6".into());
        let e = r.statement_number("ls_lrbp_order", "order").unwrap_err();
        assert_eq!(e.found.as_deref(), Some("string `\"2.6\"`"));
        assert!(
            e.to_string()
                .contains("is string `\"2.6\"`, expected a number"),
            "{e}"
        );
        r.claims["irregular"].as_table_mut().unwrap().insert(
            "mps_lrbp_l2_range".into(),
            toml::Value::Array(vec![0.05.into()]),
        );
        let e = r.level("mps_lrbp").unwrap_err();
        assert_eq!(e.key, "mps_lrbp_l2_range");
        assert!(e.expected.contains("[low, high]"), "{e}");
        r.claims["irregular"].as_table_mut().unwrap().insert(
            "methods".into(),
            toml::Value::Array(vec!["mps_lsmps".into()]),
        );
        assert_eq!(r.levels().unwrap_err().key, "methods");
        let e = r.printed("mean", "mps_sph", "l2").unwrap_err();
        assert_eq!((e.section.as_str(), e.key.as_str()), ("mean", "mps_sph_l2"));
        assert!(
            e.path.ends_with("table1-summary.csv"),
            "{}",
            e.path.display()
        );
    }

    #[test]
    fn malformed_files_are_errors() {
        let dir = std::env::temp_dir().join(format!("bcbench-ref-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("table1.csv"), "grid,nx\n1,21,5\n").unwrap();
        assert!(matches!(
            Reference::load(&dir),
            Err(ReferenceError::Parse { .. })
        ));
        assert!(matches!(
            Reference::load(&dir.join("missing")),
            Err(ReferenceError::Io { .. })
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

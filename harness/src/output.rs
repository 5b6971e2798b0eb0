//! Run tables on disk: `DIR/runs.csv` and `DIR/runs.parquet`, one row per [`RunRecord`].
//!
//! Entry points: [`write_runs`], [`runs_frame`] (the same table as a polars `DataFrame`) and
//! [`read_runs`] (a Parquet file back into records).
//!
//! # note
//! Each file is written to a temporary name in the same directory and renamed into place, so
//! a reader never sees half a table. The columns are [`RunRecord::COLUMNS`]; a JSON column
//! (`diagnostics`, a JSON array of `[name, value]` pairs) is stored as its text.

use std::fs::File;
use std::path::{Path, PathBuf};

use polars::prelude::*;

use crate::record::Column as RecordColumn;
use crate::{Cell, ColumnKind, RunRecord};

/// An output that could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file-system operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path involved.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Polars could not build, write or read the table.
    #[error("{}: {source}", path.display())]
    Table {
        /// The file involved.
        path: PathBuf,
        /// The polars error.
        source: PolarsError,
    },
    /// A table read back does not have the expected columns.
    #[error("{}: {message}", path.display())]
    Format {
        /// The file involved.
        path: PathBuf,
        /// What is missing or malformed.
        message: String,
    },
}

/// The files [`write_runs`] produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFiles {
    /// `DIR/runs.csv`.
    pub csv: PathBuf,
    /// `DIR/runs.parquet`.
    pub parquet: PathBuf,
}

/// The cells of one column as a polars column of the column's storage type.
fn column(c: &RecordColumn, cells: Vec<Cell>) -> Column {
    let name = c.name.into();
    // A cell of another kind cannot occur (`RunRecord::cells` follows the columns); it
    // would be stored as empty.
    match c.kind {
        ColumnKind::F64 => Column::new(
            name,
            pick(cells, |x| match x {
                Cell::F64(v) => v,
                _ => None,
            }),
        ),
        ColumnKind::U64 => Column::new(
            name,
            pick(cells, |x| match x {
                Cell::U64(v) => v,
                _ => None,
            }),
        ),
        ColumnKind::Str | ColumnKind::Status | ColumnKind::Json => Column::new(
            name,
            pick(cells, |x| match x {
                Cell::Str(s) => s,
                _ => String::new(),
            }),
        ),
    }
}

/// The value `of` each cell.
fn pick<T>(cells: Vec<Cell>, of: impl Fn(Cell) -> T) -> Vec<T> {
    cells.into_iter().map(of).collect()
}

/// The records as a table with one column per [`RunRecord::COLUMNS`] entry, in field order.
pub fn runs_frame(records: &[RunRecord]) -> Result<DataFrame, PolarsError> {
    let mut rows: Vec<_> = records.iter().map(|r| r.cells().into_iter()).collect();
    let columns = RunRecord::COLUMNS
        .iter()
        .map(|c| column(c, rows.iter_mut().filter_map(Iterator::next).collect()))
        .collect();
    DataFrame::new(records.len(), columns)
}

/// Writes `bytes` produced by `write` to `path` through a temporary file in the same
/// directory, then renames it into place.
fn atomically(
    path: &Path,
    write: impl FnOnce(&mut File) -> Result<(), PolarsError>,
) -> Result<(), OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let mut file = File::create(&tmp).map_err(io)?;
    if let Err(source) = write(&mut file) {
        let _ = std::fs::remove_file(&tmp);
        return Err(OutputError::Table {
            path: path.to_path_buf(),
            source,
        });
    }
    file.sync_all().map_err(io)?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(io)
}

/// Writes `dir/runs.csv` and `dir/runs.parquet` (creating `dir`), each atomically.
pub fn write_runs(dir: &Path, records: &[RunRecord]) -> Result<OutputFiles, OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let files = OutputFiles {
        csv: dir.join("runs.csv"),
        parquet: dir.join("runs.parquet"),
    };
    let mut frame = runs_frame(records).map_err(|source| OutputError::Table {
        path: files.csv.clone(),
        source,
    })?;
    atomically(&files.csv, |f| CsvWriter::new(f).finish(&mut frame))?;
    atomically(&files.parquet, |f| {
        ParquetWriter::new(f).finish(&mut frame).map(|_| ())
    })?;
    Ok(files)
}

/// Reads a `runs.parquet` written by [`write_runs`] back into records.
pub fn read_runs(path: &Path) -> Result<Vec<RunRecord>, OutputError> {
    let table = |source| OutputError::Table {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(|source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let df = ParquetReader::new(file).finish().map_err(table)?;
    let format = |message: String| OutputError::Format {
        path: path.to_path_buf(),
        message,
    };
    let mut columns = Vec::with_capacity(RunRecord::COLUMNS.len());
    for c in RunRecord::COLUMNS {
        let col = df.column(c.name).map_err(table)?;
        let cells: Vec<Cell> = match c.kind {
            ColumnKind::F64 => col.f64().map_err(table)?.iter().map(Cell::F64).collect(),
            ColumnKind::U64 => col.u64().map_err(table)?.iter().map(Cell::U64).collect(),
            ColumnKind::Str | ColumnKind::Status | ColumnKind::Json => {
                let ca = col.str().map_err(table)?;
                ca.iter()
                    .map(|v| Cell::Str(v.unwrap_or_default().to_string()))
                    .collect()
            }
        };
        columns.push(cells.into_iter());
    }
    (0..df.height())
        .map(|i| {
            let cells = columns.iter_mut().filter_map(Iterator::next).collect();
            RunRecord::from_cells(cells).map_err(|e| format(format!("row {i}: {e}")))
        })
        .collect()
}

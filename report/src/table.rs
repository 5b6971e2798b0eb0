//! [`Table`], a small column store: it renders itself as Markdown and converts to a polars
//! `DataFrame` for the CSV and Parquet files ([`Table::write`]).

use std::io::Cursor;
use std::path::{Path, PathBuf};

use polars::prelude::*;

use crate::OutputError;

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Cells {
    /// Text.
    Text(Vec<String>),
    /// Numbers; `None` is a missing value.
    Float(Vec<Option<f64>>),
    /// Counts; `None` is a missing value.
    Count(Vec<Option<u64>>),
}

impl Cells {
    fn len(&self) -> usize {
        match self {
            Self::Text(v) => v.len(),
            Self::Float(v) => v.len(),
            Self::Count(v) => v.len(),
        }
    }

    fn markdown(&self, row: usize) -> String {
        match self {
            Self::Text(v) => v[row].replace('|', "\\|"),
            Self::Float(v) => v[row].map_or_else(|| "–".into(), format_number),
            Self::Count(v) => v[row].map_or_else(|| "–".into(), |c| c.to_string()),
        }
    }
}

/// A number with four significant digits: plain between 10⁻³ and 10⁵, scientific otherwise.
pub fn format_number(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "NaN".into()
        } else {
            v.to_string()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A named table: columns of equal length, a title and notes.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// File stem: the table is written as `<name>.csv`, `.parquet` and `.md`.
    pub name: String,
    /// One-line title.
    pub title: String,
    /// The columns, in order.
    pub columns: Vec<(String, Cells)>,
    /// Lines printed under the table (how a column was computed, what a symbol means).
    pub notes: Vec<String>,
}

/// The files [`Table::write`] produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TableFiles {
    /// `<name>.csv`.
    pub csv: PathBuf,
    /// `<name>.parquet`.
    pub parquet: PathBuf,
    /// `<name>.md`.
    pub markdown: PathBuf,
}

impl Table {
    /// An empty table.
    pub fn new(name: &str, title: &str) -> Self {
        Self {
            name: name.into(),
            title: title.into(),
            columns: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Appends a text column.
    pub fn text(mut self, name: &str, values: Vec<String>) -> Self {
        self.columns.push((name.into(), Cells::Text(values)));
        self
    }

    /// Appends a number column.
    pub fn float(mut self, name: &str, values: Vec<Option<f64>>) -> Self {
        self.columns.push((name.into(), Cells::Float(values)));
        self
    }

    /// Appends a count column.
    pub fn count(mut self, name: &str, values: Vec<Option<u64>>) -> Self {
        self.columns.push((name.into(), Cells::Count(values)));
        self
    }

    /// Appends a note.
    pub fn note(mut self, text: &str) -> Self {
        self.notes.push(text.into());
        self
    }

    /// Rows (the length of the first column).
    pub fn height(&self) -> usize {
        self.columns.first().map_or(0, |c| c.1.len())
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&Cells> {
        self.columns.iter().find(|c| c.0 == name).map(|c| &c.1)
    }

    /// The number in column `name`, row `row`.
    pub fn number(&self, name: &str, row: usize) -> Option<f64> {
        match self.column(name)? {
            Cells::Float(v) => v.get(row).copied().flatten(),
            Cells::Count(v) => v.get(row).copied().flatten().map(|c| c as f64),
            Cells::Text(_) => None,
        }
    }

    /// The text in column `name`, row `row`.
    pub fn text_at(&self, name: &str, row: usize) -> Option<&str> {
        match self.column(name)? {
            Cells::Text(v) => v.get(row).map(String::as_str),
            _ => None,
        }
    }

    /// The table as a polars `DataFrame`.
    pub fn frame(&self) -> PolarsResult<DataFrame> {
        let columns: Vec<Column> = self
            .columns
            .iter()
            .map(|(name, cells)| match cells {
                Cells::Text(v) => Column::new(name.as_str().into(), v.clone()),
                Cells::Float(v) => Column::new(name.as_str().into(), v.clone()),
                Cells::Count(v) => Column::new(name.as_str().into(), v.clone()),
            })
            .collect();
        DataFrame::new(self.height(), columns)
    }

    /// The rows as a Markdown table, without title or notes.
    pub fn markdown_rows(&self) -> String {
        let mut out = String::new();
        let names: Vec<&str> = self.columns.iter().map(|c| c.0.as_str()).collect();
        out.push_str(&format!("| {} |\n", names.join(" | ")));
        let align: Vec<&str> = self
            .columns
            .iter()
            .map(|c| match c.1 {
                Cells::Text(_) => ":---",
                _ => "---:",
            })
            .collect();
        out.push_str(&format!("|{}|\n", align.join("|")));
        for row in 0..self.height() {
            let cells: Vec<String> = self.columns.iter().map(|c| c.1.markdown(row)).collect();
            out.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
        out
    }

    /// The table as a Markdown document: title, rows, notes.
    pub fn markdown(&self) -> String {
        let mut out = format!("# {}\n\n{}", self.title, self.markdown_rows());
        if !self.notes.is_empty() {
            out.push('\n');
            for n in &self.notes {
                out.push_str(&format!("- {n}\n"));
            }
        }
        out
    }

    /// Writes `dir/<name>.csv`, `.parquet` and `.md`, each atomically.
    pub fn write(&self, dir: &Path) -> Result<TableFiles, OutputError> {
        let files = TableFiles {
            csv: dir.join(format!("{}.csv", self.name)),
            parquet: dir.join(format!("{}.parquet", self.name)),
            markdown: dir.join(format!("{}.md", self.name)),
        };
        let table = |path: &Path| {
            let path = path.to_path_buf();
            move |source| OutputError::Table { path, source }
        };
        let mut frame = self.frame().map_err(table(&files.csv))?;
        let mut csv = Vec::new();
        CsvWriter::new(&mut csv)
            .finish(&mut frame)
            .map_err(table(&files.csv))?;
        let mut parquet = Cursor::new(Vec::new());
        ParquetWriter::new(&mut parquet)
            .finish(&mut frame)
            .map_err(table(&files.parquet))?;
        for (path, bytes) in [
            (&files.csv, csv),
            (&files.parquet, parquet.into_inner()),
            (&files.markdown, self.markdown().into_bytes()),
        ] {
            crate::write_atomic(path, &bytes).map_err(|source| OutputError::Io {
                path: path.clone(),
                source,
            })?;
        }
        Ok(files)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(format_number(1.96642), "1.966");
        assert_eq!(format_number(0.045657), "0.04566");
        assert_eq!(format_number(123.456), "123.5");
        assert_eq!(format_number(3.2898e-4), "3.290e-4");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(-2.5), "-2.500");
    }

    #[test]
    fn markdown_and_files() {
        let t = Table::new("demo", "Demo")
            .text("method", vec!["a|b".into(), "c".into()])
            .float("l2", vec![Some(0.5), None])
            .count("n", vec![Some(3), Some(4)])
            .note("a note");
        let md = t.markdown();
        assert!(md.contains("| a\\|b | 0.5000 | 3 |"), "{md}");
        assert!(md.contains("| c | – | 4 |"), "{md}");
        assert!(md.ends_with("- a note\n"));
        let dir = std::env::temp_dir().join(format!("bcbench-tables-{}", std::process::id()));
        let files = t.write(&dir).unwrap();
        let csv = std::fs::read_to_string(&files.csv).unwrap();
        assert_eq!(csv.lines().next(), Some("method,l2,n"));
        let df = ParquetReader::new(std::fs::File::open(&files.parquet).unwrap())
            .finish()
            .unwrap();
        assert_eq!(df.shape(), (2, 3));
        assert_eq!(df.column("l2").unwrap().f64().unwrap().get(0), Some(0.5));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

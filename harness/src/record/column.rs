//! The columns of a run table, generated from the one definition of [`crate::RunRecord`].
//!
//! [`run_record!`](crate::record) declares the record's fields once, with their docs; from
//! that list it derives the struct, its [`Column`] table (`RunRecord::COLUMNS`) and the
//! conversions of a record to and from its row of [`Cell`]s. Each field type says, through
//! [`Field`], which [`ColumnKind`] it is stored as and whether it may be empty. The table
//! writer, the Parquet reader, the MCAP JSON reader and the JSON Schema all iterate over the
//! columns, so adding a field to the record is one line.

use serde_json::{Value, json};

use crate::Status;

/// How a column is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColumnKind {
    /// Text.
    Str,
    /// A 64-bit float.
    F64,
    /// An unsigned 64-bit integer.
    U64,
    /// A [`Status`], stored as its name.
    Status,
    /// A value stored as JSON text in the tables and as JSON in the run log.
    Json,
}

impl ColumnKind {
    /// The kind's name: `str`, `f64`, `u64`, `status`, `json`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Str => "str",
            Self::F64 => "f64",
            Self::U64 => "u64",
            Self::Status => "status",
            Self::Json => "json",
        }
    }
}

/// One column of a run table: one field of [`crate::RunRecord`].
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// Column name (the field name).
    pub name: &'static str,
    /// The field's documentation, as written above it.
    pub doc: &'static str,
    /// How it is stored.
    pub kind: ColumnKind,
    /// Whether a cell may be empty (`None`).
    pub nullable: bool,
    /// The JSON Schema of the field's JSON form, without its description.
    pub json_schema: fn() -> Value,
}

impl Column {
    /// The documentation as one line of plain text: the doc lines joined, intra-doc link
    /// brackets removed.
    pub fn description(&self) -> String {
        let text = self.doc.split_whitespace().collect::<Vec<_>>().join(" ");
        text.replace("[`", "`").replace("`]", "`")
    }
}

/// One cell of a run table. Texts, statuses and JSON values are [`Cell::Str`].
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text.
    Str(String),
    /// A float; `None` when empty.
    F64(Option<f64>),
    /// A count; `None` when empty.
    U64(Option<u64>),
}

/// A cell that does not fit its column.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("column `{column}`: {message}")]
pub struct CellError {
    /// The column.
    pub column: &'static str,
    /// What is wrong.
    pub message: String,
}

/// A type a [`crate::RunRecord`] field can have: how it is stored and converted.
pub trait Field: Sized {
    /// How it is stored.
    const KIND: ColumnKind;
    /// Whether a cell may be empty.
    const NULLABLE: bool;
    /// Its cell.
    fn to_cell(&self) -> Cell;
    /// The value of a cell; an empty cell of a plain number reads as NaN (floats) or 0.
    fn from_cell(cell: Cell) -> Result<Self, String>;
    /// The JSON Schema of its JSON form (without a description).
    fn json_schema() -> Value;
}

fn mismatch(expected: &str, cell: &Cell) -> String {
    format!("expected {expected}, found {cell:?}")
}

fn text(cell: Cell) -> Result<String, String> {
    match cell {
        Cell::Str(s) => Ok(s),
        other => Err(mismatch("text", &other)),
    }
}

impl Field for String {
    const KIND: ColumnKind = ColumnKind::Str;
    const NULLABLE: bool = false;
    fn to_cell(&self) -> Cell {
        Cell::Str(self.clone())
    }
    fn from_cell(cell: Cell) -> Result<Self, String> {
        text(cell)
    }
    fn json_schema() -> Value {
        json!({ "type": "string" })
    }
}

/// [`Field`] for a nullable column of `$t`: the cell `Cell::$variant` holds the `Option`
/// itself (empty for `None`); any other cell is a mismatch, reported as `$what` expected.
macro_rules! nullable_field {
    ($t:ty, $variant:ident, $what:literal, $schema:tt) => {
        impl Field for Option<$t> {
            const KIND: ColumnKind = ColumnKind::$variant;
            const NULLABLE: bool = true;
            fn to_cell(&self) -> Cell {
                Cell::$variant(*self)
            }
            fn from_cell(cell: Cell) -> Result<Self, String> {
                match cell {
                    Cell::$variant(v) => Ok(v),
                    other => Err(mismatch($what, &other)),
                }
            }
            fn json_schema() -> Value {
                json!($schema)
            }
        }
    };
}

nullable_field!(f64, F64, "a number", { "type": ["number", "null"] });
nullable_field!(u64, U64, "a count", { "type": ["integer", "null"], "minimum": 0 });

/// [`Field`] for a plain `$t`, written as a cell that is never empty and read as the nullable
/// column of `$t`, an empty cell as `$empty`.
macro_rules! plain_field {
    ($t:ty, $variant:ident, $empty:expr, $schema:tt) => {
        impl Field for $t {
            const KIND: ColumnKind = ColumnKind::$variant;
            const NULLABLE: bool = false;
            fn to_cell(&self) -> Cell {
                Cell::$variant(Some(*self))
            }
            fn from_cell(cell: Cell) -> Result<Self, String> {
                Ok(Option::<$t>::from_cell(cell)?.unwrap_or($empty))
            }
            fn json_schema() -> Value {
                json!($schema)
            }
        }
    };
}

// JSON has no NaN, so a non-finite float comes back from a log as an empty cell, read as NaN.
plain_field!(f64, F64, f64::NAN, { "type": "number" });
plain_field!(u64, U64, 0, { "type": "integer", "minimum": 0 });

impl Field for Status {
    const KIND: ColumnKind = ColumnKind::Status;
    const NULLABLE: bool = false;
    fn to_cell(&self) -> Cell {
        Cell::Str(self.as_str().to_string())
    }
    fn from_cell(cell: Cell) -> Result<Self, String> {
        let name = text(cell)?;
        Status::ALL
            .into_iter()
            .find(|s| s.as_str() == name)
            .ok_or_else(|| format!("unknown status `{name}`"))
    }
    fn json_schema() -> Value {
        json!({ "enum": Status::ALL.map(|s| s.as_str()) })
    }
}

/// Named scalars, stored as a JSON array of `[name, value]` pairs (a non-finite value as
/// `null`, read back as NaN).
impl Field for Vec<(String, f64)> {
    const KIND: ColumnKind = ColumnKind::Json;
    const NULLABLE: bool = false;
    fn to_cell(&self) -> Cell {
        Cell::Str(serde_json::to_string(self).unwrap_or_else(|_| "[]".into()))
    }
    fn from_cell(cell: Cell) -> Result<Self, String> {
        let pairs: Vec<(String, Option<f64>)> = serde_json::from_str(&text(cell)?)
            .map_err(|e| format!("not JSON [name, value] pairs: {e}"))?;
        Ok(pairs
            .into_iter()
            .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
            .collect())
    }
    fn json_schema() -> Value {
        json!({
            "type": "array",
            "items": {
                "type": "array",
                "prefixItems": [{ "type": "string" }, { "type": ["number", "null"] }],
                "minItems": 2,
                "maxItems": 2
            }
        })
    }
}

/// The cell of a JSON value of a column of `kind` (as serde_json writes a record: a
/// non-finite float as `null`, a JSON column as itself).
pub fn cell_from_json(kind: ColumnKind, value: &Value) -> Result<Cell, String> {
    let wrong = |what: &str| format!("expected {what}, found `{value}`");
    match kind {
        ColumnKind::Str | ColumnKind::Status => value
            .as_str()
            .map(|s| Cell::Str(s.to_string()))
            .ok_or_else(|| wrong("a string")),
        ColumnKind::Json => Ok(Cell::Str(value.to_string())),
        ColumnKind::F64 if value.is_null() => Ok(Cell::F64(None)),
        ColumnKind::F64 => value
            .as_f64()
            .map(|v| Cell::F64(Some(v)))
            .ok_or_else(|| wrong("a number")),
        ColumnKind::U64 if value.is_null() => Ok(Cell::U64(None)),
        ColumnKind::U64 => value
            .as_u64()
            .map(|v| Cell::U64(Some(v)))
            .ok_or_else(|| wrong("a non-negative integer")),
    }
}

/// Declares the run record once: the struct with its field docs, its [`Column`] table and
/// its conversions to and from a row of [`Cell`]s. A field's type must implement [`Field`].
macro_rules! run_record {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[doc = $doc:literal])* pub $field:ident : $ty:ty, )*
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $( $(#[doc = $doc])* pub $field: $ty, )*
        }

        impl $name {
            /// The columns of a run table, one per field, in field order.
            pub const COLUMNS: &'static [$crate::record::Column] = &[
                $( $crate::record::Column {
                    name: stringify!($field),
                    doc: concat!($($doc, "\n"),*),
                    kind: <$ty as $crate::record::Field>::KIND,
                    nullable: <$ty as $crate::record::Field>::NULLABLE,
                    json_schema: <$ty as $crate::record::Field>::json_schema,
                }, )*
            ];

            /// The record's cells, in column order.
            pub fn cells(&self) -> Vec<$crate::record::Cell> {
                vec![ $( $crate::record::Field::to_cell(&self.$field), )* ]
            }

            /// A record from its cells in column order.
            pub fn from_cells(
                cells: Vec<$crate::record::Cell>,
            ) -> Result<Self, $crate::record::CellError> {
                let mut cells = cells.into_iter();
                Ok(Self {
                    $( $field: {
                        let column = stringify!($field);
                        let cell = cells.next().ok_or_else(|| $crate::record::CellError {
                            column,
                            message: "missing".into(),
                        })?;
                        $crate::record::Field::from_cell(cell).map_err(|message| {
                            $crate::record::CellError { column, message }
                        })?
                    }, )*
                })
            }
        }
    };
}
pub(crate) use run_record;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RunRecord;

    fn sample() -> RunRecord {
        RunRecord {
            experiment: "e".into(),
            n: Some(41),
            dr: None,
            re_factor: f64::NAN,
            seed: 7,
            l2: Some(0.25),
            status: Status::Skipped,
            diagnostics: vec![("a".into(), 1.5), ("b".into(), f64::NAN)],
            ..RunRecord::default()
        }
    }

    #[test]
    fn one_column_per_serialized_field_with_its_kind_and_doc() {
        let v = serde_json::to_value(sample()).unwrap();
        let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        let mut names: Vec<&str> = RunRecord::COLUMNS.iter().map(|c| c.name).collect();
        assert_eq!(names.len(), 53);
        assert_eq!(names[..3], ["experiment", "case_id", "series_id"]);
        keys.sort_unstable();
        names.sort_unstable();
        assert_eq!(keys, names);
        let kind = |name: &str| {
            let c = RunRecord::COLUMNS.iter().find(|c| c.name == name).unwrap();
            (c.kind.as_str(), c.nullable)
        };
        assert_eq!(kind("problem"), ("str", false));
        assert_eq!(kind("n"), ("u64", true));
        assert_eq!(kind("seed"), ("u64", false));
        assert_eq!(kind("l2"), ("f64", true));
        assert_eq!(kind("noise"), ("f64", false));
        assert_eq!(kind("layout"), ("str", false));
        assert_eq!(kind("offset_x"), ("f64", false));
        assert_eq!(kind("status"), ("status", false));
        assert_eq!(kind("diagnostics"), ("json", false));
        let case_id = RunRecord::COLUMNS[1].description();
        assert_eq!(
            case_id,
            "Hex digest of the case's canonical inputs (see `crate::Case::canonical`)."
        );
        assert!(
            RunRecord::COLUMNS
                .iter()
                .all(|c| !c.description().is_empty())
        );
    }

    #[test]
    fn cells_round_trip_and_bad_cells_are_errors() {
        let r = sample();
        let back = RunRecord::from_cells(r.cells()).unwrap();
        assert!(back.re_factor.is_nan() && back.diagnostics[1].1.is_nan());
        let strip = |r: &RunRecord| RunRecord {
            re_factor: 0.0,
            diagnostics: Vec::new(),
            ..r.clone()
        };
        assert_eq!(strip(&back), strip(&r));
        let mut cells = r.cells();
        let status = RunRecord::COLUMNS.iter().position(|c| c.name == "status");
        cells[status.unwrap()] = Cell::Str("maybe".into());
        let e = RunRecord::from_cells(cells).unwrap_err();
        assert_eq!(e.column, "status");
        assert!(e.message.contains("unknown status `maybe`"), "{e}");
        let mut cells = r.cells();
        cells.pop();
        assert_eq!(
            RunRecord::from_cells(cells).unwrap_err().column,
            RunRecord::COLUMNS.last().unwrap().name
        );
        let mut cells = r.cells();
        cells[0] = Cell::F64(None);
        assert!(RunRecord::from_cells(cells).is_err());
    }

    #[test]
    fn json_values_become_cells_of_their_kind() {
        let cell = |k, v: Value| cell_from_json(k, &v);
        assert_eq!(cell(ColumnKind::F64, Value::Null), Ok(Cell::F64(None)));
        assert_eq!(cell(ColumnKind::U64, json!(3)), Ok(Cell::U64(Some(3))));
        assert!(cell(ColumnKind::U64, json!(-3)).is_err());
        assert!(cell(ColumnKind::Str, json!(1)).is_err());
        assert_eq!(
            cell(ColumnKind::Json, json!([["a", null]])),
            Ok(Cell::Str("[[\"a\",null]]".into()))
        );
    }
}

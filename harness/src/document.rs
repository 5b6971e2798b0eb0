//! A parsed TOML document that remembers where every key and value was written, so that each
//! manifest error can name its file, line, column and key.
//!
//! Entry point: [`Document::parse`], then [`Document::root`] and the typed readers of
//! [`Node`] and [`TableNode`].
//!
//! # note
//! Numbers may be written as TOML numbers or as short constant expressions in a string
//! (`"2*pi"`, `"pi/2"`), evaluated with exmex; the constants are `pi`, `tau` and `e`.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::Spanned;
use toml::de::{DeTable, DeValue, ValueDeserializer};

use crate::ManifestError;

/// The constants a number expression may use.
const CONSTANTS: [(&str, f64); 3] = [
    ("pi", std::f64::consts::PI),
    ("tau", std::f64::consts::TAU),
    ("e", std::f64::consts::E),
];

/// A parsed document and its source text.
pub(crate) struct Document<'i> {
    file: PathBuf,
    text: &'i str,
    root: Spanned<DeTable<'i>>,
}

/// One value of the document together with its key path (`problem[0].shape.kind`).
#[derive(Clone)]
pub(crate) struct Node<'d, 'i> {
    doc: &'d Document<'i>,
    value: &'d Spanned<DeValue<'i>>,
    path: String,
}

/// A table of the document whose keys have been checked against the allowed ones.
pub(crate) struct TableNode<'d, 'i> {
    doc: &'d Document<'i>,
    table: &'d DeTable<'i>,
    span: Range<usize>,
    path: String,
}

/// `parent.key`, or `key` at the root.
pub(crate) fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// A number for a message: as written by Rust's shortest round-trip form, but in exponent
/// notation beyond 1e15 and below 1e-5 (`1e300`, not a 301-digit integer).
pub(crate) fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() >= 1e15 || v.abs() < 1e-5) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A backquoted, comma-separated list.
pub(crate) fn list(items: &[&str]) -> String {
    items
        .iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl<'i> Document<'i> {
    /// Parses `text`, read from `file`; a syntax error is located.
    pub(crate) fn parse(file: &Path, text: &'i str) -> Result<Self, ManifestError> {
        match DeTable::parse(text) {
            Ok(root) => Ok(Self {
                file: file.to_path_buf(),
                text,
                root,
            }),
            Err(e) => {
                let span = e.span().unwrap_or(0..0);
                let doc = Self {
                    file: file.to_path_buf(),
                    text,
                    root: Spanned::new(0..0, DeTable::new()),
                };
                Err(doc.error(span, "", format!("TOML syntax error: {}", e.message())))
            }
        }
    }

    /// The top-level table, with its keys checked against `allowed`.
    pub(crate) fn root<'d>(&'d self, allowed: &[&str]) -> Result<TableNode<'d, 'i>, ManifestError> {
        TableNode::new(
            self,
            self.root.get_ref(),
            self.root.span(),
            String::new(),
            allowed,
        )
    }

    /// One-based line and column (in characters) of a byte offset.
    pub(crate) fn position(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = self.text[line_start..offset].chars().count() + 1;
        (line, column)
    }

    /// An error at `span`, about key `key`.
    pub(crate) fn error(&self, span: Range<usize>, key: &str, message: String) -> ManifestError {
        let (line, column) = self.position(span.start);
        ManifestError::Invalid {
            file: self.file.clone(),
            line,
            column,
            key: key.to_string(),
            message,
        }
    }

    /// Turns a deserialization error raised inside the document into a located error: the
    /// key is the deepest key whose entry holds the error's position, refined by an
    /// ``unknown field `x` `` in the message.
    pub(crate) fn serde_error(
        &self,
        e: &toml::de::Error,
        fallback: &Node<'_, 'i>,
    ) -> ManifestError {
        let span = e.span().unwrap_or_else(|| fallback.value.span());
        let message = e.message().trim().to_string();
        let mut path = key_path_at(self.root.get_ref(), span.start, String::new())
            .filter(|p| p.starts_with(fallback.path.as_str()))
            .unwrap_or_else(|| fallback.path.clone());
        let mut at = span.clone();
        if let Some(field) = quoted_after(&message, "unknown field `")
            && let Some((k, _)) = find_entry(self.root.get_ref(), &path, field)
        {
            path = join(&path, field);
            at = k;
        }
        self.error(at, &path, message)
    }
}

/// The text between `prefix` and the next backquote in `message`.
fn quoted_after<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    let start = message.find(prefix)? + prefix.len();
    let len = message[start..].find('`')?;
    Some(&message[start..start + len])
}

/// The key path of the innermost entry whose key or value contains `offset`.
fn key_path_at(table: &DeTable<'_>, offset: usize, path: String) -> Option<String> {
    for (k, v) in table.iter() {
        let here = join(&path, k.get_ref());
        if k.span().contains(&offset) {
            return Some(here);
        }
        if v.span().contains(&offset) || inside(v, offset) {
            return Some(value_path_at(v, offset, here.clone()).unwrap_or(here));
        }
    }
    None
}

/// Whether `offset` lies in any entry below `v` (header tables are spread over the file, so
/// their own span does not cover their entries).
fn inside(v: &Spanned<DeValue<'_>>, offset: usize) -> bool {
    match v.get_ref() {
        DeValue::Table(t) => t.iter().any(|(k, v)| {
            k.span().contains(&offset) || v.span().contains(&offset) || inside(v, offset)
        }),
        DeValue::Array(a) => a
            .iter()
            .any(|v| v.span().contains(&offset) || inside(v, offset)),
        _ => false,
    }
}

fn value_path_at(v: &Spanned<DeValue<'_>>, offset: usize, path: String) -> Option<String> {
    match v.get_ref() {
        DeValue::Table(t) => key_path_at(t, offset, path),
        DeValue::Array(a) => a.iter().enumerate().find_map(|(i, item)| {
            (item.span().contains(&offset) || inside(item, offset)).then(|| {
                let here = format!("{path}[{i}]");
                value_path_at(item, offset, here.clone()).unwrap_or(here)
            })
        }),
        _ => None,
    }
}

/// The key span and value of `path.field`, where `path` may hold `[i]` indices.
fn find_entry<'t, 'i>(
    root: &'t DeTable<'i>,
    path: &str,
    field: &str,
) -> Option<(Range<usize>, &'t Spanned<DeValue<'i>>)> {
    let mut table = root;
    if !path.is_empty() {
        for part in path.split('.') {
            let (name, index) = match part.split_once('[') {
                Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
                None => (part, None),
            };
            let mut v = table.get(name)?;
            if let Some(i) = index {
                v = v.get_ref().as_array()?.get(i)?;
            }
            table = v.get_ref().as_table()?;
        }
    }
    table.get_key_value(field).map(|(k, v)| (k.span(), v))
}

impl<'d, 'i> TableNode<'d, 'i> {
    fn new(
        doc: &'d Document<'i>,
        table: &'d DeTable<'i>,
        span: Range<usize>,
        path: String,
        allowed: &[&str],
    ) -> Result<Self, ManifestError> {
        for (k, _) in table.iter() {
            if !allowed.contains(&k.get_ref().as_ref()) {
                let key = join(&path, k.get_ref());
                let message = format!(
                    "unknown key `{}`; valid keys here: {}",
                    k.get_ref(),
                    list(allowed)
                );
                return Err(doc.error(k.span(), &key, message));
            }
        }
        Ok(Self {
            doc,
            table,
            span,
            path,
        })
    }

    /// The value of `key`, if present.
    pub(crate) fn get(&self, key: &str) -> Option<Node<'d, 'i>> {
        let v = self.table.get(key)?;
        Some(Node {
            doc: self.doc,
            value: v,
            path: join(&self.path, key),
        })
    }

    /// An error about the whole table.
    pub(crate) fn error(&self, message: String) -> ManifestError {
        self.doc.error(self.span.clone(), &self.path, message)
    }

    /// The value of `key`, or an error saying that it is missing and what it should hold.
    pub(crate) fn require(&self, key: &str, what: &str) -> Result<Node<'d, 'i>, ManifestError> {
        self.get(key).ok_or_else(|| {
            self.doc.error(
                self.span.clone(),
                &join(&self.path, key),
                format!("missing key `{key}`: {what}"),
            )
        })
    }
}

impl<'d, 'i> Node<'d, 'i> {
    /// An error about this value.
    pub(crate) fn error(&self, message: String) -> ManifestError {
        self.doc.error(self.value.span(), &self.path, message)
    }

    /// The one-based line where the value starts.
    pub(crate) fn line(&self) -> usize {
        self.doc.position(self.value.span().start).0
    }

    fn wrong_type(&self, expected: &str) -> ManifestError {
        self.error(format!(
            "expected {expected}, found {}",
            self.value.get_ref().type_str()
        ))
    }

    /// Whether the value is a string.
    pub(crate) fn is_str(&self) -> bool {
        self.value.get_ref().is_str()
    }

    /// Whether the value is an array.
    pub(crate) fn is_array(&self) -> bool {
        self.value.get_ref().is_array()
    }

    /// Whether the value is a table.
    pub(crate) fn is_table(&self) -> bool {
        self.value.get_ref().is_table()
    }

    /// The value as a string.
    pub(crate) fn as_str(&self, expected: &str) -> Result<&'d str, ManifestError> {
        match self.value.get_ref() {
            DeValue::String(s) => Ok(s.as_ref()),
            _ => Err(self.wrong_type(expected)),
        }
    }

    /// The value as a finite number: a TOML integer or float, or a constant expression in a
    /// string (`"2*pi"`).
    pub(crate) fn as_number(&self) -> Result<f64, ManifestError> {
        let expected = "a number or a constant expression such as \"2*pi\"";
        let value = match self.value.get_ref() {
            DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
                .map(|v| v as f64)
                .map_err(|e| self.error(format!("integer out of range: {e}")))?,
            DeValue::Float(f) => f
                .as_str()
                .parse::<f64>()
                .map_err(|e| self.error(format!("bad float: {e}")))?,
            DeValue::String(s) => evaluate_constant(s).map_err(|m| self.error(m))?,
            _ => return Err(self.wrong_type(expected)),
        };
        if !value.is_finite() {
            return Err(self.error(format!("expected a finite number, got {value}")));
        }
        Ok(value)
    }

    /// The value as a boolean (`true` or `false`).
    pub(crate) fn as_bool(&self) -> Result<bool, ManifestError> {
        match self.value.get_ref() {
            DeValue::Boolean(b) => Ok(*b),
            _ => Err(self.wrong_type("true or false")),
        }
    }

    /// The value as an integer in `[min, max]`.
    pub(crate) fn as_integer(&self, min: i64, max: i64) -> Result<i64, ManifestError> {
        let DeValue::Integer(i) = self.value.get_ref() else {
            return Err(self.wrong_type("an integer"));
        };
        let v = i64::from_str_radix(i.as_str(), i.radix())
            .map_err(|e| self.error(format!("integer out of range: {e}")))?;
        if v < min || v > max {
            return Err(self.error(format!("must lie in [{min}, {max}], got {v}")));
        }
        Ok(v)
    }

    /// The items of an array, each with its indexed path.
    pub(crate) fn as_array(&self, expected: &str) -> Result<Vec<Node<'d, 'i>>, ManifestError> {
        let DeValue::Array(a) = self.value.get_ref() else {
            return Err(self.wrong_type(expected));
        };
        Ok(a.iter()
            .enumerate()
            .map(|(k, v)| Node {
                doc: self.doc,
                value: v,
                path: format!("{}[{k}]", self.path),
            })
            .collect())
    }

    /// The value as a table whose keys must be among `allowed`.
    pub(crate) fn as_table(&self, allowed: &[&str]) -> Result<TableNode<'d, 'i>, ManifestError> {
        let DeValue::Table(t) = self.value.get_ref() else {
            return Err(self.wrong_type(&format!("a table with keys {}", list(allowed))));
        };
        TableNode::new(self.doc, t, self.value.span(), self.path.clone(), allowed)
    }

    /// The value as a plain TOML table (for plugin parameters).
    pub(crate) fn to_table(&self) -> Result<toml::Table, ManifestError> {
        if !self.is_table() {
            return Err(self.wrong_type("a table of parameters"));
        }
        use serde::Deserialize as _;
        toml::Table::deserialize(self.deserializer()).map_err(|e| self.doc.serde_error(&e, self))
    }

    /// A serde deserializer over this value whose errors carry document spans.
    pub(crate) fn deserializer(&self) -> ValueDeserializer<'i> {
        ValueDeserializer::from(self.value.clone())
    }

    /// Turns a deserialization error raised on this value into a located error.
    pub(crate) fn located(&self, e: &toml::de::Error) -> ManifestError {
        self.doc.serde_error(e, self)
    }
}

/// Evaluates a constant expression such as `"2*pi"` or `"pi/2"` (exmex syntax).
pub(crate) fn evaluate_constant(text: &str) -> Result<f64, String> {
    use exmex::Express;
    let names: Vec<&str> = CONSTANTS.iter().map(|c| c.0).collect();
    let expr = exmex::parse::<f64>(text)
        .map_err(|e| format!("cannot read `{text}` as a number or a constant expression: {e}"))?;
    let mut args = Vec::new();
    for var in expr.var_names() {
        match CONSTANTS.iter().find(|c| c.0 == var) {
            Some(c) => args.push(c.1),
            None => {
                return Err(format!(
                    "`{text}` uses `{var}`; a constant expression may use only {}",
                    list(&names)
                ));
            }
        }
    }
    expr.eval(&args)
        .map_err(|e| format!("cannot evaluate `{text}`: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_expressions() {
        assert_eq!(evaluate_constant("2*pi").unwrap(), std::f64::consts::TAU);
        assert_eq!(
            evaluate_constant("pi/2").unwrap(),
            std::f64::consts::FRAC_PI_2
        );
        assert_eq!(evaluate_constant("tau").unwrap(), std::f64::consts::TAU);
        assert_eq!(evaluate_constant("1.5").unwrap(), 1.5);
        let err = evaluate_constant("2*x").unwrap_err();
        assert!(err.contains("`x`") && err.contains("`pi`"), "{err}");
        assert!(evaluate_constant("2*").is_err());
    }

    #[test]
    fn positions_are_one_based() {
        let text = "a = \"éé\" # note\nb = 2\n";
        let doc = Document::parse(Path::new("m.toml"), text).unwrap();
        assert_eq!(doc.position(0), (1, 1));
        // Columns count characters, not bytes.
        assert_eq!(doc.position(text.find('#').unwrap()), (1, 10));
        assert_eq!(doc.position(text.find("= 2").unwrap()), (2, 3));
    }

    #[test]
    fn key_paths_from_offsets() {
        let text = "[x]\na = 1\n[[p]]\nb = 2\n[[p]]\nc = { d = 3 }\n";
        let doc = Document::parse(Path::new("m.toml"), text).unwrap();
        let at = |needle: &str| {
            key_path_at(
                doc.root.get_ref(),
                text.find(needle).unwrap(),
                String::new(),
            )
        };
        assert_eq!(at("a =").as_deref(), Some("x.a"));
        assert_eq!(at("b =").as_deref(), Some("p[0].b"));
        assert_eq!(at("3").as_deref(), Some("p[1].c.d"));
    }
}

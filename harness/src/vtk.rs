//! VTK export of a run log, for ParaView: one XML PolyData file (`.vtp`) per run with point
//! fields, and a `.pvd` collection that steps through them.
//!
//! Each `.vtp` holds the points of the run's `/fields` message as vertices (z = 0): the
//! discretisation's points, then the treatment's boundary probes. Point data: `p_num`,
//! `p_exact`, `error` (`p_num − p_exact`), `arc_length` (NaN except on probes) and `kind`, an
//! integer with the codes of the log's `/fields` channel metadata `kind_codes`. Field data: the
//! run's identity and results (`case_id`, `series_id`, `experiment`, `problem`, `label`,
//! `boundary`, `interior`, `bc`, `shape`, `solution`, `status`, `n`, `dr`, `seed`,
//! `re_factor`, `noise`, `l2`, `linf`), and the code table as `kind_names` (entry k names
//! code k).
//!
//! Numbers are stored as base64 binary (exact, NaN included), strings as ASCII.
//!
//! The export is one set of its output directory ([`crate::OutputDir`]): written under a
//! staging directory, then the old `runs.pvd` is removed before any piece is replaced, the
//! pieces are put in place, `runs.pvd` last, and [`VTK_SET_FILE`] lists them all. Pieces of
//! an earlier, larger export are removed. A log that sits in a run set must be that set's
//! (checked with [`crate::verify_log_in_set`]).
//!
//! Entry point: [`export_vtk`].

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;

use crate::{
    FIELDS_TOPIC, FileSet, LogError, OutDirError, OutputDir, PROBE_KIND, RunRecord, decode_log,
    decode_metadata, verify_log_in_set, write_atomic,
};

/// The set manifest of an export, written last in its output directory.
pub const VTK_SET_FILE: &str = "vtk-outputs.json";

/// The collection file of an export: its index, put in place last.
const PVD_FILE: &str = "runs.pvd";

/// A log that cannot be exported.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// The log cannot be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The log.
        path: PathBuf,
        /// Why.
        source: LogError,
    },
    /// The output directory cannot be used, or the log's set is incomplete or mixed.
    #[error(transparent)]
    Set(#[from] OutDirError),
    /// A file cannot be written.
    #[error("output file: {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The log's kind code table is missing or does not cover a point's kind.
    #[error("{}: {message}", path.display())]
    Codes {
        /// The log.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// What [`export_vtk`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VtkFiles {
    /// The collection, `OUT/runs.pvd`.
    pub pvd: PathBuf,
    /// One `.vtp` per run with fields, in log order.
    pub pieces: Vec<PathBuf>,
    /// Runs of the log without point fields (failed or skipped), not exported.
    pub without_fields: usize,
}

/// The kind code table of the log's `/fields` channel: name → code.
fn kind_codes(bytes: &[u8], path: &Path) -> Result<BTreeMap<String, i32>, VtkError> {
    let codes = |message: String| VtkError::Codes {
        path: path.to_path_buf(),
        message,
    };
    let read = |source: mcap::McapError| VtkError::Read {
        path: path.to_path_buf(),
        source: LogError::Mcap(source),
    };
    let summary = mcap::Summary::read(bytes).map_err(read)?;
    let Some(summary) = summary else {
        return Ok(BTreeMap::new());
    };
    let Some(channel) = summary.channels.values().find(|c| c.topic == FIELDS_TOPIC) else {
        return Ok(BTreeMap::new());
    };
    let Some(table) = channel.metadata.get("kind_codes") else {
        return Err(codes(format!(
            "the {FIELDS_TOPIC} channel has no `kind_codes` metadata"
        )));
    };
    let table: BTreeMap<String, String> = serde_json::from_str(table)
        .map_err(|e| codes(format!("`kind_codes` is not a JSON object of names: {e}")))?;
    table
        .into_iter()
        .map(|(code, name)| {
            code.parse::<i32>()
                .map(|c| (name, c))
                .map_err(|_| codes(format!("`kind_codes` key `{code}` is not an integer")))
        })
        .collect()
}

/// `text` as XML attribute or element text: markup characters as entities, tab, newline and
/// carriage return as character references (so an attribute keeps them), and characters XML
/// 1.0 cannot hold at all (NUL and the other control characters) as the visible text
/// `\u{XXXX}`.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' | '\n' | '\r' => {
                let _ = write!(out, "&#{};", u32::from(c));
            }
            c if c < ' ' || c == '\u{7f}' || c == '\u{fffe}' || c == '\u{ffff}' => {
                let _ = write!(out, "\\u{{{:04x}}}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out
}

/// A base64 binary block: the byte count as a little-endian u64, then the bytes.
fn binary(bytes: &[u8]) -> String {
    let mut data = Vec::with_capacity(8 + bytes.len());
    data.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
    data.extend_from_slice(bytes);
    BASE64.encode(data)
}

fn f64_array(name: &str, components: usize, values: &[f64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let name = if name.is_empty() {
        String::new()
    } else {
        format!(" Name=\"{}\"", escape(name))
    };
    format!(
        "<DataArray type=\"Float64\"{name} NumberOfComponents=\"{components}\" \
         NumberOfTuples=\"{}\" format=\"binary\">{}</DataArray>\n",
        values.len() / components.max(1),
        binary(&bytes)
    )
}

fn i64_array(name: &str, values: &[i64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    int_array("Int64", name, values.len(), &bytes)
}

fn i32_array(name: &str, values: &[i32]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    int_array("Int32", name, values.len(), &bytes)
}

/// A one-component integer array of VTK type `vtk_type`: `count` values as little-endian
/// `bytes`.
fn int_array(vtk_type: &str, name: &str, count: usize, bytes: &[u8]) -> String {
    format!(
        "<DataArray type=\"{vtk_type}\" Name=\"{}\" NumberOfTuples=\"{count}\" format=\"binary\">{}</DataArray>\n",
        escape(name),
        binary(bytes)
    )
}

/// A string array in VTK's ASCII form: every string as its byte values, each ended by 0.
fn string_array(name: &str, values: &[&str]) -> String {
    let mut codes = String::new();
    for v in values {
        for b in v.bytes() {
            let _ = write!(codes, "{b} ");
        }
        codes.push_str("0 ");
    }
    format!(
        "<DataArray type=\"String\" Name=\"{}\" NumberOfTuples=\"{}\" format=\"ascii\">{}</DataArray>\n",
        escape(name),
        values.len(),
        codes.trim_end()
    )
}

fn field_data(r: &RunRecord, kind_names: &[String]) -> String {
    let mut s = String::from("<FieldData>\n");
    let strings: [(&str, &str); 11] = [
        ("case_id", &r.case_id),
        ("series_id", &r.series_id),
        ("experiment", &r.experiment),
        ("problem", &r.problem),
        ("label", &r.label),
        ("boundary", &r.boundary),
        ("interior", &r.interior),
        ("bc", &r.bc),
        ("shape", &r.shape),
        ("solution", &r.solution),
        ("status", r.status.as_str()),
    ];
    for (name, value) in strings {
        s.push_str(&string_array(name, &[value]));
    }
    let names: Vec<&str> = kind_names.iter().map(String::as_str).collect();
    s.push_str(&string_array("kind_names", &names));
    if let Some(n) = r.n {
        s.push_str(&i64_array("n", &[n as i64]));
    }
    s.push_str(&i64_array("seed", &[r.seed as i64]));
    let nan = f64::NAN;
    for (name, value) in [
        ("dr", r.dr.unwrap_or(nan)),
        ("re_factor", r.re_factor),
        ("noise", r.noise),
        ("l2", r.l2.unwrap_or(nan)),
        ("linf", r.linf.unwrap_or(nan)),
    ] {
        s.push_str(&f64_array(name, 1, &[value]));
    }
    s.push_str("</FieldData>\n");
    s
}

/// The columns of one run's points: fields then probes.
struct Points {
    x: Vec<f64>,
    y: Vec<f64>,
    kind: Vec<String>,
    p_num: Vec<f64>,
    p_exact: Vec<f64>,
    error: Vec<f64>,
    arc_length: Vec<f64>,
}

fn points(f: &crate::RunFields) -> Points {
    let p = &f.probes;
    let np = p.x.len();
    let chain = |a: &[f64], b: &[f64]| a.iter().chain(b).copied().collect::<Vec<f64>>();
    let probe_error: Vec<f64> = p.p_num.iter().zip(&p.p_exact).map(|(a, b)| a - b).collect();
    Points {
        x: chain(&f.x, &p.x),
        y: chain(&f.y, &p.y),
        kind: f
            .kind
            .iter()
            .cloned()
            .chain(std::iter::repeat_n(PROBE_KIND.to_string(), np))
            .collect(),
        p_num: chain(&f.p_num, &p.p_num),
        p_exact: chain(&f.p_exact, &p.p_exact),
        error: chain(&f.error, &probe_error),
        arc_length: f
            .x
            .iter()
            .map(|_| f64::NAN)
            .chain(p.arc_length.iter().copied())
            .collect(),
    }
}

/// The `.vtp` text of one run.
fn polydata(r: &RunRecord, pts: &Points, kinds: &[i32], kind_names: &[String]) -> String {
    let n = pts.x.len();
    let xyz: Vec<f64> = (0..n).flat_map(|i| [pts.x[i], pts.y[i], 0.0]).collect();
    let connectivity: Vec<i64> = (0..n as i64).collect();
    let offsets: Vec<i64> = (1..=n as i64).collect();
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" \
         byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n",
    );
    s.push_str(&field_data(r, kind_names));
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("<PointData Scalars=\"error\">\n");
    s.push_str(&f64_array("p_num", 1, &pts.p_num));
    s.push_str(&f64_array("p_exact", 1, &pts.p_exact));
    s.push_str(&f64_array("error", 1, &pts.error));
    s.push_str(&f64_array("arc_length", 1, &pts.arc_length));
    s.push_str(&i32_array("kind", kinds));
    s.push_str("</PointData>\n<Points>\n");
    s.push_str(&f64_array("Points", 3, &xyz));
    s.push_str("</Points>\n<Verts>\n");
    s.push_str(&i64_array("connectivity", &connectivity));
    s.push_str(&i64_array("offsets", &offsets));
    s.push_str("</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    s
}

/// Whether `name` is a piece of an export (`run-KKKK.vtp`).
fn is_piece(name: &str) -> bool {
    name.strip_prefix("run-")
        .and_then(|n| n.strip_suffix(".vtp"))
        .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
}

/// Writes `out/run-KKKK.vtp` for every run of the log at `log` that has point fields (K is
/// the run's index in the log) and `out/runs.pvd`, the collection of them with the run index
/// as time step, as one set (see the module note). `out` is checked, created and locked
/// before the log is read.
pub fn export_vtk(log: &Path, out: &Path) -> Result<VtkFiles, VtkError> {
    let dir = OutputDir::open(out)?;
    verify_log_in_set(log)?;
    let bytes = crate::read_input(log, crate::InputKind::RUN_LOG)
        .map_err(|e| VtkError::Set(OutDirError::Input(e)))?;
    let runs = decode_log(&bytes).map_err(|source| VtkError::Read {
        path: log.to_path_buf(),
        source,
    })?;
    let code_version = decode_metadata(&bytes)
        .ok()
        .and_then(|mut m| m.remove("source_hash"))
        .unwrap_or_default();
    let codes = kind_codes(&bytes, log)?;
    let max_code = codes.values().copied().max().unwrap_or(-1);
    let mut kind_names = vec![String::new(); usize::try_from(max_code + 1).unwrap_or(0)];
    for (name, &code) in &codes {
        if let Ok(c) = usize::try_from(code) {
            kind_names[c] = name.clone();
        }
    }
    let staging = dir.stage()?;
    let write = |name: &str, text: &str| {
        let path = staging.path().join(name);
        write_atomic(&path, text.as_bytes()).map_err(|source| VtkError::Write {
            path: out.join(name),
            source,
        })
    };
    let mut files = VtkFiles {
        pvd: out.join(PVD_FILE),
        pieces: Vec::new(),
        without_fields: 0,
    };
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" \
         byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (index, (record, fields)) in runs.iter().enumerate() {
        let Some(fields) = fields else {
            files.without_fields += 1;
            continue;
        };
        let pts = points(fields);
        let kinds = pts
            .kind
            .iter()
            .map(|k| {
                codes.get(k).copied().ok_or_else(|| VtkError::Codes {
                    path: log.to_path_buf(),
                    message: format!("kind `{k}` of run {index} is not in `kind_codes`"),
                })
            })
            .collect::<Result<Vec<i32>, _>>()?;
        let name = format!("run-{index:04}.vtp");
        write(&name, &polydata(record, &pts, &kinds, &kind_names))?;
        let _ = writeln!(
            pvd,
            "<DataSet timestep=\"{index}\" group=\"\" part=\"0\" name=\"{}\" file=\"{name}\"/>",
            escape(&format!(
                "{} {} {}",
                record.label, record.problem, record.case_id
            ))
        );
        files.pieces.push(out.join(&name));
    }
    pvd.push_str("</Collection>\n</VTKFile>\n");
    write(PVD_FILE, &pvd)?;
    dir.commit(staging, VTK_SET_FILE, &[PVD_FILE], &is_piece, |files| {
        FileSet {
            kind: "vtk".into(),
            source_hash: code_version,
            files,
        }
    })?;
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_blocks_carry_their_length() {
        let b = BASE64.decode(binary(&[1, 2, 3])).unwrap();
        assert_eq!(&b[..8], &3u64.to_le_bytes());
        assert_eq!(&b[8..], &[1, 2, 3]);
    }

    #[test]
    fn control_characters_never_reach_the_xml_raw() {
        let e = escape("a\nb\0c\u{1}<&\"\t");
        assert_eq!(e, "a&#10;b\\u{0000}c\\u{0001}&lt;&amp;&quot;&#9;");
        assert!(e.chars().all(|c| c >= ' '));
        assert!(is_piece("run-0003.vtp") && is_piece("run-12345.vtp"));
        assert!(!is_piece("run-.vtp") && !is_piece("runs.pvd") && !is_piece("run-1.vtp.x"));
    }

    #[test]
    fn strings_are_byte_codes_ended_by_zero() {
        let s = string_array("a", &["hi", "<"]);
        assert!(s.contains(">104 105 0 60 0<"), "{s}");
        assert!(s.contains("NumberOfTuples=\"2\""));
    }
}

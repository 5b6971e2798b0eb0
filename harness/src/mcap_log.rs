//! Run logs in MCAP (`runs.mcap`): every run of an experiment, readable by any MCAP client.
//!
//! Two channels, each with a JSON Schema (schema encoding `jsonschema`, message encoding
//! `json`):
//!
//! - `/runs` (schema `bcbench.RunRecord`): one [`RunRecord`] per run, with its parameters,
//!   errors (paper Eq. 29–30), diagnostics and timings;
//! - `/fields` (schema `foxglove.PointCloud`): the point values of each successful run, as
//!   packed little-endian fields `x`, `y` (f64), `kind` (u32 code), `p_num`, `p_exact`,
//!   `error`, `arc_length` (f64), base64-encoded. The code table of `kind` is the channel
//!   metadata `kind_codes` (a JSON object from code to name). The treatment's boundary probes
//!   are points of kind `probe` with their arc length; every other point has `arc_length` NaN.
//!
//! A metadata record `bcbench` holds the code version that wrote the log ([`decode_metadata`]).
//!
//! Entry points: [`write_log`] / [`read_log`] (files), [`encode_log`] / [`decode_log`] (bytes),
//! [`inspect`] (one line per run).
//!
//! # note
//! Run k of the log is message k of `/runs` and, if it has fields, the `/fields` message with
//! the same sequence number k; both are logged at k + 1 seconds, so that Foxglove steps through
//! the runs in order. Nothing in the log depends on the wall clock except the recorded timings.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::{RunFields, RunRecord, Status, cell_from_json};

use cloud::{decode_cloud, kind_codes, kind_table, point_cloud};
pub use schema::{point_cloud_schema, record_schema};

mod cloud;
mod schema;

/// Topic of the run records.
pub const RUNS_TOPIC: &str = "/runs";
/// Topic of the point fields.
pub const FIELDS_TOPIC: &str = "/fields";
/// The kind given to boundary probes in `/fields`.
pub const PROBE_KIND: &str = "probe";
/// Name of the log's metadata record.
pub const METADATA_NAME: &str = "bcbench";

/// A run as logged: its record and, for a successful run, its point values.
pub type LoggedRun = (RunRecord, Option<RunFields>);

/// A log that cannot be written or read.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// A file-system operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The MCAP layer failed.
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message is not what its schema says.
    #[error("{0}")]
    Format(String),
}

/// The MCAP bytes of `runs`.
pub fn encode_log(runs: &[LoggedRun], code_version: &str) -> Result<Vec<u8>, LogError> {
    encode_log_with(runs, code_version, &BTreeMap::new())
}

/// The MCAP bytes of `runs`, with `extra` entries in the `bcbench` metadata record (beside
/// `source_hash` and `version`, which they cannot replace).
pub fn encode_log_with(
    runs: &[LoggedRun],
    code_version: &str,
    extra: &BTreeMap<String, String>,
) -> Result<Vec<u8>, LogError> {
    let codes = kind_codes(runs);
    let code_of: BTreeMap<&str, u32> = codes
        .iter()
        .enumerate()
        .map(|(i, k)| (k.as_str(), i as u32))
        .collect();
    let table: serde_json::Map<String, Value> = codes
        .iter()
        .enumerate()
        .map(|(i, k)| (i.to_string(), Value::String(k.clone())))
        .collect();
    let format = |e: serde_json::Error| LogError::Format(e.to_string());
    let mut out = Cursor::new(Vec::new());
    {
        let mut w = mcap::WriteOptions::new()
            .profile("bcbench")
            .create(&mut out)?;
        let record_schema = serde_json::to_vec(&record_schema()).map_err(format)?;
        let cloud_schema = serde_json::to_vec(&point_cloud_schema()).map_err(format)?;
        let rs = w.add_schema("bcbench.RunRecord", "jsonschema", &record_schema)?;
        let cs = w.add_schema("foxglove.PointCloud", "jsonschema", &cloud_schema)?;
        let rc = w.add_channel(rs, RUNS_TOPIC, "json", &BTreeMap::new())?;
        let mut meta = BTreeMap::new();
        meta.insert("kind_codes".to_string(), Value::Object(table).to_string());
        meta.insert(
            "fields".to_string(),
            "x, y, kind, p_num, p_exact, error, arc_length".to_string(),
        );
        let fc = w.add_channel(cs, FIELDS_TOPIC, "json", &meta)?;
        for (index, (record, fields)) in runs.iter().enumerate() {
            let time = (index as u64 + 1) * 1_000_000_000;
            let header = |channel_id| mcap::records::MessageHeader {
                channel_id,
                sequence: index as u32,
                log_time: time,
                publish_time: time,
            };
            let body = serde_json::to_vec(record).map_err(format)?;
            w.write_to_known_channel(&header(rc), &body)?;
            if let Some(f) = fields {
                let body = serde_json::to_vec(&point_cloud(index, f, &code_of)).map_err(format)?;
                w.write_to_known_channel(&header(fc), &body)?;
            }
        }
        let mut info = extra.clone();
        info.insert("source_hash".to_string(), code_version.to_string());
        info.insert("version".to_string(), env!("CARGO_PKG_VERSION").to_string());
        w.write_metadata(&mcap::records::Metadata {
            name: METADATA_NAME.to_string(),
            metadata: info,
        })?;
        w.finish()?;
    }
    Ok(out.into_inner())
}

/// The `bcbench` metadata record of MCAP bytes: `source_hash` (the code version that wrote
/// the log, [`crate::Registry::code_version`]) and `version`; empty if there is none. Every
/// CRC of the file is checked first ([`crate::verify_mcap`]).
pub fn decode_metadata(bytes: &[u8]) -> Result<BTreeMap<String, String>, LogError> {
    crate::verify_mcap(bytes)?;
    let Some(summary) = mcap::Summary::read(bytes)? else {
        return Ok(BTreeMap::new());
    };
    match summary
        .metadata_indexes
        .iter()
        .find(|i| i.name == METADATA_NAME)
    {
        Some(index) => Ok(mcap::read::metadata(bytes, index)?.metadata),
        None => Ok(BTreeMap::new()),
    }
}

/// Writes `runs` to `path` atomically (see [`crate::write_atomic`]).
pub fn write_log(path: &Path, runs: &[LoggedRun], code_version: &str) -> Result<(), LogError> {
    let bytes = encode_log(runs, code_version)?;
    crate::write_atomic(path, &bytes).map_err(|source| LogError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A record from its JSON, column by column ([`RunRecord::COLUMNS`]). serde_json writes
/// non-finite numbers as `null`, so a `null` where the record holds a plain number is read
/// back as NaN.
pub fn record_from_json(v: Value) -> Result<RunRecord, serde_json::Error> {
    fn custom(message: impl std::fmt::Display) -> serde_json::Error {
        serde::de::Error::custom(message)
    }
    let Value::Object(mut obj) = v else {
        return Err(custom("a record is not a JSON object"));
    };
    let cells = RunRecord::COLUMNS
        .iter()
        .map(|c| {
            let value = obj
                .remove(c.name)
                .ok_or_else(|| custom(format!("missing field `{}`", c.name)))?;
            cell_from_json(c.kind, &value).map_err(|e| custom(format!("`{}`: {e}", c.name)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    RunRecord::from_cells(cells).map_err(custom)
}

/// The runs of MCAP bytes written by [`encode_log`], in log order. Every CRC of the file is
/// checked first ([`crate::verify_mcap`]), so a damaged log is an error, never other numbers.
pub fn decode_log(bytes: &[u8]) -> Result<Vec<LoggedRun>, LogError> {
    crate::verify_mcap(bytes)?;
    let mut records: BTreeMap<u32, RunRecord> = BTreeMap::new();
    let mut fields: BTreeMap<u32, RunFields> = BTreeMap::new();
    let mut code_tables: BTreeMap<u16, BTreeMap<u32, String>> = BTreeMap::new();
    for message in mcap::MessageStream::new(bytes)? {
        let message = message?;
        let channel = &message.channel;
        let value: Value = serde_json::from_slice(&message.data)
            .map_err(|e| LogError::Format(format!("{} message is not JSON: {e}", channel.topic)))?;
        match channel.topic.as_str() {
            RUNS_TOPIC => {
                let record = record_from_json(value)
                    .map_err(|e| LogError::Format(format!("/runs message: {e}")))?;
                records.insert(message.sequence, record);
            }
            FIELDS_TOPIC => {
                let codes = match code_tables.entry(channel.id) {
                    std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
                    std::collections::btree_map::Entry::Vacant(e) => {
                        e.insert(kind_table(&channel.metadata)?)
                    }
                };
                let cloud = decode_cloud(&value, codes)?;
                fields.insert(message.sequence, cloud);
            }
            _ => {}
        }
    }
    if let Some(seq) = fields.keys().find(|s| !records.contains_key(s)) {
        return Err(LogError::Format(format!(
            "/fields message {seq} has no /runs record"
        )));
    }
    Ok(records
        .into_iter()
        .map(|(seq, r)| (r, fields.remove(&seq)))
        .collect())
}

/// Reads a log written by [`write_log`].
pub fn read_log(path: &Path) -> Result<Vec<LoggedRun>, LogError> {
    let bytes = std::fs::read(path).map_err(|source| LogError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_log(&bytes)
}

/// One line per run of the log at `path`: boundary/interior, problem, n (or dr), seed, L2
/// error, status.
pub fn inspect(path: &Path) -> Result<String, LogError> {
    let runs = read_log(path)?;
    let mut out = format!(
        "{}: {} runs\n{:<20} {:<14} {:>11} {:>6} {:>11} {:>7}  {}\n",
        path.display(),
        runs.len(),
        "boundary/interior",
        "problem",
        "n",
        "seed",
        "L2",
        "points",
        "status"
    );
    for (r, f) in &runs {
        let n = match (r.n, r.dr) {
            (Some(n), _) => n.to_string(),
            (None, Some(dr)) => format!("dr={dr:.4}"),
            (None, None) => "-".into(),
        };
        let l2 = r.l2.map_or_else(|| "-".into(), |v| format!("{v:.4e}"));
        let status = if r.status == Status::Ok {
            "ok".to_string()
        } else {
            format!("{}: {}", r.status.as_str(), r.message)
        };
        out.push_str(&format!(
            "{:<20} {:<14} {:>11} {:>6} {:>11} {:>7}  {}\n",
            format!("{}/{}", r.boundary, r.interior),
            r.problem,
            n,
            r.seed,
            l2,
            f.as_ref().map_or(0, |f| f.len() + f.probes.x.len()),
            status,
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use base64::Engine as _;
    use base64::engine::general_purpose::STANDARD as BASE64;

    use super::cloud::{FLOAT64, STRIDE, UINT32};
    use super::*;
    use crate::ProbeFields;

    fn record(seed: u64, status: Status) -> RunRecord {
        RunRecord {
            experiment: "e".into(),
            case_id: format!("case{seed}"),
            series_id: "s".into(),
            problem: "box".into(),
            shape: "rectangle(x0=0, y0=0, x1=1, y1=1)".into(),
            solution: "taylor-green(rho=1, nu=1, t=0.0001)".into(),
            bc: "neumann".into(),
            boundary: "lrbp".into(),
            interior: "mps".into(),
            label: "MPS-LRBP".into(),
            boundary_params: "{}".into(),
            interior_params: "{\"a\":1.5}".into(),
            n: Some(41),
            dr: Some(std::f64::consts::PI / 20.0),
            re_factor: 2.1,
            noise: 0.1,
            clearance: 0.5,
            layout: "vertex-centred".into(),
            offset_x: 0.0,
            offset_y: 0.0,
            seed,
            unknowns: Some(1945),
            nnz: None,
            l2: Some(0.1 + 1e-17 * seed as f64),
            linf: Some(1.0 / 3.0),
            boundary_l2: None,
            boundary_linf: None,
            grad_l2: None,
            order_l2: None,
            order_linf: Some(-2.5),
            setup_s: Some(0.25),
            solve_s: Some(1e-300),
            particles_s: Some(0.01),
            discretise_s: None,
            assemble_s: Some(0.125),
            factor_s: Some(0.5),
            iterate_s: None,
            evaluate_s: Some(2e-3),
            solver: "iterative:gmres+amg".into(),
            iterations: Some(17),
            solve_residual: Some(4.5e-11),
            residual: Some(3e-12),
            multiplier: None,
            cond_est: None,
            symmetric: None,
            shift: Some(-0.0),
            status,
            message: String::new(),
            diagnostics: vec![("fluid_particles".into(), 1521.0), ("odd".into(), f64::NAN)],
            host: String::new(),
            slurm_job_id: String::new(),
            slurm_array_job_id: String::new(),
            slurm_array_task_id: String::new(),
        }
    }

    fn fields() -> RunFields {
        let mut f = RunFields::default();
        f.push(0.1, 0.2, "fluid", 1.0, 1.5);
        f.push(-0.3, 0.7, "G", -2.0, -2.25);
        f.push(1.0 / 3.0, 2.0, "band", 1e-9, 0.0);
        f.push(5.0, 6.0, "mirror", 0.5, 0.5);
        f.probes = ProbeFields {
            arc_length: vec![0.0, 0.5],
            x: vec![0.0, 0.5],
            y: vec![0.0, 0.0],
            p_num: vec![0.25, 0.125],
            p_exact: vec![0.2, 0.1],
        };
        f
    }

    fn same(a: &RunRecord, b: &RunRecord) {
        // NaN != NaN: compare the diagnostics by bits, the rest with ==.
        let bits = |r: &RunRecord| -> Vec<(String, u64)> {
            r.diagnostics
                .iter()
                .map(|(k, v)| (k.clone(), v.to_bits()))
                .collect()
        };
        assert_eq!(bits(a), bits(b));
        let strip = |r: &RunRecord| RunRecord {
            diagnostics: Vec::new(),
            ..r.clone()
        };
        assert_eq!(strip(a), strip(b));
    }

    #[test]
    fn round_trip_through_the_mcap_crate() {
        let runs: Vec<LoggedRun> = vec![
            (record(1, Status::Ok), Some(fields())),
            (record(2, Status::Skipped), None),
            (record(3, Status::Ok), Some(RunFields::default())),
        ];
        let bytes = encode_log(&runs, "v1").unwrap();
        let back = decode_log(&bytes).unwrap();
        assert_eq!(back.len(), 3);
        for ((a, fa), (b, fb)) in runs.iter().zip(&back) {
            same(a, b);
            assert_eq!(fa, fb);
        }
        // The low-level view: two channels, JSON messages with JSON Schemas.
        let summary = mcap::Summary::read(&bytes)
            .unwrap()
            .expect("a summary section");
        let mut topics: Vec<(String, String, String, String)> = summary
            .channels
            .values()
            .map(|c| {
                let s = c.schema.as_ref().expect("a schema");
                (
                    c.topic.clone(),
                    c.message_encoding.clone(),
                    s.name.clone(),
                    s.encoding.clone(),
                )
            })
            .collect();
        topics.sort();
        assert_eq!(
            topics,
            [
                (
                    FIELDS_TOPIC.into(),
                    "json".into(),
                    "foxglove.PointCloud".into(),
                    "jsonschema".into()
                ),
                (
                    RUNS_TOPIC.into(),
                    "json".into(),
                    "bcbench.RunRecord".into(),
                    "jsonschema".into()
                ),
            ]
        );
        let stats = summary.stats.expect("statistics");
        assert_eq!(stats.message_count, 5);
        let meta = decode_metadata(&bytes).unwrap();
        assert_eq!(meta["source_hash"], "v1");
    }

    #[test]
    fn point_cloud_layout_and_kind_codes() {
        let runs: Vec<LoggedRun> = vec![(record(1, Status::Ok), Some(fields()))];
        let bytes = encode_log(&runs, "v1").unwrap();
        let message = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(Result::unwrap)
            .find(|m| m.channel.topic == FIELDS_TOPIC)
            .unwrap();
        let codes: BTreeMap<String, String> =
            serde_json::from_str(&message.channel.metadata["kind_codes"]).unwrap();
        let names: Vec<&str> = codes.values().map(String::as_str).collect();
        assert_eq!(names, ["fluid", "band", "G", "mirror", "probe"]);
        let v: Value = serde_json::from_slice(&message.data).unwrap();
        assert_eq!(v["point_stride"], STRIDE);
        let data = BASE64.decode(v["data"].as_str().unwrap()).unwrap();
        assert_eq!(data.len(), 6 * STRIDE, "4 points and 2 probes");
        // Second point: x = −0.3 at offset 0, kind code of `G` (2) at offset 16.
        let p = &data[STRIDE..2 * STRIDE];
        assert_eq!(f64::from_le_bytes(p[0..8].try_into().unwrap()), -0.3);
        assert_eq!(u32::from_le_bytes(p[16..20].try_into().unwrap()), 2);
        assert_eq!(f64::from_le_bytes(p[36..44].try_into().unwrap()), 0.25);
        // Every field named in the layout is in the schema's numeric types.
        for f in v["fields"].as_array().unwrap() {
            assert!(matches!(f["type"].as_u64(), Some(UINT32 | FLOAT64)));
        }
    }

    #[test]
    fn record_schema_names_every_serialized_field() {
        let v = serde_json::to_value(record(1, Status::Ok)).unwrap();
        let keys: BTreeSet<String> = v.as_object().unwrap().keys().cloned().collect();
        let schema = record_schema();
        let props: BTreeSet<String> = schema["properties"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        assert_eq!(keys, props);
    }

    #[test]
    fn corrupt_bytes_are_an_error_not_a_panic() {
        assert!(decode_log(b"definitely not mcap").is_err());
        let bytes = encode_log(&[(record(1, Status::Ok), Some(fields()))], "v1").unwrap();
        assert!(decode_log(&bytes[..bytes.len() / 2]).is_err());
    }

    #[test]
    fn inspect_lists_one_line_per_run() {
        let dir = std::env::temp_dir().join(format!("bcbench-inspect-{}", std::process::id()));
        let path = dir.join("runs.mcap");
        let runs: Vec<LoggedRun> = vec![
            (record(1, Status::Ok), Some(fields())),
            (record(2, Status::Skipped), None),
        ];
        write_log(&path, &runs, "v1").unwrap();
        let text = inspect(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert!(lines[2].starts_with("lrbp/mps") && lines[2].contains("1.0000e-1"));
        assert!(lines[3].contains("skipped"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

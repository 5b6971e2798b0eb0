//! The `/fields` message of a run: its points packed as little-endian fields (`x`, `y`
//! f64; `kind` u32; `p_num`, `p_exact`, `error`, `arc_length` f64) in a `foxglove.PointCloud`,
//! and the way back.
//!
//! # note
//! The boundary probes come after the other points, with kind [`PROBE_KIND`] and their arc
//! length; every other point has `arc_length` NaN. Decoding reads the layout from the
//! message's own `fields`, so it does not assume the offsets it was written with.

use std::collections::{BTreeMap, BTreeSet};

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use serde_json::{Value, json};

use super::{LogError, LoggedRun, PROBE_KIND};
use crate::{ProbeFields, RunFields};

/// Foxglove's numeric type codes (`foxglove.NumericType`) used here.
pub(super) const UINT32: u64 = 5;
pub(super) const FLOAT64: u64 = 8;

/// `(name, byte offset, numeric type)` of every packed field, in order.
const LAYOUT: [(&str, usize, u64); 7] = [
    ("x", 0, FLOAT64),
    ("y", 8, FLOAT64),
    ("kind", 16, UINT32),
    ("p_num", 20, FLOAT64),
    ("p_exact", 28, FLOAT64),
    ("error", 36, FLOAT64),
    ("arc_length", 44, FLOAT64),
];
pub(super) const STRIDE: usize = 52;

/// Every kind in `runs`, numbered: `fluid`, `band`, the others by name, then `probe`.
pub(super) fn kind_codes(runs: &[LoggedRun]) -> Vec<String> {
    let mut others = BTreeSet::new();
    for f in runs.iter().filter_map(|r| r.1.as_ref()) {
        for k in &f.kind {
            if !matches!(k.as_str(), "fluid" | "band" | PROBE_KIND) {
                others.insert(k.clone());
            }
        }
    }
    let mut codes = vec!["fluid".to_string(), "band".to_string()];
    codes.extend(others);
    codes.push(PROBE_KIND.to_string());
    codes
}

fn push_point(data: &mut Vec<u8>, values: [f64; 6], kind: u32) {
    let [x, y, p_num, p_exact, error, arc] = values;
    data.extend_from_slice(&x.to_le_bytes());
    data.extend_from_slice(&y.to_le_bytes());
    data.extend_from_slice(&kind.to_le_bytes());
    for v in [p_num, p_exact, error, arc] {
        data.extend_from_slice(&v.to_le_bytes());
    }
}

/// The `/fields` message of run `index`.
pub(super) fn point_cloud(index: usize, fields: &RunFields, codes: &BTreeMap<&str, u32>) -> Value {
    let probes = &fields.probes;
    let mut data = Vec::with_capacity((fields.len() + probes.x.len()) * STRIDE);
    for i in 0..fields.len() {
        let kind = codes.get(fields.kind[i].as_str()).copied().unwrap_or(0);
        let v = [
            fields.x[i],
            fields.y[i],
            fields.p_num[i],
            fields.p_exact[i],
            fields.error[i],
            f64::NAN,
        ];
        push_point(&mut data, v, kind);
    }
    let probe_code = codes.get(PROBE_KIND).copied().unwrap_or(0);
    for k in 0..probes.x.len() {
        let v = [
            probes.x[k],
            probes.y[k],
            probes.p_num[k],
            probes.p_exact[k],
            probes.p_num[k] - probes.p_exact[k],
            probes.arc_length[k],
        ];
        push_point(&mut data, v, probe_code);
    }
    let layout: Vec<Value> = LAYOUT
        .iter()
        .map(|(name, offset, ty)| json!({ "name": name, "offset": offset, "type": ty }))
        .collect();
    json!({
        "timestamp": { "sec": index + 1, "nsec": 0 },
        "frame_id": "domain",
        "pose": {
            "position": { "x": 0.0, "y": 0.0, "z": 0.0 },
            "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 }
        },
        "point_stride": STRIDE,
        "fields": layout,
        "data": BASE64.encode(&data),
    })
}

/// Reads the packed fields of a `/fields` message back into [`RunFields`].
pub(super) fn decode_cloud(
    msg: &Value,
    codes: &BTreeMap<u32, String>,
) -> Result<RunFields, LogError> {
    let bad = |m: &str| LogError::Format(format!("/fields message: {m}"));
    let stride = msg["point_stride"]
        .as_u64()
        .ok_or_else(|| bad("no point_stride"))? as usize;
    let data = BASE64
        .decode(msg["data"].as_str().ok_or_else(|| bad("no data"))?)
        .map_err(|e| bad(&format!("data is not base64: {e}")))?;
    let layout = msg["fields"].as_array().ok_or_else(|| bad("no fields"))?;
    let field = |name: &str| -> Result<(usize, u64), LogError> {
        layout
            .iter()
            .find(|f| f["name"] == name)
            .and_then(|f| Some((f["offset"].as_u64()? as usize, f["type"].as_u64()?)))
            .ok_or_else(|| bad(&format!("no field `{name}`")))
    };
    if stride == 0 || data.len() % stride != 0 {
        return Err(bad("data length is not a multiple of point_stride"));
    }
    let read = |point: &[u8], (offset, ty): (usize, u64)| -> Result<f64, LogError> {
        let bytes = |n: usize| {
            point
                .get(offset..offset + n)
                .ok_or_else(|| bad("field past the end of a point"))
        };
        match ty {
            UINT32 => Ok(f64::from(u32::from_le_bytes(
                bytes(4)?.try_into().map_err(|_| bad("u32"))?,
            ))),
            FLOAT64 => Ok(f64::from_le_bytes(
                bytes(8)?.try_into().map_err(|_| bad("f64"))?,
            )),
            other => Err(bad(&format!("unsupported numeric type {other}"))),
        }
    };
    let (fx, fy, fk) = (field("x")?, field("y")?, field("kind")?);
    let (fn_, fe, fs) = (field("p_num")?, field("p_exact")?, field("arc_length")?);
    let mut out = RunFields::default();
    let mut probes = ProbeFields::default();
    for point in data.chunks_exact(stride) {
        let code = read(point, fk)? as u32;
        let kind = codes
            .get(&code)
            .ok_or_else(|| bad(&format!("kind code {code} is not in kind_codes")))?;
        let (x, y, p, e) = (
            read(point, fx)?,
            read(point, fy)?,
            read(point, fn_)?,
            read(point, fe)?,
        );
        if kind == PROBE_KIND {
            probes.arc_length.push(read(point, fs)?);
            probes.x.push(x);
            probes.y.push(y);
            probes.p_num.push(p);
            probes.p_exact.push(e);
        } else {
            out.push(x, y, kind, p, e);
        }
    }
    out.probes = probes;
    Ok(out)
}

/// The kind code table of a `/fields` channel, from its metadata.
pub(super) fn kind_table(
    metadata: &BTreeMap<String, String>,
) -> Result<BTreeMap<u32, String>, LogError> {
    let table = metadata
        .get("kind_codes")
        .ok_or_else(|| LogError::Format("/fields has no kind_codes".into()))?;
    let raw: BTreeMap<String, String> =
        serde_json::from_str(table).map_err(|e| LogError::Format(format!("kind_codes: {e}")))?;
    raw.into_iter()
        .map(|(k, v)| k.parse::<u32>().map(|k| (k, v)))
        .collect::<Result<_, _>>()
        .map_err(|e| LogError::Format(format!("kind_codes: {e}")))
}

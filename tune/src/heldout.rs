//! The training set kept apart from what the report judges by: the shapes (by geometry, up
//! to translation, scale and the vertex a polygon starts at), the solutions (by value) and
//! the lattice offsets and their seeds of a training manifest must appear in no judged one.

use bcbench_core::{Piece, Vec2};
use bcbench_harness::{Manifest, ProblemSpec};

/// Points where two solutions are compared: inside the training shapes' bounding boxes and
/// away from any symmetry line.
const PROBES: [[f64; 2]; 5] = [
    [0.37, 0.81],
    [1.93, 2.41],
    [3.17, 0.53],
    [4.71, 3.29],
    [2.6, 5.07],
];

/// A shape up to translation and scale: each vertex relative to the bounding box's centre
/// over its diagonal, with whether the piece that starts there is an arc.
fn signature(p: &ProblemSpec) -> Option<Vec<(Vec2, bool)>> {
    let domain = p.shape.domain().ok()?;
    let (lo, hi) = domain.bbox();
    let centre = (lo + hi) / 2.0;
    let size = (hi - lo).norm();
    let pieces = domain.pieces();
    Some(
        domain
            .vertices()
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let arc = matches!(pieces.get(i), Some(Piece::Arc(_)));
                ((v.position - centre) / size, arc)
            })
            .collect(),
    )
}

/// Whether two shapes are the same up to translation, scale and the starting vertex.
pub fn same_shape(a: &ProblemSpec, b: &ProblemSpec) -> bool {
    let (Some(sa), Some(sb)) = (signature(a), signature(b)) else {
        return false;
    };
    if sa.len() != sb.len() || sa.is_empty() {
        return sa.is_empty() && sb.is_empty();
    }
    let n = sa.len();
    (0..n).any(|shift| {
        (0..n).all(|i| {
            let (pa, arc_a) = sa[i];
            let (pb, arc_b) = sb[(i + shift) % n];
            arc_a == arc_b && (pa - pb).norm() < 1e-6
        })
    })
}

/// Whether two solutions take the same values (relative 1e-9) at five fixed points.
pub fn same_solution(a: &ProblemSpec, b: &ProblemSpec) -> bool {
    let (Ok(sa), Ok(sb)) = (a.solution.build(), b.solution.build()) else {
        return false;
    };
    PROBES.iter().all(|&[x, y]| {
        let x = Vec2::new(x, y);
        let (va, vb) = (sa.value(x), sb.value(x));
        (va - vb).abs() <= 1e-9 * va.abs().max(vb.abs()).max(1e-12)
    })
}

/// The seeds of a manifest's random lattice offsets: `particles.offset.seed` (default 0)
/// of a `{ random = N, seed = S }` table, or each of its `seeds`; empty for explicit offsets.
pub fn offset_seeds(manifest_text: &str) -> Vec<u64> {
    let Ok(doc) = manifest_text.parse::<toml::Table>() else {
        return Vec::new();
    };
    let Some(offset) = doc
        .get("particles")
        .and_then(|p| p.get("offset"))
        .and_then(|o| o.as_table())
    else {
        return Vec::new();
    };
    let int = |v: &toml::Value| v.as_integer().and_then(|i| u64::try_from(i).ok());
    match (offset.get("seed"), offset.get("seeds")) {
        (_, Some(toml::Value::Array(a))) => a.iter().filter_map(int).collect(),
        (Some(s), None) => int(s).into_iter().collect(),
        (None, None) => vec![0],
        _ => Vec::new(),
    }
}

/// Everything of the training manifest (`training`, its text `training_text`) that the
/// judged manifest (`judged`, text `judged_text`) also uses, one line each: a shape, a
/// solution, a lattice offset other than the unshifted lattice, an offset seed.
pub fn overlaps(
    training: &Manifest,
    training_text: &str,
    judged: &Manifest,
    judged_text: &str,
) -> Vec<String> {
    let mut out = Vec::new();
    let (t, j) = (training.file.display(), judged.file.display());
    for tp in &training.problems {
        for jp in &judged.problems {
            if same_shape(tp, jp) {
                out.push(format!(
                    "{t}: the shape of `{}` is that of `{}` in {j}",
                    tp.name, jp.name
                ));
            }
            if same_solution(tp, jp) {
                out.push(format!(
                    "{t}: the solution of `{}` is that of `{}` in {j}",
                    tp.name, jp.name
                ));
            }
        }
    }
    for o in &training.offsets {
        if *o != [0.0, 0.0] && judged.offsets.contains(o) {
            out.push(format!("{t}: the lattice offset {o:?} is used by {j}"));
        }
    }
    let judged_seeds = offset_seeds(judged_text);
    for s in offset_seeds(training_text) {
        if judged_seeds.contains(&s) {
            out.push(format!("{t}: the offset seed {s} is used by {j}"));
        }
    }
    out.sort();
    out.dedup();
    out
}

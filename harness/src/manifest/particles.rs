//! The `[particles]` table: resolutions, support radius, perturbation, seeds, clearance,
//! lattice layouts and offsets.

use std::sync::Arc;

use bcbench_core::{Layout, MAX_OFFSET, Particles, SplitMix64};

use crate::document::{Node, list, number};
use crate::{ManifestError, ParticleSpec, ProblemSpec, Resolution};

/// The fewest lattice sites across a problem, each way: 5 leave 3 × 3 fluid particles on a
/// square.
pub(super) const MIN_SITES_ACROSS: usize = 5;

/// What the `[particles]` table expands to.
pub(super) struct ParticleTables {
    pub resolutions: Vec<Resolution>,
    pub spec: ParticleSpec,
    pub seeds: Vec<u64>,
    pub noises: Vec<f64>,
    pub layouts: Vec<Layout>,
    pub offsets: Vec<[f64; 2]>,
}

/// Reads the table; every resolution is checked against every problem's lattice size (see
/// [`Particles::lattice_size`]), so that one too fine is refused here rather than when the
/// case runs.
pub(super) fn particles(
    node: &Node<'_, '_>,
    problems: &[Arc<ProblemSpec>],
) -> Result<ParticleTables, ManifestError> {
    let t = node.as_table(&[
        "n",
        "dr",
        "re_factor",
        "noise",
        "seeds",
        "clearance",
        "layout",
        "offset",
    ])?;
    let resolutions = match (t.get("n"), t.get("dr")) {
        (Some(_), Some(dr)) => {
            return Err(dr.error("give either `n` or `dr`, not both".into()));
        }
        (None, None) => {
            return Err(t.error(
                "missing key `n` or `dr`: node counts across the width (n = [21, 41]) or \
                 spacings (dr = [0.1, 0.05])"
                    .into(),
            ));
        }
        (Some(n), None) => {
            let items = number_list(&n, "an array of node counts such as [21, 41]")?;
            let mut out = Vec::new();
            for item in &items {
                let v = item.as_integer(i64::MIN, i64::MAX)?;
                if v < MIN_SITES_ACROSS as i64 {
                    return Err(item.error(format!(
                        "n = {v} is too small: at least {MIN_SITES_ACROSS} nodes across are \
                         needed (n = 3 leaves one fluid particle, whose error is zero whatever \
                         the method)"
                    )));
                }
                let r = Resolution::Nodes(v as usize);
                fits(item, &format!("n = {v}"), r, problems)?;
                out.push(r);
            }
            out
        }
        (None, Some(dr)) => {
            let items = number_list(&dr, "an array of spacings such as [0.1, 0.05]")?;
            let mut out = Vec::new();
            for item in &items {
                let v = item.as_number()?;
                if v <= 0.0 {
                    return Err(item.error(format!("dr must be positive, got {}", number(v))));
                }
                let r = Resolution::Spacing(v);
                fits(item, &format!("dr = {}", number(v)), r, problems)?;
                out.push(r);
            }
            out
        }
    };
    for (k, r) in resolutions.iter().enumerate() {
        if resolutions[..k].contains(r) {
            let key = if t.get("n").is_some() { "n" } else { "dr" };
            let node = t.require(key, "")?;
            return Err(node.error(format!("resolution {r:?} is listed twice")));
        }
    }
    let mut spec = ParticleSpec::default();
    if let Some(v) = t.get("re_factor") {
        spec.re_factor = v.as_number()?;
        if spec.re_factor <= 1.0 {
            return Err(v.error(format!(
                "re_factor must exceed 1 (r_e = re_factor·dr must reach the nearest lattice \
                 neighbours), got {}",
                number(spec.re_factor)
            )));
        }
        let most = crate::limits().re_factor;
        if spec.re_factor > most {
            return Err(v.error(format!(
                "re_factor = {} is above the limit of {}: a particle would have about {:.0e} \
                 neighbours and the walls as many layers of particles (the paper uses 2.1); \
                 raise the limit with `--limit re-factor=R` if this is meant",
                number(spec.re_factor),
                number(most),
                std::f64::consts::PI * spec.re_factor * spec.re_factor
            )));
        }
    }
    if let Some(v) = t.get("clearance") {
        spec.clearance = v.as_number()?;
        if !(0.0..1.0).contains(&spec.clearance) {
            return Err(v.error(format!(
                "clearance must lie in [0, 1) (in units of dr), got {}",
                number(spec.clearance)
            )));
        }
    }
    let mut noises = vec![spec.noise];
    if let Some(v) = t.get("noise") {
        noises.clear();
        let items = number_list(
            &v,
            "a radius in units of dr such as 0.1, or a list such as [0.05, 0.1]",
        )?;
        for item in &items {
            let noise = item.as_number()?;
            if noise < 0.0 {
                return Err(item.error(format!(
                    "noise must be >= 0 (a radius in units of dr), got {}",
                    number(noise)
                )));
            }
            if noise > 0.0 && noise >= spec.clearance {
                return Err(item.error(format!(
                    "noise = {} must stay below clearance = {} so that no particle leaves the \
                     domain",
                    number(noise),
                    number(spec.clearance)
                )));
            }
            if noises.contains(&noise) {
                return Err(item.error(format!("noise = {} is listed twice", number(noise))));
            }
            noises.push(noise);
        }
        spec.noise = noises[0];
    }
    let seeds = match t.get("seeds") {
        None => vec![0],
        Some(s) => seeds(&s)?,
    };
    let layouts = match t.get("layout") {
        None => vec![Layout::default()],
        Some(l) => layouts(&l)?,
    };
    let offsets = match t.get("offset") {
        None => vec![[0.0, 0.0]],
        Some(o) => offsets(&o)?,
    };
    Ok(ParticleTables {
        resolutions,
        spec,
        seeds,
        noises,
        layouts,
        offsets,
    })
}

/// `"cell-centred"` or a list of layouts.
fn layouts(node: &Node<'_, '_>) -> Result<Vec<Layout>, ManifestError> {
    let names: Vec<&str> = Layout::ALL.iter().map(|l| l.as_str()).collect();
    let expected = format!("a layout ({}) or a list of them", list(&names));
    let mut out = Vec::new();
    for item in number_list(node, &expected)? {
        let name = item.as_str(&expected)?;
        let Some(layout) = Layout::from_name(name) else {
            return Err(item.error(format!(
                "unknown layout `{name}`; valid layouts: {}",
                list(&names)
            )));
        };
        if out.contains(&layout) {
            return Err(item.error(format!("layout `{name}` is listed twice")));
        }
        out.push(layout);
    }
    Ok(out)
}

/// `[fx, fy]`, a list of such pairs, `{ random = N, seed = S }`: `N` offsets drawn
/// uniformly from `[0, 1)²` by [`SplitMix64`] seeded with `S` (`fx` then `fy`, offset by
/// offset), the same on every machine, or `{ random = N, seeds = [S1, S2, …] }`: `N` such
/// offsets from each seed in turn (at most 10000 in all).
fn offsets(node: &Node<'_, '_>) -> Result<Vec<[f64; 2]>, ManifestError> {
    if node.is_table() {
        let t = node.as_table(&["random", "seed", "seeds"])?;
        let count = t
            .require("random", "the number of random offsets (1 to 10000)")?
            .as_integer(1, 10_000)? as usize;
        let seeds: Vec<u64> = match (t.get("seed"), t.get("seeds")) {
            (Some(s), Some(_)) => {
                return Err(s.error("give `seed` or `seeds`, not both".into()));
            }
            (Some(s), None) => vec![s.as_integer(0, i64::MAX)? as u64],
            (None, Some(list)) => {
                let items = list.as_array("a list of offset seeds such as [2, 3, 4]")?;
                if items.is_empty() || items.len() * count > 10_000 {
                    return Err(list.error(format!(
                        "{} seeds of {count} offsets each: give 1 to {} seeds (10000 offsets \
                         in all)",
                        items.len(),
                        10_000 / count
                    )));
                }
                let mut out: Vec<u64> = Vec::with_capacity(items.len());
                for item in &items {
                    let s = item.as_integer(0, i64::MAX)? as u64;
                    if out.contains(&s) {
                        return Err(item.error(format!("offset seed {s} is listed twice")));
                    }
                    out.push(s);
                }
                out
            }
            (None, None) => vec![0],
        };
        let mut out = Vec::with_capacity(seeds.len() * count);
        for seed in seeds {
            let mut rng = SplitMix64::new(seed);
            out.extend((0..count).map(|_| {
                let fx = rng.next_f64();
                [fx, rng.next_f64()]
            }));
        }
        return Ok(out);
    }
    let expected = "an offset [fx, fy] in units of dr, a list of them, or \
                    { random = 20, seed = 1 }";
    let items = node.as_array(expected)?;
    let pairs = if items.first().is_some_and(|i| i.is_array()) {
        items
    } else {
        vec![node.clone()]
    };
    let mut out: Vec<[f64; 2]> = Vec::new();
    for pair in &pairs {
        let v = pair.as_array(expected)?;
        if v.len() != 2 {
            return Err(pair.error(format!(
                "an offset has two components [fx, fy], got {}",
                v.len()
            )));
        }
        let mut o = [0.0; 2];
        for (slot, item) in o.iter_mut().zip(&v) {
            *slot = item.as_number()?;
            if slot.is_nan() || slot.abs() > MAX_OFFSET {
                return Err(item.error(format!(
                    "an offset component must lie in [-{MAX_OFFSET}, {MAX_OFFSET}] (units of \
                     dr), got {}",
                    number(*slot)
                )));
            }
        }
        // The lattice is periodic in the offset: [1, 1] and [-1, -1] give the lattice of
        // [0, 0].
        let key = |p: [f64; 2]| p.map(|c| (c.rem_euclid(1.0) % 1.0 + 0.0).to_bits());
        if let Some(p) = out.iter().find(|p| key(**p) == key(o)) {
            let same = if p == &o {
                "is listed twice".to_string()
            } else {
                format!(
                    "gives the same lattice as the offset [{}, {}] listed before it (the \
                     lattice repeats every whole spacing); drop one",
                    number(p[0]),
                    number(p[1])
                )
            };
            return Err(pair.error(format!(
                "offset [{}, {}] {same}",
                number(o[0]),
                number(o[1])
            )));
        }
        out.push(o);
    }
    Ok(out)
}

/// Rejects a resolution whose lattice is too large (or not finite) on one of the problems.
fn fits(
    item: &Node<'_, '_>,
    what: &str,
    resolution: Resolution,
    problems: &[Arc<ProblemSpec>],
) -> Result<(), ManifestError> {
    for p in problems {
        // The shapes were validated with their problems.
        let Ok(domain) = p.shape.domain() else {
            continue;
        };
        let size = resolution
            .spacing(&domain)
            .and_then(|dr| Particles::lattice_size(&domain, dr));
        match size {
            Err(e) => {
                return Err(item.error(format!("{what} is unusable on problem `{}`: {e}", p.name)));
            }
            Ok((columns, rows)) if columns.min(rows) < MIN_SITES_ACROSS => {
                return Err(item.error(format!(
                    "{what} gives a lattice of {columns} × {rows} sites on problem `{}`: at \
                     least {MIN_SITES_ACROSS} are needed each way (fewer leave a fluid particle \
                     or two, whose error is zero whatever the method); use a finer resolution",
                    p.name
                )));
            }
            Ok(_) => {}
        }
    }
    Ok(())
}

/// A non-empty array (a single value counts as a one-item list).
fn number_list<'d, 'i>(
    node: &Node<'d, 'i>,
    expected: &str,
) -> Result<Vec<Node<'d, 'i>>, ManifestError> {
    if !node.is_array() {
        return Ok(vec![node.clone()]);
    }
    let items = node.as_array(expected)?;
    if items.is_empty() {
        return Err(node.error(format!("the list is empty; expected {expected}")));
    }
    Ok(items)
}

fn seeds(node: &Node<'_, '_>) -> Result<Vec<u64>, ManifestError> {
    if node.is_table() {
        let t = node.as_table(&["count", "first"])?;
        let count = t
            .require("count", "the number of seeds (>= 1)")?
            .as_integer(1, 1_000_000)?;
        let first = match t.get("first") {
            Some(f) => f.as_integer(0, i64::MAX)?,
            None => 0,
        };
        let last = first
            .checked_add(count - 1)
            .ok_or_else(|| node.error("seed range overflows".into()))?;
        return Ok((first..=last).map(|s| s as u64).collect());
    }
    let items = number_list(
        node,
        "an array of seeds such as [0, 1, 2] or { count = 50, first = 1 }",
    )?;
    let mut out = Vec::new();
    for item in &items {
        let s = item.as_integer(0, i64::MAX)? as u64;
        if out.contains(&s) {
            return Err(item.error(format!("seed {s} is listed twice")));
        }
        out.push(s);
    }
    Ok(out)
}

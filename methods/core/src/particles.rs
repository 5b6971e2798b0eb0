//! Fluid particles: the regular lattice and its seeded random perturbation.
//!
//! The lattice is `origin + dr (i, j)`. Its origin is the lower-left corner of the domain's
//! bounding box, moved by the [`Layout`] and by the spec's `offset` (both in units of `dr`):
//!
//! - [`Layout::VertexCentred`] (the default): sites on the box's walls, where they are then
//!   removed, so the first fluid row of a lattice-aligned wall lies one spacing inside it;
//! - [`Layout::CellCentred`]: sites at `x0 + (i + ½) dr`, so a lattice-aligned wall lies half
//!   a spacing outside the outermost row (the layout mirror and ghost methods are built for).

use crate::{Domain, Error, SplitMix64, Vec2};

/// The most lattice sites [`Particles::lattice`] visits (over the domain's bounding box):
/// 5·10⁷, tens of millions of fluid particles, far beyond what the sparse LU of one case can
/// factorise in memory.
pub const MAX_LATTICE_SITES: usize = 50_000_000;

/// Where the lattice sites sit relative to the domain's bounding box.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// Sites at `x0 + i dr`: on the walls of the bounding box (removed there).
    #[default]
    VertexCentred,
    /// Sites at `x0 + (i + ½) dr`: half a spacing inside the walls of the bounding box.
    CellCentred,
}

impl Layout {
    /// Both layouts, the default first.
    pub const ALL: [Layout; 2] = [Layout::VertexCentred, Layout::CellCentred];

    /// The name used in manifests and tables: `vertex-centred`, `cell-centred`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::VertexCentred => "vertex-centred",
            Self::CellCentred => "cell-centred",
        }
    }

    /// The layout named `name` ([`Layout::as_str`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.as_str() == name)
    }

    /// The shift of the sites from the bounding box's corner, in units of `dr`.
    pub fn shift(self) -> f64 {
        match self {
            Self::VertexCentred => 0.0,
            Self::CellCentred => 0.5,
        }
    }
}

/// The largest lattice offset accepted, in units of `dr`: the lattice is periodic in the
/// offset, so a shift of more than one spacing adds nothing.
pub const MAX_OFFSET: f64 = 1.0;

/// How to lay the fluid particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeSpec {
    /// Lattice spacing `dr`.
    pub dr: f64,
    /// Lattice sites closer than `clearance · dr` to the boundary get no particle. Sites on the
    /// boundary never do: walls belong to the boundary treatment. Default 0.5.
    pub clearance: f64,
    /// Each particle moves uniformly within a disc of radius `noise · dr` around its site
    /// (paper Section 3.2: 0.1). Must be below `clearance`, so no particle leaves Ω.
    pub noise: f64,
    /// Seed of the perturbation.
    pub seed: u64,
    /// Where the sites sit relative to the bounding box. Default [`Layout::VertexCentred`].
    pub layout: Layout,
    /// A further shift of the whole lattice, in units of `dr`, each component in
    /// `[−MAX_OFFSET, MAX_OFFSET]`. Default `[0, 0]`.
    pub offset: [f64; 2],
}

impl LatticeSpec {
    /// A regular lattice of spacing `dr` (no noise, clearance 0.5, vertex-centred, no offset).
    pub fn regular(dr: f64) -> Self {
        Self {
            dr,
            clearance: 0.5,
            noise: 0.0,
            seed: 0,
            layout: Layout::VertexCentred,
            offset: [0.0, 0.0],
        }
    }

    /// The lattice origin for a domain whose bounding box starts at `lo`:
    /// `lo + dr (shift + offset)`, which is `lo` itself for the default layout.
    pub fn origin(&self, lo: Vec2) -> Vec2 {
        let shift = self.layout.shift();
        lo + Vec2::new(
            (shift + self.offset[0]) * self.dr,
            (shift + self.offset[1]) * self.dr,
        )
    }
}

/// The indices `k` with `lo <= origin + k dr <= hi`, up to `1e-9 dr`.
fn site_range(lo: f64, hi: f64, origin: f64, dr: f64) -> std::ops::RangeInclusive<i64> {
    let first = ((lo - origin) / dr - 1e-9).ceil() as i64;
    let last = ((hi - origin) / dr + 1e-9).floor() as i64;
    first..=last
}

/// The fluid particles of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct Particles {
    /// Spacing `dr`.
    pub dr: f64,
    /// Lattice origin ([`LatticeSpec::origin`]): for the default layout the lower-left corner
    /// of the domain's bounding box, so that straight walls along the box carry lattice nodes.
    pub origin: Vec2,
    /// Positions, in lattice order (row by row, `y` then `x`).
    pub positions: Vec<Vec2>,
    /// Lattice indices `(i, j)` of each particle's unperturbed site `origin + dr (i, j)`.
    pub sites: Vec<(i64, i64)>,
    /// The spec they were built from.
    pub spec: LatticeSpec,
}

impl Particles {
    /// Lays particles on the lattice `origin + dr (i, j)` inside `domain`, then perturbs them.
    ///
    /// A site counts as on the wall within `1e-9 dr` of it, and as at the clearance distance
    /// within `1e-9 dr` of it (kept), so that rows at exactly half a spacing from a wall (the
    /// cell-centred layout) do not depend on round-off.
    ///
    /// Deterministic: the draws are taken in lattice order from one [`SplitMix64`] stream.
    pub fn lattice(domain: &Domain, spec: LatticeSpec) -> Result<Self, Error> {
        if !(spec.dr.is_finite() && spec.dr > 0.0) {
            return Err(Error::Parameter {
                name: "dr".into(),
                message: format!("must be a positive number, got {}", spec.dr),
            });
        }
        if !(spec.clearance >= 0.0 && spec.clearance < 1.0) {
            return Err(Error::Parameter {
                name: "clearance".into(),
                message: format!("must lie in [0, 1), got {}", spec.clearance),
            });
        }
        if !(spec.noise >= 0.0 && (spec.noise < spec.clearance || spec.noise == 0.0)) {
            return Err(Error::Parameter {
                name: "noise".into(),
                message: format!(
                    "must be >= 0 and below the wall clearance {} (in units of dr), got {}",
                    spec.clearance, spec.noise
                ),
            });
        }
        check_offset(&spec)?;
        let (lo, hi) = domain.bbox();
        let dr = spec.dr;
        Self::lattice_size(domain, dr)?;
        // A site this close to the boundary counts as on it.
        let on_wall = 1e-9 * dr;
        let min_gap = ((spec.clearance - 1e-9) * dr).max(on_wall);
        let origin = spec.origin(lo);
        let (rows, columns) = (
            site_range(lo.y, hi.y, origin.y, dr),
            site_range(lo.x, hi.x, origin.x, dr),
        );
        let mut rng = SplitMix64::new(spec.seed);
        let mut positions = Vec::new();
        let mut sites = Vec::new();
        for j in rows {
            for i in columns.clone() {
                let site = origin + Vec2::new(i as f64 * dr, j as f64 * dr);
                if domain.signed_distance(site) < min_gap {
                    continue;
                }
                let mut x = site;
                if spec.noise > 0.0 {
                    let r = spec.noise * dr * rng.next_f64().sqrt();
                    let th = std::f64::consts::TAU * rng.next_f64();
                    x += Vec2::new(r * th.cos(), r * th.sin());
                }
                positions.push(x);
                sites.push((i, j));
            }
        }
        if positions.is_empty() {
            return Err(Error::Parameter {
                name: "dr".into(),
                message: format!("dr = {dr} leaves no fluid particle inside the domain"),
            });
        }
        Ok(Self {
            dr,
            origin,
            positions,
            sites,
            spec,
        })
    }

    /// The lattice of spacing `dr` over `domain`'s bounding box: `(columns, rows)` of sites,
    /// `floor(width / dr) + 1` by `floor(height / dr) + 1` (with a 1e-9 slack before the
    /// floor, so that a wall at a whole number of spacings carries sites).
    ///
    /// The counts are computed in floating point and checked before any conversion: a
    /// non-positive or non-finite `dr` is an [`Error::Parameter`], and a lattice of more than
    /// [`MAX_LATTICE_SITES`] sites (including one too large to count) is
    /// [`Error::TooManyParticles`]. [`Particles::lattice`] calls this first, so a harness
    /// can call it to reject a resolution before building anything.
    pub fn lattice_size(domain: &Domain, dr: f64) -> Result<(usize, usize), Error> {
        if !(dr.is_finite() && dr > 0.0) {
            return Err(Error::Parameter {
                name: "dr".into(),
                message: format!("must be a positive number, got {dr}"),
            });
        }
        let (lo, hi) = domain.bbox();
        let columns = ((hi.x - lo.x) / dr + 1e-9).floor() + 1.0;
        let rows = ((hi.y - lo.y) / dr + 1e-9).floor() + 1.0;
        let sites = columns * rows;
        // An infinite or NaN count is too many as well.
        if sites.is_nan() || sites > MAX_LATTICE_SITES as f64 {
            let fraction = domain.area() / ((hi.x - lo.x) * (hi.y - lo.y));
            return Err(Error::TooManyParticles {
                dr,
                sites,
                particles: sites * fraction,
                limit: MAX_LATTICE_SITES,
            });
        }
        Ok((columns as usize, rows as usize))
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Unperturbed position of particle `i`.
    pub fn site_position(&self, i: usize) -> Vec2 {
        let (a, b) = self.sites[i];
        self.origin + Vec2::new(a as f64 * self.dr, b as f64 * self.dr)
    }

    /// The lattice sites that carry no fluid particle and lie at a signed distance of at
    /// least `min_distance` from `domain`'s boundary (negative outside), with that distance,
    /// in lattice order (row by row): the sites on and past the wall where a treatment puts
    /// its wall, dummy or ghost particles. A site sits exactly at `origin + dr (i, j)`.
    pub fn empty_sites(&self, domain: &Domain, min_distance: f64) -> Vec<(Vec2, f64)> {
        let dr = self.dr;
        let reach = (-min_distance).max(0.0);
        let fluid: std::collections::HashSet<(i64, i64)> = self.sites.iter().copied().collect();
        let (lo, hi) = domain.bbox();
        let origin = self.origin;
        let index = |v: f64, o: f64| ((v - o) / dr).floor() as i64;
        let (i0, i1) = (
            index(lo.x - reach, origin.x),
            index(hi.x + reach, origin.x) + 1,
        );
        let (j0, j1) = (
            index(lo.y - reach, origin.y),
            index(hi.y + reach, origin.y) + 1,
        );
        let mut out = Vec::new();
        for j in j0..=j1 {
            for i in i0..=i1 {
                if fluid.contains(&(i, j)) {
                    continue;
                }
                let x = origin + Vec2::new(i as f64 * dr, j as f64 * dr);
                let s = domain.signed_distance(x);
                if s >= min_distance {
                    out.push((x, s));
                }
            }
        }
        out
    }

    /// The spacing giving `n` lattice nodes across the domain's width: `width / (n − 1)`.
    pub fn spacing_for_nodes(domain: &Domain, n: usize) -> Result<f64, Error> {
        if n < 3 {
            return Err(Error::Parameter {
                name: "n".into(),
                message: format!("needs at least 3 nodes across, got {n}"),
            });
        }
        let (lo, hi) = domain.bbox();
        Ok((hi.x - lo.x) / (n - 1) as f64)
    }
}

/// The offset must be finite and within [`MAX_OFFSET`].
fn check_offset(spec: &LatticeSpec) -> Result<(), Error> {
    if spec.offset.iter().all(|f| f.abs() <= MAX_OFFSET) {
        return Ok(());
    }
    Err(Error::Parameter {
        name: "offset".into(),
        message: format!(
            "each component must lie in [-{MAX_OFFSET}, {MAX_OFFSET}] (units of dr), got {:?}",
            spec.offset
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn too_fine_a_lattice_is_refused_before_it_is_laid() {
        let square = shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
        let huge_n = Particles::spacing_for_nodes(&square, 4_000_000_000).unwrap();
        for dr in [huge_n, 1e-300, 5e-324, 1e-4 * 0.99] {
            let err = Particles::lattice(&square, LatticeSpec::regular(dr)).unwrap_err();
            let Error::TooManyParticles {
                sites,
                particles,
                limit,
                ..
            } = err
            else {
                panic!("dr = {dr}: {err}");
            };
            assert!(sites.is_nan() || sites > limit as f64, "dr = {dr}: {sites}");
            assert_eq!(limit, MAX_LATTICE_SITES);
            assert_eq!(sites.is_finite(), particles.is_finite());
            let text = err.to_string();
            assert!(text.contains("limit is 50000000 sites"), "{text}");
        }
        let text = Particles::lattice(&square, LatticeSpec::regular(5e-324))
            .unwrap_err()
            .to_string();
        assert!(text.contains("more than 1.8e308"), "{text}");
        let text = Particles::lattice(&square, LatticeSpec::regular(huge_n))
            .unwrap_err()
            .to_string();
        assert!(text.contains("1.600e19 sites"), "{text}");
        // 7071² sites, just below the limit.
        assert_eq!(
            Particles::lattice_size(&square, 1.0 / 7070.0).unwrap(),
            (7071, 7071)
        );
        assert!(Particles::lattice_size(&square, 0.0).is_err());
        assert!(Particles::lattice_size(&square, f64::NAN).is_err());
    }
}

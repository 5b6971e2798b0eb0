//! The local regular background lattice and its node classes (paper Section 2.2 and 2.4.1,
//! Fig. 1).
//!
//! Nodes sit at `origin + h (i, j)`, with `origin` the fluid lattice origin, so that for
//! `h = dr` they coincide with the fluid lattice sites (and, on the box, fall on the walls).
//! With `s(x)` the signed distance to Γ (positive inside):
//!
//! - **D** (Fig. 1b, 1e): `d_inner·h <= s < s_int + h`; closed by the weak-form balance.
//! - **M** (Fig. 1c): `s >= d_inner·h`, not D, in the 3×3 block of some D node; closed by
//!   the interior scheme over the fluid particles.
//! - **G** (Fig. 1a): `s < d_inner·h` in the 3×3 block of some D node (one layer on or just
//!   outside Γ); closed at its anchor on Γ.
//!
//! One exception: a node inside Ω (`0 < s < d_inner·h`) within `h` of a reflex (concave)
//! vertex is D, not G. Its anchor would sit on a wall next to the vertex, where the balance
//! region is cut by both walls and the node's own weight in its row is a few per cent of the
//! row's largest: the node is then barely determined, and the error near the vertex grew to
//! 20 times its median over lattice offsets (see the crate README).
//!
//! Every node of a D node's block is then an unknown, so the Q2 cell (Fig. 2) centred at
//! any D node is complete. A node within `1e-9 h` of the G/D threshold counts as at it (D or
//! M): on a cell-centred fluid lattice the first row lies at exactly `h/2` from a
//! lattice-aligned wall, and its class must not depend on the round-off of `s`.
//!
//! Entry point: [`Lattice::classify`].
//!
//! # note
//! Signed distances are computed for every node of the bounding box plus a margin of three
//! nodes: O(nodes × pieces).

use bcbench_core::{Domain, Error, Vec2};
use rayon::prelude::*;

/// The class of a background node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Class {
    /// Not part of the background region.
    Inactive,
    /// On or just outside Γ: anchored boundary equation.
    G,
    /// Near the wall inside Ω: weak-form balance over a disc.
    D,
    /// Overlap with the fluid: interior-scheme closure.
    M,
}

impl Class {
    pub(crate) fn label(self) -> &'static str {
        match self {
            Class::Inactive => "inactive",
            Class::G => "G",
            Class::D => "D",
            Class::M => "M",
        }
    }
}

/// Lattice index of a node.
pub(crate) type Site = (i64, i64);

/// The background lattice with the signed distance and class of every node.
#[derive(Debug, Clone)]
pub(crate) struct Lattice {
    origin: Vec2,
    h: f64,
    /// Index of the first column and row.
    lo: Site,
    nx: usize,
    ny: usize,
    distance: Vec<f64>,
    class: Vec<Class>,
}

/// More nodes than this is a parameter error, not an allocation failure.
const MAX_NODES: usize = 50_000_000;

impl Lattice {
    /// Lays the lattice over the domain's bounding box plus three nodes each side and
    /// classifies every node (thresholds `d_inner` and `s_int + h`, see the module doc; the
    /// reflex-vertex exception only with `reflex_d_nodes`).
    pub(crate) fn classify(
        domain: &Domain,
        origin: Vec2,
        h: f64,
        (d_inner, s_int): (f64, f64),
        reflex_d_nodes: bool,
    ) -> Result<Self, Error> {
        let (bmin, bmax) = domain.bbox();
        let margin = 3.0;
        let i0 = ((bmin.x - origin.x) / h).floor() as i64 - margin as i64;
        let j0 = ((bmin.y - origin.y) / h).floor() as i64 - margin as i64;
        let i1 = ((bmax.x - origin.x) / h).ceil() as i64 + margin as i64;
        let j1 = ((bmax.y - origin.y) / h).ceil() as i64 + margin as i64;
        let nx = (i1 - i0 + 1) as usize;
        let ny = (j1 - j0 + 1) as usize;
        if nx.saturating_mul(ny) > MAX_NODES {
            return Err(Error::Parameter {
                name: "h_factor".into(),
                message: format!("the background lattice would have {nx} × {ny} nodes"),
            });
        }
        let mut lat = Self {
            origin,
            h,
            lo: (i0, j0),
            nx,
            ny,
            distance: Vec::new(),
            class: vec![Class::Inactive; nx * ny],
        };
        lat.distance = (0..nx * ny)
            .into_par_iter()
            .map(|k| domain.signed_distance(lat.position(lat.site_of(k))))
            .collect();
        let inner = (d_inner - 1e-9) * h;
        let outer = s_int + h;
        let reflex: Vec<Vec2> = domain
            .vertices()
            .iter()
            .filter(|v| v.interior_angle > std::f64::consts::PI + 1e-9)
            .map(|v| v.position)
            .collect();
        for k in 0..nx * ny {
            let s = lat.distance[k];
            if s >= inner && s < outer {
                lat.class[k] = Class::D;
            } else if reflex_d_nodes && s > 1e-9 * h && s < inner {
                // Inside Ω within h of a reflex vertex: a D node, balanced on its own disc.
                let x = lat.position(lat.site_of(k));
                if reflex.iter().any(|v| (x - *v).norm() < h) {
                    lat.class[k] = Class::D;
                }
            }
        }
        for k in 0..nx * ny {
            if lat.class[k] != Class::D {
                continue;
            }
            let (i, j) = lat.site_of(k);
            for (a, b) in block() {
                let Some(m) = lat.index((i + a, j + b)) else {
                    return Err(Error::Discretisation(format!(
                        "background node ({i}, {j}) has a neighbour outside the lattice"
                    )));
                };
                if lat.class[m] == Class::Inactive {
                    lat.class[m] = if lat.distance[m] >= inner {
                        Class::M
                    } else {
                        Class::G
                    };
                }
            }
        }
        Ok(lat)
    }

    /// Spacing `h`.
    pub(crate) fn h(&self) -> f64 {
        self.h
    }

    /// Number of nodes (all classes).
    pub(crate) fn len(&self) -> usize {
        self.class.len()
    }

    /// Lattice index of storage slot `k` (row by row).
    pub(crate) fn site_of(&self, k: usize) -> Site {
        (
            self.lo.0 + (k % self.nx) as i64,
            self.lo.1 + (k / self.nx) as i64,
        )
    }

    /// Storage slot of a lattice index, if it lies in the lattice.
    pub(crate) fn index(&self, (i, j): Site) -> Option<usize> {
        let (a, b) = (i - self.lo.0, j - self.lo.1);
        (a >= 0 && b >= 0 && (a as usize) < self.nx && (b as usize) < self.ny)
            .then(|| b as usize * self.nx + a as usize)
    }

    /// Position of a lattice index (same arithmetic as the fluid lattice, so that coincident
    /// nodes and sites are bit-identical).
    pub(crate) fn position(&self, (i, j): Site) -> Vec2 {
        self.origin + Vec2::new(i as f64 * self.h, j as f64 * self.h)
    }

    /// Class of slot `k`.
    pub(crate) fn class(&self, k: usize) -> Class {
        self.class[k]
    }

    /// Signed distance of slot `k`.
    pub(crate) fn distance(&self, k: usize) -> f64 {
        self.distance[k]
    }

    /// The lattice index nearest to `x` (rounded).
    pub(crate) fn nearest_site(&self, x: Vec2) -> Site {
        let d = (x - self.origin) / self.h;
        (d.x.round() as i64, d.y.round() as i64)
    }

    /// The D nodes nearest to `target` among the D nodes within `reach` lattice steps (in
    /// each direction) of `around`, in lattice order. Distances equal to within `TIE · h`
    /// are ties and all tied nodes are returned: symmetric candidates (two D nodes equally far
    /// from a G node's target on a 45° wall) must not be split by round-off, or the choice
    /// would change from one node and one resolution to the next. Empty if there is none.
    pub(crate) fn nearest_d(&self, around: Site, reach: i64, target: Vec2) -> Vec<usize> {
        const TIE: f64 = 1e-9;
        let mut found: Vec<(f64, usize)> = Vec::new();
        // Row by row, so candidates come in lattice order.
        for b in -reach..=reach {
            for a in -reach..=reach {
                let Some(m) = self.index((around.0 + a, around.1 + b)) else {
                    continue;
                };
                if self.class[m] == Class::D {
                    found.push(((self.position(self.site_of(m)) - target).norm(), m));
                }
            }
        }
        let best = found.iter().map(|f| f.0).fold(f64::INFINITY, f64::min);
        found
            .into_iter()
            .filter(|f| f.0 <= best + TIE * self.h)
            .map(|f| f.1)
            .collect()
    }
}

/// The offsets of a 3×3 block, in the Q2 node order of [`crate::Q2Cell::offset`].
pub(crate) fn block() -> impl Iterator<Item = (i64, i64)> {
    (0..9).map(crate::Q2Cell::offset)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::shapes;

    #[test]
    fn box_classes_follow_the_distance_bands() {
        // Unit box, h = 0.1, s_int = 0.21: D at s ∈ {0.1, 0.2, 0.3}, M at s = 0.4 (inside
        // the blocks of s = 0.3), G on the walls.
        let d = shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
        let lat = Lattice::classify(&d, Vec2::zeros(), 0.1, (0.5, 0.21), true).unwrap();
        let mut count = std::collections::BTreeMap::new();
        for k in 0..lat.len() {
            let c = lat.class(k);
            *count.entry(c).or_insert(0usize) += 1;
            let s = lat.distance(k);
            match c {
                Class::D => assert!(s > 0.05 && s < 0.31),
                Class::M => assert!((s - 0.4).abs() < 1e-9),
                Class::G => assert!(s.abs() < 1e-9),
                Class::Inactive => {}
            }
        }
        // Walls: 11 × 4 − 4 corners = 40 G nodes. D: rings of side 9, 7, 5 → 32 + 24 + 16.
        // M: the ring of side 3 → 8.
        assert_eq!(count[&Class::G], 40);
        assert_eq!(count[&Class::D], 72);
        assert_eq!(count[&Class::M], 8);
    }

    #[test]
    fn reflex_d_nodes_switch_classifies_near_a_notch_by_distance_alone() {
        // An L-shape whose reflex vertex (1.03, 1.03) lies off the lattice: the node (1, 1)
        // is inside, 0.03 from both walls of the notch, below d_inner · h = 0.05, so it is G
        // by its distance and D by the reflex rule.
        let d = shapes::polygon(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(2.03, 0.0),
            Vec2::new(2.03, 1.03),
            Vec2::new(1.03, 1.03),
            Vec2::new(1.03, 2.03),
            Vec2::new(0.0, 2.03),
        ])
        .unwrap();
        let h = 0.1;
        let with = Lattice::classify(&d, Vec2::zeros(), h, (0.5, 0.21), true).unwrap();
        let without = Lattice::classify(&d, Vec2::zeros(), h, (0.5, 0.21), false).unwrap();
        // The nodes the rule makes D: inside, closer than d_inner · h to the wall, within h
        // of the reflex vertex, and not D by their distance.
        let notch = Vec2::new(1.03, 1.03);
        let made_d: Vec<Site> = (0..with.len())
            .filter(|&k| with.class(k) == Class::D && without.class(k) != Class::D)
            .map(|k| with.site_of(k))
            .collect();
        assert!(!made_d.is_empty(), "the notch puts a node within h of it");
        for &site in &made_d {
            let k = with.index(site).unwrap();
            assert!(with.distance(k) > 0.0 && with.distance(k) < 0.5 * h);
            assert!((with.position(site) - notch).norm() < h);
        }
        // Every other node that changes class lies in the 3×3 block of such a node.
        for k in 0..with.len() {
            let (i, j) = with.site_of(k);
            if with.class(k) != without.class(k) && !made_d.contains(&(i, j)) {
                assert!(
                    made_d
                        .iter()
                        .any(|&(a, b)| (a - i).abs() <= 1 && (b - j).abs() <= 1),
                    "node ({i}, {j}) changed class away from the notch"
                );
            }
        }
    }

    #[test]
    fn cell_centred_rows_at_half_a_spacing_are_all_d() {
        // Nodes at (i + ½) h on a box of n − 1 cells: the rows at s = h/2 sit exactly on the
        // G/D threshold; every one of them is D whatever the round-off of its distance, and
        // the G nodes are the ring outside, at s = −h/2 (and −h/√2 at the corners).
        for n in [21, 41, 81, 161] {
            let w = std::f64::consts::TAU;
            let h = w / (n - 1) as f64;
            let d = shapes::rectangle(0.0, 0.0, w, w).unwrap();
            let origin = Vec2::new(0.5 * h, 0.5 * h);
            let lat = Lattice::classify(&d, origin, h, (0.5, 2.6 * h), true).unwrap();
            let (mut first_row, mut g) = (0, 0);
            for k in 0..lat.len() {
                let s = lat.distance(k);
                if (s - 0.5 * h).abs() < 1e-6 * h {
                    first_row += 1;
                    assert_eq!(lat.class(k), Class::D, "n = {n}, s = {s:e}");
                }
                if lat.class(k) == Class::G {
                    g += 1;
                    let corner = (s + std::f64::consts::FRAC_1_SQRT_2 * h).abs() < 1e-6 * h;
                    assert!(
                        (s + 0.5 * h).abs() < 1e-6 * h || corner,
                        "n = {n}: G at s = {s:e}"
                    );
                }
            }
            assert_eq!(first_row, 4 * (n - 2));
            // The ring outside: n − 1 a side and the four corners.
            assert_eq!(g, 4 * (n - 1) + 4);
        }
    }

    #[test]
    fn indices_round_trip_and_nearest_d() {
        let d = shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
        let lat = Lattice::classify(&d, Vec2::zeros(), 0.1, (0.5, 0.21), true).unwrap();
        for k in [0, 17, lat.len() - 1] {
            assert_eq!(lat.index(lat.site_of(k)), Some(k));
        }
        assert_eq!(lat.index((1000, 0)), None);
        let m = lat.nearest_d((0, 0), 1, Vec2::new(0.0, 0.03));
        assert_eq!(
            m.iter().map(|&k| lat.site_of(k)).collect::<Vec<_>>(),
            [(1, 1)]
        );
        // D nodes (2, 1) and (2, 2) are equidistant from (0.2, 0.15), up to round-off: both
        // are returned, in lattice order, whichever way the rounding goes.
        for target in [Vec2::new(0.2, 0.15 + 1e-13), Vec2::new(0.2, 0.15 - 1e-13)] {
            let m = lat.nearest_d((2, 2), 1, target);
            let sites: Vec<_> = m.iter().map(|&k| lat.site_of(k)).collect();
            assert_eq!(sites, [(2, 1), (2, 2)]);
        }
        assert!(lat.nearest_d((-2, -2), 0, Vec2::zeros()).is_empty());
        assert_eq!(lat.nearest_site(Vec2::new(0.26, 0.04)), (3, 0));
    }
}

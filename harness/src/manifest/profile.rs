//! Run profiles: the same manifest at a smaller size ([`Profile`], [`Manifest::profiled`]).
//!
//! A profile keeps the coarsest resolutions, the first lattice offsets and the first seeds of
//! a manifest, and every problem, layout and method. Each case it keeps is a case of the full
//! manifest with the same inputs and the same case id: a profile's run is a subset of the full
//! run, not an approximation of it, and a cache filled by either serves the other.

use crate::{Manifest, Resolution};

/// How much of each manifest a run keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Profile {
    /// The profile's name, as the command line writes it.
    pub name: &'static str,
    /// At most this many resolutions, the coarsest ones.
    pub max_resolutions: usize,
    /// At most this many lattice offsets, the first in manifest order.
    pub max_offsets: usize,
    /// At most this many perturbation seeds, the first in manifest order.
    pub max_seeds: usize,
}

impl Profile {
    /// Every case of every manifest.
    pub const FULL: Self = Self {
        name: "full",
        max_resolutions: usize::MAX,
        max_offsets: usize::MAX,
        max_seeds: usize::MAX,
    };

    /// A size for continuous integration: the 4 coarsest resolutions (so that an order is still
    /// a fit over 4 grids), 3 offsets and 3 seeds.
    pub const CI: Self = Self {
        name: "ci",
        max_resolutions: 4,
        max_offsets: 3,
        max_seeds: 3,
    };

    /// The profiles smaller than [`Profile::FULL`], which a report also accepts runs of.
    pub const SMALLER: [Self; 1] = [Self::CI];

    /// Whether this profile keeps every case.
    pub fn is_full(&self) -> bool {
        *self == Self::FULL
    }

    /// One line saying what the profile keeps.
    pub fn describe(&self) -> String {
        if self.is_full() {
            "profile full: every case of every manifest".into()
        } else {
            format!(
                "profile {}: per manifest at most the {} coarsest resolutions, the first {} \
                 lattice offsets and the first {} seeds (a subset of the full run's cases)",
                self.name, self.max_resolutions, self.max_offsets, self.max_seeds
            )
        }
    }
}

/// How fine a resolution is, for ordering those of one manifest (larger is finer).
fn fineness(r: &Resolution) -> f64 {
    match *r {
        Resolution::Nodes(n) => n as f64,
        Resolution::Spacing(dr) => 1.0 / dr,
    }
}

impl Manifest {
    /// The manifest cut to `profile`: the `max_resolutions` coarsest resolutions (kept in
    /// manifest order), the first `max_offsets` offsets and the first `max_seeds` seeds.
    pub fn profiled(&self, profile: &Profile) -> Manifest {
        let mut out = self.clone();
        if out.resolutions.len() > profile.max_resolutions {
            let mut order: Vec<usize> = (0..out.resolutions.len()).collect();
            order.sort_by(|&a, &b| {
                fineness(&out.resolutions[a])
                    .total_cmp(&fineness(&out.resolutions[b]))
                    .then(a.cmp(&b))
            });
            let mut keep = order[..profile.max_resolutions].to_vec();
            keep.sort_unstable();
            out.resolutions = keep.into_iter().map(|i| self.resolutions[i]).collect();
        }
        out.offsets.truncate(profile.max_offsets.max(1));
        out.seeds.truncate(profile.max_seeds.max(1));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const TEXT: &str = r#"
[experiment]
name = "p"

[[problem]]
name = "box"
shape = { kind = "rectangle", x0 = 0, y0 = 0, x1 = 1, y1 = 1 }
solution = { expression = "x^2 + y" }
bc = "dirichlet"

[particles]
n = [81, 21, 61, 31, 41, 11]
seeds = { count = 5, first = 3 }
offset = { random = 6, seed = 2 }

[[method]]
boundary = "vpm"
interior = "ls"
"#;

    fn manifest() -> Manifest {
        let registry = crate::test_registry();
        Manifest::parse(Path::new("p.toml"), TEXT, &registry).unwrap()
    }

    #[test]
    fn ci_keeps_the_coarsest_grids_in_manifest_order_and_the_first_offsets_and_seeds() {
        let full = manifest();
        let ci = full.profiled(&Profile::CI);
        let ns: Vec<_> = ci.resolutions.iter().map(fineness).collect();
        assert_eq!(ns, vec![21.0, 31.0, 41.0, 11.0]);
        assert_eq!(ci.offsets, full.offsets[..3].to_vec());
        assert_eq!(ci.seeds, vec![3, 4, 5]);
        assert_eq!(ci.problems, full.problems);
        assert_eq!(ci.methods, full.methods);
    }

    #[test]
    fn a_profiled_case_is_a_case_of_the_full_manifest() {
        let full = manifest();
        let registry = crate::test_registry();
        let id = |c: &crate::Case| crate::case_id(c, &registry);
        let ids: std::collections::BTreeSet<_> = full.cases().iter().map(id).collect();
        let ci = full.profiled(&Profile::CI).cases();
        assert_eq!(ci.len(), 4 * 3 * 3);
        assert!(ci.iter().all(|c| ids.contains(&id(c))));
        assert_eq!(full.profiled(&Profile::FULL), full);
    }
}

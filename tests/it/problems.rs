//! The problems that separate treatments (experiments/treatments*.toml, placement.toml): what
//! their comments promise about them, checked numerically.
//!
//! - every problem with a closed-form solution in the treatments studies has Neumann data
//!   that is not identically zero on any of its pieces, and a solution that is even about
//!   none of them (the Taylor–Green problems have neither property, so an even reflection
//!   is nearly exact there);
//! - every polygon that a study adds for the treatments declining concave corners is convex
//!   and off the lattice: no edge along a lattice row or column and, where the manifest does
//!   not shift the lattice by random offsets (which put it anywhere by design), no vertex on
//!   a lattice site at any grid and layout.

use std::path::Path;

use bcbench_core::{Domain, LatticeSpec, Particles, Vec2};
use bcbench_harness::{Manifest, ShapeSpec, SolutionSpec};

use crate::common::registry;

fn load(name: &str) -> Manifest {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("experiments")
        .join(name);
    match Manifest::load(&path, &registry()) {
        Ok(m) => m,
        Err(e) => panic!("{name} should load, got: {e}"),
    }
}

/// Samples per piece: enough to see any oscillation of the data at these frequencies (< 1).
const SAMPLES: usize = 200;

/// A property is "not identically zero" when it reaches this fraction of the solution's own
/// scale on the piece. Round-off is ~1e-16 of it, so a symmetric piece would fail by far.
const NON_ZERO: f64 = 0.05;

/// `(max |∂p/∂n|, max |∇p|)` and `(max |p(x_w + d n) − p(x_w − d n)|, range of p)` over
/// samples of `piece`.
fn wall_data(domain: &Domain, k: usize, solution: &dyn bcbench_core::ExactSolution) -> [f64; 4] {
    let piece = &domain.pieces()[k];
    let d = 0.05 * domain.scale();
    let (mut q, mut g, mut odd) = (0.0f64, 0.0f64, 0.0f64);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..SAMPLES {
        let t = (i as f64 + 0.5) / SAMPLES as f64;
        let (x, n) = (piece.point(t), piece.right_normal(t));
        let grad = solution.gradient(x);
        q = q.max(grad.dot(&n).abs());
        g = g.max(grad.norm());
        let (outside, inside) = (solution.value(x + n * d), solution.value(x - n * d));
        odd = odd.max((outside - inside).abs());
        for v in [solution.value(x), inside] {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    [q, g, odd, hi - lo]
}

#[test]
fn the_skew_solution_has_neumann_data_and_no_symmetry_on_every_wall() {
    let mut checked = 0;
    for file in ["treatments.toml", "treatments-noisy.toml"] {
        for spec in &load(file).problems {
            if !matches!(spec.solution, SolutionSpec::Expression { .. }) {
                continue;
            }
            let problem = spec.build().expect("the problem builds");
            for k in 0..problem.domain.pieces().len() {
                let [q, g, odd, range] = wall_data(&problem.domain, k, &*problem.solution);
                let at = format!("{file}, problem `{}`, piece {k}", spec.name);
                assert!(
                    q > NON_ZERO * g,
                    "{at}: max |dp/dn| = {q:.3e} against max |grad p| = {g:.3e}: the Neumann \
                     data are (nearly) zero"
                );
                assert!(
                    odd > NON_ZERO * range,
                    "{at}: max |p(x + d n) - p(x - d n)| = {odd:.3e} against the range \
                     {range:.3e}: p is (nearly) even about the wall"
                );
            }
            checked += 1;
        }
    }
    // The regular half has five such problems and the noisy half two.
    assert_eq!(checked, 7, "the skew problems of the treatments studies");
}

/// The smallest distance, in units of the spacing, of `v`'s lattice coordinates from a site.
fn off_site(v: Vec2, origin: Vec2, dr: f64) -> f64 {
    let f = |c: f64| {
        let s = c / dr;
        (s - s.round()).abs()
    };
    f(v.x - origin.x).max(f(v.y - origin.y))
}

#[test]
fn the_convex_polygons_are_off_the_lattice() {
    let mut checked = 0;
    for file in ["treatments.toml", "treatments-noisy.toml", "placement.toml"] {
        let manifest = load(file);
        for spec in &manifest.problems {
            let ShapeSpec::Polygon { vertices } = &spec.shape else {
                continue;
            };
            let v: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
            let m = v.len();
            let edge = |i: usize| v[(i + 1) % m] - v[i];
            let turns: Vec<f64> = (0..m).map(|i| edge(i).perp(&edge((i + 1) % m))).collect();
            if !(turns.iter().all(|t| *t > 0.0) || turns.iter().all(|t| *t < 0.0)) {
                continue; // concave: not one of the shapes these tests are about
            }
            let at = format!("{file}, problem `{}`", spec.name);
            for i in 0..m {
                let e = edge(i);
                // At least 5 degrees from either lattice direction.
                let slant = (e.x.abs().min(e.y.abs()) / e.norm()).asin().to_degrees();
                assert!(
                    slant > 5.0,
                    "{at}: edge {i} is {slant:.2}° off a lattice line"
                );
            }
            let domain = spec.shape.domain().expect("the polygon builds");
            let (lo, _) = domain.bbox();
            if manifest.offsets.iter().any(|o| *o != [0.0, 0.0]) {
                checked += 1;
                continue;
            }
            for n in manifest.resolutions.iter().filter_map(|r| r.nodes()) {
                let dr = Particles::spacing_for_nodes(&domain, n).expect("a spacing");
                for &layout in &manifest.layouts {
                    let origin = LatticeSpec {
                        layout,
                        ..LatticeSpec::regular(dr)
                    }
                    .origin(lo);
                    for (i, p) in v.iter().enumerate() {
                        let s = off_site(*p, origin, dr);
                        assert!(
                            s > 0.02,
                            "{at}: vertex {i} is {s:.3} dr from a lattice site at n = {n}, \
                             layout {}",
                            layout.as_str()
                        );
                    }
                }
            }
            checked += 1;
        }
    }
    // The hexagon with Neumann and mixed data in the regular half of the treatments study,
    // with mixed data in the noisy half and with Neumann data in the placement study.
    assert_eq!(checked, 4, "the convex polygons of the studies");
}

//! Lattice layouts and offsets: the default reproduces the historical lattice bit for bit, the
//! cell-centred layout puts a box's walls half a spacing outside the outermost rows, and an
//! offset moves every site.

use bcbench_core::testing::{notched_pentagon, paper_shapes};
use bcbench_core::{Domain, LatticeSpec, Layout, Particles, Vec2, shapes};

/// The lattice as it was laid before layouts existed: sites `lo + dr (i, j)` for
/// `0 <= i <= ⌊w/dr + 1e-9⌋`, kept when at least `clearance · dr` inside.
fn historical(domain: &Domain, dr: f64) -> Vec<Vec2> {
    let (lo, hi) = domain.bbox();
    let ni = ((hi.x - lo.x) / dr + 1e-9).floor() as i64;
    let nj = ((hi.y - lo.y) / dr + 1e-9).floor() as i64;
    let mut out = Vec::new();
    for j in 0..=nj {
        for i in 0..=ni {
            let site = lo + Vec2::new(i as f64 * dr, j as f64 * dr);
            if domain.signed_distance(site) >= 0.5 * dr {
                out.push(site);
            }
        }
    }
    out
}

#[test]
fn the_default_layout_is_the_historical_lattice_bit_for_bit() {
    let mut domains: Vec<Domain> = paper_shapes().into_iter().map(|(_, d)| d).collect();
    domains.push(notched_pentagon());
    for domain in &domains {
        for n in [21, 41, 81, 161] {
            let dr = Particles::spacing_for_nodes(domain, n).unwrap();
            let p = Particles::lattice(domain, LatticeSpec::regular(dr)).unwrap();
            let want = historical(domain, dr);
            assert_eq!(p.positions.len(), want.len(), "n = {n}");
            for (a, b) in p.positions.iter().zip(&want) {
                assert_eq!(
                    (a.x.to_bits(), a.y.to_bits()),
                    (b.x.to_bits(), b.y.to_bits())
                );
            }
            assert_eq!(p.origin, domain.bbox().0);
        }
    }
}

#[test]
fn cell_centred_box_rows_lie_half_a_spacing_inside_every_wall() {
    let domain = shapes::rectangle(0.0, 0.0, 2.0, 1.0).unwrap();
    for n in [5, 21, 41] {
        let dr = Particles::spacing_for_nodes(&domain, n).unwrap();
        let spec = LatticeSpec {
            layout: Layout::CellCentred,
            ..LatticeSpec::regular(dr)
        };
        let p = Particles::lattice(&domain, spec).unwrap();
        // n − 1 cells across, (n − 1)/2 up.
        assert_eq!(p.len(), (n - 1) * (n - 1) / 2, "n = {n}");
        let nearest = p
            .positions
            .iter()
            .map(|x| domain.signed_distance(*x))
            .fold(f64::INFINITY, f64::min);
        assert!((nearest - 0.5 * dr).abs() < 1e-12, "n = {n}: {nearest}");
        for (i, x) in p.positions.iter().enumerate() {
            assert_eq!(*x, p.site_position(i));
        }
    }
}

#[test]
fn an_offset_moves_every_site_and_is_checked() {
    let domain = notched_pentagon();
    let dr = Particles::spacing_for_nodes(&domain, 21).unwrap();
    let offset = [0.3, 0.7];
    let spec = LatticeSpec {
        offset,
        ..LatticeSpec::regular(dr)
    };
    let p = Particles::lattice(&domain, spec).unwrap();
    let lo = domain.bbox().0;
    assert_eq!(p.origin, lo + Vec2::new(0.3 * dr, 0.7 * dr));
    for x in &p.positions {
        let f = (x - lo) / dr;
        assert!((f.x - f.x.floor() - 0.3).abs() < 1e-9);
        assert!((f.y - f.y.floor() - 0.7).abs() < 1e-9);
        assert!(domain.signed_distance(*x) >= 0.5 * dr - 1e-9 * dr);
    }
    // A whole spacing is the same lattice, renumbered.
    let whole = Particles::lattice(
        &domain,
        LatticeSpec {
            offset: [1.0, 0.0],
            ..LatticeSpec::regular(dr)
        },
    )
    .unwrap();
    let plain = Particles::lattice(&domain, LatticeSpec::regular(dr)).unwrap();
    assert_eq!(whole.len(), plain.len());
    for (a, b) in whole.positions.iter().zip(&plain.positions) {
        assert!((a - b).norm() < 1e-12);
    }
    for bad in [
        [1.5, 0.0],
        [0.0, -2.0],
        [f64::NAN, 0.0],
        [0.0, f64::INFINITY],
    ] {
        let spec = LatticeSpec {
            offset: bad,
            ..LatticeSpec::regular(dr)
        };
        let err = Particles::lattice(&domain, spec).unwrap_err();
        assert!(err.to_string().contains("offset"), "{err}");
    }
}

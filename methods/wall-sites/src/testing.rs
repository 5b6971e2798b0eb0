//! The end-to-end tests shared by the treatments that value lattice sites through a linear
//! interpolation at their mirror points (`mdbc`, `ghost`; cargo feature `testing`):
//! [`mirror_site_tests!`](crate::mirror_site_tests) defines them in a test file.

use std::sync::Arc;

use bcbench_core::testing::{Case, Quadratic, WallStudy, exp_sin, paper_shapes};
use bcbench_core::{BoundaryPlugin, CellList, ConditionKind, SplitMix64, Vec2};

use crate::fit::{Basis, interpolate};

/// The lattice of spacing `dr` on `[-8 dr, 8 dr]²`, keeping the nodes `keep` accepts.
fn lattice(dr: f64, keep: impl Fn(Vec2) -> bool) -> Vec<Vec2> {
    let mut v = Vec::new();
    for j in -8..=8 {
        for i in -8..=8 {
            let x = Vec2::new(i as f64 * dr, j as f64 * dr);
            if keep(x) {
                v.push(x);
            }
        }
    }
    v
}

/// Asserts that interpolation by `basis` is exact for linear fields, and its weights sum to one, on
/// one-sided, corner and oblique neighbourhoods perturbed by up to `0.1 dr` (seeded by
/// `seed`), at points inside, on and outside the point cloud.
#[track_caller]
pub fn assert_exact_for_linear_fields(basis: &impl Basis, seed: u64, min_rcond: f64) {
    let mut rng = SplitMix64::new(seed);
    let dr = 0.1;
    let clouds: [Box<dyn Fn(Vec2) -> bool>; 3] = [
        Box::new(|x: Vec2| x.y > 0.05),
        Box::new(|x: Vec2| x.y > 0.05 && x.x > 0.05),
        Box::new(|x: Vec2| x.x + x.y > 0.05),
    ];
    for keep in &clouds {
        let mut pts = lattice(dr, keep);
        for p in &mut pts {
            *p += Vec2::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5) * 0.2 * dr;
        }
        let cells = CellList::new(&pts, 0.3);
        let mut near = Vec::new();
        for at in [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.1, 0.1),
            Vec2::new(0.0, -0.05),
        ] {
            let w = interpolate(basis, &cells, at, 0.315, min_rcond, &mut near).unwrap();
            assert!(!w.shepard);
            let (a, b, c) = (0.4, -1.3, 0.8);
            let f = |x: Vec2| a + b * x.x + c * x.y;
            let got: f64 = w.terms.iter().map(|(k, cf)| cf * f(pts[*k])).sum();
            assert!((got - f(at)).abs() < 1e-13, "{got} vs {}", f(at));
            let total: f64 = w.terms.iter().map(|t| t.1).sum();
            assert!((total - 1.0).abs() < 1e-13);
        }
    }
}

/// Asserts that interpolation by `basis` falls back to Shepard weights (summing to one) on collinear
/// neighbours, and finds none far from every particle.
#[track_caller]
pub fn assert_collinear_falls_back(basis: &impl Basis, min_rcond: f64) {
    let pts: Vec<Vec2> = (0..5).map(|i| Vec2::new(i as f64 * 0.1, 0.1)).collect();
    let cells = CellList::new(&pts, 0.5);
    let mut near = Vec::new();
    let w = interpolate(
        basis,
        &cells,
        Vec2::new(0.2, 0.0),
        0.5,
        min_rcond,
        &mut near,
    )
    .unwrap();
    assert!(w.shepard);
    let total: f64 = w.terms.iter().map(|t| t.1).sum();
    assert!((total - 1.0).abs() < 1e-14);
    assert!(
        interpolate(
            basis,
            &cells,
            Vec2::new(5.0, 5.0),
            0.5,
            min_rcond,
            &mut near
        )
        .is_none()
    );
}

/// A linear field: what an interpolation exact for linear fields, with the Neumann relation
/// `p_g + (x_b − x_g) · g` and the Dirichlet relation `2 p̄ − p_g`, reproduces at every site.
pub fn linear() -> Arc<Quadratic> {
    Arc::new(Quadratic([0.3, 0.7, -0.4, 0.0, 0.0, 0.0]))
}

/// Asserts that `study`'s treatment reproduces [`linear`] to round-off with every interior
/// scheme of the study (each exact for linear fields on the filled lattice) on the paper's
/// three shapes under Neumann data (wall probes included), and on the box and the quarter disc
/// under Dirichlet data, with no Shepard fallback (diagnostic `shepard_fallbacks`). At the
/// triangle's 45° vertices the Dirichlet mirror points of four wall nodes leave Ω and take the
/// Shepard value: there it asserts exactly four fallbacks.
///
/// # Panics
/// If any of these fails, naming the shape, the condition and the scheme.
#[track_caller]
pub fn assert_linear_fields_reproduced<B: BoundaryPlugin>(study: &WallStudy<B>) {
    for (name, domain) in paper_shapes() {
        for bc in [ConditionKind::Neumann, ConditionKind::Dirichlet] {
            let case = Case::new(domain.clone(), linear(), &[bc]).nodes(21);
            if name == "triangle" && bc == ConditionKind::Dirichlet {
                let (_, disc) = case
                    .discretise(&study.treatment, study.interiors[0].1.as_ref())
                    .unwrap();
                let fallbacks = disc
                    .diagnostics
                    .iter()
                    .find(|(k, _)| k == "shepard_fallbacks");
                assert_eq!(fallbacks.map(|d| d.1), Some(4.0));
                continue;
            }
            for (scheme, out) in study.run_each(&case) {
                assert_eq!(
                    out.diagnostic("shepard_fallbacks"),
                    Some(0.0),
                    "{name} {bc:?}"
                );
                assert!(
                    out.l2 < 1e-11 && out.linf < 1e-10,
                    "{name} {bc:?} {scheme}: L2 {:e}, Linf {:e}",
                    out.l2,
                    out.linf
                );
                if bc == ConditionKind::Neumann {
                    assert!(
                        out.boundary_l2() < 1e-10,
                        "{name} {scheme}: probes {:e}",
                        out.boundary_l2()
                    );
                }
            }
        }
    }
}

/// Dirichlet walls ([`exp_sin`] on the paper's three shapes): the odd reflection `2 p̄ − p_g`
/// about the foot is exact for linear fields and misses `d² ∂²p/∂n²`, O(dr²). On a Dirichlet
/// wall an error of the wall values passes to the solution at the same size, so the order is
/// two (band `1.7..=2.3`).
///
/// # Panics
/// If a case fails or an order lies outside the band.
#[track_caller]
pub fn assert_dirichlet_second_order<B: BoundaryPlugin>(study: &WallStudy<B>) {
    study.assert_l2_order(
        paper_shapes(),
        ("exp-sin", exp_sin()),
        ConditionKind::Dirichlet,
        1.7..=2.3,
    );
}

/// Defines the unit tests of an interpolation [`Basis`] `$basis` whose fits are refused below
/// `$min_rcond`: `exact_for_linear_fields_on_one_sided_supports`
/// ([`assert_exact_for_linear_fields`] with the perturbation seed `$seed`) and
/// `collinear_neighbours_fall_back_to_shepard` ([`assert_collinear_falls_back`]).
#[macro_export]
macro_rules! basis_tests {
    ($basis:expr, $seed:expr, $min_rcond:expr) => {
        #[test]
        fn exact_for_linear_fields_on_one_sided_supports() {
            $crate::testing::assert_exact_for_linear_fields(&$basis, $seed, $min_rcond);
        }

        #[test]
        fn collinear_neighbours_fall_back_to_shepard() {
            $crate::testing::assert_collinear_falls_back(&$basis, $min_rcond);
        }
    };
}

/// Defines the end-to-end tests of a mirror-site treatment on the [`WallStudy`] that `$study`
/// builds, whose parameters `$params` have the fields `support` (in (0.5, 3]), `min_rcond`
/// and `plane`: the Neumann convergence tests of [`bcbench_core::neumann_order_tests!`],
/// `dirichlet_walls_converge_at_second_order` ([`assert_dirichlet_second_order`]),
/// `linear_fields_are_reproduced_to_round_off` ([`assert_linear_fields_reproduced`]) and
/// `params_have_defaults_and_ranges` ([`WallStudy::check_params`], with
/// out-of-range supports, and the declared capabilities: all but concave corners).
#[macro_export]
macro_rules! mirror_site_tests {
    ($study:expr, $params:ident) => {
        bcbench_core::neumann_order_tests!($study);

        /// Dirichlet walls converge at second order.
        #[test]
        fn dirichlet_walls_converge_at_second_order() {
            $crate::testing::assert_dirichlet_second_order(&$study);
        }

        /// A linear field is reproduced to round-off.
        #[test]
        fn linear_fields_are_reproduced_to_round_off() {
            $crate::testing::assert_linear_fields_reproduced(&$study);
        }

        /// Defaults, unknown keys, out-of-range supports and the declared capabilities.
        #[test]
        fn params_have_defaults_and_ranges() {
            let study = $study;
            study.check_params(
                "depth",
                [0.0, -1.0, 3.5, f64::NAN].map(|bad| $params {
                    support: bad,
                    ..Default::default()
                }),
            );
            $crate::testing::assert_convex_capabilities(&study.treatment);
        }
    };
}

/// Asserts that `treatment` declares every capability but concave corners (the mirror rules
/// near a notch have not been measured).
#[track_caller]
pub fn assert_convex_capabilities<B: BoundaryPlugin>(treatment: &B) {
    assert_eq!(treatment.capabilities(), bcbench_core::Capabilities::CONVEX);
}

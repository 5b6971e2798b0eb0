//! The end-to-end tests shared by the treatments that value lattice sites through a linear
//! interpolation at their mirror points (`mdbc`, `ghost`; cargo feature `testing`):
//! [`mirror_site_tests!`](crate::mirror_site_tests) defines them in a test file.

use std::sync::Arc;

use std::f64::consts::PI;

use bcbench_core::testing::{Case, Quadratic, WallStudy, exp_sin, paper_box, paper_shapes};
use bcbench_core::{
    BoundaryPlugin, CellList, ConditionKind, Domain, Layout, SplitMix64, Vec2, shapes,
};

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

/// One or two points in the kernel cannot carry a linear fit: whatever the closed-form
/// inverse of the (singular) system returns, `basis` falls back to the Shepard weights,
/// which sum to 1.
pub fn assert_too_few_neighbours_fall_back(basis: &impl Basis) {
    for pts in [
        vec![Vec2::new(0.13, 0.07)],
        vec![Vec2::new(0.13, 0.07), Vec2::new(-0.21, 0.17)],
    ] {
        let cells = CellList::new(&pts, 0.5);
        let mut near = Vec::new();
        let w = interpolate(basis, &cells, Vec2::zeros(), 0.5, 0.0, &mut near).unwrap();
        assert!(w.shepard, "{} points", pts.len());
        let total: f64 = w.terms.iter().map(|t| t.1).sum();
        assert!((total - 1.0).abs() < 1e-14, "{} points: {total}", pts.len());
    }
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
/// triangle's 45° vertices the Dirichlet mirror points of four wall nodes leave Ω, where the
/// fit may be too one-sided and take the Shepard value: there it asserts at most those four
/// fallbacks (at n = 21 all four fall back with a kernel radius of 1.25 r_e, none with
/// 1.45 r_e), and exactness to round-off when none does.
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
                    .find(|(k, _)| k == "shepard_fallbacks")
                    .map(|d| d.1)
                    .expect("the treatment reports its Shepard fallbacks");
                assert!(
                    (0.0..=4.0).contains(&fallbacks),
                    "triangle Dirichlet: {fallbacks} Shepard fallbacks, at most the 4 wall \
                     nodes whose mirror points leave the triangle may fall back"
                );
                if fallbacks > 0.0 {
                    continue;
                }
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

        #[test]
        fn one_or_two_neighbours_fall_back_to_shepard() {
            $crate::testing::assert_too_few_neighbours_fall_back(&$basis);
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

        /// The derived plane on the cell-centred box with non-zero Neumann data: first
        /// order, printed beside the fixed shift 0.5.
        #[test]
        fn derived_plane_converges_at_first_order_on_the_cell_centred_box() {
            let study = $study;
            let half = $crate::testing::variant(
                &study,
                $params {
                    plane: $crate::Plane::Shift(0.5),
                    ..Default::default()
                },
            );
            $crate::testing::assert_derived_plane_first_order_cell_centred(&study, &half);
        }

        /// No site comes closer to its interpolation point than the smallest image distance,
        /// on an off-lattice hexagon over six lattice offsets.
        #[test]
        fn derived_plane_keeps_every_image_away_from_its_site_off_the_lattice() {
            let study = $study;
            let fixed = [0.0, 0.5].map(|c| {
                $crate::testing::variant(
                    &study,
                    $params {
                        plane: $crate::Plane::Shift(c),
                        ..Default::default()
                    },
                )
            });
            $crate::testing::assert_images_kept_away_off_the_lattice(&study, &fixed);
        }
    };
}

/// `study`'s treatment built with the parameters `params`.
///
/// # Panics
/// If the parameters are refused.
pub fn variant<B: BoundaryPlugin>(_study: &WallStudy<B>, params: B::Params) -> B {
    B::from_params(params).expect("valid parameters")
}

/// Asserts that `treatment` declares every capability but concave corners (the mirror rules
/// near a notch have not been measured), on the cell-centred layout its sources use, with a
/// source for it.
#[track_caller]
pub fn assert_convex_capabilities<B: BoundaryPlugin>(treatment: &B) {
    let caps = treatment.capabilities();
    let expected = bcbench_core::Capabilities::convex(
        bcbench_core::Layout::CellCentred,
        caps.layout_source,
        caps.sharp,
    );
    assert_eq!(caps, expected);
    assert!(!caps.layout_source.is_empty());
}

/// The grids of the plane comparison (n = 41 and 81, after n = 21 for the order).
pub const PLANE_GRIDS: [usize; 3] = [21, 41, 81];

/// On the cell-centred box (the natural layout of `mdbc` and `ghost`: the walls half a spacing
/// outside the first row) with the non-zero Neumann data of [`exp_sin`]: asserts that
/// `study`'s treatment (the derived plane) converges at first order (band `0.8..=1.3`) with
/// every interior of the study, and prints its fluid L2 error beside that of `half` (the
/// fixed shift `plane = 0.5`) at each grid.
///
/// Why first order, whatever the plane: the Neumann relation `p_k = p(x_m) + q |x_k − x_m|`
/// misses `½ ∂²p/∂n² (e² − d²)` for a site `d` outside whose interpolation point is `e` inside,
/// and the linear interpolation at `x_m` misses its own O(dr²). The derived plane mirrors
/// across the wall (`e = d`) and removes the first term; the second remains, and an O(dr²)
/// wall value weighed by the stencils' O(1/dr²) is an O(dr) flux error under Neumann data.
/// Which plane is more accurate is therefore not fixed by the order: the derived plane keeps
/// the fit's tangential smoothing `½ M_tt ∂²p/∂t²`, and the shift's remainder cancels it when
/// the tangential curvature is the larger and of the opposite sign, as on this solution (see
/// the README and `plane-sweep.toml` of this crate).
///
/// # Panics
/// If a case fails or the order of the derived plane leaves the band.
#[track_caller]
pub fn assert_derived_plane_first_order_cell_centred<B: BoundaryPlugin>(
    study: &WallStudy<B>,
    half: &B,
) {
    let case =
        Case::new(paper_box(), exp_sin(), &[ConditionKind::Neumann]).layout(Layout::CellCentred);
    for (name, scheme) in &study.interiors {
        let (mut dr, mut derived) = (Vec::new(), Vec::new());
        for n in PLANE_GRIDS {
            let case = case.clone().nodes(n);
            let run = |b: &B| {
                case.run(b, scheme.as_ref())
                    .unwrap_or_else(|e| panic!("{}/{name} n = {n}: {e}", B::INFO.name))
                    .l2
            };
            let (a, b) = (run(&study.treatment), run(half));
            eprintln!(
                "{}/{name} cell-centred box exp-sin Neumann n = {n}: L2 auto {a:.3e}, plane 0.5 {b:.3e}, ratio {:.3}",
                B::INFO.name,
                a / b
            );
            dr.push(case.dr());
            derived.push(a);
        }
        bcbench_core::testing::check_order(
            &dr,
            &derived,
            0.8..=1.3,
            &format!("{}/{name} derived plane, cell-centred box", B::INFO.name),
        );
    }
}

/// A convex hexagon off the lattice: centre (π, π), circumradius 2.9, turned by 0.2 rad, so
/// that no edge is parallel to a lattice row and the walls cut the lattice anywhere.
pub fn off_lattice_hexagon() -> Domain {
    let vertices: Vec<Vec2> = (0..6)
        .map(|k| {
            let t = 0.2 + k as f64 * std::f64::consts::FRAC_PI_3;
            Vec2::new(PI + 2.9 * t.cos(), PI + 2.9 * t.sin())
        })
        .collect();
    shapes::polygon(&vertices).expect("a valid hexagon")
}

/// The lattice offsets (units of `dr`) of the off-lattice study.
pub const OFF_LATTICE_OFFSETS: [[f64; 2]; 6] = [
    [0.0, 0.0],
    [0.31, 0.17],
    [0.5, 0.5],
    [0.73, 0.41],
    [0.12, 0.88],
    [0.9, 0.63],
];

/// On [`off_lattice_hexagon`] with [`exp_sin`] Neumann data at n = 41 (cell-centred), over
/// [`OFF_LATTICE_OFFSETS`]: asserts that with `study`'s treatment (the derived plane) no
/// Neumann site comes closer than its `min_image · dr` (here the default, `dr`) to its
/// interpolation point (diagnostic `min_image_distance_over_dr`), while the fixed shift
/// `fixed[0]` (`plane = 0`, the bare mirror) lets some site come within `0.3 dr` of its own
/// image, and that the derived plane's largest L2 error over the offsets, with every interior
/// of the study, is no larger than the bare mirror's. Prints the L2 errors of the derived plane
/// and of each fixed shift, per offset.
///
/// # Panics
/// If a case fails or an assertion does not hold.
#[track_caller]
pub fn assert_images_kept_away_off_the_lattice<B: BoundaryPlugin>(
    study: &WallStudy<B>,
    fixed: &[B; 2],
) {
    let closest = |out: &bcbench_core::testing::Outcome| {
        out.diagnostic("min_image_distance_over_dr")
            .expect("the diagnostic of a Neumann case")
    };
    let mut bare_closest = f64::INFINITY;
    for (name, scheme) in &study.interiors {
        let (mut worst_derived, mut worst_bare) = (0.0f64, 0.0f64);
        for offset in OFF_LATTICE_OFFSETS {
            let case = Case::new(off_lattice_hexagon(), exp_sin(), &[ConditionKind::Neumann])
                .layout(Layout::CellCentred)
                .offset(offset)
                .nodes(41);
            let run = |b: &B| {
                case.run(b, scheme.as_ref())
                    .unwrap_or_else(|e| panic!("{}/{name} offset {offset:?}: {e}", B::INFO.name))
            };
            let derived = run(&study.treatment);
            let [bare, half] = [run(&fixed[0]), run(&fixed[1])];
            assert!(
                closest(&derived) >= 1.0 - 1e-9,
                "{}/{name} offset {offset:?}: a site {:.3} dr from its image",
                B::INFO.name,
                closest(&derived)
            );
            bare_closest = bare_closest.min(closest(&bare));
            worst_derived = worst_derived.max(derived.l2);
            worst_bare = worst_bare.max(bare.l2);
            eprintln!(
                "{}/{name} hexagon offset {offset:?}: L2 auto {:.3e}, plane 0 {:.3e} (closest image {:.3} dr), plane 0.5 {:.3e}",
                B::INFO.name,
                derived.l2,
                bare.l2,
                closest(&bare),
                half.l2
            );
        }
        assert!(
            worst_derived <= worst_bare,
            "{}/{name}: worst L2 over the offsets {worst_derived:.4e} with the derived plane, \
             {worst_bare:.4e} with the bare mirror",
            B::INFO.name
        );
    }
    assert!(
        bare_closest < 0.3,
        "the bare mirror keeps every image {bare_closest:.3} dr away: the study does not cross \
         the self-image case"
    );
}

//! End-to-end checks of `adami` with the MPS and LS interiors: consistency, convergence on
//! the paper's shapes, Dirichlet walls, parameters.

use bcbench_adami::{Adami, AdamiParams};
use bcbench_core::testing::{
    Case, WallStudy, exp_sin, paper_box, paper_shapes, paper_triangle, with_defaults,
};
use bcbench_core::{BoundaryTreatment, Capabilities, ConditionKind, Layout};
use bcbench_ls::LeastSquares;
use bcbench_mps::Mps;
use bcbench_wall_sites::testing::linear;

/// `adami` against the MPS and LS interiors on the paper's grids.
fn study() -> WallStudy<Adami> {
    WallStudy::defaults()
        .interior::<Mps>()
        .interior::<LeastSquares>()
}

// Every wall value is off by O(dr²): first order under Neumann data (see
// `WallStudy::assert_taylor_green_neumann_first_order`).
bcbench_core::neumann_order_tests!(study());

/// Dirichlet walls: every dummy takes `p̄` at its foot, which is off by its depth times
/// `∂p/∂n`, O(dr). On a Dirichlet wall an error of the wall values passes to the solution at
/// the same size, so the order is one (exp-sin has `∂p/∂n ≠ 0` on every wall).
#[test]
fn dirichlet_walls_converge_at_first_order() {
    study().assert_l2_order(
        [("box", paper_box()), ("triangle", paper_triangle())],
        ("exp-sin", exp_sin()),
        ConditionKind::Dirichlet,
        0.8..=1.3,
    );
}

#[test]
fn params_have_defaults_and_ranges() {
    study().check_params(
        "depth",
        [0.0, -1.0, 3.5, f64::NAN].map(|bad| AdamiParams { support: bad }),
    );
    let caps = study().treatment.capabilities();
    let source = caps.layout_source;
    assert_eq!(
        caps,
        Capabilities::convex(Layout::CellCentred, source, bcbench_core::Sharpness::ANY)
    );
    assert!(source.contains("PySPH"), "{source}");
}

/// Eq. 27 knows only the normal part of `∇p` on a piece (the whole gradient at a vertex), so
/// for a linear field a dummy is off by exactly the tangential part of `∇p` times the offset
/// of its kernel centroid `x̄ = Σ c_f x_f` from its own position: `(∇p − (n·∇p) n) · (x̄ − x_w)`.
/// It is exact wherever the centroid lies on the dummy's normal (a straight wall with a
/// lattice symmetric about that normal: the box and the triangle away from the corners), and
/// at every dummy whose foot is a vertex.
#[test]
fn linear_fields_miss_only_the_tangential_gradient_times_the_centroid_offset() {
    let mps = with_defaults::<Mps>();
    for (name, domain) in paper_shapes() {
        let case = Case::new(domain, linear(), &[ConditionKind::Neumann]).nodes(21);
        let (particles, disc) = case.discretise(&study().treatment, &mps).unwrap();
        let sol = &case.problem.solution;
        let grad = sol.gradient(bcbench_core::Vec2::zeros());
        let (mut exact, mut off) = (0, 0);
        for g in &disc.ghosts {
            let x = g.position;
            let mut value = g.value.constant;
            let mut centroid = bcbench_core::Vec2::zeros();
            for &(node, c) in &g.value.terms {
                let bcbench_core::NodeRef::Fluid(f) = node else {
                    panic!("dummies depend on fluid particles only");
                };
                value += c * sol.value(particles.positions[f]);
                centroid += c * particles.positions[f];
            }
            let near = case.problem.domain.nearest(x);
            let d = x - near.point;
            let along = d.dot(&near.normal);
            let vertex = near.distance > 1e-9 * case.dr()
                && (d.norm_squared() - along * along).max(0.0).sqrt() > 1e-6 * near.distance;
            let expected = if vertex {
                0.0
            } else {
                let tangential = grad - grad.dot(&near.normal) * near.normal;
                tangential.dot(&(centroid - x))
            };
            let defect = value - sol.value(x);
            assert!(
                (defect - expected).abs() < 1e-12,
                "{name}: dummy at {x:?}: defect {defect:e}, expected {expected:e}"
            );
            if defect.abs() < 1e-12 {
                exact += 1;
            } else {
                off += 1;
            }
        }
        eprintln!("{name}: {exact} dummies exact, {off} off by the tangential term");
        // On the box and the triangle the walls are straight and the lattice is symmetric
        // about every dummy's normal, except within a kernel radius of a corner.
        if name != "quarter disc" {
            assert!(exact > 2 * off, "{name}: {exact} exact, {off} off");
        }
    }
}

//! The pipeline (particles → discretise → assemble → solve → evaluate) on hand-made plugins
//! whose exact answers are known.

use std::sync::Arc;

use bcbench_core::{
    Affine, BoundaryTreatment, Closure, ConditionKind, Discretisation, Error, Expression,
    ExtraNode, Ghost, InteriorScheme, LatticeSpec, NodeRef, Particles, Problem, Row, SchemeContext,
    Setup, Stencil, StencilError, Vec2, assemble, evaluate, pipeline, shapes,
};

/// The 5-point Laplacian: weight 1/dr² on the four lattice neighbours, exact for quadratics.
struct FivePoint;

impl InteriorScheme for FivePoint {
    fn prepare(&self, ctx: &SchemeContext) -> Result<Box<dyn Stencil + '_>, Error> {
        Ok(Box::new(FivePointAt { dr: ctx.dr }))
    }
}

/// [`FivePoint`] at the spacing `dr`.
struct FivePointAt {
    dr: f64,
}

impl Stencil for FivePointAt {
    fn laplacian(&self, c: Vec2, nb: &[Vec2], out: &mut Vec<f64>) -> Result<(), StencilError> {
        out.clear();
        let h2 = self.dr * self.dr;
        let mut count = 0;
        for x in nb {
            let near = ((x - c).norm() - self.dr).abs() < 1e-6 * self.dr;
            count += usize::from(near);
            out.push(if near { 1.0 / h2 } else { 0.0 });
        }
        if count != 4 {
            return Err(StencilError::TooFewNeighbours {
                scheme: "five-point".into(),
                at: c,
                got: count,
                needed: 4,
            });
        }
        Ok(())
    }
}

/// Dirichlet wall nodes at the boundary samples; optionally ties fluid particle 0 to its
/// exact value.
struct Walls {
    tie_first: bool,
}

impl BoundaryTreatment for Walls {
    fn capabilities(&self) -> bcbench_core::Capabilities {
        bcbench_core::Capabilities::all(
            bcbench_core::Layout::VertexCentred,
            "test stub",
            bcbench_core::Sharpness::ANY,
        )
    }
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let mut d = Discretisation::default();
        for (k, b) in setup
            .problem
            .domain
            .sample_boundary(setup.ctx.dr)
            .iter()
            .enumerate()
        {
            d.extra.push(ExtraNode {
                position: b.position,
                class: "wall",
                visible: true,
                closure: Closure::Equation(Row {
                    terms: vec![(NodeRef::Extra(k), 1.0)],
                    rhs: setup.problem.dirichlet(b.position),
                }),
            });
        }
        if self.tie_first {
            let x0 = setup.particles.positions[0];
            d.tied.push((
                0,
                Affine {
                    terms: vec![],
                    constant: setup.problem.dirichlet(x0),
                },
            ));
        }
        Ok(d)
    }
}

fn quadratic_problem(bc: ConditionKind) -> Problem {
    let domain = shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    let sol = Expression::parse("x^2 + 3*x*y - 2*y^2 + x - 0.5").unwrap();
    Problem::new(domain, Arc::new(sol), vec![bc]).unwrap()
}

/// The setup of `parts`, with `FivePoint` at their spacing and `r_e = 1.01 dr`.
fn setup_for<'a>(p: &'a Problem, parts: &'a Particles, s: &'a FivePointAt) -> Setup<'a> {
    let dr = parts.dr;
    Setup {
        problem: p,
        particles: parts,
        interior: s,
        ctx: SchemeContext { dr, re: 1.01 * dr },
    }
}

#[test]
fn five_point_with_dirichlet_walls_is_exact_for_quadratics() {
    let problem = quadratic_problem(ConditionKind::Dirichlet);
    let dr = 0.1;
    for tie_first in [false, true] {
        let walls = Walls { tie_first };
        let out = pipeline::run(
            &problem,
            LatticeSpec::regular(dr),
            1.01 * dr,
            &walls,
            &FivePoint,
        )
        .unwrap();
        assert_eq!(out.particles.len(), 81);
        assert_eq!(out.assembled.unknowns(), 81 + 40 - usize::from(tie_first));
        assert_eq!(out.report.unknowns, out.assembled.unknowns());
        assert!(!out.assembled.system.bordered);
        assert!(out.report.residual < 1e-12, "{}", out.report.residual);
        let ev = &out.evaluation;
        // Exact for quadratics: the error is round-off of a 121-unknown solve.
        assert!(ev.fluid.l2 < 1e-12, "{:?}", ev.fluid);
        assert_eq!(ev.shift, 0.0);
        let tied = out.diagnostics.iter().find(|d| d.0 == "tied_particles");
        assert_eq!(tied.map(|d| d.1), Some(f64::from(u8::from(tie_first))));
        assert!(out.diagnostics.contains(&("extra.wall".into(), 40.0)));
    }
}

/// Zero-flux walls: each particle within dr of a wall piece gets its mirror image across it.
struct MirrorGhosts;

impl BoundaryTreatment for MirrorGhosts {
    fn capabilities(&self) -> bcbench_core::Capabilities {
        bcbench_core::Capabilities::all(
            bcbench_core::Layout::VertexCentred,
            "test stub",
            bcbench_core::Sharpness::ANY,
        )
    }
    fn discretise(&self, setup: &Setup<'_>) -> Result<Discretisation, Error> {
        let mut d = Discretisation::default();
        let dom = &setup.problem.domain;
        for (i, x) in setup.particles.positions.iter().enumerate() {
            for (k, piece) in dom.pieces().iter().enumerate() {
                let (t, _, dist) = piece.closest(*x);
                if dist < setup.ctx.dr {
                    d.ghosts.push(Ghost {
                        position: x + 2.0 * dist * dom.normal(k, t),
                        class: "mirror",
                        value: Affine::node(NodeRef::Fluid(i)),
                    });
                }
            }
        }
        Ok(d)
    }
}

#[test]
fn pure_neumann_uses_the_border_and_the_constant_shift() {
    // cos(πx)cos(πy) + 7 on [0,1]² has zero normal derivative on every wall. Particles sit at
    // cell centres, so mirror images across the walls are exact second-order closures.
    let h = 0.05;
    let domain = shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    let sol = Expression::parse("cos(3.141592653589793*x)*cos(3.141592653589793*y) + 7").unwrap();
    let problem = Problem::new(domain, Arc::new(sol), vec![ConditionKind::Neumann]).unwrap();
    let mut positions = Vec::new();
    let mut sites = Vec::new();
    for j in 0..20 {
        for i in 0..20 {
            positions.push(Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h));
            sites.push((i, j));
        }
    }
    let parts = Particles {
        dr: h,
        origin: Vec2::new(h / 2.0, h / 2.0),
        positions,
        sites,
        spec: LatticeSpec::regular(h),
    };
    let five = FivePointAt { dr: parts.dr };
    let setup = setup_for(&problem, &parts, &five);
    let asm = assemble(&setup, MirrorGhosts.discretise(&setup).unwrap()).unwrap();
    assert!(asm.system.bordered);
    assert_eq!(asm.unknowns(), 400);
    let (x, rep) = asm.system.solve().unwrap();
    let mu = rep.multiplier.unwrap();
    let ev = evaluate(&problem, &parts, &asm, &x);
    // Second-order scheme: the error of the cos part is about h²π²/12 ≈ 2e-3 relative to it,
    // and it is 1/7 of the field, so the relative error is a few 1e-4.
    assert!(ev.fluid.l2 < 1e-3, "{:?}", ev.fluid);
    // Σ b over the cell-centred lattice vanishes by symmetry: the multiplier is round-off.
    assert!(mu.abs() < 1e-10, "{mu}");
    // The solve fixes Σp = 0; the shift restores the exact mean 7.
    assert!((ev.shift - 7.0).abs() < 1e-2, "{}", ev.shift);
}

#[test]
fn bad_references_are_errors() {
    let problem = quadratic_problem(ConditionKind::Dirichlet);
    let parts = Particles::lattice(&problem.domain, LatticeSpec::regular(0.1)).unwrap();
    let five = FivePointAt { dr: parts.dr };
    let setup = setup_for(&problem, &parts, &five);
    let mut d = Walls { tie_first: false }.discretise(&setup).unwrap();
    d.ghosts.push(Ghost {
        position: Vec2::new(-0.1, 0.5),
        class: "x",
        value: Affine::node(NodeRef::Extra(9999)),
    });
    assert!(matches!(assemble(&setup, d), Err(Error::Discretisation(_))));

    let mut d = Walls { tie_first: true }.discretise(&setup).unwrap();
    d.tied.push((1, Affine::node(NodeRef::Fluid(0))));
    let err = assemble(&setup, d).unwrap_err().to_string();
    assert!(err.contains("tied itself"), "{err}");
}

#[test]
fn a_missing_closure_gives_a_stencil_error_not_a_panic() {
    let problem = quadratic_problem(ConditionKind::Dirichlet);
    // No walls: the near-wall particles lack neighbours.
    let fail = pipeline::run(
        &problem,
        LatticeSpec::regular(0.1),
        1.01 * 0.1,
        &NoWalls,
        &FivePoint,
    )
    .unwrap_err();
    let err = fail.to_string();
    assert!(
        err.contains("five-point") && err.contains("neighbours"),
        "{err}"
    );
    // The failure keeps what was known when the assembly stopped.
    assert!(fail.diagnostics.contains(&("fluid_particles".into(), 81.0)));
    assert!(matches!(fail.error, Error::Stencil(_)));
}

/// Contributes nothing.
struct NoWalls;

impl BoundaryTreatment for NoWalls {
    fn capabilities(&self) -> bcbench_core::Capabilities {
        bcbench_core::Capabilities::all(
            bcbench_core::Layout::VertexCentred,
            "test stub",
            bcbench_core::Sharpness::ANY,
        )
    }
    fn discretise(&self, _: &Setup<'_>) -> Result<Discretisation, Error> {
        Ok(Discretisation::default())
    }
}

#[test]
fn particles_are_deterministic_and_stay_inside() {
    let domain = shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    let spec = LatticeSpec {
        noise: 0.3,
        seed: 42,
        ..LatticeSpec::regular(0.05)
    };
    let a = Particles::lattice(&domain, spec).unwrap();
    let b = Particles::lattice(&domain, spec).unwrap();
    assert_eq!(a, b);
    let c = Particles::lattice(&domain, LatticeSpec { seed: 43, ..spec }).unwrap();
    assert_ne!(a.positions, c.positions);
    for (i, p) in a.positions.iter().enumerate() {
        assert!((p - a.site_position(i)).norm() <= 0.3 * 0.05 + 1e-15);
        assert!(domain.signed_distance(*p) > 0.0);
    }
    assert!(
        Particles::lattice(
            &domain,
            LatticeSpec {
                noise: -0.1,
                ..spec
            }
        )
        .is_err()
    );
    assert!(Particles::lattice(&domain, LatticeSpec { noise: 0.6, ..spec }).is_err());
}

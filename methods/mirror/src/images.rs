//! The images of near-wall fluid particles and their pressures.
//!
//! For a fluid particle `i` at `x_i` with pressure `p_i`, and the boundary data of Eq. 2
//! (`∂p/∂n = q` on Neumann pieces, `p = p̄` on Dirichlet pieces):
//!
//! - **Wall images.** Across every piece the particle faces (see `reflection`) at a depth
//!   `s < reach · r_e`, with foot `x_f` and outward normal `n`:
//!
//!   ```text
//!   x' = x_i + 2 s n,
//!   Neumann:    p' = p_i + 2 s q(x_f),
//!   Dirichlet:  p' = 2 p̄(x_f) − p_i.
//!   ```
//!
//!   Usually this is the one piece nearest to the particle; near a convex corner it is both
//!   pieces meeting there.
//! - **Vertex images.** Through every convex corner `x_v` (interior angle below π) closer
//!   than `reach · r_e`, when the particle has wall images across both pieces meeting there:
//!
//!   ```text
//!   x' = 2 x_v − x_i,
//!   same condition on both pieces:   p' = p_i + 2 g · (x_v − x_i),
//!   one Neumann, one Dirichlet:      p' = 2 p̄(x_v) − p_i,
//!   ```
//!
//!   where `g` is the gradient at the vertex given by the two pieces' data: `n_k · g = q_k(x_v)`
//!   on a Neumann piece, `τ_k · g = ∂p̄/∂τ_k(x_v)` (the tangential derivative of the Dirichlet
//!   data) on a Dirichlet piece, with `n_k`, `τ_k` the piece's outward normal and tangent at
//!   the vertex. The parity follows the composition of the two wall reflections, which is
//!   the point reflection at a right angle: two even (Neumann) or two odd (Dirichlet)
//!   reflections give an even image, one of each an odd one.
//!
//! Entry point: [`mirror_images`].
//!
//! # note
//! Each value is exact when `p` is linear, since the image and the particle are symmetric
//! about the foot (or the vertex). The even values are exact for quadratic `p` too, because
//! `p(x_c + d) − p(x_c − d) = 2 ∇p(x_c) · d` has no even-order term; the odd ones miss
//! `p(x_c + d) + p(x_c − d) − 2 p(x_c) = dᵀ H d` (`s² ∂²p/∂n²` for a wall image). Concave corners are rejected, and so is
//! any image that would lie inside Ω (a wall thinner than the reach, or a strongly curved
//! concave arc): the construction assumes the wall hides a mirror half-plane.

use bcbench_core::{Affine, ConditionKind, Domain, Error, Ghost, NodeRef, Problem, Setup, Vec2};

use crate::reflection::{point_image, reflect};

/// A vertex is a corner when its interior angle differs from π by more than this (radians):
/// far above the round-off of the angle, far below any corner a domain is drawn with.
const ANGLE_TOL: f64 = 1e-9;

/// Ghost class of a wall image.
pub(crate) const WALL_CLASS: &str = "mirror";
/// Ghost class of a vertex image.
pub(crate) const VERTEX_CLASS: &str = "mirror-vertex";

/// A convex corner of the boundary.
#[derive(Debug, Clone, Copy)]
struct Corner {
    position: Vec2,
    /// The piece that ends at the corner.
    before: usize,
    /// The piece that starts at the corner.
    after: usize,
}

/// The images of one case, with counts for the diagnostics.
#[derive(Debug, Clone, Default)]
pub(crate) struct Images {
    /// The images, particle by particle (wall images in piece order, then vertex images in
    /// vertex order).
    pub ghosts: Vec<Ghost>,
    /// Fluid particles with at least one image.
    pub imaged_particles: usize,
    /// Fluid particles with wall images across two or more pieces.
    pub multi_wall_particles: usize,
    /// For every wall image, in the order of `ghosts`: the piece it is reflected across, its
    /// foot on that piece and the fluid particle it images.
    pub feet: Vec<Foot>,
}

/// Where a wall image comes from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Foot {
    /// The piece it is reflected across.
    pub piece: usize,
    /// The foot of the particle on that piece.
    pub position: Vec2,
    /// The imaged fluid particle.
    pub particle: usize,
    /// The image, an index into `ghosts`.
    pub ghost: usize,
}

impl Images {
    /// How many of the images are vertex images.
    pub(crate) fn vertex_images(&self) -> usize {
        self.ghosts
            .iter()
            .filter(|g| g.class == VERTEX_CLASS)
            .count()
    }
}

/// The convex corners of `domain`; a concave corner is [`Error::Unsupported`].
fn corners(domain: &Domain, treatment: &str) -> Result<Vec<Corner>, Error> {
    let n = domain.pieces().len();
    let mut out = Vec::new();
    for v in domain.vertices() {
        let bend = v.interior_angle - std::f64::consts::PI;
        if bend > ANGLE_TOL {
            return Err(Error::Unsupported {
                treatment: treatment.into(),
                message: format!(
                    "concave corner at ({:.6}, {:.6}) (interior angle {:.4} rad): mirror images \
                     across one wall would land inside the fluid near the other",
                    v.position.x, v.position.y, v.interior_angle
                ),
            });
        }
        if bend < -ANGLE_TOL {
            out.push(Corner {
                position: v.position,
                before: (v.piece + n - 1) % n,
                after: v.piece,
            });
        }
    }
    Ok(out)
}

/// The value of a wall image of fluid particle `i` across a piece with condition `kind`,
/// foot `foot`, normal `normal`, depth `depth` (Eq. 2 mirrored across the wall).
fn wall_value(
    problem: &Problem,
    kind: ConditionKind,
    i: usize,
    foot: Vec2,
    normal: Vec2,
    depth: f64,
) -> Affine {
    let node = NodeRef::Fluid(i);
    match kind {
        ConditionKind::Neumann => Affine {
            terms: vec![(node, 1.0)],
            constant: 2.0 * depth * problem.flux(foot, normal),
        },
        ConditionKind::Dirichlet => Affine {
            terms: vec![(node, -1.0)],
            constant: 2.0 * problem.dirichlet(foot),
        },
    }
}

/// The value of the vertex image of fluid particle `i` at `x` through corner `c`.
fn vertex_value(problem: &Problem, c: &Corner, i: usize, x: Vec2) -> Affine {
    let node = NodeRef::Fluid(i);
    let (kb, ka) = (problem.condition(c.before), problem.condition(c.after));
    if kb != ka {
        return Affine {
            terms: vec![(node, -1.0)],
            constant: 2.0 * problem.dirichlet(c.position),
        };
    }
    // One linear condition on the vertex gradient per piece: (direction, derivative).
    let condition = |k: usize, t: f64| -> (Vec2, f64) {
        match problem.condition(k) {
            ConditionKind::Neumann => (problem.domain.normal(k, t), problem.neumann(k, t)),
            ConditionKind::Dirichlet => {
                let tau = problem.domain.pieces()[k].tangent(t);
                (tau, problem.solution.gradient(c.position).dot(&tau))
            }
        }
    };
    let ((a1, d1), (a2, d2)) = (condition(c.before, 1.0), condition(c.after, 0.0));
    // Cramer's rule; |det| = |sin(π − angle)| > 0 at a corner for either pair of directions.
    let det = a1.x * a2.y - a1.y * a2.x;
    let g = Vec2::new(a2.y * d1 - a1.y * d2, a1.x * d2 - a2.x * d1) / det;
    Affine {
        terms: vec![(node, 1.0)],
        constant: 2.0 * g.dot(&(c.position - x)),
    }
}

/// The images of every fluid particle closer than `reach · r_e` to the wall.
///
/// Fails with [`Error::Unsupported`] on a concave corner or when an image would lie inside Ω.
/// Cost: O(N_wall · P) for N_wall near-wall particles and P pieces.
pub(crate) fn mirror_images(
    setup: &Setup<'_>,
    reach: f64,
    treatment: &str,
) -> Result<Images, Error> {
    let problem = setup.problem;
    let domain = &problem.domain;
    let limit = reach * setup.ctx.re;
    let corners = corners(domain, treatment)?;
    let mut out = Images::default();
    let mut faced = Vec::new();
    for (i, &x) in setup.particles.positions.iter().enumerate() {
        if domain.signed_distance(x) >= limit {
            continue;
        }
        let first = out.ghosts.len();
        faced.clear();
        for k in 0..domain.pieces().len() {
            let Some(r) = reflect(domain, k, x).filter(|r| r.depth < limit) else {
                continue;
            };
            faced.push(k);
            out.feet.push(Foot {
                piece: k,
                position: r.foot,
                particle: i,
                ghost: out.ghosts.len(),
            });
            let value = wall_value(problem, problem.condition(k), i, r.foot, r.normal, r.depth);
            out.ghosts.push(Ghost {
                position: r.image,
                class: WALL_CLASS,
                value,
            });
        }
        for c in &corners {
            if (x - c.position).norm() < limit
                && faced.contains(&c.before)
                && faced.contains(&c.after)
            {
                let value = vertex_value(problem, c, i, x);
                out.ghosts.push(Ghost {
                    position: point_image(c.position, x),
                    class: VERTEX_CLASS,
                    value,
                });
            }
        }
        if let Some(g) = out.ghosts[first..]
            .iter()
            .find(|g| domain.signed_distance(g.position) >= 0.0)
        {
            return Err(Error::Unsupported {
                treatment: treatment.into(),
                message: format!(
                    "the image ({:.6}, {:.6}) of the fluid particle at ({:.6}, {:.6}) lies inside \
                     the domain: a wall is thinner than, or curved tighter than, the reach {limit:.6}",
                    g.position.x, g.position.y, x.x, x.y
                ),
            });
        }
        out.imaged_particles += usize::from(out.ghosts.len() > first);
        out.multi_wall_particles += usize::from(faced.len() > 1);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ConditionKind::{Dirichlet, Neumann};
    use bcbench_core::testing::{self, Quadratic};
    use bcbench_core::{
        Arc, Particles, Piece, SchemeContext, Segment, Stencil, StencilError, shapes,
    };
    use std::f64::consts::FRAC_PI_2;

    /// Images do not depend on the interior scheme; this one is never asked for weights.
    struct NoScheme;
    impl Stencil for NoScheme {
        fn laplacian(&self, _: Vec2, _: &[Vec2], w: &mut Vec<f64>) -> Result<(), StencilError> {
            w.clear();
            Ok(())
        }
    }

    struct Case {
        problem: Problem,
        particles: Particles,
        ctx: SchemeContext,
    }

    impl Case {
        /// `p` on `n` nodes across, particles moved by up to `noise · dr` (seed 7).
        fn new(domain: Domain, p: [f64; 6], bc: Vec<ConditionKind>, n: usize, noise: f64) -> Self {
            let solution = std::sync::Arc::new(Quadratic(p));
            let case = testing::Case::new(domain, solution, &bc)
                .nodes(n)
                .noise(noise, 7);
            Self {
                particles: case.particles().unwrap(),
                ctx: case.ctx(),
                problem: case.problem,
            }
        }

        fn images(&self) -> Result<Images, Error> {
            let setup = Setup {
                problem: &self.problem,
                particles: &self.particles,
                interior: &NoScheme,
                ctx: self.ctx,
            };
            mirror_images(&setup, 1.0, "mirror")
        }

        /// For every image: its particle's position, its position, and exact minus mirrored
        /// value when every fluid particle carries the exact pressure.
        fn defects(&self) -> Vec<(Vec2, Vec2, f64)> {
            let exact = &self.problem.solution;
            self.images()
                .unwrap()
                .ghosts
                .iter()
                .map(|g| {
                    let [(NodeRef::Fluid(i), c)] = g.value.terms[..] else {
                        panic!("one fluid term")
                    };
                    let xi = self.particles.positions[i];
                    let mirrored = c * exact.value(xi) + g.value.constant;
                    (xi, g.position, exact.value(g.position) - mirrored)
                })
                .collect()
        }
    }

    fn domains() -> Vec<Domain> {
        let pentagon: Vec<Vec2> = (0..5)
            .map(|k| {
                let a = FRAC_PI_2 + k as f64 * std::f64::consts::TAU / 5.0;
                Vec2::new(a.cos(), a.sin())
            })
            .collect();
        vec![
            shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap(),
            shapes::triangle(
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(0.0, 1.0),
            )
            .unwrap(),
            shapes::sector(Vec2::zeros(), 1.0, 0.0, FRAC_PI_2).unwrap(),
            shapes::polygon(&pentagon).unwrap(),
        ]
    }

    /// `x + x² + 3xy − 2y²`.
    const QUADRATIC: [f64; 6] = [0.0, 1.0, 0.0, 1.0, 3.0, -2.0];
    /// `1 + 2x − 3y`.
    const LINEAR: [f64; 6] = [1.0, 2.0, -3.0, 0.0, 0.0, 0.0];
    /// `x`.
    const X: [f64; 6] = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0];

    /// `dᵀ H d` for the Hessian of [`QUADRATIC`].
    fn hessian_form(d: Vec2) -> f64 {
        2.0 * d.x * d.x + 6.0 * d.x * d.y - 4.0 * d.y * d.y
    }
    /// Round-off of O(1) values on a unit domain, with a wide margin.
    const ROUND_OFF: f64 = 1e-12;

    #[test]
    fn images_reproduce_linear_fields_for_every_condition() {
        for domain in domains() {
            let pieces = domain.pieces().len();
            let mixed: Vec<_> = (0..pieces)
                .map(|k| if k % 2 == 0 { Neumann } else { Dirichlet })
                .collect();
            for bc in [vec![Neumann], vec![Dirichlet], mixed] {
                for noise in [0.0, 0.3] {
                    let case = Case::new(domain.clone(), LINEAR, bc.clone(), 15, noise);
                    let d = case.defects();
                    assert!(!d.is_empty());
                    for (xi, x, e) in d {
                        assert!(
                            e.abs() < ROUND_OFF,
                            "{bc:?}: image {x} of {xi} is off by {e:e}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn neumann_images_reproduce_quadratic_fields() {
        for domain in domains() {
            let case = Case::new(domain, QUADRATIC, vec![Neumann], 15, 0.3);
            for (xi, x, e) in case.defects() {
                assert!(e.abs() < ROUND_OFF, "image {x} of {xi} is off by {e:e}");
            }
        }
    }

    #[test]
    fn odd_images_miss_exactly_the_second_derivative_along_the_pair() {
        // p(x') + p(x_i) − 2 p(midpoint) = ¼ (x' − x_i)ᵀ H (x' − x_i) for a quadratic p, where
        // the midpoint is the foot (wall image) or the vertex (vertex image). All-Dirichlet
        // vertex images are even, hence exact.
        for domain in domains() {
            let case = Case::new(domain.clone(), QUADRATIC, vec![Dirichlet], 15, 0.3);
            let images = case.images().unwrap();
            let vertex = images.vertex_images();
            assert!(vertex > 0);
            for ((xi, x, e), g) in case.defects().into_iter().zip(&images.ghosts) {
                let want = if g.class == VERTEX_CLASS {
                    0.0
                } else {
                    0.25 * hessian_form(x - xi)
                };
                assert!(
                    (e - want).abs() < ROUND_OFF,
                    "image {x} of {xi}: {e:e} vs {want:e}"
                );
            }
            // Mixed corners: every vertex image is odd.
            let mixed =
                (0..domain.pieces().len()).map(|k| if k % 2 == 0 { Neumann } else { Dirichlet });
            let case = Case::new(domain, QUADRATIC, mixed.collect(), 15, 0.3);
            let images = case.images().unwrap();
            for ((xi, x, e), g) in case.defects().into_iter().zip(&images.ghosts) {
                let odd = g.value.terms[0].1 < 0.0;
                let want = if odd {
                    0.25 * hessian_form(x - xi)
                } else {
                    0.0
                };
                assert!(
                    (e - want).abs() < ROUND_OFF,
                    "image {x} of {xi}: {e:e} vs {want:e}"
                );
            }
        }
    }

    #[test]
    fn box_image_counts_follow_from_the_lattice() {
        // n nodes a side, r_e = 2.1 dr: the two rows at depth dr and 2dr get images across
        // their wall; of the particles near a corner, the 2×2 block within 2.1 dr of both walls
        // has two wall images, and only the diagonal neighbour (√2 dr < r_e < √5 dr) is close
        // enough to the vertex for a vertex image.
        let n = 11;
        let m = n - 2;
        let case = Case::new(
            shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap(),
            X,
            vec![Neumann],
            n,
            0.0,
        );
        let images = case.images().unwrap();
        let vertex = images.vertex_images();
        assert_eq!(vertex, 4);
        assert_eq!(images.ghosts.len() - vertex, 4 * 2 * m);
        assert_eq!(images.imaged_particles, m * m - (m - 4) * (m - 4));
        assert_eq!(images.multi_wall_particles, 4 * 4);
        for g in &images.ghosts {
            assert!(case.problem.domain.signed_distance(g.position) < -0.5 * case.ctx.dr);
        }
    }

    #[test]
    fn a_concave_corner_is_unsupported() {
        assert_unsupported(testing::l_shape(1.0), 21, "concave");
    }

    /// Asserts that imaging the Neumann `domain` at `n` nodes is `Unsupported`, saying `why`.
    #[track_caller]
    fn assert_unsupported(domain: Domain, n: usize, why: &str) {
        let err = Case::new(domain, X, vec![Neumann], n, 0.0)
            .images()
            .unwrap_err();
        assert!(
            matches!(err, Error::Unsupported { .. }) && err.to_string().contains(why),
            "{err}"
        );
    }

    #[test]
    fn an_image_inside_the_domain_is_unsupported() {
        // A box with a fin 0.06 wide and a round tip rising from the bottom: no concave corner,
        // but at dr = 0.05 (r_e = 0.105) the particle at x = 0.9 is imaged to x = 1.04, past
        // the fin's far face at x = 1.03.
        let seg = |a: (f64, f64), b: (f64, f64)| {
            Piece::Segment(Segment {
                a: Vec2::new(a.0, a.1),
                b: Vec2::new(b.0, b.1),
            })
        };
        let tip = Piece::Arc(Arc {
            centre: Vec2::new(1.0, 1.0),
            radius: 0.03,
            start: std::f64::consts::PI,
            sweep: -std::f64::consts::PI,
        });
        let fin = Domain::new(vec![
            seg((0.0, 0.0), (0.97, 0.0)),
            seg((0.97, 0.0), (0.97, 1.0)),
            tip,
            seg((1.03, 1.0), (1.03, 0.0)),
            seg((1.03, 0.0), (2.0, 0.0)),
            seg((2.0, 0.0), (2.0, 2.0)),
            seg((2.0, 2.0), (0.0, 2.0)),
            seg((0.0, 2.0), (0.0, 0.0)),
        ])
        .unwrap();
        assert!(
            fin.vertices()
                .iter()
                .all(|v| v.interior_angle < std::f64::consts::PI + ANGLE_TOL)
        );
        assert_unsupported(fin, 41, "inside");
    }
}

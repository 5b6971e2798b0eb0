//! bcbench-wall-sites: the wall region on the lattice, and what the boundary data say at each
//! of its sites. Shared by the treatments that value lattice dummies through a mirror point
//! (`mdbc`, `ghost`) or a kernel average (`adami`), with the common part of their
//! interpolations ([`fit`]); it is a helper library, not a plugin.
//!
//! Dummy sites are the lattice nodes `origin + dr (i, j)` that carry no fluid particle, lie no
//! deeper than `r_e` outside Γ and have a fluid particle within `r_e` (every other node is
//! seen by no stencil). On the paper's box these are the rows on the walls (`s = 0`) and one
//! row outside (`s = −dr`).
//!
//! Each site gets its *foot*: the nearest point of Γ, and the datum there. On a piece the
//! Neumann datum fixes the normal component of `∇p`, `g = q n`. When the nearest point is a
//! vertex (the site lies in the vertex's normal cone), both pieces' data fix the whole
//! gradient: `n₁ · g = q₁`, `n₂ · g = q₂`. A Dirichlet datum on either piece gives the wall
//! value instead.

#![deny(missing_docs)]

pub mod fit;
mod plane;
#[cfg(feature = "testing")]
pub mod testing;

pub use plane::Plane;

use bcbench_core::{
    Affine, BoundaryPoint, BoundaryProbe, CellList, ConditionKind, Discretisation, Error, Ghost,
    Nearest, Particles, Problem, Setup, Vec2,
};

use crate::fit::{Basis, interpolate};

/// What the boundary data say at a foot point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Datum {
    /// The part of `∇p` fixed by Neumann data: `q n` on a piece, the whole gradient at a
    /// vertex between two Neumann pieces.
    Neumann {
        /// The known gradient.
        gradient: Vec2,
    },
    /// The wall pressure `p̄`.
    Dirichlet {
        /// The value.
        value: f64,
    },
}

/// The nearest point of Γ to a site and the datum there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foot {
    /// Whether the foot is a vertex reached off the pieces' normals.
    pub vertex: bool,
    /// The site's mirror image: its reflection across the tangent line at the foot, or
    /// through the vertex. The site and its image are symmetric about the foot.
    pub mirror: Vec2,
    /// The site's reflection across the tangent line moved inwards by the site's plane shift
    /// ([`Plane::shift`]; through the vertex of the two moved lines at a vertex foot).
    pub shifted: Vec2,
    /// The datum there.
    pub datum: Datum,
}

/// Nodes this close (relative to `dr`) count as on the foot.
const ON_WALL: f64 = 1e-9;
/// A displacement whose tangential part exceeds this fraction of its length is not along the
/// piece's normal: the foot is a vertex.
const OFF_NORMAL: f64 = 1e-6;
/// Normals closer to parallel than this (|n₁ × n₂|) meet at a smooth junction.
const PARALLEL: f64 = 1e-6;

/// The normals and the point of vertex `v` (where piece `v − 1` ends and piece `v` starts).
fn vertex_normals(problem: &Problem, v: usize) -> (Vec2, Vec2, Vec2) {
    let pieces = problem.domain.pieces();
    let m = pieces.len();
    let prev = (v + m - 1) % m;
    (
        problem.domain.normal(prev, 1.0),
        problem.domain.normal(v, 0.0),
        pieces[v].point(0.0),
    )
}

/// The vector `g` with `n₁ · g = a₁` and `n₂ · g = a₂`; for (nearly) parallel normals, a
/// smooth junction, `½ (a₁ + a₂) n̄` with the mean normal `n̄`.
fn solve_normals(n1: Vec2, n2: Vec2, a1: f64, a2: f64) -> Vec2 {
    let det = n1.x * n2.y - n1.y * n2.x;
    if det.abs() > PARALLEL {
        // Cramer's rule for [n₁ᵀ; n₂ᵀ] g = [a₁; a₂].
        Vec2::new((a1 * n2.y - a2 * n1.y) / det, (n1.x * a2 - n2.x * a1) / det)
    } else {
        0.5 * (a1 + a2) * (n1 + n2).normalize()
    }
}

/// The datum at vertex `v` (where piece `v − 1` ends and piece `v` starts).
fn vertex_datum(problem: &Problem, v: usize) -> Datum {
    let pieces = problem.domain.pieces();
    let m = pieces.len();
    let (prev, next) = ((v + m - 1) % m, v);
    let at = pieces[next].point(0.0);
    if problem.condition(prev) == ConditionKind::Dirichlet
        || problem.condition(next) == ConditionKind::Dirichlet
    {
        return Datum::Dirichlet {
            value: problem.dirichlet(at),
        };
    }
    let (n1, q1) = (problem.domain.normal(prev, 1.0), problem.neumann(prev, 1.0));
    let (n2, q2) = (problem.domain.normal(next, 0.0), problem.neumann(next, 0.0));
    let gradient = solve_normals(n1, n2, q1, q2);
    Datum::Neumann { gradient }
}

/// The datum on piece `piece` at parameter `t`.
fn piece_datum(problem: &Problem, piece: usize, t: f64) -> Datum {
    match problem.condition(piece) {
        ConditionKind::Neumann => Datum::Neumann {
            gradient: problem.neumann(piece, t) * problem.domain.normal(piece, t),
        },
        ConditionKind::Dirichlet => Datum::Dirichlet {
            value: problem.dirichlet(problem.domain.pieces()[piece].point(t)),
        },
    }
}

/// The nearest point of Γ to a site and the datum there, without the mirror points of
/// [`Foot`] (nor [`foot`]'s acute-corner fallback): what a treatment that averages the fluid
/// around the site itself needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SiteDatum {
    /// Whether the nearest point is a vertex reached off the pieces' normals.
    pub vertex: bool,
    /// The datum there: the vertex's (both pieces' data) at a vertex, the piece's otherwise.
    pub datum: Datum,
}

/// [`site_datum`], with the nearest boundary point, the site's distance along its normal and
/// the index of the nearest vertex.
fn locate(problem: &Problem, x: Vec2, dr: f64) -> (SiteDatum, Nearest, f64, usize) {
    let near = problem.domain.nearest(x);
    let d = x - near.point;
    let along = d.dot(&near.normal);
    let off = (d.norm_squared() - along * along).max(0.0).sqrt();
    let vertex = near.distance > ON_WALL * dr && off > OFF_NORMAL * near.distance;
    let m = problem.domain.pieces().len();
    let v = if near.t < 0.5 {
        near.piece
    } else {
        (near.piece + 1) % m
    };
    let datum = if vertex {
        vertex_datum(problem, v)
    } else {
        piece_datum(problem, near.piece, near.t)
    };
    (SiteDatum { vertex, datum }, near, along, v)
}

/// The nearest point of `x` on Γ (sites within `1e-9 dr` of it count as on it) and its datum.
pub fn site_datum(problem: &Problem, x: Vec2, dr: f64) -> SiteDatum {
    locate(problem, x, dr).0
}

/// The foot of `x` on Γ and its datum. `plane` gives the inward shift of the reflection line
/// of [`Foot::shifted`] ([`Plane::shift`], with the smallest image distance `min_image`, a
/// length).
pub fn foot(problem: &Problem, x: Vec2, dr: f64, plane: Plane, min_image: f64) -> Foot {
    let (SiteDatum { vertex, datum }, near, along, v) = locate(problem, x, dr);
    let (mut datum, mut vertex) = (datum, vertex);
    // At a vertex foot the true image is the point reflection, `2 |x − x_v|` from the site.
    let outward = if vertex { near.distance } else { along };
    let plane_shift = plane.shift(outward, min_image, dr);
    // Where the moved reflection leaves Ω and the moved vertex is the interpolation point
    // (below), the derived plane keeps that point at half the smallest image distance inside,
    // so that it is interpolated from fluid on both sides rather than extrapolated.
    let fallback_shift = match plane {
        Plane::Auto => plane_shift.max(0.5 * min_image),
        Plane::Shift(_) => plane_shift,
    };
    let plane_rule = plane;
    let plane = plane_shift;
    let (mirror, mut shifted) = if vertex {
        // The moved lines n_k · (y − x_v) = −plane meet at the moved vertex.
        let (n1, n2, at) = vertex_normals(problem, v);
        let moved = at + solve_normals(n1, n2, -plane, -plane);
        // The vertex gradient is the whole gradient, so any interpolation point is exact for
        // linear fields; at an acute corner the reflection can leave Ω, and the moved vertex,
        // which is inside, is used instead.
        let reflected = 2.0 * moved - x;
        let shifted = if problem.domain.signed_distance(reflected) > 0.0 {
            reflected
        } else {
            moved
        };
        (2.0 * at - x, shifted)
    } else {
        (
            x - 2.0 * along * near.normal,
            x - 2.0 * (along + plane) * near.normal,
        )
    };
    // Near an acute corner the moved reflection of a wall site can leave Ω, where no fluid
    // particle surrounds it. There the nearest vertex's gradient (the whole gradient, from
    // both pieces' data) replaces `q n`, and the moved vertex is the interpolation point.
    if !vertex
        && matches!(datum, Datum::Neumann { .. })
        && problem.domain.signed_distance(shifted) <= 0.0
        && let Some(corner) = problem
            .domain
            .vertices()
            .into_iter()
            .min_by(|a, b| (a.position - x).norm().total_cmp(&(b.position - x).norm()))
        && let Datum::Neumann { gradient } = vertex_datum(problem, corner.piece)
    {
        let (n1, n2, at) = vertex_normals(problem, corner.piece);
        // The moved vertex `at + k u` lies `k` inside both pieces.
        let u = solve_normals(n1, n2, -1.0, -1.0);
        let mut k = fallback_shift;
        if matches!(plane_rule, Plane::Auto) {
            // No closer than `min_image` to the site: the larger root of |x − at − k u| = m.
            let w = x - at;
            let (a, b) = (u.norm_squared(), w.dot(&u));
            let disc = b * b - a * (w.norm_squared() - min_image * min_image);
            if disc > 0.0 {
                k = k.max((b + disc.sqrt()) / a);
            }
        }
        shifted = at + k * u;
        datum = Datum::Neumann { gradient };
        vertex = true;
    }
    Foot {
        vertex,
        datum,
        mirror,
        shifted,
    }
}

/// The datum at a boundary sample point (a vertex's datum at a corner).
pub fn boundary_datum(problem: &Problem, b: &BoundaryPoint) -> Datum {
    if b.corner {
        vertex_datum(problem, b.piece)
    } else {
        piece_datum(problem, b.piece, b.t)
    }
}

/// How a mirror-site treatment names and sizes its sites (see [`mirror_sites`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MirrorSites {
    /// The treatment's registered name, for errors.
    pub treatment: &'static str,
    /// The [`Ghost::class`] of every site.
    pub class: &'static str,
    /// The diagnostics' name of the sites (`"<sites>"`, `"<sites>_at_vertices"`).
    pub sites: &'static str,
    /// The kernel radius of the interpolation, in units of `r_e`.
    pub support: f64,
    /// The reciprocal condition number below which the interpolation takes Shepard weights.
    pub min_rcond: f64,
    /// Where the Neumann mirror plane lies.
    pub plane: Plane,
    /// The smallest distance between a site and its Neumann interpolation point under
    /// [`Plane::Auto`], in units of `dr`.
    pub min_image: f64,
}

impl MirrorSites {
    /// The fields in their declared order: the names (`treatment`, `class`, `sites`), then
    /// the interpolation's sizes (`support`, `min_rcond`) and the mirror plane (`plane`,
    /// `min_image`).
    pub fn new(
        treatment: &'static str,
        class: &'static str,
        sites: &'static str,
        (support, min_rcond): (f64, f64),
        plane: Plane,
        min_image: f64,
    ) -> Self {
        Self {
            treatment,
            class,
            sites,
            support,
            min_rcond,
            plane,
            min_image,
        }
    }
}

/// The discretisation of a treatment that values every dummy site `x` by interpolation
/// ([`interpolate`] with `basis`) at its mirror point, with the boundary datum:
///
/// ```text
/// p_x = p(x_s) + g · (x − x_s)     (Neumann: x_s the shifted mirror point, g the datum)
/// p_x = 2 p̄ − p(x_m)               (Dirichlet: the foot is the midpoint of x and x_m)
/// ```
///
/// and probes the wall pressure by the same interpolation at the boundary sample points (none where
/// the fit falls back to Shepard weights or no fluid is in reach). Diagnostics: the sites,
/// those with a vertex foot, the Shepard fallbacks, the probes without a fit, the kernel
/// radius over `dr` and the smallest distance between a Neumann site and its interpolation
/// point over `dr`.
///
/// # Errors
/// [`Error::Unsupported`] if a mirror point has no fluid particle within the kernel radius.
pub fn mirror_sites(
    setup: &Setup<'_>,
    spec: &MirrorSites,
    basis: &impl Basis,
) -> Result<Discretisation, Error> {
    let problem = setup.problem;
    let particles = setup.particles;
    let dr = setup.ctx.dr;
    let radius = spec.support * setup.ctx.re;
    let min_image = spec.min_image * dr;
    let cells = CellList::new(&particles.positions, radius);
    let mut near = Vec::new();
    let weights = |x: Vec2, near: &mut Vec<usize>| {
        interpolate(basis, &cells, x, radius, spec.min_rcond, near)
    };
    let mut disc = Discretisation::default();
    let (mut vertex_feet, mut shepard) = (0usize, 0usize);
    let mut closest_image = f64::INFINITY;

    let no_fluid = |at: Vec2| Error::Unsupported {
        treatment: spec.treatment.into(),
        message: format!(
            "no fluid particle within the kernel radius {radius:.4e} of ({:.6}, {:.6})",
            at.x, at.y
        ),
    };
    for x in dummy_sites(problem, particles, setup.ctx.re) {
        let mut foot = foot(problem, x, dr, spec.plane, min_image);
        let point = |f: &Foot| match f.datum {
            Datum::Neumann { .. } => f.shifted,
            Datum::Dirichlet { .. } => f.mirror,
        };
        let mut at = point(&foot);
        let mut w = weights(at, &mut near).ok_or_else(|| no_fluid(at))?;
        // Under the derived plane a true mirror image can land where the linear fit is
        // degenerate (the thin wedge of an acute corner): that site takes the fixed shift of
        // half the smallest image distance instead, whose point lies deeper in the fluid.
        if w.shepard && spec.plane == Plane::Auto && matches!(foot.datum, Datum::Neumann { .. }) {
            let half = Plane::Shift(0.5 * spec.min_image);
            foot = crate::foot(problem, x, dr, half, min_image);
            at = point(&foot);
            w = weights(at, &mut near).ok_or_else(|| no_fluid(at))?;
        }
        vertex_feet += usize::from(foot.vertex);
        if matches!(foot.datum, Datum::Neumann { .. }) {
            closest_image = closest_image.min((x - at).norm());
        }
        shepard += usize::from(w.shepard);
        let value = match foot.datum {
            // On a piece x − x_s is along the normal, so g · (x − x_s) = |x − x_s| q; at a
            // vertex g is the whole gradient.
            Datum::Neumann { gradient } => w.affine(1.0, gradient.dot(&(x - at))),
            Datum::Dirichlet { value } => w.affine(-1.0, 2.0 * value),
        };
        disc.ghosts.push(Ghost {
            position: x,
            class: spec.class,
            value,
        });
    }

    // A boundary point with no fluid particle in reach, or only a degenerate fit (the
    // triangle's 45° vertices), has no first-order pressure to report.
    let skipped;
    (disc.probes, skipped) = probes(problem, dr, |b, _| {
        weights(b.position, &mut near)
            .filter(|w| !w.shepard)
            .map(|w| w.affine(1.0, 0.0))
    });
    disc.diagnostics = vec![
        (spec.sites.into(), disc.ghosts.len() as f64),
        (format!("{}_at_vertices", spec.sites), vertex_feet as f64),
        ("shepard_fallbacks".into(), shepard as f64),
        ("probes_without_fit".into(), skipped as f64),
        ("kernel_radius_over_dr".into(), radius / dr),
    ];
    // The smallest distance between a Neumann site and its interpolation point (only with
    // Neumann sites): 0 is a site that is its own image.
    if closest_image.is_finite() {
        disc.diagnostics
            .push(("min_image_distance_over_dr".into(), closest_image / dr));
    }
    Ok(disc)
}

/// The wall-pressure probes at the boundary sample points of spacing `dr`: the Dirichlet
/// value, or what `neumann` makes of a point and its Neumann gradient (`None`: no probe
/// there). Returns the probes and the number of points `neumann` declined.
pub fn probes(
    problem: &Problem,
    dr: f64,
    mut neumann: impl FnMut(&BoundaryPoint, Vec2) -> Option<Affine>,
) -> (Vec<BoundaryProbe>, usize) {
    let mut out = Vec::new();
    let mut declined = 0;
    for b in problem.domain.sample_boundary(dr) {
        let value = match boundary_datum(problem, &b) {
            Datum::Dirichlet { value } => Affine::constant(value),
            Datum::Neumann { gradient } => match neumann(&b, gradient) {
                Some(v) => v,
                None => {
                    declined += 1;
                    continue;
                }
            },
        };
        out.push(BoundaryProbe {
            position: b.position,
            arc_length: b.arc_length,
            value,
        });
    }
    (out, declined)
}

/// The dummy sites (see the module documentation), in lattice order (row by row).
pub fn dummy_sites(problem: &Problem, particles: &Particles, re: f64) -> Vec<Vec2> {
    let domain = &problem.domain;
    let cells = CellList::new(&particles.positions, re);
    let mut near = Vec::new();
    let mut out = Vec::new();
    for (x, _) in particles.empty_sites(domain, -re) {
        cells.within(x, re, &mut near);
        if !near.is_empty() {
            out.push(x);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    use bcbench_core::testing::{Quadratic, paper_box, paper_triangle};
    use bcbench_core::{LatticeSpec, Particles, shapes};

    fn problem(domain: bcbench_core::Domain, bc: ConditionKind) -> Problem {
        let field = Arc::new(Quadratic([0.3, 0.7, -0.4, 0.2, -0.5, 0.1]));
        Problem::new(domain, field, vec![bc]).unwrap()
    }

    #[test]
    fn box_sites_are_the_wall_rows_and_one_row_outside() {
        let p = problem(paper_box(), ConditionKind::Neumann);
        let dr = std::f64::consts::TAU / 20.0;
        let particles = Particles::lattice(&p.domain, LatticeSpec::regular(dr)).unwrap();
        let sites = dummy_sites(&p, &particles, 2.1 * dr);
        // The wall rows s = 0: 4 · 21 − 4 nodes (the corner node (0, 0) sees the particle at
        // (1, 1), √2 dr away). One row outside, s = −dr: only the node right below a
        // first-row particle is within 2.1 dr of it (the next one is √5 dr away), 19 a side.
        // The diagonal corner node (−1, −1) is 2√2 dr from the nearest particle: not seen.
        let on_wall = sites
            .iter()
            .filter(|x| p.domain.signed_distance(**x).abs() < 1e-9)
            .count();
        assert_eq!(on_wall, 80);
        assert_eq!(sites.len() - on_wall, 4 * 19);
    }

    #[test]
    fn vertex_gradient_is_the_whole_gradient_at_any_angle() {
        for domain in [paper_box(), paper_triangle()] {
            let p = problem(domain, ConditionKind::Neumann);
            for v in p.domain.vertices() {
                let Datum::Neumann { gradient } = vertex_datum(&p, v.piece) else {
                    panic!("Neumann expected");
                };
                let exact = p.solution.gradient(v.position);
                assert!((gradient - exact).norm() < 1e-13 * (1.0 + exact.norm()));
            }
        }
    }

    #[test]
    fn feet_off_the_normals_are_vertices() {
        let p = problem(
            shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap(),
            ConditionKind::Neumann,
        );
        let dr = 0.1;
        let corner = foot(&p, Vec2::new(-0.1, -0.1), dr, Plane::Shift(0.5), dr);
        assert!(corner.vertex);
        assert!((corner.mirror - Vec2::new(0.1, 0.1)).norm() < 1e-15);
        assert!((corner.shifted - Vec2::new(0.2, 0.2)).norm() < 1e-15);
        let side = foot(&p, Vec2::new(0.0, -0.1), dr, Plane::Shift(0.5), dr);
        assert!(!side.vertex);
        assert!((side.mirror - Vec2::new(0.0, 0.1)).norm() < 1e-15);
        assert!((side.shifted - Vec2::new(0.0, 0.2)).norm() < 1e-15);
        let on = foot(&p, Vec2::new(0.5, 0.0), dr, Plane::Shift(0.5), dr);
        assert!(!on.vertex);
        assert_eq!(on.mirror, Vec2::new(0.5, 0.0));
        assert!((on.shifted - Vec2::new(0.5, 0.1)).norm() < 1e-15);
        let d = foot(
            &problem(
                shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap(),
                ConditionKind::Dirichlet,
            ),
            Vec2::new(-0.1, 0.5),
            dr,
            Plane::Shift(0.5),
            dr,
        );
        assert!(
            matches!(d.datum, Datum::Dirichlet { value } if (value - p.solution.value(Vec2::new(0.0, 0.5))).abs() < 1e-15)
        );
    }
}

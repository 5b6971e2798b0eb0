//! When the images cannot carry the wall condition, or the interior scheme cannot use them.
//!
//! Two measured tests, made on every case before the images are handed over; either one
//! declines the case with [`Error::Unsupported`] and its numbers.
//!
//! # The wall condition must reach the first row
//!
//! The boundary data enter the system only through images inside some support. The image of
//! a particle at depth `s` lies `2 s` from it, so the shallowest particles next to a stretch
//! of wall see their own images only when `2 s < r_e`. When the lattice puts the first row
//! deeper (a box shifted by 0.2 dr: sites at 0.2 dr are cleared, the first row sits at
//! 1.2 dr and its image 2.4 dr away), no image enters any support along that stretch: the
//! wall condition is lost, and the matrix is singular or the error O(1). The test declines
//! when, across some piece, no particle imaged across it has an image in its support. A
//! curved or oblique wall whose first row is too deep along a short stretch only (its
//! neighbours along the wall do see images) passes: the condition enters nearby rows, and the
//! error there is what the method makes of such a wall. The natural cell-centred layout
//! (`s = dr/2`) and the vertex-centred one (`s = dr`) pass at `r_e = 2.1 dr`.
//!
//! # The interior scheme must be consistent next to off-lattice images
//!
//! Across a wall that maps the lattice onto itself (a straight wall through lattice sites or
//! half-way between rows, along the lattice axes or its diagonals) the images land on lattice
//! sites, and every near-wall support is a piece of the regular lattice. Across any other wall
//! (an arc, an oblique segment) they land off the lattice. A scheme whose weights depend on
//! distance alone (MPS, Eq. 20; the SPH Laplacian) then has a first moment
//! `m = Σ_j w_j (x_j − x_c) ≠ 0` at those particles, of order `1/dr` (weights `~ 1/dr²`,
//! offsets `~ dr`, no cancellation), so its Laplacian carries an error `m · ∇p = O(|∇p| / dr)`
//! in a layer a support wide: an O(1) error in the solution that no refinement removes (on the
//! quarter disc MPS-MIRROR kept a relative L2 error of about 0.5 from n = 21 to 81). At every
//! fluid particle with an off-lattice image in its support the prepared stencil is asked for
//! its weights on the actual neighbourhood (fluid particles and images), and the pairing is
//! declined when the first moment is not zero to round-off, relative to
//! `Σ_j |w_j| |x_j − x_c|`. A scheme that reproduces linear fields on any neighbourhood (least
//! squares, LSMPS) passes; a new interior plugin is judged the same way. Where the scheme
//! cannot build a stencil at all on the support of a particle within `r_e` of the wall (least
//! squares needs five points within `r_e`, and near the tip of an oblique wedge the images
//! leave some supports with four), the pairing is declined with the scheme's reason: the
//! assembly would fail on the same support. With perturbed
//! particles the fluid itself is off the lattice and the interior scheme's own inconsistency
//! is the subject of the study, so the first moments are then not judged; the stencils are,
//! since a support the scheme refuses fails the assembly whatever the layout.
//!
//! Cost: O(N_wall) for the first test (a cell list of the images per piece); for the second,
//! one nearest-piece query per particle (O(N · pieces)) and one stencil evaluation per
//! particle within `r_e` of the wall or next to an off-lattice image, plus cell lists of the
//! particles and images, O(N). The second rebuilds a fluid cell list that the assembly builds
//! again: a plugin sees no neighbour structure of the core's.

use bcbench_core::{CellList, Error, Ghost, Setup, Vec2};

use crate::images::Images;

/// An image counts as on a lattice site within this fraction of `dr`: far above the round-off
/// of a reflection, far below any real displacement.
const SITE_TOL: f64 = 1e-9;

/// Largest relative first moment `|Σ w_j d_j| / Σ |w_j| |d_j|` that counts as zero: round-off
/// of sums of O(10) terms, with a wide margin.
const MOMENT_TOL: f64 = 1e-8;

/// Both tests of the module documentation.
pub(crate) fn check(setup: &Setup<'_>, images: &Images, treatment: &str) -> Result<(), Error> {
    reaches_first_row(setup, images, treatment)?;
    // With perturbed particles the interior scheme's own inconsistency is the subject of the
    // study: only the stencils are checked, not their first moments.
    let moments = setup.particles.spec.noise == 0.0;
    consistent_off_lattice(setup, &images.ghosts, treatment, moments)
}

/// The first test: across every piece, some imaged particle has an image in its support.
fn reaches_first_row(setup: &Setup<'_>, images: &Images, treatment: &str) -> Result<(), Error> {
    let re = setup.ctx.re;
    let positions = &setup.particles.positions;
    let pieces = setup.problem.domain.pieces().len();
    // Per piece: its wall images, the particles imaged across it, and the shallowest of them
    // (depth, index).
    let mut across: Vec<Vec<Vec2>> = vec![Vec::new(); pieces];
    let mut imaged: Vec<Vec<usize>> = vec![Vec::new(); pieces];
    let mut shallowest: Vec<Option<(f64, usize)>> = vec![None; pieces];
    for f in &images.feet {
        across[f.piece].push(images.ghosts[f.ghost].position);
        imaged[f.piece].push(f.particle);
        let depth = (positions[f.particle] - f.position).norm();
        if shallowest[f.piece].is_none_or(|(d, _)| depth < d) {
            shallowest[f.piece] = Some((depth, f.particle));
        }
    }
    // Whether some particle imaged across the piece has one of its images in its support.
    let mut near = Vec::new();
    let seen: Vec<bool> = (0..pieces)
        .map(|k| {
            let cells = CellList::new(&across[k], re);
            imaged[k].iter().any(|&i| {
                cells.within(positions[i], re, &mut near);
                !near.is_empty()
            })
        })
        .collect();
    let blind = (0..pieces).find_map(|k| shallowest[k].filter(|_| !seen[k]).map(|d| (k, d)));
    let Some((k, (s, i))) = blind else {
        return Ok(());
    };
    let (x, dr) = (positions[i], setup.ctx.dr);
    Err(Error::Unsupported {
        treatment: treatment.into(),
        message: format!(
            "no image enters the support of any fluid particle next to piece {k}: its first \
             row lies {:.3} dr from the wall (the particle at ({:.6}, {:.6})), its image \
             {:.3} dr away, beyond r_e = {:.3} dr, so the wall condition of that piece enters \
             no equation (mirror particles need the first row within r_e / 2 of the wall, as \
             on the cell-centred or the vertex-centred layout without an offset)",
            s / dr,
            x.x,
            x.y,
            2.0 * s / dr,
            re / dr
        ),
    })
}

/// Whether `x` lies on a site `origin + dr (i, j)` of the case's lattice.
fn on_lattice(setup: &Setup<'_>, x: Vec2) -> bool {
    let p = setup.particles;
    let u = (x - p.origin) / p.dr;
    (u.x - u.x.round()).abs() < SITE_TOL && (u.y - u.y.round()).abs() < SITE_TOL
}

/// The interior stencil's relative first moment at `centre` on `neighbours`: `Ok(None)` when
/// its weights have no scale, `Err` with the scheme's reason when it cannot build one there.
fn relative_moment(
    setup: &Setup<'_>,
    centre: Vec2,
    neighbours: &[Vec2],
) -> Result<Option<f64>, Error> {
    let mut w = Vec::new();
    setup.interior.laplacian(centre, neighbours, &mut w)?;
    let (mut m, mut scale) = (Vec2::zeros(), 0.0);
    for (wj, xj) in w.iter().zip(neighbours) {
        let d = xj - centre;
        m += *wj * d;
        scale += wj.abs() * d.norm();
    }
    Ok((scale > 0.0).then(|| m.norm() / scale))
}

/// The second test: the interior scheme builds its stencil on the support of every particle
/// within `r_e` of the wall or next to an off-lattice image, and, when `moments`, that
/// stencil is first-order consistent on every support that contains an off-lattice image.
fn consistent_off_lattice(
    setup: &Setup<'_>,
    ghosts: &[Ghost],
    treatment: &str,
    moments: bool,
) -> Result<(), Error> {
    let off: Vec<Vec2> = ghosts
        .iter()
        .map(|g| g.position)
        .filter(|&x| !on_lattice(setup, x))
        .collect();
    if off.is_empty() {
        return Ok(());
    }
    let re = setup.ctx.re;
    let fluid = &setup.particles.positions;
    let fluid_cells = CellList::new(fluid, re);
    let ghost_positions: Vec<Vec2> = ghosts.iter().map(|g| g.position).collect();
    let ghost_cells = CellList::new(&ghost_positions, re);
    let off_cells = CellList::new(&off, re);
    let (mut near, mut hood) = (Vec::new(), Vec::new());
    let mut worst: Option<(f64, Vec2)> = None;
    let domain = &setup.problem.domain;
    for &x in fluid {
        off_cells.within(x, re, &mut near);
        let next_to_off = !near.is_empty();
        if !next_to_off && domain.nearest(x).distance >= re {
            continue;
        }
        hood.clear();
        fluid_cells.within(x, re, &mut near);
        hood.extend(near.iter().map(|&j| fluid[j]).filter(|&y| y != x));
        ghost_cells.within(x, re, &mut near);
        hood.extend(near.iter().map(|&j| ghost_positions[j]));
        let moment = relative_moment(setup, x, &hood).map_err(|e| Error::Unsupported {
            treatment: treatment.into(),
            message: format!(
                "{} of its images lie off the lattice (across a curved or oblique wall, or \
                 images of perturbed particles), and the interior scheme cannot build its stencil on the support of ({:.6}, {:.6}), \
                 fluid particles and images together: {e}",
                off.len(),
                x.x,
                x.y
            ),
        })?;
        if let Some(m) = moment.filter(|_| moments && next_to_off)
            && worst.is_none_or(|(w, _)| m > w)
        {
            worst = Some((m, x));
        }
    }
    match worst {
        Some((m, x)) if m > MOMENT_TOL => Err(Error::Unsupported {
            treatment: treatment.into(),
            message: format!(
                "{} of its images lie off the lattice (across a curved or oblique wall), and \
                 the interior scheme is not first-order consistent on the supports that contain \
                 them: at ({:.6}, {:.6}) its weights leave a first moment of {m:.2e} of their \
                 scale, which puts an O(|grad p| / dr) error into the Laplacian next to the \
                 wall; pair `{treatment}` there with a scheme that reproduces linear fields on \
                 any neighbourhood (such as `ls` or `lsmps`)",
                off.len(),
                x.x,
                x.y
            ),
        }),
        _ => Ok(()),
    }
}

//! The closure equations of the background particles (paper Section 2.4.1) and the
//! information transfer to the fluid (Section 2.2): everything LRBP hands to the core.
//!
//! - every active background node (G, D, M) is an extra unknown, invisible to the interior
//!   stencils;
//! - D node: the balance of Eq. 6 over `disc(x_k, R) ∩ Ω` on the Q2 cell centred at the node;
//! - M node: the interior scheme at the node (`Closure::Interior`: Eq. 20–21 for MPS,
//!   Eq. 10–17 for least squares);
//! - G node: at its anchor `x_a` on Γ, the balance over `disc(x_a, R) ∩ Ω` (Fig. 1d) on the
//!   cell centred at the D node of its own block nearest to `x_a − g·R·n(x_a)`, or, on a
//!   Dirichlet piece, collocation of `p̄(x_a)` on that cell (the mean over equally near D
//!   nodes);
//! - where the rows that share one cell are (nearly) singular, they are replaced by their
//!   least-squares combination with the Neumann collocations at their anchors
//!   ([`crate::cluster`]);
//! - band particles (fluid particles with `s < s_int`): tied to the Q2 interpolant of the
//!   cell centred at their nearest D node; they carry no unknown;
//! - probes: the Q2 interpolant at boundary points sampled every `probe_spacing · dr`.
//!
//! Entry point: [`discretise`].

use bcbench_core::{
    Affine, BoundaryProbe, Closure, Discretisation, Error, ExtraNode, NodeRef, Row, Setup, Vec2,
};
use rayon::prelude::*;

use crate::anchors::anchors;
use crate::balance::{CellRow, Rules, balance, collocation};
use crate::cluster::{CellClosure, combine};
use crate::lattice::{Class, Lattice, Site};
use crate::region::Region;
use crate::{LrbpParams, Q2Cell};

/// Everything derived from the parameters and the case that the rows need.
struct Context<'a> {
    setup: &'a Setup<'a>,
    params: &'a LrbpParams,
    lattice: Lattice,
    /// Extra-node index of each lattice slot (`usize::MAX` if inactive).
    extra_of: Vec<usize>,
    rules: Rules,
    radius: f64,
}

impl Context<'_> {
    fn cell(&self, slot: usize) -> Q2Cell {
        Q2Cell {
            centre: self.lattice.position(self.lattice.site_of(slot)),
            h: self.lattice.h(),
        }
    }

    /// Node references of the nine nodes of the cell centred at `slot`.
    fn cell_nodes(&self, slot: usize) -> Result<[NodeRef; 9], Error> {
        let (i, j) = self.lattice.site_of(slot);
        let mut out = [NodeRef::Extra(0); 9];
        for (k, o) in out.iter_mut().enumerate() {
            let (a, b) = Q2Cell::offset(k);
            let e = self
                .lattice
                .index((i + a, j + b))
                .map(|m| self.extra_of[m])
                .filter(|&e| e != usize::MAX)
                .ok_or_else(|| {
                    Error::Discretisation(format!("the Q2 cell at node ({i}, {j}) is incomplete"))
                })?;
            *o = NodeRef::Extra(e);
        }
        Ok(out)
    }

    /// `Σ_c (1/m) Σ_k coeffs_c[k] p_k` over the `m` cells centred at `slots` (one cell
    /// unless a choice tied), merged by node, exact zeros dropped.
    fn averaged(
        &self,
        slots: &[usize],
        rows: &[CellRow],
    ) -> Result<(Vec<(NodeRef, f64)>, f64), Error> {
        let w = 1.0 / rows.len() as f64;
        let mut terms = Vec::with_capacity(9 * rows.len());
        for (&slot, r) in slots.iter().zip(rows) {
            for (node, c) in self.cell_nodes(slot)?.into_iter().zip(r.coeffs) {
                terms.push((node, w * c));
            }
        }
        let mut merged = bcbench_core::merge_terms(terms);
        merged.retain(|t| t.1 != 0.0);
        Ok((merged, w * rows.iter().map(|r| r.rhs).sum::<f64>()))
    }

    fn row(&self, closure: &CellClosure) -> Result<Closure, Error> {
        let (terms, rhs) = self.averaged(&closure.centres, &closure.rows)?;
        Ok(Closure::Equation(Row { terms, rhs }))
    }

    /// The Q2 interpolant at `x` on the cell of the D node nearest to `target` (the mean over
    /// tied nodes), searched within `reach` steps of the node nearest to `x`, widened one
    /// ring at a time up to `d_search` more steps if none is found; with the number of
    /// steps the search took.
    fn interpolant(&self, x: Vec2, target: Vec2, reach: i64) -> Result<(Affine, i64), Error> {
        let around = self.lattice.nearest_site(x);
        let last = reach + self.params.d_search as i64;
        let (steps, slots) = (reach..=last)
            .map(|r| (r, self.lattice.nearest_d(around, r, target)))
            .find(|s| !s.1.is_empty())
            .ok_or_else(|| {
                Error::Discretisation(format!(
                    "no background D node within {last} lattice steps of ({:.6}, {:.6}): the \
                     domain is too thin for the background lattice there (a corner sharper \
                     than LRBP's declared limit?); raise `d_search` (at most 64) to search \
                     farther",
                    x.x, x.y
                ))
            })?;
        let rows: Vec<CellRow> = slots
            .iter()
            .map(|&c| CellRow {
                coeffs: self.cell(c).values(x),
                rhs: 0.0,
            })
            .collect();
        let (terms, _) = self.averaged(&slots, &rows)?;
        let value = Affine {
            terms,
            constant: 0.0,
        };
        Ok((value, steps))
    }

    fn d_closure(&self, slot: usize) -> Result<(CellClosure, f64), Error> {
        let centre = self.lattice.position(self.lattice.site_of(slot));
        let region = if self.lattice.distance(slot) >= self.radius {
            Region::full(centre, self.radius)
        } else {
            Region::cut(&self.setup.problem.domain, centre, self.radius)?
        };
        let fraction = region.area / (std::f64::consts::PI * self.radius * self.radius);
        let r = balance(self.setup.problem, &region, &self.cell(slot), &self.rules);
        let closure = CellClosure {
            centres: vec![slot],
            rows: vec![r],
            side: None,
        };
        Ok((closure, fraction))
    }

    /// Radius of the balance of a Neumann G row at `anchor`: `g_radius · h` where no other
    /// piece of the wall comes closer to the anchor, else the distance to the nearest other
    /// piece, but not less than the D rows' `R` (which an anchor at a vertex keeps); never
    /// more than `g_radius · h`. Without `wide_g_rows`, the D rows' `R` everywhere.
    fn g_radius(&self, anchor: Vec2) -> f64 {
        if !self.params.wide_g_rows {
            // The paper's G row (Fig. 1d): the same radius as the D rows.
            return self.radius;
        }
        let h = self.lattice.h();
        let on = 1e-9 * h;
        let mut own = 0;
        let mut other = f64::INFINITY;
        for piece in self.setup.problem.domain.pieces() {
            let d = piece.closest(anchor).2;
            if d <= on {
                own += 1;
            } else {
                other = other.min(d);
            }
        }
        let widest = self.params.g_radius * h;
        if own >= 2 {
            return widest.min(self.radius);
        }
        widest.min(other.max(self.radius))
    }

    /// The G row at the node's anchor, on the cell of the D node of its block nearest to
    /// `x_a − g·R·n` (the mean of the rows over tied nodes, so that a symmetric wall gets a
    /// symmetric row). A Neumann row on a single cell carries the Neumann collocation at the
    /// anchor, `∇p(x_a)·n(x_a) = q(x_a)` times `1/h`, for [`combine`].
    fn g_closure(
        &self,
        slot: usize,
        anchor: &crate::anchors::Anchor,
    ) -> Result<CellClosure, Error> {
        let site: Site = self.lattice.site_of(slot);
        let target = anchor.point - self.params.g_cell_offset * self.radius * anchor.normal;
        let centres = self.lattice.nearest_d(site, 1, target);
        if centres.is_empty() {
            return Err(Error::Discretisation(format!(
                "G node {site:?} has no D node in its block"
            )));
        }
        let problem = self.setup.problem;
        let region = if anchor.dirichlet {
            None
        } else {
            Some(Region::cut(
                &problem.domain,
                anchor.point,
                self.g_radius(anchor.point),
            )?)
        };
        let h = self.lattice.h();
        let rows: Vec<CellRow> = centres
            .iter()
            .map(|&c| match &region {
                None => collocation(problem, &self.cell(c), anchor.point, 1.0 / (h * h)),
                Some(region) => balance(problem, region, &self.cell(c), &self.rules),
            })
            .collect();
        let side = match (&region, centres.as_slice()) {
            (Some(_), &[c]) => {
                let g = self.cell(c).gradients(anchor.point);
                Some(CellRow {
                    coeffs: std::array::from_fn(|k| g[k].dot(&anchor.normal) / h),
                    rhs: problem.flux(anchor.point, anchor.normal) / h,
                })
            }
            _ => None,
        };
        Ok(CellClosure {
            centres,
            rows,
            side,
        })
    }
}

/// Builds LRBP's contribution for one case.
pub(crate) fn discretise(params: &LrbpParams, setup: &Setup<'_>) -> Result<Discretisation, Error> {
    params.validate()?;
    let problem = setup.problem;
    let domain = &problem.domain;
    let particles = setup.particles;
    let dr = setup.ctx.dr;
    let h = params.h_factor * dr;
    let s_int = setup.ctx.re + params.band_margin * dr;
    if s_int.is_nan() || s_int <= params.d_inner * h {
        return Err(Error::Parameter {
            name: "band_margin".into(),
            message: format!(
                "the band width s_int = {s_int:.3e} must exceed the G/D threshold {:.3e}",
                params.d_inner * h
            ),
        });
    }
    let lattice = Lattice::classify(
        domain,
        particles.origin,
        h,
        (params.d_inner, s_int),
        params.reflex_d_nodes,
    )?;
    let mut extra_of = vec![usize::MAX; lattice.len()];
    let mut active = Vec::new();
    for (k, slot) in extra_of.iter_mut().enumerate() {
        if lattice.class(k) != Class::Inactive {
            *slot = active.len();
            active.push(k);
        }
    }
    let count = |c: Class| active.iter().filter(|&&k| lattice.class(k) == c).count();
    let (n_g, n_d, n_m) = (count(Class::G), count(Class::D), count(Class::M));
    if n_d == 0 {
        return Err(Error::Discretisation(format!(
            "no background D node: the domain is too small for h = {h:.3e}"
        )));
    }
    let ctx = Context {
        setup,
        params,
        extra_of,
        rules: Rules::new(params),
        radius: params.radius * h,
        lattice,
    };

    // Anchors of the G nodes, in lattice order.
    let g_slots: Vec<usize> = active
        .iter()
        .copied()
        .filter(|&k| ctx.lattice.class(k) == Class::G)
        .collect();
    let g_pos: Vec<Vec2> = g_slots
        .iter()
        .map(|&k| ctx.lattice.position(ctx.lattice.site_of(k)))
        .collect();
    let (anchor_list, stats) = anchors(problem, &g_pos, params.anchor_gap * h, 1e-9 * h)?;
    let mut anchor_of = vec![usize::MAX; ctx.lattice.len()];
    for (a, &k) in g_slots.iter().enumerate() {
        anchor_of[k] = a;
    }

    // One closure per active node, in parallel, collected in order; M nodes have none.
    let built: Vec<(Option<CellClosure>, Option<f64>)> = active
        .par_iter()
        .map(|&k| match ctx.lattice.class(k) {
            Class::M => Ok((None, None)),
            Class::D => ctx.d_closure(k).map(|(c, f)| (Some(c), Some(f))),
            Class::G => ctx
                .g_closure(k, &anchor_list[anchor_of[k]])
                .map(|c| (Some(c), None)),
            Class::Inactive => unreachable!("only active nodes are listed"),
        })
        .collect::<Result<_, _>>()?;
    let (mut cells, fractions): (Vec<_>, Vec<_>) = built.into_iter().unzip();
    let combined = combine(
        &ctx.lattice,
        &active,
        &mut cells,
        params.min_cell_conditioning,
    );
    let closures: Vec<(Closure, Option<f64>)> = cells
        .par_iter()
        .zip(fractions)
        .map(|(c, f)| match c {
            None => Ok((Closure::Interior, f)),
            Some(c) => ctx.row(c).map(|r| (r, f)),
        })
        .collect::<Result<_, Error>>()?;
    let mut min_fraction = f64::INFINITY;
    let mut cut = 0usize;
    let mut extra = Vec::with_capacity(active.len());
    for (&k, (closure, fraction)) in active.iter().zip(closures) {
        if let Some(f) = fraction {
            min_fraction = min_fraction.min(f);
            cut += usize::from(f < 1.0);
        }
        extra.push(ExtraNode {
            position: ctx.lattice.position(ctx.lattice.site_of(k)),
            class: ctx.lattice.class(k).label(),
            visible: false,
            closure,
        });
    }

    // Band particles: tied to the background (Section 2.2).
    let band: Vec<usize> = (0..particles.len())
        .into_par_iter()
        .filter(|&i| domain.signed_distance(particles.positions[i]) < s_int)
        .collect();
    let tied = band
        .par_iter()
        .map(|&i| {
            let x = particles.positions[i];
            ctx.interpolant(x, x, 1).map(|(a, steps)| ((i, a), steps))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let tie_search = tied.iter().map(|t| t.1).max().unwrap_or(0);
    let tied: Vec<(usize, Affine)> = tied.into_iter().map(|t| t.0).collect();

    // Boundary probes, in arc-length order.
    let offset = params.g_cell_offset * ctx.radius;
    let probes = domain
        .sample_boundary(params.probe_spacing * dr)
        .par_iter()
        .map(|b| {
            let (value, steps) = ctx.interpolant(b.position, b.position - offset * b.normal, 2)?;
            let probe = BoundaryProbe {
                position: b.position,
                arc_length: b.arc_length,
                value,
            };
            Ok((probe, steps))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let probe_search = probes.iter().map(|p| p.1).max().unwrap_or(0);
    let probes: Vec<BoundaryProbe> = probes.into_iter().map(|p| p.0).collect();

    let diagnostics = vec![
        ("nodes_G".to_string(), n_g as f64),
        ("nodes_D".to_string(), n_d as f64),
        ("nodes_M".to_string(), n_m as f64),
        ("band_particles".to_string(), tied.len() as f64),
        ("tie_search_steps".to_string(), tie_search as f64),
        ("probe_search_steps".to_string(), probe_search as f64),
        ("cut_D_regions".to_string(), cut as f64),
        ("min_D_region_fraction".to_string(), min_fraction),
        ("anchor_min_gap_h".to_string(), stats.min_gap / h),
        ("anchors_moved".to_string(), stats.moved as f64),
        ("anchor_max_shift_h".to_string(), stats.max_shift / h),
        ("cells_combined".to_string(), combined.combined as f64),
        (
            "min_cell_conditioning".to_string(),
            combined.min_conditioning,
        ),
        ("h_over_dr".to_string(), params.h_factor),
        ("radius_h".to_string(), params.radius),
        ("s_int_dr".to_string(), s_int / dr),
        ("line_points".to_string(), params.line_points as f64),
        ("max_arc_span".to_string(), params.max_arc_span),
        ("radial_points".to_string(), params.radial_points as f64),
    ];
    Ok(Discretisation {
        extra,
        ghosts: Vec::new(),
        tied,
        fluid_rows: Vec::new(),
        probes,
        diagnostics,
    })
}

//! Assembly of the global system from the interior scheme's rows and a treatment's
//! [`Discretisation`].
//!
//! Unknowns: every untied fluid particle (in particle order), then every extra node. Each
//! gets one row:
//! - an untied fluid particle: its override from [`Discretisation::fluid_rows`], else the
//!   interior scheme's Laplacian over the visible points within `r_e` (paper Eq. 20 for MPS,
//!   Eq. 10–17 for LS), equal to `b` there (Eq. 1);
//! - an extra node: its [`Closure`].
//!
//! Visible points are all fluid particles (tied or not), the visible extra nodes and the
//! ghosts. A neighbour's value is an affine expression of unknowns; its constant goes to the
//! right-hand side.
//!
//! A pure-Neumann problem is solved as the bordered system when its rows annihilate
//! constants (every row's coefficients sum to zero, to round-off), which is what the border
//! needs. A treatment that fixes the pressure level itself (ghosts carrying known values, as
//! the exact-ghost reference treatment does) gives rows that do not, and a plain solve.
//!
//! # note
//! Rows are built in parallel but collected in unknown order, and each row's terms are merged
//! and sorted by column, so the system is identical for any thread count.

use rayon::prelude::*;

use crate::{
    Affine, CellList, Closure, Discretisation, Error, LinearSystem, NodeRef, Row, Setup, Vec2,
};

/// An affine expression over unknown indices.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Resolved {
    pub terms: Vec<(usize, f64)>,
    pub constant: f64,
}

impl Resolved {
    pub(crate) fn eval(&self, x: &[f64]) -> f64 {
        self.constant + self.terms.iter().map(|&(j, c)| c * x[j]).sum::<f64>()
    }
}

/// The assembled system together with the maps needed to read the solution back.
#[derive(Debug, Clone)]
pub struct Assembled {
    /// The sparse system.
    pub system: LinearSystem,
    /// The treatment's contribution, kept for diagnostics and plots.
    pub discretisation: Discretisation,
    /// Unknown index of each fluid particle, `None` if tied.
    pub fluid_unknown: Vec<Option<usize>>,
    /// Index of the first extra node's unknown.
    pub extra_offset: usize,
    fluid_values: Vec<Resolved>,
    probe_values: Vec<Resolved>,
    ghost_values: Vec<Resolved>,
}

impl Assembled {
    /// Number of unknowns (the border excluded).
    pub fn unknowns(&self) -> usize {
        self.extra_offset + self.discretisation.extra.len()
    }

    /// The pressure of each fluid particle, given the unknowns `x`.
    pub fn fluid_pressure(&self, x: &[f64]) -> Vec<f64> {
        self.fluid_values.iter().map(|r| r.eval(x)).collect()
    }

    /// The pressure at each boundary probe, given the unknowns `x`.
    pub fn probe_pressure(&self, x: &[f64]) -> Vec<f64> {
        self.probe_values.iter().map(|r| r.eval(x)).collect()
    }

    /// The pressure at each ghost, given the unknowns `x`.
    pub fn ghost_pressure(&self, x: &[f64]) -> Vec<f64> {
        self.ghost_values.iter().map(|r| r.eval(x)).collect()
    }

    /// The pressure at each extra node, given the unknowns `x`.
    pub fn extra_pressure<'a>(&self, x: &'a [f64]) -> &'a [f64] {
        &x[self.extra_offset..self.unknowns()]
    }
}

struct Resolver<'a> {
    fluid_unknown: &'a [Option<usize>],
    ties: &'a [Option<&'a Affine>],
    extra_offset: usize,
    n_extra: usize,
}

impl Resolver<'_> {
    fn direct(&self, node: NodeRef) -> Result<Option<usize>, Error> {
        match node {
            NodeRef::Fluid(i) => match self.fluid_unknown.get(i) {
                Some(u) => Ok(*u),
                None => Err(Error::Discretisation(format!(
                    "reference to fluid particle {i}, but there are {}",
                    self.fluid_unknown.len()
                ))),
            },
            NodeRef::Extra(k) if k < self.n_extra => Ok(Some(self.extra_offset + k)),
            NodeRef::Extra(k) => Err(Error::Discretisation(format!(
                "reference to extra node {k}, but there are {}",
                self.n_extra
            ))),
        }
    }

    /// Adds `scale · value(node)` to `out`, substituting ties.
    fn add(&self, node: NodeRef, scale: f64, out: &mut Resolved) -> Result<(), Error> {
        if !scale.is_finite() {
            return Err(Error::Discretisation(format!(
                "non-finite coefficient on {node:?}"
            )));
        }
        if let Some(u) = self.direct(node)? {
            out.terms.push((u, scale));
            return Ok(());
        }
        let NodeRef::Fluid(i) = node else {
            unreachable!("extra nodes are always unknowns")
        };
        let tie = self.ties[i].expect("an untied fluid particle has an unknown");
        out.constant += scale * tie.constant;
        for &(m, c) in &tie.terms {
            match self.direct(m)? {
                Some(u) => out.terms.push((u, scale * c)),
                None => {
                    return Err(Error::Discretisation(format!(
                        "fluid particle {i} is tied to {m:?}, which is tied itself"
                    )));
                }
            }
        }
        Ok(())
    }

    fn affine(&self, a: &Affine) -> Result<Resolved, Error> {
        let mut out = Resolved {
            terms: Vec::new(),
            constant: a.constant,
        };
        for &(m, c) in &a.terms {
            self.add(m, c, &mut out)?;
        }
        Ok(out)
    }
}

/// Sorts `terms` by key (stably: equal keys keep their order) and adds up the coefficients
/// of equal keys, in that order; exact zeros are kept.
pub fn merge_terms<K: Ord + Copy>(mut terms: Vec<(K, f64)>) -> Vec<(K, f64)> {
    terms.sort_by_key(|t| t.0);
    let mut out: Vec<(K, f64)> = Vec::with_capacity(terms.len());
    for (k, v) in terms {
        match out.last_mut() {
            Some(last) if last.0 == k => last.1 += v,
            _ => out.push((k, v)),
        }
    }
    out
}

/// Whether a row's coefficients sum to zero up to round-off (`1e-10` of their magnitude), so
/// that it annihilates constants. A row of the difference form `Σ w_j (p_j − p_c)` does; one
/// with a neighbour of known value (its constant on the right-hand side) does not.
fn annihilates_constants(terms: &[(usize, f64)]) -> bool {
    let (sum, size) = terms
        .iter()
        .fold((0.0f64, 0.0f64), |(s, m), t| (s + t.1, m + t.1.abs()));
    sum.abs() <= 1e-10 * size
}

/// Assembles the global system for one case.
///
/// Cost: O(N · k) for N unknowns with k neighbours each, plus one stencil per row.
pub fn assemble(setup: &Setup<'_>, disc: Discretisation) -> Result<Assembled, Error> {
    let particles = setup.particles;
    let nf = particles.len();
    let mut ties: Vec<Option<&Affine>> = vec![None; nf];
    for (i, a) in &disc.tied {
        let slot = ties.get_mut(*i).ok_or_else(|| {
            Error::Discretisation(format!("tie of fluid particle {i}, but there are {nf}"))
        })?;
        if slot.is_some() {
            return Err(Error::Discretisation(format!(
                "fluid particle {i} is tied twice"
            )));
        }
        *slot = Some(a);
    }
    let mut fluid_unknown = vec![None; nf];
    let mut next = 0;
    for (i, u) in fluid_unknown.iter_mut().enumerate() {
        if ties[i].is_none() {
            *u = Some(next);
            next += 1;
        }
    }
    let extra_offset = next;
    let n = extra_offset + disc.extra.len();
    let resolver = Resolver {
        fluid_unknown: &fluid_unknown,
        ties: &ties,
        extra_offset,
        n_extra: disc.extra.len(),
    };

    // Visible points and their values.
    let mut vis_pos: Vec<Vec2> = particles.positions.clone();
    let mut vis_val: Vec<Resolved> = Vec::with_capacity(nf);
    for i in 0..nf {
        vis_val.push(resolver.affine(&Affine::node(NodeRef::Fluid(i)))?);
    }
    let fluid_values = vis_val.clone();
    for (k, e) in disc.extra.iter().enumerate() {
        if e.visible {
            vis_pos.push(e.position);
            vis_val.push(Resolved {
                terms: vec![(extra_offset + k, 1.0)],
                constant: 0.0,
            });
        }
    }
    let mut ghost_values = Vec::with_capacity(disc.ghosts.len());
    for g in &disc.ghosts {
        let r = resolver.affine(&g.value)?;
        vis_pos.push(g.position);
        vis_val.push(r.clone());
        ghost_values.push(r);
    }
    let probe_values = disc
        .probes
        .iter()
        .map(|p| resolver.affine(&p.value))
        .collect::<Result<Vec<_>, _>>()?;

    let mut overrides: Vec<Option<&Row>> = vec![None; nf];
    for (i, row) in &disc.fluid_rows {
        if *i >= nf || ties[*i].is_some() {
            return Err(Error::Discretisation(format!(
                "row override for fluid particle {i}, which is tied or does not exist"
            )));
        }
        overrides[*i] = Some(row);
    }

    let cells = CellList::new(&vis_pos, setup.ctx.re);
    let coincide = 1e-9 * setup.ctx.dr;
    let interior_row = |centre: Vec2, own: usize| -> Result<(Vec<(usize, f64)>, f64), Error> {
        let mut idx = Vec::new();
        cells.within(centre, setup.ctx.re, &mut idx);
        idx.retain(|&j| (vis_pos[j] - centre).norm() > coincide);
        let pos: Vec<Vec2> = idx.iter().map(|&j| vis_pos[j]).collect();
        let mut w = Vec::new();
        setup.interior.laplacian(centre, &pos, &mut w)?;
        let len = idx.iter().map(|&j| vis_val[j].terms.len()).sum::<usize>() + 1;
        let mut terms = Vec::with_capacity(len);
        let mut rhs = setup.problem.source(centre);
        let mut diag = 0.0;
        for (&j, &wj) in idx.iter().zip(&w) {
            diag -= wj;
            rhs -= wj * vis_val[j].constant;
            terms.extend(vis_val[j].terms.iter().map(|&(u, c)| (u, wj * c)));
        }
        terms.push((own, diag));
        Ok((terms, rhs))
    };
    let explicit_row = |row: &Row| -> Result<(Vec<(usize, f64)>, f64), Error> {
        let mut r = Resolved::default();
        for &(m, c) in &row.terms {
            resolver.add(m, c, &mut r)?;
        }
        Ok((r.terms, row.rhs - r.constant))
    };

    let fluid_rows: Vec<(Vec<(usize, f64)>, f64)> = (0..nf)
        .into_par_iter()
        .filter(|&i| fluid_unknown[i].is_some())
        .map(|i| match overrides[i] {
            Some(row) => explicit_row(row),
            None => interior_row(particles.positions[i], fluid_unknown[i].unwrap_or(0)),
        })
        .map(|r| r.map(|(terms, f)| (merge_terms(terms), f)))
        .collect::<Result<_, _>>()?;
    let extra_rows: Vec<(Vec<(usize, f64)>, f64)> = disc
        .extra
        .par_iter()
        .enumerate()
        .map(|(k, e)| match &e.closure {
            Closure::Interior => interior_row(e.position, extra_offset + k),
            Closure::Equation(row) => explicit_row(row),
        })
        .map(|r| r.map(|(terms, f)| (merge_terms(terms), f)))
        .collect::<Result<_, _>>()?;

    let mut rows = Vec::with_capacity(n + 1);
    let mut rhs = Vec::with_capacity(n + 1);
    for (terms, f) in fluid_rows.into_iter().chain(extra_rows) {
        if !f.is_finite() {
            return Err(Error::Discretisation(format!(
                "row {} has a non-finite right-hand side",
                rows.len()
            )));
        }
        rows.push(terms);
        rhs.push(f);
    }
    let bordered = setup.problem.is_pure_neumann() && rows.iter().all(|t| annihilates_constants(t));
    if bordered {
        for t in &mut rows {
            t.push((n, 1.0));
        }
        rows.push((0..n).map(|j| (j, 1.0)).collect());
        rhs.push(0.0);
    }
    Ok(Assembled {
        system: LinearSystem {
            rows,
            rhs,
            bordered,
        },
        discretisation: disc,
        fluid_unknown,
        extra_offset,
        fluid_values,
        probe_values,
        ghost_values,
    })
}

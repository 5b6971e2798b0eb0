//! Tuning parameters of LRBP. The paper leaves these choices open; each default is one
//! defensible reading, explained in the crate README.

use bcbench_core::{Error, FixedParam, ParamValue, SearchRange, TunedParam, Tuning, check_param};

/// Parameters of [`crate::Lrbp`]. Every field has a default; a manifest may set any of them.
///
/// Lengths are in units of the background spacing `h` unless stated otherwise.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LrbpParams {
    /// Background lattice spacing `h`, in units of the fluid spacing `dr`. Default 1: the
    /// background nodes coincide with the fluid lattice sites, and on the box they fall on
    /// the walls, as in the paper's Fig. 1. With an MPS interior keep it an integer: M nodes
    /// between fluid sites get inconsistent MPS rows.
    pub h_factor: f64,
    /// Width of the band of tied fluid particles: `s_int = r_e + band_margin · dr`, where `s`
    /// is the distance to the wall. Fluid particles with `s < s_int` carry no unknown and
    /// take their value from the background (Section 2.2). Default 0.5, the fluid lattice's
    /// wall clearance: then no lattice site within `r_e` of an untied particle is missing
    /// from its stencil (with `s_int = r_e`, sites closer than `dr/2` to a curved wall
    /// would be, and MPS loses consistency there).
    pub band_margin: f64,
    /// Distance below which a background node is a boundary (G) node rather than a balance
    /// (D) node, in units of `h`. Default 0.5: every equation centre lies about `h/2` or more
    /// from every other one.
    pub d_inner: f64,
    /// Radius `R` of the balance disc of Eq. 6, in units of `h`. Default `√(2/3) ≈ 0.8165`:
    /// for this radius the full-disc balance on a uniform lattice is the fourth-order compact
    /// 9-point stencil.
    pub radius: f64,
    /// Radius `R_G` of the balance of a Neumann G row, centred at its anchor on the wall, in
    /// units of `h`; where another piece of the wall is nearer the anchor the radius shrinks
    /// to that distance, but not below `R` (an anchor on a vertex keeps `R`), and it never
    /// exceeds `g_radius`. Used only with `wide_g_rows`. Default 1.3, the tuning protocol's
    /// (`reference/tuning/`), which chose `wide_g_rows = false` and so leaves it unused; the
    /// rule was designed at 1: the G row's O(h) truncation on a straight wall is `K(c)·h`, `c` the distance of its cell's
    /// centre from the wall in units of `h`, and the spread of `K` over the cell offsets that
    /// `d_inner` allows, which makes the error depend on where the wall cuts the lattice,
    /// falls from 3.45 at `R_G = R` to 1.95 at `R_G = 1` (0.75 at `4/π`, which costs accuracy
    /// on coarse grids near corners). See the crate README.
    pub g_radius: f64,
    /// Whether Neumann G rows balance over the wider half disc of `g_radius` (with its rule
    /// near other pieces). Default false, the tuning protocol's choice: every G row has the D
    /// rows' radius `R`, as the paper's Fig. 1d draws it (the sector of the same disc), and
    /// `g_radius` is unused.
    pub wide_g_rows: bool,
    /// Whether a node inside Ω closer than `d_inner · h` to the wall and closer than `h` to a
    /// reflex (concave) vertex is a D node (its own cut-disc balance) instead of a G node.
    /// Default true; false classifies it by its distance alone, as the paper's Section 2.4.1
    /// does (it has no concave corner). See the README.
    pub reflex_d_nodes: bool,
    /// Where a G row takes its Q2 cell: the D node (of the G node's own 3×3 block) nearest
    /// to `x_a − g_cell_offset · R · n(x_a)`, in units of `R`. Default 0.42 ≈ 4/(3π), the
    /// centroid of a half disc.
    pub g_cell_offset: f64,
    /// Smallest gap between two anchors along the boundary, in units of `h`. Anchors closer
    /// than this are spread apart (least-squares, order preserved). Default 0.5.
    pub anchor_gap: f64,
    /// Rows that share one Q2 cell (a D node's balance and the G rows written on its cell)
    /// whose block on their own nodes has a ratio of smallest to largest singular value below
    /// this are replaced by their least-squares combination with the Neumann collocations at
    /// the G anchors. Default 0.012, the tuning protocol's (designed at 0.007): next to an acute vertex between Neumann walls the ratio
    /// passes through 0 as the lattice moves; the corner cell of a cell-centred box, where
    /// the square rows are the better ones, sits at 0.0096 (combined at the default); no
    /// cell of the paper's box, triangle or quarter disc goes below 0.039. 0 turns the
    /// combination off.
    pub min_cell_conditioning: f64,
    /// Gauss–Legendre points per piece of every line integral (Eq. 7): circle arcs, wall
    /// segments and wall arcs. Default 8: exact for polynomials of degree 15 along a segment
    /// and, on arcs no wider than `max_arc_span` = π/4, within 2e-15 (relative) for the
    /// degree-4 trigonometric flux of a Q2 field.
    pub line_points: usize,
    /// Widest angular span, in radians, integrated by one Gauss–Legendre piece on a circle
    /// arc. Default π/4.
    pub max_arc_span: f64,
    /// Gauss–Legendre points of the radial factor of the polar area rule (Eq. 8–9). Default
    /// 4: exact for sources that are polynomials of degree 6.
    pub radial_points: usize,
    /// How many lattice steps beyond its first window a band particle or a boundary probe
    /// searches for its nearest D node, one ring at a time (the first ring with a D node
    /// wins, so a wider search changes nothing where a nearer ring has one). Default 24:
    /// where a corner is sharper than the background cell the tip has no D node within a
    /// few steps, and the value is then the Q2 extrapolation of the nearest cell; on the
    /// training triangles of README, "Sharp corners", only the boundary probes at the tips
    /// search beyond the first window, and 13 steps reach a D node from every tip down to
    /// 8° (`experiments/tuning/acute.toml`; 24 is about twice that). Cost: `(2·(reach + d_search) + 1)²` nodes scanned per point at worst.
    pub d_search: usize,
    /// Spacing of the boundary probes (where the wall pressure is read back), in units of
    /// `dr`. Default 1.
    pub probe_spacing: f64,
}

/// What the tuning protocol searches: the rules this implementation adds to the paper and
/// their radius and threshold (the parameters `LRBP (paper)` switches off). The
/// construction parameters the paper leaves open but that define `LRBP (paper)` too are
/// fixed at the implementation's reading of the paper, so that `LRBP (paper)` stays the
/// paper's construction and is not tuned (README, "Parameters" and "The paper-literal LRBP");
/// the quadrature parameters are fixed by exactness, the probes are a measurement.
pub const TUNING: Tuning = Tuning {
    tuned: &[
        TunedParam {
            name: "g_radius",
            range: SearchRange::Real {
                lo: 0.8,
                hi: 1.3,
                step: 0.05,
            },
            why: "an addition (the paper's G rows use the D rows' disc, Fig. 1d); from about R \
                  to about 4/π h",
        },
        TunedParam {
            name: "min_cell_conditioning",
            range: SearchRange::Real {
                lo: 0.0,
                hi: 0.02,
                step: 0.001,
            },
            why: "an addition (the paper writes Eq. 6 at every node); 0 (off) to 0.02",
        },
        TunedParam {
            name: "reflex_d_nodes",
            range: SearchRange::Choice(&[ParamValue::Bool(true), ParamValue::Bool(false)]),
            why: "an addition (the paper's shapes have no reflex vertex, Section 2.4.1)",
        },
        TunedParam {
            name: "wide_g_rows",
            range: SearchRange::Choice(&[ParamValue::Bool(true), ParamValue::Bool(false)]),
            why: "an addition (Fig. 1d: the G row's region is the sector of the same disc)",
        },
    ],
    fixed: &[
        FixedParam {
            name: "h_factor",
            source: "Sun et al. 2023, Fig. 1 and Fig. 4: the background particles are the \
                     lattice sites, h = dr",
        },
        FixedParam {
            name: "band_margin",
            source: "shared with LRBP (paper); 0.5 dr completes every interior stencil \
                     (README, Parameters)",
        },
        FixedParam {
            name: "d_inner",
            source: "shared with LRBP (paper): the G/D threshold of Section 2.4.1's reading",
        },
        FixedParam {
            name: "radius",
            source: "shared with LRBP (paper): R = √(2/3) h gives the compact fourth-order \
                     9-point stencil of Eq. 6 on a full disc",
        },
        FixedParam {
            name: "g_cell_offset",
            source: "shared with LRBP (paper): the centroid 4/(3π) of a half disc",
        },
        FixedParam {
            name: "anchor_gap",
            source: "shared with LRBP (paper): reproduces the paper's anchors between wall \
                     particles on its shapes",
        },
        FixedParam {
            name: "line_points",
            source: "quadrature exactness (Eq. 7): round-off on the patch test",
        },
        FixedParam {
            name: "max_arc_span",
            source: "quadrature exactness (Eq. 7): round-off on arcs",
        },
        FixedParam {
            name: "radial_points",
            source: "quadrature exactness (Eq. 8-9): exact for degree-6 sources",
        },
        FixedParam {
            name: "d_search",
            source: "shared with LRBP (paper), the reading of 'the nearest D node': about twice \
                     the 13 steps the probes at the tips of the training triangles \
                     (experiments/tuning/acute.toml) need down to 8° (README, Sharp corners); changes nothing where a D node lies within \
                     3 steps",
        },
        FixedParam {
            name: "probe_spacing",
            source: "where the wall pressure is read back: a measurement, not the method",
        },
    ],
};

impl Default for LrbpParams {
    fn default() -> Self {
        Self {
            h_factor: 1.0,
            band_margin: 0.5,
            d_inner: 0.5,
            radius: (2.0f64 / 3.0).sqrt(),
            g_radius: 1.3,
            wide_g_rows: false,
            reflex_d_nodes: true,
            g_cell_offset: 0.42,
            anchor_gap: 0.5,
            min_cell_conditioning: 0.012,
            line_points: 8,
            max_arc_span: std::f64::consts::FRAC_PI_4,
            radial_points: 4,
            d_search: 24,
            probe_spacing: 1.0,
        }
    }
}

/// `value` in `[lo, hi]` ([`check_param`]).
fn range(name: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), Error> {
    check_param(name, value, lo..=hi, unit)
}

fn count(name: &str, value: usize, lo: usize, hi: usize) -> Result<(), Error> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Error::Parameter {
            name: name.into(),
            message: format!("must lie in {lo}..={hi}, got {value}"),
        })
    }
}

impl LrbpParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), Error> {
        range("h_factor", self.h_factor, 0.25, 4.0, " (units of dr)")?;
        range("band_margin", self.band_margin, 0.0, 4.0, " (units of dr)")?;
        range("d_inner", self.d_inner, 0.05, 0.95, " (units of h)")?;
        range("radius", self.radius, 0.25, 1.5, " (units of h)")?;
        range("g_radius", self.g_radius, 0.25, 2.0, " (units of h)")?;
        range(
            "g_cell_offset",
            self.g_cell_offset,
            0.0,
            2.0,
            " (units of R)",
        )?;
        range("anchor_gap", self.anchor_gap, 0.0, 1.0, " (units of h)")?;
        range(
            "min_cell_conditioning",
            self.min_cell_conditioning,
            0.0,
            1.0,
            "",
        )?;
        count("line_points", self.line_points, 1, 32)?;
        range(
            "max_arc_span",
            self.max_arc_span,
            0.01,
            std::f64::consts::PI,
            " (radians)",
        )?;
        count("radial_points", self.radial_points, 1, 32)?;
        count("d_search", self.d_search, 0, 64)?;
        range(
            "probe_spacing",
            self.probe_spacing,
            0.1,
            10.0,
            " (units of dr)",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_round_trip() {
        let p = LrbpParams::default();
        p.validate().unwrap();
        let text = serde_json::to_string(&p).unwrap();
        let back: LrbpParams = serde_json::from_str(&text).unwrap();
        assert_eq!(p, back);
        let partial: LrbpParams = serde_json::from_str(r#"{"radius": 0.7}"#).unwrap();
        assert_eq!(partial.radius, 0.7);
        assert_eq!(partial.line_points, 8);
    }

    #[test]
    fn rejects_out_of_range_and_unknown_fields() {
        let bad = LrbpParams {
            radius: 3.0,
            ..Default::default()
        };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(msg.contains("radius"), "{msg}");
        let bad = LrbpParams {
            line_points: 0,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
        let bad = LrbpParams {
            h_factor: f64::NAN,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
        assert!(serde_json::from_str::<LrbpParams>(r#"{"raduis": 0.7}"#).is_err());
    }
}

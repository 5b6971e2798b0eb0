//! Poles of an exact solution inside its domain, found in the manifest phase.
//!
//! Being finite at every point where a case evaluates it is not enough: `1/(x-3)` on
//! `[0, 2π]²` is finite at every lattice point and its errors (L2 = 3e24) mean nothing. The
//! rule, measurable and the same on every machine:
//!
//! - `p` and `|∇p|` are sampled on a [`GRID`] × [`GRID`] grid over the domain's bounding box
//!   (points inside the domain only, found row by row from the boundary's crossings);
//! - from each of the [`CANDIDATES`] largest samples of each quantity, a compass search
//!   climbs that quantity within one grid cell, halving its step down to `1e-15` of the
//!   domain's size;
//! - the solution is refused if a point inside the domain is found where `|p|` or `|∇p|` is
//!   not finite, or above [`POLE_RATIO`] (10⁸) times its median over the samples. The message
//!   names the point, the quantity, its value and the median.
//!
//! A solution that is zero at every sample is refused as well: its relative errors cannot be
//! measured. A smooth solution whose range exceeds 10⁸ (`exp(20 x)` on `[0, 2π]`) is refused
//! by the same rule: its relative errors would be round-off far from its peak.

use bcbench_core::{Domain, ExactSolution, Vec2};

/// Samples per side of the grid.
pub(crate) const GRID: usize = 128;
/// Samples of each quantity from which the search climbs.
const CANDIDATES: usize = 8;
/// How far above its median a quantity may rise.
pub(crate) const POLE_RATIO: f64 = 1e8;
/// Where, in a grid cell, the samples sit (an irrational fraction, so that rows and columns
/// miss the round coordinates of vertices and of poles written by hand).
const JITTER: [f64; 2] = [0.381_966_011_250_105, 0.618_033_988_749_895];

/// What is wrong with a solution over its domain.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Finding {
    /// `quantity` is `value` at `at`: not finite, or [`POLE_RATIO`] times above `median`.
    Pole {
        /// `|p|` or `|∇p|`.
        quantity: &'static str,
        /// The point.
        at: Vec2,
        /// The quantity there.
        value: f64,
        /// Its median over the samples.
        median: f64,
    },
    /// The solution is zero at all `samples` sample points.
    Zero {
        /// How many.
        samples: usize,
    },
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Pole {
                quantity,
                at,
                value,
                median,
            } => {
                write!(
                    f,
                    "the solution has a pole (or varies too steeply) inside the domain: \
                     {quantity} = {value:.3e} at ({:.9}, {:.9}), ",
                    at.x, at.y
                )?;
                if value.is_finite() {
                    write!(f, "{:.1e} times", value / median)?;
                } else {
                    write!(f, "far above")?;
                }
                write!(
                    f,
                    " its median {median:.3e} over the domain (the limit is {POLE_RATIO:.0e} \
                     times); errors against it would be meaningless: choose a solution smooth \
                     over the closed domain, or move the domain away from the pole"
                )
            }
            Self::Zero { samples } => write!(
                f,
                "the solution is zero at all {samples} sample points of the domain, so relative \
                 errors cannot be measured; choose a non-zero solution (for Taylor-Green, \
                 `rho` > 0 and a factor exp(-4 nu t) that does not underflow)"
            ),
        }
    }
}

/// The sample points inside `domain`: [`GRID`] rows, each cut by the boundary's crossings.
fn samples(domain: &Domain) -> (Vec<Vec2>, f64) {
    let (lo, hi) = domain.bbox();
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let cell = w.max(h) / GRID as f64;
    let mut out = Vec::new();
    let mut crossings = Vec::new();
    for j in 0..GRID {
        let y = lo.y + (j as f64 + JITTER[1]) * h / GRID as f64;
        let origin = Vec2::new(lo.x - 1.0 - w, y);
        crossings.clear();
        for p in domain.pieces() {
            crossings.extend(p.intersect_ray(origin, Vec2::new(1.0, 0.0)));
        }
        crossings.sort_by(f64::total_cmp);
        for i in 0..GRID {
            let x = lo.x + (i as f64 + JITTER[0]) * w / GRID as f64;
            let d = x - origin.x;
            // Inside where an odd number of crossings lies before the point.
            if crossings.partition_point(|&c| c < d) % 2 == 1 {
                out.push(Vec2::new(x, y));
            }
        }
    }
    (out, cell)
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// A pole of `solution` in `domain`, or a solution zero everywhere; `None` when neither is
/// found (see the module doc for the rule).
pub(crate) fn find(domain: &Domain, solution: &dyn ExactSolution) -> Option<Finding> {
    let (points, cell) = samples(domain);
    if points.is_empty() {
        return None;
    }
    let quantities: [(&'static str, &dyn Fn(Vec2) -> f64); 2] = [
        ("|p|", &|x| solution.value(x).abs()),
        ("|∇p|", &|x| solution.gradient(x).norm()),
    ];
    let pole = |quantity, at, value, median| {
        domain.contains(at).then_some(Finding::Pole {
            quantity,
            at,
            value,
            median,
        })
    };
    let mut zero = true;
    for (k, (quantity, q)) in quantities.iter().enumerate() {
        let values: Vec<f64> = points.iter().map(|&x| q(x)).collect();
        let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        let m = if finite.is_empty() {
            f64::NAN
        } else {
            median(finite)
        };
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return pole(quantity, points[i], values[i], m);
        }
        if k == 0 {
            zero = values.iter().all(|&v| v == 0.0);
        }
        if m.is_nan() || m <= 0.0 {
            // A quantity zero on half the domain has no scale to compare with.
            continue;
        }
        let limit = POLE_RATIO * m;
        let mut order: Vec<usize> = (0..values.len()).collect();
        order.sort_by(|&a, &b| values[b].total_cmp(&values[a]).then(a.cmp(&b)));
        for &i in order.iter().take(CANDIDATES) {
            let (at, value) = climb(q, points[i], values[i], cell, limit);
            if above(value, limit)
                && let Some(f) = pole(quantity, at, value, m)
            {
                return Some(f);
            }
        }
    }
    zero.then_some(Finding::Zero {
        samples: points.len(),
    })
}

/// Whether `v` is above `limit` or not a number.
fn above(v: f64, limit: f64) -> bool {
    v.is_nan() || v > limit
}

/// A compass search that climbs `q` from `start` within `reach` of it, stopping early once
/// `q` passes `limit` (or is not finite).
fn climb(q: &dyn Fn(Vec2) -> f64, start: Vec2, value: f64, reach: f64, limit: f64) -> (Vec2, f64) {
    const R: f64 = std::f64::consts::FRAC_1_SQRT_2;
    const DIRECTIONS: [(f64, f64); 8] = [
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
        (R, R),
        (-R, R),
        (R, -R),
        (-R, -R),
    ];
    let (mut at, mut best) = (start, value);
    let mut step = 0.5 * reach;
    let floor = 1e-15 * reach * GRID as f64;
    // A bound on the work; each level of the step takes a few moves at most in practice.
    let mut budget = 20_000;
    while step > floor && !above(best, limit) && budget > 0 {
        let mut moved = false;
        for (dx, dy) in DIRECTIONS {
            let next = at + Vec2::new(dx, dy) * step;
            if (next - start).norm() > reach {
                continue;
            }
            let v = q(next);
            budget -= 1;
            if above(v, best) {
                (at, best) = (next, v);
                moved = true;
                if above(v, limit) {
                    return (at, best);
                }
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    (at, best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::{Expression, TaylorGreen, shapes};
    use std::f64::consts::TAU;

    fn find_in_box(text: &str) -> Option<Finding> {
        let domain = shapes::rectangle(0.0, 0.0, TAU, TAU).unwrap();
        find(&domain, &Expression::parse(text).unwrap())
    }

    #[test]
    fn poles_finite_at_every_lattice_point_are_found() {
        for (text, x) in [("1/(x-3)", 3.0), ("tan(3*x)", std::f64::consts::PI / 6.0)] {
            let Some(Finding::Pole { at, .. }) = find_in_box(text) else {
                panic!("no pole found for {text}");
            };
            // Some pole of the expression: for tan(3x), one of x = π/6 + kπ/3.
            let k = ((at.x - x) / (std::f64::consts::PI / 3.0)).round();
            let x = if text.starts_with("tan") {
                x + k * std::f64::consts::PI / 3.0
            } else {
                x
            };
            assert!((at.x - x).abs() < 1e-6, "{text}: {at:?}");
        }
    }

    #[test]
    fn smooth_solutions_pass() {
        for text in [
            "exp(x)*sin(y)",
            "x^3/7 - x^2*y/5 + y/2",
            "exp(x/3)*sin(y/2) + x^2/7",
        ] {
            assert_eq!(find_in_box(text), None, "{text}");
        }
        let domain = shapes::rectangle(0.0, 0.0, TAU, TAU).unwrap();
        assert_eq!(find(&domain, &TaylorGreen::default()), None);
    }

    #[test]
    fn a_pole_outside_an_l_shape_is_not_one() {
        // The pole at (1.5, 1.5) lies in the notch of the L, outside the domain.
        let l = shapes::polygon(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ])
        .unwrap();
        let e = Expression::parse("1/((x-1.5)^2 + (y-1.5)^2)").unwrap();
        assert_eq!(find(&l, &e), None);
        let inside = Expression::parse("1/((x-0.5)^2 + (y-0.5)^2)").unwrap();
        assert!(matches!(find(&l, &inside), Some(Finding::Pole { .. })));
    }

    #[test]
    fn zero_solutions_are_refused() {
        let domain = shapes::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
        let tg = TaylorGreen {
            rho: 0.0,
            ..TaylorGreen::default()
        };
        assert!(matches!(find(&domain, &tg), Some(Finding::Zero { .. })));
    }
}

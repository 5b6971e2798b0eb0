//! Checks shared by the interior schemes: a usable context, neighbours apart from the centre.

use crate::{SchemeContext, StencilError, Vec2};

/// `Ok` when the spacing `ctx.dr` and the support radius `ctx.re` are positive finite
/// numbers; otherwise [`StencilError::Degenerate`] of `scheme` at the origin.
pub fn check_context(scheme: &str, ctx: &SchemeContext) -> Result<(), StencilError> {
    let valid = |v: f64| v.is_finite() && v > 0.0;
    if valid(ctx.dr) && valid(ctx.re) {
        return Ok(());
    }
    Err(StencilError::Degenerate {
        scheme: scheme.into(),
        at: Vec2::zeros(),
        message: format!(
            "spacing dr = {} and support radius r_e = {} must be positive",
            ctx.dr, ctx.re
        ),
    })
}

/// Fills `weights` (cleared first) with `weight(d, r²)` for each neighbour in order, `d` its
/// offset from `centre` and `r² = |d|²`. Fails with [`StencilError::Degenerate`] of `scheme`
/// when a neighbour coincides with the centre.
pub fn neighbour_weights<T>(
    scheme: &str,
    centre: Vec2,
    neighbours: &[Vec2],
    weights: &mut Vec<T>,
    mut weight: impl FnMut(Vec2, f64) -> T,
) -> Result<(), StencilError> {
    weights.clear();
    weights.reserve(neighbours.len());
    for (j, x) in neighbours.iter().enumerate() {
        let d = x - centre;
        let r2 = d.norm_squared();
        if r2 == 0.0 {
            return Err(StencilError::Degenerate {
                scheme: scheme.into(),
                at: centre,
                message: format!("neighbour {j} coincides with the centre"),
            });
        }
        weights.push(weight(d, r2));
    }
    Ok(())
}

/// The error of `scheme` at `at` when no neighbour has a positive weight, `within` of them
/// lying strictly inside the support radius: see [`few_positive`].
pub fn no_neighbours(scheme: &str, at: Vec2, within: usize) -> StencilError {
    few_positive(scheme, at, within, 0, 1)
}

/// The error of `scheme` at `at` when only `positive` neighbours have a positive weight and
/// `needed` are needed, `within` of them lying strictly inside the support radius:
/// [`StencilError::TooFewNeighbours`] when the support itself holds too few, and
/// [`StencilError::WeightsVanish`] when enough lie inside but their weights underflowed.
pub fn few_positive(
    scheme: &str,
    at: Vec2,
    within: usize,
    positive: usize,
    needed: usize,
) -> StencilError {
    if within < needed {
        StencilError::TooFewNeighbours {
            scheme: scheme.into(),
            at,
            got: within,
            needed,
        }
    } else {
        StencilError::WeightsVanish {
            scheme: scheme.into(),
            at,
            within,
            positive,
            needed,
        }
    }
}

/// How many of `neighbours` lie strictly within distance `re` of `centre`.
pub fn count_within(centre: Vec2, neighbours: &[Vec2], re: f64) -> usize {
    let re2 = re * re;
    neighbours
        .iter()
        .filter(|x| (*x - centre).norm_squared() < re2)
        .count()
}

//! The search: a seeded Latin hypercube over the declared ranges, then coordinate
//! refinement from its best point, within one evaluation budget.
//!
//! A candidate is a grid index per tuned parameter ([`bcbench_core::SearchRange::value`]).
//! Nothing depends on the code defaults, so the search is a function of the training set,
//! the ranges, the budget and the seed alone.

use bcbench_core::{SearchRange, SplitMix64};

use crate::protocol::Objective;

/// One evaluation of the search, in the order it was made.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `"latin"` or `"refine"`.
    pub phase: &'static str,
    /// The grid index of every tuned parameter.
    pub point: Vec<usize>,
    /// Its objective.
    pub objective: Objective,
}

/// What a search found.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Every evaluation, in order.
    pub evaluations: Vec<Evaluation>,
    /// The index into `evaluations` of the best (the first of equal ones).
    pub best: usize,
}

/// The Latin hypercube: `points` candidates, the index range of every parameter cut into
/// `points` equal strata, one candidate per stratum and parameter (at the stratum's middle),
/// the strata of each parameter shuffled by `rng` (Fisher–Yates).
fn latin(ranges: &[SearchRange], points: usize, rng: &mut SplitMix64) -> Vec<Vec<usize>> {
    let mut columns: Vec<Vec<usize>> = Vec::with_capacity(ranges.len());
    for r in ranges {
        let len = r.len();
        let mut col: Vec<usize> = (0..points)
            .map(|k| ((2 * k + 1) * len / (2 * points)).min(len - 1))
            .collect();
        for i in (1..col.len()).rev() {
            let j = (rng.next_u64() % (i as u64 + 1)) as usize;
            col.swap(i, j);
        }
        columns.push(col);
    }
    (0..points)
        .map(|k| columns.iter().map(|c| c[k]).collect())
        .collect()
}

/// Searches `ranges` with at most `budget` evaluations of `evaluate` (lower is better):
/// `latin_points` Latin-hypercube candidates seeded by `seed`, then coordinate refinement
/// from the best. Refinement visits the parameters in order: a real range tries the points
/// `step` grid points either side (the step starts at a quarter of the range, at least 1),
/// a choice tries its other values; a better point is taken at once; a round without
/// improvement halves every step, and a round without improvement at step 1 ends the search.
/// A candidate met before is not evaluated again and costs nothing. The first error of
/// `evaluate` ends the search.
pub fn search<E>(
    ranges: &[SearchRange],
    budget: usize,
    latin_points: usize,
    seed: u64,
    mut evaluate: impl FnMut(&[usize]) -> Result<Objective, E>,
) -> Result<Outcome, E> {
    let mut rng = SplitMix64::new(seed);
    let mut evaluations: Vec<Evaluation> = Vec::new();
    let mut best: Option<usize> = None;
    let better = |e: &[Evaluation], i: usize, best: Option<usize>| {
        best.is_none_or(|b| e[i].objective.value < e[b].objective.value)
    };
    for point in latin(ranges, latin_points.min(budget), &mut rng) {
        if evaluations.iter().any(|e| e.point == point) {
            continue;
        }
        let objective = evaluate(&point)?;
        evaluations.push(Evaluation {
            phase: "latin",
            point,
            objective,
        });
        if better(&evaluations, evaluations.len() - 1, best) {
            best = Some(evaluations.len() - 1);
        }
    }
    let Some(mut best_i) = best else {
        return Ok(Outcome {
            evaluations,
            best: 0,
        });
    };
    let mut steps: Vec<usize> = ranges
        .iter()
        .map(|r| match r {
            SearchRange::Real { .. } => (r.len() / 4).max(1),
            SearchRange::Choice(_) => 1,
        })
        .collect();
    'rounds: while evaluations.len() < budget {
        let mut improved = false;
        for (p, range) in ranges.iter().enumerate() {
            let centre = evaluations[best_i].point.clone();
            let tries: Vec<usize> = match range {
                SearchRange::Real { .. } => {
                    let s = steps[p];
                    let up = (centre[p] + s < range.len()).then_some(centre[p] + s);
                    let down = centre[p].checked_sub(s);
                    up.into_iter().chain(down).collect()
                }
                SearchRange::Choice(c) => (0..c.len()).filter(|&k| k != centre[p]).collect(),
            };
            for k in tries {
                let mut point = centre.clone();
                point[p] = k;
                if evaluations.iter().any(|e| e.point == point) {
                    continue;
                }
                if evaluations.len() >= budget {
                    break 'rounds;
                }
                let objective = evaluate(&point)?;
                evaluations.push(Evaluation {
                    phase: "refine",
                    point,
                    objective,
                });
                if better(&evaluations, evaluations.len() - 1, Some(best_i)) {
                    best_i = evaluations.len() - 1;
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            if steps.iter().all(|&s| s == 1) {
                break;
            }
            steps.iter_mut().for_each(|s| *s = (*s / 2).max(1));
        }
    }
    Ok(Outcome {
        evaluations,
        best: best_i,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::ParamValue;

    fn objective(value: f64) -> Objective {
        Objective {
            value,
            median_log10_l2: value,
            spread: 0.0,
            solved: 1,
            unsolved: 0,
        }
    }

    const X: SearchRange = SearchRange::Real {
        lo: 0.0,
        hi: 2.0,
        step: 0.05,
    };
    const B: SearchRange = SearchRange::Choice(&[ParamValue::Bool(true), ParamValue::Bool(false)]);

    #[test]
    fn finds_the_minimum_of_a_bowl_within_budget_and_deterministically() {
        // Minimum at x index 27 (1.35), choice index 1.
        let f = |p: &[usize]| -> Result<Objective, ()> {
            let x = p[0] as f64 - 27.0;
            Ok(objective(x * x + if p[1] == 1 { 0.0 } else { 5.0 }))
        };
        let a = search(&[X, B], 20, 10, 7, f).unwrap();
        let b = search(&[X, B], 20, 10, 7, f).unwrap();
        assert_eq!(a, b);
        assert!(a.evaluations.len() <= 20);
        assert_eq!(a.evaluations[a.best].point, vec![27, 1], "{a:?}");
        // The Latin points cover every stratum of x once.
        let mut xs: Vec<usize> = a.evaluations[..10].iter().map(|e| e.point[0] / 4).collect();
        xs.sort_unstable();
        assert_eq!(xs, (0..10).collect::<Vec<_>>());
    }

    #[test]
    fn an_error_ends_the_search() {
        let r = search(&[X], 20, 10, 7, |_| Err::<Objective, _>("boom"));
        assert_eq!(r.unwrap_err(), "boom");
    }
}

//! Reading the solution back and measuring it against the exact pressure.

use crate::{
    Assembled, Error, ErrorNorms, EvaluationError, Particles, Problem, SchemeContext,
    relative_errors, wall_gradient_error,
};

/// The numerical and exact pressure of one case, and its errors.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Numerical pressure at each fluid particle, shifted by [`Evaluation::shift`].
    pub fluid_num: Vec<f64>,
    /// Exact pressure at each fluid particle.
    pub fluid_exact: Vec<f64>,
    /// Numerical pressure at each boundary probe, shifted.
    pub probe_num: Vec<f64>,
    /// Exact pressure at each boundary probe.
    pub probe_exact: Vec<f64>,
    /// The constant added to the numerical field: for a pure-Neumann problem the L2-optimal
    /// `c = mean_i(p_exact,i − p_num,i)` over the fluid particles, otherwise 0.
    pub shift: f64,
    /// Relative errors over the fluid particles (Eq. 29–30).
    pub fluid: ErrorNorms,
    /// Relative errors over the boundary probes, if the treatment has any.
    pub boundary: Option<ErrorNorms>,
    /// Relative L2 error of `∇p` at the fluid particles within `r_e` of the wall, from the
    /// one least-squares gradient of the solved fluid pressures that every treatment gets
    /// ([`wall_gradient_error`]); `None` from [`evaluate`], which has no `r_e`, or when no
    /// such particle has a determined fit.
    pub grad_l2: Option<f64>,
}

/// Evaluates the unknowns `x` of an assembled case, and refuses errors that mean nothing:
/// [`evaluate`], the boundary norms dropped where the exact wall pressure vanishes, then
/// [`Evaluation::check`]. It also measures the wall gradient error
/// ([`Evaluation::grad_l2`]) with the spacing and support radius of `ctx`.
pub fn evaluate_checked(
    problem: &Problem,
    particles: &Particles,
    assembled: &Assembled,
    x: &[f64],
    ctx: &SchemeContext,
) -> Result<Evaluation, Error> {
    let mut ev = evaluate(problem, particles, assembled, x);
    ev.grad_l2 = wall_gradient_error(
        &problem.domain,
        &*problem.solution,
        &particles.positions,
        &ev.fluid_num,
        ctx.dr,
        ctx.re,
    );
    // A wall where the exact pressure vanishes (homogeneous Dirichlet data) has no relative
    // boundary error; the fluid errors still mean something, so only the boundary norms go.
    if ev.probe_exact.iter().all(|v| *v == 0.0) {
        ev.boundary = None;
    }
    ev.check()?;
    Ok(ev)
}

impl Evaluation {
    /// Whether the errors are usable numbers: the exact pressure is not zero at every fluid
    /// particle, nor at every boundary probe while boundary norms are reported (the relative
    /// norms would divide by zero), and the shift and every error norm are finite.
    pub fn check(&self) -> Result<(), EvaluationError> {
        let probes: &[f64] = if self.boundary.is_some() {
            &self.probe_exact
        } else {
            &[]
        };
        for (set, exact) in [
            ("fluid particles", &self.fluid_exact[..]),
            ("boundary probes", probes),
        ] {
            if !exact.is_empty() && exact.iter().all(|v| *v == 0.0) {
                return Err(EvaluationError::ZeroExactNorm {
                    set,
                    points: exact.len(),
                });
            }
        }
        let mut values = vec![
            ("the shift", self.shift),
            ("the L2 error over the fluid particles", self.fluid.l2),
            ("the L∞ error over the fluid particles", self.fluid.linf),
        ];
        if let Some(b) = self.boundary {
            values.push(("the L2 error over the boundary probes", b.l2));
            values.push(("the L∞ error over the boundary probes", b.linf));
        }
        match values.into_iter().find(|(_, v)| !v.is_finite()) {
            Some((quantity, value)) => Err(EvaluationError::NonFinite { quantity, value }),
            None => Ok(()),
        }
    }
}

/// Evaluates the unknowns `x` of an assembled case.
///
/// The norms are NaN when the exact pressure vanishes on a set, or when a value is not
/// finite; [`evaluate_checked`] turns those into errors.
pub fn evaluate(
    problem: &Problem,
    particles: &Particles,
    assembled: &Assembled,
    x: &[f64],
) -> Evaluation {
    let mut fluid_num = assembled.fluid_pressure(x);
    let fluid_exact: Vec<f64> = particles
        .positions
        .iter()
        .map(|p| problem.solution.value(*p))
        .collect();
    let mut probe_num = assembled.probe_pressure(x);
    let probe_exact: Vec<f64> = assembled
        .discretisation
        .probes
        .iter()
        .map(|p| problem.solution.value(p.position))
        .collect();
    let shift = if problem.is_pure_neumann() && !fluid_num.is_empty() {
        fluid_exact
            .iter()
            .zip(&fluid_num)
            .map(|(e, n)| e - n)
            .sum::<f64>()
            / fluid_num.len() as f64
    } else {
        0.0
    };
    fluid_num.iter_mut().for_each(|v| *v += shift);
    probe_num.iter_mut().for_each(|v| *v += shift);
    let fluid = relative_errors(&fluid_num, &fluid_exact, 0.0);
    let boundary = (!probe_num.is_empty()).then(|| relative_errors(&probe_num, &probe_exact, 0.0));
    Evaluation {
        fluid_num,
        fluid_exact,
        probe_num,
        probe_exact,
        shift,
        fluid,
        boundary,
        grad_l2: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evaluation(exact: f64, num: f64) -> Evaluation {
        let (fluid_num, fluid_exact) = (vec![num; 3], vec![exact; 3]);
        Evaluation {
            fluid: relative_errors(&fluid_num, &fluid_exact, 0.0),
            boundary: None,
            fluid_num,
            fluid_exact,
            probe_num: Vec::new(),
            probe_exact: Vec::new(),
            shift: 0.0,
            grad_l2: None,
        }
    }

    #[test]
    fn a_zero_or_non_finite_field_has_no_relative_error() {
        assert!(evaluation(1.0, 1.1).check().is_ok());
        let err = evaluation(0.0, 1e-3).check().unwrap_err();
        assert_eq!(
            err,
            EvaluationError::ZeroExactNorm {
                set: "fluid particles",
                points: 3
            }
        );
        assert!(
            err.to_string().contains("relative errors are undefined"),
            "{err}"
        );
        let err = evaluation(1.0, f64::NAN).check().unwrap_err();
        assert!(
            matches!(err, EvaluationError::NonFinite { quantity, .. } if quantity.contains("L2")),
            "{err}"
        );
        let mut ev = evaluation(1.0, 1.0);
        ev.shift = f64::NEG_INFINITY;
        assert!(
            ev.check()
                .unwrap_err()
                .to_string()
                .contains("the shift is -inf")
        );
        let mut ev = evaluation(1.0, 1.0);
        ev.probe_exact = vec![0.0; 2];
        ev.probe_num = vec![0.5; 2];
        ev.boundary = Some(relative_errors(&ev.probe_num, &ev.probe_exact, 0.0));
        let err = ev.check().unwrap_err().to_string();
        assert!(err.contains("2 boundary probes"), "{err}");
        // Without boundary norms, a zero wall pressure is no error.
        ev.boundary = None;
        assert!(ev.check().is_ok());
    }
}

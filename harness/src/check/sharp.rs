//! The sharp-geometry check of the battery: a treatment runs wherever it declares that it
//! runs ([`bcbench_core::Sharpness`]).
//!
//! Per pair and boundary condition, two checks at the edge of the treatment's declared
//! limits, each over [`Battery::sharp_offsets`] at the spacing `2π /`
//! [`Battery::sharp_cells`]:
//!
//! - *wedge*: an isosceles triangle whose apex angle is the treatment's smallest declared
//!   corner angle, or [`SHARPEST_WEDGE`] when it declares none, with its bisector along the
//!   lattice diagonal and legs of length `2π` (a rhombus above 60°, see `wedge`);
//! - *channel*: the rectangle `[0, 2π] × [0, g·dr]`, `g` the treatment's thinnest declared
//!   gap in spacings, or [`THINNEST_CHANNEL`] when it declares none.
//!
//! The solution is `exp(x/3)·sin(y/2) + x²/7`. The check passes when every run solves with
//! a finite relative L2 error below [`Bands::max_sharp_error`]: a failure there is a failure
//! inside the treatment's declared capabilities, which is a defect (of the treatment or of
//! its declaration). A run the treatment declines at run time (an `Error::Unsupported`)
//! skips the check, as elsewhere in the battery.

use std::f64::consts::{FRAC_PI_4, TAU};
use std::sync::Arc;

use bcbench_core::Sharpness;

use super::bands::{screen, stopped};
use super::battery::{CONDITIONS, PlannedCheck, condition_name, solution};
use super::{Bands, Battery, CheckKind, Judgement, Verdict};
use crate::{Case, MethodSpec, ParticleSpec, ProblemSpec, Resolution, RunRecord, ShapeSpec};

/// The apex angle (degrees) of the wedge for a treatment that declares no corner limit.
/// Sharper wedges leave too few particles across their far end on the battery's grid.
pub const SHARPEST_WEDGE: f64 = 10.0;
/// The channel height (spacings) for a treatment that declares no gap limit: one row of
/// fluid between the walls on the vertex-centred lattice.
pub const THINNEST_CHANNEL: f64 = 2.0;

/// A shape whose smallest corner angle is `degrees`: up to 60°, the isosceles wedge of that
/// apex angle at the origin, bisector along the diagonal, legs of length 2π (its other two
/// angles are larger); above, the rhombus of side 2π with that angle at the origin and one
/// side along the x axis (its other angles are `degrees` and `180° − degrees`).
pub(crate) fn wedge(degrees: f64) -> ShapeSpec {
    if degrees > 60.0 {
        let (s, c) = degrees.to_radians().sin_cos();
        return ShapeSpec::Polygon {
            vertices: vec![
                [0.0, 0.0],
                [TAU, 0.0],
                [TAU * (1.0 + c), TAU * s],
                [TAU * c, TAU * s],
            ],
        };
    }
    let half = 0.5 * degrees.to_radians();
    let leg = |a: f64| [TAU * a.cos(), TAU * a.sin()];
    ShapeSpec::Triangle {
        a: [0.0, 0.0],
        b: leg(FRAC_PI_4 - half),
        c: leg(FRAC_PI_4 + half),
    }
}

/// The channel `[0, 2π] × [0, height]`.
pub(crate) fn channel(height: f64) -> ShapeSpec {
    ShapeSpec::Rectangle {
        x0: 0.0,
        y0: 0.0,
        x1: TAU,
        y1: height,
    }
}

impl Battery {
    /// The sharp-geometry checks of `method` within the limits `sharp`, on `particles`.
    pub(crate) fn plan_sharp(
        &self,
        method: &Arc<MethodSpec>,
        particles: ParticleSpec,
        sharp: Sharpness,
    ) -> Vec<PlannedCheck> {
        let dr = TAU / self.sharp_cells as f64;
        let angle = sharp.min_angle.map_or(SHARPEST_WEDGE, |l| l.value);
        let gap = sharp.min_gap.map_or(THINNEST_CHANNEL, |l| l.value);
        let mut out = Vec::new();
        for (shape_name, shape) in [("wedge", wedge(angle)), ("channel", channel(gap * dr))] {
            for bc in CONDITIONS {
                let problem = Arc::new(ProblemSpec {
                    name: format!("sharp-{shape_name}-exp-sin-{}", condition_name(bc)),
                    shape: shape.clone(),
                    solution: solution("exp-sin"),
                    bc: vec![bc],
                });
                let cases = self
                    .sharp_offsets
                    .iter()
                    .map(|&offset| Case {
                        experiment: Self::EXPERIMENT.into(),
                        problem: Arc::clone(&problem),
                        resolution: Resolution::Spacing(dr),
                        particles: ParticleSpec {
                            offset,
                            ..particles
                        },
                        seed: 0,
                        repeats: 1,
                        repeat: 0,
                        method: Arc::clone(method),
                    })
                    .collect();
                out.push(PlannedCheck {
                    kind: CheckKind::Sharp,
                    shape: shape_name,
                    solution: "exp-sin",
                    bc,
                    cases,
                });
            }
        }
        out
    }
}

/// Where a run of a sharp check sits: its lattice offset.
fn offset(r: &RunRecord) -> String {
    format!("offset [{}, {}]", r.offset_x, r.offset_y)
}

impl Bands {
    /// The sharp-geometry check: every run solves with a relative L2 error below
    /// [`Self::max_sharp_error`]; the figure is the largest error.
    pub fn judge_sharp(&self, runs: &[&RunRecord]) -> Judgement {
        if let Some(v) = screen(runs) {
            return stopped(v);
        }
        let l2 = |r: &RunRecord| r.l2.unwrap_or(f64::NAN);
        let worst = runs
            .iter()
            .copied()
            .max_by(|a, b| l2(a).total_cmp(&l2(b)))
            .map(|r| (l2(r), offset(r)));
        let Some((max, at)) = worst else {
            return stopped(Verdict::Fail("the check has no runs".into()));
        };
        let verdict = if max < self.max_sharp_error {
            Verdict::Pass
        } else {
            Verdict::Fail(format!(
                "the L2 error {max:.2e} at {at} is not below {}: the run solved, but not \
                 the problem",
                self.max_sharp_error
            ))
        };
        Judgement {
            figure: Some(max),
            verdict,
            detail: format!("L2 max {max:.2e} ({at}) over {} offsets", runs.len()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_have_the_declared_angle_and_gap() {
        for degrees in [10.0, 20.0, 60.0, 75.0, 90.0] {
            let d = wedge(degrees).domain().unwrap();
            let got = d.smallest_corner_angle().unwrap().to_degrees();
            assert!((got - degrees).abs() < 1e-9, "{degrees}: {got}");
        }
        let d = channel(0.3).domain().unwrap();
        assert!((d.smallest_gap().unwrap() - 0.3).abs() < 1e-15);
    }

    fn record(l2: f64, status: crate::Status, message: &str) -> RunRecord {
        RunRecord {
            l2: Some(l2),
            status,
            message: message.into(),
            offset_x: 0.5,
            offset_y: 0.5,
            ..RunRecord::default()
        }
    }

    #[test]
    fn a_failure_inside_the_limits_fails_the_check() {
        use crate::Status::{Failed, Ok, Skipped};
        let bands = Bands::default();
        let ok = record(1e-3, Ok, "");
        let judge = |runs: &[RunRecord]| bands.judge_sharp(&runs.iter().collect::<Vec<_>>());
        let j = judge(&[ok.clone(), record(2e-3, Ok, "")]);
        assert_eq!((j.verdict, j.figure), (Verdict::Pass, Some(2e-3)));
        let j = judge(&[
            ok.clone(),
            record(0.0, Failed, "no background D node near (1, 1)"),
        ]);
        assert!(
            matches!(&j.verdict, Verdict::Fail(m) if m.contains("no background D node")),
            "{j:?}"
        );
        // Solved, but the error is as large as the solution.
        let j = judge(&[ok.clone(), record(3.0, Ok, "")]);
        assert!(
            matches!(&j.verdict, Verdict::Fail(m) if m.contains("at offset [0.5, 0.5]")),
            "{j:?}"
        );
        let j = judge(&[ok, record(0.0, Skipped, "unsupported by `m`: no image")]);
        assert!(matches!(j.verdict, Verdict::Skipped(_)), "{j:?}");
    }

    #[test]
    fn the_checks_sit_at_the_declared_limits() {
        let b = Battery::default();
        let method = Arc::new(MethodSpec::new("lrbp", "ls"));
        let limits = Sharpness::min_angle(20.0, "r").with_min_gap(3.0, "r");
        let plan = b.plan_sharp(&method, ParticleSpec::default(), limits);
        assert_eq!(plan.len(), 4);
        let dr = TAU / 40.0;
        for c in &plan {
            assert_eq!(c.cases.len(), 3);
            let d = c.cases[0].problem.shape.domain().unwrap();
            assert!(limits.missing_for(&d, dr).is_empty(), "{}", c.shape);
            assert_eq!(
                c.cases[0].problem.bc,
                vec![c.bc],
                "{}",
                condition_name(c.bc)
            );
        }
        // Any limit: the battery's sharpest wedge and thinnest channel.
        let plan = b.plan_sharp(&method, ParticleSpec::default(), Sharpness::ANY);
        let wedge = plan[0].cases[0].problem.shape.domain().unwrap();
        let angle = wedge.smallest_corner_angle().unwrap().to_degrees();
        assert!((angle - SHARPEST_WEDGE).abs() < 1e-9);
        let channel = plan[2].cases[0].problem.shape.domain().unwrap();
        assert!((channel.smallest_gap().unwrap() / dr - THINNEST_CHANNEL).abs() < 1e-12);
    }
}

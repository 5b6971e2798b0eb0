//! Known limitations (expected failures) that a plugin declares for the conformance battery.
//!
//! A plugin lists them in its own Cargo.toml, next to the `kind` and `plugin` keys that
//! register it:
//!
//! ```toml
//! [[package.metadata.bcbench.known-limitations]]
//! check = "robustness"        # "convergence", "robustness" or "sharp": the pass/fail checks
//! shape = "box"               # optional: "box", "triangle", "polygon", "wedge", "channel"
//! solution = "taylor-green"   # optional: "quadratic", "taylor-green", "exp-sin"
//! bc = "neumann"              # optional: "neumann", "dirichlet"
//! interior = ["ls", "lsmps"]  # optional, boundary plugins: the paired schemes it applies to
//! # boundary = ["lrbp"]       # optional, interior plugins: the paired treatments
//! reason = "why the check fails, in one sentence"
//! numbers = "what was measured"
//! ```
//!
//! The build script reads these tables (and rejects unknown keys or names), so a declaration
//! cannot name a check the battery does not have. A check that fails and matches a
//! declaration of either plugin of its pair is reported `xfail`, with the failure, the reason
//! and the numbers, and does not fail the run. A matching check that passes is reported
//! `xpass`: visible, so that a stale declaration is noticed, but not a failure either.
//!
//! # note
//! The declarations live in the manifests rather than on the plugin traits: they describe the
//! plugin's behaviour in this harness's battery, whose check names the core does not know.

use super::{CheckKind, Judgement, Pair, Verdict};
use crate::PluginKind;

/// One expected failure of a plugin in the conformance battery.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KnownLimitation {
    /// The check that is expected to fail.
    pub check: CheckKind,
    /// Only this shape (`None`: any).
    pub shape: Option<&'static str>,
    /// Only this solution (`None`: any).
    pub solution: Option<&'static str>,
    /// Only this boundary condition (`None`: any).
    pub bc: Option<&'static str>,
    /// Only with these partners: interior schemes for a boundary plugin, treatments for an
    /// interior plugin (empty: any).
    pub partners: &'static [&'static str],
    /// Why the check fails.
    pub reason: &'static str,
    /// What was measured.
    pub numbers: &'static str,
}

impl KnownLimitation {
    /// Whether this declaration of the plugin `kind` covers `check` of `pair` on the
    /// problem `(shape, solution, bc)`.
    pub fn covers(
        &self,
        kind: PluginKind,
        pair: &Pair,
        check: CheckKind,
        problem: (&str, &str, &str),
    ) -> bool {
        let partner = match kind {
            PluginKind::Boundary => &pair.interior,
            PluginKind::Interior => &pair.boundary,
        };
        let (shape, solution, bc) = problem;
        let matches = |filter: Option<&str>, value: &str| filter.is_none_or(|f| f == value);
        self.check == check
            && matches(self.shape, shape)
            && matches(self.solution, solution)
            && matches(self.bc, bc)
            && (self.partners.is_empty() || self.partners.contains(&partner.as_str()))
    }
}

/// A declaration together with the plugin that made it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Declared<'a> {
    /// The declaring plugin's name.
    pub plugin: &'a str,
    /// The declaration.
    pub limitation: &'a KnownLimitation,
}

/// Turns a judgement covered by a declaration into `xfail` (it failed) or `xpass` (it
/// passed). Skipped and graded checks, and judgements without a declaration, are unchanged.
pub fn apply(judgement: Judgement, declared: Option<Declared<'_>>) -> Judgement {
    let Some(d) = declared else {
        return judgement;
    };
    let verdict = match judgement.verdict {
        Verdict::Fail(failure) => Verdict::XFail {
            failure,
            plugin: d.plugin.to_string(),
            reason: d.limitation.reason.to_string(),
            numbers: d.limitation.numbers.to_string(),
        },
        Verdict::Pass => Verdict::XPass {
            plugin: d.plugin.to_string(),
            reason: d.limitation.reason.to_string(),
        },
        other => other,
    };
    Judgement {
        verdict,
        ..judgement
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMIT: KnownLimitation = KnownLimitation {
        check: CheckKind::Robustness,
        shape: Some("box"),
        solution: None,
        bc: Some("neumann"),
        partners: &["ls", "lsmps"],
        reason: "near-wall fits are ill-conditioned",
        numbers: "max/median 17.2",
    };

    fn judgement(verdict: Verdict) -> Judgement {
        Judgement {
            figure: Some(17.2),
            verdict,
            detail: "L2 median 1.3e-1".into(),
        }
    }

    #[test]
    fn filters_select_the_check_the_problem_and_the_partner() {
        let b = PluginKind::Boundary;
        let ls = Pair::new("mirror", "ls");
        let problem = ("box", "taylor-green", "neumann");
        assert!(LIMIT.covers(b, &ls, CheckKind::Robustness, problem));
        assert!(!LIMIT.covers(b, &ls, CheckKind::Convergence, problem));
        assert!(!LIMIT.covers(
            b,
            &ls,
            CheckKind::Robustness,
            ("box", "taylor-green", "dirichlet")
        ));
        assert!(!LIMIT.covers(
            b,
            &ls,
            CheckKind::Robustness,
            ("triangle", "taylor-green", "neumann")
        ));
        assert!(!LIMIT.covers(
            b,
            &Pair::new("mirror", "mps"),
            CheckKind::Robustness,
            problem
        ));
        // Declared by an interior plugin, the partner is the treatment.
        let any = KnownLimitation {
            partners: &["lrbp"],
            ..LIMIT
        };
        assert!(any.covers(
            PluginKind::Interior,
            &Pair::new("lrbp", "sph"),
            CheckKind::Robustness,
            problem
        ));
        assert!(!any.covers(
            PluginKind::Interior,
            &Pair::new("vpm", "sph"),
            CheckKind::Robustness,
            problem
        ));
    }

    #[test]
    fn a_declared_failure_is_xfail_and_a_declared_pass_is_xpass() {
        let d = Declared {
            plugin: "mirror",
            limitation: &LIMIT,
        };
        let j = apply(
            judgement(Verdict::Fail("seed 8 has 17.2 times".into())),
            Some(d),
        );
        match &j.verdict {
            Verdict::XFail {
                failure,
                plugin,
                reason,
                numbers,
            } => {
                assert_eq!(failure, "seed 8 has 17.2 times");
                assert_eq!(plugin, "mirror");
                assert_eq!(reason, LIMIT.reason);
                assert_eq!(numbers, LIMIT.numbers);
            }
            other => panic!("{other:?}"),
        }
        assert!(!j.verdict.is_failure());
        assert_eq!(j.detail, "L2 median 1.3e-1");
        let j = apply(judgement(Verdict::Pass), Some(d));
        assert!(matches!(j.verdict, Verdict::XPass { .. }));
        assert!(!j.verdict.is_failure());
        let skipped = Verdict::Skipped("declined".into());
        assert_eq!(apply(judgement(skipped.clone()), Some(d)).verdict, skipped);
        let fail = Verdict::Fail("x".into());
        assert_eq!(apply(judgement(fail.clone()), None).verdict, fail);
    }
}

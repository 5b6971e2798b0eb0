//! What a treatment's parameters are for the tuning protocol: which are searched, over what
//! range, and which are fixed by the method's source (with the citation).
//!
//! A plugin declares one [`Tuning`] beside its `Params` and registers it through
//! [`crate::Plugin::TUNING`]; the tuning command searches every [`TunedParam`] of every
//! registered treatment by one procedure, and documents every [`FixedParam`] as fixed.

/// The values a tuned parameter is searched over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SearchRange {
    /// A real number in `[lo, hi]`, on the grid `lo + k · step` (`hi` itself when it is on
    /// the grid): tuned values stay short decimals a reader can check.
    Real {
        /// Smallest value searched.
        lo: f64,
        /// Largest value searched.
        hi: f64,
        /// Grid spacing of the searched values (> 0).
        step: f64,
    },
    /// One of a list of values (a switch or an enumeration).
    Choice(&'static [ParamValue]),
}

/// One value of a searched parameter, as a manifest writes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamValue {
    /// A real number.
    Real(f64),
    /// A switch: `true` or `false`.
    Bool(bool),
    /// A name, such as an enumeration's variant (`"wall"`).
    Name(&'static str),
}

/// A parameter the tuning protocol chooses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TunedParam {
    /// The key, as the treatment's `Params` spells it.
    pub name: &'static str,
    /// The values searched.
    pub range: SearchRange,
    /// Why it is free (the source leaves it open) and why this range, in one line.
    pub why: &'static str,
}

/// A parameter the tuning protocol leaves at its default, and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FixedParam {
    /// The key, as the treatment's `Params` spells it.
    pub name: &'static str,
    /// What fixes it: the source's equation, figure or section, or the accuracy argument
    /// (quadrature exactness, a degeneracy guard) that leaves nothing to tune.
    pub source: &'static str,
}

/// A treatment's declaration for the tuning protocol: every parameter of its `Params` is
/// either tuned or fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// The parameters searched, in the order the search refines them.
    pub tuned: &'static [TunedParam],
    /// The parameters kept at their defaults.
    pub fixed: &'static [FixedParam],
}

/// A [`Tuning`] that cannot be used: what is wrong with which parameter.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("tuning declaration of `{param}`: {message}")]
pub struct TuningError {
    /// The parameter key.
    pub param: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

impl SearchRange {
    /// The number of distinct values searched, capped at `u32::MAX`.
    pub fn len(&self) -> usize {
        match *self {
            Self::Real { lo, hi, step } => {
                let k = ((hi - lo) / step + 1e-9).floor();
                if k.is_finite() && k >= 0.0 {
                    (k.min(u32::MAX as f64 - 1.0) as usize) + 1
                } else {
                    0
                }
            }
            Self::Choice(c) => c.len(),
        }
    }

    /// Whether the range holds no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `k`-th searched value (`k < len()`); the last grid point is clamped to `hi`, and
    /// a real value is rounded to twelve significant digits so that `lo + k · step` prints
    /// as the short decimal it stands for.
    pub fn value(&self, k: usize) -> Option<ParamValue> {
        if k >= self.len() {
            return None;
        }
        Some(match *self {
            Self::Real { lo, hi, step } => {
                let v = (lo + k as f64 * step).min(hi);
                let v: f64 = format!("{v:.12e}").parse().unwrap_or(v);
                ParamValue::Real(v)
            }
            Self::Choice(c) => c[k],
        })
    }
}

impl Tuning {
    /// Checks the declaration against the keys of the treatment's `Params`: every key is
    /// tuned or fixed exactly once, no other key is named, and every range holds a value
    /// (a real range with `lo ≤ hi`, `step > 0`, all finite).
    pub fn validate(&self, keys: &[String]) -> Result<(), TuningError> {
        let err = |param: &str, message: String| TuningError {
            param: param.to_string(),
            message,
        };
        let names = self
            .tuned
            .iter()
            .map(|t| t.name)
            .chain(self.fixed.iter().map(|f| f.name));
        let mut seen: Vec<&str> = Vec::new();
        for name in names {
            if seen.contains(&name) {
                return Err(err(name, "is declared twice (tuned or fixed once)".into()));
            }
            if !keys.iter().any(|k| k == name) {
                return Err(err(
                    name,
                    format!("is not a parameter; the parameters are {}", keys.join(", ")),
                ));
            }
            seen.push(name);
        }
        if let Some(k) = keys.iter().find(|k| !seen.contains(&k.as_str())) {
            return Err(err(k, "is neither tuned nor fixed; declare it".into()));
        }
        for t in self.tuned {
            if let SearchRange::Real { lo, hi, step } = t.range
                && !(lo.is_finite() && hi.is_finite() && step.is_finite() && lo <= hi && step > 0.0)
            {
                return Err(err(
                    t.name,
                    format!("range [{lo}, {hi}] step {step}: need finite lo <= hi and step > 0"),
                ));
            }
            if t.range.is_empty() {
                return Err(err(t.name, "the search range holds no value".into()));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RANGE: SearchRange = SearchRange::Real {
        lo: 0.8,
        hi: 1.3,
        step: 0.1,
    };

    #[test]
    fn real_ranges_are_short_decimals_and_end_at_hi() {
        assert_eq!(RANGE.len(), 6);
        assert_eq!(RANGE.value(0), Some(ParamValue::Real(0.8)));
        assert_eq!(RANGE.value(3), Some(ParamValue::Real(1.1)));
        assert_eq!(RANGE.value(5), Some(ParamValue::Real(1.3)));
        assert_eq!(RANGE.value(6), None);
        let c = SearchRange::Choice(&[ParamValue::Bool(true), ParamValue::Name("wall")]);
        assert_eq!(c.value(1), Some(ParamValue::Name("wall")));
    }

    #[test]
    fn every_key_is_declared_once() {
        let keys = vec!["a".to_string(), "b".to_string()];
        let t =
            |tuned: &'static [TunedParam], fixed: &'static [FixedParam]| Tuning { tuned, fixed };
        const A: TunedParam = TunedParam {
            name: "a",
            range: RANGE,
            why: "free",
        };
        const B: FixedParam = FixedParam {
            name: "b",
            source: "Eq. 1",
        };
        assert!(t(&[A], &[B]).validate(&keys).is_ok());
        let e = t(&[A], &[]).validate(&keys).unwrap_err();
        assert!(e.message.contains("neither tuned nor fixed"), "{e}");
        const C: FixedParam = FixedParam {
            name: "c",
            source: "none",
        };
        let e = t(&[A], &[B, C]).validate(&keys).unwrap_err();
        assert!(e.to_string().contains("`c`"), "{e}");
        const BAD: TunedParam = TunedParam {
            name: "a",
            range: SearchRange::Real {
                lo: 1.0,
                hi: 0.0,
                step: 0.1,
            },
            why: "",
        };
        assert!(t(&[BAD], &[B]).validate(&keys).is_err());
    }
}

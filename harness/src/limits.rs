//! The caps on sizes that user input controls, and their overrides.
//!
//! Every size an input controls is checked against a fixed cap before it sizes an allocation
//! or a loop, so the same input is accepted or refused on every machine (a cap never depends
//! on the host's free memory). A cap can be raised for one invocation with
//! `--limit NAME=VALUE` (repeatable); every refusal names the limit to raise.
//!
//! The binary sets the limits once, before any work, with [`set_limits`]; the readers call
//! [`limits`].

use std::sync::RwLock;

/// The caps in force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// `input-bytes`: the size cap of every input file, in bytes; `None`: each kind of file
    /// has its own (see [`crate::InputKind`]).
    pub input_bytes: Option<u64>,
}

impl Limits {
    /// The defaults.
    pub const DEFAULT: Self = Self { input_bytes: None };

    /// The names `--limit` accepts, with what each caps.
    pub const NAMES: [(&'static str, &'static str); 1] =
        [("input-bytes", "the size of every input file, in bytes")];

    /// These limits with one `NAME=VALUE` setting applied.
    pub fn with(mut self, setting: &LimitSetting) -> Self {
        match setting {
            LimitSetting::InputBytes(b) => self.input_bytes = Some(*b),
        }
        self
    }
}

impl Default for Limits {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One `--limit NAME=VALUE` setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitSetting {
    /// `input-bytes=BYTES`.
    InputBytes(u64),
}

/// A `--limit` setting that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`--limit {text}`: {message}")]
pub struct LimitError {
    /// The setting as given.
    pub text: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

fn valid_names() -> String {
    Limits::NAMES
        .iter()
        .map(|(n, what)| format!("`{n}` ({what})"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl std::str::FromStr for LimitSetting {
    type Err = LimitError;

    fn from_str(text: &str) -> Result<Self, LimitError> {
        let err = |message: String| LimitError {
            text: text.to_string(),
            message,
        };
        let Some((name, value)) = text.split_once('=') else {
            return Err(err(format!(
                "expected NAME=VALUE; valid names: {}",
                valid_names()
            )));
        };
        match name.trim() {
            "input-bytes" => value
                .trim()
                .parse::<u64>()
                .ok()
                .filter(|&b| b > 0)
                .map(Self::InputBytes)
                .ok_or_else(|| {
                    err(format!(
                        "`{value}` is not a byte count; give a whole number from 1 to {}",
                        u64::MAX
                    ))
                }),
            other => Err(err(format!(
                "unknown limit `{other}`; valid names: {}",
                valid_names()
            ))),
        }
    }
}

static LIMITS: RwLock<Limits> = RwLock::new(Limits::DEFAULT);

/// The limits in force (the defaults unless [`set_limits`] changed them).
pub fn limits() -> Limits {
    *LIMITS
        .read()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Sets the limits for the rest of the process.
pub fn set_limits(limits: Limits) {
    *LIMITS
        .write()
        .unwrap_or_else(std::sync::PoisonError::into_inner) = limits;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_parse_and_bad_ones_name_the_valid_names() {
        let s: LimitSetting = "input-bytes=100".parse().unwrap();
        assert_eq!(Limits::DEFAULT.with(&s).input_bytes, Some(100));
        for bad in [
            "input-bytes",
            "input-bytes=0",
            "input-bytes=-1",
            "cases=x=y",
        ] {
            let e = bad.parse::<LimitSetting>().unwrap_err().to_string();
            assert!(e.contains(bad), "{e}");
        }
        let e = "colour=1".parse::<LimitSetting>().unwrap_err().to_string();
        assert!(
            e.contains("unknown limit `colour`") && e.contains("input-bytes"),
            "{e}"
        );
    }
}

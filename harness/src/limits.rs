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
    /// `cases`: the most cases a manifest may expand to.
    pub cases: u64,
    /// `memory`: the most memory, in bytes, a run may be estimated to keep (the point fields
    /// and records of its cases, held until the log is written).
    pub memory: u64,
    /// `vertices`: the most vertices of one polygon.
    pub vertices: u64,
    /// `re-factor`: the largest support radius in units of `dr` (the neighbours of a
    /// particle and the layers of wall particles grow with it).
    pub re_factor: f64,
}

impl Limits {
    /// The defaults.
    pub const DEFAULT: Self = Self {
        input_bytes: None,
        cases: 100_000,
        memory: 16 << 30,
        vertices: 10_000,
        re_factor: 10.0,
    };

    /// The names `--limit` accepts, with what each caps.
    pub const NAMES: [(&'static str, &'static str); 5] = [
        ("input-bytes", "the size of every input file, in bytes"),
        ("cases", "the cases of a manifest (default 100000)"),
        (
            "memory",
            "the estimated memory of a run, in bytes (default 16 GiB)",
        ),
        ("vertices", "the vertices of a polygon (default 10000)"),
        ("re-factor", "re_factor (default 10)"),
    ];

    /// These limits with one `NAME=VALUE` setting applied.
    pub fn with(mut self, setting: &LimitSetting) -> Self {
        match *setting {
            LimitSetting::InputBytes(b) => self.input_bytes = Some(b),
            LimitSetting::Cases(n) => self.cases = n,
            LimitSetting::Memory(b) => self.memory = b,
            LimitSetting::Vertices(n) => self.vertices = n,
            LimitSetting::ReFactor(r) => self.re_factor = r,
        }
        self
    }

    /// The settings that give these limits from the defaults, as `NAME=VALUE` (for passing
    /// them on to another invocation, such as the tasks of a Slurm job array).
    pub fn settings(&self) -> Vec<String> {
        let d = Self::DEFAULT;
        let mut out = Vec::new();
        if let Some(b) = self.input_bytes {
            out.push(format!("input-bytes={b}"));
        }
        if self.cases != d.cases {
            out.push(format!("cases={}", self.cases));
        }
        if self.memory != d.memory {
            out.push(format!("memory={}", self.memory));
        }
        if self.vertices != d.vertices {
            out.push(format!("vertices={}", self.vertices));
        }
        if self.re_factor != d.re_factor {
            out.push(format!("re-factor={}", self.re_factor));
        }
        out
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
    /// `cases=N`.
    Cases(u64),
    /// `memory=BYTES`.
    Memory(u64),
    /// `vertices=N`.
    Vertices(u64),
    /// `re-factor=R`.
    ReFactor(f64),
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
        let count = |what: &str| {
            value
                .trim()
                .parse::<u64>()
                .ok()
                .filter(|&b| b > 0)
                .ok_or_else(|| {
                    err(format!(
                        "`{value}` is not {what}; give a whole number from 1 to {}",
                        u64::MAX
                    ))
                })
        };
        match name.trim() {
            "input-bytes" => count("a byte count").map(Self::InputBytes),
            "cases" => count("a case count").map(Self::Cases),
            "memory" => count("a byte count").map(Self::Memory),
            "vertices" => count("a vertex count").map(Self::Vertices),
            "re-factor" => value
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|r| r.is_finite() && *r > 1.0)
                .map(Self::ReFactor)
                .ok_or_else(|| err(format!("`{value}` is not a number above 1"))),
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

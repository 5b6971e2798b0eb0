//! Generates the plugin registry and the code version from the root manifest.
//!
//! Every `[dependencies]` entry of this package that is a path dependency (directly or through
//! `[workspace.dependencies]`) and whose own Cargo.toml carries
//!
//! ```toml
//! [package.metadata.bcbench]
//! kind = "boundary"   # or "interior"
//! plugin = "TypeName"
//! ```
//!
//! is registered in `$OUT_DIR/plugins.rs` as `crate_ident::TypeName`, so that adding a plugin
//! takes its own crate plus one dependency line and nothing else. The code version (see
//! `src/sources.rs`) is exported as `BCBENCH_SOURCE_HASH`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[allow(dead_code)]
#[path = "src/sources.rs"]
mod sources;

/// One plugin found in a dependency's manifest.
struct Found {
    ident: String,
    kind: String,
    plugin: String,
    /// `KnownLimitation { … }` expressions, one per declared known limitation.
    limitations: Vec<String>,
}

/// The values each key of a known limitation may take (`None`: free text). They are the
/// conformance battery's names (`harness/src/check/battery.rs`); a typo is a build error.
const LIMITATION_KEYS: [(&str, Option<&[&str]>); 6] = [
    ("check", Some(&["convergence", "robustness", "sharp"])),
    (
        "shape",
        Some(&["box", "triangle", "polygon", "wedge", "channel"]),
    ),
    ("solution", Some(&["quadratic", "taylor-green", "exp-sin"])),
    ("bc", Some(&["neumann", "dirichlet"])),
    ("reason", None),
    ("numbers", None),
];

/// The `bcbench_harness::KnownLimitation` expressions of
/// `[[package.metadata.bcbench.known-limitations]]`. A boundary plugin filters its partners
/// with `interior`, an interior plugin with `boundary`.
fn limitations(meta: &toml::Value, kind: &str, manifest: &Path) -> Result<Vec<String>, String> {
    let Some(list) = meta.get("known-limitations") else {
        return Ok(Vec::new());
    };
    let where_ = |k: usize| format!("{}: known-limitations[{k}]", manifest.display());
    let items = list.as_array().ok_or_else(|| {
        format!(
            "{}: write [[package.metadata.bcbench.known-limitations]]",
            manifest.display()
        )
    })?;
    let partner_key = if kind == "boundary" {
        "interior"
    } else {
        "boundary"
    };
    let mut out = Vec::new();
    for (k, item) in items.iter().enumerate() {
        let table = item
            .as_table()
            .ok_or_else(|| format!("{} is not a table", where_(k)))?;
        if let Some(key) = table
            .keys()
            .find(|key| *key != partner_key && !LIMITATION_KEYS.iter().any(|(n, _)| n == key))
        {
            return Err(format!(
                "{}: unknown key `{key}`; valid keys: check, shape, solution, bc, {partner_key}, reason, numbers",
                where_(k)
            ));
        }
        let text = |key: &str| -> Result<Option<String>, String> {
            let valid = LIMITATION_KEYS
                .iter()
                .find(|(n, _)| *n == key)
                .and_then(|(_, v)| *v);
            let Some(v) = table.get(key) else {
                return Ok(None);
            };
            let s = v
                .as_str()
                .ok_or_else(|| format!("{}: `{key}` must be a string", where_(k)))?;
            if let Some(valid) = valid
                && !valid.contains(&s)
            {
                return Err(format!(
                    "{}: {key} = {s:?}; valid values: {valid:?}",
                    where_(k)
                ));
            }
            Ok(Some(s.to_string()))
        };
        let required = |key: &str| -> Result<String, String> {
            text(key)?
                .filter(|s| !s.is_empty())
                .ok_or_else(|| format!("{}: needs a non-empty `{key}`", where_(k)))
        };
        let check = match required("check")?.as_str() {
            "convergence" => "bcbench_harness::CheckKind::Convergence",
            "sharp" => "bcbench_harness::CheckKind::Sharp",
            _ => "bcbench_harness::CheckKind::Robustness",
        };
        let reason = required("reason")?;
        let numbers = required("numbers")?;
        let option = |key: &str| -> Result<String, String> {
            Ok(match text(key)? {
                Some(v) => format!("Some({v:?})"),
                None => "None".into(),
            })
        };
        let (shape, solution, bc) = (option("shape")?, option("solution")?, option("bc")?);
        let partners: Vec<String> = match table.get(partner_key) {
            None => Vec::new(),
            Some(toml::Value::String(s)) => vec![s.clone()],
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(|v| {
                    v.as_str()
                        .map(str::to_string)
                        .ok_or_else(|| format!("{}: `{partner_key}` holds names", where_(k)))
                })
                .collect::<Result<_, _>>()?,
            Some(_) => {
                return Err(format!(
                    "{}: `{partner_key}` must be a name or a list of names",
                    where_(k)
                ));
            }
        };
        out.push(format!(
            "bcbench_harness::KnownLimitation {{ check: {check}, shape: {shape}, solution: {solution}, bc: {bc}, partners: &{partners:?}, reason: {reason:?}, numbers: {numbers:?} }}"
        ));
    }
    Ok(out)
}

/// The plugin a dependency declares, if any.
fn declared(c: &sources::Crate) -> Result<Option<Found>, String> {
    let manifest = c.dir.join("Cargo.toml");
    let Some(meta) = c
        .manifest
        .get("package")
        .and_then(|p| p.get("metadata"))
        .and_then(|m| m.get("bcbench"))
    else {
        return Ok(None);
    };
    let field = |name: &str| -> Result<String, String> {
        meta.get(name)
            .and_then(toml::Value::as_str)
            .map(str::to_string)
            .ok_or_else(|| {
                format!(
                    "{}: [package.metadata.bcbench] needs a string `{name}`",
                    manifest.display()
                )
            })
    };
    let kind = field("kind")?;
    if kind != "boundary" && kind != "interior" {
        return Err(format!(
            "{}: [package.metadata.bcbench] kind = {kind:?}; valid kinds are \"boundary\" and \"interior\"",
            manifest.display()
        ));
    }
    let plugin = field("plugin")?;
    if plugin.is_empty()
        || !plugin
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return Err(format!(
            "{}: [package.metadata.bcbench] plugin = {plugin:?} is not a type name",
            manifest.display()
        ));
    }
    let limitations = limitations(meta, &kind, &manifest)?;
    Ok(Some(Found {
        ident: c.key.replace('-', "_"),
        kind,
        plugin,
        limitations,
    }))
}

fn generate() -> Result<(), String> {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?);
    println!(
        "cargo:rerun-if-changed={}",
        root.join("Cargo.toml").display()
    );
    println!("cargo:rerun-if-changed=build.rs");

    let (files, watched) = sources::source_files(&root)?;
    for path in watched {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    let hash = sources::hash_files(&files)?;
    println!("cargo:rustc-env=BCBENCH_SOURCE_HASH={hash}");

    let (direct, _) = sources::path_dependencies(&root)?;
    let mut found = Vec::new();
    for c in &direct {
        found.extend(declared(c)?);
    }
    // The runtime registry orders by registered name; this order only keeps the file stable.
    found.sort_by(|a, b| (&a.plugin, &a.ident).cmp(&(&b.plugin, &b.ident)));
    let mut code = String::from(
        "// Generated by build.rs from the root Cargo.toml: one line per plugin dependency.\n\
         fn register_generated(registry: &mut Registry) -> Result<(), RegistryError> {\n",
    );
    for f in &found {
        if f.limitations.is_empty() {
            let _ = writeln!(
                code,
                "    registry.add_{}::<{}::{}>()?;",
                f.kind, f.ident, f.plugin
            );
        } else {
            let _ = writeln!(
                code,
                "    registry.add_{}_with::<{}::{}>(&[\n        {},\n    ])?;",
                f.kind,
                f.ident,
                f.plugin,
                f.limitations.join(",\n        ")
            );
        }
    }
    code.push_str("    let _ = &registry;\n    Ok(())\n}\n");
    let out =
        PathBuf::from(std::env::var("OUT_DIR").map_err(|e| e.to_string())?).join("plugins.rs");
    std::fs::write(&out, code).map_err(|e| format!("cannot write {}: {e}", out.display()))
}

fn main() {
    if let Err(e) = generate() {
        // A build script reports an error by failing; the message says which file is wrong.
        panic!("{e}");
    }
}

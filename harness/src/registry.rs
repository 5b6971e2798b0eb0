//! The plugin registry: names → constructors of boundary treatments and interior schemes.
//!
//! The binary's build script reads the root Cargo.toml and registers every path dependency
//! whose Cargo.toml declares `[package.metadata.bcbench]` (`kind`, `plugin`), together with the
//! code version of the sources it is built from ([`Registry::code_version`]). A constructor
//! takes the manifest's parameter table, deserializes it into the plugin's `Params`, calls
//! `from_params` and keeps the resolved parameters (every default filled in) for the run
//! record and the case hash.

use std::collections::BTreeMap;
use std::fmt;

use bcbench_core::{
    BoundaryPlugin, BoundaryTreatment, InteriorPlugin, InteriorScheme, Plugin, PluginInfo,
};

use crate::check::{CheckKind, Declared, KnownLimitation, Pair};

/// Which plugin API a plugin implements.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PluginKind {
    /// A wall boundary treatment ([`BoundaryPlugin`]).
    Boundary,
    /// An interior scheme ([`InteriorPlugin`]).
    Interior,
}

impl fmt::Display for PluginKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Boundary => "boundary",
            Self::Interior => "interior",
        })
    }
}

/// A plugin built from parameters.
pub struct Built<T: ?Sized> {
    /// The plugin.
    pub plugin: Box<T>,
    /// Its parameters after deserialization, defaults included, as JSON (object keys sorted).
    pub params: serde_json::Value,
}

impl<T: ?Sized> fmt::Debug for Built<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Built")
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

/// What can go wrong when registering or building a plugin.
#[derive(Debug, thiserror::Error)]
pub enum RegistryError {
    /// No plugin of that kind has that name.
    #[error(
        "no {kind} plugin named `{name}`; registered {kind} plugins: {}",
        names(valid)
    )]
    Unknown {
        /// Kind looked up.
        kind: PluginKind,
        /// Name looked up.
        name: String,
        /// Registered names of that kind.
        valid: Vec<String>,
    },
    /// Two plugins of one kind share a name.
    #[error("two {kind} plugins are registered as `{name}`")]
    Duplicate {
        /// Kind.
        kind: PluginKind,
        /// The shared name.
        name: String,
    },
    /// The parameter table does not deserialize into the plugin's `Params`.
    #[error(
        "parameters of {kind} plugin `{plugin}`: {message}; valid keys: {}",
        names(valid_keys)
    )]
    Params {
        /// Kind.
        kind: PluginKind,
        /// Plugin name.
        plugin: String,
        /// The deserializer's message.
        message: String,
        /// The keys `Params` accepts.
        valid_keys: Vec<String>,
    },
    /// The plugin rejected its parameters.
    #[error("{kind} plugin `{plugin}` rejected its parameters: {source}")]
    Rejected {
        /// Kind.
        kind: PluginKind,
        /// Plugin name.
        plugin: String,
        /// The plugin's error.
        source: bcbench_core::Error,
    },
}

fn names(items: &[String]) -> String {
    if items.is_empty() {
        return "(none)".into();
    }
    items
        .iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Where parameters come from: a plain table, or a value of a manifest whose deserialization
/// errors carry spans.
pub(crate) enum ParamsInput<'a> {
    Table(&'a toml::Table),
    Spanned(toml::de::ValueDeserializer<'a>),
}

/// Why a constructor failed, before it is given a kind and a name.
pub(crate) enum BuildError {
    Deserialize(toml::de::Error),
    Rejected(bcbench_core::Error),
}

type Constructor<T> = fn(ParamsInput<'_>) -> Result<Built<T>, BuildError>;

struct Entry<T: ?Sized> {
    info: PluginInfo,
    build: Constructor<T>,
    valid_keys: Vec<String>,
    limitations: &'static [KnownLimitation],
    tuning: Option<&'static bcbench_core::Tuning>,
}

/// Registered plugins, by kind and name (iteration in name order), and the code version that
/// built them.
#[derive(Default)]
pub struct Registry {
    boundary: BTreeMap<&'static str, Entry<dyn BoundaryTreatment>>,
    interior: BTreeMap<&'static str, Entry<dyn InteriorScheme>>,
    code_version: String,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Registry")
            .field("boundary", &self.boundary.keys().collect::<Vec<_>>())
            .field("interior", &self.interior.keys().collect::<Vec<_>>())
            .finish()
    }
}

/// The keys of the default parameters: the fields `Params` accepts.
fn keys_of<P: serde::Serialize + Default>() -> Vec<String> {
    match serde_json::to_value(P::default()) {
        Ok(serde_json::Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

fn params_from<P>(input: ParamsInput<'_>) -> Result<(P, serde_json::Value), BuildError>
where
    P: serde::de::DeserializeOwned + serde::Serialize + Default,
{
    let params = match input {
        ParamsInput::Table(t) if t.is_empty() => P::default(),
        ParamsInput::Table(t) => {
            P::deserialize(toml::Value::Table(t.clone())).map_err(BuildError::Deserialize)?
        }
        ParamsInput::Spanned(d) => P::deserialize(d).map_err(BuildError::Deserialize)?,
    };
    let resolved = serde_json::to_value(&params).map_err(|e| {
        BuildError::Rejected(bcbench_core::Error::Parameter {
            name: "params".into(),
            message: format!("cannot serialize the resolved parameters: {e}"),
        })
    })?;
    Ok((params, resolved))
}

/// Parses and resolves the parameters of `P`, then builds it and boxes it by `boxed`.
fn build_plugin<P: Plugin, T: ?Sized>(
    input: ParamsInput<'_>,
    boxed: fn(P) -> Box<T>,
) -> Result<Built<T>, BuildError> {
    let (params, resolved) = params_from::<P::Params>(input)?;
    let plugin = P::from_params(params).map_err(BuildError::Rejected)?;
    Ok(Built {
        plugin: boxed(plugin),
        params: resolved,
    })
}

fn build_boundary<P: BoundaryPlugin>(
    input: ParamsInput<'_>,
) -> Result<Built<dyn BoundaryTreatment>, BuildError> {
    build_plugin::<P, _>(input, |p| Box::new(p))
}

fn build_interior<P: InteriorPlugin>(
    input: ParamsInput<'_>,
) -> Result<Built<dyn InteriorScheme>, BuildError> {
    build_plugin::<P, _>(input, |p| Box::new(p))
}

/// Adds `P` to the plugins of one kind, refusing a second plugin of the same name.
fn insert<P: Plugin, T: ?Sized>(
    map: &mut BTreeMap<&'static str, Entry<T>>,
    kind: PluginKind,
    build: Constructor<T>,
    limitations: &'static [KnownLimitation],
) -> Result<(), RegistryError> {
    let name = P::INFO.name;
    if map.contains_key(name) {
        return Err(RegistryError::Duplicate {
            kind,
            name: name.into(),
        });
    }
    let entry = Entry {
        info: P::INFO,
        build,
        valid_keys: keys_of::<P::Params>(),
        limitations,
        tuning: P::TUNING,
    };
    map.insert(name, entry);
    Ok(())
}

impl Registry {
    /// An empty registry whose code version is `version`: the hash of every source that can
    /// change a result. It keys the result cache and is written into every run log, so two
    /// builds share cached results only if their versions are equal.
    pub fn new(version: impl Into<String>) -> Self {
        Self {
            code_version: version.into(),
            ..Self::default()
        }
    }

    /// The code version given to [`Registry::new`].
    pub fn code_version(&self) -> &str {
        &self.code_version
    }

    /// The lattice layout the boundary treatment `boundary` declares as natural
    /// ([`bcbench_core::Capabilities::natural_layout`]); the default layout when it is not
    /// registered or not buildable with default parameters (a run then reports why).
    pub fn natural_layout(&self, boundary: &str) -> bcbench_core::Layout {
        self.natural_placement(boundary)
            .map(|(layout, _)| layout)
            .unwrap_or_default()
    }

    /// The sharp-geometry limits the boundary treatment `boundary` declares
    /// ([`bcbench_core::Capabilities::sharp`]); none when it is not registered or not
    /// buildable with default parameters (a run then reports why).
    pub fn sharpness(&self, boundary: &str) -> bcbench_core::Sharpness {
        self.build_boundary(boundary, &toml::Table::new())
            .map_or(bcbench_core::Sharpness::ANY, |b| {
                b.plugin.capabilities().sharp
            })
    }

    /// The natural layout of the boundary treatment `boundary` and the source it cites for
    /// it ([`bcbench_core::Capabilities::layout_source`]); `None` when it is not registered
    /// or not buildable with default parameters.
    pub fn natural_placement(
        &self,
        boundary: &str,
    ) -> Option<(bcbench_core::Layout, &'static str)> {
        self.build_boundary(boundary, &toml::Table::new())
            .ok()
            .map(|b| {
                let caps = b.plugin.capabilities();
                (caps.natural_layout, caps.layout_source)
            })
    }

    /// Registers a boundary treatment under `P::INFO.name`.
    pub fn add_boundary<P: BoundaryPlugin>(&mut self) -> Result<(), RegistryError> {
        self.add_boundary_with::<P>(&[])
    }

    /// Registers a boundary treatment with the known limitations its manifest declares.
    pub fn add_boundary_with<P: BoundaryPlugin>(
        &mut self,
        limitations: &'static [KnownLimitation],
    ) -> Result<(), RegistryError> {
        insert::<P, _>(
            &mut self.boundary,
            PluginKind::Boundary,
            build_boundary::<P>,
            limitations,
        )
    }

    /// Registers an interior scheme under `P::INFO.name`.
    pub fn add_interior<P: InteriorPlugin>(&mut self) -> Result<(), RegistryError> {
        self.add_interior_with::<P>(&[])
    }

    /// Registers an interior scheme with the known limitations its manifest declares.
    pub fn add_interior_with<P: InteriorPlugin>(
        &mut self,
        limitations: &'static [KnownLimitation],
    ) -> Result<(), RegistryError> {
        insert::<P, _>(
            &mut self.interior,
            PluginKind::Interior,
            build_interior::<P>,
            limitations,
        )
    }

    /// Every registered plugin, boundary treatments first, each kind in name order.
    pub fn plugins(&self) -> Vec<(PluginKind, PluginInfo)> {
        let b = self
            .boundary
            .values()
            .map(|e| (PluginKind::Boundary, e.info));
        let i = self
            .interior
            .values()
            .map(|e| (PluginKind::Interior, e.info));
        b.chain(i).collect()
    }

    /// The tuning declaration of the boundary treatment `name` ([`bcbench_core::Plugin::TUNING`])
    /// and the keys its `Params` accept; `None` when it is not registered or declares none.
    pub fn boundary_tuning(
        &self,
        name: &str,
    ) -> Option<(&'static bcbench_core::Tuning, &[String])> {
        let e = self.boundary.get(name)?;
        e.tuning.map(|t| (t, e.valid_keys.as_slice()))
    }

    /// The known limitations a plugin declares (empty when it declares none or is not
    /// registered).
    pub fn limitations(&self, kind: PluginKind, name: &str) -> &'static [KnownLimitation] {
        match kind {
            PluginKind::Boundary => self.boundary.get(name).map_or(&[], |e| e.limitations),
            PluginKind::Interior => self.interior.get(name).map_or(&[], |e| e.limitations),
        }
    }

    /// The first declaration, by the treatment and then by the scheme of `pair`, that covers
    /// `check` on the problem `(shape, solution, bc)`.
    pub fn known_limitation<'a>(
        &self,
        pair: &'a Pair,
        check: CheckKind,
        problem: (&str, &str, &str),
    ) -> Option<Declared<'a>> {
        [
            (PluginKind::Boundary, &pair.boundary),
            (PluginKind::Interior, &pair.interior),
        ]
        .into_iter()
        .find_map(|(kind, name)| {
            self.limitations(kind, name)
                .iter()
                .find(|l| l.covers(kind, pair, check, problem))
                .map(|limitation| Declared {
                    plugin: name.as_str(),
                    limitation,
                })
        })
    }

    /// Registered names of one kind, in order.
    pub fn names(&self, kind: PluginKind) -> Vec<String> {
        match kind {
            PluginKind::Boundary => self.boundary.keys().map(|s| s.to_string()).collect(),
            PluginKind::Interior => self.interior.keys().map(|s| s.to_string()).collect(),
        }
    }

    /// Whether a plugin of that kind and name is registered.
    pub fn contains(&self, kind: PluginKind, name: &str) -> bool {
        match kind {
            PluginKind::Boundary => self.boundary.contains_key(name),
            PluginKind::Interior => self.interior.contains_key(name),
        }
    }

    /// The parameter keys a plugin accepts, or `None` if it is not registered.
    pub fn param_keys(&self, kind: PluginKind, name: &str) -> Option<&[String]> {
        match kind {
            PluginKind::Boundary => self.boundary.get(name).map(|e| e.valid_keys.as_slice()),
            PluginKind::Interior => self.interior.get(name).map(|e| e.valid_keys.as_slice()),
        }
    }

    fn unknown(&self, kind: PluginKind, name: &str) -> RegistryError {
        RegistryError::Unknown {
            kind,
            name: name.into(),
            valid: self.names(kind),
        }
    }

    fn convert(&self, kind: PluginKind, name: &str, e: BuildError) -> RegistryError {
        match e {
            BuildError::Deserialize(e) => RegistryError::Params {
                kind,
                plugin: name.into(),
                message: e.message().trim().to_string(),
                valid_keys: self.param_keys(kind, name).unwrap_or_default().to_vec(),
            },
            BuildError::Rejected(source) => RegistryError::Rejected {
                kind,
                plugin: name.into(),
                source,
            },
        }
    }

    /// Builds the boundary treatment `name` from `params` (an empty table means defaults).
    pub fn build_boundary(
        &self,
        name: &str,
        params: &toml::Table,
    ) -> Result<Built<dyn BoundaryTreatment>, RegistryError> {
        self.build(&self.boundary, PluginKind::Boundary, name, params)
    }

    /// Builds the interior scheme `name` from `params` (an empty table means defaults).
    pub fn build_interior(
        &self,
        name: &str,
        params: &toml::Table,
    ) -> Result<Built<dyn InteriorScheme>, RegistryError> {
        self.build(&self.interior, PluginKind::Interior, name, params)
    }

    /// Builds the plugin `name` of one kind from `params`.
    fn build<T: ?Sized>(
        &self,
        map: &BTreeMap<&'static str, Entry<T>>,
        kind: PluginKind,
        name: &str,
        params: &toml::Table,
    ) -> Result<Built<T>, RegistryError> {
        let entry = map.get(name).ok_or_else(|| self.unknown(kind, name))?;
        (entry.build)(ParamsInput::Table(params)).map_err(|e| self.convert(kind, name, e))
    }

    /// Checks manifest parameters whose errors carry spans; the plugin must be registered.
    pub(crate) fn check_spanned(
        &self,
        kind: PluginKind,
        name: &str,
        input: toml::de::ValueDeserializer<'_>,
    ) -> Result<serde_json::Value, BuildError> {
        let input = ParamsInput::Spanned(input);
        match kind {
            PluginKind::Boundary => match self.boundary.get(name) {
                Some(e) => (e.build)(input).map(|b| b.params),
                None => Ok(serde_json::Value::Null),
            },
            PluginKind::Interior => match self.interior.get(name) {
                Some(e) => (e.build)(input).map(|b| b.params),
                None => Ok(serde_json::Value::Null),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bcbench_core::{Discretisation, Error, SchemeContext, Setup, Stencil, StencilError, Vec2};

    struct Null {
        params: NullParams,
    }

    #[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct NullParams {
        scale: f64,
        extra: bool,
    }

    impl NullParams {
        fn validate(&self) -> Result<(), Error> {
            if self.scale < 0.0 {
                return Err(Error::Parameter {
                    name: "scale".into(),
                    message: "must be >= 0".into(),
                });
            }
            Ok(())
        }
    }

    impl InteriorScheme for Null {
        fn prepare(&self, _: &SchemeContext) -> Result<Box<dyn Stencil + '_>, Error> {
            let params = self.params.clone();
            Ok(Box::new(Self { params }))
        }
    }

    impl Stencil for Null {
        fn laplacian(&self, _: Vec2, n: &[Vec2], w: &mut Vec<f64>) -> Result<(), StencilError> {
            w.clear();
            w.resize(n.len(), self.params.scale);
            Ok(())
        }
    }

    bcbench_core::validated_plugin!(Null(NullParams) {
        name: "null",
        summary: "test",
        reference: "none",
    });

    struct Wall;

    impl BoundaryTreatment for Wall {
        fn capabilities(&self) -> bcbench_core::Capabilities {
            bcbench_core::Capabilities::all(
                bcbench_core::Layout::VertexCentred,
                "test stub",
                bcbench_core::Sharpness::ANY,
            )
        }
        fn discretise(&self, _: &Setup<'_>) -> Result<Discretisation, Error> {
            Ok(Discretisation::default())
        }
    }

    bcbench_core::validated_plugin!(Wall {
        name: "wall",
        summary: "test",
        reference: "none",
    });

    fn registry() -> Registry {
        let mut r = Registry::new("test");
        r.add_interior::<Null>().unwrap();
        r.add_boundary::<Wall>().unwrap();
        r
    }

    #[test]
    fn resolved_params_fill_defaults() {
        let r = registry();
        let t: toml::Table = "scale = 2.0".parse().unwrap();
        let built = r.build_interior("null", &t).unwrap();
        assert_eq!(
            built.params,
            serde_json::json!({ "scale": 2.0, "extra": false })
        );
        let built = r.build_interior("null", &toml::Table::new()).unwrap();
        assert_eq!(built.params["scale"], 0.0);
    }

    #[test]
    fn unknown_key_lists_valid_keys() {
        let r = registry();
        let t: toml::Table = "scael = 2.0".parse().unwrap();
        let err = r.build_interior("null", &t).unwrap_err().to_string();
        assert!(
            err.contains("scael") && err.contains("`extra`, `scale`"),
            "{err}"
        );
    }

    #[test]
    fn unknown_plugin_lists_registered() {
        let r = registry();
        let err = r
            .build_boundary("lrbp", &toml::Table::new())
            .unwrap_err()
            .to_string();
        assert!(err.contains("`lrbp`") && err.contains("`wall`"), "{err}");
    }

    #[test]
    fn rejected_params_and_duplicates() {
        let mut r = registry();
        let t: toml::Table = "scale = -1.0".parse().unwrap();
        assert!(matches!(
            r.build_interior("null", &t),
            Err(RegistryError::Rejected { .. })
        ));
        assert!(matches!(
            r.add_boundary::<Wall>(),
            Err(RegistryError::Duplicate { .. })
        ));
        let kinds: Vec<PluginKind> = r.plugins().iter().map(|p| p.0).collect();
        assert_eq!(kinds, [PluginKind::Boundary, PluginKind::Interior]);
    }
}

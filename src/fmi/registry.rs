//! The registry's entry type: one [`Adapter`] per FMU, made from its model type by
//! [`adapter`]. The list itself is `crate::components::ADAPTERS` (the only place an FMU is
//! registered); `Instantiate` chooses the adapter whose guid (FMI 2.0) or instantiation token
//! (FMI 3.0) the importer passes, and `fmu-build` packages one `.fmu` per adapter and version.

use std::io;
use std::sync::OnceLock;

use super::component::{Fmu, Handle};
use super::description::Description;
use super::instance::{Instance, Status};
use super::logging::{Category, Logger};
use super::model_description;
use super::model_interface::{FmiModel, Kind, Version};
use super::native::{self, NativeModel};
use super::variables::{Causality, Initial, VarType, Variability};

/// One FMU of the shared library: what the FMI layer and the packager need of a model, as
/// plain functions (so the list is a constant).
#[derive(Clone, Copy)]
pub struct Adapter {
    pub description: fn() -> &'static Description,
    /// The guid (FMI 2.0) or instantiation token (FMI 3.0).
    pub token: fn(Version) -> String,
    /// The complete `modelDescription.xml` of a version.
    pub model_description: fn(Version) -> io::Result<String>,
    /// The table and the description agree ([`model_description::check`]).
    pub check: fn() -> Result<(), String>,
    /// The variables, type-erased (for documentation and tests that loop over the registry).
    pub rows: fn() -> Vec<Row>,
    /// A Co-Simulation instance for an in-process master, its variables in the order of `rows`.
    pub native: fn() -> Box<dyn NativeModel>,
    instantiate: fn(Version, Kind, String, Logger) -> Handle,
}

/// A variable of some model's table without its key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    pub start: Option<f64>,
    pub unit: Option<&'static str>,
    pub declared_type: Option<&'static str>,
    pub description: &'static str,
}

fn rows_of<M: FmiModel>() -> Vec<Row> {
    M::variables()
        .iter()
        .map(|v| Row {
            name: v.name,
            vr: v.vr,
            ty: v.ty,
            causality: v.causality,
            variability: v.variability,
            initial: v.initial,
            start: v.start,
            unit: v.unit,
            declared_type: v.declared_type,
            description: v.description,
        })
        .collect()
}

fn instantiate_model<M: FmiModel>(
    version: Version,
    kind: Kind,
    token: String,
    logger: Logger,
) -> Handle {
    Box::new(Fmu::new(Instance::<M>::new(version, kind, token, logger)))
}

/// The registry entry of model `M`.
pub const fn adapter<M: FmiModel>() -> Adapter {
    Adapter {
        description: M::description,
        token: model_description::token::<M>,
        model_description: model_description::of_version::<M>,
        check: model_description::check::<M>,
        rows: rows_of::<M>,
        native: native::instantiate::<M>,
        instantiate: instantiate_model::<M>,
    }
}

impl Adapter {
    pub fn model_identifier(&self) -> &'static str {
        (self.description)().model_identifier
    }

    /// Which interfaces the FMU has.
    pub fn supports(&self, kind: Kind) -> bool {
        let caps = (self.description)().capabilities;
        match kind {
            Kind::ModelExchange => caps.model_exchange,
            Kind::CoSimulation => caps.co_simulation,
        }
    }
}

/// The tokens of every adapter, computed once (each is a hash of a generated description).
fn tokens(adapters: &'static [Adapter]) -> &'static [[String; 2]] {
    static TOKENS: OnceLock<Vec<[String; 2]>> = OnceLock::new();
    TOKENS.get_or_init(|| {
        adapters
            .iter()
            .map(|a| [(a.token)(Version::Fmi2), (a.token)(Version::Fmi3)])
            .collect()
    })
}

/// The adapter with this token.
pub fn find(
    adapters: &'static [Adapter],
    version: Version,
    token: &str,
) -> Option<&'static Adapter> {
    let slot = match version {
        Version::Fmi2 => 0,
        Version::Fmi3 => 1,
    };
    tokens(adapters)
        .iter()
        .position(|t| t[slot] == token)
        .and_then(|i| adapters.get(i))
}

/// `Instantiate` once the C adapter has checked the pointers: the instance of the model whose
/// token the importer passed, or a logged refusal.
pub fn instantiate(
    adapters: &'static [Adapter],
    version: Version,
    kind: Kind,
    token: &str,
    logger: Logger,
    function: &str,
) -> Option<Handle> {
    let what = match version {
        Version::Fmi2 => "GUID",
        Version::Fmi3 => "instantiationToken",
    };
    let refuse = |logger: &Logger, message: String| {
        logger.log(
            Status::Error as i32,
            Category::StatusError,
            &format!("{function}: {message}"),
        );
        None
    };
    let Some(adapter) = find(adapters, version, token) else {
        let known: Vec<String> = adapters
            .iter()
            .map(|a| a.model_identifier().to_string())
            .collect();
        return refuse(
            &logger,
            format!(
                "{what} {token} does not match any FMU of this library ({})",
                known.join(", ")
            ),
        );
    };
    if !adapter.supports(kind) {
        return refuse(
            &logger,
            format!("{} does not provide {kind:?}", adapter.model_identifier()),
        );
    }
    Some((adapter.instantiate)(
        version,
        kind,
        token.to_string(),
        logger,
    ))
}

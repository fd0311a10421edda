//! What a model adapter says about its FMU besides its variables: names, which interfaces and
//! capabilities, the default experiment, the unit definitions and the enumeration types. The
//! writer ([`super::model_description`]) turns it, with the variable table, into both
//! `modelDescription.xml` files.

/// Which interfaces and optional capabilities the FMU declares (FMU state get/set/serialize is
/// always provided: the generic instance implements it for every model).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    pub model_exchange: bool,
    pub co_simulation: bool,
    /// `providesDirectionalDerivative(s)`: the model's `directional_derivative` is exact.
    pub directional_derivatives: bool,
    /// FMI 3.0 Co-Simulation `hasEventMode` and `mightReturnEarlyFromDoStep`: the model's
    /// `do_step` can stop at an event instant.
    pub event_mode: bool,
    /// Co-Simulation `canHandleVariableCommunicationStepSize`: false for a model whose state is
    /// laid out for one step (the line's delay buffer), which refuses a step that changes.
    pub variable_step_size: bool,
}

impl Capabilities {
    /// Model Exchange and Co-Simulation, directional derivatives, FMI 3.0 event mode.
    pub const ALL: Capabilities = Capabilities {
        model_exchange: true,
        co_simulation: true,
        directional_derivatives: true,
        event_mode: true,
        variable_step_size: true,
    };
}

/// `DefaultExperiment`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

/// A display unit: `value_in_display_unit = factor · value + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// A unit definition over the SI base units kg, m, s (exponents), coherent (factor 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub display: &'static [DisplayUnit],
}

/// One item of an enumeration type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Item {
    pub name: &'static str,
    pub value: i64,
    pub description: &'static str,
}

/// An enumeration type (FMI 2.0 `SimpleType` with `Enumeration`, FMI 3.0 `EnumerationType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: &'static str,
    pub items: &'static [Item],
}

/// Everything of `modelDescription.xml` that is not a variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Description {
    pub model_name: &'static str,
    /// `modelIdentifier`: names the shared library inside the `.fmu` (one library serves all
    /// models; `fmu-build` copies it under each identifier).
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub capabilities: Capabilities,
    pub default_experiment: Experiment,
    pub units: &'static [Unit],
    pub enumerations: &'static [EnumerationType],
}

impl Description {
    pub fn unit(&self, name: &str) -> Option<&'static Unit> {
        self.units.iter().find(|u| u.name == name)
    }

    pub fn enumeration(&self, name: &str) -> Option<&'static EnumerationType> {
        self.enumerations.iter().find(|e| e.name == name)
    }
}

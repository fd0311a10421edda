//! The FMUs of the shared library: one model adapter per FMU, each in its own module, holding
//! its variable table, its description and its `FmiModel` implementation; the physics it
//! needs lives in `crate::model` or `crate::hydraulics`. [`ADAPTERS`] is the registry: the one
//! list of FMUs, read by `Instantiate` (which chooses by guid / instantiation token) and by
//! `fmu-build` (one `.fmu` per adapter and FMI version).
//!
//! # Adding an FMU
//!
//! 1. Write `src/components/<name>.rs` (or a folder `<name>/`): a key enum (or reuse
//!    [`si_variables::SiVar`]), the table `VARIABLES: &[Variable<Key>]` made with the row helpers
//!    of [`crate::fmi::variables`] (`parameter`, `calculated_parameter`, `input`, `state`,
//!    `output_state`, `derivative`, `output`, `enumeration`, `with_unit`, …; value references
//!    unique within the table; the SI rows of [`si_variables`] can be taken as they are), a
//!    [`Description`](crate::fmi::description::Description) (a unique `model_identifier`,
//!    capabilities, default experiment, [`units::SI_UNITS`], [`units::MODE`] for a valve's
//!    mode), and a `Clone + Serialize + Deserialize` struct implementing
//!    [`FmiModel`](crate::fmi::model_interface::FmiModel) by calling the physics
//!    (`crate::model`, `crate::hydraulics`), never restating it. Log events with
//!    [`units::event_message`].
//! 2. Add `adapter::<YourModel>()` to [`ADAPTERS`].
//! 3. `cargo run --release -p fmu-build -- --update-model-description` writes the checked-in
//!    `modelDescription/<modelIdentifier>/fmi2|fmi3/modelDescription.xml`; the tests
//!    `fmi_model_description` (every adapter's table, units and types are consistent, the
//!    checked-in files are current, identifiers and tokens unique), `fmi_fuzz` (every adapter
//!    survives random calls without panic or leak) and `fmi_si` (every adapter restores its
//!    serialized FMU state bit for bit) cover it from then on.

pub mod cavitation_rows;
pub mod circuit_ends;
pub mod circuits;
pub mod prescribed_flow;
pub mod pumped_volume;
pub mod relief_valve;
pub mod relief_valve_port;
pub mod relief_valve_si;
pub mod si_variables;
pub mod system;
pub mod system_run;
pub mod tank;
pub mod tlm_line;
pub mod units;

use crate::fmi::registry::{Adapter, adapter};

/// The registry: every FMU of the shared library.
pub const ADAPTERS: &[Adapter] = &[
    adapter::<relief_valve::ValveFmu>(),
    adapter::<relief_valve_si::ValveSiFmu>(),
    adapter::<relief_valve_port::PortFmu<relief_valve_port::PressureDriven>>(),
    adapter::<relief_valve_port::PortFmu<relief_valve_port::Tlm>>(),
    adapter::<tlm_line::LineFmu>(),
    adapter::<tank::TankFmu>(),
    adapter::<pumped_volume::PumpedVolumeFmu>(),
    adapter::<pumped_volume::PumpedVolumeTlmFmu>(),
    adapter::<prescribed_flow::PrescribedFlowFmu>(),
];

/// The adapter of a model identifier.
pub fn by_identifier(identifier: &str) -> Option<&'static Adapter> {
    ADAPTERS.iter().find(|a| a.model_identifier() == identifier)
}

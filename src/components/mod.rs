//! The FMUs of the shared library: one model adapter per FMU, each in its own module, holding
//! its variable table, its description and its `FmiModel` implementation; the physics it
//! needs lives in `crate::model` or `crate::hydraulics`. [`ADAPTERS`] is the registry: the one
//! list of FMUs, read by `Instantiate` (which chooses by guid / instantiation token) and by
//! `fmu-build` (one `.fmu` per adapter and FMI version).
//!
//! # Adding an FMU
//!
//! 1. Write `src/components/<name>.rs` (or a folder `<name>/`): a key enum `Var`, the table
//!    `VARIABLES: &[Variable<Var>]` made with the row helpers of [`crate::fmi::variables`]
//!    (`parameter`, `input`, `state`, `derivative`, `output`, `enumeration`, …; value
//!    references unique within the table), a [`Description`](crate::fmi::description::Description)
//!    (a unique `model_identifier`, capabilities, default experiment, units,
//!    enumeration types), and a `Clone + Serialize + Deserialize` struct implementing
//!    [`FmiModel`](crate::fmi::model_interface::FmiModel) by calling the physics, never restating it.
//! 2. Add `adapter::<YourModel>()` to [`ADAPTERS`].
//! 3. `cargo run --release -p fmu-build -- --update-model-description` writes the checked-in
//!    `modelDescription/<modelIdentifier>/…` files; the tests `fmi_model_description` (every
//!    adapter's table and units are consistent, the checked-in files are current) and
//!    `fmi_fuzz` (every adapter survives random calls) cover it from then on.

pub mod circuit_ends;
pub mod pumped_volume;
pub mod relief_valve;
pub mod relief_valve_port;
pub mod relief_valve_si;
pub mod si_variables;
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
];

/// The adapter of a model identifier.
pub fn by_identifier(identifier: &str) -> Option<&'static Adapter> {
    ADAPTERS.iter().find(|a| a.model_identifier() == identifier)
}

//! The FMI layer: the valve as a Functional Mock-up Unit, FMI 2.0 and FMI 3.0 (Model Exchange and
//! Co-Simulation; FMI 3.0 CS with event mode and early return), from one shared library.
//!
//! - [`variables`]: the one table of variables (value references, causality, start values);
//! - [`model_description`]: `modelDescription.xml` generated from it, and the guid;
//! - [`model_interface`]: the contract the FMI layer needs from a model; [`valve`] implements it;
//! - [`state_machine`]: the allowed-state table per function;
//! - [`instance`]: the generic instance (life cycle, logging, FMU state, ME calls, CS driver);
//! - [`fmu_state`]: the versioned, checked serialization of FMU states;
//! - [`abi`]: what the adapters share (component, panic wrapper, pointer checks);
//! - [`fmi2`]: the 44 `extern "C"` functions of `fmi2Functions.h`;
//! - [`fmi3`]: the 75 `extern "C"` functions of `fmi3Functions.h`.
//!
//! The physics is reached only through `crate::model` and `crate::sim`: this layer computes none.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::todo,
    clippy::unimplemented
)]

pub mod abi;
pub mod fmi2;
pub mod fmi3;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod model_description;
pub mod model_interface;
pub mod state_machine;
pub mod valve;
pub mod variables;

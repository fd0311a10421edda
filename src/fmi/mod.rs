//! The FMI 2.0 layer: the valve as a Functional Mock-up Unit (Model Exchange and Co-Simulation).
//!
//! - [`variables`]: the one table of variables (value references, causality, start values);
//! - [`model_description`]: `modelDescription.xml` generated from it, and the guid;
//! - [`model_interface`]: the contract the FMI layer needs from a model; [`valve`] implements it;
//! - [`state_machine`]: the allowed-state table per function;
//! - [`instance`]: the generic instance (life cycle, logging, FMU state, ME calls, CS driver);
//! - [`fmu_state`]: the versioned, checked serialization of FMU states;
//! - [`fmi2`]: the 44 `extern "C"` functions of `fmi2Functions.h`.
//!
//! The physics is reached only through `crate::model` and `crate::sim`: this layer computes none.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::todo,
    clippy::unimplemented
)]

pub mod fmi2;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod model_description;
pub mod model_interface;
pub mod state_machine;
pub mod valve;
pub mod variables;

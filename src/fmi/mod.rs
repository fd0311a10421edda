//! The FMI layer: Functional Mock-up Units, FMI 2.0 and FMI 3.0 (Model Exchange and
//! Co-Simulation; FMI 3.0 CS with event mode and early return), every registered model from one
//! shared library.
//!
//! - [`variables`]: the shape of a model's one table of variables (value references,
//!   causality, start values, units);
//! - [`description`]: the rest of a model's description (names, capabilities, units, types);
//! - [`model_description`]: `modelDescription.xml` generated from both, and the guid;
//! - [`model_interface`]: the contract the FMI layer needs from a model; the adapters in
//!   `crate::components` implement it;
//! - [`registry`]: the entry of one model in the registry `crate::components::ADAPTERS`;
//! - [`component`]: the type-erased instance behind a C pointer;
//! - [`state_machine`]: the allowed-state table per function;
//! - [`instance`]: the generic instance (life cycle, logging, FMU state, ME calls, CS driver);
//! - [`fmu_state`]: the versioned, checked serialization of FMU states;
//! - [`abi`]: what the adapters share (component, panic wrapper, pointer checks);
//! - [`fmi2`]: the 44 `extern "C"` functions of `fmi2Functions.h`;
//! - [`fmi3`]: the 75 `extern "C"` functions of `fmi3Functions.h`.
//!
//! This layer computes no physics and names no model: it knows a model only through
//! [`model_interface::FmiModel`] and the registry's list.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::todo,
    clippy::unimplemented
)]

pub mod abi;
pub mod component;
pub mod description;
pub mod fmi2;
pub mod fmi3;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod model_description;
pub mod model_interface;
pub mod native;
pub mod registry;
pub mod state_machine;
pub mod variables;

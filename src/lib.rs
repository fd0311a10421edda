//! relief-valve: a hybrid (impacting, chattering) pressure-relief-valve model with the
//! Nordmark–Piiroinen chatter bypass, a native hybrid simulator, and an FMI C ABI.
//!
//! Layers, each knowing only the one below it:
//! - [`model`]: the valve's physics (spec §1–4), pure functions;
//! - [`solver`]: embedded Runge–Kutta steppers with dense output, knowing nothing of valves;
//! - [`sim`]: the hybrid event loop (flight, stick, impacts, release, bypass), generic over
//!   [`sim::HybridModel`];
//! - [`fmi`]: the FMI 2.0 FMU (C ABI, variable table, model description), over `model` and `sim`.

pub mod analysis;
pub mod fmi;
pub mod model;
pub mod sim;
pub mod solver;

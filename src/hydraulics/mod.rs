//! The valve in physical units and in a hydraulic circuit (`../shared/docs/hydraulics.md`):
//! the components a circuit is built from, each in the file named after it.
//!
//! - [`line`]: the lossless transmission line (TLM, §4) and the port contract of its ends;
//! - [`tank`]: a constant-pressure reservoir as a line end;
//! - [`volume`]: a pump-fed compliant volume, as a line end or with a flow port;
//! - [`stability`]: the linearised valve + line and the quarter-wave instability (§5);
//! - [`circuit`]: the components coupled in one process with a co-simulation master's exchange.

pub mod circuit;
pub mod line;
pub mod stability;
pub mod tank;
pub mod volume;

//! The valve in physical units (`hydraulics.md`): the SI parameter set and its validation
//! ([`si_params`]), the exact scaling onto `model.md` ([`scaling`]), and the port forms for
//! circuits, pressure-driven and TLM ([`ports`]). The SI volume + valve runs as
//! `crate::model::ReliefValve` in scaled variables; the port forms are hybrid models on the same
//! simulator, bypass included. No equation of `crate::model` is written again here.
//!
//! The circuit around it (§4–5), each component in the file named after it: the lossless
//! transmission line and the port contract of its ends ([`line`]), a tank ([`tank`]), a pump-fed
//! volume as a line end or with a flow port ([`volume`]), the linearised valve + line and the
//! quarter-wave instability ([`stability`]), and the components coupled in one process with a
//! co-simulation master's exchange ([`circuit`]).
//!
//! The parameter files in SI: the valve's ([`valve_file`]) and the pipe's ([`pipe_file`]).

pub mod cavitation;
pub mod circuit;
pub mod flow_source;
pub mod friction;
pub mod laminar_line;
pub mod line;
pub mod moc_line;
pub mod pipe;
pub mod pipe_file;
pub mod pipe_impedance;
pub mod ports;
pub mod scaling;
pub mod si_params;
pub mod stability;
pub mod tank;
pub mod valve_file;
pub mod volume;

pub use ports::{Inlet, PortValve, VENTED, VentingValve, tlm_pressure};
pub use scaling::{
    Groups, Physical, Scales, ScalingError, from_dimensionless, groups, to_dimensionless,
};
pub use si_params::{PoppetValve, SiError, VolumeValve};

//! The valve in physical units (`hydraulics.md`): the SI parameter set and its validation
//! ([`si_params`]), the exact scaling onto `model.md` ([`scaling`]), and the port forms for
//! circuits, pressure-driven and TLM ([`ports`]). The SI volume + valve runs as
//! `crate::model::ReliefValve` in scaled variables; the port forms are hybrid models on the same
//! simulator, bypass included. No equation of `crate::model` is written again here.

pub mod ports;
pub mod scaling;
pub mod si_params;

pub use ports::{Inlet, PortValve, tlm_pressure};
pub use scaling::{
    Groups, Physical, Scales, ScalingError, from_dimensionless, groups, to_dimensionless,
};
pub use si_params::{PoppetValve, SiError, VolumeValve};

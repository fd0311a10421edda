//! A model driven in-process through its contract, whatever its type: the object-safe face of
//! [`FmiModel`] a native co-simulation master needs (set, get, initialize, step), with variables
//! addressed by their row in the model's table. No FMI state machine, no C ABI: the calls a
//! master makes through them reach the model unchanged, so a native run and an engine running
//! the FMUs compute the same numbers.

use std::any::Any;

use super::model_interface::{FmiModel, Kind, ModelError};
use super::variables::VarType;

/// One model instance, its variables by index into its table (`Adapter::rows`).
pub trait NativeModel: Send {
    fn get_real(&self, row: usize) -> Result<f64, ModelError>;
    /// Integers and enumerations (by item value), as FMI 2.0 reads both.
    fn get_integer(&self, row: usize) -> Result<i32, ModelError>;
    fn set_real(&mut self, row: usize, value: f64) -> Result<(), ModelError>;
    fn set_integer(&mut self, row: usize, value: i32) -> Result<(), ModelError>;
    fn initialize(&mut self, time: f64) -> Result<(), ModelError>;
    fn do_step(&mut self, from: f64, to: f64) -> Result<(), ModelError>;
    /// The model itself, for a caller that knows its type.
    fn as_any(&self) -> &dyn Any;
}

struct Native<M>(M);

impl<M: FmiModel> Native<M> {
    fn key(row: usize, ty: &[VarType]) -> Result<M::Key, ModelError> {
        match M::variables().get(row) {
            Some(v) if ty.contains(&v.ty) => Ok(v.key),
            Some(v) => Err(ModelError(format!(
                "{} is not a {} variable",
                v.name,
                ty[0].name()
            ))),
            None => Err(ModelError(format!(
                "{} has no variable number {row}",
                M::description().model_identifier
            ))),
        }
    }
}

const REAL: &[VarType] = &[VarType::Real];
const INTEGER: &[VarType] = &[VarType::Integer, VarType::Enumeration];

impl<M: FmiModel> NativeModel for Native<M> {
    fn get_real(&self, row: usize) -> Result<f64, ModelError> {
        self.0.get_real(Self::key(row, REAL)?)
    }

    fn get_integer(&self, row: usize) -> Result<i32, ModelError> {
        self.0.get_integer(Self::key(row, INTEGER)?)
    }

    fn set_real(&mut self, row: usize, value: f64) -> Result<(), ModelError> {
        self.0.set_real(Self::key(row, REAL)?, value)
    }

    fn set_integer(&mut self, row: usize, value: i32) -> Result<(), ModelError> {
        self.0.set_integer(Self::key(row, INTEGER)?, value)
    }

    fn initialize(&mut self, time: f64) -> Result<(), ModelError> {
        self.0.initialize(time)
    }

    fn do_step(&mut self, from: f64, to: f64) -> Result<(), ModelError> {
        self.0.do_step(from, to, false).map(|_| ())
    }

    fn as_any(&self) -> &dyn Any {
        &self.0
    }
}

/// A Co-Simulation instance of `M` at its start values.
pub fn instantiate<M: FmiModel>() -> Box<dyn NativeModel> {
    Box::new(Native(M::new(Kind::CoSimulation)))
}

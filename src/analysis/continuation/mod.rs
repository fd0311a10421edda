//! Numerical continuation of the valve's periodic orbits on the Poincaré section `y3 = c`
//! (falling), with their stability (thesis ch. 3, the `bounce` toolbox):
//! - [`variational`]: the valve with its variational equations and saltation matrices, run by
//!   the simulator itself;
//! - [`section_map`]: the Poincaré map `P^k` and its exact Jacobian;
//! - [`floquet`]: multipliers and the test functions of the bifurcations;
//! - [`shooting`]: Newton on `P^k(x) = x`, started from the forward attractor;
//! - [`branch`]: pseudo-arclength continuation with step control, special points located on the
//!   branch, and the switch onto the doubled orbit at a period doubling;
//! - [`two_param`]: the border and the first period doubling followed in a second parameter;
//! - [`itinerary`]: the map restricted to a fixed impact itinerary, smooth across a grazing;
//! - [`grazing`]: continuation across grazings, the itinerary switched at each.

pub mod branch;
pub mod floquet;
pub mod grazing;
pub mod itinerary;
pub mod section_map;
pub mod shooting;
pub mod two_param;
pub mod variational;

use crate::analysis::poincare::AnalysisError;

/// Why a shooting or continuation step failed; every failure is named, never silent.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContinuationError {
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    #[error(
        "Newton did not converge at parameter {value} from ({}, {}): residual {residual:e} after {iterations} iterations",
        x[0], x[1]
    )]
    NewtonFailed {
        value: f64,
        x: [f64; 2],
        iterations: usize,
        residual: f64,
    },
    #[error("singular Newton matrix at parameter {value}, ({}, {}): a multiplier is 1", x[0], x[1])]
    Singular { value: f64, x: [f64; 2] },
    #[error(
        "no periodic attractor at parameter {value}: no period up to {max_period} to {tolerance:e} (chaotic or slow transient); give --period and a start point"
    )]
    NoPeriodicAttractor {
        value: f64,
        max_period: usize,
        tolerance: f64,
    },
    #[error("no fixed point near parameter {value} (residual {residual:e}): {detail}")]
    Discontinuous {
        value: f64,
        residual: f64,
        detail: String,
    },
    #[error("{0}")]
    Invalid(String),
}

impl From<crate::model::DomainError> for ContinuationError {
    fn from(e: crate::model::DomainError) -> Self {
        ContinuationError::Analysis(AnalysisError::Domain(e))
    }
}

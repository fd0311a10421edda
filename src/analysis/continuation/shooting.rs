//! Shooting on the Poincaré map: Newton on `P^k(x) − x = 0` with the exact Jacobian, and the
//! start of a continuation from the forward simulation's attractor.

use nalgebra::{Matrix2, Vector2};

use super::ContinuationError;
use super::section_map::{MapSetup, MapValue};
use crate::analysis::poincare::{ReturnOptions, detect_period};

/// When a Newton iteration has converged, and how long it may try.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NewtonOptions {
    /// `‖P^k(x) − x‖∞` (and the arclength condition) below this.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-11,
            max_iterations: 10,
        }
    }
}

/// A periodic orbit: its section point and the map's value there.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedPoint {
    pub x: Vector2<f64>,
    pub map: MapValue,
    pub iterations: usize,
    pub residual: f64,
}

/// Newton on `P^k(x) − x` from `x0`.
pub fn fixed_point(
    setup: &MapSetup,
    x0: Vector2<f64>,
    newton: &NewtonOptions,
) -> Result<FixedPoint, ContinuationError> {
    let mut x = x0;
    let mut residual = f64::INFINITY;
    for iterations in 0..=newton.max_iterations {
        let map = setup.eval(&x)?;
        let f = map.point - x;
        residual = f.amax();
        if residual < newton.tolerance {
            return Ok(FixedPoint {
                x,
                map,
                iterations,
                residual,
            });
        }
        let a = map.jac_x - Matrix2::identity();
        let Some(inv) = a.try_inverse() else {
            return Err(ContinuationError::Singular {
                value: setup.value(),
                x: [x[0], x[1]],
            });
        };
        x -= inv * f;
    }
    Err(ContinuationError::NewtonFailed {
        value: setup.value(),
        x: [x[0], x[1]],
        iterations: newton.max_iterations,
        residual,
    })
}

/// The forward simulation's attractor at the setup's parameters: `transient` returns from
/// release, then the smallest period (to `tolerance`, at most `max_period`) of the next
/// `samples`. Its first point and period start the shooting.
pub fn attractor(
    setup: &MapSetup,
    transient: usize,
    samples: usize,
    tolerance: f64,
    max_period: usize,
) -> Result<(Vector2<f64>, usize), ContinuationError> {
    let returns = ReturnOptions {
        transient,
        samples,
        max_return_time: setup.max_return_time,
    };
    let points = setup.release_points(&returns)?;
    let first = points
        .first()
        .ok_or_else(|| ContinuationError::Invalid("no section points kept".into()))?;
    let period = detect_period(&points, tolerance, max_period).ok_or(
        ContinuationError::NoPeriodicAttractor {
            value: setup.value(),
            max_period,
            tolerance,
        },
    )?;
    Ok((Vector2::new(first.lift, first.velocity), period))
}

//! The Poincaré map on the section `y3 = c` (falling, as `valve poincare`) and its exact
//! Jacobian: from `(y1, y2, c)` the linearised valve is run through `k` further falling
//! crossings, and the sensitivity at the last one is projected onto the section (the return time
//! varies with the start: `∂T = −e3ᵀM / f3`, `M_section = M + f·∂T`).
//!
//! A real valve's shape (hydraulics.md §6) is carried along: an orbit that hits the stop
//! counts those impacts in its itinerary (`impacts` counts both surfaces, `stop_impacts` the
//! stop's), so a stop contact appearing or disappearing is a change of the impacts per return
//! like a seat grazing.

use nalgebra::{Matrix2, RowVector3, Vector2};
use serde::Serialize;

use super::variational::{Extended, LinearisedValve, Sensitivity, split, start};
use crate::analysis::bifurcation::Param;
use crate::analysis::poincare::{AnalysisError, with_section};
use crate::analysis::poincare::{ReturnOptions, SectionPoint, section_returns};
use crate::model::hybrid_model::Side;
use crate::model::{PRESSURE, ReliefValve, State, VELOCITY, ValveParams, ValveShape};
use crate::sim::{Event, EventKind, HybridModel, Mode, Observer, SimOptions, Simulator};

/// What the map is and how it is computed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapSetup {
    /// The parameter set (the continuation parameter's value included).
    pub params: ValveParams,
    /// A real valve's shape (`None`: the thesis valve).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<ValveShape>,
    /// The parameter whose derivative is carried.
    pub param: Param,
    /// The section `pressure = section`, falling.
    pub section: f64,
    /// The number of returns composed: the map is `P^returns`.
    pub returns: usize,
    /// Give up when a return takes longer than this.
    pub max_return_time: f64,
    pub sim: SimOptions,
}

/// One evaluation of `P^k` at a section point, with its derivatives and what the orbit did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapValue {
    /// `P^k(x)`: lift and velocity at the k-th crossing.
    pub point: Vector2<f64>,
    /// `∂P^k/∂x`.
    pub jac_x: Matrix2<f64>,
    /// `∂P^k/∂p`.
    pub jac_p: Vector2<f64>,
    /// The time of the k returns, and its gradient in `(x1, x2, p)`.
    pub time: f64,
    pub time_gradient: RowVector3<f64>,
    /// Ordinary impacts in each return, at the seat and the stop.
    pub impacts: Vec<u64>,
    /// Of those, the impacts at the stop in each return.
    pub stop_impacts: Vec<u64>,
    /// Chatter sequences that completed (bypass or settle) in all k returns.
    pub complete_chatters: u64,
    /// The shortest time spent in stick over the returns that stuck (NaN if none stuck).
    pub min_stick_time: f64,
    /// The slowest ordinary impact (its incoming speed): a grazing impact has speed → 0.
    pub min_impact_speed: f64,
    /// The slowest impact at the stop (infinite without one): → 0 at a grazing of the stop.
    pub min_stop_impact_speed: f64,
}

#[derive(Default)]
struct ReturnRecorder {
    /// Returns wanted: events after the last one (the run goes on to the end of its slice) are
    /// not part of the map.
    wanted: usize,
    impacts: Vec<u64>,
    current: u64,
    stop_impacts: Vec<u64>,
    current_stop: u64,
    chatters: u64,
    chatter_end: Option<f64>,
    min_stick_time: Option<f64>,
    min_speed: Option<f64>,
    min_stop_speed: Option<f64>,
    crossings: Vec<(f64, Extended)>,
}

impl Observer<{ super::variational::DIM }> for ReturnRecorder {
    fn on_event(&mut self, event: &Event<{ super::variational::DIM }>) {
        if self.crossings.len() >= self.wanted {
            return;
        }
        match event.kind {
            EventKind::Impact => {
                self.current += 1;
                self.current_stop += u64::from(event.side == Side::Upper);
                let speed = event.before[VELOCITY].abs();
                self.min_speed = Some(self.min_speed.map_or(speed, |m| m.min(speed)));
                if event.side == Side::Upper {
                    self.min_stop_speed = Some(self.min_stop_speed.map_or(speed, |m| m.min(speed)));
                }
            }
            EventKind::Bypass | EventKind::Settle => {
                self.chatters += 1;
                self.chatter_end = Some(event.chatter_end.map_or(event.time, |c| c.time));
            }
            EventKind::Release => {
                if let Some(end) = self.chatter_end.take() {
                    let stick = event.time - end;
                    self.min_stick_time = Some(self.min_stick_time.map_or(stick, |m| m.min(stick)));
                }
            }
        }
    }

    fn on_section(&mut self, time: f64, s: &Extended, _mode: Mode) {
        if self.crossings.len() >= self.wanted {
            return;
        }
        self.crossings.push((time, *s));
        self.impacts.push(self.current);
        self.current = 0;
        self.stop_impacts.push(self.current_stop);
        self.current_stop = 0;
    }
}

impl MapSetup {
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.params.validate()?;
        if let Some(shape) = &self.shape {
            shape.validate()?;
        }
        if self.returns == 0 {
            return Err(AnalysisError::Invalid(
                "the number of returns must be at least 1".into(),
            ));
        }
        if !self.section.is_finite() {
            return Err(AnalysisError::Invalid(format!(
                "section {} must be finite",
                self.section
            )));
        }
        if !(self.max_return_time.is_finite() && self.max_return_time > 0.0) {
            return Err(AnalysisError::Invalid(format!(
                "max return time {} must be positive and finite",
                self.max_return_time
            )));
        }
        Ok(())
    }

    /// The same map at another value of the carried parameter.
    pub fn at(&self, value: f64) -> MapSetup {
        MapSetup {
            params: self.param.set(&self.params, value),
            ..*self
        }
    }

    pub fn value(&self) -> f64 {
        self.param.get(&self.params)
    }

    /// The valve of the setup, with its shape.
    pub fn valve(&self) -> Result<ReliefValve, AnalysisError> {
        let shape = self.shape.unwrap_or(ValveShape::THESIS);
        Ok(ReliefValve::with_shape(self.params, shape)?)
    }

    /// The linearised valve of the setup, with its shape.
    pub fn linearised(&self) -> Result<LinearisedValve, AnalysisError> {
        Ok(LinearisedValve::with_shape(
            self.params,
            self.shape,
            self.param,
        )?)
    }

    /// The kept crossings of the section from release (as `analysis::poincare::poincare`,
    /// with the setup's shape).
    pub fn release_points(
        &self,
        returns: &ReturnOptions,
    ) -> Result<Vec<SectionPoint>, AnalysisError> {
        let start = State::<3>::from(self.params.release_state());
        let mut sim = Simulator::new(
            self.valve()?,
            0.0,
            start,
            with_section(&self.sim, self.section),
        )?;
        section_returns(&mut sim, returns)
    }

    /// `P^k(x)` and its derivatives.
    pub fn eval(&self, x: &Vector2<f64>) -> Result<MapValue, AnalysisError> {
        self.validate()?;
        if !(x[0].is_finite() && x[1].is_finite()) {
            return Err(AnalysisError::Invalid(format!(
                "section point ({}, {}) is not finite",
                x[0], x[1]
            )));
        }
        let model = self.linearised()?;
        let y0 = State::<3>::new(x[0], x[1], self.section);
        let options = with_section(&self.sim, self.section);
        let mut sim = Simulator::new(model, 0.0, start(&y0), options)?;
        let mut rec = ReturnRecorder {
            wanted: self.returns,
            ..ReturnRecorder::default()
        };
        // Short slices stop the run soon after the last crossing.
        const SLICE: f64 = 0.25;
        let mut last = 0.0;
        while rec.crossings.len() < self.returns {
            if sim.time() - last > self.max_return_time {
                return Err(AnalysisError::NoReturn {
                    time: last,
                    max_time: self.max_return_time,
                });
            }
            let seen = rec.crossings.len();
            sim.advance_to(sim.time() + SLICE, &mut rec)?;
            if rec.crossings.len() > seen {
                last = rec.crossings[rec.crossings.len() - 1].0;
            }
        }
        let (time, s) = rec.crossings[self.returns - 1];
        let (y, m) = split(&s);
        let (point, jac_x, jac_p, time_gradient) = project(&model, &y, &m);
        Ok(MapValue {
            point,
            jac_x,
            jac_p,
            time,
            time_gradient,
            impacts: rec.impacts,
            stop_impacts: rec.stop_impacts,
            complete_chatters: rec.chatters,
            min_stick_time: rec.min_stick_time.unwrap_or(f64::NAN),
            min_impact_speed: rec.min_speed.unwrap_or(f64::INFINITY),
            min_stop_impact_speed: rec.min_stop_speed.unwrap_or(f64::INFINITY),
        })
    }
}

/// Projects the sensitivity at a falling crossing onto the section: the start varies in
/// `(y1, y2)` only (columns 0, 1 and the parameter's 3), the end is taken on the section.
fn project(
    model: &LinearisedValve,
    y: &State<3>,
    m: &Sensitivity,
) -> (Vector2<f64>, Matrix2<f64>, Vector2<f64>, RowVector3<f64>) {
    let f = model.valve.flight_field(y);
    let dt = m.row(PRESSURE) * (-1.0 / f[PRESSURE]);
    let ms = m + f * dt;
    let jac_x = Matrix2::new(ms[(0, 0)], ms[(0, 1)], ms[(1, 0)], ms[(1, 1)]);
    let jac_p = Vector2::new(ms[(0, 3)], ms[(1, 3)]);
    (
        Vector2::new(y[0], y[1]),
        jac_x,
        jac_p,
        RowVector3::new(dt[0], dt[1], dt[3]),
    )
}

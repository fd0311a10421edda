//! The complete-chatter periodic orbit (spec §7): start at release `(0, 0, δ)`, run to the next
//! release. A trajectory that ends in complete chatter and stick returns to release, so it is
//! periodic by construction.

use serde::Serialize;

use crate::model::{LIFT, PRESSURE, ReliefValve, State, ValveParams};
use crate::sim::{Event, EventKind, Mode, Observer, SimError, SimOptions, Simulator};

/// What kind of return the orbit made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OrbitKind {
    /// Complete chatter, stick, and release again.
    CompleteChatter,
    /// No return to stick within the time bound.
    NoCompleteChatter,
}

/// Measurements of one orbit from release to the next release (times relative to the start).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitSummary {
    pub kind: OrbitKind,
    /// Release to release; for `NoCompleteChatter` the time simulated.
    pub period: f64,
    /// Time resting on the seat: from the end of chatter to the release.
    pub stick_time: f64,
    /// Impacts before the chatter ended (by the bypass or by settling).
    pub impacts: u64,
    /// When the bypass was applied (NaN if it was not).
    pub bypass_time: f64,
    /// When the chatter ended: the bypass's `t + Δt*`, or the settling impact.
    pub chatter_end_time: f64,
    pub max_lift: f64,
    pub pressure_min: f64,
    pub pressure_max: f64,
}

/// Time resolution of the lift and pressure extrema.
const SAMPLE_INTERVAL: f64 = 1e-4;

#[derive(Default)]
struct OrbitRecorder {
    impacts: u64,
    chatter: Option<Event<3>>,
    release: Option<f64>,
    max_lift: f64,
    pressure_min: f64,
    pressure_max: f64,
}

impl OrbitRecorder {
    fn extend(&mut self, y: &State<3>) {
        self.max_lift = self.max_lift.max(y[LIFT]);
        self.pressure_min = self.pressure_min.min(y[PRESSURE]);
        self.pressure_max = self.pressure_max.max(y[PRESSURE]);
    }
}

impl Observer<3> for OrbitRecorder {
    fn on_event(&mut self, event: &Event<3>) {
        if self.release.is_some() {
            return;
        }
        self.extend(&event.before);
        match event.kind {
            EventKind::Impact if self.chatter.is_none() => self.impacts += 1,
            EventKind::Bypass | EventKind::Settle => self.chatter = Some(*event),
            EventKind::Release if self.chatter.is_some() => self.release = Some(event.time),
            _ => {}
        }
    }

    fn on_sample(&mut self, _time: f64, state: &State<3>, _mode: Mode) {
        if self.release.is_none() {
            self.extend(state);
        }
    }
}

/// Runs one orbit from release, giving up after `max_time`.
pub fn measure_orbit(
    params: &ValveParams,
    options: &SimOptions,
    max_time: f64,
) -> Result<OrbitSummary, SimError> {
    let valve =
        ReliefValve::new(*params).map_err(|source| SimError::Domain { time: 0.0, source })?;
    let start = State::<3>::from(params.release_state());
    let mut sim = Simulator::new(valve, 0.0, start, *options)?;
    let mut rec = OrbitRecorder {
        pressure_min: start[PRESSURE],
        pressure_max: start[PRESSURE],
        ..Default::default()
    };
    // Advance in slices so the run stops soon after the return.
    let slice = 0.5;
    while rec.release.is_none() && sim.time() < max_time {
        let target = (sim.time() + slice).min(max_time);
        sim.advance_sampled(target, SAMPLE_INTERVAL, &mut rec)?;
    }
    let chatter = rec.chatter;
    let (kind, period) = match rec.release {
        Some(t) => (OrbitKind::CompleteChatter, t),
        None => (OrbitKind::NoCompleteChatter, sim.time()),
    };
    let chatter_end_time = chatter.map_or(f64::NAN, |e| e.chatter_end.map_or(e.time, |c| c.time));
    let bypass_time = chatter
        .filter(|e| e.kind == EventKind::Bypass)
        .map_or(f64::NAN, |e| e.time);
    let stick_time = match kind {
        OrbitKind::CompleteChatter => period - chatter_end_time,
        OrbitKind::NoCompleteChatter => 0.0,
    };
    Ok(OrbitSummary {
        kind,
        period,
        stick_time,
        impacts: rec.impacts,
        bypass_time,
        chatter_end_time,
        max_lift: rec.max_lift,
        pressure_min: rec.pressure_min,
        pressure_max: rec.pressure_max,
    })
}

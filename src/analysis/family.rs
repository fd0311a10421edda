//! The family of complete-chatter periodic orbits started at release (thesis ch. 3, spec §7):
//! per parameter value, one oscillation from release `(0, 0, δ)`. It either ends in complete
//! chatter, stick and the next release (a periodic orbit by construction), or it does not, which
//! is seen when the pressure falls through the section a second time without a release.

use rayon::prelude::*;
use serde::Serialize;

use super::poincare::{AnalysisError, release_simulator};
use crate::model::{LIFT, PRESSURE, State, VELOCITY, ValveParams};
use crate::sim::{Event, EventKind, Mode, Observer, SimOptions};

/// One oscillation from release.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FirstReturn {
    /// The parameter set's pump flow (for the family's table).
    pub q: f64,
    /// Whether the oscillation ended in complete chatter and stick, and so returned to release.
    pub complete_chatter: bool,
    /// Release to release when `complete_chatter`; otherwise the time between the first two
    /// falling crossings of the section (the length of the oscillation).
    pub period: f64,
    /// Time resting on the seat before the next release (0 without complete chatter).
    pub stick_time: f64,
    /// Ordinary impacts in the oscillation (before the chatter ended, or before the second
    /// crossing of the section).
    pub impacts: u64,
    pub max_lift: f64,
    pub pressure_min: f64,
    pub pressure_max: f64,
    /// The first falling crossing of the section after release: time, lift, velocity.
    pub section_time: f64,
    pub section_lift: f64,
    pub section_velocity: f64,
}

#[derive(Default)]
struct FirstReturnRecorder {
    impacts: u64,
    chatter_end: Option<f64>,
    release: Option<f64>,
    crossings: Vec<(f64, State<3>)>,
    max_lift: f64,
    pressure_min: f64,
    pressure_max: f64,
}

impl FirstReturnRecorder {
    fn done(&self) -> bool {
        self.release.is_some() || self.crossings.len() >= 2
    }

    fn extend(&mut self, y: &State<3>) {
        self.max_lift = self.max_lift.max(y[LIFT]);
        self.pressure_min = self.pressure_min.min(y[PRESSURE]);
        self.pressure_max = self.pressure_max.max(y[PRESSURE]);
    }
}

impl Observer<3> for FirstReturnRecorder {
    fn on_event(&mut self, event: &Event<3>) {
        if self.done() {
            return;
        }
        self.extend(&event.before);
        match event.kind {
            EventKind::Impact if self.chatter_end.is_none() => self.impacts += 1,
            EventKind::Bypass | EventKind::Settle => {
                self.chatter_end = Some(event.chatter_end.map_or(event.time, |c| c.time));
            }
            EventKind::Release if self.chatter_end.is_some() => self.release = Some(event.time),
            _ => {}
        }
    }

    fn on_sample(&mut self, _t: f64, y: &State<3>, _mode: Mode) {
        if !self.done() {
            self.extend(y);
        }
    }

    fn on_section(&mut self, t: f64, y: &State<3>, _mode: Mode) {
        if !self.done() {
            self.crossings.push((t, *y));
        }
    }
}

/// Time resolution of the extrema of lift and pressure.
const SAMPLE_INTERVAL: f64 = 1e-4;

/// One oscillation from release at `params`, with the section `pressure = section` (falling).
pub fn first_return(
    params: &ValveParams,
    options: &SimOptions,
    section: f64,
    max_time: f64,
) -> Result<FirstReturn, AnalysisError> {
    let mut sim = release_simulator(params, options, section)?;
    let mut rec = FirstReturnRecorder {
        pressure_min: params.delta,
        pressure_max: params.delta,
        ..Default::default()
    };
    while !rec.done() {
        if sim.time() >= max_time {
            return Err(AnalysisError::NoReturn {
                time: 0.0,
                max_time,
            });
        }
        let target = (sim.time() + 0.25).min(max_time);
        sim.advance_sampled(target, SAMPLE_INTERVAL, &mut rec)?;
    }
    let first = rec.crossings.first().copied();
    let (complete, period, stick) = match (rec.release, rec.chatter_end) {
        (Some(t), Some(end)) => (true, t, t - end),
        _ => (false, rec.crossings[1].0 - rec.crossings[0].0, 0.0),
    };
    Ok(FirstReturn {
        q: params.q,
        complete_chatter: complete,
        period,
        stick_time: stick,
        impacts: rec.impacts,
        max_lift: rec.max_lift,
        pressure_min: rec.pressure_min,
        pressure_max: rec.pressure_max,
        section_time: first.map_or(f64::NAN, |c| c.0),
        section_lift: first.map_or(f64::NAN, |c| c.1[LIFT]),
        section_velocity: first.map_or(f64::NAN, |c| c.1[VELOCITY]),
    })
}

/// `n` evenly spaced values from `from` to `to` inclusive (computed by multiplication).
pub fn linspace(from: f64, to: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![from],
        _ => (0..n)
            .map(|i| from + (to - from) * (i as f64 / (n - 1) as f64))
            .collect(),
    }
}

/// The family over the pump flows `qs` (the other parameters from `base`), in parallel; the
/// result is in the order of `qs`.
pub fn family(
    base: &ValveParams,
    options: &SimOptions,
    qs: &[f64],
    section: f64,
    max_time: f64,
) -> Vec<Result<FirstReturn, AnalysisError>> {
    qs.par_iter()
        .map(|&q| first_return(&ValveParams { q, ..*base }, options, section, max_time))
        .collect()
}

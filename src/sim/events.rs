//! What happens at an event: the discrete transitions of the hybrid system, shared by the
//! native event loop and the FMI Model Exchange event update.

use serde::{Deserialize, Serialize};

use super::HybridModel;
use crate::model::{LIFT, State, VELOCITY, bypass::BypassVerdict};

/// The continuous mode of the plug.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Off the seat (or leaving it).
    Flight,
    /// Resting on the seat after complete chatter.
    Stick,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Flight => "flight",
            Mode::Stick => "stick",
        }
    }
}

/// The kinds of discrete event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EventKind {
    /// An ordinary impact: the velocity reversed with restitution.
    Impact,
    /// The chatter bypass: the tail of a chatter sequence jumped over, entering stick.
    Bypass,
    /// With the bypass disabled (or refused), an impact slower than the settle speed while the
    /// plug is pushed onto the seat: the chatter is taken as complete, entering stick.
    Settle,
    /// The plug leaves the seat.
    Release,
}

impl EventKind {
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Impact => "impact",
            EventKind::Bypass => "bypass",
            EventKind::Settle => "settle",
            EventKind::Release => "release",
        }
    }
}

/// The end of a chatter sequence predicted by the bypass map: time `t + Δt*` and state `Q(y)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChatterEnd<const N: usize> {
    pub time: f64,
    pub state: State<N>,
}

/// One discrete event, with the state just before and just after it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Event<const N: usize> {
    pub time: f64,
    pub kind: EventKind,
    pub before: State<N>,
    pub after: State<N>,
    /// For a bypass: where the skipped chatter ends. The simulator enters stick at `time` with
    /// `after`, which is the same trajectory to the order of the map (spec §4), since the stick
    /// field carries `after` onto `state` at `time + Δt*`.
    pub chatter_end: Option<ChatterEnd<N>>,
}

/// How impacts are resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpactPolicy {
    /// Apply the chatter bypass where spec §4 allows it.
    pub bypass: bool,
    /// An impact slower than this, with the plug pushed onto the seat, ends the chatter (Settle).
    /// This is the guarantee that a simulator never stalls on ever-smaller flights, also with the
    /// bypass off; with the bypass on it only acts where the bypass tests keep failing.
    pub settle_speed: f64,
}

impl Default for ImpactPolicy {
    fn default() -> Self {
        Self {
            bypass: true,
            settle_speed: 1e-12,
        }
    }
}

/// The outcome of an impact: the event, and the mode that follows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition<const N: usize> {
    pub event: Event<N>,
    pub mode: Mode,
}

/// Resolves an impact at the pre-impact state `y` (on the seat, moving towards it).
pub fn resolve_impact<M: HybridModel<N>, const N: usize>(
    model: &M,
    policy: &ImpactPolicy,
    time: f64,
    y: &State<N>,
) -> Transition<N> {
    let mut before = *y;
    before[LIFT] = 0.0;
    // A grazing contact located a rounding error past the lowest point: nothing to reverse.
    before[VELOCITY] = before[VELOCITY].min(0.0);
    let event = |kind, after, chatter_end| Event {
        time,
        kind,
        before,
        after,
        chatter_end,
    };
    if policy.bypass {
        if let BypassVerdict::Apply(b) = model.bypass(&before) {
            let end = ChatterEnd {
                time: time + b.chatter_time,
                state: b.end_state,
            };
            let after = model.stick_state(&before);
            return Transition {
                event: event(EventKind::Bypass, after, Some(end)),
                mode: Mode::Stick,
            };
        }
    }
    if before[VELOCITY].abs() < policy.settle_speed && model.acceleration(&before) < 0.0 {
        let after = model.stick_state(&before);
        return Transition {
            event: event(EventKind::Settle, after, None),
            mode: Mode::Stick,
        };
    }
    let after = model.impact(&before);
    Transition {
        event: event(EventKind::Impact, after, None),
        mode: Mode::Flight,
    }
}

/// Resolves a release at the stick state `y`.
pub fn resolve_release<M: HybridModel<N>, const N: usize>(
    model: &M,
    time: f64,
    y: &State<N>,
) -> Transition<N> {
    let event = Event {
        time,
        kind: EventKind::Release,
        before: *y,
        after: model.release_state(y),
        chatter_end: None,
    };
    Transition {
        event,
        mode: Mode::Flight,
    }
}

/// The mode a state starts in: at rest on the seat and pushed onto it means stick.
pub fn initial_mode<M: HybridModel<N>, const N: usize>(model: &M, y: &State<N>) -> Mode {
    if y[LIFT] == 0.0 && y[VELOCITY] == 0.0 && model.acceleration(y) < 0.0 {
        Mode::Stick
    } else {
        Mode::Flight
    }
}

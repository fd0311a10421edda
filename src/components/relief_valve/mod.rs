//! The thesis relief valve (dimensionless, `model.md`) behind the FMI contract: binds the
//! variable table's keys ([`variables`]) to the physics (`crate::model`) and the event loop
//! (`crate::sim`). Model Exchange takes its transitions from `sim::events` (the same functions
//! the native simulator uses); Co-Simulation runs the native `Simulator` itself.

pub mod variables;

use serde::{Deserialize, Serialize};

use self::variables::{DESCRIPTION, VARIABLES, Var, start};
use crate::components::units::{event_message, saturating_i32};
use crate::fmi::description::Description;
use crate::fmi::model_interface::{EventOutcome, FmiModel, Kind, ModelError, StepOutcome};
use crate::fmi::variables::Variable;
use crate::model::{
    LIFT, PRESSURE, ReliefValve, State, VELOCITY, ValveParams, flight, jacobian, params,
};
use crate::sim::{
    Counts, Event, EventKind, HybridModel, ImpactPolicy, Mode, SimOptions, Simulator, events,
};
use crate::solver::Tolerances;

/// Number of continuous states and of event indicators.
pub const NX: usize = 3;
pub const NZ: usize = 2;

/// The solver options of the Co-Simulation (and of the native reference run of the FMU).
pub fn sim_options(rtol: f64, atol: f64) -> SimOptions {
    SimOptions {
        tolerances: Tolerances { rtol, atol },
        impacts: ImpactPolicy::default(),
        ..SimOptions::default()
    }
}

/// The valve FMU's data: parameters, the (ME) state, and the (CS) simulator.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ValveFmu {
    kind: Kind,
    params: ValveParams,
    rtol: f64,
    atol: f64,
    /// The continuous state (ME: as last set by the importer; CS: as after the last step).
    y: State<3>,
    /// The pressure start value was set explicitly (otherwise it follows delta: release state).
    pressure_set: bool,
    mode: Mode,
    /// The outgoing speed of the last impact (at most 1): the scale of the impact indicator.
    scale: f64,
    counts: Counts,
    sim: Option<Simulator<ReliefValve, 3>>,
    /// FMI 3.0 Co-Simulation in event mode, after an early return at events: what the outputs
    /// show until the importer handles the events in Event Mode (the values just before them,
    /// the left limit). The simulator has already taken the transitions.
    left_limit: Option<LeftLimit>,
}

/// The observable values just before an event instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct LeftLimit {
    y: State<3>,
    mode: Mode,
    counts: Counts,
}

/// Records the state before the first event of a step.
#[derive(Default)]
struct StepEvents {
    events: Vec<Event<3>>,
}

impl crate::sim::Observer<3> for StepEvents {
    fn on_event(&mut self, e: &Event<3>) {
        self.events.push(*e);
    }
}

fn describe(e: &Event<3>) -> String {
    event_message(
        e.kind,
        e.side,
        e.time,
        e.before.as_slice(),
        e.after.as_slice(),
        &[],
    )
}

impl ValveFmu {
    fn valve(&self) -> ReliefValve {
        ReliefValve {
            params: self.params,
            shape: None,
        }
    }

    /// The state, mode and counts the variables show (the left limit while events wait for
    /// Event Mode, otherwise the current ones).
    fn visible(&self) -> (State<3>, Mode, Counts) {
        match &self.left_limit {
            Some(l) => (l.y, l.mode, l.counts),
            None => (self.y, self.mode, self.counts),
        }
    }

    fn field(&self) -> State<3> {
        let (y, mode, _) = self.visible();
        let valve = self.valve();
        match mode {
            Mode::Flight => valve.flight_field(&y),
            Mode::Stick => valve.stick_field(&y),
        }
    }

    fn indicators(&self) -> [f64; NZ] {
        let (y, mode, _) = self.visible();
        let valve = self.valve();
        match mode {
            Mode::Flight => [y[LIFT] / self.scale + f64::MIN_POSITIVE, -1.0],
            Mode::Stick => [1.0, valve.release_indicator(&y)],
        }
    }

    /// Sets a parameter on a copy, validates the copy, keeps it only if valid.
    fn set_param(&mut self, apply: impl FnOnce(&mut ValveParams)) -> Result<(), ModelError> {
        let mut p = self.params;
        apply(&mut p);
        p.validate()?;
        self.params = p;
        Ok(())
    }

    fn set_start(&mut self, index: usize, value: f64) -> Result<(), ModelError> {
        let mut y = [self.y[0], self.y[1], self.y[2]];
        y[index] = value;
        params::validate_state(&y)?;
        self.y[index] = value;
        Ok(())
    }

    /// Takes a transition of `sim::events` (ME event update).
    fn take(&mut self, transition: events::Transition<3>, taken: &mut Vec<Event<3>>) {
        let e = transition.event;
        *self.counts.of_kind(e.kind) += 1;
        self.mode = transition.mode;
        self.y = e.after;
        if e.kind == EventKind::Impact {
            let out = e.after[VELOCITY];
            self.scale = if out > 0.0 { out.min(1.0) } else { 1.0 };
        } else {
            self.scale = 1.0;
        }
        taken.push(e);
    }

    /// The counts before the events of `events` (all at one instant), from the counts after them.
    fn counts_before(&self, events: &[Event<3>]) -> Counts {
        let mut c = self.counts;
        for e in events {
            let n = c.of_kind(e.kind);
            *n = n.saturating_sub(1);
        }
        c
    }

    fn sync_from_sim(&mut self) {
        if let Some(sim) = &self.sim {
            self.y = *sim.state();
            self.mode = sim.mode();
            self.counts = sim.counts();
        }
    }

    /// The event update of Model Exchange (and of FMI 3.0 CS event mode): whether the states
    /// jumped, and the events taken (for the caller to describe in its units).
    pub fn update(&mut self, time: f64) -> Result<(bool, Vec<Event<3>>), ModelError> {
        if self.kind == Kind::CoSimulation {
            // FMI 3.0 CS event mode: the simulator took the transitions at the early return;
            // handling the events makes them visible.
            let Some(left) = self.left_limit.take() else {
                return Ok((false, Vec::new()));
            };
            let changed = left
                .y
                .iter()
                .zip(self.y.iter())
                .any(|(a, b)| a.to_bits() != b.to_bits());
            return Ok((changed, Vec::new()));
        }
        let before = self.y;
        let mut taken = Vec::new();
        let policy = ImpactPolicy::default();
        // At most: impact or bypass, then release (bounded: each transition changes the mode
        // or leaves the plug on the seat moving up).
        for _ in 0..4 {
            let valve = self.valve();
            let (lift, v) = (self.y[LIFT], self.y[VELOCITY]);
            match self.mode {
                Mode::Flight if lift < 0.0 || (lift == 0.0 && v < 0.0) => {
                    // At or past the seat (an importer's integrator overshoots): resolve the
                    // impact at the seat; the plug never stays below it.
                    let t = events::resolve_impact(&valve, &policy, time, &self.y);
                    self.take(t, &mut taken);
                }
                Mode::Stick if valve.release_indicator(&self.y) >= 0.0 => {
                    let t = events::resolve_release(&valve, time, &self.y);
                    self.take(t, &mut taken);
                }
                _ => break,
            }
        }
        valve_check(&self.valve(), &self.y)?;
        let changed = self
            .y
            .iter()
            .zip(before.iter())
            .any(|(a, b)| a.to_bits() != b.to_bits());
        Ok((changed, taken))
    }

    /// A Co-Simulation step to `to` (or to the first event instant, with `stop_at_event`):
    /// the events of the step and, when it stopped early, the event time.
    pub fn step(
        &mut self,
        to: f64,
        stop_at_event: bool,
    ) -> Result<(Vec<Event<3>>, Option<f64>), ModelError> {
        // Events not handled in Event Mode before the next step count as handled.
        self.left_limit = None;
        let params = self.params;
        let Some(sim) = self.sim.as_mut() else {
            return Err(ModelError("the simulator is not initialized".into()));
        };
        // An input set between steps (equal values change nothing: see `set_model`).
        sim.set_model(ReliefValve {
            params,
            shape: None,
        });
        let mut seen = StepEvents::default();
        let result = if stop_at_event {
            sim.advance_to_event(to, &mut seen)
        } else {
            sim.advance_to(to, &mut seen).map(|()| None)
        };
        self.sync_from_sim();
        let event_time = result?;
        if let (Some(_), Some(first)) = (event_time, seen.events.first()) {
            // The left limit: the state reached at the event time, before its transitions (all
            // of this instant: the step stopped right after them).
            self.left_limit = Some(LeftLimit {
                y: first.before,
                mode: if first.kind == EventKind::Release {
                    Mode::Stick
                } else {
                    Mode::Flight
                },
                counts: self.counts_before(&seen.events),
            });
        }
        Ok((seen.events, event_time))
    }
}

impl FmiModel for ValveFmu {
    type Key = Var;
    const MODEL_VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const NUMBER_OF_STATES: usize = NX;
    const NUMBER_OF_EVENT_INDICATORS: usize = NZ;

    fn variables() -> &'static [Variable<Var>] {
        VARIABLES
    }

    fn description() -> &'static Description {
        &DESCRIPTION
    }

    fn new(kind: Kind) -> Self {
        let params = ValveParams {
            kappa: start(Var::Kappa),
            beta: start(Var::Beta),
            delta: start(Var::Delta),
            q: start(Var::Q),
            r: start(Var::R),
            bypass_tolerance: start(Var::BypassTolerance),
        };
        Self {
            kind,
            params,
            rtol: start(Var::Rtol),
            atol: start(Var::Atol),
            y: State::<3>::new(start(Var::Lift), start(Var::Velocity), start(Var::Pressure)),
            pressure_set: false,
            mode: Mode::Flight,
            scale: 1.0,
            counts: Counts::default(),
            sim: None,
            left_limit: None,
        }
    }

    fn get_real(&self, key: Var) -> Result<f64, ModelError> {
        let p = &self.params;
        let (y, _, _) = self.visible();
        Ok(match key {
            Var::Kappa => p.kappa,
            Var::Beta => p.beta,
            Var::Delta => p.delta,
            Var::R => p.r,
            Var::BypassTolerance => p.bypass_tolerance,
            Var::Rtol => self.rtol,
            Var::Atol => self.atol,
            Var::Q => p.q,
            Var::Lift => y[LIFT],
            Var::Velocity => y[VELOCITY],
            Var::Pressure => y[PRESSURE],
            Var::DerLift => self.field()[LIFT],
            Var::DerVelocity => self.field()[VELOCITY],
            Var::DerPressure => self.field()[PRESSURE],
            Var::ValveFlow => flight::valve_flow(&y),
            Var::ImpactIndicator => self.indicators()[0],
            Var::ReleaseIndicator => self.indicators()[1],
            Var::Time | Var::Mode | Var::ImpactCount | Var::BypassCount | Var::ReleaseCount => {
                return Err(ModelError(format!(
                    "{} is not a Real variable",
                    crate::components::units::name_of(Self::variables(), key)
                )));
            }
        })
    }

    fn get_integer(&self, key: Var) -> Result<i32, ModelError> {
        let (_, mode, counts) = self.visible();
        Ok(match key {
            Var::Mode => crate::components::units::mode_value(mode, crate::model::Side::Lower),
            Var::ImpactCount => saturating_i32(counts.impacts),
            Var::BypassCount => saturating_i32(counts.bypasses),
            Var::ReleaseCount => saturating_i32(counts.releases),
            _ => {
                return Err(crate::components::units::not_integer(
                    Self::variables(),
                    key,
                ));
            }
        })
    }

    fn set_real(&mut self, key: Var, value: f64) -> Result<(), ModelError> {
        match key {
            Var::Kappa => self.set_param(|p| p.kappa = value),
            Var::Beta => self.set_param(|p| p.beta = value),
            Var::Delta => {
                self.set_param(|p| p.delta = value)?;
                if !self.pressure_set {
                    self.y[PRESSURE] = value;
                }
                Ok(())
            }
            Var::R => self.set_param(|p| p.r = value),
            Var::BypassTolerance => self.set_param(|p| p.bypass_tolerance = value),
            Var::Q => {
                ValveParams::validate_q(value)?;
                self.params.q = value;
                Ok(())
            }
            Var::Rtol | Var::Atol => {
                let (rtol, atol) = if key == Var::Rtol {
                    (value, self.atol)
                } else {
                    (self.rtol, value)
                };
                Tolerances { rtol, atol }.validate().map_err(|e| {
                    ModelError(format!(
                        "{}: {e}",
                        crate::components::units::name_of(Self::variables(), key)
                    ))
                })?;
                (self.rtol, self.atol) = (rtol, atol);
                Ok(())
            }
            Var::Lift => self.set_start(LIFT, value),
            Var::Velocity => self.set_start(VELOCITY, value),
            Var::Pressure => {
                self.set_start(PRESSURE, value)?;
                self.pressure_set = true;
                Ok(())
            }
            _ => Err(crate::components::units::not_settable(
                Self::variables(),
                key,
            )),
        }
    }

    fn set_integer(&mut self, key: Var, _value: i32) -> Result<(), ModelError> {
        Err(crate::components::units::not_settable(
            Self::variables(),
            key,
        ))
    }

    fn initialize(&mut self, time: f64) -> Result<(), ModelError> {
        self.params.validate()?;
        let valve = self.valve();
        valve.check_state(&self.y)?;
        self.mode = events::initial_mode(&valve, &self.y);
        self.scale = 1.0;
        self.counts = Counts::default();
        self.left_limit = None;
        if self.kind == Kind::CoSimulation {
            let sim = Simulator::new(valve, time, self.y, sim_options(self.rtol, self.atol))?;
            self.sim = Some(sim);
            self.sync_from_sim();
        }
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.y.as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        if let Some(bad) = x.iter().position(|v| !v.is_finite()) {
            return Err(ModelError(format!(
                "continuous state {bad} = {} is not finite",
                x[bad]
            )));
        }
        self.y.copy_from_slice(x);
        Ok(())
    }

    fn nominals(&self, x: &mut [f64]) {
        for (slot, var) in x.iter_mut().zip(crate::fmi::variables::states(VARIABLES)) {
            *slot = var.nominal.unwrap_or(1.0);
        }
    }

    fn derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(self.field().as_slice());
    }

    /// z0: the lift over the last outgoing speed, plus the smallest normal number so that it is
    /// strictly positive on the seat right after a reset and turns negative exactly when the
    /// lift does (flight; +1 in stick). z1: the release indicator (stick; −1 in flight).
    fn event_indicators(&self, z: &mut [f64]) {
        z.copy_from_slice(&self.indicators());
    }

    fn event_update(&mut self, time: f64) -> Result<EventOutcome, ModelError> {
        let (states_changed, events) = self.update(time)?;
        Ok(EventOutcome {
            states_changed,
            // Every transition (impact, bypass, stick, release) switches the vector field.
            dynamics_changed: !events.is_empty(),
            messages: events.iter().map(describe).collect(),
        })
    }

    fn directional_derivative(
        &self,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let (y, mode, _) = self.visible();
        let field = match mode {
            Mode::Flight => jacobian::flight_field_jacobian(&self.params, &y),
            Mode::Stick => jacobian::stick_field_jacobian(&self.params),
        };
        let flow = jacobian::valve_flow_gradient(&y);
        // The column of a known: its index in (lift, velocity, pressure, q).
        let mut columns = Vec::with_capacity(knowns.len());
        for k in knowns {
            columns.push(match k {
                Var::Lift => 0,
                Var::Velocity => 1,
                Var::Pressure => 2,
                Var::Q => 3,
                other => {
                    return Err(ModelError(format!(
                        "{other:?} is not a known of the Jacobian (the states and q are)"
                    )));
                }
            });
        }
        for (slot, u) in out.iter_mut().zip(unknowns) {
            let row = |c: usize| -> f64 {
                let of_field = |i: usize| {
                    if c < 3 {
                        field.wrt_state[(i, c)]
                    } else {
                        field.wrt_q[i]
                    }
                };
                match u {
                    Var::DerLift => of_field(0),
                    Var::DerVelocity => of_field(1),
                    Var::DerPressure => of_field(2),
                    _ if c < 3 => flow.wrt_state[c],
                    _ => flow.wrt_q,
                }
            };
            if !matches!(
                u,
                Var::DerLift | Var::DerVelocity | Var::DerPressure | Var::ValveFlow
            ) {
                return Err(ModelError(format!(
                    "{u:?} is not an unknown of the Jacobian (the derivatives and valve_flow are)"
                )));
            }
            *slot = columns.iter().zip(seed).map(|(&c, s)| row(c) * s).sum();
        }
        Ok(())
    }

    fn do_step(
        &mut self,
        _from: f64,
        to: f64,
        stop_at_event: bool,
    ) -> Result<StepOutcome, ModelError> {
        let (events, event_time) = self.step(to, stop_at_event)?;
        Ok(StepOutcome {
            events: events.iter().map(describe).collect(),
            event_time,
        })
    }
}

fn valve_check(valve: &ReliefValve, y: &State<3>) -> Result<(), ModelError> {
    valve.check_state(y).map_err(ModelError::from)
}

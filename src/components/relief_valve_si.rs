//! The volume + valve in SI units (hydraulics.md §1, port form 1): input pump flow (m³/s);
//! outputs pressure (Pa), valve flow (m³/s), lift (m), velocity (m/s), mode. It IS the thesis
//! FMU ([`ValveFmu`]) in scaled variables (hydraulics.md §2): this adapter maps parameters,
//! states, inputs, outputs, time and derivatives through [`Scales`] and delegates everything
//! else, so chatter, bypass, events, Model Exchange and Co-Simulation are the same code.

use serde::{Deserialize, Serialize};

use super::relief_valve::ValveFmu;
use super::relief_valve::variables::Var;
use super::si_variables::{self as si, SiVar};
use super::units::{MODE, SI_UNITS, event_message};
use crate::fmi::description::{Capabilities, Description, Experiment};
use crate::fmi::model_interface::{EventOutcome, FmiModel, Kind, ModelError, StepOutcome};
use crate::fmi::variables::{self, Variable, derivative, event_indicator, output_state, with_unit};
use crate::hydraulics::si_params::{self, SiError, validate_pump_flow};
use crate::hydraulics::{Scales, VolumeValve, to_dimensionless};
use crate::model::State;
use crate::sim::Event;

/// The default pump flow: 0.05 l/min, about q = 0.01 for the default valve (illustrative).
const PUMP_FLOW: f64 = 0.05e-3 / 60.0;

pub const VARIABLES: &[Variable<SiVar>] = &[
    si::TIME,
    si::MASS,
    si::STIFFNESS,
    si::DAMPING,
    si::SET_PRESSURE,
    si::SEAT_DIAMETER,
    si::DISCHARGE_COEFFICIENT,
    si::DENSITY,
    si::RESTITUTION,
    si::BYPASS_TOLERANCE,
    si::BULK_MODULUS,
    si::VOLUME,
    si::RTOL,
    si::ATOL,
    si::KAPPA,
    si::DELTA,
    si::BETA,
    si::R,
    si::T_REF,
    si::X_REF,
    si::P_REF,
    si::Q_REF,
    si::PRECOMPRESSION,
    si::si_input(
        SiVar::PumpFlow,
        "pump_flow",
        30,
        PUMP_FLOW,
        "m3/s",
        "l/min",
        "pump flow Q into the volume (>= 0; illustrative: 0.05 l/min, q = 0.01)",
    ),
    si::LIFT,
    si::VELOCITY,
    with_unit(
        output_state(
            SiVar::Pressure,
            "pressure",
            42,
            si_params::VolumeValve::EXAMPLE.valve.set_pressure,
            5e5,
            "pressure p in the volume (>= 0); starts at set_pressure (release) unless set",
        ),
        "Pa",
        Some("bar"),
    ),
    with_unit(
        derivative(
            SiVar::DerLift,
            SiVar::Lift,
            "der(lift)",
            43,
            0.0176,
            &[SiVar::Velocity],
            "lift rate",
        ),
        "m/s",
        None,
    ),
    with_unit(
        derivative(
            SiVar::DerVelocity,
            SiVar::Velocity,
            "der(velocity)",
            44,
            78.5,
            &[SiVar::Lift, SiVar::Velocity, SiVar::Pressure],
            "plug acceleration",
        ),
        "m/s2",
        None,
    ),
    with_unit(
        derivative(
            SiVar::DerPressure,
            SiVar::Pressure,
            "der(pressure)",
            45,
            2.2e7,
            &[SiVar::PumpFlow, SiVar::Lift, SiVar::Pressure],
            "pressure rate",
        ),
        "Pa/s",
        Some("bar/s"),
    ),
    si::si_output(
        SiVar::ValveFlow,
        "valve_flow",
        50,
        &[SiVar::Lift, SiVar::Pressure],
        "m3/s",
        "l/min",
        "valve flow Qv = Cq*x*sqrt(p)",
    ),
    with_unit(
        variables::output(
            SiVar::Q,
            "q",
            29,
            &[SiVar::PumpFlow],
            "pump flow in the scaled variables, Q/q_ref: the thesis's bifurcation parameter",
        ),
        "1",
        None,
    ),
    si::MODE_ROW,
    si::IMPACT_COUNT,
    si::BYPASS_COUNT,
    si::RELEASE_COUNT,
    with_unit(
        event_indicator(
            SiVar::ImpactIndicator,
            "impact_indicator",
            60,
            "event indicator of impacts (as the thesis FMU's): lift over the last outgoing speed",
        ),
        "1",
        None,
    ),
    with_unit(
        event_indicator(
            SiVar::ReleaseIndicator,
            "release_indicator",
            61,
            "event indicator of the release (as the thesis FMU's), scaled",
        ),
        "1",
        None,
    ),
];

pub const DESCRIPTION: Description = Description {
    model_name: "ReliefValveSI",
    model_identifier: "ReliefValveSI",
    description: "Direct spring-loaded relief valve with its upstream volume, in SI units (pump flow in, pressure and valve flow out); the thesis model through the exact scaling x_ref = x0/10",
    capabilities: Capabilities::ALL,
    // About 22 t_ref of the default valve (the thesis's 0 -> 20 and more).
    default_experiment: Experiment {
        start_time: 0.0,
        stop_time: 0.05,
        tolerance: 1e-10,
        step_size: 1e-5,
    },
    units: SI_UNITS,
    enumerations: &[MODE],
};

/// The SI volume + valve: its SI parameters and start values, and the thesis model they map to.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ValveSiFmu {
    kind: Kind,
    si: VolumeValve,
    pump_flow: f64,
    rtol: f64,
    atol: f64,
    /// The pressure start value was set (otherwise it is the set pressure: release).
    pressure_set: bool,
    /// SI start values (lift, velocity, pressure) as set.
    start: [f64; 3],
    scales: Scales,
    inner: ValveFmu,
}

fn refuse(name: &'static str, value: f64, unit: &'static str, domain: &'static str) -> ModelError {
    ModelError::from(SiError {
        name,
        value,
        unit,
        domain,
    })
}

impl ValveSiFmu {
    /// The thesis key of an SI quantity and the factor from it to SI.
    fn link(&self, key: SiVar) -> Option<(Var, f64)> {
        let s = &self.scales;
        Some(match key {
            SiVar::Lift => (Var::Lift, s.x_ref),
            SiVar::Velocity => (Var::Velocity, s.v_ref()),
            SiVar::Pressure => (Var::Pressure, s.p_ref),
            SiVar::DerLift => (Var::DerLift, s.x_ref / s.t_ref),
            SiVar::DerVelocity => (Var::DerVelocity, s.v_ref() / s.t_ref),
            SiVar::DerPressure => (Var::DerPressure, s.p_ref / s.t_ref),
            SiVar::ValveFlow => (Var::ValveFlow, s.q_ref),
            SiVar::PumpFlow => (Var::Q, s.q_ref),
            SiVar::Q => (Var::Q, 1.0),
            SiVar::ImpactIndicator => (Var::ImpactIndicator, 1.0),
            SiVar::ReleaseIndicator => (Var::ReleaseIndicator, 1.0),
            _ => return None,
        })
    }

    fn state_scales(&self) -> [f64; 3] {
        [self.scales.x_ref, self.scales.v_ref(), self.scales.p_ref]
    }

    /// Maps the SI parameters and start values onto a fresh thesis model.
    fn rebuild(&mut self) -> Result<(), ModelError> {
        let (p, scales) = to_dimensionless(&self.si, self.pump_flow)?;
        let mut inner = ValveFmu::new(self.kind);
        for (key, value) in [
            (Var::Kappa, p.kappa),
            (Var::Beta, p.beta),
            (Var::Delta, p.delta),
            (Var::R, p.r),
            (Var::BypassTolerance, p.bypass_tolerance),
            (Var::Q, p.q),
            (Var::Rtol, self.rtol),
            (Var::Atol, self.atol),
        ] {
            inner.set_real(key, value)?;
        }
        inner.set_real(Var::Lift, self.start[0] / scales.x_ref)?;
        inner.set_real(Var::Velocity, self.start[1] / scales.v_ref())?;
        // Unless set, the pressure follows δ inside: exactly the release state (p_set/p_ref
        // may round a hair below δ, which would start in stick).
        if self.pressure_set {
            inner.set_real(Var::Pressure, self.start[2] / scales.p_ref)?;
        }
        self.inner = inner;
        self.scales = scales;
        Ok(())
    }

    /// An event in SI units, for the `logEvents` category.
    fn describe(&self, e: &Event<3>) -> String {
        let (b, a) = (self.scales.to_si(&e.before), self.scales.to_si(&e.after));
        let t = e.time * self.scales.t_ref;
        event_message(e.kind, e.side, t, &b, &a, &["m", "m/s", "Pa"])
    }
}

impl FmiModel for ValveSiFmu {
    type Key = SiVar;
    const MODEL_VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const NUMBER_OF_STATES: usize = ValveFmu::NUMBER_OF_STATES;
    const NUMBER_OF_EVENT_INDICATORS: usize = ValveFmu::NUMBER_OF_EVENT_INDICATORS;

    fn variables() -> &'static [Variable<SiVar>] {
        VARIABLES
    }

    fn description() -> &'static Description {
        &DESCRIPTION
    }

    fn new(kind: Kind) -> Self {
        let start = |key| variables::start(VARIABLES, key);
        let si = VolumeValve::EXAMPLE;
        let mut fmu = Self {
            kind,
            si,
            pump_flow: start(SiVar::PumpFlow),
            rtol: start(SiVar::Rtol),
            atol: start(SiVar::Atol),
            pressure_set: false,
            start: [
                start(SiVar::Lift),
                start(SiVar::Velocity),
                si.valve.set_pressure,
            ],
            scales: Scales::of(&si.valve),
            inner: ValveFmu::new(kind),
        };
        // The defaults are valid; should they not be, the first access reports it.
        let _ = fmu.rebuild();
        fmu
    }

    fn get_real(&self, key: SiVar) -> Result<f64, ModelError> {
        if let Some((k, factor)) = self.link(key) {
            return Ok(self.inner.get_real(k)? * factor);
        }
        let volume = Some((self.si.bulk_modulus, self.si.volume));
        let value = match key {
            SiVar::BulkModulus => Some(self.si.bulk_modulus),
            SiVar::Volume => Some(self.si.volume),
            SiVar::Rtol => Some(self.rtol),
            SiVar::Atol => Some(self.atol),
            _ => si::valve_parameter(&self.si.valve, key)
                .or_else(|| si::calculated(&self.si.valve, volume, key)),
        };
        value.ok_or_else(|| {
            ModelError(format!(
                "{} is not a Real variable",
                crate::components::units::name_of(Self::variables(), key)
            ))
        })
    }

    fn get_integer(&self, key: SiVar) -> Result<i32, ModelError> {
        let k = match key {
            SiVar::Mode => Var::Mode,
            SiVar::ImpactCount => Var::ImpactCount,
            SiVar::BypassCount => Var::BypassCount,
            SiVar::ReleaseCount => Var::ReleaseCount,
            _ => {
                return Err(crate::components::units::not_integer(
                    Self::variables(),
                    key,
                ));
            }
        };
        self.inner.get_integer(k)
    }

    fn set_real(&mut self, key: SiVar, value: f64) -> Result<(), ModelError> {
        match key {
            SiVar::PumpFlow => {
                validate_pump_flow(value)?;
                self.inner.set_real(Var::Q, value / self.scales.q_ref)?;
                self.pump_flow = value;
                return Ok(());
            }
            SiVar::BulkModulus | SiVar::Volume => {
                let mut copy = self.si;
                if key == SiVar::Volume {
                    copy.volume = value;
                } else {
                    copy.bulk_modulus = value;
                }
                copy.validate()?;
                self.si = copy;
            }
            SiVar::Rtol | SiVar::Atol => {
                si::set_tolerance(&mut self.rtol, &mut self.atol, key, value)?
            }
            SiVar::Lift => {
                if value < 0.0 {
                    return Err(refuse("lift", value, "m", "lift >= 0 m"));
                }
                self.start[0] = value;
            }
            SiVar::Velocity => self.start[1] = value,
            SiVar::Pressure => {
                if value < 0.0 {
                    return Err(refuse("pressure", value, "Pa", "pressure >= 0 Pa"));
                }
                self.start[2] = value;
                self.pressure_set = true;
            }
            _ => {
                if !si::set_valve_parameter(&mut self.si.valve, key, value)? {
                    return Err(crate::components::units::not_settable(
                        Self::variables(),
                        key,
                    ));
                }
                if !self.pressure_set {
                    self.start[2] = self.si.valve.set_pressure;
                }
            }
        }
        self.rebuild()
    }

    fn set_integer(&mut self, key: SiVar, _value: i32) -> Result<(), ModelError> {
        Err(crate::components::units::not_settable(
            Self::variables(),
            key,
        ))
    }

    fn initialize(&mut self, time: f64) -> Result<(), ModelError> {
        self.si.validate()?;
        self.inner.initialize(time / self.scales.t_ref)
    }

    fn continuous_states(&self, x: &mut [f64]) {
        self.inner.continuous_states(x);
        for (v, s) in x.iter_mut().zip(self.state_scales()) {
            *v *= s;
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let s = self.state_scales();
        let scaled = [x[0] / s[0], x[1] / s[1], x[2] / s[2]];
        self.inner.set_continuous_states(&scaled)
    }

    fn nominals(&self, x: &mut [f64]) {
        self.inner.nominals(x);
        for (v, s) in x.iter_mut().zip(self.state_scales()) {
            *v *= s;
        }
    }

    fn derivatives(&self, dx: &mut [f64]) {
        let mut d = [0.0; 3];
        self.inner.derivatives(&mut d);
        let si = self.scales.rates_to_si(&State::<3>::from(d));
        dx.copy_from_slice(&si);
    }

    fn event_indicators(&self, z: &mut [f64]) {
        self.inner.event_indicators(z);
    }

    fn event_update(&mut self, time: f64) -> Result<EventOutcome, ModelError> {
        let (states_changed, events) = self.inner.update(time / self.scales.t_ref)?;
        Ok(EventOutcome {
            states_changed,
            // Every transition (impact, bypass, stick, release) switches the vector field.
            dynamics_changed: !events.is_empty(),
            messages: events.iter().map(|e| self.describe(e)).collect(),
        })
    }

    /// The thesis model's exact Jacobian, each entry scaled by (unknown scale)/(known scale).
    fn directional_derivative(
        &self,
        unknowns: &[SiVar],
        knowns: &[SiVar],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let linked = |keys: &[SiVar]| -> Result<Vec<(Var, f64)>, ModelError> {
            keys.iter()
                .map(|&k| {
                    self.link(k)
                        .ok_or_else(|| ModelError(format!("{k:?} has no derivative information")))
                })
                .collect()
        };
        let (u, k) = (linked(unknowns)?, linked(knowns)?);
        let scaled_seed: Vec<f64> = seed.iter().zip(&k).map(|(s, (_, f))| s / f).collect();
        let uk: Vec<Var> = u.iter().map(|(v, _)| *v).collect();
        let kk: Vec<Var> = k.iter().map(|(v, _)| *v).collect();
        self.inner
            .directional_derivative(&uk, &kk, &scaled_seed, out)?;
        for (o, (_, f)) in out.iter_mut().zip(&u) {
            *o *= f;
        }
        Ok(())
    }

    fn do_step(
        &mut self,
        _from: f64,
        to: f64,
        stop_at_event: bool,
    ) -> Result<StepOutcome, ModelError> {
        let t_ref = self.scales.t_ref;
        let (events, event_time) = self.inner.step(to / t_ref, stop_at_event)?;
        Ok(StepOutcome {
            events: events.iter().map(|e| self.describe(e)).collect(),
            event_time: event_time.map(|t| t * t_ref),
        })
    }
}

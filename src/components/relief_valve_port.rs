//! The valve at a circuit port, without a volume (hydraulics.md §3.2 and §3.3), as two
//! Co-Simulation FMUs over one adapter: the inputs are held over each communication step and
//! the valve runs as `crate::hydraulics::PortValve` on the native simulator (events and chatter
//! bypass on the 2-D state (x, v)). In FMI 3.0, with event mode and early return, a step stops
//! at the first event instant, as the thesis valve's does.
//!
//! - `ReliefValvePressure`: inputs inlet pressure and back pressure (Pa); outputs valve flow
//!   (m³/s), lift (m), velocity (m/s), mode.
//! - `ReliefValveTLM`: inputs the wave variable c (Pa) and the characteristic impedance Zc
//!   (Pa·s/m³) of a line end; outputs the port pressure p = c − Zc·Qv (Pa) and the valve flow.

use std::marker::PhantomData;

use serde::{Deserialize, Serialize};

use super::cavitation_rows::{CavitationKeys, cavity_row, outlet_row, switch_row, vapour_row};
use super::relief_valve::sim_options;
use super::si_variables::{self as si, ShapeSettings, SiVar};
use super::units::{
    CAVITATION, MODE, SI_UNITS, SWITCH, StopCounts, event_message, mode_value, saturating_i32,
};
use crate::fmi::description::{Capabilities, Description, Experiment};
use crate::fmi::model_interface::{EventOutcome, FmiModel, Kind, ModelError, StepOutcome};
use crate::fmi::variables::{self, Role, Variable};
use crate::hydraulics::cavitation::{Cavitation, EndStep, end_step};
use crate::hydraulics::si_params::{SiError, validate_impedance, validate_pressure};
use crate::hydraulics::{Inlet, PoppetValve, PortValve, Scales, VENTED, VentingValve, scaling};
use crate::model::{Side, State, ValveParams};
use crate::sim::{Counts, Event, EventKind, Mode, Simulator};

/// What distinguishes the two port FMUs: their table, description and how the two inputs
/// drive the valve.
pub trait PortForm: Clone + Send + 'static {
    const VARIABLES: &'static [Variable<SiVar>];
    const DESCRIPTION: Description;
    /// The two inputs, in the order of [`PortForm::inlet`]'s argument.
    const INPUTS: [SiVar; 2];
    /// The dimensionless inlet of the SI inputs.
    fn inlet(inputs: &[f64; 2], scales: &Scales) -> Inlet;
    /// Checks an input value.
    fn check_input(key: SiVar, value: f64) -> Result<(), SiError>;
    /// The mean inlet pressure (Pa) over a step with these held inputs and mean valve flow.
    fn mean_pressure(inputs: &[f64; 2], mean_flow: f64) -> f64;
    /// The wave variable and impedance `(c, Zc)` of a form at a line end, whose liquid can
    /// cavitate at the port (the TLM valve); `None` for the pressure-driven valve.
    fn line_end(_inputs: &[f64; 2]) -> Option<(f64, f64)> {
        None
    }
}

/// The keys of the TLM valve's cavitation parameters.
const CAVITATION_KEYS: CavitationKeys<SiVar> = CavitationKeys {
    switch: SiVar::CavitationSwitch,
    vapour: SiVar::VapourPressure,
    outlet: SiVar::OutletPressure,
};

/// The pressure-driven valve (hydraulics.md §3.2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PressureDriven;

/// The TLM valve (hydraulics.md §3.3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tlm;

/// Lift and velocity as plain outputs (the Co-Simulation FMUs expose no continuous states),
/// with start values.
const LIFT: Variable<SiVar> = Variable {
    role: Role::Output,
    ..si::LIFT
};
const VELOCITY: Variable<SiVar> = Variable {
    role: Role::Output,
    ..si::VELOCITY
};

/// The valve flow integrated over the run (exact to the solver tolerance: see
/// `crate::hydraulics::VentingValve`) and its mean over the last step, for an exactly
/// conservative exchange with a line (the line's `Sampling::Mean`).
const VENTED_VOLUME: Variable<SiVar> = si::si_output(
    SiVar::VentedVolume,
    "vented_volume",
    55,
    &[],
    "m3",
    "l",
    "volume vented since initialization, the integral of valve_flow",
);
const MEAN_FLOW: Variable<SiVar> = si::si_output(
    SiVar::MeanFlow,
    "mean_flow",
    56,
    &[],
    "m3/s",
    "l/min",
    "mean of valve_flow over the last communication step (valve_flow before the first); at a TLM port with cavitation on, the mean flow out of the line: plus the vapour cavity's refilling, less its growth",
);

const COMMON_EXPERIMENT: Experiment = Experiment {
    start_time: 0.0,
    stop_time: 0.05,
    tolerance: 1e-10,
    step_size: 1e-5,
};

/// Co-Simulation only; in FMI 3.0 with event mode and early return.
const CS_ONLY: Capabilities = Capabilities {
    model_exchange: false,
    co_simulation: true,
    directional_derivatives: false,
    event_mode: true,
    variable_step_size: true,
};

/// The parameter and calculated rows both port FMUs have (no volume: no β).
macro_rules! port_table {
    ($($rows:expr),* $(,)?) => {
        &[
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
            si::RTOL,
            si::ATOL,
            si::KAPPA,
            si::DELTA,
            si::R,
            si::T_REF,
            si::X_REF,
            si::P_REF,
            si::Q_REF,
            si::PRECOMPRESSION,
            si::LIFT_STOP,
            si::MAX_LIFT,
            si::STOP_RESTITUTION,
            si::AREA_COEFFICIENT_1,
            si::AREA_COEFFICIENT_2,
            si::AREA_COEFFICIENT_3,
            si::AREA_CAPPED,
            si::AREA_CAP,
            si::DISCHARGE_COEFFICIENT_1,
            si::DISCHARGE_COEFFICIENT_2,
            si::Y1_MAX,
            $($rows,)*
            VENTED_VOLUME,
            MEAN_FLOW,
            LIFT,
            VELOCITY,
            si::MODE_ROW,
            si::IMPACT_COUNT,
            si::BYPASS_COUNT,
            si::RELEASE_COUNT,
            si::LAST_IMPACT_TIME,
            si::LAST_BYPASS_TIME,
            si::LAST_RELEASE_TIME,
            si::STOP_IMPACT_COUNT,
            si::STOP_BYPASS_COUNT,
            si::STOP_RELEASE_COUNT,
        ]
    };
}

impl PortForm for PressureDriven {
    const VARIABLES: &'static [Variable<SiVar>] = port_table![
        si::si_input(
            SiVar::InletPressure,
            "inlet_pressure",
            31,
            0.0,
            "Pa",
            "bar",
            "pressure at the valve inlet, held over each step",
        ),
        si::si_input(
            SiVar::BackPressure,
            "back_pressure",
            32,
            0.0,
            "Pa",
            "bar",
            "pressure at the valve outlet, held over each step",
        ),
        si::si_output(
            SiVar::ValveFlow,
            "valve_flow",
            50,
            &[SiVar::Lift, SiVar::InletPressure, SiVar::BackPressure],
            "m3/s",
            "l/min",
            "valve flow Qv = Cq*x*sqrt(p - p_back) (none backwards)",
        ),
    ];
    const DESCRIPTION: Description = Description {
        model_name: "ReliefValvePressure",
        model_identifier: "ReliefValvePressure",
        description: "Direct spring-loaded relief valve driven by its inlet and back pressure (SI; Co-Simulation, inputs held over a step): valve flow, lift and mode out",
        capabilities: CS_ONLY,
        default_experiment: COMMON_EXPERIMENT,
        units: SI_UNITS,
        enumerations: &[MODE, SWITCH],
    };
    const INPUTS: [SiVar; 2] = [SiVar::InletPressure, SiVar::BackPressure];

    fn inlet(inputs: &[f64; 2], scales: &Scales) -> Inlet {
        Inlet::Pressure((inputs[0] - inputs[1]) / scales.p_ref)
    }

    fn check_input(key: SiVar, value: f64) -> Result<(), SiError> {
        let name = if key == SiVar::InletPressure {
            "inlet_pressure"
        } else {
            "back_pressure"
        };
        validate_pressure(name, value)
    }

    fn mean_pressure(inputs: &[f64; 2], _mean_flow: f64) -> f64 {
        inputs[0]
    }
}

impl PortForm for Tlm {
    const VARIABLES: &'static [Variable<SiVar>] = port_table![
        si::si_input(
            SiVar::Wave,
            "wave",
            33,
            0.0,
            "Pa",
            "bar",
            "wave variable c of the line end, held over each step",
        ),
        variables::with_unit(
            variables::input(
                SiVar::Impedance,
                "impedance",
                34,
                2.5e9,
                "characteristic impedance Zc = rho*a/Ap of the line end (>= 0; illustrative: water, a = 1250 m/s, 25 mm bore)",
            ),
            "Pa.s/m3",
            None,
        ),
        si::si_output(
            SiVar::Pressure,
            "pressure",
            42,
            &[SiVar::Lift, SiVar::Wave, SiVar::Impedance],
            "Pa",
            "bar",
            "pressure at the port p = c - Zc*Qv",
        ),
        si::si_output(
            SiVar::ValveFlow,
            "valve_flow",
            50,
            &[SiVar::Lift, SiVar::Wave, SiVar::Impedance],
            "m3/s",
            "l/min",
            "valve flow Qv = Cq*x*sqrt(p), out of the line",
        ),
        si::si_output(
            SiVar::MeanPressure,
            "mean_pressure",
            57,
            &[],
            "Pa",
            "bar",
            "mean port pressure over the last step, c - Zc*mean_flow (exact: c and Zc are held)",
        ),
        // Column separation at the port (DVCM, hydraulics.md §7), as the line FMU has it.
        switch_row(
            SiVar::CavitationSwitch,
            94,
            "column separation at the valve's inlet: off (the plug feels max(p, 0), the line p = c), or on (one pressure for plug and line, floored at vapour_pressure - outlet_pressure, a vapour cavity taking up the flow)",
        ),
        vapour_row(SiVar::VapourPressure, 95),
        outlet_row(SiVar::OutletPressure, 96),
        cavity_row(
            SiVar::CavityVolume,
            97,
            "vapour cavity at the valve's inlet after the last step",
        ),
    ];
    const DESCRIPTION: Description = Description {
        model_name: "ReliefValveTLM",
        model_identifier: "ReliefValveTLM",
        description: "Direct spring-loaded relief valve at the end of a transmission line (SI; Co-Simulation, wave variable and impedance held over a step): port pressure and valve flow out",
        capabilities: CS_ONLY,
        default_experiment: COMMON_EXPERIMENT,
        units: SI_UNITS,
        enumerations: &[MODE, SWITCH, CAVITATION],
    };
    const INPUTS: [SiVar; 2] = [SiVar::Wave, SiVar::Impedance];

    fn inlet(inputs: &[f64; 2], scales: &Scales) -> Inlet {
        Inlet::Line {
            wave: inputs[0] / scales.p_ref,
            impedance: inputs[1] * scales.q_ref / scales.p_ref,
        }
    }

    fn check_input(key: SiVar, value: f64) -> Result<(), SiError> {
        if key == SiVar::Wave {
            validate_pressure("wave", value)
        } else {
            validate_impedance(value)
        }
    }

    fn mean_pressure(inputs: &[f64; 2], mean_flow: f64) -> f64 {
        inputs[0] - inputs[1] * mean_flow
    }

    fn line_end(inputs: &[f64; 2]) -> Option<(f64, f64)> {
        Some((inputs[0], inputs[1]))
    }
}

/// The times (s) of the last impact, bypass and release, for the `last_*_time` outputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct LastEvents {
    impact: f64,
    bypass: f64,
    release: f64,
}

impl LastEvents {
    /// Before any event: every time is the initialization time.
    fn at(time: f64) -> Self {
        Self {
            impact: time,
            bypass: time,
            release: time,
        }
    }

    /// Records an event at `time` (s). A settle (only with the bypass refused) has no counter
    /// of its own among the outputs, so no time either.
    fn record(&mut self, kind: EventKind, time: f64) {
        match kind {
            EventKind::Impact => self.impact = time,
            EventKind::Bypass => self.bypass = time,
            EventKind::Release => self.release = time,
            EventKind::Settle => {}
        }
    }
}

/// What the outputs show of the valve's discrete side and motion: after an early return at an
/// event instant, the values just before it (the left limit) until the event is handled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Visible {
    y: [f64; 2],
    mode: Mode,
    /// The surface the plug rests on in stick.
    contact: Side,
    counts: Counts,
    stop: StopCounts,
    last: LastEvents,
}

/// A port valve FMU: the SI parameters, the held inputs, and the simulator of the scaled valve.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct PortFmu<F: PortForm> {
    /// The valve's parameters but its shape (thesis, so that each is checked on its own as it
    /// is set); the shape is [`PortFmu::shape`].
    valve: PoppetValve,
    /// A real valve's stop, flow force and discharge (hydraulics.md §6).
    shape: ShapeSettings,
    inputs: [f64; 2],
    rtol: f64,
    atol: f64,
    /// The SI state (lift, velocity): start values until initialized, then the simulator's.
    y: [f64; 2],
    /// The vented volume (m³) since initialization.
    vented: f64,
    /// Mean valve flow (m³/s) and inlet pressure (Pa) over the last step; `None` before it.
    means: Option<[f64; 2]>,
    /// The vapour floor at a line end (off by default) and the cavity there (m³).
    cavitation: Cavitation,
    cavity: f64,
    mode: Mode,
    contact: Side,
    counts: Counts,
    stop: StopCounts,
    last: LastEvents,
    sim: Option<Simulator<VentingValve, 3>>,
    /// FMI 3.0 event mode: the left limit after an early return (the simulator has already
    /// taken the transitions), until the importer's event update.
    left_limit: Option<Visible>,
    #[serde(skip)]
    form: PhantomData<F>,
}

impl<F: PortForm> PortFmu<F> {
    fn scales(&self) -> Scales {
        Scales::of(&self.valve)
    }

    /// `(c, Zc, floor)` of a line end with the vapour floor switched on.
    fn floored_end(&self) -> Option<(f64, f64, f64)> {
        if !self.cavitation.enabled {
            return None;
        }
        F::line_end(&self.inputs).map(|(c, zc)| (c, zc, self.cavitation.floor()))
    }

    /// The inlet over a step of kind `step` at a floored line end, or (`None`) as it stands
    /// between steps: at the floor while a cavity is open or `c` is below it, else the line.
    fn floored_inlet(&self, (c, zc, floor): (f64, f64, f64), step: Option<EndStep>) -> Inlet {
        let s = self.scales();
        let line = |wave: f64| Inlet::FlooredLine {
            wave: wave / s.p_ref,
            impedance: zc * s.q_ref / s.p_ref,
        };
        match step {
            Some(EndStep::Liquid { wave }) => line(wave),
            Some(EndStep::Vapour) => Inlet::Pressure(floor / s.p_ref),
            None if self.cavity > 0.0 || c < floor => Inlet::Pressure(floor / s.p_ref),
            None => line(c),
        }
    }

    /// The inlet pressure (Pa) the port shows at the scaled state `y`: the floor exactly where
    /// it holds.
    fn port_pressure(&self, y: &State<2>) -> f64 {
        match self.floored_end() {
            Some((c, _, floor)) if self.cavity > 0.0 || c < floor => floor,
            _ => self.model().pressure(y) * self.scales().p_ref,
        }
    }

    /// The scaled valve with the current inputs.
    fn model(&self) -> PortValve {
        let inlet = match self.floored_end() {
            Some(end) => self.floored_inlet(end, None),
            None => F::inlet(&self.inputs, &self.scales()),
        };
        self.model_with(inlet)
    }

    /// The scaled valve driven by `inlet`.
    fn model_with(&self, inlet: Inlet) -> PortValve {
        let scales = self.scales();
        let (kappa, delta) = scaling::valve_groups(&self.valve, &scales);
        PortValve {
            params: ValveParams {
                kappa,
                delta,
                r: self.valve.restitution,
                bypass_tolerance: self.valve.bypass_tolerance,
                // β and q do not enter a port valve.
                ..ValveParams::DEFAULT
            },
            inlet,
            shape: Some(
                self.shape
                    .si_shape()
                    .dimensionless(scales.x_ref, self.valve.discharge_coefficient),
            )
            .filter(|shape| !shape.is_thesis()),
        }
    }

    fn scaled_state(&self) -> State<2> {
        let s = self.scales();
        State::<2>::new(self.y[0] / s.x_ref, self.y[1] / s.v_ref())
    }

    /// The simulator's state: the mechanical one and the vented volume.
    fn venting_state(&self) -> State<3> {
        let s = self.scales();
        let y = self.scaled_state();
        State::<3>::new(y[0], y[1], self.vented / (s.q_ref * s.t_ref))
    }

    fn describe(&self, e: &Event<3>) -> String {
        let s = self.scales();
        let si = |y: &State<3>| [y[0] * s.x_ref, y[1] * s.v_ref()];
        event_message(
            e.kind,
            e.side,
            e.time * s.t_ref,
            &si(&e.before),
            &si(&e.after),
            &["m", "m/s"],
        )
    }

    /// The values the outputs show (see [`Visible`]).
    fn visible(&self) -> Visible {
        self.left_limit.unwrap_or(Visible {
            y: self.y,
            mode: self.mode,
            contact: self.contact,
            counts: self.counts,
            stop: self.stop,
            last: self.last,
        })
    }

    /// The SI lift and velocity of a simulator state.
    fn si_motion(&self, y: &State<3>) -> [f64; 2] {
        let s = self.scales();
        [y[0] * s.x_ref, y[1] * s.v_ref()]
    }

    fn sync_from_sim(&mut self) {
        let s = self.scales();
        if let Some(sim) = &self.sim {
            let y = sim.state();
            self.y = [y[0] * s.x_ref, y[1] * s.v_ref()];
            self.vented = y[VENTED] * s.q_ref * s.t_ref;
            self.mode = sim.mode();
            self.contact = sim.contact();
            self.counts = sim.counts();
        }
    }
}

impl<F: PortForm> FmiModel for PortFmu<F> {
    type Key = SiVar;
    const MODEL_VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const NUMBER_OF_STATES: usize = 0;
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;

    fn variables() -> &'static [Variable<SiVar>] {
        F::VARIABLES
    }

    fn description() -> &'static Description {
        &F::DESCRIPTION
    }

    fn new(_kind: Kind) -> Self {
        let start = |key| variables::start(F::VARIABLES, key);
        Self {
            valve: PoppetValve::EXAMPLE,
            shape: ShapeSettings::THESIS,
            inputs: [start(F::INPUTS[0]), start(F::INPUTS[1])],
            rtol: start(SiVar::Rtol),
            atol: start(SiVar::Atol),
            y: [start(SiVar::Lift), start(SiVar::Velocity)],
            vented: 0.0,
            means: None,
            cavitation: CAVITATION_KEYS.start(F::VARIABLES),
            cavity: 0.0,
            mode: Mode::Flight,
            contact: Side::Lower,
            counts: Counts::default(),
            stop: StopCounts::default(),
            last: LastEvents::at(0.0),
            sim: None,
            left_limit: None,
            form: PhantomData,
        }
    }

    fn get_real(&self, key: SiVar) -> Result<f64, ModelError> {
        let s = self.scales();
        let seen = self.visible();
        let scaled = State::<2>::new(seen.y[0] / s.x_ref, seen.y[1] / s.v_ref());
        let value = match key {
            SiVar::Lift => Some(seen.y[0]),
            SiVar::Velocity => Some(seen.y[1]),
            SiVar::ValveFlow => Some(self.model().valve_flow(&scaled) * s.q_ref),
            SiVar::Pressure => Some(self.port_pressure(&scaled)),
            SiVar::VentedVolume => Some(self.vented),
            SiVar::CavityVolume if F::line_end(&self.inputs).is_some() => Some(self.cavity),
            SiVar::LastImpactTime => Some(seen.last.impact),
            SiVar::LastBypassTime => Some(seen.last.bypass),
            SiVar::LastReleaseTime => Some(seen.last.release),
            SiVar::MeanFlow => Some(match self.means {
                Some([flow, _]) => flow,
                None => self.model().valve_flow(&self.scaled_state()) * s.q_ref,
            }),
            SiVar::MeanPressure => Some(match self.means {
                Some([_, pressure]) => pressure,
                None => self.port_pressure(&self.scaled_state()),
            }),
            SiVar::Rtol => Some(self.rtol),
            SiVar::Atol => Some(self.atol),
            k if k == F::INPUTS[0] => Some(self.inputs[0]),
            k if k == F::INPUTS[1] => Some(self.inputs[1]),
            _ => si::valve_parameter(&self.valve, key)
                .or_else(|| self.shape.real(key))
                .or_else(|| si::calculated_with_shape(&self.valve, &self.shape, None, key))
                .or_else(|| {
                    F::line_end(&self.inputs)
                        .and_then(|_| CAVITATION_KEYS.get_real(&self.cavitation, key))
                }),
        };
        value.ok_or_else(|| {
            ModelError(format!(
                "{} is not a Real variable",
                crate::components::units::name_of(Self::variables(), key)
            ))
        })
    }

    fn get_integer(&self, key: SiVar) -> Result<i32, ModelError> {
        let seen = self.visible();
        let seat = seen.stop.seat(seen.counts);
        if let Some(v) = self.shape.switch(key) {
            return Ok(v);
        }
        Ok(match key {
            SiVar::Mode => mode_value(seen.mode, seen.contact),
            SiVar::ImpactCount => saturating_i32(seat.impacts),
            SiVar::BypassCount => saturating_i32(seat.bypasses),
            SiVar::ReleaseCount => saturating_i32(seat.releases),
            SiVar::StopImpactCount => saturating_i32(seen.stop.impacts),
            SiVar::StopBypassCount => saturating_i32(seen.stop.bypasses),
            SiVar::StopReleaseCount => saturating_i32(seen.stop.releases),
            SiVar::CavitationSwitch if F::line_end(&self.inputs).is_some() => {
                i32::from(self.cavitation.enabled)
            }
            _ => {
                return Err(crate::components::units::not_integer(
                    Self::variables(),
                    key,
                ));
            }
        })
    }

    fn set_real(&mut self, key: SiVar, value: f64) -> Result<(), ModelError> {
        if let Some(i) = F::INPUTS.iter().position(|k| *k == key) {
            F::check_input(key, value)?;
            self.inputs[i] = value;
            return Ok(());
        }
        match key {
            SiVar::Rtol | SiVar::Atol => {
                si::set_tolerance(&mut self.rtol, &mut self.atol, key, value)
            }
            SiVar::Lift if value < 0.0 => Err(ModelError::from(SiError {
                name: "lift",
                value,
                unit: "m",
                domain: "lift >= 0 m",
            })),
            SiVar::Lift => {
                self.y[0] = value;
                Ok(())
            }
            SiVar::Velocity => {
                self.y[1] = value;
                Ok(())
            }
            SiVar::VapourPressure | SiVar::OutletPressure
                if F::line_end(&self.inputs).is_some() =>
            {
                CAVITATION_KEYS
                    .set_real(F::VARIABLES, &mut self.cavitation, key, value)
                    .unwrap_or(Ok(()))
            }
            _ if si::set_valve_parameter(&mut self.valve, key, value)? => Ok(()),
            _ if self.shape.set_real(key, value)? => Ok(()),
            _ => Err(crate::components::units::not_settable(
                Self::variables(),
                key,
            )),
        }
    }

    fn set_integer(&mut self, key: SiVar, value: i32) -> Result<(), ModelError> {
        if self.shape.set_switch(key, value)? {
            return Ok(());
        }
        let cavitates = F::line_end(&self.inputs).is_some();
        cavitates
            .then(|| CAVITATION_KEYS.set_integer(F::VARIABLES, &mut self.cavitation, key, value))
            .flatten()
            .unwrap_or_else(|| {
                Err(crate::components::units::not_settable(
                    Self::variables(),
                    key,
                ))
            })
    }

    fn initialize(&mut self, time: f64) -> Result<(), ModelError> {
        self.valve.validate()?;
        self.shape.validate(self.valve.discharge_coefficient)?;
        let t_ref = self.scales().t_ref;
        self.stop = StopCounts::default();
        self.vented = 0.0;
        self.means = None;
        self.cavity = 0.0;
        self.last = LastEvents::at(time);
        self.left_limit = None;
        let sim = Simulator::new(
            VentingValve(self.model()),
            time / t_ref,
            self.venting_state(),
            sim_options(self.rtol, self.atol),
        )?;
        self.sim = Some(sim);
        self.sync_from_sim();
        Ok(())
    }

    /// FMI 3.0 event mode: handling the events of an early return makes them visible.
    fn event_update(&mut self, _time: f64) -> Result<EventOutcome, ModelError> {
        self.left_limit = None;
        Ok(EventOutcome::default())
    }

    fn do_step(
        &mut self,
        from: f64,
        to: f64,
        stop_at_event: bool,
    ) -> Result<StepOutcome, ModelError> {
        // Events not handled in Event Mode before the next step count as handled.
        self.left_limit = None;
        // At a floored line end, whether the liquid touches the valve over this step (a
        // cavity then refills within it) or the port stays at the floor.
        let end_kind = self
            .floored_end()
            .map(|(c, zc, floor)| (end_step(c, zc, self.cavity, floor, to - from, |w| w), c, zc));
        let inlet = match (end_kind, self.floored_end()) {
            (Some((step, ..)), Some(end)) => self.floored_inlet(end, Some(step)),
            _ => F::inlet(&self.inputs, &self.scales()),
        };
        let (model, t_ref) = (VentingValve(self.model_with(inlet)), self.scales().t_ref);
        let (vented_before, cavity_before, before) = (self.vented, self.cavity, self.visible());
        let Some(sim) = self.sim.as_mut() else {
            return Err(ModelError("the simulator is not initialized".into()));
        };
        // The inputs of this step (equal ones change nothing: see `set_model`).
        sim.set_model(model);
        let mut events: Vec<Event<3>> = Vec::new();
        let result = if stop_at_event {
            sim.advance_to_event(to / t_ref, &mut events)
                .map(|t| t.map(|t| t * t_ref))
        } else {
            sim.advance_to(to / t_ref, &mut events).map(|()| None)
        };
        self.sync_from_sim();
        for e in &events {
            if e.side == Side::Lower {
                self.last.record(e.kind, e.time * t_ref);
            }
            self.stop.record(e.kind, e.side);
        }
        let event_time = result?;
        // The step ended at the event instant, if it stopped early.
        let end = event_time.unwrap_or(to);
        if let Some((step, c, zc)) = end_kind {
            let floor = self.cavitation.floor();
            self.cavity = match step {
                // The liquid solution with c − Zc·V/h refills V over the whole step.
                EndStep::Liquid { .. } if end >= to => 0.0,
                EndStep::Liquid { .. } => cavity_before * (1.0 - (end - from) / (to - from)),
                // At the floor the valve passes nothing: the cavity takes what leaves the port.
                EndStep::Vapour => cavity_before + (end - from) * (floor - c) / zc,
            };
        }
        if end > from {
            // What left the line: the valve's flow, and the cavity's refilling less its growth.
            let grown = self.cavity - cavity_before;
            let flow = (self.vented - vented_before - grown) / (end - from);
            let pressure = match end_kind {
                Some((EndStep::Vapour, ..)) => self.cavitation.floor(),
                _ => F::mean_pressure(&self.inputs, flow),
            };
            self.means = Some([flow, pressure]);
        }
        if let (Some(_), Some(first)) = (event_time, events.first()) {
            // Every event of the step is at this one instant: before it, the counts and times
            // were those before the step, and the motion that of the first event's left side.
            self.left_limit = Some(Visible {
                y: self.si_motion(&first.before),
                mode: if first.kind == EventKind::Release {
                    Mode::Stick
                } else {
                    Mode::Flight
                },
                contact: first.side,
                ..before
            });
        }
        Ok(StepOutcome {
            events: events.iter().map(|e| self.describe(e)).collect(),
            event_time,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The time of the last event of `kind` among a step's logged events (`<kind> at t = ...:`).
    fn logged(events: &[String], kind: &str) -> Option<f64> {
        events.iter().rev().find_map(|e| {
            let rest = e.strip_prefix(kind)?.strip_prefix(" at t = ")?;
            rest.split(':').next()?.parse().ok()
        })
    }

    #[test]
    fn the_last_event_times_are_those_the_simulator_located() {
        let mut fmu = PortFmu::<PressureDriven>::new(Kind::CoSimulation);
        let t0 = 0.2;
        fmu.set_real(SiVar::InletPressure, 6e5).unwrap();
        fmu.initialize(t0).unwrap();
        let keys = [
            ("impact", SiVar::LastImpactTime),
            ("bypass", SiVar::LastBypassTime),
            ("release", SiVar::LastReleaseTime),
        ];
        for (_, key) in keys {
            assert_eq!(fmu.get_real(key).unwrap(), t0, "{key:?} before any event");
        }
        // The inlet pressure switched between 6 bar and 0 every 10 ms: the valve opens, falls
        // back onto the seat (impacts, the chatter bypass) and is released again.
        let (h, mut seen) = (1e-3, [0; 3]);
        for k in 0..100 {
            let p = if (k / 10) % 2 == 0 { 6e5 } else { 0.0 };
            fmu.set_real(SiVar::InletPressure, p).unwrap();
            let (from, to) = (t0 + k as f64 * h, t0 + (k + 1) as f64 * h);
            let before = keys.map(|(_, key)| fmu.get_real(key).unwrap());
            let out = fmu.do_step(from, to, false).unwrap();
            for (i, (kind, key)) in keys.iter().enumerate() {
                let now = fmu.get_real(*key).unwrap();
                match logged(&out.events, kind) {
                    Some(t) => {
                        assert_eq!(now, t, "{kind} in step {k}");
                        assert!(from <= t && t <= to, "{kind} at {t} outside [{from}, {to}]");
                        seen[i] += 1;
                    }
                    None => assert_eq!(now, before[i], "{kind} changed without an event"),
                }
            }
        }
        assert!(
            seen.iter().all(|n| *n >= 3),
            "steps with impacts, bypasses, releases: {seen:?}"
        );
    }
}

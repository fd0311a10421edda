//! The pump-fed volume (`crate::hydraulics::volume`) as two Co-Simulation FMUs, one per port
//! form:
//! - `PumpedVolume`: a flow port (inputs pump flow and the outflow a valve draws; output the
//!   pressure), the thesis model's volume when it is split from its valve;
//! - `PumpedVolumeTlm`: a line end (inputs pump flow, the line's `c` and `zc`; outputs the port's
//!   mean pressure and flow over the last step, and the volume's pressure).

use serde::{Deserialize, Serialize};

use super::cavitation_rows::{CavitationKeys, cavity_row, outlet_row, switch_row, vapour_row};
use super::units::SI_UNITS as UNITS;
use super::units::{
    CAVITATION, Domain, check, impedance_input, name_of, not_integer, not_settable, si, wave_input,
};
use crate::fmi::description::{Capabilities, Description, Experiment};
use crate::fmi::model_interface::{FmiModel, Kind, ModelError, StepOutcome};
use crate::fmi::variables::{self, Variable, input, output, parameter, time};
use crate::hydraulics::cavitation::Cavitation;
use crate::hydraulics::line::{LineParams, Port, TlmEnd};
use crate::hydraulics::volume::{PumpedVolume, VolumeParams};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    Time,
    Volume,
    BulkModulus,
    InitialPressure,
    PumpFlow,
    Outflow,
    C,
    Zc,
    P,
    Q,
    Pressure,
    StoredVolume,
    Pumped,
    CavitationSwitch,
    VapourPressure,
    OutletPressure,
    CavityVolume,
}

const V: VolumeParams = VolumeParams::DEFAULT;

const VOLUME_ROW: Variable<Var> = si(
    parameter(Var::Volume, "volume", 1, V.volume, "volume V (> 0)"),
    "m3",
);
const BULK_ROW: Variable<Var> = si(
    parameter(
        Var::BulkModulus,
        "bulk_modulus",
        2,
        V.bulk_modulus,
        "effective bulk modulus of fluid and walls E (> 0)",
    ),
    "Pa",
);
const INITIAL_ROW: Variable<Var> = si(
    parameter(
        Var::InitialPressure,
        "initial_pressure",
        3,
        0.0,
        "pressure at the start (gauge)",
    ),
    "Pa",
);
const PUMP_ROW: Variable<Var> = si(
    input(
        Var::PumpFlow,
        "pump_flow",
        4,
        1e-4,
        "pump flow Q into the volume",
    ),
    "m3/s",
);
const STORED_ROW: Variable<Var> = si(
    output(
        Var::StoredVolume,
        "stored_volume",
        20,
        &[],
        "fluid stored by compression (V/E)*p, less the vapour cavity",
    ),
    "m3",
);
const PUMPED_ROW: Variable<Var> = si(
    output(
        Var::Pumped,
        "pumped",
        21,
        &[],
        "volume the pump delivered so far",
    ),
    "m3",
);

// Column separation in the volume (DVCM, hydraulics.md §7), as the line FMU has it.
const CAVITATION_ROW: Variable<Var> = switch_row(
    Var::CavitationSwitch,
    30,
    "column separation in the volume: off, or on (pressure floored at vapour_pressure - outlet_pressure, a vapour cavity taking up the flow)",
);
const VAPOUR_ROW: Variable<Var> = vapour_row(Var::VapourPressure, 31);
const OUTLET_ROW: Variable<Var> = outlet_row(Var::OutletPressure, 32);
const CAVITY_ROW: Variable<Var> = cavity_row(
    Var::CavityVolume,
    33,
    "vapour cavity in the volume after the last step",
);
const CAVITATION_KEYS: CavitationKeys<Var> = CavitationKeys {
    switch: Var::CavitationSwitch,
    vapour: Var::VapourPressure,
    outlet: Var::OutletPressure,
};

/// `PumpedVolume`: the flow-port form.
pub const FLOW_VARIABLES: &[Variable<Var>] = &[
    time(Var::Time, 0),
    VOLUME_ROW,
    BULK_ROW,
    INITIAL_ROW,
    PUMP_ROW,
    si(
        input(
            Var::Outflow,
            "outflow",
            5,
            0.0,
            "flow drawn from the volume (held over a step)",
        ),
        "m3/s",
    ),
    si(
        output(Var::Pressure, "p", 10, &[], "pressure of the volume"),
        "Pa",
    ),
    STORED_ROW,
    PUMPED_ROW,
    CAVITATION_ROW,
    VAPOUR_ROW,
    OUTLET_ROW,
    CAVITY_ROW,
];

/// `PumpedVolumeTlm`: the line-end form.
pub const TLM_VARIABLES: &[Variable<Var>] = &[
    time(Var::Time, 0),
    VOLUME_ROW,
    BULK_ROW,
    INITIAL_ROW,
    PUMP_ROW,
    wave_input(Var::C, 6, 0.0),
    impedance_input(Var::Zc, 7),
    si(
        output(
            Var::P,
            "p",
            11,
            &[Var::C, Var::Zc],
            "mean port pressure over the last step",
        ),
        "Pa",
    ),
    si(
        output(
            Var::Q,
            "q",
            12,
            &[Var::C, Var::Zc],
            "mean flow into the line over the last step, (p - c)/zc",
        ),
        "m3/s",
    ),
    si(
        output(
            Var::Pressure,
            "pressure",
            13,
            &[],
            "pressure of the volume now",
        ),
        "Pa",
    ),
    STORED_ROW,
    PUMPED_ROW,
    CAVITATION_ROW,
    VAPOUR_ROW,
    OUTLET_ROW,
    CAVITY_ROW,
];

const CAPABILITIES: Capabilities = Capabilities {
    model_exchange: false,
    co_simulation: true,
    directional_derivatives: false,
    event_mode: false,
    variable_step_size: true,
};

const EXPERIMENT: Experiment = Experiment {
    start_time: 0.0,
    stop_time: 1.0,
    tolerance: 1e-10,
    step_size: 5e-4,
};

pub const FLOW_DESCRIPTION: Description = Description {
    model_name: "PumpedVolume",
    model_identifier: "PumpedVolume",
    description: "Pump-fed compliant volume with a flow port: (V/E) p' = Q - outflow",
    capabilities: CAPABILITIES,
    default_experiment: EXPERIMENT,
    units: UNITS,
    enumerations: &[CAVITATION],
};

pub const TLM_DESCRIPTION: Description = Description {
    model_name: "PumpedVolumeTlm",
    model_identifier: "PumpedVolumeTlm",
    description: "Pump-fed compliant volume at the end of a TLM line: (V/E) p' = Q - (p - c)/Zc, solved exactly",
    capabilities: CAPABILITIES,
    default_experiment: EXPERIMENT,
    units: UNITS,
    enumerations: &[CAVITATION],
};

/// The port form of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
enum Form {
    Flow,
    Tlm,
}

/// What both forms hold: the volume, its parameters before initialization, its port inputs.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct VolumeFmu {
    params: VolumeParams,
    initial_pressure: f64,
    pump_flow: f64,
    cavitation: Cavitation,
    outflow: f64,
    c: f64,
    zc: f64,
    volume: Option<PumpedVolume>,
    last: Option<Port>,
}

/// The variable table of a form (for the names and units in messages).
fn table(form: Form) -> &'static [Variable<Var>] {
    match form {
        Form::Flow => FLOW_VARIABLES,
        Form::Tlm => TLM_VARIABLES,
    }
}

/// The domain of each Real a form lets an importer set, checked when it is set.
fn domain(form: Form, key: Var) -> Option<Domain> {
    match (form, key) {
        (_, Var::Volume | Var::BulkModulus) | (Form::Tlm, Var::Zc) => Some(Domain::Positive),
        (_, Var::InitialPressure | Var::PumpFlow)
        | (Form::Flow, Var::Outflow)
        | (Form::Tlm, Var::C) => Some(Domain::Finite),
        _ => None,
    }
}

impl VolumeFmu {
    fn new(form: Form, vars: &'static [Variable<Var>]) -> Self {
        let start = |key| variables::start(vars, key);
        Self {
            params: VolumeParams {
                volume: start(Var::Volume),
                bulk_modulus: start(Var::BulkModulus),
            },
            initial_pressure: start(Var::InitialPressure),
            pump_flow: start(Var::PumpFlow),
            cavitation: CAVITATION_KEYS.start(vars),
            outflow: if form == Form::Flow {
                start(Var::Outflow)
            } else {
                0.0
            },
            c: if form == Form::Tlm {
                start(Var::C)
            } else {
                0.0
            },
            zc: LineParams::DEFAULT.impedance(),
            volume: None,
            last: None,
        }
    }

    /// The volume now, or before initialization the one the parameters describe.
    fn volume(&self) -> Result<PumpedVolume, ModelError> {
        match self.volume {
            Some(v) => Ok(v),
            None => Ok(PumpedVolume::with_cavitation(
                self.params,
                self.initial_pressure,
                self.pump_flow,
                self.cavitation,
            )?),
        }
    }

    fn get_real(&self, form: Form, key: Var) -> Result<f64, ModelError> {
        if let Some(value) = CAVITATION_KEYS.get_real(&self.cavitation, key) {
            return Ok(value);
        }
        Ok(match (form, key) {
            (_, Var::Volume) => self.params.volume,
            (_, Var::BulkModulus) => self.params.bulk_modulus,
            (_, Var::InitialPressure) => self.initial_pressure,
            (_, Var::PumpFlow) => self.pump_flow,
            (Form::Flow, Var::Outflow) => self.outflow,
            (Form::Tlm, Var::C) => self.c,
            (Form::Tlm, Var::Zc) => self.zc,
            (Form::Tlm, Var::P) => self.port()?.pressure,
            (Form::Tlm, Var::Q) => self.port()?.flow,
            (_, Var::Pressure) => self.volume()?.pressure(),
            (_, Var::StoredVolume) => self.volume()?.stored_volume(),
            (_, Var::Pumped) => self.volume()?.pumped(),
            (_, Var::CavityVolume) => self.volume()?.cavity(),
            _ => {
                return Err(ModelError(format!(
                    "{} is not read through getReal",
                    name_of(table(form), key)
                )));
            }
        })
    }

    fn port(&self) -> Result<Port, ModelError> {
        match self.last {
            Some(port) => Ok(port),
            None => Ok(self.volume()?.port(self.c, self.zc)),
        }
    }

    fn set_real(&mut self, form: Form, key: Var, value: f64) -> Result<(), ModelError> {
        if let Some(done) = CAVITATION_KEYS.set_real(table(form), &mut self.cavitation, key, value)
        {
            return done;
        }
        let Some(domain) = domain(form, key) else {
            return Err(not_settable(table(form), key));
        };
        check(table(form), key, value, domain)?;
        match key {
            Var::Volume => self.params.volume = value,
            Var::BulkModulus => self.params.bulk_modulus = value,
            Var::InitialPressure => self.initial_pressure = value,
            Var::PumpFlow => {
                if let Some(v) = self.volume.as_mut() {
                    v.set_pump_flow(value)?;
                }
                self.pump_flow = value;
            }
            Var::Outflow => self.outflow = value,
            Var::C => self.c = value,
            Var::Zc => self.zc = value,
            _ => return Err(not_settable(table(form), key)),
        }
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.volume = Some(PumpedVolume::with_cavitation(
            self.params,
            self.initial_pressure,
            self.pump_flow,
            self.cavitation,
        )?);
        self.last = None;
        Ok(())
    }

    fn do_step(&mut self, form: Form, h: f64) -> Result<(), ModelError> {
        let Some(volume) = self.volume.as_mut() else {
            return Err(ModelError("the volume is not initialized".into()));
        };
        let mut next = *volume;
        match form {
            Form::Flow => {
                next.advance_flow(self.outflow, h)?;
            }
            Form::Tlm => self.last = Some(next.advance(self.c, self.zc, h)?),
        }
        *volume = next;
        Ok(())
    }
}

macro_rules! volume_fmu {
    ($name:ident, $form:expr, $vars:expr, $description:expr) => {
        #[derive(Debug, Clone, Serialize, Deserialize)]
        pub struct $name(VolumeFmu);

        impl FmiModel for $name {
            type Key = Var;
            const MODEL_VERSION: &'static str = env!("CARGO_PKG_VERSION");
            const NUMBER_OF_STATES: usize = 0;
            const NUMBER_OF_EVENT_INDICATORS: usize = 0;

            fn variables() -> &'static [Variable<Var>] {
                $vars
            }
            fn description() -> &'static Description {
                &$description
            }
            fn new(_kind: Kind) -> Self {
                Self(VolumeFmu::new($form, $vars))
            }
            fn get_real(&self, key: Var) -> Result<f64, ModelError> {
                self.0.get_real($form, key)
            }
            fn get_integer(&self, key: Var) -> Result<i32, ModelError> {
                CAVITATION_KEYS
                    .get_integer(&self.0.cavitation, key)
                    .ok_or_else(|| not_integer($vars, key))
            }
            fn set_real(&mut self, key: Var, value: f64) -> Result<(), ModelError> {
                self.0.set_real($form, key, value)
            }
            fn set_integer(&mut self, key: Var, value: i32) -> Result<(), ModelError> {
                CAVITATION_KEYS
                    .set_integer($vars, &mut self.0.cavitation, key, value)
                    .unwrap_or_else(|| Err(not_settable($vars, key)))
            }
            fn initialize(&mut self, _time: f64) -> Result<(), ModelError> {
                self.0.initialize()
            }
            fn do_step(
                &mut self,
                from: f64,
                to: f64,
                _stop: bool,
            ) -> Result<StepOutcome, ModelError> {
                self.0.do_step($form, to - from)?;
                Ok(StepOutcome::default())
            }
        }
    };
}

volume_fmu!(
    PumpedVolumeFmu,
    Form::Flow,
    FLOW_VARIABLES,
    FLOW_DESCRIPTION
);
volume_fmu!(
    PumpedVolumeTlmFmu,
    Form::Tlm,
    TLM_VARIABLES,
    TLM_DESCRIPTION
);

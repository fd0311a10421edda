//! What the SI FMUs share: one key enum for all of them, the rows of their common variables
//! (the valve's physical parameters, the calculated groups and scales, the mechanical outputs)
//! with their units, and the binding of those keys to `crate::hydraulics::PoppetValve`. Each
//! FMU's table picks its rows from here; a key has the same value reference in every SI FMU.
//!
//! Defaults are the worked example of hydraulics.md §2 (illustrative, not from a data sheet).

use crate::fmi::model_interface::ModelError;
use crate::fmi::variables::{
    Variability, Variable, calculated_parameter, counter, enumeration, input, output, output_state,
    parameter, time, with_unit,
};
use serde::{Deserialize, Serialize};

use crate::hydraulics::scaling::{self, Scales};
use crate::hydraulics::si_params::SiShape;
use crate::hydraulics::{PoppetValve, SiError, VolumeValve};
use crate::solver::Tolerances;

use super::units::{MODE, SWITCH, enumeration_parameter, si};

/// Every quantity of an SI FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SiVar {
    Time,
    Mass,
    Stiffness,
    Damping,
    SetPressure,
    SeatDiameter,
    DischargeCoefficient,
    Density,
    Restitution,
    BypassTolerance,
    BulkModulus,
    Volume,
    Rtol,
    Atol,
    Kappa,
    Delta,
    Beta,
    R,
    TRef,
    XRef,
    PRef,
    QRef,
    Precompression,
    PumpFlow,
    InletPressure,
    BackPressure,
    Wave,
    Impedance,
    Lift,
    Velocity,
    Pressure,
    DerLift,
    DerVelocity,
    DerPressure,
    ValveFlow,
    VentedVolume,
    MeanFlow,
    MeanPressure,
    Q,
    Mode,
    ImpactCount,
    BypassCount,
    ReleaseCount,
    LastImpactTime,
    LastBypassTime,
    LastReleaseTime,
    ImpactIndicator,
    ReleaseIndicator,
    // A real valve (hydraulics.md §6).
    LiftStop,
    MaxLift,
    StopRestitution,
    AreaCoefficient1,
    AreaCoefficient2,
    AreaCoefficient3,
    AreaCapped,
    AreaCap,
    DischargeCoefficient1,
    DischargeCoefficient2,
    Y1Max,
    StopImpactCount,
    StopBypassCount,
    StopReleaseCount,
    // Column separation at the TLM valve's port (rows from `super::cavitation_rows`).
    CavitationSwitch,
    VapourPressure,
    OutletPressure,
    CavityVolume,
}

const EX: PoppetValve = PoppetValve::EXAMPLE;
const EXV: VolumeValve = VolumeValve::EXAMPLE;
const T: Tolerances = Tolerances::DEFAULT;

const fn shown(v: Variable<SiVar>, unit: &'static str, display: &'static str) -> Variable<SiVar> {
    with_unit(v, unit, Some(display))
}

pub const TIME: Variable<SiVar> = si(time(SiVar::Time, 0), "s");

// The valve's parameters (hydraulics.md §1).
pub const MASS: Variable<SiVar> = si(
    parameter(
        SiVar::Mass,
        "mass",
        1,
        EX.mass,
        "moving mass m: plug plus about a third of the spring (> 0; illustrative)",
    ),
    "kg",
);
pub const STIFFNESS: Variable<SiVar> = si(
    parameter(
        SiVar::Stiffness,
        "stiffness",
        2,
        EX.stiffness,
        "spring stiffness k (> 0; illustrative)",
    ),
    "N/m",
);
pub const DAMPING: Variable<SiVar> = si(
    parameter(
        SiVar::Damping,
        "damping",
        3,
        EX.damping,
        "viscous damping c (>= 0; illustrative: gives kappa = 1.25)",
    ),
    "N.s/m",
);
pub const SET_PRESSURE: Variable<SiVar> = shown(
    parameter(
        SiVar::SetPressure,
        "set_pressure",
        4,
        EX.set_pressure,
        "set pressure p_set = k*x0/A (> 0; illustrative)",
    ),
    "Pa",
    "bar",
);
pub const SEAT_DIAMETER: Variable<SiVar> = shown(
    parameter(
        SiVar::SeatDiameter,
        "seat_diameter",
        5,
        EX.seat_diameter,
        "seat diameter D; the pressure acts on A = pi*D^2/4 (> 0; illustrative)",
    ),
    "m",
    "mm",
);
pub const DISCHARGE_COEFFICIENT: Variable<SiVar> = si(
    parameter(
        SiVar::DischargeCoefficient,
        "discharge_coefficient",
        6,
        EX.discharge_coefficient,
        "discharge coefficient Cd of the annular curtain (0 < Cd <= 1; illustrative)",
    ),
    "1",
);
pub const DENSITY: Variable<SiVar> = si(
    parameter(
        SiVar::Density,
        "density",
        7,
        EX.density,
        "fluid density rho (> 0; water)",
    ),
    "kg/m3",
);
pub const RESTITUTION: Variable<SiVar> = si(
    parameter(
        SiVar::Restitution,
        "restitution",
        8,
        EX.restitution,
        "coefficient of restitution r at the seat (0 < r < 1; model.md)",
    ),
    "1",
);
pub const BYPASS_TOLERANCE: Variable<SiVar> = si(
    parameter(
        SiVar::BypassTolerance,
        "bypass_tolerance",
        9,
        EX.bypass_tolerance,
        "tolerance epsilon of the chatter bypass test, in the scaled variables (> 0; model.md)",
    ),
    "1",
);
pub const BULK_MODULUS: Variable<SiVar> = shown(
    parameter(
        SiVar::BulkModulus,
        "bulk_modulus",
        10,
        EXV.bulk_modulus,
        "effective bulk modulus E of fluid and walls (> 0; water)",
    ),
    "Pa",
    "bar",
);
pub const VOLUME: Variable<SiVar> = shown(
    parameter(
        SiVar::Volume,
        "volume",
        11,
        EXV.volume,
        "volume V upstream of the valve (> 0; illustrative: gives beta = 20)",
    ),
    "m3",
    "l",
);
pub const RTOL: Variable<SiVar> = si(
    parameter(
        SiVar::Rtol,
        "rtol",
        12,
        T.rtol,
        "relative tolerance of the internal solver (Co-Simulation)",
    ),
    "1",
);
pub const ATOL: Variable<SiVar> = si(
    parameter(
        SiVar::Atol,
        "atol",
        13,
        T.atol,
        "absolute tolerance of the internal solver, in the scaled variables (Co-Simulation)",
    ),
    "1",
);

// Where the valve sits on the thesis's diagrams, and how to convert (hydraulics.md §2).
pub const KAPPA: Variable<SiVar> = si(
    calculated_parameter(
        SiVar::Kappa,
        "kappa",
        20,
        "dimensionless damping c/sqrt(k*m)",
    ),
    "1",
);
pub const DELTA: Variable<SiVar> = si(
    calculated_parameter(
        SiVar::Delta,
        "delta",
        21,
        "dimensionless precompression x0/x_ref (10 by the convention x_ref = x0/10)",
    ),
    "1",
);
pub const BETA: Variable<SiVar> = si(
    calculated_parameter(
        SiVar::Beta,
        "beta",
        22,
        "dimensionless compliance E*q_ref*t_ref/(V*p_ref)",
    ),
    "1",
);
pub const R: Variable<SiVar> = si(
    calculated_parameter(SiVar::R, "r", 23, "restitution (unchanged by the scaling)"),
    "1",
);
pub const T_REF: Variable<SiVar> = shown(
    calculated_parameter(SiVar::TRef, "t_ref", 24, "time scale sqrt(m/k)"),
    "s",
    "ms",
);
pub const X_REF: Variable<SiVar> = shown(
    calculated_parameter(SiVar::XRef, "x_ref", 25, "length scale x0/10"),
    "m",
    "mm",
);
pub const P_REF: Variable<SiVar> = shown(
    calculated_parameter(SiVar::PRef, "p_ref", 26, "pressure scale k*x_ref/A"),
    "Pa",
    "bar",
);
pub const Q_REF: Variable<SiVar> = shown(
    calculated_parameter(
        SiVar::QRef,
        "q_ref",
        27,
        "flow scale Cq*x_ref*sqrt(p_ref), Cq = Cd*pi*D*sqrt(2/rho)",
    ),
    "m3/s",
    "l/min",
);
pub const PRECOMPRESSION: Variable<SiVar> = shown(
    calculated_parameter(
        SiVar::Precompression,
        "precompression",
        28,
        "spring precompression x0 = p_set*A/k",
    ),
    "m",
    "mm",
);

// Outputs every SI FMU has.
pub const MODE_ROW: Variable<SiVar> = enumeration(
    SiVar::Mode,
    "mode",
    51,
    MODE.name,
    "flight (off the seat and the stop), stick (resting on the seat) or at_stop (resting against the lift stop)",
);
pub const IMPACT_COUNT: Variable<SiVar> = counter(
    SiVar::ImpactCount,
    "impact_count",
    52,
    "number of ordinary impacts so far",
);
pub const BYPASS_COUNT: Variable<SiVar> = counter(
    SiVar::BypassCount,
    "bypass_count",
    53,
    "number of chatter bypasses so far",
);
pub const RELEASE_COUNT: Variable<SiVar> = counter(
    SiVar::ReleaseCount,
    "release_count",
    54,
    "number of releases from the seat so far",
);

// A real valve's shape (hydraulics.md §6), with y = x/max_lift: the lift stop, the effective-area
// factor f(x) = min(area_cap, 1 + a1*y + a2*y^2 + a3*y^3) of the pressure force and the discharge
// coefficient Cd(x) = b0 + b1*y + b2*y^2 (b0 = discharge_coefficient). The defaults are the thesis
// valve: no stop, f = 1, constant Cd. A stop or cap switched off keeps its value, unused.
const SH: ShapeSettings = ShapeSettings::THESIS;

pub const LIFT_STOP: Variable<SiVar> = enumeration_parameter(
    SiVar::LiftStop,
    "lift_stop",
    80,
    SWITCH.name,
    0,
    "whether the plug has a lift stop at max_lift (off: the thesis valve, no stop)",
);
pub const MAX_LIFT: Variable<SiVar> = shown(
    parameter(
        SiVar::MaxLift,
        "max_lift",
        81,
        SH.max_lift,
        "lift stop x_max (> 0), used with lift_stop = on; also the scale of y = x/max_lift in f and Cd",
    ),
    "m",
    "mm",
);
pub const STOP_RESTITUTION: Variable<SiVar> = si(
    parameter(
        SiVar::StopRestitution,
        "stop_restitution",
        82,
        SH.stop_restitution,
        "coefficient of restitution r_s at the lift stop (0 < r_s < 1)",
    ),
    "1",
);
pub const AREA_COEFFICIENT_1: Variable<SiVar> = si(
    parameter(
        SiVar::AreaCoefficient1,
        "area_coefficient_1",
        83,
        SH.area_coefficients[0],
        "a1 of the effective-area factor f = 1 + a1*y + a2*y^2 + a3*y^3 (needs lift_stop = on; f > 0 on [0, max_lift])",
    ),
    "1",
);
pub const AREA_COEFFICIENT_2: Variable<SiVar> = si(
    parameter(
        SiVar::AreaCoefficient2,
        "area_coefficient_2",
        84,
        SH.area_coefficients[1],
        "a2 of the effective-area factor (needs lift_stop = on)",
    ),
    "1",
);
pub const AREA_COEFFICIENT_3: Variable<SiVar> = si(
    parameter(
        SiVar::AreaCoefficient3,
        "area_coefficient_3",
        85,
        SH.area_coefficients[2],
        "a3 of the effective-area factor (needs lift_stop = on)",
    ),
    "1",
);
pub const AREA_CAPPED: Variable<SiVar> = enumeration_parameter(
    SiVar::AreaCapped,
    "area_capped",
    86,
    SWITCH.name,
    0,
    "whether the effective-area factor is capped at area_cap (off: no cap)",
);
pub const AREA_CAP: Variable<SiVar> = si(
    parameter(
        SiVar::AreaCap,
        "area_cap",
        87,
        SH.area_cap,
        "cap f_max of the effective-area factor (>= 1), used with area_capped = on",
    ),
    "1",
);
pub const DISCHARGE_COEFFICIENT_1: Variable<SiVar> = si(
    parameter(
        SiVar::DischargeCoefficient1,
        "discharge_coefficient_1",
        88,
        SH.discharge_coefficients[0],
        "b1 of the discharge coefficient Cd = b0 + b1*y + b2*y^2, b0 = discharge_coefficient (needs lift_stop = on; Cd > 0 on [0, max_lift])",
    ),
    "1",
);
pub const DISCHARGE_COEFFICIENT_2: Variable<SiVar> = si(
    parameter(
        SiVar::DischargeCoefficient2,
        "discharge_coefficient_2",
        89,
        SH.discharge_coefficients[1],
        "b2 of the discharge coefficient (needs lift_stop = on)",
    ),
    "1",
);
pub const Y1_MAX: Variable<SiVar> = si(
    calculated_parameter(
        SiVar::Y1Max,
        "y1_max",
        90,
        "scaled lift stop max_lift/x_ref (the stop with lift_stop = on)",
    ),
    "1",
);
pub const STOP_IMPACT_COUNT: Variable<SiVar> = counter(
    SiVar::StopImpactCount,
    "stop_impact_count",
    91,
    "number of ordinary impacts at the lift stop so far (impact_count counts the seat's)",
);
pub const STOP_BYPASS_COUNT: Variable<SiVar> = counter(
    SiVar::StopBypassCount,
    "stop_bypass_count",
    92,
    "number of chatter bypasses at the lift stop (entering at_stop) so far",
);
pub const STOP_RELEASE_COUNT: Variable<SiVar> = counter(
    SiVar::StopReleaseCount,
    "stop_release_count",
    93,
    "number of releases from the lift stop so far",
);

/// The shape as an FMU holds it: the switches and the values behind them (a stop or cap
/// switched off keeps its value). [`ShapeSettings::si_shape`] is the physics' form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShapeSettings {
    pub lift_stop: bool,
    pub max_lift: f64,
    pub stop_restitution: f64,
    pub area_coefficients: [f64; 3],
    pub area_capped: bool,
    pub area_cap: f64,
    pub discharge_coefficients: [f64; 2],
}

impl ShapeSettings {
    /// The thesis valve (switches off) with the values a switch turns on: a 10 mm stop
    /// (illustrative, as hydraulics.md §6's worked case) and a cap of 2.
    pub const THESIS: ShapeSettings = ShapeSettings {
        lift_stop: false,
        max_lift: 0.01,
        stop_restitution: SiShape::THESIS.stop_restitution,
        area_coefficients: SiShape::THESIS.area_coefficients,
        area_capped: false,
        area_cap: 2.0,
        discharge_coefficients: SiShape::THESIS.discharge_coefficients,
    };

    /// The physics' shape: infinite stop and cap where switched off.
    pub fn si_shape(&self) -> SiShape {
        SiShape {
            max_lift: if self.lift_stop {
                self.max_lift
            } else {
                f64::INFINITY
            },
            stop_restitution: self.stop_restitution,
            area_coefficients: self.area_coefficients,
            area_cap: if self.area_capped {
                self.area_cap
            } else {
                f64::INFINITY
            },
            discharge_coefficients: self.discharge_coefficients,
        }
    }

    /// The value of a Real shape parameter; `None` for other keys.
    pub fn real(&self, key: SiVar) -> Option<f64> {
        Some(match key {
            SiVar::MaxLift => self.max_lift,
            SiVar::StopRestitution => self.stop_restitution,
            SiVar::AreaCoefficient1 => self.area_coefficients[0],
            SiVar::AreaCoefficient2 => self.area_coefficients[1],
            SiVar::AreaCoefficient3 => self.area_coefficients[2],
            SiVar::AreaCap => self.area_cap,
            SiVar::DischargeCoefficient1 => self.discharge_coefficients[0],
            SiVar::DischargeCoefficient2 => self.discharge_coefficients[1],
            _ => return None,
        })
    }

    /// The value of a switch (0 off, 1 on); `None` for other keys.
    pub fn switch(&self, key: SiVar) -> Option<i32> {
        match key {
            SiVar::LiftStop => Some(i32::from(self.lift_stop)),
            SiVar::AreaCapped => Some(i32::from(self.area_capped)),
            _ => None,
        }
    }

    /// Sets a Real shape parameter, checking its own domain (the conditions that involve
    /// several, f > 0 and Cd > 0 on [0, max_lift], at [`ShapeSettings::validate`]);
    /// `Ok(false)` for a key that is not one.
    pub fn set_real(&mut self, key: SiVar, value: f64) -> Result<bool, ModelError> {
        let refuse = |name, unit, domain| {
            Err(ModelError::from(SiError {
                name,
                value,
                unit,
                domain,
            }))
        };
        let slot = match key {
            SiVar::MaxLift if !(value.is_finite() && value > 0.0) => {
                return refuse("max_lift", "m", "max_lift > 0 m");
            }
            SiVar::StopRestitution if !(value > 0.0 && value < 1.0) => {
                return refuse("stop_restitution", "1", "0 < stop_restitution < 1");
            }
            SiVar::AreaCap if !(value.is_finite() && value >= 1.0) => {
                return refuse("area_cap", "1", "area_cap >= 1");
            }
            SiVar::MaxLift => &mut self.max_lift,
            SiVar::StopRestitution => &mut self.stop_restitution,
            SiVar::AreaCoefficient1 => &mut self.area_coefficients[0],
            SiVar::AreaCoefficient2 => &mut self.area_coefficients[1],
            SiVar::AreaCoefficient3 => &mut self.area_coefficients[2],
            SiVar::AreaCap => &mut self.area_cap,
            SiVar::DischargeCoefficient1 => &mut self.discharge_coefficients[0],
            SiVar::DischargeCoefficient2 => &mut self.discharge_coefficients[1],
            _ => return Ok(false),
        };
        if !value.is_finite() {
            return Err(ModelError(format!(
                "{key:?} = {value} is not a finite number"
            )));
        }
        *slot = value;
        Ok(true)
    }

    /// Sets a switch (0 off, 1 on); `Ok(false)` for a key that is not one.
    pub fn set_switch(&mut self, key: SiVar, value: i32) -> Result<bool, ModelError> {
        let (slot, name) = match key {
            SiVar::LiftStop => (&mut self.lift_stop, "lift_stop"),
            SiVar::AreaCapped => (&mut self.area_capped, "area_capped"),
            _ => return Ok(false),
        };
        *slot = super::units::item_of(&SWITCH, name, value)?.value == 1;
        Ok(true)
    }

    /// The whole shape's domain with the closed-valve discharge coefficient `b0`
    /// (`SiShape::validate`: the parameter, its value and unit), and that polynomials are
    /// only given with a stop (they are in y = x/max_lift).
    pub fn validate(&self, b0: f64) -> Result<(), ModelError> {
        if !self.lift_stop {
            let given = [
                ("area_coefficient_1", self.area_coefficients[0]),
                ("area_coefficient_2", self.area_coefficients[1]),
                ("area_coefficient_3", self.area_coefficients[2]),
                ("discharge_coefficient_1", self.discharge_coefficients[0]),
                ("discharge_coefficient_2", self.discharge_coefficients[1]),
            ];
            if let Some((name, value)) = given.iter().find(|(_, v)| *v != 0.0) {
                return Err(ModelError(format!(
                    "{name} = {value} needs lift_stop = on: the polynomials are in y = x/max_lift"
                )));
            }
        }
        self.si_shape().validate(b0).map_err(ModelError::from)
    }

    /// The settings of a physics' shape (switched off where infinite; the values behind an
    /// off switch are the defaults').
    pub fn of(shape: &SiShape) -> Self {
        let mut out = ShapeSettings {
            stop_restitution: shape.stop_restitution,
            area_coefficients: shape.area_coefficients,
            discharge_coefficients: shape.discharge_coefficients,
            ..Self::THESIS
        };
        if shape.max_lift.is_finite() {
            (out.lift_stop, out.max_lift) = (true, shape.max_lift);
        }
        if shape.area_cap.is_finite() {
            (out.area_capped, out.area_cap) = (true, shape.area_cap);
        }
        out
    }
}

impl Default for ShapeSettings {
    fn default() -> Self {
        Self::THESIS
    }
}

/// The time (s) of the last event of a kind, a discrete output that changes only at a
/// communication point (the time is the event's inside the step, from the simulator's event
/// location). Before the first such event it is the initialization time; the event's counter
/// (still 0 then) tells the two apart.
const fn event_time(
    key: SiVar,
    name: &'static str,
    vr: u32,
    description: &'static str,
) -> Variable<SiVar> {
    shown(
        Variable {
            variability: Variability::Discrete,
            ..output(key, name, vr, &[], description)
        },
        "s",
        "ms",
    )
}

pub const LAST_IMPACT_TIME: Variable<SiVar> = event_time(
    SiVar::LastImpactTime,
    "last_impact_time",
    58,
    "time of the last ordinary impact (the one impact_count counts); the initialization time before the first",
);
pub const LAST_BYPASS_TIME: Variable<SiVar> = event_time(
    SiVar::LastBypassTime,
    "last_bypass_time",
    59,
    "time of the last chatter bypass (entering stick); the initialization time before the first",
);
pub const LAST_RELEASE_TIME: Variable<SiVar> = event_time(
    SiVar::LastReleaseTime,
    "last_release_time",
    62,
    "time of the last release from the seat; the initialization time before the first",
);

/// The lift and velocity as output states (start on the seat, at rest).
pub const LIFT: Variable<SiVar> = shown(
    output_state(
        SiVar::Lift,
        "lift",
        40,
        0.0,
        4e-6,
        "plug lift x above the seat (>= 0)",
    ),
    "m",
    "mm",
);
pub const VELOCITY: Variable<SiVar> = shown(
    output_state(
        SiVar::Velocity,
        "velocity",
        41,
        0.0,
        0.0176,
        "plug velocity v",
    ),
    "m/s",
    "mm/s",
);

/// An input row with a unit.
pub const fn si_input(
    key: SiVar,
    name: &'static str,
    vr: u32,
    start: f64,
    unit: &'static str,
    display: &'static str,
    description: &'static str,
) -> Variable<SiVar> {
    shown(input(key, name, vr, start, description), unit, display)
}

/// A continuous output row with a unit.
pub const fn si_output(
    key: SiVar,
    name: &'static str,
    vr: u32,
    depends_on: &'static [SiVar],
    unit: &'static str,
    display: &'static str,
    description: &'static str,
) -> Variable<SiVar> {
    shown(
        output(key, name, vr, depends_on, description),
        unit,
        display,
    )
}

/// A valve parameter of `v` by key; `None` for other keys.
pub fn valve_parameter(v: &PoppetValve, key: SiVar) -> Option<f64> {
    Some(match key {
        SiVar::Mass => v.mass,
        SiVar::Stiffness => v.stiffness,
        SiVar::Damping => v.damping,
        SiVar::SetPressure => v.set_pressure,
        SiVar::SeatDiameter => v.seat_diameter,
        SiVar::DischargeCoefficient => v.discharge_coefficient,
        SiVar::Density => v.density,
        SiVar::Restitution => v.restitution,
        SiVar::BypassTolerance => v.bypass_tolerance,
        _ => return None,
    })
}

/// Sets a valve parameter on a copy, validates it, keeps it only if valid; `Ok(false)` for a
/// key that is not a valve parameter.
pub fn set_valve_parameter(
    v: &mut PoppetValve,
    key: SiVar,
    value: f64,
) -> Result<bool, ModelError> {
    let mut copy = *v;
    let slot = match key {
        SiVar::Mass => &mut copy.mass,
        SiVar::Stiffness => &mut copy.stiffness,
        SiVar::Damping => &mut copy.damping,
        SiVar::SetPressure => &mut copy.set_pressure,
        SiVar::SeatDiameter => &mut copy.seat_diameter,
        SiVar::DischargeCoefficient => &mut copy.discharge_coefficient,
        SiVar::Density => &mut copy.density,
        SiVar::Restitution => &mut copy.restitution,
        SiVar::BypassTolerance => &mut copy.bypass_tolerance,
        _ => return Ok(false),
    };
    *slot = value;
    copy.validate()?;
    *v = copy;
    Ok(true)
}

/// A calculated parameter (groups and scales, convention x_ref = x0/10) by key; β needs the
/// volume and is `None` without one, y1_max the shape.
pub fn calculated_with_shape(
    v: &PoppetValve,
    shape: &ShapeSettings,
    volume: Option<(f64, f64)>,
    key: SiVar,
) -> Option<f64> {
    if key == SiVar::Y1Max {
        return Some(shape.max_lift / Scales::of(v).x_ref);
    }
    calculated(v, volume, key)
}

/// A calculated parameter (groups and scales, convention x_ref = x0/10) by key; β needs the
/// volume and is `None` without one.
pub fn calculated(v: &PoppetValve, volume: Option<(f64, f64)>, key: SiVar) -> Option<f64> {
    let s = Scales::of(v);
    let (kappa, delta) = scaling::valve_groups(v, &s);
    Some(match key {
        SiVar::Kappa => kappa,
        SiVar::Delta => delta,
        SiVar::Beta => {
            let (e, vol) = volume?;
            scaling::beta(e, vol, &s)
        }
        SiVar::R => v.restitution,
        SiVar::TRef => s.t_ref,
        SiVar::XRef => s.x_ref,
        SiVar::PRef => s.p_ref,
        SiVar::QRef => s.q_ref,
        SiVar::Precompression => v.precompression(),
        _ => return None,
    })
}

/// Checks a pair of solver tolerances with one of them replaced.
pub fn set_tolerance(
    rtol: &mut f64,
    atol: &mut f64,
    key: SiVar,
    value: f64,
) -> Result<(), ModelError> {
    let (r, a) = if key == SiVar::Rtol {
        (value, *atol)
    } else {
        (*rtol, value)
    };
    Tolerances { rtol: r, atol: a }
        .validate()
        .map_err(|e| ModelError(e.to_string()))?;
    (*rtol, *atol) = (r, a);
    Ok(())
}

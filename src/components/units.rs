//! What the FMUs share in their descriptions: the SI unit definitions (base units kg, m, s;
//! display units bar, mm, l/min, l), the enumeration types (the valve's mode, the line's
//! sampling), and the checks that make every refusal name the variable, its value and its unit.

use crate::fmi::description::{DisplayUnit, EnumerationType, Item, Unit};
use crate::fmi::model_interface::ModelError;
use crate::fmi::variables::{VarType, Variable, input, parameter, with_unit};
use crate::hydraulics::line::LineParams;
use crate::model::Side;

/// A variable in one of [`SI_UNITS`], without a display unit.
pub const fn si<K: Copy>(v: Variable<K>, unit: &'static str) -> Variable<K> {
    with_unit(v, unit, None)
}

/// The wave-variable input `c` of a TLM line end (Pa).
pub const fn wave_input<K: Copy>(key: K, vr: u32, start: f64) -> Variable<K> {
    si(
        input(key, "c", vr, start, "wave variable of the line at this end"),
        "Pa",
    )
}

/// The characteristic-impedance input `zc` of a TLM line end (Pa.s/m3).
pub const fn impedance_input<K: Copy>(key: K, vr: u32) -> Variable<K> {
    si(
        input(
            key,
            "zc",
            vr,
            LineParams::DEFAULT.impedance(),
            "characteristic impedance of the line (> 0)",
        ),
        "Pa.s/m3",
    )
}

const fn unit(
    name: &'static str,
    kg: i32,
    m: i32,
    s: i32,
    display: &'static [DisplayUnit],
) -> Unit {
    Unit {
        name,
        kg,
        m,
        s,
        display,
    }
}

const fn display(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit {
        name,
        factor,
        offset: 0.0,
    }
}

/// Every unit an SI FMU's variable may name. "1" is a dimensionless Real.
pub const SI_UNITS: &[Unit] = &SI_UNIT_LIST;

/// The units of the pipe FMUs (the line, the prescribed flow): [`SI_UNITS`] and the kinematic
/// viscosity's m2/s. A list of its own, so that the other FMUs' descriptions stay as they are.
pub const PIPE_UNITS: &[Unit] = &with_viscosity();

const fn with_viscosity() -> [Unit; SI_UNIT_LIST.len() + 1] {
    let mut out = [unit("m2/s", 0, 2, -1, &[]); SI_UNIT_LIST.len() + 1];
    let mut i = 0;
    while i < SI_UNIT_LIST.len() {
        out[i] = SI_UNIT_LIST[i];
        i += 1;
    }
    out
}

const SI_UNIT_LIST: [Unit; 14] = [
    unit("1", 0, 0, 0, &[]),
    unit("s", 0, 0, 1, &[display("ms", 1e3)]),
    unit("kg", 1, 0, 0, &[]),
    unit("m", 0, 1, 0, &[display("mm", 1e3)]),
    unit("m/s", 0, 1, -1, &[display("mm/s", 1e3)]),
    unit("m/s2", 0, 1, -2, &[]),
    unit("m3", 0, 3, 0, &[display("l", 1e3)]),
    unit("m3/s", 0, 3, -1, &[display("l/min", 6e4)]),
    unit("Pa", 1, -1, -2, &[display("bar", 1e-5)]),
    unit("Pa/s", 1, -1, -3, &[display("bar/s", 1e-5)]),
    unit("N/m", 1, 0, -2, &[]),
    unit("N.s/m", 1, 0, -1, &[]),
    unit("kg/m3", 1, -3, 0, &[]),
    unit("Pa.s/m3", 1, -4, -1, &[]),
];

/// The valve's mode: the values `crate::sim::Mode` and the contact side map to in every FMU.
/// Items 0 and 1 are the thesis valve's; a real valve's stop adds 2 (hydraulics.md §6).
pub const MODE: EnumerationType = EnumerationType {
    name: "Mode",
    description: "where the plug is",
    items: &[
        Item {
            name: "flight",
            value: 0,
            description: "off the seat (and off the stop)",
        },
        Item {
            name: "stick",
            value: 1,
            description: "resting on the seat",
        },
        Item {
            name: "at_stop",
            value: 2,
            description: "resting against the lift stop",
        },
    ],
};

/// The value of a mode in the [`MODE`] enumeration: resting on the seat (`Side::Lower`) is
/// `stick`, against the stop (`Side::Upper`) `at_stop`.
pub fn mode_value(mode: crate::sim::Mode, side: Side) -> i32 {
    match (mode, side) {
        (crate::sim::Mode::Flight, _) => 0,
        (crate::sim::Mode::Stick, Side::Lower) => 1,
        (crate::sim::Mode::Stick, Side::Upper) => 2,
    }
}

/// A valve feature switched off or on (the lift stop, the cap of the effective-area factor):
/// an Enumeration rather than a Real sentinel, since "none" is no number (XML holds no inf).
pub const SWITCH: EnumerationType = EnumerationType {
    name: "Switch",
    description: "a feature of the valve, off or on",
    items: &[
        Item {
            name: "off",
            value: 0,
            description: "the feature is absent (its value parameters are kept but unused)",
        },
        Item {
            name: "on",
            value: 1,
            description: "the feature is present, with its value parameters",
        },
    ],
};

/// The events at the lift stop, counted apart from the seat's (the simulator counts both
/// surfaces together): an FMU shows the seat's as `impact_count` etc., as for the thesis
/// valve, and these as `stop_impact_count` etc.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct StopCounts {
    pub impacts: u64,
    pub bypasses: u64,
    pub releases: u64,
}

impl StopCounts {
    /// Counts an event if it is at the stop.
    pub fn record(&mut self, kind: crate::sim::EventKind, side: Side) {
        if side != Side::Upper {
            return;
        }
        match kind {
            crate::sim::EventKind::Impact => self.impacts += 1,
            crate::sim::EventKind::Bypass => self.bypasses += 1,
            crate::sim::EventKind::Release => self.releases += 1,
            crate::sim::EventKind::Settle => {}
        }
    }

    /// Uncounts an event (for the counts before an instant's events).
    pub fn unrecord(&mut self, kind: crate::sim::EventKind, side: Side) {
        if side != Side::Upper {
            return;
        }
        let n = match kind {
            crate::sim::EventKind::Impact => &mut self.impacts,
            crate::sim::EventKind::Bypass => &mut self.bypasses,
            crate::sim::EventKind::Release => &mut self.releases,
            crate::sim::EventKind::Settle => return,
        };
        *n = n.saturating_sub(1);
    }

    /// The seat's counts: the simulator's (both surfaces) less these.
    pub fn seat(&self, all: crate::sim::Counts) -> crate::sim::Counts {
        crate::sim::Counts {
            impacts: all.impacts.saturating_sub(self.impacts),
            bypasses: all.bypasses.saturating_sub(self.bypasses),
            releases: all.releases.saturating_sub(self.releases),
            ..all
        }
    }
}

/// An event as the `logEvents` category shows it (the fmpy tests parse `<kind> at t = <time>:`,
/// `stop <kind> at t = <time>:` at the lift stop): the state before and after, each value
/// followed by its unit (none when dimensionless).
pub fn event_message(
    kind: crate::sim::EventKind,
    side: Side,
    time: f64,
    before: &[f64],
    after: &[f64],
    units: &[&str],
) -> String {
    let state = |values: &[f64]| {
        values
            .iter()
            .zip(units.iter().chain(std::iter::repeat(&"")))
            .map(|(v, u)| {
                if u.is_empty() {
                    format!("{v:e}")
                } else {
                    format!("{v:e} {u}")
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let at = match side {
        Side::Lower => "",
        Side::Upper => "stop ",
    };
    format!(
        "{at}{} at t = {time:.17e}: ({}) -> ({})",
        kind.name(),
        state(before),
        state(after)
    )
}

/// The count of an event counter as an FMI Integer (saturating).
pub fn saturating_i32(n: u64) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX)
}

/// The domain of a Real parameter or input of the circuit FMUs, checked when it is set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// Any finite number.
    Finite,
    /// A finite number > 0.
    Positive,
    /// A finite number >= 0.
    NonNegative,
}

/// A number as a message shows it: shortest round-trip form, in exponent form when it is large
/// or small (no 300-digit decimals).
pub fn readable(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The row of `key` in a table (every key has one: the tables are checked when they are built).
pub fn row<K: Copy + PartialEq>(
    vars: &'static [Variable<K>],
    key: K,
) -> Option<&'static Variable<K>> {
    vars.iter().find(|v| v.key == key)
}

/// The variable name of `key`, as the description shows it.
pub fn name_of<K: Copy + PartialEq>(vars: &'static [Variable<K>], key: K) -> &'static str {
    row(vars, key).map_or("?", |v| v.name)
}

/// Refuses `value` outside `domain`, naming the variable, the value and its unit from the table
/// row: "length = -1 m is outside its domain: length > 0 m".
pub fn check<K: Copy + PartialEq>(
    vars: &'static [Variable<K>],
    key: K,
    value: f64,
    domain: Domain,
) -> Result<(), ModelError> {
    let ok = value.is_finite()
        && match domain {
            Domain::Finite => true,
            Domain::Positive => value > 0.0,
            Domain::NonNegative => value >= 0.0,
        };
    if ok {
        return Ok(());
    }
    let name = name_of(vars, key);
    let unit = row(vars, key)
        .and_then(|v| v.unit)
        .filter(|u| *u != "1")
        .map(|u| format!(" {u}"))
        .unwrap_or_default();
    let allowed = match domain {
        Domain::Finite => "a finite number".to_string(),
        Domain::Positive => format!("{name} > 0{unit}"),
        Domain::NonNegative => format!("{name} >= 0{unit}"),
    };
    Err(ModelError(format!(
        "{name} = {}{unit} is outside its domain: {allowed}",
        readable(value)
    )))
}

/// The refusal of a key the FMU cannot set or read as asked, by its name in the table.
pub fn not_settable<K: Copy + PartialEq>(vars: &'static [Variable<K>], key: K) -> ModelError {
    ModelError(format!("{} cannot be set", name_of(vars, key)))
}

/// The refusal of reading a variable that is not an Integer (or Enumeration) as one.
pub fn not_integer<K: Copy + PartialEq>(vars: &'static [Variable<K>], key: K) -> ModelError {
    ModelError(format!(
        "{} is not an Integer or Enumeration variable",
        name_of(vars, key)
    ))
}

/// How an end of the line reports a step (`crate::hydraulics::line::Sampling`).
pub const SAMPLING: EnumerationType = EnumerationType {
    name: "Sampling",
    description: "what the end at a port of the line reports of each step",
    items: &[
        Item {
            name: "mean",
            value: 0,
            description: "its means over the step (exactly conservative)",
        },
        Item {
            name: "point",
            value: 1,
            description: "its values at the end of the step (the line takes the trapezoid)",
        },
    ],
};

/// The wall friction of the line (`crate::hydraulics::friction::FrictionModel`).
pub const FRICTION_MODEL: EnumerationType = EnumerationType {
    name: "FrictionModel",
    description: "the wall friction of the line",
    items: &[
        Item {
            name: "none",
            value: 0,
            description: "lossless (the TLM delay line)",
        },
        Item {
            name: "steady",
            value: 1,
            description: "quasi-steady Darcy-Weisbach (64/Re laminar, Colebrook-White turbulent)",
        },
        Item {
            name: "unsteady",
            value: 2,
            description: "steady plus Zielke's laminar frequency-dependent term (sum of exponentials)",
        },
    ],
};

/// Whether liquid is held at its vapour pressure (`crate::hydraulics::cavitation`).
pub const CAVITATION: EnumerationType = EnumerationType {
    name: "Cavitation",
    description: "column separation at the vapour pressure (DVCM)",
    items: &[
        Item {
            name: "off",
            value: 0,
            description: "the ideal liquid: pressure may fall without bound",
        },
        Item {
            name: "on",
            value: 1,
            description: "pressure floored at vapour_pressure - outlet_pressure (gauge), vapour cavities take up the flow",
        },
    ],
};

/// The schedule of a prescribed flow (`crate::hydraulics::flow_source::FlowSchedule`).
pub const FLOW_SCHEDULE: EnumerationType = EnumerationType {
    name: "FlowSchedule",
    description: "how the prescribed flow varies in time",
    items: &[
        Item {
            name: "constant",
            value: 0,
            description: "initial_flow throughout",
        },
        Item {
            name: "ramp",
            value: 1,
            description: "initial_flow, then linearly to final_flow over [start_time, start_time + duration]",
        },
        Item {
            name: "closure",
            value: 2,
            description: "initial_flow, then linearly to 0 over [start_time, start_time + duration] (0: instant)",
        },
    ],
};

/// A fixed Integer parameter.
pub const fn integer_parameter<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    start: i64,
    description: &'static str,
) -> Variable<K> {
    Variable {
        ty: VarType::Integer,
        ..parameter(key, name, vr, start as f64, description)
    }
}

/// The value of `key` with its unit, as a refusal shows it: "0.01 m".
pub fn with_its_unit<K: Copy + PartialEq>(
    vars: &'static [Variable<K>],
    key: K,
    value: f64,
) -> String {
    let unit = row(vars, key)
        .and_then(|v| v.unit)
        .filter(|u| *u != "1")
        .map(|u| format!(" {u}"))
        .unwrap_or_default();
    format!("{}{unit}", readable(value))
}

/// The refusal of a value that is in its own domain but not with another parameter's value:
/// "roughness = 0.01 m is outside its domain: roughness < diameter/2 (diameter = 0.02 m)".
pub fn refuse_combination<K: Copy + PartialEq>(
    vars: &'static [Variable<K>],
    key: K,
    value: f64,
    rule: &str,
    other: K,
    other_value: f64,
) -> ModelError {
    ModelError(format!(
        "{} = {} is outside its domain: {rule} ({} = {})",
        name_of(vars, key),
        with_its_unit(vars, key, value),
        name_of(vars, other),
        with_its_unit(vars, other, other_value)
    ))
}

/// A fixed Enumeration parameter of a declared type, with the value of its start item.
pub const fn enumeration_parameter<K: Copy>(
    key: K,
    name: &'static str,
    vr: u32,
    declared_type: &'static str,
    start: i64,
    description: &'static str,
) -> Variable<K> {
    Variable {
        ty: VarType::Enumeration,
        declared_type: Some(declared_type),
        ..parameter(key, name, vr, start as f64, description)
    }
}

/// The item of `value` in an enumeration type, or a refusal naming the variable, the value and
/// the items.
pub fn item_of(
    e: &'static EnumerationType,
    name: &str,
    value: i32,
) -> Result<&'static Item, ModelError> {
    e.items
        .iter()
        .find(|i| i.value == i64::from(value))
        .ok_or_else(|| {
            let items: Vec<String> = e
                .items
                .iter()
                .map(|i| format!("{} = {}", i.value, i.name))
                .collect();
            ModelError(format!(
                "{name} = {value} is not an item of {}: {}",
                e.name,
                items.join(", ")
            ))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refusal_names_the_variable_its_value_unit_and_domain() {
        use crate::components::tlm_line::{VARIABLES, Var};
        let err = check(VARIABLES, Var::Length, -1.0, Domain::Positive).unwrap_err();
        assert_eq!(err.0, "length = -1 m is outside its domain: length > 0 m");
        let err = check(VARIABLES, Var::Density, 1e308 * -10.0, Domain::Positive).unwrap_err();
        assert_eq!(
            err.0,
            "density = -inf kg/m3 is outside its domain: density > 0 kg/m3"
        );
        let err = check(VARIABLES, Var::WaveSpeed, -1e300, Domain::Positive).unwrap_err();
        assert!(err.0.starts_with("wave_speed = -1e300 m/s"), "{}", err.0);
        assert!(check(VARIABLES, Var::InitialFlow, -3.0, Domain::Finite).is_ok());
        let err = item_of(&SAMPLING, "port1_sampling", 2).unwrap_err();
        assert_eq!(
            err.0,
            "port1_sampling = 2 is not an item of Sampling: 0 = mean, 1 = point"
        );
        assert_eq!(
            item_of(&SAMPLING, "port1_sampling", 1).unwrap().name,
            "point"
        );
    }
}

//! What the FMUs share in their descriptions: the SI unit definitions (base units kg, m, s;
//! display units bar, mm, l/min, l) and the enumeration type of the valve's mode.

use crate::fmi::description::{DisplayUnit, EnumerationType, Item, Unit};
use crate::fmi::variables::{Variable, input, with_unit};
use crate::hydraulics::line::LineParams;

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
pub const SI_UNITS: &[Unit] = &[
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

/// The valve's mode: the values `crate::sim::Mode` maps to in every FMU.
pub const MODE: EnumerationType = EnumerationType {
    name: "Mode",
    description: "where the plug is",
    items: &[
        Item {
            name: "flight",
            value: 0,
            description: "off the seat",
        },
        Item {
            name: "stick",
            value: 1,
            description: "resting on the seat",
        },
    ],
};

/// The value of a mode in the [`MODE`] enumeration.
pub fn mode_value(mode: crate::sim::Mode) -> i32 {
    match mode {
        crate::sim::Mode::Flight => 0,
        crate::sim::Mode::Stick => 1,
    }
}

/// An event as the `logEvents` category shows it (the fmpy tests parse `<kind> at t = <time>:`):
/// the state before and after, each value followed by its unit (none when dimensionless).
pub fn event_message(
    kind: crate::sim::EventKind,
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
    format!(
        "{} at t = {time:.17e}: ({}) -> ({})",
        kind.name(),
        state(before),
        state(after)
    )
}

/// The count of an event counter as an FMI Integer (saturating).
pub fn saturating_i32(n: u64) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX)
}

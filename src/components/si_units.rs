//! The SI units the hydraulic components' variables carry, with the display units an engineer
//! reads them in (bar, l/min, mm, litre).

use crate::fmi::description::{DisplayUnit, Unit};

pub const PA: &str = "Pa";
pub const FLOW: &str = "m3/s";
pub const VOLUME: &str = "m3";
pub const LENGTH: &str = "m";
pub const SPEED: &str = "m/s";
pub const DENSITY: &str = "kg/m3";
pub const IMPEDANCE: &str = "Pa.s/m3";
pub const TIME: &str = "s";

pub const UNITS: &[Unit] = &[
    Unit {
        name: PA,
        kg: 1,
        m: -1,
        s: -2,
        display: &[DisplayUnit {
            name: "bar",
            factor: 1e-5,
            offset: 0.0,
        }],
    },
    Unit {
        name: FLOW,
        kg: 0,
        m: 3,
        s: -1,
        display: &[DisplayUnit {
            name: "l/min",
            factor: 6e4,
            offset: 0.0,
        }],
    },
    Unit {
        name: VOLUME,
        kg: 0,
        m: 3,
        s: 0,
        display: &[DisplayUnit {
            name: "l",
            factor: 1e3,
            offset: 0.0,
        }],
    },
    Unit {
        name: LENGTH,
        kg: 0,
        m: 1,
        s: 0,
        display: &[DisplayUnit {
            name: "mm",
            factor: 1e3,
            offset: 0.0,
        }],
    },
    Unit {
        name: SPEED,
        kg: 0,
        m: 1,
        s: -1,
        display: &[],
    },
    Unit {
        name: DENSITY,
        kg: 1,
        m: -3,
        s: 0,
        display: &[],
    },
    Unit {
        name: IMPEDANCE,
        kg: 1,
        m: -4,
        s: -1,
        display: &[],
    },
    Unit {
        name: TIME,
        kg: 0,
        m: 0,
        s: 1,
        display: &[],
    },
];

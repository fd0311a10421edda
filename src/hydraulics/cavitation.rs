//! Column separation (hydraulics.md §7): liquid cannot be pulled below its vapour pressure.
//! With the outlet at the absolute pressure `p_out` the gauge floor is `p_v − p_out`. The
//! discrete vapour cavity model (DVCM; Wylie and Streeter; reviewed by Bergant, Simpson and
//! Tijsseling 2006) holds a section at the floor while a cavity there takes up the flow
//! imbalance, and lets the cavity collapse when its volume returns to zero.

use serde::{Deserialize, Serialize};

use crate::model::DomainError;

/// Saturation pressure of water at 20 °C (Pa, absolute): 2.3392 kPa (IAPWS-IF97, the
/// saturation line at 293.15 K).
pub const WATER_VAPOUR_PRESSURE_20C: f64 = 2339.2;
/// The standard atmosphere (Pa).
pub const ATMOSPHERE: f64 = 101_325.0;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cavitation {
    /// Whether the floor applies; off, pressure may fall without bound (the ideal liquid).
    pub enabled: bool,
    /// The liquid's vapour pressure p_v (Pa, absolute).
    pub vapour_pressure: f64,
    /// The absolute pressure p_out of the outlet that gauge pressures are counted from (Pa).
    pub outlet_pressure: f64,
}

impl Cavitation {
    /// Off, with water at 20 °C and the outlet at one atmosphere for when it is switched on.
    pub const DEFAULT: Cavitation = Cavitation {
        enabled: false,
        vapour_pressure: WATER_VAPOUR_PRESSURE_20C,
        outlet_pressure: ATMOSPHERE,
    };

    pub fn validate(&self) -> Result<(), DomainError> {
        if !(self.vapour_pressure.is_finite() && self.vapour_pressure >= 0.0) {
            return Err(DomainError {
                name: "vapour_pressure",
                value: self.vapour_pressure,
                domain: "a finite number >= 0 (Pa, absolute)",
            });
        }
        if !(self.outlet_pressure.is_finite() && self.outlet_pressure > 0.0) {
            return Err(DomainError {
                name: "outlet_pressure",
                value: self.outlet_pressure,
                domain: "a finite number > 0 (Pa, absolute)",
            });
        }
        if self.vapour_pressure >= self.outlet_pressure {
            return Err(DomainError {
                name: "vapour_pressure",
                value: self.vapour_pressure,
                domain: "below the outlet's absolute pressure outlet_pressure (Pa, absolute)",
            });
        }
        Ok(())
    }

    /// Checks a new value of one of the pair (vapour pressure, outlet pressure) against the
    /// other: `p_v < p_out` must hold. `key` is the one being set, `vapour` and `outlet` name the
    /// pair in the caller's variable table; the conflict names the rule and the other value.
    pub fn check_pair<K: Copy + PartialEq>(
        &self,
        key: K,
        value: f64,
        vapour: K,
        outlet: K,
    ) -> Result<(), PairConflict<K>> {
        let (rule, other, other_value, ok) = if key == vapour {
            (
                "vapour_pressure < outlet_pressure",
                outlet,
                self.outlet_pressure,
                value < self.outlet_pressure,
            )
        } else if key == outlet {
            (
                "outlet_pressure > vapour_pressure",
                vapour,
                self.vapour_pressure,
                value > self.vapour_pressure,
            )
        } else {
            return Ok(());
        };
        if ok {
            Ok(())
        } else {
            Err(PairConflict {
                rule,
                other,
                other_value,
            })
        }
    }

    /// The gauge floor `p_v − p_out` (Pa), −∞ when switched off.
    pub fn floor(&self) -> f64 {
        if self.enabled {
            self.vapour_pressure - self.outlet_pressure
        } else {
            f64::NEG_INFINITY
        }
    }
}

/// Why a vapour or outlet pressure was refused: the rule it breaks and the other of the pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairConflict<K> {
    pub rule: &'static str,
    pub other: K,
    pub other_value: f64,
}

impl Default for Cavitation {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A section between two characteristics with waves `a⁺` arriving from upstream and `a⁻` from
/// downstream, holding a cavity of volume `cavity` (m³), over a step `h`: the pressure and the
/// waves it sends on, `(p, forward, backward)`, and the new cavity volume. `None` when the
/// section is liquid (no cavity, and the liquid solution is above the floor: the caller's).
///
/// The cavity closes in this step if the pressure that absorbs it exactly,
/// `p* = (a⁺ + a⁻)/2 − Zc·V/(2h)`, is at or above the floor; otherwise the section stays at
/// the floor and the cavity grows by `h·(Q_out − Q_in)`. Either way the waves sent on carry
/// exactly the volume the cavity gave up or took.
pub fn cavity_section(
    a_plus: f64,
    a_minus: f64,
    cavity: f64,
    floor: f64,
    zc: f64,
    h: f64,
) -> (f64, f64, f64, f64) {
    let closing = 0.5 * (a_plus + a_minus) - zc * cavity / (2.0 * h);
    let (p, volume) = if closing >= floor {
        (closing, 0.0)
    } else {
        // Q_in = (a⁺ − p)/Zc from upstream, Q_out = (p − a⁻)/Zc downstream.
        (floor, cavity + h * (2.0 * floor - a_plus - a_minus) / zc)
    };
    (p, 2.0 * p - a_minus, 2.0 * p - a_plus, volume)
}

/// How an end with a vapour cavity takes a step of length `h` with `c` held (DVCM at a line
/// end, hydraulics.md §7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EndStep {
    /// The liquid touches the end for the whole step: it is solved with the wave `wave`, which
    /// is `c` less what refills the cavity within the step, `c − Zc·V/h` (so a cavity collapses
    /// in this step, and its collapse is the pressure rise of filling it).
    Liquid { wave: f64 },
    /// The end is held at the floor; the cavity takes up the difference of the flows.
    Vapour,
}

/// The step of an end with the cavity `cavity` (m³), wave `c`, impedance `zc`, floor `floor`
/// (Pa), step `h`, whose liquid solution with a wave `w` has the pressure `liquid(w)`: liquid if
/// that pressure with the refilling wave is at or above the floor.
pub fn end_step(
    c: f64,
    zc: f64,
    cavity: f64,
    floor: f64,
    h: f64,
    liquid: impl Fn(f64) -> f64,
) -> EndStep {
    let wave = if cavity > 0.0 { c - zc * cavity / h } else { c };
    if liquid(wave) >= floor {
        EndStep::Liquid { wave }
    } else {
        EndStep::Vapour
    }
}

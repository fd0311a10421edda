//! The column-separation parameters every FMU with a vapour floor has (the line, the
//! prescribed flow, the TLM valve, the pumped volume; `crate::hydraulics::cavitation`): the
//! switch (Enumeration [`CAVITATION`]), the vapour and outlet pressures (Pa, absolute) and
//! their reading and setting, written once. Each FMU gives its own keys and value references.

use crate::fmi::model_interface::ModelError;
use crate::fmi::variables::{Variable, output, parameter};
use crate::hydraulics::cavitation::Cavitation;

use super::units::{
    CAVITATION, Domain, check, enumeration_parameter, item_of, name_of, refuse_combination, si,
};

const CAV: Cavitation = Cavitation::DEFAULT;

/// The switch row (`cavitation`, off by default: old results unchanged).
pub const fn switch_row<K: Copy>(key: K, vr: u32, description: &'static str) -> Variable<K> {
    enumeration_parameter(key, "cavitation", vr, CAVITATION.name, 0, description)
}

/// The vapour pressure row (`vapour_pressure`, water at 20 °C).
pub const fn vapour_row<K: Copy>(key: K, vr: u32) -> Variable<K> {
    si(
        parameter(
            key,
            "vapour_pressure",
            vr,
            CAV.vapour_pressure,
            "vapour pressure of the liquid, absolute (>= 0, < outlet_pressure)",
        ),
        "Pa",
    )
}

/// The outlet pressure row (`outlet_pressure`, one atmosphere).
pub const fn outlet_row<K: Copy>(key: K, vr: u32) -> Variable<K> {
    si(
        parameter(
            key,
            "outlet_pressure",
            vr,
            CAV.outlet_pressure,
            "absolute pressure that the gauge pressures count from (> vapour_pressure)",
        ),
        "Pa",
    )
}

/// The cavity volume output row (`cavity_volume`).
pub const fn cavity_row<K: Copy>(key: K, vr: u32, description: &'static str) -> Variable<K> {
    si(output(key, "cavity_volume", vr, &[], description), "m3")
}

/// The keys an FMU gives its three cavitation parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CavitationKeys<K> {
    pub switch: K,
    pub vapour: K,
    pub outlet: K,
}

impl<K: crate::fmi::variables::Key> CavitationKeys<K> {
    /// The parameters of `cavitation` as the FMU starts, from its table's start values.
    pub fn start(&self, vars: &'static [Variable<K>]) -> Cavitation {
        let start = |key| crate::fmi::variables::start(vars, key);
        Cavitation {
            enabled: start(self.switch) == 1.0,
            vapour_pressure: start(self.vapour),
            outlet_pressure: start(self.outlet),
        }
    }

    /// The Real value of `key` if it is one of the pressures.
    pub fn get_real(&self, cavitation: &Cavitation, key: K) -> Option<f64> {
        if key == self.vapour {
            Some(cavitation.vapour_pressure)
        } else if key == self.outlet {
            Some(cavitation.outlet_pressure)
        } else {
            None
        }
    }

    /// Sets `key` if it is one of the pressures (`None` otherwise): in its domain and with
    /// `vapour_pressure < outlet_pressure`, or refused naming both, nothing changed.
    pub fn set_real(
        &self,
        vars: &'static [Variable<K>],
        cavitation: &mut Cavitation,
        key: K,
        value: f64,
    ) -> Option<Result<(), ModelError>> {
        let domain = if key == self.vapour {
            Domain::NonNegative
        } else if key == self.outlet {
            Domain::Positive
        } else {
            return None;
        };
        Some((|| {
            check(vars, key, value, domain)?;
            cavitation
                .check_pair(key, value, self.vapour, self.outlet)
                .map_err(|c| {
                    refuse_combination(vars, key, value, c.rule, c.other, c.other_value)
                })?;
            if key == self.vapour {
                cavitation.vapour_pressure = value;
            } else {
                cavitation.outlet_pressure = value;
            }
            Ok(())
        })())
    }

    /// The switch's item value if `key` is the switch.
    pub fn get_integer(&self, cavitation: &Cavitation, key: K) -> Option<i32> {
        (key == self.switch).then_some(i32::from(cavitation.enabled))
    }

    /// Sets the switch if `key` is it (`None` otherwise); an item it does not have is refused.
    pub fn set_integer(
        &self,
        vars: &'static [Variable<K>],
        cavitation: &mut Cavitation,
        key: K,
        value: i32,
    ) -> Option<Result<(), ModelError>> {
        if key != self.switch {
            return None;
        }
        Some(item_of(&CAVITATION, name_of(vars, key), value).map(|_| {
            cavitation.enabled = value == 1;
        }))
    }
}

//! The pipe file (PIPE.toml, hydraulics.md §7) of `valve circuit --pipe`: a real pipe's geometry,
//! fluid, wall friction, reaches and column separation in SI units, with the same discipline as
//! the valve file ([`super::valve_file`]): TOML (JSON when the name ends in `.json`), every key in
//! SI (named below and in `examples/pipe-steel-20mm.toml`), unknown keys refused, and every value
//! checked by [`PipeSpec::validate`], a refusal naming the key, its value and unit.
//!
//! The wave speed is given, or follows from the wall by Korteweg's formula for a thin elastic
//! wall free to stretch axially ([`korteweg`]): `a = √((K/ρ)/(1 + K·d/(E·e)))`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::cavitation::{ATMOSPHERE, Cavitation, WATER_VAPOUR_PRESSURE_20C};
use super::friction::{FrictionModel, FrictionParams};
use super::line::LineParams;
use super::moc_line::MocParams;
use super::pipe_impedance::{LineModel, PipeFriction};
use super::si_params::SiError;
use super::stability::LineImpedance;
use super::valve_file::{FileError, read_parameters};

/// The most reaches a pipe file may ask for: each reach holds a ring of waves per direction, and
/// 1e5 reaches already resolve a 1 km line to a centimetre.
pub const MAX_REACHES: usize = 100_000;

/// Whether the line holds the vapour-pressure floor (DVCM, [`super::cavitation`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CavitationModel {
    /// The ideal liquid: pressure may fall without bound.
    #[default]
    None,
    /// The discrete vapour cavity model at every computing section.
    Dvcm,
}

/// A pipe as its file gives it. Required: `length`, `inner_diameter`, `density`,
/// `bulk_modulus`, `viscosity`, `roughness`, `friction`, `reaches`, and either `wave_speed` or
/// `young_modulus` with `wall_thickness`. Optional: `cavitation` (none), `vapour_pressure` and
/// `outlet_pressure` (water at 20 °C, the standard atmosphere).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipeSpec {
    /// Length L (m).
    pub length: f64,
    /// Inner diameter d (m).
    pub inner_diameter: f64,
    /// Fluid density ρ (kg/m³).
    pub density: f64,
    /// Fluid bulk modulus K (Pa).
    pub bulk_modulus: f64,
    /// Kinematic viscosity ν (m²/s).
    pub viscosity: f64,
    /// Wall roughness ε (m), 0 for a smooth wall.
    pub roughness: f64,
    /// Wall friction: none, steady or unsteady.
    pub friction: FrictionModel,
    /// The number of reaches N of the method of characteristics (1).
    pub reaches: usize,
    /// Column separation: none or dvcm.
    #[serde(default)]
    pub cavitation: CavitationModel,
    /// The liquid's vapour pressure p_v (Pa, absolute).
    #[serde(default = "water_vapour_pressure")]
    pub vapour_pressure: f64,
    /// The outlet's absolute pressure p_out gauge pressures count from (Pa, absolute).
    #[serde(default = "atmosphere")]
    pub outlet_pressure: f64,
    /// The wave speed a (m/s) of the filled pipe, or none to take Korteweg's from the wall.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_speed: Option<f64>,
    /// The wall's Young's modulus E (Pa).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub young_modulus: Option<f64>,
    /// The wall thickness e (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_thickness: Option<f64>,
}

fn water_vapour_pressure() -> f64 {
    WATER_VAPOUR_PRESSURE_20C
}

fn atmosphere() -> f64 {
    ATMOSPHERE
}

/// Why a pipe was refused: a value outside its domain, or the wave speed given twice or not at
/// all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PipeError {
    #[error(transparent)]
    Domain(#[from] SiError),
    #[error(
        "the pipe gives both wave_speed = {wave_speed} m/s and the wall (young_modulus, \
         wall_thickness): give the wave speed (m/s) or the wall's Young's modulus (Pa) and \
         thickness (m), not both"
    )]
    WaveSpeedTwice { wave_speed: f64 },
    #[error(
        "the pipe gives no wave speed: give wave_speed (m/s), or young_modulus (Pa) and \
         wall_thickness (m) for Korteweg's"
    )]
    NoWaveSpeed,
    #[error("the pipe gives {given} but not {missing}: Korteweg's wave speed needs both")]
    HalfWall {
        given: &'static str,
        missing: &'static str,
    },
}

/// Korteweg's wave speed in a liquid-filled elastic pipe (m/s): `√((K/ρ)/(1 + K·d/(E·e)))`,
/// the thin-wall formula with the wall free to stretch axially (Wylie and Streeter's c₁ = 1).
pub fn korteweg(
    bulk_modulus: f64,
    density: f64,
    diameter: f64,
    young_modulus: f64,
    wall_thickness: f64,
) -> f64 {
    let softening = 1.0 + bulk_modulus * diameter / (young_modulus * wall_thickness);
    (bulk_modulus / density / softening).sqrt()
}

/// Checks `value` against `holds`, naming the key, its unit and domain.
fn check(
    name: &'static str,
    unit: &'static str,
    domain: &'static str,
    value: f64,
    holds: bool,
) -> Result<(), SiError> {
    if value.is_finite() && holds {
        Ok(())
    } else {
        Err(SiError {
            name,
            value,
            unit,
            domain,
        })
    }
}

impl PipeSpec {
    /// Reads and validates a pipe file.
    pub fn read(path: &Path) -> Result<Self, PipeFileError> {
        let spec: Self = read_parameters(path)?;
        spec.validate().map_err(|error| PipeFileError::Pipe {
            path: path.display().to_string(),
            error,
        })?;
        Ok(spec)
    }

    /// Checks every key against its domain, and that the wave speed is given exactly once.
    pub fn validate(&self) -> Result<(), PipeError> {
        let positive = |name, unit, domain, v: f64| check(name, unit, domain, v, v > 0.0);
        positive("length", "m", "length > 0 m", self.length)?;
        positive(
            "inner_diameter",
            "m",
            "inner_diameter > 0 m",
            self.inner_diameter,
        )?;
        positive("density", "kg/m3", "density > 0 kg/m3", self.density)?;
        positive(
            "bulk_modulus",
            "Pa",
            "bulk_modulus > 0 Pa",
            self.bulk_modulus,
        )?;
        positive("viscosity", "m2/s", "viscosity > 0 m2/s", self.viscosity)?;
        check(
            "roughness",
            "m",
            "0 m <= roughness < inner_diameter/2",
            self.roughness,
            self.roughness >= 0.0 && self.roughness < self.inner_diameter / 2.0,
        )?;
        check(
            "reaches",
            "1",
            "a whole number from 1 to 100000",
            self.reaches as f64,
            (1..=MAX_REACHES).contains(&self.reaches),
        )?;
        check(
            "vapour_pressure",
            "Pa",
            "vapour_pressure >= 0 Pa (absolute)",
            self.vapour_pressure,
            self.vapour_pressure >= 0.0,
        )?;
        positive(
            "outlet_pressure",
            "Pa",
            "outlet_pressure > 0 Pa (absolute)",
            self.outlet_pressure,
        )?;
        check(
            "vapour_pressure",
            "Pa",
            "below the outlet's absolute pressure outlet_pressure",
            self.vapour_pressure,
            self.vapour_pressure < self.outlet_pressure,
        )?;
        match (self.wave_speed, self.young_modulus, self.wall_thickness) {
            (Some(a), None, None) => positive("wave_speed", "m/s", "wave_speed > 0 m/s", a)?,
            (Some(wave_speed), _, _) => return Err(PipeError::WaveSpeedTwice { wave_speed }),
            (None, None, None) => return Err(PipeError::NoWaveSpeed),
            (None, Some(_), None) => {
                return Err(PipeError::HalfWall {
                    given: "young_modulus",
                    missing: "wall_thickness",
                });
            }
            (None, None, Some(_)) => {
                return Err(PipeError::HalfWall {
                    given: "wall_thickness",
                    missing: "young_modulus",
                });
            }
            (None, Some(e_modulus), Some(thickness)) => {
                positive("young_modulus", "Pa", "young_modulus > 0 Pa", e_modulus)?;
                positive("wall_thickness", "m", "wall_thickness > 0 m", thickness)?;
                // Finite inputs whose product overflows would give a speed of 0 or NaN.
                positive(
                    "wave_speed",
                    "m/s",
                    "a finite wave speed > 0 m/s from Korteweg's formula",
                    self.wave_speed(),
                )?;
            }
        }
        Ok(())
    }

    /// The wave speed a (m/s): the given one, or Korteweg's from the wall (NaN when the file
    /// gives neither; [`PipeSpec::validate`] refuses that).
    pub fn wave_speed(&self) -> f64 {
        match (self.wave_speed, self.young_modulus, self.wall_thickness) {
            (Some(a), _, _) => a,
            (None, Some(e), Some(t)) => {
                korteweg(self.bulk_modulus, self.density, self.inner_diameter, e, t)
            }
            _ => f64::NAN,
        }
    }

    /// The same pipe with another length (m).
    pub fn with_length(&self, length: f64) -> Self {
        Self { length, ..*self }
    }

    /// Length, diameter, wave speed and density, as the lossless line takes them.
    pub fn line_params(&self) -> LineParams {
        LineParams {
            length: self.length,
            diameter: self.inner_diameter,
            wave_speed: self.wave_speed(),
            density: self.density,
        }
    }

    pub fn friction_params(&self) -> FrictionParams {
        FrictionParams {
            model: self.friction,
            viscosity: self.viscosity,
            roughness: self.roughness,
        }
    }

    pub fn cavitation_params(&self) -> Cavitation {
        Cavitation {
            enabled: self.cavitation == CavitationModel::Dvcm,
            vapour_pressure: self.vapour_pressure,
            outlet_pressure: self.outlet_pressure,
        }
    }

    /// The method-of-characteristics line of this pipe.
    pub fn moc_params(&self) -> MocParams {
        MocParams {
            line: self.line_params(),
            friction: self.friction_params(),
            reaches: self.reaches,
            cavitation: self.cavitation_params(),
        }
    }

    /// The line as the lossless linearisation sees it.
    pub fn line_impedance(&self) -> LineImpedance {
        let line = self.line_params();
        LineImpedance {
            impedance: line.impedance(),
            wave_speed: line.wave_speed,
        }
    }

    /// The line's friction for the linear analysis ([`super::stability`]): the same model as
    /// the simulated line (`None` for a lossless pipe); `mean_drop` puts the valve's
    /// equilibrium behind the mean friction drop.
    pub fn pipe_friction(&self, mean_drop: bool) -> Option<PipeFriction> {
        let model = match self.friction {
            FrictionModel::None => return None,
            FrictionModel::Steady => LineModel::Steady,
            FrictionModel::Unsteady => LineModel::Unsteady,
        };
        Some(PipeFriction {
            model,
            diameter: self.inner_diameter,
            density: self.density,
            viscosity: self.viscosity,
            roughness: self.roughness,
            mean_drop,
        })
    }

    /// Checks that a co-simulation step of `T/steps_per_delay` suits the line: the method of
    /// characteristics steps whole steps per reach time `T/N`, so `steps_per_delay` must be a
    /// whole multiple k·N (k ≥ 1), and at least 2 (the TLM exchange's `T ≥ 2h`).
    pub fn check_steps_per_delay(&self, steps_per_delay: f64) -> Result<(), StepError> {
        let n = self.reaches as f64;
        let k = steps_per_delay / n;
        let whole = k.round();
        let fits = steps_per_delay.is_finite()
            && steps_per_delay >= 2.0
            && whole >= 1.0
            && (k - whole).abs() <= 1e-9 * k;
        if fits {
            Ok(())
        } else {
            Err(StepError {
                steps_per_delay,
                reaches: self.reaches,
            })
        }
    }
}

/// A co-simulation step the pipe's line cannot take.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "{steps_per_delay} steps per line delay (1) do not suit the pipe's reaches = {reaches} (1): \
     the line takes whole steps per reach, so the steps per delay must be a whole multiple of \
     the reaches, and at least 2"
)]
pub struct StepError {
    pub steps_per_delay: f64,
    pub reaches: usize,
}

/// Why a pipe file was refused: unreadable, unparsable, or a value out of its domain.
#[derive(Debug, thiserror::Error)]
pub enum PipeFileError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{path}: {error}")]
    Pipe { path: String, error: PipeError },
}

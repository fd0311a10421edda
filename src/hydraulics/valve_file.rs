//! The SI valve file (hydraulics.md §1, §6) of `valve simulate|scale|characteristic|circuit
//! --params`: TOML, or JSON when the name ends in `.json`, every key in SI units (named in the
//! field docs and in `examples/valve-si.toml`), unknown keys refused. The values are checked by
//! [`PoppetValve`]/[`VolumeValve`]'s domains, each refusal naming the key, its value and unit.
//! [`read_parameters`] is the one reader of the library's parameter files (the pipe file too).

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use super::si_params::{SiError, SiShape};
use super::{PoppetValve, Scales, VolumeValve};
use crate::limits::readable;
use crate::model::{ReliefValve, State};

/// Why a parameter file could not be read: the file itself, or its text (a key unknown,
/// missing or of the wrong type, as the parser words it).
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {message}", path.display())]
    Parse { path: PathBuf, message: String },
}

/// Parses a parameter file: JSON when its name ends in `.json`, TOML otherwise.
pub fn read_parameters<T: DeserializeOwned>(path: &Path) -> Result<T, FileError> {
    let text = std::fs::read_to_string(path).map_err(|source| FileError::Read {
        path: path.to_owned(),
        source,
    })?;
    let format = if path.extension().is_some_and(|e| e == "json") {
        Format::Json
    } else {
        Format::Toml
    };
    parse_parameters(&text, format).map_err(|message| FileError::Parse {
        path: path.to_owned(),
        message,
    })
}

/// The two texts a parameter file may be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Toml,
    Json,
}

/// Parses a parameter file's text (one without a file: the Python package's string, or its
/// dict as JSON); the error is the parser's message.
pub fn parse_parameters<T: DeserializeOwned>(text: &str, format: Format) -> Result<T, String> {
    match format {
        Format::Json => serde_json::from_str(text).map_err(|e| e.to_string()),
        Format::Toml => toml::from_str(text).map_err(|e| e.to_string()),
    }
}

/// An initial lift, velocity or pressure of the file outside its domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {} {unit} is outside its domain", readable(*value))]
pub struct InitialStateError {
    pub name: &'static str,
    pub value: f64,
    pub unit: &'static str,
}

/// An SI parameter file (hydraulics.md §1): TOML, or JSON when the name ends in `.json`.
/// Restitution and bypass tolerance default to model.md's; the initial state to the release.
#[derive(Debug, Clone, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SiFile {
    /// Moving mass (kg).
    pub mass: f64,
    /// Spring stiffness (N/m).
    pub stiffness: f64,
    /// Viscous damping (N·s/m).
    pub damping: f64,
    /// Set pressure (Pa).
    pub set_pressure: f64,
    /// Seat diameter (m).
    pub seat_diameter: f64,
    /// Discharge coefficient (1).
    pub discharge_coefficient: f64,
    /// Fluid density (kg/m³).
    pub density: f64,
    /// Effective bulk modulus (Pa).
    pub bulk_modulus: f64,
    /// Volume upstream of the valve (m³).
    pub volume: f64,
    /// Pump flow into the volume (m³/s).
    pub pump_flow: f64,
    #[serde(default = "default_restitution")]
    pub restitution: f64,
    #[serde(default = "default_bypass_tolerance")]
    pub bypass_tolerance: f64,
    /// Initial lift (m), velocity (m/s) and pressure (Pa) (default: the release state).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lift: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<f64>,
    /// A real valve (hydraulics.md §6; each key optional, the default is the thesis valve):
    /// the lift stop x_max (m; none when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_lift: Option<f64>,
    /// The restitution at the stop (1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_restitution: Option<f64>,
    /// a1, a2, a3 of the effective-area factor f = 1 + a1·y + a2·y² + a3·y³, y = x/x_max (1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_coefficients: Option<[f64; 3]>,
    /// The cap f_max >= 1 of the effective-area factor (1; none when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_cap: Option<f64>,
    /// b1, b2 of the discharge coefficient Cd = b0 + b1·y + b2·y², b0 = discharge_coefficient (1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discharge_coefficients: Option<[f64; 2]>,
}

fn default_restitution() -> f64 {
    PoppetValve::EXAMPLE.restitution
}

fn default_bypass_tolerance() -> f64 {
    PoppetValve::EXAMPLE.bypass_tolerance
}

impl SiFile {
    pub fn read(path: &Path) -> Result<Self, FileError> {
        read_parameters(path)
    }

    /// The file's text, without a file (the Python package's); the error is the parser's.
    pub fn parse(text: &str, format: Format) -> Result<Self, String> {
        parse_parameters(text, format)
    }

    /// The initial state in model units of `valve` (the file's, scaled by `scales`): the
    /// file's lift (m), velocity (m/s) and pressure (Pa), each absent one the release state's.
    /// Without a pressure it is δ exactly: p_set/p_ref may round a hair below δ, which would
    /// start in stick.
    pub fn initial_state(
        &self,
        valve: &ReliefValve,
        scales: &Scales,
    ) -> Result<State<3>, InitialStateError> {
        let check = |name, value: f64, unit, ok: bool| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(InitialStateError { name, value, unit })
            }
        };
        let (x, v) = (self.lift.unwrap_or(0.0), self.velocity.unwrap_or(0.0));
        check("lift", x, "m", x >= 0.0)?;
        check("velocity", v, "m/s", true)?;
        let y3 = match self.pressure {
            Some(p) => {
                check("pressure", p, "Pa", p >= 0.0)?;
                p / scales.p_ref
            }
            None => valve.params.delta,
        };
        Ok(State::<3>::new(x / scales.x_ref, v / scales.v_ref(), y3))
    }

    /// The real valve's shape of the file's keys, each absent one the thesis valve's.
    pub fn shape(&self) -> SiShape {
        let thesis = SiShape::THESIS;
        SiShape {
            max_lift: self.max_lift.unwrap_or(thesis.max_lift),
            stop_restitution: self.stop_restitution.unwrap_or(thesis.stop_restitution),
            area_coefficients: self.area_coefficients.unwrap_or(thesis.area_coefficients),
            area_cap: self.area_cap.unwrap_or(thesis.area_cap),
            discharge_coefficients: self
                .discharge_coefficients
                .unwrap_or(thesis.discharge_coefficients),
        }
    }

    /// The validated volume + valve and pump flow.
    pub fn volume_valve(&self) -> Result<(VolumeValve, f64), SiError> {
        let vv = VolumeValve {
            valve: PoppetValve {
                mass: self.mass,
                stiffness: self.stiffness,
                damping: self.damping,
                set_pressure: self.set_pressure,
                seat_diameter: self.seat_diameter,
                discharge_coefficient: self.discharge_coefficient,
                density: self.density,
                restitution: self.restitution,
                bypass_tolerance: self.bypass_tolerance,
                shape: self.shape(),
            },
            bulk_modulus: self.bulk_modulus,
            volume: self.volume,
        };
        vv.validate()?;
        super::si_params::validate_pump_flow(self.pump_flow)?;
        Ok((vv, self.pump_flow))
    }

    /// The file of a volume + valve and pump flow.
    pub fn of(vv: &VolumeValve, pump_flow: f64) -> Self {
        let v = &vv.valve;
        let thesis = SiShape::THESIS;
        Self {
            mass: v.mass,
            stiffness: v.stiffness,
            damping: v.damping,
            set_pressure: v.set_pressure,
            seat_diameter: v.seat_diameter,
            discharge_coefficient: v.discharge_coefficient,
            density: v.density,
            bulk_modulus: vv.bulk_modulus,
            volume: vv.volume,
            pump_flow,
            restitution: v.restitution,
            bypass_tolerance: v.bypass_tolerance,
            lift: None,
            velocity: None,
            pressure: None,
            max_lift: v.shape.max_lift.is_finite().then_some(v.shape.max_lift),
            stop_restitution: (v.shape.stop_restitution != thesis.stop_restitution)
                .then_some(v.shape.stop_restitution),
            area_coefficients: (v.shape.area_coefficients != thesis.area_coefficients)
                .then_some(v.shape.area_coefficients),
            area_cap: v.shape.area_cap.is_finite().then_some(v.shape.area_cap),
            discharge_coefficients: (v.shape.discharge_coefficients
                != thesis.discharge_coefficients)
                .then_some(v.shape.discharge_coefficients),
        }
    }
}

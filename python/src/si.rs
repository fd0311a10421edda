//! An SI parameter file (hydraulics.md §1 and §6, the keys of `valve simulate --params`) to
//! the dimensionless valve it runs as, and a real valve's static characteristic in SI (as
//! `valve characteristic` writes it).
//!
//! The keys and their defaults are those of the `valve` command's parameter file
//! (src/bin/valve/common.rs `SiFile`, which lives in the binary; the two lists must stay the
//! same until it moves into the library). TOML is parsed here, and a Python dict arrives as
//! JSON, so both go through the same checks.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use relief_valve::analysis::equilibrium::{
    characteristic_at_lift, shaped_equilibrium, shaped_equilibrium_point,
};
use relief_valve::hydraulics::scaling::to_dimensionless_valve;
use relief_valve::hydraulics::si_params::{SiShape, validate_pump_flow};
use relief_valve::hydraulics::{PoppetValve, Scales, VolumeValve};
use relief_valve::model::{ReliefValve, State};

fn invalid(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The keys of an SI parameter file.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SiIn {
    mass: f64,
    stiffness: f64,
    damping: f64,
    set_pressure: f64,
    seat_diameter: f64,
    discharge_coefficient: f64,
    density: f64,
    bulk_modulus: f64,
    volume: f64,
    pump_flow: f64,
    restitution: Option<f64>,
    bypass_tolerance: Option<f64>,
    lift: Option<f64>,
    velocity: Option<f64>,
    pressure: Option<f64>,
    max_lift: Option<f64>,
    stop_restitution: Option<f64>,
    area_coefficients: Option<[f64; 3]>,
    area_cap: Option<f64>,
    discharge_coefficients: Option<[f64; 2]>,
}

impl SiIn {
    fn parse(text: &str, json: bool) -> Result<Self, String> {
        if json {
            serde_json::from_str(text).map_err(|e| e.to_string())
        } else {
            toml::from_str(text).map_err(|e| e.to_string())
        }
    }

    fn volume_valve(&self) -> PyResult<(VolumeValve, f64)> {
        let thesis = SiShape::THESIS;
        let vv = VolumeValve {
            valve: PoppetValve {
                mass: self.mass,
                stiffness: self.stiffness,
                damping: self.damping,
                set_pressure: self.set_pressure,
                seat_diameter: self.seat_diameter,
                discharge_coefficient: self.discharge_coefficient,
                density: self.density,
                restitution: self.restitution.unwrap_or(PoppetValve::EXAMPLE.restitution),
                bypass_tolerance: self
                    .bypass_tolerance
                    .unwrap_or(PoppetValve::EXAMPLE.bypass_tolerance),
                shape: SiShape {
                    max_lift: self.max_lift.unwrap_or(thesis.max_lift),
                    stop_restitution: self.stop_restitution.unwrap_or(thesis.stop_restitution),
                    area_coefficients: self.area_coefficients.unwrap_or(thesis.area_coefficients),
                    area_cap: self.area_cap.unwrap_or(thesis.area_cap),
                    discharge_coefficients: self
                        .discharge_coefficients
                        .unwrap_or(thesis.discharge_coefficients),
                },
            },
            bulk_modulus: self.bulk_modulus,
            volume: self.volume,
        };
        vv.validate().map_err(invalid)?;
        validate_pump_flow(self.pump_flow).map_err(invalid)?;
        Ok((vv, self.pump_flow))
    }

    /// The initial state in model units, as `valve simulate --params` takes it: the release
    /// state `(0, 0, δ)` exactly when no pressure is given.
    fn initial(&self, valve: &ReliefValve, scales: &Scales) -> PyResult<(f64, f64, f64)> {
        let check = |name: &str, value: f64, unit: &str, ok: bool| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(invalid(format!(
                    "{name} = {value} {unit} is outside its domain"
                )))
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
        Ok((x / scales.x_ref, v / scales.v_ref(), y3))
    }
}

/// The dimensionless valve of an SI parameter file (`text`, TOML or JSON), its scales and its
/// initial state in model units.
pub struct SiValve {
    pub valve: ReliefValve,
    pub scales: Scales,
    pub initial: (f64, f64, f64),
    vv: VolumeValve,
}

impl SiValve {
    pub fn read(text: &str, json: bool) -> PyResult<Self> {
        let file = SiIn::parse(text, json).map_err(invalid)?;
        let (vv, pump_flow) = file.volume_valve()?;
        let (valve, scales) = to_dimensionless_valve(&vv, pump_flow).map_err(invalid)?;
        let initial = file.initial(&valve, &scales)?;
        // The state is checked as the simulator will (a lift past the stop, say), here.
        let (l, v, p) = initial;
        relief_valve::sim::HybridModel::check_state(&valve, &State::<3>::new(l, v, p))
            .map_err(|e| invalid(format!("initial state: {e}")))?;
        Ok(Self {
            valve,
            scales,
            initial,
            vv,
        })
    }

    /// The flow (m³/s) at which the plug reaches the stop, if it has one.
    pub fn stop_flow(&self) -> Option<f64> {
        let shape = self.valve.shape();
        shape.has_stop().then(|| {
            characteristic_at_lift(&self.valve.params, &shape, shape.max_lift).q * self.scales.q_ref
        })
    }

    /// The equilibrium at pump flow `flow` (m³/s), in SI: lift (m), gauge pressure (Pa), on
    /// the stop, and the eigenvalues (1/s) when the plug is free.
    pub fn characteristic_point(&self, flow: f64) -> PyResult<CharacteristicSi> {
        validate_pump_flow(flow).map_err(invalid)?;
        let (valve, scales) = to_dimensionless_valve(&self.vv, flow).map_err(invalid)?;
        // Beyond the model's scale the eigenvalue iteration need not end.
        valve
            .params
            .check_scale()
            .map_err(|e| invalid(format!("the flow {flow} m3/s gives {}: {e}", e.name)))?;
        let eq = shaped_equilibrium_point(&valve);
        let eigenvalues = (!eq.on_stop).then(|| {
            shaped_equilibrium(&valve)
                .eigenvalues
                .iter()
                .map(|[re, im]| [re / scales.t_ref, im / scales.t_ref])
                .collect()
        });
        Ok(CharacteristicSi {
            flow,
            lift: eq.lift * scales.x_ref,
            pressure: eq.pressure * scales.p_ref,
            on_stop: eq.on_stop,
            eigenvalues,
        })
    }
}

/// One point of the static characteristic, in SI.
pub struct CharacteristicSi {
    pub flow: f64,
    pub lift: f64,
    pub pressure: f64,
    pub on_stop: bool,
    pub eigenvalues: Option<Vec<[f64; 2]>>,
}

//! An SI parameter file (hydraulics.md §1 and §6, the keys of `valve simulate --params`) to
//! the dimensionless valve it runs as, and a real valve's static characteristic in SI (as
//! `valve characteristic` writes it).
//!
//! The keys, their defaults and their checks are the library's valve file
//! ([`relief_valve::hydraulics::valve_file::SiFile`], that of the `valve` command's
//! `--params`): TOML is parsed there, and a Python dict arrives as JSON, so both go through the
//! same checks and messages.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use relief_valve::analysis::equilibrium::{
    characteristic_at_lift, shaped_equilibrium, shaped_equilibrium_point,
};
use relief_valve::hydraulics::scaling::to_dimensionless_valve;
use relief_valve::hydraulics::si_params::validate_pump_flow;
use relief_valve::hydraulics::valve_file::{Format, SiFile};
use relief_valve::hydraulics::{Scales, VolumeValve};
use relief_valve::model::ReliefValve;

fn invalid(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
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
        let format = if json { Format::Json } else { Format::Toml };
        let file = SiFile::parse(text, format).map_err(invalid)?;
        let (vv, pump_flow) = file.volume_valve().map_err(invalid)?;
        let (valve, scales) = to_dimensionless_valve(&vv, pump_flow).map_err(invalid)?;
        let start = file.initial_state(&valve, &scales).map_err(invalid)?;
        // The state is checked as the simulator will (a lift past the stop, say), here.
        relief_valve::sim::HybridModel::check_state(&valve, &start)
            .map_err(|e| invalid(format!("initial state: {e}")))?;
        let initial = (start[0], start[1], start[2]);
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

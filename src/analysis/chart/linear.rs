//! The linear side of the chart: the valve's open equilibrium at a flow, the critical length
//! `L_c(Q)` with the pipe's friction (the analysis of [`crate::hydraulics::stability`]), and
//! the API 520 3 % length.
//!
//! `L_c` at a fixed flow is the root crossing of the characteristic equation about the
//! equilibrium of that flow: [`QuarterWave`] built at the valve pressure `p_v(Q)` with the
//! pipe's friction linearised about Q and `mean_drop: false`, so that the equilibrium does not
//! move with the length (the tank pressure does, `p_v + L·G(Q)`). `valve circuit --stability`
//! at the tank pressure `p_v(Q) + L_c·G(Q)` sees at `L_c` the same equilibrium and so the same
//! crossing.

use serde::Serialize;

use super::{ChartError, ChartSpec};
use crate::hydraulics::PoppetValve;
use crate::hydraulics::friction::{FrictionModel, FrictionParams, SteadyFriction};
use crate::hydraulics::pipe_file::PipeSpec;
use crate::hydraulics::stability::{LinearValve, QuarterWave};

/// The range of lengths `L_c` is looked for in, as `valve circuit --stability` does (m).
pub const CRITICAL_SEARCH: (f64, f64) = (0.01, 1000.0);

/// The fraction of the set pressure the API 520 rule allows as inlet loss.
pub const API_FRACTION: f64 = 0.03;

/// The valve's open equilibrium at a flow.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ValveState {
    /// The pressure at the valve (Pa, gauge).
    pub pressure: f64,
    /// The lift (m): on the stop if the free equilibrium would lie beyond it.
    pub lift: f64,
    pub on_stop: bool,
}

/// The pressure and lift at which the valve passes `flow` in equilibrium: `x = A·(p −
/// p_set)/k`, `flow = Cq·x·√p` (increasing in p), by bisection then Newton to the last bits;
/// on the stop `p = (flow/(Cq·x_max))²`. Refuses a flow at which the valve cannot open.
pub fn valve_equilibrium(valve: &PoppetValve, flow: f64) -> Result<ValveState, ChartError> {
    if !(flow.is_finite() && flow > 0.0) {
        return Err(ChartError(format!(
            "the flow {flow} m³/s: the valve cannot open at a flow <= 0 (its equilibrium is \
             shut)"
        )));
    }
    let (a, k, cq, p_set) = (
        valve.area(),
        valve.stiffness,
        valve.flow_coefficient(),
        valve.set_pressure,
    );
    let q = |p: f64| cq * (a * (p - p_set) / k) * p.sqrt();
    let (mut lo, mut hi) = (p_set, 2.0 * p_set);
    while q(hi) < flow {
        lo = hi;
        hi *= 2.0;
        if !hi.is_finite() {
            return Err(ChartError(format!(
                "the flow {flow} m³/s needs an infinite pressure"
            )));
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if q(mid) < flow {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    let pressure = 0.5 * (lo + hi);
    let lift = a * (pressure - p_set) / k;
    let x_max = valve.shape.max_lift;
    if lift >= x_max {
        let p = (flow / (cq * x_max)).powi(2);
        return Ok(ValveState {
            pressure: p,
            lift: x_max,
            on_stop: true,
        });
    }
    Ok(ValveState {
        pressure,
        lift,
        on_stop: false,
    })
}

/// The steady friction gradient `G(Q)` of the pipe's own model (Pa/m): none for a lossless
/// pipe, Darcy–Weisbach otherwise (the MOC line's steady state).
pub fn model_gradient(pipe: &PipeSpec, flow: f64) -> f64 {
    match pipe.friction {
        FrictionModel::None => 0.0,
        FrictionModel::Steady | FrictionModel::Unsteady => steady(pipe).gradient(flow),
    }
}

fn steady(pipe: &PipeSpec) -> SteadyFriction {
    SteadyFriction::new(
        pipe.density,
        pipe.inner_diameter,
        &FrictionParams {
            model: FrictionModel::Steady,
            ..pipe.friction_params()
        },
    )
}

/// The length at which the steady (Darcy–Weisbach, Colebrook–White) friction loss of the pipe
/// at `flow` is 3 % of the set pressure (m), whatever friction model the dynamics use:
/// `L = 0.03·p_set/G(Q)`.
pub fn three_percent_length(spec: &ChartSpec, flow: f64) -> f64 {
    API_FRACTION * spec.valve.set_pressure / steady(&spec.pipe).gradient(flow)
}

/// `L_c` at one flow and the frequency of the mode that goes unstable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlowCritical {
    pub flow: f64,
    pub valve_pressure: f64,
    pub lift: f64,
    /// `L_c` (m), `None` when no root crosses in [`CRITICAL_SEARCH`] or the plug is on the stop.
    pub critical_length: Option<f64>,
    /// The crossing root's frequency (Hz).
    pub critical_frequency: Option<f64>,
    /// The tank pressure at `L_c` (Pa): what `valve circuit --stability` is given.
    pub tank_pressure_at_critical: Option<f64>,
    /// Why there is no `L_c`.
    pub note: Option<String>,
}

/// The linearisation of the circuit at `flow` (the pipe's friction linearised about it).
pub fn quarter_wave(spec: &ChartSpec, flow: f64) -> Result<QuarterWave, ChartError> {
    let state = valve_equilibrium(&spec.valve, flow)?;
    let linear = QuarterWave::new(
        LinearValve::from(&spec.valve),
        spec.pipe.line_impedance(),
        state.pressure,
    )
    .map_err(|e| ChartError(e.to_string()))?;
    // The equilibrium stays at the flow's whatever the length (the tank pressure moves).
    Ok(match spec.pipe.pipe_friction(false) {
        None => linear,
        Some(friction) => linear.with_friction(friction),
    })
}

/// `L_c(Q)`, its frequency, and the tank pressure that puts `valve circuit --stability` there.
pub fn flow_critical(spec: &ChartSpec, flow: f64) -> FlowCritical {
    let mut out = FlowCritical {
        flow,
        valve_pressure: f64::NAN,
        lift: f64::NAN,
        critical_length: None,
        critical_frequency: None,
        tank_pressure_at_critical: None,
        note: None,
    };
    let state = match valve_equilibrium(&spec.valve, flow) {
        Ok(s) => s,
        Err(e) => {
            out.note = Some(e.0);
            return out;
        }
    };
    (out.valve_pressure, out.lift) = (state.pressure, state.lift);
    if state.on_stop {
        out.note =
            Some("the plug rests on the stop: no Hopf bifurcation of the open equilibrium".into());
        return out;
    }
    let linear = match quarter_wave(spec, flow) {
        Ok(l) => l,
        Err(e) => {
            out.note = Some(e.0);
            return out;
        }
    };
    match linear.critical(CRITICAL_SEARCH.0, CRITICAL_SEARCH.1) {
        Ok(c) => {
            out.critical_length = Some(c.length);
            out.critical_frequency = Some(c.root.frequency());
            out.tank_pressure_at_critical =
                Some(state.pressure + c.length * model_gradient(&spec.pipe, flow));
        }
        Err(e) => out.note = Some(e.to_string()),
    }
    out
}

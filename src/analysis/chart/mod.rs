//! The stability chart of a tank-fed relief valve on an inlet pipe (hydraulics.md §8): over a
//! grid of (flow, pipe length), the linear critical length `L_c(Q)` with the pipe's friction,
//! the nonlinear regime from two starts, the bistable region they show, Hopf criticality at
//! `L_c`, and the API 520 3 % line.
//!
//! **How a flow maps to the circuit.** A grid point `(Q, L)` is the circuit tank → pipe of
//! length L → valve whose open equilibrium passes Q: the valve pressure `p_v(Q)` is the one at
//! which the valve's equilibrium lift `x* = A·(p − p_set)/k` passes `Q = Cq·x*·√p`
//! ([`linear::valve_equilibrium`]), and the tank pressure is `p_t = p_v(Q) + L·G(Q)`, `G` the
//! steady friction gradient of the pipe's own model at Q (none for a lossless pipe). So along
//! a column of the chart the flow is fixed and the tank pressure grows with the length, as
//! when an engineer keeps the relieving flow and lengthens the pipe. A flow ≤ 0 (the valve
//! cannot open) is refused.
//!
//! The module's parts: [`linear`] (the flow's equilibrium, `L_c`, the 3 % line), [`run`] (one
//! simulation and its classification), [`hopf`] (criticality from amplitudes just past `L_c`),
//! [`output`] (CSV and the SVG chart). [`chart`] computes everything; every point is
//! computed on its own, serially, so the chart is the same bits for any thread count and any
//! schedule of [`point`] calls (the Python/Dask binding calls [`point`] per chunk).

pub mod hopf;
pub mod linear;
pub mod output;
pub mod run;

use rayon::prelude::*;
use serde::Serialize;

use crate::hydraulics::PoppetValve;
use crate::hydraulics::moc_line::MocParams;
use crate::hydraulics::pipe_file::PipeSpec;

pub use hopf::{Criticality, Hopf, HopfSample};
pub use linear::{FlowCritical, valve_equilibrium};
pub use run::{Outcome, RegimeClass, RunOptions, Start, Trend};

/// Charts larger than this many points are refused unless forced (each point is two runs).
pub const MAX_POINTS_UNFORCED: usize = 6_400;
/// Never more points than this, even forced.
pub const MAX_POINTS: usize = 1_000_000;

/// One axis: `n` evenly spaced values, ends included (`n = 1`: the single value `from`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChartAxis {
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

impl ChartAxis {
    /// The `i`-th value, the same bits wherever it is computed.
    pub fn value(&self, i: usize) -> f64 {
        if self.n <= 1 {
            self.from
        } else {
            self.from + (self.to - self.from) * (i as f64 / (self.n - 1) as f64)
        }
    }

    pub fn values(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.value(i)).collect()
    }

    fn validate(&self, name: &str, unit: &str) -> Result<(), ChartError> {
        let bad = |m: String| Err(ChartError(m));
        if self.n == 0 {
            return bad(format!("the {name} axis has no points"));
        }
        if !(self.from.is_finite() && self.to.is_finite()) {
            return bad(format!(
                "the {name} range {}..{} {unit} must be finite",
                self.from, self.to
            ));
        }
        if self.n == 1 && self.from != self.to {
            return bad(format!(
                "the {name} axis has one point but the range {}..{} {unit} is not a single value",
                self.from, self.to
            ));
        }
        if self.n > 1 && self.from >= self.to {
            return bad(format!(
                "the {name} range {}..{} {unit} is reversed or empty: it needs from < to",
                self.from, self.to
            ));
        }
        Ok(())
    }
}

/// Why a chart cannot be computed (said before any simulation).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ChartError(pub String);

/// What a chart is computed from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChartSpec {
    pub valve: PoppetValve,
    /// The pipe. The grid's lengths replace its length, and keep its reach length
    /// `length/reaches`: a pipe of length L has `max(1, round(L/Δx))` reaches.
    pub pipe: PipeSpec,
    /// Flows through the valve (m³/s).
    pub flows: ChartAxis,
    /// Pipe lengths (m).
    pub lengths: ChartAxis,
    /// The rated flow of the API 520 3 % rule (m³/s).
    pub rated_flow: f64,
    pub run: RunOptions,
    /// Whether the Hopf criticality is computed at each flow's `L_c` (extra runs per flow).
    pub hopf: bool,
}

impl ChartSpec {
    /// The number of grid points.
    pub fn len(&self) -> usize {
        self.flows.n.saturating_mul(self.lengths.n)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `(flow, length)` of point `index` (flow fastest: `index = i_length·n_flow + i_flow`).
    pub fn grid_point(&self, index: usize) -> (f64, f64) {
        let n = self.flows.n.max(1);
        (self.flows.value(index % n), self.lengths.value(index / n))
    }

    /// The reach length Δx of the pipe file (m).
    pub fn reach_length(&self) -> f64 {
        self.pipe.length / self.pipe.reaches.max(1) as f64
    }

    /// The pipe of length `length`, with the file's reach length.
    pub fn pipe_of(&self, length: f64) -> MocParams {
        let reaches = (length / self.reach_length()).round().max(1.0);
        let mut pipe = self.pipe.with_length(length).moc_params();
        pipe.reaches = reaches.min(usize::MAX as f64) as usize;
        pipe
    }

    /// Refuses everything that would fail or be meaningless, before any simulation: the valve
    /// and pipe parameters, the axes (reversed, empty, non-finite), a flow at which the valve
    /// cannot open, a pipe shorter than the step allows, a grid too large without `force`.
    pub fn validate(&self, force: bool) -> Result<(), ChartError> {
        self.valve
            .validate()
            .map_err(|e| ChartError(format!("valve: {e}")))?;
        let shape = &self.valve.shape;
        if shape.area_coefficients != [0.0; 3] || shape.discharge_coefficients != [0.0; 2] {
            return Err(ChartError(
                "valve: the chart's linear analysis has no flow-force factor f(x) or \
                 lift-dependent Cd(x) yet: area_coefficients and discharge_coefficients must \
                 be absent (or 0)"
                    .into(),
            ));
        }
        self.flows.validate("flow", "m³/s")?;
        self.lengths.validate("length", "m")?;
        if self.flows.from <= 0.0 {
            return Err(ChartError(format!(
                "the flow {} m³/s: the valve cannot open at a flow <= 0 (the equilibrium is \
                 shut), so it has no chart",
                self.flows.from
            )));
        }
        if self.lengths.from <= 0.0 {
            return Err(ChartError(format!(
                "the length {} m must be > 0",
                self.lengths.from
            )));
        }
        if !(self.rated_flow.is_finite() && self.rated_flow > 0.0) {
            return Err(ChartError(format!(
                "the rated flow {} m³/s must be finite and > 0",
                self.rated_flow
            )));
        }
        self.run.validate()?;
        self.pipe
            .validate()
            .map_err(|e| ChartError(format!("pipe: {e}")))?;
        if self.lengths.from < self.reach_length() {
            return Err(ChartError(format!(
                "the length {} m is shorter than one reach of the pipe, length/reaches = {} m: \
                 give the pipe file more reaches or the chart longer pipes",
                self.lengths.from,
                self.reach_length()
            )));
        }
        let longest = self.pipe_of(self.lengths.to);
        if longest.reaches > crate::hydraulics::pipe_file::MAX_REACHES {
            return Err(ChartError(format!(
                "the length {} m is {} reaches of {} m, more than {}",
                self.lengths.to,
                longest.reaches,
                self.reach_length(),
                crate::hydraulics::pipe_file::MAX_REACHES
            )));
        }
        for length in [self.lengths.from, self.lengths.to] {
            self.pipe_of(length)
                .validate()
                .map_err(|e| ChartError(format!("pipe of {length} m: {e}")))?;
        }
        let n = self.len();
        if n > MAX_POINTS {
            return Err(ChartError(format!(
                "a {} × {} chart is {n} points, more than {MAX_POINTS} even forced",
                self.flows.n, self.lengths.n
            )));
        }
        if !force && n > MAX_POINTS_UNFORCED {
            return Err(ChartError(format!(
                "a {} × {} chart is {n} points (two runs each), more than \
                 {MAX_POINTS_UNFORCED} on one machine: force it",
                self.flows.n, self.lengths.n
            )));
        }
        // Every flow's equilibrium and every point's circuit, without running anything.
        for i in 0..self.flows.n {
            let q = self.flows.value(i);
            valve_equilibrium(&self.valve, q)?;
        }
        for &l in &[self.lengths.from, self.lengths.to] {
            run::check_circuit(self, self.flows.from, l)?;
            run::check_circuit(self, self.flows.to, l)?;
        }
        Ok(())
    }
}

/// One grid point: the circuit and its regime from both starts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChartPoint {
    pub flow: f64,
    pub length: f64,
    /// `p_v(Q) + L·G(Q)` (Pa, gauge).
    pub tank_pressure: f64,
    pub from_equilibrium: Outcome,
    pub from_chatter: Outcome,
}

/// What the two starts together say of a point (the chart's colours).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Region {
    /// Stable from both starts.
    Stable,
    /// Stable from the equilibrium, oscillating (flutter or chatter) from chatter: hysteresis.
    Bistable,
    /// Flutter from the equilibrium (whatever the chatter start gives).
    Flutter,
    /// Chatter from the equilibrium.
    Chatter,
    /// Resting on the stop from the equilibrium.
    OnStop,
    /// Either start unresolved, or a combination the list above does not name.
    Unresolved,
}

impl Region {
    pub const ALL: [Region; 6] = [
        Region::Stable,
        Region::Bistable,
        Region::Flutter,
        Region::Chatter,
        Region::OnStop,
        Region::Unresolved,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Region::Stable => "stable",
            Region::Bistable => "bistable",
            Region::Flutter => "flutter",
            Region::Chatter => "chatter",
            Region::OnStop => "on_stop",
            Region::Unresolved => "unresolved",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Region::Stable => "stable from both starts",
            Region::Bistable => "bistable: stable from rest, oscillates from chatter",
            Region::Flutter => "flutter from rest (no impacts)",
            Region::Chatter => "chatter from rest (impacts)",
            Region::OnStop => "resting on the stop",
            Region::Unresolved => "unresolved",
        }
    }
}

impl ChartPoint {
    pub fn region(&self) -> Region {
        use RegimeClass as K;
        match (self.from_equilibrium.class, self.from_chatter.class) {
            (K::Stable, K::Stable) => Region::Stable,
            (K::Stable, K::Flutter | K::Chatter) => Region::Bistable,
            (K::Flutter, _) => Region::Flutter,
            (K::Chatter, _) => Region::Chatter,
            (K::OnStop, _) => Region::OnStop,
            _ => Region::Unresolved,
        }
    }
}

/// What the chart says at one flow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlowSummary {
    pub flow: f64,
    pub linear: FlowCritical,
    /// The smallest grid length at which the equilibrium start does not end stable, with
    /// the grid length below it (`None` when every length ends stable, or the first does not).
    pub rest_boundary: Option<[f64; 2]>,
    /// The same for the chatter start: the nonlinear boundary.
    pub chatter_boundary: Option<[f64; 2]>,
    /// The bistable grid lengths at this flow, lowest and highest (`None`: no hysteresis).
    pub bistable: Option<[f64; 2]>,
    /// The length at which the steady friction loss at this flow is 3 % of the set pressure (m).
    pub three_percent_length: f64,
    pub hopf: Option<Hopf>,
}

/// The whole chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chart {
    pub spec: ChartSpec,
    pub flows: Vec<FlowSummary>,
    /// Row by row, flow fastest.
    pub points: Vec<ChartPoint>,
    /// The API 520 3 % length at the rated flow (m).
    pub api_length: f64,
}

/// One grid point (both runs), serially. Assumes a validated spec.
pub fn point(spec: &ChartSpec, index: usize) -> ChartPoint {
    let (flow, length) = spec.grid_point(index);
    let tank_pressure = run::tank_pressure(spec, flow, length).unwrap_or(f64::NAN);
    ChartPoint {
        flow,
        length,
        tank_pressure,
        from_equilibrium: run::simulate(spec, flow, length, Start::Equilibrium),
        from_chatter: run::simulate(spec, flow, length, Start::Chatter),
    }
}

/// The per-flow summaries of the grid points (in grid order) and the linear results.
pub fn summarise(
    spec: &ChartSpec,
    points: &[ChartPoint],
    linear: Vec<FlowCritical>,
) -> Vec<FlowSummary> {
    let nf = spec.flows.n;
    linear
        .into_iter()
        .enumerate()
        .map(|(i, linear)| {
            let column: Vec<&ChartPoint> = points.iter().skip(i).step_by(nf).collect();
            let boundary = |stable: &dyn Fn(&ChartPoint) -> bool| {
                let first = column.iter().position(|p| !stable(p))?;
                (first > 0).then(|| [column[first - 1].length, column[first].length])
            };
            let rest_boundary = boundary(&|p| p.from_equilibrium.class == RegimeClass::Stable);
            let chatter_boundary = boundary(&|p| p.from_chatter.class == RegimeClass::Stable);
            let bistable: Vec<f64> = column
                .iter()
                .filter(|p| p.region() == Region::Bistable)
                .map(|p| p.length)
                .collect();
            let flow = spec.flows.value(i);
            FlowSummary {
                flow,
                three_percent_length: linear::three_percent_length(spec, flow),
                linear,
                rest_boundary,
                chatter_boundary,
                bistable: bistable.first().zip(bistable.last()).map(|(a, b)| [*a, *b]),
                hopf: None,
            }
        })
        .collect()
}

/// The chart: checks the spec, then the linear analysis per flow, the grid points and (if
/// asked) the Hopf runs, in parallel on rayon's pool; `progress` is told of each point done.
pub fn chart(
    spec: &ChartSpec,
    force: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Chart, ChartError> {
    spec.validate(force)?;
    let linear: Vec<FlowCritical> = (0..spec.flows.n)
        .into_par_iter()
        .map(|i| linear::flow_critical(spec, spec.flows.value(i)))
        .collect();
    let points: Vec<ChartPoint> = (0..spec.len())
        .into_par_iter()
        .map(|i| {
            let p = point(spec, i);
            progress(1);
            p
        })
        .collect();
    let mut flows = summarise(spec, &points, linear);
    if spec.hopf {
        let hopf: Vec<Option<Hopf>> = flows
            .par_iter()
            .map(|f| hopf::criticality(spec, &f.linear))
            .collect();
        for (f, h) in flows.iter_mut().zip(hopf) {
            f.hopf = h;
        }
    }
    Ok(Chart {
        spec: *spec,
        flows,
        points,
        api_length: linear::three_percent_length(spec, spec.rated_flow),
    })
}

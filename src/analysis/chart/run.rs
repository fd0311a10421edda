//! One run of the chart's circuit (tank → MOC pipe → TLM valve FMU adapter, the native
//! co-simulation of [`crate::hydraulics::circuit`]) and the classification of where it ends.
//!
//! **The two starts.** Both start with the pipe in the steady flow Q of the point (the tank
//! at `p_v(Q) + L·G(Q)`, the friction drop along the pipe, `p_v(Q)` at the valve):
//! - [`Start::Equilibrium`]: the plug at rest at its equilibrium lift times `1 + kick`;
//! - [`Start::Chatter`]: the plug at rest on the seat. This is the open valve slammed shut: the
//!   flow stopping at the valve sends Joukowsky's `Zc·Q` back up the pipe and throws the plug
//!   open against it, the largest disturbance of the point that the same formula defines
//!   everywhere (it scales with the flow), and the one that lands in a coexisting
//!   chatter/flutter cycle where there is one (checked against longer runs in the tests).
//!
//! **The run.** Communication step `h = Δt/k`, `Δt = L/(N·a)` the reach time and
//! `k = ⌈steps_per_delay/N⌉`, so at least `steps_per_delay` steps per line delay; duration
//! `cycles` slow periods `P = max(2π/√(k/m), 4L/a)` (the valve's own period or the pipe's
//! quarter-wave period, whichever is longer).
//!
//! **Classification** from the second half of the run. Returns are the falling crossings of
//! the lift through the equilibrium lift; each carries its interval, its peak and trough
//! (parabolic through the three samples about the extremum) and the impacts since the last.
//! - impacts (on the seat or the stop) in the second half → [`RegimeClass::Chatter`], periodic when every return's
//!   interval, peak and impacts repeat those `p` returns earlier (to `period_tol`);
//! - the plug held on the stop through the last quarter → [`RegimeClass::OnStop`];
//! - else the mean half peak-to-peak lift of the returns in the last quarter over that of the
//!   third quarter is the trend: decaying (below `1 − growth_tol`) is
//!   [`RegimeClass::Stable`], growing (above `1 + growth_tol`) is [`RegimeClass::Flutter`],
//!   steady is flutter when the amplitude is at least `flutter_amplitude` of the equilibrium
//!   lift and stable otherwise; an amplitude below `rest_amplitude` of the lift is stable, and
//!   so is a last quarter without returns whose lift stays within `flutter_amplitude` of the
//!   equilibrium's, or stays on one side of it and comes closer at the quarter's start, middle
//!   and end (settling from one side).
//! - a run that failed, or that stopped oscillating away from the equilibrium, is
//!   [`RegimeClass::Unresolved`] with the reason.
//!
//! So the class says where the run is heading at its end: a slowly decaying oscillation is
//! stable and a slowly growing one flutter, whatever it would become later.

use serde::Serialize;

use super::linear::{model_gradient, valve_equilibrium};
use super::{ChartError, ChartSpec};
use crate::components::circuit_ends::TlmValve;
use crate::components::si_variables::SiVar;
use crate::fmi::model_interface::FmiModel;
use crate::hydraulics::circuit::LineCircuit;
use crate::hydraulics::moc_line::MocLine;
use crate::hydraulics::tank::Tank;

/// The starts of a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    Equilibrium,
    Chatter,
}

/// Where a run ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RegimeClass {
    Stable,
    /// Oscillation without impacts.
    Flutter,
    /// Impacting, periodic or not.
    Chatter,
    /// Resting on the lift stop.
    OnStop,
    Unresolved,
}

impl RegimeClass {
    pub fn name(self) -> &'static str {
        match self {
            RegimeClass::Stable => "stable",
            RegimeClass::Flutter => "flutter",
            RegimeClass::Chatter => "chatter",
            RegimeClass::OnStop => "on_stop",
            RegimeClass::Unresolved => "unresolved",
        }
    }
}

/// The amplitude's trend over the second half of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Trend {
    Decaying,
    Steady,
    Growing,
    /// Too few returns to tell.
    None,
}

impl Trend {
    pub fn name(self) -> &'static str {
        match self {
            Trend::Decaying => "decaying",
            Trend::Steady => "steady",
            Trend::Growing => "growing",
            Trend::None => "none",
        }
    }
}

/// How runs are made and classified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunOptions {
    /// The relative lift disturbance of the equilibrium start.
    pub kick: f64,
    /// At least this many communication steps per line delay (≥ 2).
    pub steps_per_delay: usize,
    /// The run's duration in slow periods `max(2π/√(k/m), 4L/a)`.
    pub cycles: f64,
    /// The dead band of the amplitude ratio between the last two quarters.
    pub growth_tol: f64,
    /// Below this amplitude (relative to the equilibrium lift) the valve is at rest.
    pub rest_amplitude: f64,
    /// A steady oscillation at least this large (relative to the lift) is flutter.
    pub flutter_amplitude: f64,
    /// Returns repeat when intervals and peaks agree to this (relative to the interval and
    /// to the equilibrium lift).
    pub period_tol: f64,
    /// The longest period looked for (returns).
    pub max_period: usize,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            kick: 1e-3,
            steps_per_delay: 8,
            cycles: 80.0,
            growth_tol: 1e-3,
            rest_amplitude: 1e-9,
            flutter_amplitude: 1e-2,
            period_tol: 1e-2,
            max_period: 16,
        }
    }
}

impl RunOptions {
    pub fn validate(&self) -> Result<(), ChartError> {
        let bad = |m: String| Err(ChartError(m));
        if !(self.kick.is_finite() && self.kick.abs() <= 1.0) {
            return bad(format!(
                "the kick {} must be finite and in [-1, 1]",
                self.kick
            ));
        }
        if self.steps_per_delay < 2 || self.steps_per_delay > 10_000 {
            return bad(format!(
                "steps per delay {} must be in [2, 10000] (the line needs T >= 2h)",
                self.steps_per_delay
            ));
        }
        if !(self.cycles.is_finite() && self.cycles >= 8.0 && self.cycles <= 1e5) {
            return bad(format!(
                "cycles {} must be in [8, 1e5] (a quarter of the run is compared with the next)",
                self.cycles
            ));
        }
        for (name, v) in [
            ("growth tolerance", self.growth_tol),
            ("rest amplitude", self.rest_amplitude),
            ("flutter amplitude", self.flutter_amplitude),
            ("period tolerance", self.period_tol),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(format!("the {name} {v} must be finite and >= 0"));
            }
        }
        if self.max_period == 0 {
            return bad("the longest period looked for must be at least 1".into());
        }
        Ok(())
    }
}

/// Where one run ends, and the evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    pub class: RegimeClass,
    pub trend: Trend,
    /// Mean amplitude of the last quarter over that of the third (NaN without returns).
    pub ratio: f64,
    /// Mean half peak-to-peak lift of the last quarter's returns (m).
    pub amplitude: f64,
    /// Returns per period, when periodic.
    pub period: Option<usize>,
    /// The period (s), when periodic.
    pub period_time: Option<f64>,
    /// Impacts per period when periodic, else over the second half of the run.
    pub impacts: u64,
    /// Returns in the second half.
    pub returns: usize,
    /// The lowest and highest lift of the last quarter (m).
    pub lift_range: [f64; 2],
    /// The run's length (s).
    pub duration: f64,
    pub error: Option<String>,
}

impl Outcome {
    fn failed(error: String, duration: f64) -> Self {
        Self {
            class: RegimeClass::Unresolved,
            trend: Trend::None,
            ratio: f64::NAN,
            amplitude: f64::NAN,
            period: None,
            period_time: None,
            impacts: 0,
            returns: 0,
            lift_range: [f64::NAN; 2],
            duration,
            error: Some(error),
        }
    }
}

/// The tank pressure of a point, `p_v(Q) + L·G(Q)` (Pa).
pub fn tank_pressure(spec: &ChartSpec, flow: f64, length: f64) -> Result<f64, ChartError> {
    let state = valve_equilibrium(&spec.valve, flow)?;
    Ok(state.pressure + length * model_gradient(&spec.pipe, flow))
}

/// The circuit of a point, ready to run.
type Circuit = LineCircuit<Tank, TlmValve, MocLine>;

struct Setup {
    circuit: Circuit,
    /// The equilibrium lift (the section, and the scale of amplitudes) (m).
    lift: f64,
    /// The slow period P (s).
    slow_period: f64,
}

fn build(
    spec: &ChartSpec,
    flow: f64,
    length: f64,
    start: Start,
    kick: f64,
) -> Result<Setup, ChartError> {
    let err = |e: String| ChartError(format!("Q = {flow} m³/s, L = {length} m: {e}"));
    let state = valve_equilibrium(&spec.valve, flow)?;
    let pipe = spec.pipe_of(length);
    let tank = tank_pressure(spec, flow, length)?;
    let line = MocLine::new(pipe, tank, flow).map_err(|e| err(e.to_string()))?;
    let lift = match start {
        Start::Equilibrium if state.on_stop => state.lift,
        Start::Equilibrium => state.lift * (1.0 + kick),
        Start::Chatter => 0.0,
    };
    let [_, c2] = crate::hydraulics::pipe::TlmLine::wave_variables(&line);
    let zc = crate::hydraulics::pipe::TlmLine::impedance(&line);
    let valve = TlmValve::new(
        &spec.valve,
        lift,
        0.0,
        [(SiVar::Wave, c2), (SiVar::Impedance, zc)],
    )
    .map_err(|e| err(e.0))?;
    let reaches = pipe.reaches.max(1);
    let per_reach = spec.run.steps_per_delay.div_ceil(reaches).max(1);
    let h = pipe.reach_time() / per_reach as f64;
    let tank = Tank::new(tank).map_err(|e| err(e.to_string()))?;
    let circuit = LineCircuit::new(tank, line, valve, h).map_err(|e| err(e.to_string()))?;
    let valve_period = std::f64::consts::TAU * (spec.valve.mass / spec.valve.stiffness).sqrt();
    Ok(Setup {
        circuit,
        lift: state.lift,
        slow_period: valve_period.max(4.0 * pipe.line.delay()),
    })
}

/// The most communication steps of one run (seconds each on this machine).
pub const MAX_STEPS_PER_RUN: f64 = 1e6;

/// Builds the circuit of a point without running it (for validation).
pub fn check_circuit(spec: &ChartSpec, flow: f64, length: f64) -> Result<(), ChartError> {
    for start in [Start::Equilibrium, Start::Chatter] {
        let setup = build(spec, flow, length, start, spec.run.kick)?;
        let steps = spec.run.cycles * setup.slow_period / setup.circuit.step_size();
        if steps > MAX_STEPS_PER_RUN {
            return Err(ChartError(format!(
                "Q = {flow} m³/s, L = {length} m: {steps:.3e} communication steps per run, \
                 more than {MAX_STEPS_PER_RUN:.0e}: fewer cycles or steps per delay"
            )));
        }
    }
    Ok(())
}

/// The duration of the chart's run at a point (s).
pub fn duration(spec: &ChartSpec, flow: f64, length: f64) -> f64 {
    build(spec, flow, length, Start::Equilibrium, spec.run.kick)
        .map_or(f64::NAN, |s| spec.run.cycles * s.slow_period)
}

/// The chart's run of a point from `start`.
pub fn simulate(spec: &ChartSpec, flow: f64, length: f64, start: Start) -> Outcome {
    run_for(spec, flow, length, start, spec.run.kick, None)
}

/// A run from `start` with the relative `kick` (equilibrium start), for `duration` seconds
/// (default: the chart's `cycles` slow periods), classified.
pub fn run_for(
    spec: &ChartSpec,
    flow: f64,
    length: f64,
    start: Start,
    kick: f64,
    duration: Option<f64>,
) -> Outcome {
    let setup = match build(spec, flow, length, start, kick) {
        Ok(s) => s,
        Err(e) => return Outcome::failed(e.0, f64::NAN),
    };
    let t_end = duration.unwrap_or(spec.run.cycles * setup.slow_period);
    let x_max = spec.valve.shape.max_lift;
    match record(setup.circuit, setup.lift, t_end) {
        Ok(rec) => classify(&rec, &spec.run, setup.lift, x_max, t_end),
        Err(e) => Outcome::failed(e, t_end),
    }
}

/// A falling crossing of the section and what happened since the previous one.
#[derive(Debug, Clone, Copy)]
struct Return {
    time: f64,
    peak: f64,
    trough: f64,
    impacts: u64,
}

struct Record {
    returns: Vec<Return>,
    /// Impacts over the second half.
    impacts_late: u64,
    /// The lift's lowest and highest sample of the last quarter.
    last_quarter: [f64; 2],
    /// The lift at the start of the last quarter, at its middle, and at the end.
    quarter_marks: [f64; 3],
}

/// The vertex value of the parabola through three equally spaced samples.
fn vertex(a: f64, b: f64, c: f64) -> f64 {
    let den = a - 2.0 * b + c;
    if den == 0.0 {
        return b;
    }
    b - (c - a) * (c - a) / (8.0 * den)
}

fn record(mut circuit: Circuit, section: f64, t_end: f64) -> Result<Record, String> {
    let h = circuit.step_size();
    let mut returns = Vec::new();
    // Impacts on the seat and on the stop alike.
    let impacts_now = |c: &Circuit| {
        let count = |key| c.downstream.fmu.get_integer(key).unwrap_or(0).max(0) as u64;
        count(SiVar::ImpactCount) + count(SiVar::StopImpactCount)
    };
    let mut x = [circuit.downstream.lift(); 3];
    let (mut peak, mut trough) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut impacts_at_return = impacts_now(&circuit);
    let mut impacts_half = None;
    let mut last_quarter = [f64::INFINITY, f64::NEG_INFINITY];
    let mut quarter_marks = [f64::NAN; 3];
    while circuit.time() < t_end * (1.0 - 1e-12) {
        circuit.step().map_err(|e| e.to_string())?;
        let t = circuit.time();
        x = [x[1], x[2], circuit.downstream.lift()];
        if !x[2].is_finite() {
            return Err(format!("the lift is {} at t = {t} s", x[2]));
        }
        if impacts_half.is_none() && t >= 0.5 * t_end {
            impacts_half = Some(impacts_now(&circuit));
        }
        if t >= 0.75 * t_end {
            last_quarter = [last_quarter[0].min(x[2]), last_quarter[1].max(x[2])];
            if quarter_marks[0].is_nan() {
                quarter_marks[0] = x[2];
            }
        }
        if t >= 0.875 * t_end && quarter_marks[1].is_nan() {
            quarter_marks[1] = x[2];
        }
        quarter_marks[2] = x[2];
        if x[1] >= x[0] && x[1] > x[2] {
            peak = peak.max(vertex(x[0], x[1], x[2]).max(x[1]));
        }
        if x[1] <= x[0] && x[1] < x[2] {
            trough = trough.min(vertex(x[0], x[1], x[2]).min(x[1]).max(0.0));
        }
        trough = trough.min(x[2]);
        peak = peak.max(x[2]);
        if x[1] > section && x[2] <= section {
            let time = t - h + h * (x[1] - section) / (x[1] - x[2]);
            let impacts = impacts_now(&circuit);
            returns.push(Return {
                time,
                peak,
                trough,
                impacts: impacts - impacts_at_return,
            });
            impacts_at_return = impacts;
            (peak, trough) = (x[2], x[2]);
        }
    }
    let end = impacts_now(&circuit);
    Ok(Record {
        returns,
        impacts_late: end - impacts_half.unwrap_or(end),
        last_quarter,
        quarter_marks,
    })
}

/// The smallest `p` with which the returns repeat.
fn period_of(returns: &[Return], tol: f64, scale: f64, max_period: usize) -> Option<usize> {
    let n = returns.len();
    let interval = |i: usize| returns[i].time - returns[i - 1].time;
    (1..=max_period).find(|&p| {
        n > 2 * p
            && (p + 1..n).all(|i| {
                let (a, b) = (&returns[i], &returns[i - p]);
                (interval(i) - interval(i - p)).abs() <= tol * interval(i)
                    && (a.peak - b.peak).abs() <= tol * scale
                    && (a.trough - b.trough).abs() <= tol * scale
                    && a.impacts == b.impacts
            })
    })
}

fn mean_amplitude(returns: &[Return]) -> f64 {
    returns
        .iter()
        .map(|r| 0.5 * (r.peak - r.trough))
        .sum::<f64>()
        / returns.len() as f64
}

fn classify(rec: &Record, options: &RunOptions, lift: f64, x_max: f64, t_end: f64) -> Outcome {
    // A return's peak, trough and impacts cover the time since the previous return: it
    // belongs to a window only when that return is in the window too.
    let within = |from: f64, to: f64| -> Vec<Return> {
        rec.returns
            .windows(2)
            .filter(|w| w[0].time >= from && w[1].time < to)
            .map(|w| w[1])
            .collect()
    };
    let late = within(0.5 * t_end, f64::INFINITY);
    let third = within(0.5 * t_end, 0.75 * t_end);
    let fourth = within(0.75 * t_end, f64::INFINITY);
    let scale = lift.abs().max(f64::MIN_POSITIVE);
    let period = period_of(&late, options.period_tol, scale, options.max_period);
    let period_time = period.map(|p| {
        let n = late.len();
        late[n - 1].time - late[n - 1 - p].time
    });
    let amplitude = if fourth.is_empty() {
        0.5 * (rec.last_quarter[1] - rec.last_quarter[0])
    } else {
        mean_amplitude(&fourth)
    };
    let ratio = if third.is_empty() || fourth.is_empty() {
        f64::NAN
    } else {
        mean_amplitude(&fourth) / mean_amplitude(&third)
    };
    let trend = if !ratio.is_finite() {
        Trend::None
    } else if ratio < 1.0 - options.growth_tol {
        Trend::Decaying
    } else if ratio > 1.0 + options.growth_tol {
        Trend::Growing
    } else {
        Trend::Steady
    };
    let mut out = Outcome {
        class: RegimeClass::Unresolved,
        trend,
        ratio,
        amplitude,
        period,
        period_time,
        impacts: rec.impacts_late,
        returns: late.len(),
        lift_range: rec.last_quarter,
        duration: t_end,
        error: None,
    };
    if rec.impacts_late > 0 {
        out.class = RegimeClass::Chatter;
        if let Some(p) = period {
            out.impacts = late[late.len() - p..].iter().map(|r| r.impacts).sum();
        }
        return out;
    }
    if x_max.is_finite() && rec.last_quarter[0] >= x_max * (1.0 - 1e-9) {
        out.class = RegimeClass::OnStop;
        return out;
    }
    // Without returns in the last quarter, a lift that stays near the equilibrium's is
    // settling on it (from one side, or below the rest amplitude).
    let near = |tol: f64| {
        (rec.last_quarter[1] - lift).abs() <= tol * scale
            && (rec.last_quarter[0] - lift).abs() <= tol * scale
    };
    // Or it approaches the equilibrium's from one side, closer at each mark of the last
    // quarter (a slow real mode, or the tail of a decaying cycle offset from it).
    let one_side = (rec.last_quarter[0] - lift).signum() == (rec.last_quarter[1] - lift).signum();
    let [d0, d1, d2] = rec.quarter_marks.map(|x| (x - lift).abs());
    let approaching = one_side && d2 < d1 && d1 < d0;
    if fourth.is_empty() && (near(options.flutter_amplitude) || approaching) {
        out.class = RegimeClass::Stable;
        return out;
    }
    if amplitude <= options.rest_amplitude * scale {
        if near(1e-6) || trend != Trend::None {
            out.class = RegimeClass::Stable;
        } else {
            out.error = Some(format!(
                "no oscillation, but the lift {}..{} m is not the equilibrium's {lift} m",
                rec.last_quarter[0], rec.last_quarter[1]
            ));
        }
        return out;
    }
    out.class = match trend {
        Trend::Decaying => RegimeClass::Stable,
        Trend::Growing => RegimeClass::Flutter,
        Trend::Steady if amplitude >= options.flutter_amplitude * scale => RegimeClass::Flutter,
        Trend::Steady => RegimeClass::Stable,
        Trend::None => {
            out.error = Some(format!(
                "too few returns in the second half ({}) to tell a trend",
                late.len()
            ));
            RegimeClass::Unresolved
        }
    };
    out
}

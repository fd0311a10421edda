//! `valve simulate`: a run with samples, events and a summary; dimensionless (model.md) from
//! the flags, or in SI (hydraulics.md §1) from a parameter file (`--params`), run as the same
//! model through the exact scaling and written back in SI units.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use relief_valve::hydraulics::Scales;
use relief_valve::hydraulics::scaling::to_dimensionless_valve;
use relief_valve::model::hybrid_model::Side;
use relief_valve::model::{LIFT, PRESSURE, ReliefValve, State, VELOCITY};
use relief_valve::sim::{Event, Mode, Observer, Simulator};

use relief_valve::limits::{MAX_RUN_TIME, MAX_SAMPLES, readable};

use crate::common::{
    CliError, CliResult, InitialArgs, ModelArgs, OutputFile, SiFile, SolverArgs, simulator,
};

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// End time of the run (seconds with --params).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub t_end: f64,
    /// Sample interval of --output (seconds with --params).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 0.001)]
    pub dt: f64,
    /// An SI parameter file (TOML, or JSON by its .json name; see examples/valve-si.toml): the
    /// run, its outputs and the summary are in SI units. Replaces the model and initial flags.
    #[arg(long, conflicts_with_all = ["q", "delta", "r", "kappa", "beta", "eps", "lift", "velocity", "pressure"])]
    pub params: Option<PathBuf>,
    /// CSV of samples: time,lift,velocity,pressure,valve_flow,mode (with --params, each header
    /// carries its unit: time (s),lift (m),...); mode is flight, stick (on the seat) or
    /// "stick at stop".
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// CSV of events: time,kind,lift,velocity,pressure (the state just before the event).
    #[arg(long)]
    pub events: Option<PathBuf>,
    /// Print a JSON summary: counts and the final state.
    #[arg(long)]
    pub summary: bool,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
    #[command(flatten)]
    pub initial: InitialArgs,
}

/// The units the outputs are written in.
#[derive(Debug, Clone, Copy)]
enum Units {
    /// model.md's, as the simulator runs.
    Dimensionless,
    /// SI, through the scales of the parameter file's valve.
    Si(Scales),
}

impl Units {
    fn time(&self, t: f64) -> f64 {
        match self {
            Units::Dimensionless => t,
            Units::Si(s) => t * s.t_ref,
        }
    }

    /// The model time of an SI time.
    fn model_time(&self, t: f64) -> f64 {
        match self {
            Units::Dimensionless => t,
            Units::Si(s) => t / s.t_ref,
        }
    }

    /// (lift, velocity, pressure, valve flow) of `valve` at `y`.
    fn values(&self, valve: &ReliefValve, y: &State<3>) -> [f64; 4] {
        let flow = valve.valve_flow(y);
        match self {
            Units::Dimensionless => [y[LIFT], y[VELOCITY], y[PRESSURE], flow],
            Units::Si(s) => {
                let si = s.to_si(y);
                [si[0], si[1], si[2], flow * s.q_ref]
            }
        }
    }

    /// A column name with its unit.
    fn column(&self, name: &str, unit: &str) -> String {
        match self {
            Units::Dimensionless => name.to_string(),
            Units::Si(_) => format!("{name} [{unit}]"),
        }
    }

    fn sample_header(&self) -> String {
        [
            self.column("time", "s"),
            self.column("lift", "m"),
            self.column("velocity", "m/s"),
            self.column("pressure", "Pa"),
            self.column("valve_flow", "m3/s"),
            "mode".to_string(),
        ]
        .join(",")
    }

    /// The events' columns; a valve with a stop adds the surface of each event (seat or stop).
    fn event_header(&self, stop: bool) -> String {
        let mut columns = vec![
            self.column("time", "s"),
            "kind".to_string(),
            self.column("lift", "m"),
            self.column("velocity", "m/s"),
            self.column("pressure", "Pa"),
        ];
        if stop {
            columns.push("surface".to_string());
        }
        columns.join(",")
    }
}

/// Writes samples and events as they come; the first write error is kept and reported.
struct CsvWriter {
    units: Units,
    valve: ReliefValve,
    samples: Option<OutputFile>,
    events: Option<OutputFile>,
    error: Option<CliError>,
}

impl CsvWriter {
    fn keep(&mut self, result: std::io::Result<()>, samples: bool) {
        if let (Err(e), None) = (result, &self.error) {
            let file = if samples { &self.samples } else { &self.events };
            self.error = Some(match file {
                Some(f) => f.failed(e),
                None => e.into(),
            });
        }
    }
}

impl Observer<3> for CsvWriter {
    fn on_event(&mut self, e: &Event<3>) {
        let t = self.units.time(e.time);
        let [x, v, p, _] = self.units.values(&self.valve, &e.before);
        let surface = match (has_stop(&self.valve), e.side) {
            (false, _) => "",
            (true, Side::Lower) => ",seat",
            (true, Side::Upper) => ",stop",
        };
        if let Some(out) = self.events.as_mut() {
            let line = writeln!(out.writer(), "{t},{},{x},{v},{p}{surface}", e.kind.name());
            self.keep(line, false);
        }
    }

    fn on_sample(&mut self, t: f64, y: &State<3>, mode: Mode) {
        let (t, [x, v, p, q]) = (self.units.time(t), self.units.values(&self.valve, y));
        // Resting on the stop is told from resting on the seat by the lift, which the
        // simulator puts exactly on the surface it rests on (0 on the seat).
        let side = if y[LIFT] > 0.0 {
            Side::Upper
        } else {
            Side::Lower
        };
        if let Some(out) = self.samples.as_mut() {
            let line = writeln!(
                out.writer(),
                "{t},{x},{v},{p},{q},{}",
                mode_name(mode, side)
            );
            self.keep(line, true);
        }
    }
}

/// The SI run of a parameter file: the thesis model in scaled variables, and its scales.
fn si_simulator(
    path: &Path,
    solver: &crate::common::SolverArgs,
) -> CliResult<(Simulator<ReliefValve, 3>, Units)> {
    let file = SiFile::read(path)?;
    let (vv, pump_flow) = file.volume_valve()?;
    let (valve, scales) = to_dimensionless_valve(&vv, pump_flow)?;
    let start = file
        .initial_state(&valve, &scales)
        .map_err(|e| CliError(e.to_string()))?;
    let sim = Simulator::new(valve, 0.0, start, solver.options()?)?;
    Ok((sim, Units::Si(scales)))
}

/// A mode's name in the outputs: resting on the stop is "stick at stop".
fn mode_name(mode: Mode, side: Side) -> &'static str {
    match (mode, side) {
        (Mode::Stick, Side::Upper) => "stick at stop",
        _ => mode.name(),
    }
}

/// Whether the valve has a lift stop (its events then name their surface).
fn has_stop(valve: &ReliefValve) -> bool {
    valve.shape().has_stop()
}

pub fn run(args: &SimulateArgs) -> CliResult {
    if !(args.t_end.is_finite() && args.t_end >= 0.0) {
        return Err(CliError(format!(
            "--t-end {} must be a finite time >= 0",
            readable(args.t_end)
        )));
    }
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(CliError(format!(
            "--dt {} must be a positive finite interval",
            readable(args.dt)
        )));
    }
    if args.output.is_some() && args.t_end / args.dt > MAX_SAMPLES {
        return Err(CliError(format!(
            "--t-end {} with --dt {} would write {} samples (at most {}); use a larger --dt",
            readable(args.t_end),
            readable(args.dt),
            readable((args.t_end / args.dt).round()),
            readable(MAX_SAMPLES)
        )));
    }
    let (mut sim, units) = match &args.params {
        Some(path) => si_simulator(path, &args.solver)?,
        None => (
            simulator(&args.model, &args.solver, &args.initial)?,
            Units::Dimensionless,
        ),
    };
    let model_end = units.model_time(args.t_end);
    if model_end > MAX_RUN_TIME {
        return Err(CliError(format!(
            "--t-end {} is {} model time units, longer than the longest run, {} (about half an \
             hour at the defaults); cut the study into shorter runs",
            readable(args.t_end),
            readable(model_end),
            readable(MAX_RUN_TIME)
        )));
    }
    // Open the outputs first, so an unwritable path fails before the run.
    let mut writer = CsvWriter {
        units,
        valve: *sim.model(),
        samples: args.output.as_deref().map(OutputFile::create).transpose()?,
        events: args.events.as_deref().map(OutputFile::create).transpose()?,
        error: None,
    };
    if let Some(out) = writer.samples.as_mut() {
        let header = writeln!(out.writer(), "{}", units.sample_header());
        header.map_err(|e| out.failed(e))?;
    }
    if let Some(out) = writer.events.as_mut() {
        let header = writeln!(
            out.writer(),
            "{}",
            units.event_header(has_stop(sim.model()))
        );
        header.map_err(|e| out.failed(e))?;
    }
    let (mut t_end, dt) = (units.model_time(args.t_end), units.model_time(args.dt));
    // An end time on the sample grid stays on it through the scaling's rounding, so the last
    // sample is written.
    let n = (t_end / dt).round();
    if (n * dt - t_end).abs() <= 1e-12 * t_end {
        t_end = t_end.max(n * dt);
    }
    if writer.samples.is_some() {
        sim.advance_sampled(t_end, dt, &mut writer)?;
    } else {
        sim.advance_to(t_end, &mut writer)?;
    }
    if let Some(e) = writer.error.take() {
        return Err(e);
    }
    for file in [writer.samples.take(), writer.events.take()]
        .into_iter()
        .flatten()
    {
        file.finish()?;
    }
    if args.summary {
        let [lift, velocity, pressure, valve_flow] = units.values(sim.model(), sim.state());
        let mut summary = serde_json::json!({
            "time": units.time(sim.time()),
            "mode": mode_name(sim.mode(), sim.contact()),
            "lift": lift,
            "velocity": velocity,
            "pressure": pressure,
            "valve_flow": valve_flow,
            "counts": sim.counts(),
        });
        if let Units::Si(scales) = units {
            summary["units"] = serde_json::json!({
                "time": "s", "lift": "m", "velocity": "m/s", "pressure": "Pa", "valve_flow": "m3/s"
            });
            summary["scales"] = serde_json::to_value(scales)?;
            summary["groups"] = serde_json::to_value(sim.model().params)?;
        }
        crate::common::println(format!("{summary}"))?;
    }
    Ok(())
}

//! `valve simulate`: a run with samples, events and a summary.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use relief_valve::model::{LIFT, PRESSURE, State, VELOCITY, flight};
use relief_valve::sim::{Event, Mode, Observer};

use crate::common::{
    CliError, CliResult, InitialArgs, ModelArgs, OutputFile, SolverArgs, simulator,
};

/// More samples than this is a mistake (about 10 GB of CSV), not a request.
const MAX_SAMPLES: f64 = 1e8;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// End time of the run.
    #[arg(long)]
    pub t_end: f64,
    /// Sample interval of --output.
    #[arg(long, default_value_t = 0.001)]
    pub dt: f64,
    /// CSV of samples: time,lift,velocity,pressure,valve_flow,mode.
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

/// Writes samples and events as they come; the first write error is kept and reported.
struct CsvWriter {
    samples: Option<OutputFile>,
    events: Option<OutputFile>,
    error: Option<std::io::Error>,
}

impl CsvWriter {
    fn keep(&mut self, result: std::io::Result<()>) {
        if let (Err(e), None) = (result, &self.error) {
            self.error = Some(e);
        }
    }
}

impl Observer<3> for CsvWriter {
    fn on_event(&mut self, e: &Event<3>) {
        if let Some(out) = self.events.as_mut() {
            let y = &e.before;
            let line = writeln!(
                out.writer(),
                "{},{},{},{},{}",
                e.time,
                e.kind.name(),
                y[LIFT],
                y[VELOCITY],
                y[PRESSURE]
            );
            self.keep(line);
        }
    }

    fn on_sample(&mut self, t: f64, y: &State<3>, mode: Mode) {
        if let Some(out) = self.samples.as_mut() {
            let line = writeln!(
                out.writer(),
                "{},{},{},{},{},{}",
                t,
                y[LIFT],
                y[VELOCITY],
                y[PRESSURE],
                flight::valve_flow(y),
                mode.name()
            );
            self.keep(line);
        }
    }
}

pub fn run(args: &SimulateArgs) -> CliResult {
    if !(args.t_end.is_finite() && args.t_end >= 0.0) {
        return Err(CliError(format!(
            "--t-end {} must be a finite time >= 0",
            args.t_end
        )));
    }
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(CliError(format!(
            "--dt {} must be a positive finite interval",
            args.dt
        )));
    }
    if args.output.is_some() && args.t_end / args.dt > MAX_SAMPLES {
        return Err(CliError(format!(
            "--t-end {} with --dt {} would write {:.0} samples (at most {MAX_SAMPLES:e}); use a larger --dt",
            args.t_end,
            args.dt,
            args.t_end / args.dt
        )));
    }
    let mut sim = simulator(&args.model, &args.solver, &args.initial)?;
    // Open the outputs first, so an unwritable path fails before the run.
    let mut writer = CsvWriter {
        samples: args.output.as_deref().map(OutputFile::create).transpose()?,
        events: args.events.as_deref().map(OutputFile::create).transpose()?,
        error: None,
    };
    if let Some(out) = writer.samples.as_mut() {
        writeln!(out.writer(), "time,lift,velocity,pressure,valve_flow,mode")?;
    }
    if let Some(out) = writer.events.as_mut() {
        writeln!(out.writer(), "time,kind,lift,velocity,pressure")?;
    }
    if writer.samples.is_some() {
        sim.advance_sampled(args.t_end, args.dt, &mut writer)?;
    } else {
        sim.advance_to(args.t_end, &mut writer)?;
    }
    if let Some(e) = writer.error.take() {
        return Err(e.into());
    }
    for file in [writer.samples.take(), writer.events.take()]
        .into_iter()
        .flatten()
    {
        file.finish()?;
    }
    if args.summary {
        let y = sim.state();
        let summary = serde_json::json!({
            "time": sim.time(),
            "mode": sim.mode().name(),
            "lift": y[LIFT],
            "velocity": y[VELOCITY],
            "pressure": y[PRESSURE],
            "counts": sim.counts(),
        });
        println!("{summary}");
    }
    Ok(())
}

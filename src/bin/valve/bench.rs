//! `valve bench`: throughput of the native simulator, printed as numbers and ratios (a
//! benchmark, never a test: the machines are shared and noisy).

use std::time::Instant;

use clap::Args;
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{SimOptions, Simulator};
use relief_valve::solver::{Method, Tolerances};

use crate::common::{CliError, CliResult};

/// The target throughput.
const TARGET_IMPACTS_PER_SECOND: f64 = 1e6;

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// End time of each run (from release, q = 0.01).
    #[arg(long, default_value_t = 100.0)]
    pub t_end: f64,
    /// Relative tolerance.
    #[arg(long, default_value_t = Tolerances::default().rtol)]
    pub rtol: f64,
    /// Runs per method; the fastest is reported.
    #[arg(long, default_value_t = 20)]
    pub repeat: u32,
    /// Only this method (default: both).
    #[arg(long)]
    pub method: Option<Method>,
}

pub fn run(args: &BenchArgs) -> CliResult {
    if args.repeat == 0 || !(args.t_end.is_finite() && args.t_end > 0.0) {
        return Err(CliError(
            "--repeat must be >= 1 and --t-end positive".into(),
        ));
    }
    let params = ValveParams::default();
    let valve = ReliefValve::new(params)?;
    let start = State::<3>::from(params.release_state());
    println!(
        "native simulator, t in [0, {}], q = {}, rtol = {}",
        args.t_end, params.q, args.rtol
    );
    println!(
        "{:<8} {:>12} {:>9} {:>9} {:>9} {:>15} {:>12} {:>10}",
        "method",
        "wall [ms]",
        "impacts",
        "bypasses",
        "steps",
        "impacts/s",
        "evals/impact",
        "vs target"
    );
    let methods = args
        .method
        .map_or(vec![Method::Dopri5, Method::Dop853], |m| vec![m]);
    for method in methods {
        let tolerances = Tolerances {
            rtol: args.rtol,
            ..Tolerances::default()
        };
        let options = SimOptions {
            method,
            tolerances,
            ..SimOptions::default()
        };
        let mut best = f64::INFINITY;
        let mut counts = None;
        for _ in 0..args.repeat {
            let mut sim = Simulator::new(valve, 0.0, start, options)?;
            let clock = Instant::now();
            sim.advance_to(args.t_end, &mut ())?;
            best = best.min(clock.elapsed().as_secs_f64());
            counts = Some(sim.counts());
        }
        let Some(c) = counts else { continue };
        let rate = c.impacts as f64 / best;
        println!(
            "{:<8} {:>12.3} {:>9} {:>9} {:>9} {:>15.0} {:>12.1} {:>9.2}x",
            method.to_string(),
            best * 1e3,
            c.impacts,
            c.bypasses,
            c.steps,
            rate,
            c.evaluations as f64 / c.impacts.max(1) as f64,
            rate / TARGET_IMPACTS_PER_SECOND
        );
    }
    Ok(())
}

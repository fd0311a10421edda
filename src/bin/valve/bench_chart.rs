//! `valve bench --chart N`: the time of an N × N stability chart with both starts (and the
//! Hopf runs) of the §2 worked-example valve on `examples/pipe-steel-20mm.toml`'s pipe, phase
//! by phase: the linear analysis per flow, the grid's runs, the Hopf runs. A benchmark, not a
//! test: the machine is shared, so the load average is printed with it.

use std::time::Instant;

use rayon::prelude::*;
use relief_valve::analysis::chart::{
    ChartAxis, ChartSpec, RunOptions, hopf, linear, point, summarise,
};
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::pipe_file::PipeSpec;

use crate::common::{CliError, CliResult};

/// The pipe of the benchmark: examples/pipe-steel-20mm.toml as built in.
const PIPE: &str = include_str!("../../../examples/pipe-steel-20mm.toml");

pub fn run(n: usize) -> CliResult {
    crate::common::count("chart", n, 2, 200, "points per axis")?;
    let pipe: PipeSpec = toml::from_str(PIPE).map_err(|e| CliError(e.to_string()))?;
    let spec = ChartSpec {
        valve: PoppetValve::EXAMPLE,
        pipe,
        flows: ChartAxis {
            from: 3e-4,
            to: 9e-4,
            n,
        },
        lengths: ChartAxis {
            from: 0.5,
            to: 3.5,
            n,
        },
        rated_flow: 9e-4,
        run: RunOptions::default(),
        hopf: true,
    };
    spec.validate(true).map_err(|e| CliError(e.to_string()))?;
    let started = Instant::now();
    let lin: Vec<_> = (0..n)
        .into_par_iter()
        .map(|i| linear::flow_critical(&spec, spec.flows.value(i)))
        .collect();
    let t_linear = started.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let points: Vec<_> = (0..spec.len())
        .into_par_iter()
        .map(|i| point(&spec, i))
        .collect();
    let t_grid = t0.elapsed().as_secs_f64();
    let flows = summarise(&spec, &points, lin);
    let t1 = Instant::now();
    let hopf_runs: usize = flows
        .par_iter()
        .map(|f| hopf::criticality(&spec, &f.linear).map_or(0, |h| h.samples.len()))
        .sum();
    let t_hopf = t1.elapsed().as_secs_f64();
    let total = started.elapsed().as_secs_f64();
    // Where the grid's time goes: the simulated time and steps of the runs, by row.
    let steps: f64 = points
        .iter()
        .map(|p| {
            let pipe = spec.pipe_of(p.length);
            let per_reach = spec.run.steps_per_delay.div_ceil(pipe.reaches).max(1);
            let h = pipe.reach_time() / per_reach as f64;
            (p.from_equilibrium.duration + p.from_chatter.duration) / h
        })
        .sum();
    let simulated: f64 = points
        .iter()
        .map(|p| p.from_equilibrium.duration + p.from_chatter.duration)
        .sum();
    let report = serde_json::json!({
        "grid": format!("{n} x {n}"),
        "points": spec.len(),
        "runs": 2 * spec.len(),
        "hopf_runs": hopf_runs,
        "threads": rayon::current_num_threads(),
        "load_average": std::fs::read_to_string("/proc/loadavg").ok()
            .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok()),
        "wall_s": { "linear": t_linear, "grid": t_grid, "hopf": t_hopf, "total": total },
        "points_per_s": spec.len() as f64 / t_grid,
        "runs_per_s": 2.0 * spec.len() as f64 / t_grid,
        "simulated_s": simulated,
        "communication_steps": steps,
        "steps_per_s": steps / t_grid,
        "target_s": 120.0,
    });
    crate::common::println(serde_json::to_string_pretty(&report)?)?;
    Ok(())
}

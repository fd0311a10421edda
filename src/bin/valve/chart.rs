//! `valve chart`: the stability chart of a tank-fed valve on an inlet pipe (hydraulics.md §8)
//! over a grid of flow × pipe length — `L_c(Q)`, the regimes from the equilibrium and from
//! chatter, the bistable region, Hopf criticality and the API 520 3 % line — as CSV, a JSON
//! summary and an SVG chart. The work is `relief_valve::analysis::chart`'s; this parses and
//! writes.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use relief_valve::analysis::chart::output::{figure, flows_csv, points_csv};
use relief_valve::analysis::chart::{ChartAxis, ChartSpec, Region, RunOptions, chart};
use relief_valve::analysis::plot::render_category_map;
use relief_valve::hydraulics::pipe_file::PipeSpec;

use crate::common::{CliError, CliResult, OutputFile, SiFile, count, progress_bar, write_text};

#[derive(Args, Debug)]
pub struct ChartArgs {
    /// The SI valve file (TOML, or JSON by its .json name; see examples/valve-si.toml); its
    /// volume, bulk modulus and pump flow are not used.
    #[arg(long)]
    pub params: PathBuf,
    /// The pipe file (TOML; see examples/pipe-steel-20mm.toml). The chart's lengths replace
    /// its length and keep its reach length length/reaches.
    #[arg(long)]
    pub pipe: PathBuf,
    /// Flows through the valve, FROM..TO (m3/s).
    #[arg(long, value_parser = range, allow_hyphen_values = true)]
    pub flows: (f64, f64),
    /// Pipe lengths, FROM..TO (m).
    #[arg(long, value_parser = range, allow_hyphen_values = true)]
    pub lengths: (f64, f64),
    /// Flows on the grid (evenly spaced, ends included).
    #[arg(long, default_value_t = 20)]
    pub nflow: usize,
    /// Lengths on the grid.
    #[arg(long, default_value_t = 20)]
    pub nlength: usize,
    /// The rated flow of the API 520 3 % rule (m3/s); by default the largest flow of the chart.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub rated_flow: Option<f64>,
    /// The relative lift disturbance of the start from the equilibrium.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = RunOptions::default().kick)]
    pub kick: f64,
    /// At least this many communication steps per line delay.
    #[arg(long, default_value_t = RunOptions::default().steps_per_delay)]
    pub steps_per_delay: usize,
    /// Run length in slow periods max(valve period, 4L/a).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = RunOptions::default().cycles)]
    pub cycles: f64,
    /// Skip the Hopf criticality runs (three extra runs per flow past L_c).
    #[arg(long)]
    pub no_hopf: bool,
    /// Run a chart of more than 6400 points on this machine.
    #[arg(long)]
    pub force: bool,
    /// CSV of the grid points (both starts' regimes and evidence).
    #[arg(long, default_value = "chart.csv")]
    pub output: PathBuf,
    /// CSV of the per-flow curves: L_c and frequency, boundaries, bistable lengths, 3 % length,
    /// Hopf criticality.
    #[arg(long)]
    pub curves: Option<PathBuf>,
    /// SVG of the chart.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The whole chart as JSON (every run's evidence, the Hopf samples).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// `FROM..TO` as two finite numbers.
fn range(text: &str) -> Result<(f64, f64), String> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| format!("{text:?} is not a range FROM..TO"))?;
    Ok((crate::common::number(a)?, crate::common::number(b)?))
}

fn ordered(flag: &str, (from, to): (f64, f64), unit: &str) -> CliResult {
    if from >= to {
        return Err(CliError(format!(
            "--{flag} {from}..{to} {unit} is reversed or empty: it needs FROM < TO"
        )));
    }
    Ok(())
}

pub fn run(args: &ChartArgs) -> CliResult {
    ordered("flows", args.flows, "m3/s")?;
    ordered("lengths", args.lengths, "m")?;
    count("nflow", args.nflow, 2, 100_000, "flows")?;
    count("nlength", args.nlength, 2, 100_000, "lengths")?;
    if args.flows.0 <= 0.0 {
        return Err(CliError(format!(
            "--flows {}..{} m3/s: the valve cannot open at a flow <= 0",
            args.flows.0, args.flows.1
        )));
    }
    let (vv, _) = SiFile::read(&args.params)?.volume_valve()?;
    let pipe = PipeSpec::read(&args.pipe).map_err(|e| CliError(e.to_string()))?;
    let spec = ChartSpec {
        valve: vv.valve,
        pipe,
        flows: ChartAxis {
            from: args.flows.0,
            to: args.flows.1,
            n: args.nflow,
        },
        lengths: ChartAxis {
            from: args.lengths.0,
            to: args.lengths.1,
            n: args.nlength,
        },
        rated_flow: args.rated_flow.unwrap_or(args.flows.1),
        run: RunOptions {
            kick: args.kick,
            steps_per_delay: args.steps_per_delay,
            cycles: args.cycles,
            ..RunOptions::default()
        },
        hopf: !args.no_hopf,
    };
    // Everything is checked, and the outputs opened, before the first simulation.
    spec.validate(args.force)
        .map_err(|e| CliError(e.to_string()))?;
    let mut csv = OutputFile::create(&args.output)?;
    let bar = progress_bar(spec.len(), "points");
    let started = Instant::now();
    let result =
        chart(&spec, args.force, &|n| bar.inc(n as u64)).map_err(|e| CliError(e.to_string()))?;
    let wall = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let written = csv.writer().write_all(points_csv(&result).as_bytes());
    written.map_err(|e| csv.failed(e))?;
    csv.finish()?;
    if let Some(path) = &args.curves {
        write_text(path, &flows_csv(&result))?;
    }
    if let Some(path) = &args.plot {
        let title = format!(
            "Stability chart, {} × {} points ({} pipe, d = {} mm)",
            spec.flows.n,
            spec.lengths.n,
            serde_json::to_value(spec.pipe.friction)?
                .as_str()
                .unwrap_or(""),
            spec.pipe.inner_diameter * 1e3
        );
        let svg = render_category_map(&figure(&result, &title), 1100, 760).map_err(CliError)?;
        write_text(path, &svg)?;
    }
    if let Some(path) = &args.json {
        write_text(path, &serde_json::to_string_pretty(&result)?)?;
    }
    let mut counts = std::collections::BTreeMap::new();
    for p in &result.points {
        *counts.entry(p.region().name()).or_insert(0usize) += 1;
    }
    for r in Region::ALL {
        counts.entry(r.name()).or_insert(0);
    }
    let summary = serde_json::json!({
        "points": result.points.len(),
        "runs": 2 * result.points.len(),
        "regions": counts,
        "api_length_m": result.api_length,
        "rated_flow_m3_s": spec.rated_flow,
        "threads": rayon::current_num_threads(),
        "wall_time_s": wall,
        "points_per_s": result.points.len() as f64 / wall,
        "flows": result.flows.iter().map(|f| serde_json::json!({
            "flow_m3_s": f.flow,
            "critical_length_m": f.linear.critical_length,
            "critical_frequency_hz": f.linear.critical_frequency,
            "rest_boundary_m": f.rest_boundary,
            "chatter_boundary_m": f.chatter_boundary,
            "bistable_m": f.bistable,
            "hopf": f.hopf.as_ref().map(|h| h.criticality.name()),
            "hopf_exponent": f.hopf.as_ref().map(|h| h.exponent),
        })).collect::<Vec<_>>(),
    });
    crate::common::println(summary)?;
    Ok(())
}

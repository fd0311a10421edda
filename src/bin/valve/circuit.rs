//! `valve circuit`: the quarter-wave circuit (tank → lossless line → TLM valve) run natively with
//! a co-simulation master's exchange, as CSV and an SVG of pressure and lift; `--stability`
//! prints the linearised critical length and frequencies instead.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use relief_valve::analysis::plot::{Panel, Series, Style, render_svg};
use relief_valve::components::circuit_ends::quarter_wave;

use crate::common::{CliError, CliResult, OutputFile, finite, write_text};

#[derive(Args, Debug)]
pub struct CircuitArgs {
    /// Line length L (m); the line is otherwise 20 mm water pipe, a = 1250 m/s.
    #[arg(long, default_value_t = 2.25)]
    pub length: f64,
    /// Tank pressure (Pa, gauge); the valve (hydraulics.md §2) is set at 5 bar.
    #[arg(long, default_value_t = 6e5)]
    pub tank_pressure: f64,
    /// Communication steps per line delay T = L/a (at least 2).
    #[arg(long, default_value_t = 16.0)]
    pub steps_per_delay: f64,
    /// Relative disturbance of the equilibrium lift at the start.
    #[arg(long, default_value_t = 1e-4)]
    pub kick: f64,
    /// Start from rest instead: the valve shut, the line at the tank pressure (as the
    /// QuarterWave system file does).
    #[arg(long)]
    pub from_rest: bool,
    /// End time (s).
    #[arg(long, default_value_t = 0.3)]
    pub t_end: f64,
    /// Samples at every communication point: time,tank_flow,valve_pressure,valve_flow,lift
    /// (flows and pressure: the means over the step just taken).
    #[arg(long, default_value = "circuit.csv")]
    pub output: PathBuf,
    /// Plot of valve pressure and lift against time.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print the linearisation (L_c, the root at L, frequencies) as JSON and stop.
    #[arg(long)]
    pub stability: bool,
}

pub fn run(args: &CircuitArgs) -> CliResult {
    finite("length", args.length)?;
    finite("t-end", args.t_end)?;
    if args.length <= 0.0 {
        return Err(CliError(format!(
            "--length {} must be positive",
            args.length
        )));
    }
    let (mut circuit, linear) = quarter_wave(
        args.length,
        args.tank_pressure,
        args.steps_per_delay,
        (!args.from_rest).then_some(args.kick),
    )
    .map_err(CliError)?;
    if args.stability {
        let critical = linear
            .critical(0.01, 1000.0)
            .map_err(|e| CliError(e.to_string()))?;
        let at_length = linear.track(critical.root, critical.length, args.length);
        let report = serde_json::json!({
            "critical_length_m": critical.length,
            "critical_frequency_hz": critical.root.frequency(),
            "quarter_wave_frequency_at_critical_length_hz": critical.quarter_wave_frequency,
            "quarter_wave_frequency_hz": circuit.line.params().wave_speed / (4.0 * args.length),
            "valve_frequency_hz": critical.valve_frequency,
            "length_m": args.length,
            "root_at_length": at_length.map(|r| serde_json::json!({
                "rate_per_s": r.rate, "frequency_hz": r.frequency()
            })),
            "equilibrium": linear.equilibrium,
        });
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    let mut out = OutputFile::create(&args.output)?;
    writeln!(
        out.writer(),
        "time,tank_flow,valve_pressure,valve_flow,lift"
    )?;
    let mut rows = Vec::new();
    circuit
        .run_until(args.t_end, |c| {
            let [tank, valve] = c.ports();
            rows.push([
                c.time(),
                tank.flow,
                valve.pressure,
                -valve.flow,
                c.downstream.lift(),
            ]);
        })
        .map_err(|e| CliError(e.to_string()))?;
    for r in &rows {
        writeln!(
            out.writer(),
            "{:e},{:e},{:e},{:e},{:e}",
            r[0],
            r[1],
            r[2],
            r[3],
            r[4]
        )?;
    }
    out.finish()?;
    if let Some(svg) = &args.svg {
        let series = |i: usize, scale: f64| -> Vec<(f64, f64)> {
            rows.iter().map(|r| (r[0], r[i] * scale)).collect()
        };
        let title = format!(
            "L = {} m, tank {} bar",
            args.length,
            args.tank_pressure * 1e-5
        );
        let panels = [
            Panel::new(&format!("Valve pressure ({title})"), "t [s]", "p [bar]")
                .with(Series::new(Style::Line, series(2, 1e-5))),
            Panel::new("Lift", "t [s]", "x [mm]").with(Series::new(Style::Line, series(4, 1e3))),
        ];
        write_text(svg, &render_svg(&panels, 900, 600).map_err(CliError)?)?;
    }
    println!(
        "{} samples to {}; {} impacts",
        rows.len(),
        args.output.display(),
        circuit.downstream.impacts()
    );
    Ok(())
}

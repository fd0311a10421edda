//! `valve circuit`: the quarter-wave circuit (tank → lossless line → TLM valve) run natively with
//! a co-simulation master's exchange, as CSV and an SVG of pressure and lift; `--stability`
//! prints the linearised critical length and frequencies instead.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use relief_valve::analysis::plot::{Panel, Series, Style, render_svg};
use relief_valve::components::circuit_ends::{TlmValve, quarter_wave};
use relief_valve::components::relief_valve_port::{PortFmu, Tlm};
use relief_valve::components::si_variables::SiVar;
use relief_valve::fmi::model_interface::FmiModel;
use relief_valve::fmi::variables::{VarType, Variable};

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
    /// (flows and pressure: the means over the step just taken), then the valve's mode,
    /// counters and last event times under the FMU's names (mode, impact_count, ...,
    /// last_release_time).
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
    let events = event_columns();
    let names: Vec<&str> = events.iter().map(|v| v.name).collect();
    writeln!(
        out.writer(),
        "time,tank_flow,valve_pressure,valve_flow,lift,{}",
        names.join(",")
    )?;
    let mut rows = Vec::new();
    let mut failure = None;
    circuit
        .run_until(args.t_end, |c| {
            let [tank, valve] = c.ports();
            let signals = [
                c.time(),
                tank.flow,
                valve.pressure,
                -valve.flow,
                c.downstream.lift(),
            ];
            match event_values(&c.downstream, &events) {
                Ok(values) => rows.push((signals, values)),
                Err(e) => failure = failure.take().or(Some(e)),
            }
        })
        .map_err(|e| CliError(e.to_string()))?;
    if let Some(e) = failure {
        return Err(e);
    }
    for (r, values) in &rows {
        let signals: Vec<String> = r.iter().map(|x| format!("{x:e}")).collect();
        writeln!(out.writer(), "{},{}", signals.join(","), values.join(","))?;
    }
    out.finish()?;
    if let Some(svg) = &args.svg {
        let series = |i: usize, scale: f64| -> Vec<(f64, f64)> {
            rows.iter().map(|(r, _)| (r[0], r[i] * scale)).collect()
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

/// The valve's mode, counters and last event times, in the order of the FMU's table (the one
/// source of their names).
fn event_columns() -> Vec<&'static Variable<SiVar>> {
    const KEYS: [SiVar; 7] = [
        SiVar::Mode,
        SiVar::ImpactCount,
        SiVar::BypassCount,
        SiVar::ReleaseCount,
        SiVar::LastImpactTime,
        SiVar::LastBypassTime,
        SiVar::LastReleaseTime,
    ];
    <PortFmu<Tlm> as FmiModel>::variables()
        .iter()
        .filter(|v| KEYS.contains(&v.key))
        .collect()
}

/// Those outputs of the valve now, as CSV fields (integers as integers, times exactly).
fn event_values(valve: &TlmValve, columns: &[&Variable<SiVar>]) -> CliResult<Vec<String>> {
    columns
        .iter()
        .map(|v| match v.ty {
            VarType::Real => valve.fmu.get_real(v.key).map(|x| format!("{x:e}")),
            VarType::Integer | VarType::Enumeration => {
                valve.fmu.get_integer(v.key).map(|n| n.to_string())
            }
        })
        .collect::<Result<_, _>>()
        .map_err(|e| CliError(e.0))
}

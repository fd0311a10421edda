//! `valve circuit`: the quarter-wave circuit (tank → line → TLM valve) run natively with a
//! co-simulation master's exchange, as CSV and an SVG of pressure and lift; `--stability`
//! prints the linearised critical length and frequencies instead (lossless, and with the line's
//! friction of `--friction`, or the `--pipe` file's own); `--thesis-split` runs the split thesis
//! system (pump → volume → pressure-driven valve) the same way. The line is the built-in
//! lossless 20 mm water pipe, or with `--pipe PIPE.toml` the user's pipe by the method of
//! characteristics; the valve the worked example of hydraulics.md §2, or `--params VALVE.toml`.
//! `--system` runs one of the other system files' systems, sampled as the SSP runner samples it.
//! The built-in circuits are their systems' one description (`components::circuits`), run in
//! process by `NativeRun`; the `--params`/`--pipe` circuit couples the valve FMU to the library's
//! pipe natively (`circuit_ends::quarter_wave_pipe`).

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use relief_valve::analysis::plot::{Panel, Series, Style, render_svg};
use relief_valve::components::circuit_ends::{
    THESIS_SPLIT_STEP, TlmValve, quarter_wave, quarter_wave_pipe, quarter_wave_pipe_linear,
    thesis_split,
};
use relief_valve::components::circuits::{self, WaterHammerCase};
use relief_valve::components::relief_valve_port::{PortFmu, PressureDriven, Tlm};
use relief_valve::components::si_variables::SiVar;
use relief_valve::components::system::SystemError;
use relief_valve::components::system_run::NativeRun;
use relief_valve::fmi::model_interface::FmiModel;
use relief_valve::fmi::variables::{VarType, Variable};
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::cavitation::Cavitation;
use relief_valve::hydraulics::circuit::LineCircuit;
use relief_valve::hydraulics::friction::{FrictionModel, FrictionParams};
use relief_valve::hydraulics::line::LineParams;
use relief_valve::hydraulics::pipe::TlmLine;
use relief_valve::hydraulics::pipe_file::{CavitationModel, PipeSpec};
use relief_valve::hydraulics::pipe_impedance::{LineModel, PipeFriction};
use relief_valve::hydraulics::stability::QuarterWave;
use relief_valve::hydraulics::tank::Tank;

use relief_valve::limits::{MAX_ROWS, readable};

use crate::common::{CliError, CliResult, OutputFile, SiFile, finite};

#[derive(Args, Debug)]
pub struct CircuitArgs {
    /// Line length L (m) [default: 2.25, or the --pipe file's length]; the built-in line is
    /// 20 mm water pipe, a = 1250 m/s.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub length: Option<f64>,
    /// Tank pressure (Pa, gauge) [default: 1.2 × the valve's set pressure, 6 bar for the
    /// built-in valve of hydraulics.md §2, set at 5 bar].
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub tank_pressure: Option<f64>,
    /// The valve from an SI valve file (TOML, or JSON when the name ends in .json; the keys of
    /// examples/valve-si.toml) instead of the built-in worked example; its volume and pump flow
    /// play no part here. A real valve's shape (hydraulics.md §6) runs too; one that moves the
    /// open equilibrium (f(x), Cd(x), a stop at or below the open lift) only --from-rest, as
    /// the linearisation is the thesis valve's.
    #[arg(long, value_name = "VALVE.toml")]
    pub params: Option<PathBuf>,
    /// The line from a pipe file (TOML, or JSON when the name ends in .json; the keys of
    /// examples/pipe-steel-20mm.toml: length, inner diameter, fluid, friction, reaches,
    /// cavitation, wave speed or wall) instead of the built-in lossless line: a line by the
    /// method of characteristics, whose reaches must divide --steps-per-delay.
    #[arg(long, value_name = "PIPE.toml", conflicts_with_all = ["friction", "viscosity", "roughness"])]
    pub pipe: Option<PathBuf>,
    /// Communication steps per line delay T = L/a (at least 2).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 16.0)]
    pub steps_per_delay: f64,
    /// Relative disturbance of the equilibrium lift at the start.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 1e-4)]
    pub kick: f64,
    /// Start from rest instead: the valve shut, the line at the tank pressure (as the
    /// QuarterWave system file does).
    #[arg(long)]
    pub from_rest: bool,
    /// End time (s).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 0.3)]
    pub t_end: f64,
    /// CSV of samples at every communication point: time,tank_flow,valve_pressure,valve_flow,lift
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
    /// The line's friction in --stability's second result (the first is always lossless):
    /// steady (Darcy–Weisbach linearised about the mean flow), unsteady (plus Zielke's
    /// frequency-dependent term), laminar (the exact laminar line), none (lossless only). Not
    /// with --pipe, whose file gives the friction.
    #[arg(long, value_enum, default_value_t = Friction::Steady)]
    pub friction: Friction,
    /// Kinematic viscosity of the fluid with --friction (m²/s); water at 20 °C.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = FrictionParams::DEFAULT.viscosity)]
    pub viscosity: f64,
    /// Wall roughness with --friction steady|unsteady (m); drawn steel.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = FrictionParams::DEFAULT.roughness)]
    pub roughness: f64,
    /// Run the split thesis system of ThesisSplit.ssp instead (pump → volume →
    /// pressure-driven valve, from the release state); columns
    /// time,volume_pressure,valve_flow,lift, then the valve's mode, counters and event times.
    #[arg(long, conflicts_with_all = ["length", "tank_pressure", "steps_per_delay", "kick",
        "from_rest", "svg", "stability", "params", "pipe"])]
    pub thesis_split: bool,
    /// The communication step of --thesis-split (s).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = THESIS_SPLIT_STEP, requires = "thesis_split")]
    pub step: f64,
    /// Run the system of another system file instead, to --t-end, at its own step, and write
    /// what `fmu-build/ssp_run.py` writes for it (time and component.connector for every
    /// connector, after each step): water-hammer (WaterHammer.ssp: tank → pipe with steady
    /// friction → valve closing) or quarter-wave-real-pipe (QuarterWaveRealPipe.ssp: the
    /// quarter-wave circuit on a pipe with unsteady friction, 16 reaches, cavitation on).
    #[arg(long, value_enum, conflicts_with_all = ["length", "tank_pressure", "steps_per_delay",
        "kick", "from_rest", "svg", "stability", "thesis_split", "params", "pipe"])]
    pub system: Option<SystemFile>,
}

/// The systems of `--system`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SystemFile {
    WaterHammer,
    QuarterWaveRealPipe,
}

/// The friction models of `--friction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Friction {
    None,
    Steady,
    Unsteady,
    Laminar,
}

/// The linearisation with the line's friction, or `None` for `--friction none`.
fn with_friction(linear: &QuarterWave, args: &CircuitArgs) -> CliResult<Option<QuarterWave>> {
    let model = match args.friction {
        Friction::None => return Ok(None),
        Friction::Steady => LineModel::Steady,
        Friction::Unsteady => LineModel::Unsteady,
        Friction::Laminar => LineModel::Laminar,
    };
    let line = LineParams::DEFAULT;
    let params = FrictionParams {
        model: FrictionModel::Steady,
        viscosity: args.viscosity,
        roughness: args.roughness,
    };
    params
        .validate(line.diameter)
        .map_err(|e| CliError(format!("--{e}")))?;
    // FrictionParams::validate allows a smooth wall (0) and names its own domain with units.
    Ok(Some(linear.with_friction(PipeFriction {
        model,
        diameter: line.diameter,
        density: line.density,
        viscosity: args.viscosity,
        roughness: args.roughness,
        mean_drop: true,
    })))
}

/// L_c, its frequency and the root at `length` of one linearisation, as JSON.
fn stability_report(linear: &QuarterWave, length: f64) -> CliResult<serde_json::Value> {
    let critical = linear
        .critical(0.01, 1000.0)
        .map_err(|e| CliError(e.to_string()))?;
    let at_length = linear.track(critical.root, critical.length, length);
    Ok(serde_json::json!({
        "critical_length_m": critical.length,
        "critical_frequency_hz": critical.root.frequency(),
        "quarter_wave_frequency_at_critical_length_hz": critical.quarter_wave_frequency,
        "root_at_length": at_length.map(|r| serde_json::json!({
            "rate_per_s": r.rate, "frequency_hz": r.frequency()
        })),
        "equilibrium_at_length": linear.operating(length),
    }))
}

/// The longest line (m): 1000 km. The fuzz of `tests/cli_fuzz.rs` found a line of 1e8 m
/// running for more than a minute; 1e6 m ends at once.
const MAX_LENGTH: f64 = 1e6;

/// Refuses a run of more communication steps than [`MAX_ROWS`]: every step is a row held in
/// memory until the end (for the plot), so an absurd end time would grow without bound.
fn check_rows(t_end: f64, step: f64, flags: &str) -> CliResult {
    let rows = (t_end / step).ceil();
    if rows > MAX_ROWS {
        return Err(CliError(format!(
            "--t-end {} with a communication step of {} s ({flags}) is {} steps, more than {}",
            readable(t_end),
            readable(step),
            readable(rows),
            readable(MAX_ROWS)
        )));
    }
    Ok(())
}

/// The built-in line's length (m) without `--length` or `--pipe`.
const DEFAULT_LENGTH: f64 = 2.25;

/// The tank pressure without `--tank-pressure`, as a multiple of the valve's set pressure:
/// the worked example's 6 bar for a valve set at 5 bar.
const TANK_OVER_SET: f64 = 1.2;

/// Most reach updates of a run (steps × reaches): a pipe of 1e5 reaches over 1e7 steps would
/// run for hours.
const MAX_REACH_UPDATES: f64 = 1e10;

/// The valve and pipe of the run, from their files when given.
struct Parts {
    valve: PoppetValve,
    /// `None`: the built-in lossless line of today's quarter-wave circuit.
    pipe: Option<PipeSpec>,
    length: f64,
    tank_pressure: f64,
}

fn parts(args: &CircuitArgs) -> CliResult<Parts> {
    let valve = match &args.params {
        Some(path) => SiFile::read(path)?.volume_valve()?.0.valve,
        None => PoppetValve::EXAMPLE,
    };
    let pipe = match &args.pipe {
        Some(path) => Some(PipeSpec::read(path)?),
        None => None,
    };
    let (length, source) = match (args.length, &pipe) {
        (Some(l), _) => (l, "--length".to_string()),
        (None, Some(p)) => (p.length, format!("length in {}", path_of(&args.pipe))),
        (None, None) => (DEFAULT_LENGTH, "--length".to_string()),
    };
    if length <= 0.0 {
        return Err(CliError(format!(
            "{source} {} m must be positive",
            readable(length)
        )));
    }
    if length > MAX_LENGTH {
        return Err(CliError(format!(
            "{source} {} m is longer than {} m (1000 km)",
            readable(length),
            readable(MAX_LENGTH)
        )));
    }
    let tank_pressure = args
        .tank_pressure
        .unwrap_or(TANK_OVER_SET * valve.set_pressure);
    Ok(Parts {
        pipe: pipe.map(|p| p.with_length(length)),
        valve,
        length,
        tank_pressure,
    })
}

fn path_of(path: &Option<PathBuf>) -> String {
    path.as_ref()
        .map_or_else(String::new, |p| p.display().to_string())
}

pub fn run(args: &CircuitArgs) -> CliResult {
    if let Some(l) = args.length {
        finite("length", l)?;
    }
    if let Some(p) = args.tank_pressure {
        finite("tank-pressure", p)?;
    }
    finite("t-end", args.t_end)?;
    for (flag, v) in [
        ("steps-per-delay", args.steps_per_delay),
        ("kick", args.kick),
    ] {
        finite(flag, v)?;
    }
    if args.t_end < 0.0 {
        return Err(CliError(format!(
            "--t-end {} must be >= 0",
            readable(args.t_end)
        )));
    }
    if args.thesis_split {
        return run_thesis_split(args);
    }
    if let Some(system) = args.system {
        return run_system(system, args);
    }
    if args.steps_per_delay > MAX_ROWS {
        return Err(CliError(format!(
            "--steps-per-delay {} is more than {}",
            readable(args.steps_per_delay),
            readable(MAX_ROWS)
        )));
    }
    let parts = parts(args)?;
    let kick = (!args.from_rest).then_some(args.kick);
    if args.params.is_none() && args.pipe.is_none() {
        let (run, linear) = quarter_wave(
            parts.length,
            parts.tank_pressure,
            args.steps_per_delay,
            kick,
        )
        .map_err(CliError)?;
        if args.stability {
            let friction = with_friction(&linear, args)?;
            let wave_speed = LineParams::DEFAULT.wave_speed;
            return print_stability(&linear, friction.as_ref(), &parts, wave_speed);
        }
        return simulate_run(run, args, &parts);
    }
    // The built-in line as a pipe: lossless, one reach (the lossless line to rounding,
    // tests/circuit_real_pipe.rs).
    let pipe = parts.pipe.unwrap_or(PipeSpec {
        length: parts.length,
        inner_diameter: LineParams::DEFAULT.diameter,
        density: LineParams::DEFAULT.density,
        bulk_modulus: LineParams::DEFAULT.density * LineParams::DEFAULT.wave_speed.powi(2),
        viscosity: FrictionParams::DEFAULT.viscosity,
        roughness: FrictionParams::DEFAULT.roughness,
        friction: FrictionModel::None,
        reaches: 1,
        cavitation: CavitationModel::None,
        vapour_pressure: Cavitation::DEFAULT.vapour_pressure,
        outlet_pressure: Cavitation::DEFAULT.outlet_pressure,
        wave_speed: Some(LineParams::DEFAULT.wave_speed),
        young_modulus: None,
        wall_thickness: None,
    });
    if args.stability {
        // The linearisation alone: the step plays no part.
        let linear =
            quarter_wave_pipe_linear(&parts.valve, &pipe, parts.tank_pressure).map_err(CliError)?;
        let lossless = QuarterWave {
            pipe: None,
            ..linear
        };
        let friction = linear.pipe.is_some().then_some(linear);
        return print_stability(&lossless, friction.as_ref(), &parts, pipe.wave_speed());
    }
    pipe.check_steps_per_delay(args.steps_per_delay)
        .map_err(|e| {
            CliError(format!(
                "--steps-per-delay {}: {e}",
                readable(args.steps_per_delay)
            ))
        })?;
    let step = pipe.line_params().delay() / args.steps_per_delay;
    check_rows(args.t_end, step, "--length, --steps-per-delay")?;
    let updates = (args.t_end / step).ceil() * pipe.reaches as f64;
    if updates > MAX_REACH_UPDATES {
        return Err(CliError(format!(
            "--t-end {} over {} reaches is {} reach updates, more than {}",
            readable(args.t_end),
            pipe.reaches,
            readable(updates),
            readable(MAX_REACH_UPDATES)
        )));
    }
    let (circuit, _) = quarter_wave_pipe(
        &parts.valve,
        &pipe,
        parts.tank_pressure,
        args.steps_per_delay,
        kick,
    )
    .map_err(CliError)?;
    simulate(circuit, args, &parts)
}

/// `--stability`: the lossless linearisation, and the one with the line's friction.
fn print_stability(
    linear: &QuarterWave,
    friction: Option<&QuarterWave>,
    parts: &Parts,
    wave_speed: f64,
) -> CliResult {
    let length = parts.length;
    let critical = linear
        .critical(0.01, 1000.0)
        .map_err(|e| CliError(e.to_string()))?;
    let at_length = linear.track(critical.root, critical.length, length);
    let report = serde_json::json!({
        "critical_length_m": critical.length,
        "critical_frequency_hz": critical.root.frequency(),
        "quarter_wave_frequency_at_critical_length_hz": critical.quarter_wave_frequency,
        "quarter_wave_frequency_hz": wave_speed / (4.0 * length),
        "valve_frequency_hz": critical.valve_frequency,
        "length_m": length,
        "tank_pressure_pa": parts.tank_pressure,
        "root_at_length": at_length.map(|r| serde_json::json!({
            "rate_per_s": r.rate, "frequency_hz": r.frequency()
        })),
        "equilibrium": linear.equilibrium,
        "with_friction": match friction {
            None => serde_json::Value::Null,
            Some(f) => {
                let mut r = stability_report(f, length)?;
                r["pipe"] = serde_json::to_value(f.pipe)?;
                r
            }
        },
    });
    crate::common::println(serde_json::to_string_pretty(&report)?)
}

/// The run of a quarter-wave circuit on any line, sampled at every communication point, to
/// the CSV (and SVG) of the flags.
fn simulate<L: TlmLine>(
    mut circuit: LineCircuit<Tank, TlmValve, L>,
    args: &CircuitArgs,
    parts: &Parts,
) -> CliResult {
    check_rows(
        args.t_end,
        circuit.step_size(),
        "--length, --steps-per-delay",
    )?;
    let mut rows = Vec::new();
    circuit
        .run_until(args.t_end, |c| {
            let [tank, valve] = c.ports();
            rows.push((
                [
                    c.time(),
                    tank.flow,
                    valve.pressure,
                    -valve.flow,
                    c.downstream.lift(),
                ],
                event_values(&c.downstream.fmu),
            ));
        })
        .map_err(|e| CliError(e.to_string()))?;
    let impacts = f64::from(circuit.downstream.impacts());
    write_quarter_wave(&rows, impacts, args, parts)
}

/// The quarter-wave system's native run, sampled at every communication point, to the CSV (and
/// SVG) of the flags.
fn simulate_run(mut run: NativeRun, args: &CircuitArgs, parts: &Parts) -> CliResult {
    check_rows(args.t_end, run.step_size(), "--length, --steps-per-delay")?;
    let mut rows = Vec::new();
    let probes = [
        ("tank", "q"),
        ("valve", "mean_pressure"),
        ("valve", "mean_flow"),
        ("valve", "lift"),
    ]
    .map(|(part, var)| run.probe(part, var));
    let probes = probes
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError(e.0))?;
    run.run_until(args.t_end, |c| {
        let mut row = [c.time(), 0.0, 0.0, 0.0, 0.0];
        for (slot, probe) in row[1..].iter_mut().zip(&probes) {
            *slot = c.read(*probe)?;
        }
        rows.push((row, valve_events::<PortFmu<Tlm>>(c, "valve")));
        Ok(())
    })
    .map_err(|e| CliError(e.0))?;
    write_quarter_wave(&rows, impacts(&run)?, args, parts)
}

/// The samples of a quarter-wave run as CSV (and SVG), and what was written.
fn write_quarter_wave(
    rows: &[Row<5>],
    impacts: f64,
    args: &CircuitArgs,
    parts: &Parts,
) -> CliResult {
    let svg = match &args.svg {
        Some(path) => {
            let series = |i: usize, scale: f64| -> Vec<(f64, f64)> {
                rows.iter().map(|(r, _)| (r[0], r[i] * scale)).collect()
            };
            let title = format!(
                "L = {} m, tank {} bar",
                parts.length,
                parts.tank_pressure * 1e-5
            );
            let panels = [
                Panel::new(&format!("Valve pressure ({title})"), "t [s]", "p [bar]")
                    .with(Series::new(Style::Line, series(2, 1e-5))),
                Panel::new("Lift", "t [s]", "x [mm]")
                    .with(Series::new(Style::Line, series(4, 1e3))),
            ];
            // Written to its partial file now and moved into place after the CSV, so that a
            // failure of either leaves neither.
            let text = render_svg(&panels, 900, 600).map_err(CliError)?;
            let mut out = OutputFile::create(path)?;
            let written = out.writer().write_all(text.as_bytes());
            written.map_err(|e| out.failed(e))?;
            Some(out)
        }
        None => None,
    };
    write_rows::<PortFmu<Tlm>, 5>(
        &args.output,
        ["time", "tank_flow", "valve_pressure", "valve_flow", "lift"],
        rows,
    )?;
    if let Some(out) = svg {
        out.finish()?;
    }
    crate::common::println(format!(
        "{} samples to {}; {impacts} impacts",
        rows.len(),
        args.output.display(),
    ))?;
    Ok(())
}

/// The valve's impacts so far.
fn impacts(run: &NativeRun) -> CliResult<f64> {
    run.value("valve", "impact_count")
        .map_err(|e| CliError(e.0))
}

/// `--system`: the system of a system file, sampled after every step as the SSP runner does.
fn run_system(choice: SystemFile, args: &CircuitArgs) -> CliResult {
    let system = match choice {
        SystemFile::WaterHammer => circuits::water_hammer(&WaterHammerCase::FILE),
        SystemFile::QuarterWaveRealPipe => {
            circuits::quarter_wave_real_pipe(FrictionModel::Unsteady)
        }
    }
    .map_err(|e| CliError(e.0))?;
    check_rows(args.t_end, system.step, "--system")?;
    let mut run = NativeRun::new(&system).map_err(|e| CliError(e.0))?;
    let mut columns = Vec::new();
    let mut header = vec!["time".to_string()];
    for part in &system.parts {
        for name in &part.connectors {
            columns.push(run.probe(part.name, name).map_err(|e| CliError(e.0))?);
            header.push(format!("{}.{name}", part.name));
        }
    }
    let integer: Vec<bool> = system
        .parts
        .iter()
        .flat_map(|p| p.connectors.iter().map(move |c| (p, c)))
        .map(|(p, c)| p.row(c).map(|(_, r)| r.ty != VarType::Real))
        .collect::<Result<_, _>>()
        .map_err(|e: SystemError| CliError(e.0))?;
    let mut rows: Vec<String> = Vec::new();
    run.run_until(args.t_end, |r| {
        if r.time() == 0.0 {
            return Ok(()); // the runner's first row is after the first step
        }
        let mut fields = vec![format!("{:e}", r.time())];
        for (probe, integer) in columns.iter().zip(&integer) {
            let v = r.read(*probe)?;
            fields.push(if *integer {
                format!("{}", v as i64)
            } else {
                format!("{v:e}")
            });
        }
        rows.push(fields.join(","));
        Ok(())
    })
    .map_err(|e| CliError(e.0))?;
    let mut out = OutputFile::create(&args.output)?;
    let head = writeln!(out.writer(), "{}", header.join(","));
    head.map_err(|e| out.failed(e))?;
    for row in &rows {
        let line = writeln!(out.writer(), "{row}");
        line.map_err(|e| out.failed(e))?;
    }
    out.finish()?;
    crate::common::println(format!(
        "{} samples of {} to {}",
        rows.len(),
        system.name,
        args.output.display()
    ))?;
    Ok(())
}

/// `--thesis-split`: the split thesis system, sampled at every communication point.
fn run_thesis_split(args: &CircuitArgs) -> CliResult {
    finite("step", args.step)?;
    if args.step <= 0.0 {
        return Err(CliError(format!(
            "--step {} must be positive",
            readable(args.step)
        )));
    }
    check_rows(args.t_end, args.step, "--step")?;
    let mut circuit = thesis_split(args.step).map_err(CliError)?;
    let mut rows = Vec::new();
    let probes = [("volume", "p"), ("valve", "valve_flow"), ("valve", "lift")]
        .map(|(part, var)| circuit.probe(part, var));
    let probes = probes
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError(e.0))?;
    circuit
        .run_until(args.t_end, |c| {
            let mut row = [c.time(), 0.0, 0.0, 0.0];
            for (slot, probe) in row[1..].iter_mut().zip(&probes) {
                *slot = c.read(*probe)?;
            }
            rows.push((row, valve_events::<PortFmu<PressureDriven>>(c, "valve")));
            Ok(())
        })
        .map_err(|e| CliError(e.0))?;
    write_rows::<PortFmu<PressureDriven>, 4>(
        &args.output,
        ["time", "volume_pressure", "valve_flow", "lift"],
        &rows,
    )?;
    crate::common::println(format!(
        "{} samples to {}; {} impacts",
        rows.len(),
        args.output.display(),
        impacts(&circuit)?
    ))?;
    Ok(())
}

/// A sample: the circuit's signals and the valve's event values as CSV fields (or why they
/// could not be read).
type Row<const N: usize> = ([f64; N], CliResult<Vec<String>>);

/// Rows of signals and the valve's event values as CSV, the event columns named as in the
/// valve FMU `M`'s table.
fn write_rows<M: FmiModel<Key = SiVar>, const N: usize>(
    path: &std::path::Path,
    signals: [&str; N],
    rows: &[Row<N>],
) -> CliResult {
    let names: Vec<&str> = event_columns::<M>().iter().map(|v| v.name).collect();
    let mut out = OutputFile::create(path)?;
    let header = writeln!(out.writer(), "{},{}", signals.join(","), names.join(","));
    header.map_err(|e| out.failed(e))?;
    for (r, values) in rows {
        let values = values.as_ref().map_err(|e| CliError(e.0.clone()))?;
        let signals: Vec<String> = r.iter().map(|x| format!("{x:e}")).collect();
        let row = writeln!(out.writer(), "{},{}", signals.join(","), values.join(","));
        row.map_err(|e| out.failed(e))?;
    }
    out.finish()?;
    Ok(())
}

/// The valve's mode, counters and last event times, in the order of the FMU's table (the one
/// source of their names).
fn event_columns<M: FmiModel<Key = SiVar>>() -> Vec<&'static Variable<SiVar>> {
    const KEYS: [SiVar; 7] = [
        SiVar::Mode,
        SiVar::ImpactCount,
        SiVar::BypassCount,
        SiVar::ReleaseCount,
        SiVar::LastImpactTime,
        SiVar::LastBypassTime,
        SiVar::LastReleaseTime,
    ];
    M::variables()
        .iter()
        .filter(|v| KEYS.contains(&v.key))
        .collect()
}

/// Those outputs of the valve now, as CSV fields (integers as integers, times exactly).
fn event_values<M: FmiModel<Key = SiVar>>(valve: &M) -> CliResult<Vec<String>> {
    event_columns::<M>()
        .iter()
        .map(|v| match v.ty {
            VarType::Real => valve.get_real(v.key).map(|x| format!("{x:e}")),
            VarType::Integer | VarType::Enumeration => {
                valve.get_integer(v.key).map(|n| n.to_string())
            }
        })
        .collect::<Result<_, _>>()
        .map_err(|e| CliError(e.0))
}

/// The event values of the valve `part` (an `M`) of a native run.
fn valve_events<M: FmiModel<Key = SiVar>>(run: &NativeRun, part: &str) -> CliResult<Vec<String>> {
    let valve = run.model::<M>(part).ok_or_else(|| {
        CliError(format!(
            "{part} is no {}",
            M::description().model_identifier
        ))
    })?;
    event_values(valve)
}

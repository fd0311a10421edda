//! The quarter-wave circuit with a real pipe, side by side with the ideal one (docs/circuits.md):
//! tank 6 bar → 20 mm water line of 2·L_c = 3.75 m → the TLM valve of hydraulics.md §2, from
//! rest (valve shut, line at the tank pressure), 0.3 s at h = T/16, four pipes:
//!
//! - the lossless line without a vapour floor (today's circuit),
//! - 16 reaches with `unsteady` friction, no floor,
//! - the lossless line with the floor (DVCM at the valve),
//! - 16 reaches, `unsteady` friction and the floor at every section and at the valve.
//!
//! `cargo run --release --example pipe_figures -- docs/figures/circuit-real-pipe.svg` writes
//! the figure (valve pressure and lift against time) and prints each run's numbers.

use relief_valve::analysis::plot::{Panel, Series, Style, render_svg};
use relief_valve::components::circuit_ends::TlmValve;
use relief_valve::components::si_variables::SiVar;
use relief_valve::fmi::model_interface::FmiModel;
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::cavitation::Cavitation;
use relief_valve::hydraulics::circuit::LineCircuit;
use relief_valve::hydraulics::friction::{FrictionModel, FrictionParams};
use relief_valve::hydraulics::line::{Line, LineParams};
use relief_valve::hydraulics::moc_line::{MocLine, MocParams};
use relief_valve::hydraulics::pipe::TlmLine;
use relief_valve::hydraulics::tank::Tank;

const LENGTH: f64 = 3.75;
const TANK: f64 = 6e5;
const STEPS_PER_DELAY: usize = 16;
const T_END: f64 = 0.3;

struct Run {
    name: &'static str,
    /// (t, valve pressure Pa, lift m), every step.
    samples: Vec<(f64, f64, f64)>,
    impacts: i32,
    largest_cavity: f64,
    /// The largest total of the line's own cavities (m³).
    largest_line_cavity: f64,
}

fn run<L: TlmLine>(
    name: &'static str,
    line: L,
    line_cavity: fn(&L) -> f64,
    floor: bool,
    h: f64,
) -> Run {
    let [_, c2] = line.wave_variables();
    let mut valve = TlmValve::new(
        &PoppetValve::EXAMPLE,
        0.0,
        0.0,
        [(SiVar::Wave, c2), (SiVar::Impedance, line.impedance())],
    )
    .expect("the example valve");
    valve
        .fmu
        .set_integer(SiVar::CavitationSwitch, i32::from(floor))
        .expect("the switch");
    valve.fmu.initialize(0.0).expect("initialize");
    let mut c = LineCircuit::new(Tank::new(TANK).expect("tank"), line, valve, h).expect("circuit");
    let mut samples = Vec::new();
    let (mut largest_cavity, mut largest_line_cavity) = (0.0f64, 0.0f64);
    c.run_until(T_END, |c| {
        largest_line_cavity = largest_line_cavity.max(line_cavity(&c.line));
        let fmu = &c.downstream.fmu;
        samples.push((c.time(), c.ports()[1].pressure, c.downstream.lift()));
        largest_cavity = largest_cavity.max(fmu.get_real(SiVar::CavityVolume).unwrap_or(0.0));
    })
    .expect("the run");
    Run {
        name,
        samples,
        impacts: c.downstream.impacts(),
        largest_cavity,
        largest_line_cavity,
    }
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "circuit-real-pipe.svg".into());
    let line = LineParams {
        length: LENGTH,
        ..LineParams::DEFAULT
    };
    let h = line.delay() / STEPS_PER_DELAY as f64;
    let moc = |enabled| MocParams {
        line,
        friction: FrictionParams {
            model: FrictionModel::Unsteady,
            ..FrictionParams::DEFAULT
        },
        reaches: STEPS_PER_DELAY,
        cavitation: Cavitation {
            enabled,
            ..Cavitation::DEFAULT
        },
    };
    let lossless = || Line::new(line, TANK, 0.0).expect("line");
    let real = |enabled| MocLine::new(moc(enabled), TANK, 0.0).expect("MOC line");
    let none = |_: &Line| 0.0;
    let cavities = |l: &MocLine| l.cavity_volume();
    let runs = [
        run("ideal pipe", lossless(), none, false, h),
        run("unsteady friction", real(false), cavities, false, h),
        run("ideal pipe + DVCM", lossless(), none, true, h),
        run("unsteady friction + DVCM", real(true), cavities, true, h),
    ];
    for r in &runs {
        let (lo, hi) = r
            .samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s.1), hi.max(s.1))
            });
        let late: Vec<&(f64, f64, f64)> = r.samples.iter().filter(|s| s.0 >= 0.2).collect();
        let lift_hi = late.iter().map(|s| s.2).fold(0.0, f64::max);
        println!(
            "{:>26}: valve pressure {:.2} … {:.2} bar, {} impacts in {T_END} s, largest valve \
             cavity {:.3e} m³, line cavities up to {:.3e} m³, lift up to {:.3} mm in 0.2–0.3 s",
            r.name,
            lo / 1e5,
            hi / 1e5,
            r.impacts,
            r.largest_cavity,
            r.largest_line_cavity,
            lift_hi * 1e3
        );
    }
    let series = |r: &Run, f: &dyn Fn(&(f64, f64, f64)) -> f64| {
        Series::new(
            Style::Line,
            r.samples.iter().map(|s| (s.0 * 1e3, f(s))).collect(),
        )
        .labelled(r.name)
    };
    let mut pressure = Panel::new(
        "Valve pressure, tank 6 bar, 3.75 m line (2 L_c), from rest",
        "t [ms]",
        "p [bar]",
    );
    let mut lift = Panel::new("Lift", "t [ms]", "x [mm]");
    for r in &runs {
        pressure = pressure.with(series(r, &|s| s.1 / 1e5));
        lift = lift.with(series(r, &|s| s.2 * 1e3));
    }
    pressure.x_range = Some((150.0, 200.0));
    lift.x_range = Some((150.0, 200.0));
    let svg = render_svg(&[pressure, lift], 1000, 700).expect("render");
    std::fs::write(&path, svg).expect("write the figure");
    println!("figure: {path}");
}

//! Speed of the method-of-characteristics line per friction model: reach updates per second.
//! A benchmark, not a test: `cargo run --release --example pipe_bench`.
//!
//! Tank → 100-reach water line → a flow closing and reopening, stepped at the reach time
//! (one update of every reach per step), for each friction model, with and without the
//! vapour floor; the lossless `Line` beside it for the same run.
//!
//! Then the quarter-wave circuit (tank 6 bar → 2.25 m line, 1.2·L_c → the TLM valve of
//! hydraulics.md §2, from its equilibrium with the lift disturbed by 1e-4) for 1 s, with the
//! lossless line and with a 100-reach `unsteady` line, side by side in this one run, at the
//! same communication step T/100 (the reach time, which the MOC line needs); the ratio of their
//! times (each the best of three, interleaved) is printed (issue 17's target: at most 10×);
//! `-- quarter-wave` runs only that.

use std::time::Instant;

use relief_valve::components::circuit_ends::{TlmValve, quarter_wave};
use relief_valve::components::si_variables::SiVar;
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::cavitation::Cavitation;
use relief_valve::hydraulics::circuit::LineCircuit;
use relief_valve::hydraulics::flow_source::{FlowSchedule, PrescribedFlow};
use relief_valve::hydraulics::friction::{FrictionModel, FrictionParams};
use relief_valve::hydraulics::line::{Line, LineParams};
use relief_valve::hydraulics::moc_line::{MocLine, MocParams};
use relief_valve::hydraulics::pipe::TlmLine;
use relief_valve::hydraulics::tank::Tank;

const REACHES: usize = 100;
const STEPS: usize = 200_000;

fn run<L: TlmLine>(line: L, h: f64) -> (f64, f64) {
    let valve = PrescribedFlow::new(FlowSchedule::closure(1e-4, 0.001, 0.002)).unwrap();
    let mut c = LineCircuit::new(Tank::new(3e5).unwrap(), line, valve, h).unwrap();
    let start = Instant::now();
    for _ in 0..STEPS {
        c.step().unwrap();
    }
    (start.elapsed().as_secs_f64(), c.ports()[1].pressure)
}

/// The quarter-wave circuit for 1 s on `line` at step `h`: (seconds, impacts, last valve
/// pressure).
fn quarter_wave_run<L: TlmLine>(line: L, lift: f64, h: f64) -> (f64, i32, f64) {
    let [_, c2] = line.wave_variables();
    let valve = TlmValve::new(
        &PoppetValve::EXAMPLE,
        lift,
        0.0,
        [(SiVar::Wave, c2), (SiVar::Impedance, line.impedance())],
    )
    .unwrap();
    let mut c = LineCircuit::new(Tank::new(6e5).unwrap(), line, valve, h).unwrap();
    let start = Instant::now();
    c.run_until(1.0, |_| {}).unwrap();
    (
        start.elapsed().as_secs_f64(),
        c.downstream.impacts(),
        c.ports()[1].pressure,
    )
}

fn quarter_wave_side_by_side() {
    let length = 2.25;
    let (_, linear) = quarter_wave(length, 6e5, 16.0, Some(1e-4)).unwrap();
    let eq = linear.equilibrium;
    let lift = eq.lift * (1.0 + 1e-4);
    let line = LineParams {
        length,
        ..LineParams::DEFAULT
    };
    let h = line.delay() / REACHES as f64;
    let params = MocParams {
        line,
        friction: FrictionParams {
            model: FrictionModel::Unsteady,
            ..FrictionParams::DEFAULT
        },
        reaches: REACHES,
        cavitation: Cavitation::DEFAULT,
    };
    // Interleaved, best of three each: the machine is shared and its load drifts.
    let (mut lossless, mut unsteady) = (f64::INFINITY, f64::INFINITY);
    let (mut impacts0, mut p0, mut impacts1, mut p1) = (0, 0.0, 0, 0.0);
    for _ in 0..3 {
        let (t, i, p) = quarter_wave_run(Line::new(line, 6e5, eq.flow).unwrap(), lift, h);
        (lossless, impacts0, p0) = (lossless.min(t), i, p);
        let (t, i, p) = quarter_wave_run(MocLine::new(params, 6e5, eq.flow).unwrap(), lift, h);
        (unsteady, impacts1, p1) = (unsteady.min(t), i, p);
    }
    let steps = (1.0 / h).ceil();
    println!(
        "quarter wave, 1 s at h = T/{REACHES} = {h:.3e} s ({steps} steps), best of 3: \
         lossless line {lossless:.3} s ({impacts0} impacts, valve {p0:.0} Pa at 1 s), \
         {REACHES}-reach unsteady line {unsteady:.3} s ({impacts1} impacts, valve {p1:.0} Pa); \
         ratio {:.2}× (target <= 10×)",
        unsteady / lossless
    );
}

fn main() {
    // `-- quarter-wave`: only the side-by-side run (for a profiler).
    if std::env::args().any(|a| a == "quarter-wave") {
        quarter_wave_side_by_side();
        return;
    }
    let line = LineParams::DEFAULT;
    let h = line.delay() / REACHES as f64;
    let (t, _) = run(Line::new(line, 3e5, 1e-4).unwrap(), h);
    println!(
        "lossless Line ({} steps of {h:.1e} s): {:.3} s, {:.2e} steps/s",
        STEPS,
        t,
        STEPS as f64 / t
    );
    for model in [
        FrictionModel::None,
        FrictionModel::Steady,
        FrictionModel::Unsteady,
    ] {
        for enabled in [false, true] {
            let params = MocParams {
                line,
                friction: FrictionParams {
                    model,
                    ..FrictionParams::DEFAULT
                },
                reaches: REACHES,
                cavitation: Cavitation {
                    enabled,
                    ..Cavitation::DEFAULT
                },
            };
            let (t, p) = run(MocLine::new(params, 3e5, 1e-4).unwrap(), h);
            let updates = (STEPS * REACHES) as f64;
            println!(
                "MocLine {model:?}{}: {t:.3} s, {:.2e} reach updates/s, {:.2e} steps/s \
                 (end pressure {p:.0} Pa)",
                if enabled { " + cavitation" } else { "" },
                updates / t,
                STEPS as f64 / t
            );
        }
    }
    quarter_wave_side_by_side();
}

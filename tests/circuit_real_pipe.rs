//! The quarter-wave circuit with a real pipe (issue 17): tank → method-of-characteristics line
//! (examples/pipe-steel-20mm.toml: steel, water) → TLM valve (the worked example of
//! hydraulics.md §2), built by `quarter_wave_pipe`.
//!
//! - The built-in lossless line as a pipe (friction none, N = 1 and 4) runs as today's
//!   `quarter_wave` to rounding.
//! - Growth rates against the linear analysis: L_c with the pipe's friction from
//!   `stability.rs`, and at 0.8·L_c and 1.2·L_c the rate of the simulated oscillation, started at
//!   the operating point behind the mean friction drop with a small kick, within 10 % of the
//!   rightmost root's real part at the same length (and its frequency within 5 %); for friction
//!   none, steady and unsteady.
//! - A real valve's stop reaches the circuit's valve.
//! - What the circuit refuses before any work: a step the line cannot take, a start at the
//!   equilibrium of a valve whose shape moves it, two fluids.

use relief_valve::components::circuit_ends::{TlmValve, quarter_wave, quarter_wave_pipe};
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::circuit::LineCircuit;
use relief_valve::hydraulics::friction::FrictionModel;
use relief_valve::hydraulics::line::{LineParams, Port};
use relief_valve::hydraulics::moc_line::MocLine;
use relief_valve::hydraulics::pipe_file::{CavitationModel, PipeSpec};
use relief_valve::hydraulics::stability::{QuarterWave, Root};
use relief_valve::hydraulics::tank::Tank;

const TANK: f64 = 6e5;

fn steel() -> PipeSpec {
    toml::from_str(include_str!("../examples/pipe-steel-20mm.toml")).unwrap()
}

/// The built-in line of `quarter_wave` (LineParams::DEFAULT) as a lossless pipe of `reaches`.
fn built_in(length: f64, reaches: usize) -> PipeSpec {
    let line = LineParams::DEFAULT;
    PipeSpec {
        length,
        inner_diameter: line.diameter,
        density: line.density,
        bulk_modulus: line.density * line.wave_speed * line.wave_speed,
        viscosity: 1e-6,
        roughness: 0.0,
        friction: FrictionModel::None,
        reaches,
        cavitation: CavitationModel::None,
        vapour_pressure: 2339.2,
        outlet_pressure: 101_325.0,
        wave_speed: Some(line.wave_speed),
        young_modulus: None,
        wall_thickness: None,
    }
}

type Circuit = LineCircuit<Tank, TlmValve, MocLine>;

fn circuit(pipe: &PipeSpec, steps_per_delay: f64, kick: f64) -> (Circuit, QuarterWave) {
    quarter_wave_pipe(
        &PoppetValve::EXAMPLE,
        pipe,
        TANK,
        steps_per_delay,
        Some(kick),
    )
    .unwrap()
}

#[test]
fn a_lossless_pipe_runs_as_the_lossless_line() {
    let length = 2.25;
    for reaches in [1, 4] {
        let (mut pipe_run, _) = circuit(&built_in(length, reaches), 16.0, 1e-3);
        let (mut line_run, _) = quarter_wave(length, TANK, 16.0, Some(1e-3)).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..2000 {
            pipe_run.step().unwrap();
            line_run.step().unwrap();
            // The built-in circuit is the QuarterWave system's native run: the valve's outputs.
            let value = |name| line_run.value("valve", name).unwrap();
            let a = pipe_run.ports()[1];
            let b = Port {
                pressure: value("mean_pressure"),
                flow: -value("mean_flow"),
            };
            let (x, y) = (pipe_run.downstream.lift(), value("lift"));
            worst = worst
                .max((a.pressure - b.pressure).abs() / TANK)
                .max((a.flow - b.flow).abs() / 1e-3)
                .max((x - y).abs() / 1e-3);
        }
        println!("N = {reaches}: largest relative difference {worst:e} over 2000 steps");
        assert!(worst < 1e-9, "N = {reaches}: {worst:e}");
    }
}

/// Growth rate and angular frequency of the lift's oscillation over [from, to], as
/// tests/circuit_quarter_wave.rs measures them: the high-pass `x(t) − (x(t − τ) + x(t + τ))/2`
/// (τ half a period; it multiplies a mode `e^{st}` by `1 − cosh(sτ)`, keeping its rate and
/// frequency, and removes the equilibrium), then a least-squares line through ln peak.
fn measure(samples: &[(f64, f64)], half_period: f64, from: f64, to: f64) -> Root {
    let h = samples[1].0 - samples[0].0;
    let m = (half_period / h).round() as usize;
    let d: Vec<(f64, f64)> = (m..samples.len() - m)
        .map(|k| {
            let x = |i: usize| samples[i].1;
            (samples[k].0, x(k) - 0.5 * (x(k - m) + x(k + m)))
        })
        .filter(|s| s.0 >= from && s.0 <= to)
        .collect();
    let mut peaks = Vec::new();
    for w in d.windows(3) {
        if w[1].1 > w[0].1 && w[1].1 >= w[2].1 && w[1].1 > 0.0 {
            let (t1, h) = (w[1].0, w[1].0 - w[0].0);
            let (a, b, c) = (w[0].1, w[1].1, w[2].1);
            let denom = a - 2.0 * b + c;
            let shift = if denom != 0.0 {
                0.5 * (a - c) / denom
            } else {
                0.0
            };
            peaks.push((t1 + shift * h, (b - 0.25 * (a - c) * shift).ln()));
        }
    }
    assert!(peaks.len() >= 4, "too few peaks: {}", peaks.len());
    let n = peaks.len() as f64;
    let (mt, my) = peaks
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let (sxy, sxx) = peaks.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mt) * (p.1 - my), a.1 + (p.0 - mt) * (p.0 - mt))
    });
    let period = (peaks[peaks.len() - 1].0 - peaks[0].0) / (n - 1.0);
    Root {
        rate: sxy / sxx,
        angular_frequency: std::f64::consts::TAU / period,
    }
}

/// The rate of a non-oscillating return to the equilibrium lift `eq` over [from, to]: the
/// least-squares slope of ln|x − eq| (the deviation must keep its sign there).
fn measure_real(samples: &[(f64, f64)], eq: f64, from: f64, to: f64) -> f64 {
    let points: Vec<(f64, f64)> = samples
        .iter()
        .filter(|s| s.0 >= from && s.0 <= to)
        .map(|s| (s.0, s.1 - eq))
        .collect();
    let sign = points[0].1.signum();
    assert!(
        points.iter().all(|p| p.1.signum() == sign),
        "the deviation changes sign in [{from}, {to}] s"
    );
    let logs: Vec<(f64, f64)> = points.iter().map(|p| (p.0, p.1.abs().ln())).collect();
    let fit = relief_valve::analysis::fit::polyfit(&logs, 1).unwrap();
    fit.coefficients[1] / fit.scale
}

fn lift_samples(pipe: &PipeSpec, steps_per_delay: f64, t_end: f64) -> Vec<(f64, f64)> {
    let (mut c, _) = circuit(pipe, steps_per_delay, 1e-4);
    let mut samples = Vec::new();
    c.run_until(t_end, |c| samples.push((c.time(), c.downstream.lift())))
        .unwrap();
    samples
}

/// The steps per line delay of the growth-rate runs: 4 per reach of the 16-reach pipe.
const STEPS_PER_DELAY: f64 = 64.0;

#[test]
fn growth_rates_with_friction_match_the_linear_analysis() {
    let mut failures = Vec::new();
    for friction in [
        FrictionModel::None,
        FrictionModel::Steady,
        FrictionModel::Unsteady,
    ] {
        let pipe = PipeSpec {
            friction,
            ..steel()
        };
        let (_, linear) = circuit(&pipe, STEPS_PER_DELAY, 0.0);
        let critical = linear.critical(0.05, 100.0).unwrap();
        println!(
            "{friction:?}: L_c = {} m, root {:?}, a = {} m/s",
            critical.length,
            critical.root,
            pipe.wave_speed()
        );
        // Fit windows in periods, as tests/circuit_quarter_wave.rs: the decay while far above
        // the solver's tolerance, the growth while far below the lift.
        for (factor, from, to) in [(0.8, 2.0, 10.0), (1.2, 10.0, 40.0)] {
            let length = factor * critical.length;
            let root = linear
                .track(critical.root, critical.length, length)
                .unwrap();
            // All roots near the axis: the default seeds, and seeds along the real axis, where
            // the unsteady line has a real root the default seeds miss.
            let probes: Vec<Root> = [-0.05, -0.2, -0.5, -1.0, -2.0, -5.0, -10.0, -15.0, -20.0]
                .iter()
                .map(|&rate| Root {
                    rate,
                    angular_frequency: 0.0,
                })
                .collect();
            let roots = linear.roots_near(length, &probes);
            for r in &roots {
                println!("    root {:.3} /s at {:.3} Hz", r.rate, r.frequency());
            }
            let period = std::f64::consts::TAU / root.angular_frequency;
            let pipe = pipe.with_length(length);
            let samples = lift_samples(&pipe, STEPS_PER_DELAY, 80.0 * period);
            let measured = measure(&samples, 0.5 * period, from * period, to * period);
            let rate_error = measured.rate / root.rate - 1.0;
            let frequency_error = measured.angular_frequency / root.angular_frequency - 1.0;
            println!(
                "  {factor}·L_c = {length:.4} m: linear rate {:.3} /s at {:.2} Hz, simulated \
                 {:.3} /s at {:.2} Hz: rate {:+.2} %, frequency {:+.3} %",
                root.rate,
                root.frequency(),
                measured.rate,
                measured.frequency(),
                100.0 * rate_error,
                100.0 * frequency_error
            );
            if rate_error.abs() >= 0.10 || frequency_error.abs() >= 0.05 {
                failures.push(format!(
                    "{friction:?} at {factor}·L_c: rate {} vs {}, ω {} vs {}",
                    measured.rate, root.rate, measured.angular_frequency, root.angular_frequency
                ));
            }
            // The oscillation's envelope is the rightmost oscillating root; below L_c real
            // roots (a return of the lift without oscillation) lie to its right.
            let oscillating = roots.iter().find(|r| r.angular_frequency > 0.0).unwrap();
            if (oscillating.rate - root.rate).abs() > 1e-9 * root.rate.abs() {
                failures.push(format!(
                    "{friction:?} {factor}: the tracked root is not the rightmost oscillating one"
                ));
            }
            let rightmost = roots[0];
            if rightmost.angular_frequency != 0.0 {
                continue;
            }
            // The real root's rate from ln|x − x*| once the oscillation has died away, over
            // three windows: one exponential gives one rate.
            let eq = linear.operating(length).lift;
            let windows = [(25.0, 40.0), (40.0, 60.0), (60.0, 80.0)]
                .map(|(a, b)| measure_real(&samples, eq, a * period, b * period));
            println!(
                "    rightmost (real) root {:.3} /s; simulated over 25-40, 40-60, 60-80 periods: \
                 {:.3}, {:.3}, {:.3} /s",
                rightmost.rate, windows[0], windows[1], windows[2]
            );
            if friction == FrictionModel::Unsteady {
                // A finding, not checked: the unsteady line's return keeps slowing. Its
                // linearisation has a ladder of slow real roots from the exponential terms of
                // Zielke's weighting (memory times up to d²/(4ν·26.4) = 3.8 s here): seeded along
                // the real axis, roots_near finds -5.9, -9.4, -11.4, -15.7, -24.8 /s at 0.8·L_c,
                // none of them seen by its default seeds; the simulated return slows from
                // -26 /s (0.1 s) to -1.2 /s (1.1–1.5 s), at a lift deviation of 1e-12 m.
                continue;
            }
            for rate in windows {
                if (rate / rightmost.rate - 1.0).abs() >= 0.10 {
                    failures.push(format!(
                        "{friction:?} at {factor}·L_c: real root {rate} vs {}",
                        rightmost.rate
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn what_the_circuit_cannot_run_is_refused_before_any_work() {
    let pipe = steel();
    let valve = PoppetValve::EXAMPLE;
    let refused = |v: &PoppetValve, p: &PipeSpec, steps: f64| match quarter_wave_pipe(
        v,
        p,
        TANK,
        steps,
        Some(1e-4),
    ) {
        Ok(_) => panic!("not refused"),
        Err(e) => e,
    };
    let e = refused(&valve, &pipe, 20.0);
    assert!(
        e.contains("20 steps per line delay") && e.contains("reaches = 16"),
        "{e}"
    );
    let e = refused(&valve, &pipe, 8.0);
    assert!(e.contains("reaches = 16"), "{e}");
    // A shape that moves the open equilibrium (x* = 0.76 mm here) cannot start there; from
    // rest it runs.
    let mut stopped = valve;
    stopped.shape.max_lift = 5e-4;
    let e = refused(&stopped, &pipe, 16.0);
    assert!(e.contains("max_lift = 0.0005 m"), "{e}");
    let mut flow_force = valve;
    flow_force.shape.area_coefficients = [0.3, 0.0, 0.0];
    flow_force.shape.max_lift = 2e-3;
    refused(&flow_force, &pipe, 16.0);
    for v in [stopped, flow_force] {
        quarter_wave_pipe(&v, &pipe, TANK, 16.0, None).unwrap();
    }
    let e = refused(
        &valve,
        &PipeSpec {
            density: 998.2,
            ..pipe
        },
        16.0,
    );
    assert!(e.contains("998.2 kg/m3") && e.contains("1000 kg/m3"), "{e}");
    let e = refused(&valve, &PipeSpec { reaches: 0, ..pipe }, 16.0);
    assert!(e.contains("reaches = 0"), "{e}");
}

#[test]
fn the_valves_stop_reaches_the_circuit() {
    // Above L_c the flutter grows to the size of the open lift x*; a stop at 1.2·x* holds it.
    let (_, linear) = circuit(&steel(), 16.0, 0.0);
    let critical = linear.critical(0.05, 100.0).unwrap();
    let pipe = steel().with_length(1.5 * critical.length);
    let x_star = linear.operating(pipe.length).lift;
    let highest = |valve: &PoppetValve| {
        let (mut c, _) = quarter_wave_pipe(valve, &pipe, TANK, 16.0, Some(1e-3)).unwrap();
        let mut high = 0.0f64;
        c.run_until(0.4, |c| high = high.max(c.downstream.lift()))
            .unwrap();
        high
    };
    let free = highest(&PoppetValve::EXAMPLE);
    let mut stopped = PoppetValve::EXAMPLE;
    stopped.shape.max_lift = 1.2 * x_star;
    let held = highest(&stopped);
    println!("x* = {x_star:e} m; highest lift free {free:e} m, with the stop {held:e} m");
    assert!(free > 1.5 * x_star, "{free} vs {x_star}");
    assert!(held <= stopped.shape.max_lift * (1.0 + 1e-12), "{held}");
    assert!(held > 0.99 * stopped.shape.max_lift, "{held}");
}

//! The line between a pump-fed volume and a tank, coupled as a fixed-step master does: the
//! waves take exactly the delay, the volume balance closes, and the sampled circuit approaches
//! the lossless line's own oscillation.

use relief_valve::hydraulics::circuit::LineCircuit;
use relief_valve::hydraulics::line::{Line, LineParams};
use relief_valve::hydraulics::tank::Tank;
use relief_valve::hydraulics::volume::{PumpedVolume, VolumeParams};

const TANK: f64 = 2e5;

fn circuit(step: f64, pump: f64) -> LineCircuit<PumpedVolume, Tank> {
    let volume = PumpedVolume::new(VolumeParams::DEFAULT, TANK, pump).unwrap();
    let line = Line::new(LineParams::DEFAULT, TANK, 0.0).unwrap();
    LineCircuit::new(volume, line, Tank::new(TANK).unwrap(), step).unwrap()
}

/// Over a run, the pump's volume = what the tank takes + the change stored in line and volume.
#[test]
fn what_the_pump_delivers_is_taken_by_the_tank_or_stored() {
    for n in [2.0, 3.0, 8.0, 2.5] {
        let h = LineParams::DEFAULT.delay() / n;
        let mut c = circuit(h, 3e-4);
        let line0 = c.line.stored_volume();
        let volume0 = c.upstream.stored_volume();
        let mut worst: f64 = 0.0;
        c.run_until(0.2, |c| {
            let b = c.balance();
            // Line: what entered through its ports (as far as it has received) is stored.
            let line = b.into_port[0] + b.into_port[1] - (b.line_stored - line0);
            worst = worst.max(line.abs());
        })
        .unwrap();
        let pumped = c.upstream.pumped();
        let [from_volume, into_tank] = c.delivered();
        let volume = pumped - from_volume - (c.upstream.stored_volume() - volume0);
        assert!(
            volume.abs() < 1e-12 * pumped,
            "T/h = {n}: volume balance off by {volume:e} m³"
        );
        assert!(
            worst < 1e-12 * pumped,
            "T/h = {n}: line balance off by {worst:e} m³"
        );
        // The tank end's ledger is the circuit's: what it took is −(flow into the line there).
        assert!((c.downstream.delivered() - into_tank).abs() < 1e-15);
    }
}

/// The lowest mode of a volume on a lossless line to a tank: with τ = V·Zc/E, s = iω solves
/// (V/E)·s + 1/(Zc·tanh sT) = 0, i.e. ω·τ·tan(ωT) = 1 (found here by bisection).
fn helmholtz_frequency() -> f64 {
    let line = LineParams::DEFAULT;
    let tau = VolumeParams::DEFAULT.capacitance() * line.impedance();
    let t = line.delay();
    let g = |w: f64| w * tau * (w * t).tan() - 1.0;
    let (mut a, mut b) = (1e-9, 0.999 * std::f64::consts::FRAC_PI_2 / t);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(m) < 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// The period of the volume pressure's oscillation, from its upward crossings of the mean.
fn measured_frequency(step: f64) -> f64 {
    let mut c = circuit(step, 3e-4);
    let mut samples = Vec::new();
    c.run_until(3.0, |c| samples.push((c.time(), c.upstream.pressure())))
        .unwrap();
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / samples.len() as f64;
    let ups: Vec<f64> = samples
        .windows(2)
        .filter(|w| w[0].1 < mean && w[1].1 >= mean)
        .map(|w| w[0].0 + (mean - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0))
        .collect();
    let periods = (ups.len() - 1) as f64;
    std::f64::consts::TAU * periods / (ups[ups.len() - 1] - ups[0])
}

#[test]
fn the_sampled_circuit_oscillates_at_the_lossless_line_mode() {
    let exact = helmholtz_frequency();
    let t = LineParams::DEFAULT.delay();
    let errors: Vec<f64> = [2.0, 4.0, 8.0]
        .iter()
        .map(|n| (measured_frequency(t / n) / exact - 1.0).abs())
        .collect();
    println!("relative frequency errors at T/h = 2, 4, 8: {errors:?}");
    assert!(errors[2] < 1e-3, "{errors:?}");
    // The exchange of step averages is second order: halving h cuts the error by about 4.
    for pair in errors.windows(2) {
        assert!(pair[0] / pair[1] > 3.0, "not second order: {errors:?}");
    }
}

/// A non-finite port value is refused at the first step as at any later one, with the port and
/// the quantity named, and the line is left as it was: the same line then runs a good step.
#[test]
fn a_non_finite_port_at_the_first_step_is_refused_and_changes_nothing() {
    use relief_valve::hydraulics::line::{LineError, Port};
    let h = LineParams::DEFAULT.delay() / 4.0;
    let good = Port {
        pressure: TANK,
        flow: 0.0,
    };
    for (bad, name) in [
        (
            Port {
                pressure: f64::NAN,
                flow: 0.0,
            },
            "pressure",
        ),
        (
            Port {
                pressure: TANK,
                flow: f64::INFINITY,
            },
            "flow",
        ),
    ] {
        let mut line = Line::new(LineParams::DEFAULT, TANK, 0.0).unwrap();
        let before = line.wave_variables();
        let err = line.advance(h, [good, bad]).unwrap_err();
        assert!(
            matches!(err, LineError::NotFinite { port: 2, name: n, .. } if n == name),
            "{err:?}"
        );
        assert!(err.to_string().contains(name), "{err}");
        assert_eq!(line.wave_variables(), before);
        line.advance(h, [good, good]).unwrap();
        assert!(line.wave_variables().iter().all(|c| c.is_finite()));
    }
}

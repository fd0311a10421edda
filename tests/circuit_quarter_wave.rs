//! The quarter-wave circuit, tank → line → TLM valve, natively coupled as a fixed-step master
//! couples the FMUs: below the critical length of the linearisation a small disturbance of the
//! open equilibrium decays, above it grows into flutter; the rate and frequency of the measured
//! oscillation are those of the rightmost root.

use relief_valve::components::circuit_ends::quarter_wave;
use relief_valve::components::system_run::NativeRun;
use relief_valve::hydraulics::stability::{QuarterWave, Root};

const TANK: f64 = 6e5;

fn linearisation() -> QuarterWave {
    quarter_wave(1.0, TANK, 16.0, Some(0.0)).unwrap().1
}

type Circuit = NativeRun;

fn circuit(length: f64, steps_per_delay: f64, kick: f64) -> Circuit {
    quarter_wave(length, TANK, steps_per_delay, Some(kick))
        .unwrap()
        .0
}

/// Growth rate and angular frequency of the lift's oscillation, from the peaks of the lift over
/// the window [from, to] (a least-squares line through ln peak). Before that, the slow
/// non-oscillating modes (the equilibrium, a real root) are removed with the high-pass
/// `y(t) = x(t) − (x(t − τ) + x(t + τ))/2`, `τ` about half a period: it multiplies a mode
/// `e^{st}` by the constant `1 − cosh(sτ)`, so rate and frequency of the oscillation are kept
/// exactly while a slow real mode is damped by `1 − cosh(σ_r·τ) ≈ −(σ_r·τ)²/2`.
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
            // Parabola through the three samples: the peak between them.
            let (t0, t1) = (w[0].0, w[1].0);
            let h = t1 - t0;
            let (a, b, c) = (w[0].1, w[1].1, w[2].1);
            let denom = a - 2.0 * b + c;
            let shift = if denom != 0.0 {
                0.5 * (a - c) / denom
            } else {
                0.0
            };
            let value = b - 0.25 * (a - c) * shift;
            peaks.push((t1 + shift * h, value.ln()));
        }
    }
    assert!(peaks.len() >= 4, "too few peaks: {}", peaks.len());
    let n = peaks.len() as f64;
    let (st, sy) = peaks.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mt, my) = (st / n, sy / n);
    let (sxy, sxx) = peaks.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mt) * (p.1 - my), a.1 + (p.0 - mt) * (p.0 - mt))
    });
    let period = (peaks[peaks.len() - 1].0 - peaks[0].0) / (n - 1.0);
    Root {
        rate: sxy / sxx,
        angular_frequency: std::f64::consts::TAU / period,
    }
}

fn run(length: f64, steps_per_delay: f64, kick: f64, t_end: f64) -> (Vec<(f64, f64)>, Circuit) {
    let mut c = circuit(length, steps_per_delay, kick);
    let lift = c.probe("valve", "lift").unwrap();
    let mut samples = Vec::new();
    c.run_until(t_end, |c| {
        samples.push((c.time(), c.read(lift)?));
        Ok(())
    })
    .unwrap();
    (samples, c)
}

fn impacts(c: &Circuit) -> f64 {
    c.value("valve", "impact_count").unwrap()
}

#[test]
fn below_the_critical_length_a_disturbance_decays_above_it_grows() {
    let lin = linearisation();
    let critical = lin.critical(0.05, 100.0).unwrap();
    println!("L_c = {} m, root {:?}", critical.length, critical.root);
    // Fit windows (in periods) where the disturbance is still far above the solver tolerance
    // (decay) and still far below the lift (growth).
    for (factor, from, to) in [(0.8, 2.0, 10.0), (1.2, 10.0, 40.0)] {
        let length = factor * critical.length;
        let root = lin.track(critical.root, critical.length, length).unwrap();
        let periods = std::f64::consts::TAU / root.angular_frequency;
        for n in [8.0, 16.0, 32.0, 64.0] {
            let (samples, _) = run(length, n, 1e-4, 40.0 * periods);
            let m = measure(&samples, 0.5 * periods, from * periods, to * periods);
            println!("  T/h = {n}: {m:?}");
        }
        let (samples, c) = run(length, 16.0, 1e-4, 40.0 * periods);
        let measured = measure(&samples, 0.5 * periods, from * periods, to * periods);
        println!(
            "L = {factor}·L_c: linearised {root:?}, measured {measured:?}, impacts {}",
            impacts(&c)
        );
        assert!(
            (measured.rate / root.rate - 1.0).abs() < 0.10,
            "rate {} vs {}",
            measured.rate,
            root.rate
        );
        assert!(
            (measured.angular_frequency / root.angular_frequency - 1.0).abs() < 0.05,
            "frequency {} vs {}",
            measured.angular_frequency,
            root.angular_frequency
        );
        if factor > 1.0 {
            // Left to grow, the disturbance of 1e-4·x* saturates in a flutter of the size of x*
            // itself (measured: lift 0.13–1.76 mm about x* = 0.785 mm, no impact by t = 1 s).
            let (samples, _) = run(length, 16.0, 1e-4, 1.0);
            let tail = samples.iter().rev().take(500).map(|s| s.1);
            let (low, high) = tail.fold((f64::INFINITY, 0.0f64), |(l, h), x| (l.min(x), h.max(x)));
            let lift = lin.equilibrium.lift;
            println!("  flutter at t = 1 s: lift {low:e} .. {high:e} m about {lift:e} m");
            assert!(high - low > lift, "no flutter: {low} .. {high}");
            // On a line twice the critical length the flutter reaches the seat: impacts.
            let (_, c) = run(2.0 * critical.length, 16.0, 1e-4, 1.0);
            println!("  2·L_c: {} impacts by t = 1 s", impacts(&c));
            assert!(impacts(&c) > 0.0);
        }
    }
}

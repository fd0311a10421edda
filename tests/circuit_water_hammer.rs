//! The classic water hammer, reservoir → pipe → valve closing (the WaterHammer system run
//! natively): an instant closure on the lossless line raises the valve pressure by Joukowsky's
//! ρ·a·Δu, exactly, for 2L/a, then drops it as far below for 2L/a: a square wave of period
//! 4L/a that never decays. With friction the rise is reported beside it.

use relief_valve::components::circuits::{
    WATER_HAMMER_LINE, WATER_HAMMER_TANK, WATER_HAMMER_VELOCITY, WaterHammerCase, water_hammer,
};
use relief_valve::components::system_run::NativeRun;
use relief_valve::hydraulics::friction::FrictionModel;

/// The valve pressure after every step (the means over the step), to `t_end`.
fn valve_pressure(case: &WaterHammerCase, t_end: f64) -> (Vec<(f64, f64)>, f64) {
    let system = water_hammer(case).unwrap();
    let mut run = NativeRun::new(&system).unwrap();
    let p = run.probe("valve", "p").unwrap();
    let mut samples = Vec::new();
    run.run_until(t_end, |r| {
        samples.push((r.time(), r.read(p)?));
        Ok(())
    })
    .unwrap();
    (samples, system.step)
}

#[test]
fn an_instant_closure_on_the_lossless_line_is_joukowsky_s_square_wave() {
    let line = WATER_HAMMER_LINE;
    let case = WaterHammerCase {
        friction: FrictionModel::None,
        reaches: 1,
        closure_start: 0.01,
        closure_duration: 0.0,
    };
    let rise = line.density * line.wave_speed * WATER_HAMMER_VELOCITY;
    let t = line.delay();
    let (samples, h) = valve_pressure(&case, case.closure_start + 14.0 * t);
    // Before the closure: the reservoir's pressure (no friction, no drop).
    let before: Vec<f64> = samples
        .iter()
        .filter(|s| s.0 > 0.0 && s.0 <= case.closure_start + 1e-9)
        .map(|s| s.1)
        .collect();
    assert!(!before.is_empty());
    for p in &before {
        assert!((p - WATER_HAMMER_TANK).abs() <= 1e-12 * rise, "{p}");
    }
    // After: every sample on one of the two plateaus p0 ± ρ·a·Δu, or a step that straddles the
    // change (counted).
    let after: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .filter(|s| s.0 > case.closure_start + 1e-9)
        .collect();
    let mut worst: f64 = 0.0;
    let mut runs: Vec<(i32, usize)> = Vec::new();
    let mut between = 0;
    for (_, p) in &after {
        let up = (p - (WATER_HAMMER_TANK + rise)).abs();
        let down = (p - (WATER_HAMMER_TANK - rise)).abs();
        let side = if up <= 1e-12 * rise {
            worst = worst.max(up);
            1
        } else if down <= 1e-12 * rise {
            worst = worst.max(down);
            -1
        } else {
            between += 1;
            0
        };
        match runs.last_mut() {
            Some((s, n)) if *s == side => *n += 1,
            _ => runs.push((side, 1)),
        }
    }
    println!(
        "Joukowsky rise {rise} Pa; worst plateau error {:e} of it; runs {runs:?}; {between} \
         samples between plateaus",
        worst / rise
    );
    assert_eq!(between, 0, "{runs:?}");
    assert_eq!(runs[0].0, 1, "the first wave is a rise: {runs:?}");
    // Whole half-periods 2L/a (the last run is cut by the end of the run).
    let half = (2.0 * t / h).round() as usize;
    assert!(runs.len() >= 6, "{runs:?}");
    for (i, (side, n)) in runs[..runs.len() - 1].iter().enumerate() {
        assert_eq!(*side, if i % 2 == 0 { 1 } else { -1 });
        assert_eq!(
            *n, half,
            "half-period {i}: {n} steps of {h} s, not 2L/a = {half}"
        );
    }
}

#[test]
fn with_friction_the_first_rise_and_its_decay_are_reported() {
    // The FILE case (steady friction, 16 reaches, closure over 4 ms): the first peak against
    // Joukowsky's rise and the peaks of the following periods (printed; the comparison with the
    // exact laminar line is the pipe tests').
    let line = WATER_HAMMER_LINE;
    let rise = line.density * line.wave_speed * WATER_HAMMER_VELOCITY;
    for friction in [FrictionModel::Steady, FrictionModel::Unsteady] {
        let case = WaterHammerCase {
            friction,
            ..WaterHammerCase::FILE
        };
        let (samples, _) = valve_pressure(&case, 0.5);
        let period = 4.0 * line.delay();
        let peaks: Vec<f64> = (0..7)
            .map(|k| {
                let from = case.closure_start + k as f64 * period;
                samples
                    .iter()
                    .filter(|s| s.0 > from && s.0 <= from + period)
                    .map(|s| s.1 - WATER_HAMMER_TANK)
                    .fold(f64::MIN, f64::max)
            })
            .collect();
        println!(
            "{friction:?}: peak rise per period / ρ·a·Δu = {:?}",
            peaks.iter().map(|p| p / rise).collect::<Vec<_>>()
        );
        // A rapid closure (a quarter of 2L/a) raises the pressure by about Joukowsky's rise
        // (friction's line packing adds a little), and friction only takes energy out.
        assert!((peaks[0] / rise - 1.0).abs() < 0.05, "{peaks:?}");
        for w in peaks.windows(2) {
            assert!(w[1] <= w[0] * (1.0 + 1e-9), "{peaks:?}");
        }
    }
}

//! Poincaré sections (issue 4): period 1 below the border, and impact counts that agree with the
//! event log of `valve simulate` over the same run.

mod support;

use std::process::Command;

use relief_valve::analysis::poincare::{
    ReturnOptions, THESIS_SECTION, detect_period, distinct_points, poincare, summarize,
};
use relief_valve::model::ValveParams;
use relief_valve::sim::SimOptions;

fn valve(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_valve"))
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{args:?}: {out:?}");
    out
}

fn scratch(name: &str) -> support::Scratch {
    support::scratch("analysis", name)
}

#[test]
fn well_below_the_border_every_return_is_the_same_point() {
    let params = ValveParams {
        q: 0.016,
        ..Default::default()
    };
    let returns = ReturnOptions {
        transient: 20,
        samples: 30,
        ..Default::default()
    };
    let points = poincare(&params, &SimOptions::default(), THESIS_SECTION, &returns).unwrap();
    assert_eq!(points.len(), 30);
    let s = summarize(&points, THESIS_SECTION, &returns, 1e-6);
    assert_eq!(s.period, Some(1), "{s:?}");
    assert_eq!(s.distinct_points, 1);
    assert_eq!(s.impacts_per_return.len(), 1);
    assert!(points.iter().all(|p| p.complete_chatter));
    // Returns are one period of the orbit apart (the thesis's T ≈ 3.56).
    for w in points.windows(2) {
        assert!(((w[1].time - w[0].time) - 3.55).abs() < 0.05);
    }
    // The pressure falls only while the valve is open: every crossing is off the seat.
    assert!(points.iter().all(|p| p.lift > 0.0));
}

#[test]
fn period_detection_sees_a_period_two_and_refuses_noise() {
    let mut points = poincare(
        &ValveParams {
            q: 0.016,
            ..Default::default()
        },
        &SimOptions::default(),
        THESIS_SECTION,
        &ReturnOptions {
            transient: 5,
            samples: 8,
            ..Default::default()
        },
    )
    .unwrap();
    for (i, p) in points.iter_mut().enumerate() {
        p.velocity += if i % 2 == 0 { 1e-3 } else { 0.0 };
    }
    assert_eq!(detect_period(&points, 1e-6, 8), Some(2));
    assert_eq!(distinct_points(&points, 1e-6), 2);
    for (i, p) in points.iter_mut().enumerate() {
        p.lift += 1e-3 * (i as f64).sqrt();
    }
    assert_eq!(detect_period(&points, 1e-6, 4), None);
}

#[test]
fn impact_counts_per_return_match_the_simulate_event_log() {
    let dir = scratch("poincare");
    let (points_csv, events_csv) = (dir.join("p.csv"), dir.join("e.csv"));
    // Above the border, where the impact count varies from return to return.
    let q = "0.022";
    let out = valve(&[
        "poincare",
        "--q",
        q,
        "--transient",
        "0",
        "--samples",
        "12",
        "--output",
        points_csv.to_str().unwrap(),
    ]);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["samples"], 12);
    let rows: Vec<(f64, u64)> = std::fs::read_to_string(&points_csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[1].parse().unwrap(), f[4].parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 12);
    let t_end = rows.last().unwrap().0 + 0.1;
    valve(&[
        "simulate",
        "--q",
        q,
        "--t-end",
        &t_end.to_string(),
        "--events",
        events_csv.to_str().unwrap(),
    ]);
    let impacts: Vec<f64> = std::fs::read_to_string(&events_csv)
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(1) == Some("impact"))
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let mut previous = f64::NEG_INFINITY;
    let mut counts = Vec::new();
    for &(t, n) in &rows {
        let logged = impacts
            .iter()
            .filter(|&&ti| ti > previous && ti <= t)
            .count() as u64;
        assert_eq!(n, logged, "return ending at t = {t}");
        counts.push(n);
        previous = t;
    }
    counts.sort_unstable();
    counts.dedup();
    assert!(
        counts.len() > 1,
        "the impact count should vary at q = {q}: {counts:?}"
    );
}

/// A section run that stops at its last wanted crossing has the crossings of one run through
/// it, bit for bit, and stops at the end of the step that holds that crossing (steps are at
/// most `max_step` long).
#[test]
fn section_returns_equal_one_long_run_and_stop_after_the_last_crossings_step() {
    use relief_valve::analysis::poincare::{release_simulator, section_returns};
    use relief_valve::model::{LIFT, State, VELOCITY};
    use relief_valve::sim::{Mode, Observer};

    struct Crossings(Vec<(f64, f64, f64)>);
    impl Observer<3> for Crossings {
        fn on_section(&mut self, time: f64, y: &State<3>, _mode: Mode) {
            self.0.push((time, y[LIFT], y[VELOCITY]));
        }
    }
    // Past the border (incomplete chatter, ≈ 36 impacts per return), as in the bifurcation.
    let params = ValveParams {
        q: 0.0205,
        ..Default::default()
    };
    let options = SimOptions::default();
    let returns = ReturnOptions {
        transient: 60,
        samples: 20,
        ..Default::default()
    };
    let mut sim = release_simulator(&params, &options, THESIS_SECTION).unwrap();
    let points = section_returns(&mut sim, &returns).unwrap();
    assert_eq!(points.len(), 20);
    let last = points.last().unwrap().time;
    assert!(
        sim.time() >= last && sim.time() - last <= options.max_step,
        "stopped at {} after the last crossing at {last}",
        sim.time()
    );
    let mut reference = release_simulator(&params, &options, THESIS_SECTION).unwrap();
    let mut seen = Crossings(Vec::new());
    reference.advance_to(last + 1.0, &mut seen).unwrap();
    let kept = &seen.0[60..80];
    for (p, &crossing) in points.iter().zip(kept) {
        assert_eq!((p.time, p.lift, p.velocity), crossing);
    }
}

/// A return longer than `max_return_time` is refused; a limit just above every return passes.
#[test]
fn a_return_longer_than_the_limit_is_refused() {
    use relief_valve::analysis::poincare::{AnalysisError, release_simulator, section_returns};

    // Every return takes ≈ 3.52 here.
    let params = ValveParams {
        q: 0.0205,
        ..Default::default()
    };
    let run = |max_return_time| {
        let mut sim = release_simulator(&params, &SimOptions::default(), THESIS_SECTION).unwrap();
        let returns = ReturnOptions {
            transient: 10,
            samples: 10,
            max_return_time,
        };
        section_returns(&mut sim, &returns)
    };
    let points = run(3.7).unwrap();
    assert!(
        points
            .windows(2)
            .all(|w| (w[1].time - w[0].time - 3.52).abs() < 0.01)
    );
    assert!(
        matches!(run(3.4), Err(AnalysisError::NoReturn { .. })),
        "{:?}",
        run(3.4)
    );
}

//! Continuation across grazings on fixed impact itineraries (issue 10).

use relief_valve::analysis::bifurcation::Param;
use relief_valve::analysis::continuation::branch::Settings;
use relief_valve::analysis::continuation::grazing::{ItineraryBranch, continue_through_grazings};
use relief_valve::analysis::continuation::section_map::MapSetup;
use relief_valve::analysis::continuation::shooting::{NewtonOptions, attractor, fixed_point};
use relief_valve::model::ValveParams;
use relief_valve::sim::SimOptions;

const SECTION: f64 = 9.7;

fn setup(q: f64) -> MapSetup {
    MapSetup {
        params: ValveParams {
            q,
            ..ValveParams::default()
        },
        param: Param::Q,
        section: SECTION,
        returns: 1,
        max_return_time: 50.0,
        sim: SimOptions::default(),
    }
}

fn through(from: f64, to: f64, settings: Settings) -> (MapSetup, ItineraryBranch) {
    let s = setup(from);
    let (x0, period) = attractor(&s, 300, 16, 1e-7, 8).unwrap();
    assert_eq!(period, 1);
    let start = fixed_point(&s, x0, &NewtonOptions::default()).unwrap();
    let _ = to;
    let b = continue_through_grazings(&s, start.x, &settings).unwrap();
    (s, b)
}

#[test]
#[ignore]
fn explore() {
    let from: f64 = std::env::var("FROM")
        .map(|v| v.parse().unwrap())
        .unwrap_or(0.0201);
    let to: f64 = std::env::var("TO")
        .map(|v| v.parse().unwrap())
        .unwrap_or(0.02013);
    let mut settings = Settings::for_interval(from, to);
    settings.step = 3e-8;
    settings.step_max = std::env::var("HMAX")
        .map(|v| v.parse().unwrap())
        .unwrap_or(3e-8);
    settings.max_points = 20000;
    settings.step_min = 1e-13;
    let (_, b) = through(from, to, settings);
    let every: usize = std::env::var("EVERY")
        .map(|v| v.parse().unwrap())
        .unwrap_or(1);
    for (i, p) in b.branch.points.iter().enumerate() {
        let f = b.features[i];
        let changed = i > 0 && b.features[i - 1] != f;
        if i % every == 0 || changed || i + 1 == b.branch.points.len() {
            println!(
                "{:4} q {:.12} x ({:.9}, {:.9}) mu {:.4} imp {:?} slow {:.2e} {:?} {} tau {:.6e} g {:.3e} step {:.2e}",
                p.index,
                p.value,
                p.lift,
                p.velocity,
                p.multipliers[0][0],
                p.impacts,
                p.min_impact_speed,
                f.kind,
                f.before,
                b.taus[i],
                b.tests[i],
                p.step
            );
        }
    }
    for s in &b.branch.special {
        println!(
            "{:?} {} {:?} located {} {}",
            s.kind, s.value, s.bracket, s.located, s.detail
        );
    }
    println!(
        "{:?}\n{:?}\nevals {}",
        b.branch.stop, b.branch.warnings, b.branch.evaluations
    );
}

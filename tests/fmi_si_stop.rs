//! The volume + valve FMUs (SI and thesis) with a real valve's lift stop (hydraulics.md §6),
//! through the model contract: the §6 case at 100 % of its rated flow rests on the stop
//! (`mode = at_stop`) at the pressure that balances the spring there, and at 90 % with a
//! 10 m³ reservoir the Co-Simulation FMU's events are the native simulator's (the same solver
//! on the dimensionless valve of `to_dimensionless_valve`), at the stop too. The default shape
//! changes nothing: the thesis run is bit for bit the one without the shape rows.

use std::f64::consts::PI;

use relief_valve::components::relief_valve::ValveFmu;
use relief_valve::components::relief_valve::variables::Var;
use relief_valve::components::relief_valve_si::ValveSiFmu;
use relief_valve::components::si_variables::SiVar;
use relief_valve::fmi::model_interface::{FmiModel, Kind};
use relief_valve::hydraulics::scaling::to_dimensionless_valve;
use relief_valve::hydraulics::si_params::SiShape;
use relief_valve::hydraulics::{PoppetValve, VolumeValve};
use relief_valve::model::{Side, State};
use relief_valve::sim::{Event, EventKind, Simulator};

const AREA: f64 = PI * 0.05 * 0.05 / 4.0;

/// The §6 case: m = 0.2 kg, D = 50 mm, p_set = 3 bar, x_max = 10 mm, k = A·0.1·p_set/x_max,
/// c = 9.73 N·s/m, Cd = 0.7, r = 0.8 = r_s, water (E = ρ·1400²), volume `v`.
fn case(v: f64) -> VolumeValve {
    VolumeValve {
        valve: PoppetValve {
            mass: 0.2,
            stiffness: AREA * 0.1 * 3e5 / 0.01,
            damping: 9.73,
            set_pressure: 3e5,
            seat_diameter: 0.05,
            discharge_coefficient: 0.7,
            density: 1000.0,
            restitution: 0.8,
            bypass_tolerance: 1e-6,
            shape: SiShape {
                max_lift: 0.01,
                stop_restitution: 0.8,
                ..SiShape::THESIS
            },
        },
        bulk_modulus: 1000.0 * 1400.0 * 1400.0,
        volume: v,
    }
}

/// Q_nom = Cd·π·D·x_max·√(2·1.1·p_set/ρ) ≈ 28.2 l/s (§6).
fn q_nom() -> f64 {
    0.7 * PI * 0.05 * 0.01 * (2.0 * 1.1 * 3e5 / 1000.0f64).sqrt()
}

fn si_fmu(vv: &VolumeValve, pump_flow: f64) -> ValveSiFmu {
    let mut fmu = ValveSiFmu::new(Kind::CoSimulation);
    let v = &vv.valve;
    for (key, value) in [
        (SiVar::Mass, v.mass),
        (SiVar::Stiffness, v.stiffness),
        (SiVar::Damping, v.damping),
        (SiVar::SetPressure, v.set_pressure),
        (SiVar::SeatDiameter, v.seat_diameter),
        (SiVar::BulkModulus, vv.bulk_modulus),
        (SiVar::Volume, vv.volume),
        (SiVar::MaxLift, v.shape.max_lift),
        (SiVar::StopRestitution, v.shape.stop_restitution),
        (SiVar::PumpFlow, pump_flow),
    ] {
        fmu.set_real(key, value).unwrap();
    }
    fmu.set_integer(SiVar::LiftStop, 1).unwrap();
    fmu
}

fn int<M: FmiModel>(fmu: &M, key: M::Key) -> i32 {
    fmu.get_integer(key).unwrap()
}

/// The event time in a logged message (`<kind> at t = <time>:`, `stop <kind> at t = ...`).
fn logged(message: &str) -> (bool, &str, f64) {
    let (stop, rest) = match message.strip_prefix("stop ") {
        Some(rest) => (true, rest),
        None => (false, message),
    };
    let (kind, rest) = rest.split_once(" at t = ").unwrap();
    (stop, kind, rest.split(':').next().unwrap().parse().unwrap())
}

/// At 100 % of Q_nom, `Q_nom = Cq·x_max·√p` gives p = 1.1·p_set, which `k·(x_max + x0) =
/// 1.1·A·p_set` balances exactly (x0 = x_max/0.1): the open equilibrium lies on the stop.
/// Started against it with 1 % more pressure, the plug rests there as the pressure relaxes.
#[test]
fn at_rated_flow_the_fmu_reports_at_stop_at_the_balancing_pressure() {
    let vv = case(10.0);
    let balance = 1.1 * 3e5;
    let mut fmu = si_fmu(&vv, q_nom());
    fmu.set_real(SiVar::Lift, 0.01).unwrap();
    fmu.set_real(SiVar::Pressure, 1.01 * balance).unwrap();
    fmu.initialize(0.0).unwrap();
    assert_eq!(int(&fmu, SiVar::Mode), 2, "at_stop from the start");
    // y1_max = x_max/x_ref, x_ref = x0/10 = x_max.
    assert!((fmu.get_real(SiVar::Y1Max).unwrap() - 1.0).abs() < 1e-12);
    let (mut t, h) = (0.0, 1e-2);
    for _ in 0..200 {
        let out = fmu.do_step(t, t + h, false).unwrap();
        assert!(out.events.is_empty(), "{:?}", out.events);
        t += h;
    }
    assert_eq!(int(&fmu, SiVar::Mode), 2);
    assert_eq!(fmu.get_real(SiVar::Lift).unwrap(), 0.01);
    let p = fmu.get_real(SiVar::Pressure).unwrap();
    // The pressure relaxes towards 1.1·p_set at the rate (E/V)·Cq·x_max/(2·√p) = 8.39/s (the
    // linearised volume equation): after 2 s the 1 % excess is down to 1e-2·e^(−16.8) ≈ 5e-10.
    assert!((p / balance - 1.0).abs() < 1e-8, "{} bar", p / 1e5);
}

/// At 90 % with V = 10 m³ the plug chatters against the stop (tests/stop_case.rs): the
/// Co-Simulation FMU's logged events are the native simulator's, kind, surface and time
/// (relative 1e-12: only the SI ↔ scaled conversion rounds), and its counters split them.
#[test]
fn at_90_percent_the_cosimulation_fmu_has_the_native_events_at_the_stop_too() {
    let vv = case(10.0);
    let q = 0.9 * q_nom();
    let (native_valve, scales) = to_dimensionless_valve(&vv, q).unwrap();
    let mut fmu = si_fmu(&vv, q);
    fmu.initialize(0.0).unwrap();
    let delta = native_valve.params.delta;
    let tol = relief_valve::solver::Tolerances::DEFAULT;
    let options = relief_valve::components::relief_valve::sim_options(tol.rtol, tol.atol);
    let mut sim =
        Simulator::new(native_valve, 0.0, State::<3>::new(0.0, 0.0, delta), options).unwrap();
    let t_end = 0.5;
    let mut native: Vec<Event<3>> = Vec::new();
    sim.advance_to(t_end / scales.t_ref, &mut native).unwrap();
    let (mut t, h, mut logged_events) = (0.0, 1e-3, Vec::new());
    while t < t_end - 1e-12 {
        logged_events.extend(fmu.do_step(t, t + h, false).unwrap().events);
        t += h;
    }
    let at_stop = native.iter().filter(|e| e.side == Side::Upper).count();
    assert!(at_stop > 5, "{at_stop} events at the stop");
    assert_eq!(logged_events.len(), native.len());
    let mut worst: f64 = 0.0;
    for (m, e) in logged_events.iter().zip(&native) {
        let (stop, kind, time) = logged(m);
        assert_eq!((stop, kind), (e.side == Side::Upper, e.kind.name()), "{m}");
        worst = worst.max((time / (e.time * scales.t_ref) - 1.0).abs());
    }
    eprintln!(
        "{} events, {at_stop} at the stop, worst relative time {worst:.2e}",
        native.len()
    );
    assert!(worst < 1e-12);
    let count = |side, kind| {
        native
            .iter()
            .filter(|e| e.side == side && e.kind == kind)
            .count() as i32
    };
    for (key, side, kind) in [
        (SiVar::ImpactCount, Side::Lower, EventKind::Impact),
        (SiVar::BypassCount, Side::Lower, EventKind::Bypass),
        (SiVar::ReleaseCount, Side::Lower, EventKind::Release),
        (SiVar::StopImpactCount, Side::Upper, EventKind::Impact),
        (SiVar::StopBypassCount, Side::Upper, EventKind::Bypass),
        (SiVar::StopReleaseCount, Side::Upper, EventKind::Release),
    ] {
        assert_eq!(int(&fmu, key), count(side, kind), "{key:?}");
    }
}

/// The thesis FMU with its shape rows at their defaults runs exactly as with no shape: its
/// outputs after 20 time units at the thesis point are those of the native thesis valve.
#[test]
fn the_default_shape_is_the_thesis_valve_bit_for_bit() {
    let mut fmu = ValveFmu::new(Kind::CoSimulation);
    assert_eq!(int(&fmu, Var::LiftStop), 0);
    fmu.initialize(0.0).unwrap();
    let mut t = 0.0;
    for _ in 0..2000 {
        fmu.do_step(t, t + 1e-2, false).unwrap();
        t += 1e-2;
    }
    let params = relief_valve::model::ValveParams::DEFAULT;
    let valve = relief_valve::model::ReliefValve::new(params).unwrap();
    let options = relief_valve::components::relief_valve::sim_options(
        relief_valve::solver::Tolerances::DEFAULT.rtol,
        relief_valve::solver::Tolerances::DEFAULT.atol,
    );
    let mut sim =
        Simulator::new(valve, 0.0, State::<3>::new(0.0, 0.0, params.delta), options).unwrap();
    let mut t = 0.0;
    for _ in 0..2000 {
        sim.advance_to(t + 1e-2, &mut ()).unwrap();
        t += 1e-2;
    }
    for (key, i) in [(Var::Lift, 0), (Var::Velocity, 1), (Var::Pressure, 2)] {
        assert_eq!(
            fmu.get_real(key).unwrap().to_bits(),
            sim.state()[i].to_bits(),
            "{key:?}"
        );
    }
    assert_eq!(int(&fmu, Var::StopImpactCount), 0);
}

#[test]
fn the_thesis_fmu_refuses_bad_shape_values_naming_them() {
    let mut fmu = ValveFmu::new(Kind::ModelExchange);
    for (key, value, name) in [
        (Var::Y1Max, 0.0, "y1_max"),
        (Var::StopRestitution, 1.5, "r_s"),
        (Var::FMax, 0.5, "f_max"),
    ] {
        let before = fmu.get_real(key).unwrap();
        let err = fmu.set_real(key, value).unwrap_err().0;
        assert!(err.starts_with(&format!("{name} = ")), "{err}");
        assert_eq!(fmu.get_real(key).unwrap(), before);
    }
    fmu.set_real(Var::C1, -0.5).unwrap();
    let err = fmu.initialize(0.0).unwrap_err().0;
    assert!(err.contains("c1") && err.contains("lift_stop"), "{err}");
    fmu.set_integer(Var::LiftStop, 1).unwrap();
    fmu.set_real(Var::C1, -1.5).unwrap();
    let err = fmu.initialize(0.0).unwrap_err().0;
    assert!(err.starts_with("c1, c2 = "), "{err}");
}

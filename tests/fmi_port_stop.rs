//! The port valve FMUs with a real valve's lift stop (hydraulics.md §6), through the model
//! contract as a master drives them: the §6 valve driven by a held inlet pressure above the one
//! that balances the spring at the stop flies onto the stop, chatters there and rests
//! (`mode = at_stop`); below that pressure it is released and settles at its open equilibrium.
//! Both pressures and the lift come from the static force balance, worked out here by hand.
//! The circuit ends (`circuit_ends::ValveEnd`) pass a `PoppetValve`'s shape to the adapter.

use std::f64::consts::PI;

use relief_valve::components::circuit_ends::PressureValve;
use relief_valve::components::relief_valve_port::{PortFmu, PressureDriven, Tlm};
use relief_valve::components::si_variables::SiVar;
use relief_valve::fmi::model_interface::{FmiModel, Kind};
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::si_params::SiShape;

/// The §6 valve: m = 0.2 kg, D = 50 mm, p_set = 3 bar, x_max = 10 mm, k = A·0.1·p_set/x_max,
/// c = 9.73 N·s/m, Cd = 0.7, r = 0.8, water; a stop restitution of 0.5 (illustrative).
fn case() -> PoppetValve {
    let area = PI * 0.05 * 0.05 / 4.0;
    PoppetValve {
        mass: 0.2,
        stiffness: area * 0.1 * 3e5 / 0.01,
        damping: 9.73,
        set_pressure: 3e5,
        seat_diameter: 0.05,
        discharge_coefficient: 0.7,
        density: 1000.0,
        restitution: 0.8,
        bypass_tolerance: 1e-6,
        shape: SiShape {
            max_lift: 0.01,
            stop_restitution: 0.5,
            ..SiShape::THESIS
        },
    }
}

// By hand: x0 = p_set·A/k = x_max/0.1 = 0.1 m, so the spring holds k·(x_max + x0) = 1.1·p_set·A
// at the stop: with f ≡ 1 the plug rests on the stop for p > 1.1·p_set = 3.3 bar. Below it the
// open equilibrium is x* = p·A/k − x0 = x0·(p/p_set − 1): 6.667 mm at 3.2 bar, and 16.667 mm
// at 3.5 bar without a stop.
const BALANCE: f64 = 3.3e5;

fn set_shape<M: FmiModel<Key = SiVar>>(fmu: &mut M, valve: &PoppetValve) {
    for (key, value) in [
        (SiVar::Mass, valve.mass),
        (SiVar::Stiffness, valve.stiffness),
        (SiVar::Damping, valve.damping),
        (SiVar::SetPressure, valve.set_pressure),
        (SiVar::SeatDiameter, valve.seat_diameter),
        (SiVar::MaxLift, valve.shape.max_lift),
        (SiVar::StopRestitution, valve.shape.stop_restitution),
    ] {
        fmu.set_real(key, value).unwrap();
    }
    fmu.set_integer(SiVar::LiftStop, 1).unwrap();
}

/// Runs `seconds` in steps of 1 ms with the inlet pressure held at `p`.
fn run<M: FmiModel<Key = SiVar>>(fmu: &mut M, t: &mut f64, p: f64, seconds: f64) {
    fmu.set_real(SiVar::InletPressure, p).unwrap();
    let h = 1e-3;
    for _ in 0..(seconds / h).round() as usize {
        fmu.do_step(*t, *t + h, false).unwrap();
        *t += h;
    }
}

fn int<M: FmiModel<Key = SiVar>>(fmu: &M, key: SiVar) -> i32 {
    fmu.get_integer(key).unwrap()
}

#[test]
fn the_plug_rests_on_the_stop_above_the_balance_pressure_and_leaves_it_below() {
    let valve = case();
    let mut fmu = PortFmu::<PressureDriven>::new(Kind::CoSimulation);
    set_shape(&mut fmu, &valve);
    fmu.initialize(0.0).unwrap();
    let mut t = 0.0;
    run(&mut fmu, &mut t, 3.5e5, 1.0);
    assert_eq!(int(&fmu, SiVar::Mode), 2, "at_stop");
    assert_eq!(fmu.get_real(SiVar::Lift).unwrap(), 0.01);
    assert_eq!(fmu.get_real(SiVar::Velocity).unwrap(), 0.0);
    assert!(
        int(&fmu, SiVar::StopImpactCount) >= 3,
        "chatter against the stop"
    );
    assert_eq!(int(&fmu, SiVar::StopBypassCount), 1);
    // The seat's counters count the seat alone: the plug never came back to it.
    assert_eq!(int(&fmu, SiVar::ImpactCount), 0);
    assert_eq!(
        int(&fmu, SiVar::ReleaseCount),
        1,
        "the release from the seat"
    );
    // 0.1 % above the balance it stays; 0.1 % below it is released.
    run(&mut fmu, &mut t, BALANCE * 1.001, 0.1);
    assert_eq!(int(&fmu, SiVar::Mode), 2);
    assert_eq!(int(&fmu, SiVar::StopReleaseCount), 0);
    run(&mut fmu, &mut t, BALANCE * 0.999, 0.1);
    assert_eq!(int(&fmu, SiVar::StopReleaseCount), 1);
    assert_eq!(int(&fmu, SiVar::Mode), 0, "flight");
    // Released at 3.2 bar, it rings down (ζ ≈ 0.14, ω ≈ 172 rad/s: e^(−24 t)) to x*.
    run(&mut fmu, &mut t, 3.2e5, 1.0);
    let lift = fmu.get_real(SiVar::Lift).unwrap();
    assert!((lift - 0.1 * (3.2 / 3.0 - 1.0)).abs() < 1e-8, "lift {lift}");
    assert_eq!(int(&fmu, SiVar::Mode), 0);
}

#[test]
fn without_the_stop_the_plug_flies_past_it_and_the_defaults_have_no_stop() {
    let mut fmu = PortFmu::<PressureDriven>::new(Kind::CoSimulation);
    assert_eq!(int(&fmu, SiVar::LiftStop), 0);
    assert_eq!(int(&fmu, SiVar::AreaCapped), 0);
    let valve = case();
    set_shape(&mut fmu, &valve);
    fmu.set_integer(SiVar::LiftStop, 0).unwrap();
    fmu.initialize(0.0).unwrap();
    let mut t = 0.0;
    run(&mut fmu, &mut t, 3.5e5, 1.0);
    let lift = fmu.get_real(SiVar::Lift).unwrap();
    assert!((lift - 0.1 * (3.5 / 3.0 - 1.0)).abs() < 1e-8, "lift {lift}");
    assert_eq!(int(&fmu, SiVar::StopImpactCount), 0);
}

#[test]
fn the_circuit_end_passes_the_valve_s_shape() {
    let mut valve = case();
    valve.shape.area_coefficients = [0.2, -0.1, 0.0];
    valve.shape.area_cap = 1.05;
    valve.shape.discharge_coefficients = [0.05, 0.0];
    let end = PressureValve::new(
        &valve,
        0.0,
        0.0,
        [(SiVar::InletPressure, 0.0), (SiVar::BackPressure, 0.0)],
    )
    .unwrap();
    let fmu = &end.fmu;
    assert_eq!(int(fmu, SiVar::LiftStop), 1);
    assert_eq!(int(fmu, SiVar::AreaCapped), 1);
    for (key, value) in [
        (SiVar::MaxLift, 0.01),
        (SiVar::StopRestitution, 0.5),
        (SiVar::AreaCoefficient1, 0.2),
        (SiVar::AreaCoefficient2, -0.1),
        (SiVar::AreaCoefficient3, 0.0),
        (SiVar::AreaCap, 1.05),
        (SiVar::DischargeCoefficient1, 0.05),
        (SiVar::DischargeCoefficient2, 0.0),
    ] {
        assert_eq!(fmu.get_real(key).unwrap(), value, "{key:?}");
    }
    // y1_max = x_max/x_ref with x_ref = x0/10 = 10 mm.
    let y1_max = fmu.get_real(SiVar::Y1Max).unwrap();
    assert!((y1_max - 1.0).abs() < 1e-12, "{y1_max}");
    // A thesis valve's end has the switches off.
    let thesis = PressureValve::new(
        &PoppetValve::EXAMPLE,
        0.0,
        0.0,
        [(SiVar::InletPressure, 0.0), (SiVar::BackPressure, 0.0)],
    )
    .unwrap();
    assert_eq!(int(&thesis.fmu, SiVar::LiftStop), 0);
}

#[test]
fn bad_shape_values_are_refused_with_the_parameter_and_unit_and_lose_nothing() {
    let mut fmu = PortFmu::<Tlm>::new(Kind::CoSimulation);
    for (key, value, name, unit) in [
        (SiVar::MaxLift, -1e-3, "max_lift", "m"),
        (SiVar::MaxLift, 0.0, "max_lift", "m"),
        (SiVar::StopRestitution, 1.0, "stop_restitution", "1"),
        (SiVar::AreaCap, 0.9, "area_cap", "1"),
    ] {
        let before = fmu.get_real(key).unwrap();
        let err = fmu.set_real(key, value).unwrap_err().0;
        assert!(err.contains(name) && err.contains(unit), "{err}");
        assert_eq!(fmu.get_real(key).unwrap(), before, "{name} kept");
    }
    let err = fmu.set_integer(SiVar::LiftStop, 2).unwrap_err().0;
    assert!(err.contains("lift_stop = 2"), "{err}");
    // Coefficients without a stop: refused at initialization, naming the coefficient.
    fmu.set_real(SiVar::AreaCoefficient1, 0.5).unwrap();
    let err = fmu.initialize(0.0).unwrap_err().0;
    assert!(
        err.contains("area_coefficient_1") && err.contains("lift_stop"),
        "{err}"
    );
    // With the stop, an f(x) that is not positive on [0, x_max]: 1 − 3·y + 1.5·y² ≤ 0 near y = 1.
    fmu.set_integer(SiVar::LiftStop, 1).unwrap();
    fmu.set_real(SiVar::AreaCoefficient1, -3.0).unwrap();
    fmu.set_real(SiVar::AreaCoefficient2, 1.5).unwrap();
    let err = fmu.initialize(0.0).unwrap_err().0;
    assert!(err.contains("area_coefficients"), "{err}");
    fmu.set_real(SiVar::AreaCoefficient2, 2.5).unwrap();
    fmu.initialize(0.0).unwrap();
    // Cd(x) ≤ 0 somewhere: b0 + b1·y with b0 = 0.7, b1 = −0.8.
    fmu.set_real(SiVar::DischargeCoefficient1, -0.8).unwrap();
    let err = fmu.initialize(0.0).unwrap_err().0;
    assert!(err.contains("discharge_coefficients"), "{err}");
}

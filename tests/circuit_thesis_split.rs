//! The thesis model split into a pump-fed volume and a pressure-driven valve, coupled as a
//! fixed-step master couples the FMUs, converges to the single volume + valve FMU (which handles
//! the coupling inside its solver) as the communication step shrinks; the order is measured.

use relief_valve::components::circuit_ends;
use relief_valve::components::relief_valve_si::ValveSiFmu;
use relief_valve::components::si_variables::SiVar;
use relief_valve::fmi::model_interface::{FmiModel, Kind};

/// Within the first flight (t_ref ≈ 2.2 ms). Later, after impacts, the pressure at a fixed time
/// depends on where events fall and the error is not monotone in h (measured at 20 ms: relative
/// errors 3.2e-3, 1.5e-3, 1.9e-3, 1.3e-3 for h = 40, 20, 10, 5 µs).
const T_END: f64 = 0.004;

/// The single FMU's pressure at T_END (one step: its result does not depend on the step).
fn monolithic() -> f64 {
    let mut fmu = ValveSiFmu::new(Kind::CoSimulation);
    fmu.set_real(SiVar::PumpFlow, circuit_ends::thesis_pump_flow())
        .unwrap();
    fmu.initialize(0.0).unwrap();
    fmu.do_step(0.0, T_END, false).unwrap();
    fmu.get_real(SiVar::Pressure).unwrap()
}

fn split(h: f64) -> f64 {
    let mut c = circuit_ends::thesis_split(h).unwrap();
    c.run_until(T_END, |_| Ok(())).unwrap();
    assert!((c.time() - T_END).abs() < 1e-9);
    c.value("volume", "p").unwrap()
}

#[test]
fn the_split_system_converges_to_the_single_fmu_at_first_order() {
    let reference = monolithic();
    let steps = [4e-5, 2e-5, 1e-5, 5e-6];
    let errors: Vec<f64> = steps
        .iter()
        .map(|h| (split(*h) - reference).abs() / reference)
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("p(T) = {reference} Pa; relative errors {errors:?}; orders {orders:?}");
    assert!(errors[errors.len() - 1] < errors[0] / 4.0, "{errors:?}");
    for order in &orders {
        assert!(
            (0.7..1.5).contains(order),
            "Jacobi coupling should be first order: {orders:?}"
        );
    }
}

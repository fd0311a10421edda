//! Conservation in the quarter-wave circuit, tank → line → TLM valve: what the tank delivers is
//! what the valve vents plus the change stored in the line, each read from the component's own
//! output (the tank's `delivered`, the valve's integrated `vented_volume`, the line's
//! `stored_volume`), over runs that open, flutter and impact.

use relief_valve::components::circuit_ends::quarter_wave;
use relief_valve::components::relief_valve_port::{PortFmu, Tlm};
use relief_valve::components::si_variables::SiVar;
use relief_valve::fmi::model_interface::FmiModel;

const TANK: f64 = 6e5;

#[test]
fn the_tank_delivers_what_the_valve_vents_plus_the_line_stores() {
    // From rest (valve shut, line at the tank pressure): the valve opens, overshoots and, on a
    // line at 2·L_c, flutters onto the seat.
    for (length, steps_per_delay) in [(1.5, 16.0), (3.75, 16.0), (3.75, 2.0), (2.25, 8.0)] {
        let (mut c, _) = quarter_wave(length, TANK, steps_per_delay, None).unwrap();
        let probes = [
            ("tank", "delivered"),
            ("valve", "vented_volume"),
            ("line", "stored_volume"),
        ]
        .map(|(part, var)| c.probe(part, var).unwrap());
        // (delivered by the tank, vented by the valve, stored in the line) at every
        // communication point.
        let mut history = Vec::new();
        c.run_until(0.1, |c| {
            history.push(probes.map(|p| c.read(p).unwrap()));
            Ok(())
        })
        .unwrap();
        // The line's storage is as of the last step whose means it has received: one step
        // behind the ends' ledgers.
        let stored0 = history[0][2];
        let mut worst: f64 = 0.0;
        for w in history.windows(2) {
            worst = worst.max((w[0][0] - w[0][1] - (w[1][2] - stored0)).abs());
        }
        let [delivered, vented, _] = history[history.len() - 2];
        println!(
            "L = {length} m, T/h = {steps_per_delay}: delivered {delivered:e}, vented {vented:e} m³, \
             worst imbalance {worst:e} m³ ({:e} relative), {} impacts",
            worst / vented,
            c.value("valve", "impact_count").unwrap()
        );
        assert!(vented > 1e-5, "the valve must vent: {vented:e} m³");
        assert!(worst < 1e-12 * vented, "L = {length}: off by {worst:e} m³");
    }
}

/// The vented volume is the integral of the valve flow: a run in one step against the
/// composite Simpson rule over the flows of the same trajectory sampled at 2000 sub-steps.
#[test]
fn the_vented_volume_is_the_integral_of_the_flow() {
    let (c, _) = quarter_wave(2.25, TANK, 16.0, None).unwrap();
    let valve = c.model::<PortFmu<Tlm>>("valve").unwrap();
    let (mut one, mut fine) = (valve.clone(), valve.clone());
    let (h, n) = (2e-3, 2000);
    one.do_step(0.0, h, false).unwrap();
    let mut flows = vec![fine.get_real(SiVar::ValveFlow).unwrap()];
    for k in 0..n {
        let (a, b) = (h * k as f64 / n as f64, h * (k + 1) as f64 / n as f64);
        fine.do_step(a, b, false).unwrap();
        flows.push(fine.get_real(SiVar::ValveFlow).unwrap());
    }
    let simpson: f64 = flows
        .windows(3)
        .step_by(2)
        .map(|w| (w[0] + 4.0 * w[1] + w[2]) * (h / n as f64) / 3.0)
        .sum();
    let vented = one.get_real(SiVar::VentedVolume).unwrap();
    let mean = one.get_real(SiVar::MeanFlow).unwrap();
    println!(
        "vented {vented:e} m³, Simpson {simpson:e} m³, lift {:e} m",
        one.get_real(SiVar::Lift).unwrap()
    );
    assert!(vented > 0.0 && (vented - simpson).abs() < 1e-7 * vented);
    assert!((mean * h - vented).abs() < 1e-15 * vented);
}

//! The SI valve and its port forms on the native simulator (hydraulics.md §2–3): the scaling
//! symmetry, the pressure-driven valve fed with the volume + valve's pressure (with the order of
//! convergence of the zero-order hold measured), and the limits of the TLM valve.

use relief_valve::components::relief_valve::sim_options;
use relief_valve::hydraulics::{Inlet, PoppetValve, PortValve, Scales, scaling};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{Event, Mode, SimOptions, Simulator};

const THESIS: ValveParams = ValveParams::DEFAULT;

fn options(rtol: f64, atol: f64) -> SimOptions {
    sim_options(rtol, atol)
}

fn run_valve(p: ValveParams, y0: State<3>, t_end: f64, atol: f64) -> (Vec<Event<3>>, State<3>) {
    let mut sim =
        Simulator::new(ReliefValve::new(p).unwrap(), 0.0, y0, options(1e-10, atol)).unwrap();
    let mut events = Vec::new();
    sim.advance_to(t_end, &mut events).unwrap();
    (events, *sim.state())
}

/// hydraulics.md §2: if y(τ) solves model.md with (κ, δ, β, q), then λ·y(τ) solves it with
/// (κ, λ·δ, β/√λ, λ^{3/2}·q). The bypass tolerance and the absolute tolerance are lengths of
/// the state, so they scale with λ too.
#[test]
fn the_scaling_symmetry_holds_in_the_native_simulator() {
    let t_end = 8.0;
    let (base, base_end) = run_valve(
        THESIS,
        State::<3>::new(0.0, 0.0, THESIS.delta),
        t_end,
        1e-12,
    );
    assert!(
        base.len() > 50,
        "two chatter periods: {} events",
        base.len()
    );
    for lambda in [0.5f64, 2.0, 10.0] {
        let p = ValveParams {
            delta: lambda * THESIS.delta,
            beta: THESIS.beta / lambda.sqrt(),
            q: lambda.powf(1.5) * THESIS.q,
            bypass_tolerance: lambda * THESIS.bypass_tolerance,
            ..THESIS
        };
        let (events, end) = run_valve(p, State::<3>::new(0.0, 0.0, p.delta), t_end, lambda * 1e-12);
        assert_eq!(events.len(), base.len(), "lambda {lambda}: the same events");
        let mut worst_time = 0.0f64;
        let mut worst_state = 0.0f64;
        for (a, b) in base.iter().zip(&events) {
            assert_eq!(a.kind, b.kind, "lambda {lambda} at t = {}", a.time);
            worst_time = worst_time.max((a.time - b.time).abs() / a.time.max(1.0));
            worst_state = worst_state.max((a.after * lambda - b.after).amax() / lambda);
        }
        let end_error = (base_end * lambda - end).amax() / (lambda * THESIS.delta);
        eprintln!(
            "lambda {lambda}: {} events, worst event time {worst_time:.2e} (relative), worst \
             state {worst_state:.2e} (in units of the base), final state {end_error:.2e} (relative)",
            events.len()
        );
        assert!(
            worst_time < 1e-9,
            "lambda {lambda}: event times differ by {worst_time:e}"
        );
        assert!(
            worst_state < 1e-9,
            "lambda {lambda}: states differ by {worst_state:e}"
        );
        assert!(
            end_error < 1e-9,
            "lambda {lambda}: final states differ by {end_error:e}"
        );
    }
}

/// The valve's flow (dimensionless) on a grid of step `h` over [0, t_end]: the volume + valve,
/// and the pressure-driven valve whose inlet pressure is the volume + valve's pressure at the
/// start of each step, held over the step (a zero-order hold, as a co-simulation master does).
fn hold_error(h: f64, t_end: f64) -> f64 {
    let tol = options(1e-11, 1e-13);
    let mut volume = Simulator::new(
        ReliefValve::new(THESIS).unwrap(),
        0.0,
        State::<3>::new(0.0, 0.0, THESIS.delta),
        tol,
    )
    .unwrap();
    let port = |p| PortValve {
        params: THESIS,
        inlet: Inlet::Pressure(p),
        shape: None,
    };
    let mut valve = Simulator::new(port(THESIS.delta), 0.0, State::<2>::zeros(), tol).unwrap();
    let steps = (t_end / h).round() as usize;
    let mut worst = 0.0f64;
    for k in 0..steps {
        let t = (k + 1) as f64 * h;
        valve.set_model(port(volume.state()[2]));
        volume.advance_to(t, &mut ()).unwrap();
        valve.advance_to(t, &mut ()).unwrap();
        let flow_volume = relief_valve::model::flight::valve_flow(volume.state());
        let flow_port = valve.model().valve_flow(valve.state());
        worst = worst.max((flow_volume - flow_port).abs());
    }
    worst
}

#[test]
fn the_pressure_driven_valve_reproduces_the_volume_valve_flow_to_first_order() {
    // The first opening from release, up to just before the first impact (t ≈ 3.0): the flow
    // rises to about 0.12 there.
    let t_end = 2.5;
    let hs = [4e-3, 2e-3, 1e-3, 5e-4];
    let errors: Vec<f64> = hs.iter().map(|&h| hold_error(h, t_end)).collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
    eprintln!("zero-order hold: h {hs:?}, max flow error {shown:?}, observed orders {orders:.3?}");
    // A zero-order hold is first order: the error halves with the step.
    for o in &orders {
        assert!((o - 1.0).abs() < 0.15, "observed order {o}");
    }
    assert!(errors[errors.len() - 1] < 2e-3 * 0.12, "{errors:?}");
}

/// The TLM valve at a constant line state, run to `t_end` from the closed seat.
fn tlm_run(wave: f64, impedance: f64, t_end: f64) -> Simulator<PortValve, 2> {
    let model = PortValve {
        params: THESIS,
        inlet: Inlet::Line { wave, impedance },
        shape: None,
    };
    let mut sim = Simulator::new(model, 0.0, State::<2>::zeros(), options(1e-11, 1e-13)).unwrap();
    sim.advance_to(t_end, &mut ()).unwrap();
    sim
}

#[test]
fn the_tlm_valve_tends_to_the_pressure_driven_valve_as_the_impedance_vanishes() {
    let c = 12.0;
    let pressure_driven = {
        let model = PortValve {
            params: THESIS,
            inlet: Inlet::Pressure(c),
            shape: None,
        };
        let mut sim =
            Simulator::new(model, 0.0, State::<2>::zeros(), options(1e-11, 1e-13)).unwrap();
        sim.advance_to(3.0, &mut ()).unwrap();
        *sim.state()
    };
    let mut previous = f64::INFINITY;
    for z in [1e-1, 1e-2, 1e-3, 1e-4] {
        let d = (*tlm_run(c, z, 3.0).state() - pressure_driven).amax();
        eprintln!("Zc·q_ref/p_ref = {z:e}: |state − pressure-driven at p = c| = {d:.3e}");
        // First order in the impedance: a decade less impedance, a decade closer.
        assert!(d < previous / 5.0 && d < 10.0 * z, "{d} after {previous}");
        previous = d;
    }
    // Zc = 0 is p = c (to the rounding of (2c/√(4c))²).
    let d = (*tlm_run(c, 0.0, 3.0).state() - pressure_driven).amax();
    assert!(d < 1e-12, "Zc = 0: {d}");
}

/// The real valve of the worked example on a line end (SI through the scaling).
#[test]
fn the_tlm_valve_stays_shut_below_the_set_pressure_and_opens_to_the_static_lift_above() {
    let valve = PoppetValve::EXAMPLE;
    let scales = Scales::of(&valve);
    let (kappa, delta) = scaling::valve_groups(&valve, &scales);
    assert!((delta - 10.0).abs() < 1e-12);
    let params = ValveParams {
        kappa,
        delta,
        r: valve.restitution,
        bypass_tolerance: valve.bypass_tolerance,
        ..THESIS
    };
    // A line of Zc = 2e9 Pa·s/m³ (water, a = 1250 m/s, 25 mm bore: ρ·a/Ap ≈ 2.5e9).
    let zc = 2.0e9;
    let run = |c_si: f64| {
        let model = PortValve {
            params,
            inlet: Inlet::Line {
                wave: c_si / scales.p_ref,
                impedance: zc * scales.q_ref / scales.p_ref,
            },
            shape: None,
        };
        let mut sim =
            Simulator::new(model, 0.0, State::<2>::zeros(), options(1e-11, 1e-13)).unwrap();
        // 0.5 s of valve time is about 220 t_ref: damped out (κ ≈ 1.25).
        sim.advance_to(0.5 / scales.t_ref, &mut ()).unwrap();
        sim
    };
    let shut = run(0.95 * valve.set_pressure);
    assert_eq!(shut.mode(), Mode::Stick);
    assert_eq!(*shut.state(), State::<2>::zeros());

    let c = 1.2 * valve.set_pressure;
    let open = run(c);
    let x = open.state()[0] * scales.x_ref;
    let p = open.model().pressure(open.state()) * scales.p_ref;
    // The port equation p = c − Zc·Qv with Qv = Cq·x·√p, and the static balance k·(x + x0) = A·p.
    let qv = valve.valve_flow(x, p);
    assert!(
        (p - (c - zc * qv)).abs() < 1e-9 * c,
        "p {p} vs c − Zc·Qv {}",
        c - zc * qv
    );
    // The static lift solved independently: k·(x + x0) = A·p(x), p(x) = c − Zc·Cq·x·√p(x), by
    // bisection on x.
    let residual = |x: f64| {
        // p from the port equation by bisection on p ∈ [0, c].
        let (mut lo, mut hi) = (0.0f64, c);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid + zc * valve.flow_coefficient() * x * mid.sqrt() > c {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        valve.stiffness * (x + valve.precompression()) - valve.area() * lo
    };
    let (mut lo, mut hi) = (0.0f64, 0.1f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    eprintln!(
        "c = {:.3} bar: static lift {:.6e} m (bisection), simulated {x:.6e} m, p = {:.4} bar",
        c / 1e5,
        lo,
        p / 1e5
    );
    assert!((x - lo).abs() < 1e-6 * lo, "lift {x} vs static {lo}");
    assert!(x > 0.0 && open.mode() == Mode::Flight);
}

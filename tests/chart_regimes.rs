//! The stability chart's nonlinear side: hysteresis where the Hopf bifurcation is subcritical
//! and none where it is supercritical (the §2 worked-example valve and the §6 valve on steel
//! water pipes), the boundary from the equilibrium converging to L_c as the kick shrinks,
//! determinism over thread counts, and the API 520 3 % length by hand.

use relief_valve::analysis::chart::hopf::criticality;
use relief_valve::analysis::chart::linear::{FlowCritical, flow_critical, three_percent_length};
use relief_valve::analysis::chart::run::{RegimeClass, Start, run_for, simulate};
use relief_valve::analysis::chart::{ChartAxis, ChartSpec, Criticality, Region, RunOptions, chart};
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::friction::FrictionModel;
use relief_valve::hydraulics::pipe_file::{CavitationModel, PipeSpec};
use relief_valve::hydraulics::si_params::SiShape;

/// A steel water pipe: bore `d`, roughness 45 µm (commercial steel), wave speed `a`, steady
/// friction, reaches of 0.1 m.
fn steel(d: f64, a: f64) -> PipeSpec {
    PipeSpec {
        length: 1.0,
        inner_diameter: d,
        density: 1000.0,
        bulk_modulus: 2.2e9,
        viscosity: 1.004e-6,
        roughness: 4.5e-5,
        friction: FrictionModel::Steady,
        reaches: 10,
        cavitation: CavitationModel::None,
        vapour_pressure: 2339.2,
        outlet_pressure: 101_325.0,
        wave_speed: Some(a),
        young_modulus: None,
        wall_thickness: None,
    }
}

/// The valve of hydraulics.md §6 without its stop (the flows here keep it below 7 mm of its
/// 10 mm): m = 0.2 kg, D = 50 mm, p_set = 3 bar, k = A·0.1·p_set/x_max, c = 9.73 N·s/m.
fn section6_valve() -> PoppetValve {
    let d: f64 = 0.05;
    let area = std::f64::consts::PI * d * d / 4.0;
    PoppetValve {
        mass: 0.2,
        stiffness: area * 0.1 * 3e5 / 0.01,
        damping: 9.73,
        set_pressure: 3e5,
        seat_diameter: d,
        discharge_coefficient: 0.7,
        density: 1000.0,
        restitution: 0.8,
        bypass_tolerance: 1e-6,
        shape: SiShape::THESIS,
    }
}

fn spec(valve: PoppetValve, pipe: PipeSpec, flow: f64) -> ChartSpec {
    ChartSpec {
        valve,
        pipe,
        flows: ChartAxis {
            from: flow,
            to: flow,
            n: 1,
        },
        lengths: ChartAxis {
            from: 1.0,
            to: 3.0,
            n: 2,
        },
        rated_flow: flow,
        run: RunOptions::default(),
        hopf: false,
    }
}

/// The worked example (§2) on a 20 mm steel pipe at 0.8 l/s, and the §6 valve on an 80 mm
/// steel pipe at 7.3 l/s (26 % of its rated 28.2 l/s).
fn worked() -> (ChartSpec, FlowCritical) {
    let s = spec(PoppetValve::EXAMPLE, steel(0.02, 1250.0), 8e-4);
    let c = flow_critical(&s, 8e-4);
    (s, c)
}

fn section6() -> (ChartSpec, FlowCritical) {
    let s = spec(section6_valve(), steel(0.08, 1400.0), 7.3e-3);
    let c = flow_critical(&s, 7.3e-3);
    (s, c)
}

/// The worked example's bifurcation is subcritical: just past L_c the valve jumps to a large
/// flutter cycle (amplitude hardly depending on L − L_c), and just below L_c, where the
/// equilibrium is stable, the slammed-shut start keeps oscillating: a bistable point.
#[test]
fn the_worked_example_is_subcritical_with_hysteresis_below_critical() {
    let (s, c) = worked();
    let l_c = c.critical_length.unwrap();
    let hopf = criticality(&s, &c).unwrap();
    for h in &hopf.samples {
        println!(
            "worked example, L_c = {l_c} m: ε = {}: {:?} {:?}, amplitude/lift {}",
            h.offset, h.outcome.class, h.outcome.trend, h.relative_amplitude
        );
    }
    println!("exponent {}", hopf.exponent);
    assert_eq!(hopf.criticality, Criticality::Subcritical, "{hopf:?}");
    // √ growth would make the amplitude at ε = 0.01 a tenth of that at 1; it is most of it.
    assert!(hopf.samples[0].relative_amplitude > 0.3, "{hopf:?}");
    let below = 0.98 * l_c;
    let rest = simulate(&s, 8e-4, below, Start::Equilibrium);
    let chatter = simulate(&s, 8e-4, below, Start::Chatter);
    println!("at {below} m: from rest {rest:?}\nfrom chatter {chatter:?}");
    assert_eq!(rest.class, RegimeClass::Stable);
    assert!(
        matches!(chatter.class, RegimeClass::Flutter | RegimeClass::Chatter),
        "{chatter:?}"
    );
    // The oscillation below L_c is the large cycle, not a remnant of the start.
    assert_eq!(chatter.trend, relief_valve::analysis::chart::Trend::Steady);
    assert!(chatter.amplitude > 0.3 * c.lift);
}

/// The §6 valve's bifurcation is supercritical: the flutter amplitude grows as √(L − L_c)
/// (exponent near ½), and just below L_c the slammed-shut start dies out too: no hysteresis
/// next to L_c. (Further below, at 0.95·L_c, the slammed-shut start finds a large flutter
/// cycle, amplitude above the equilibrium lift: a second, detached branch; see
/// docs/stability-chart.md.)
#[test]
fn the_section6_valve_is_supercritical_without_hysteresis_at_critical() {
    let (s, c) = section6();
    let l_c = c.critical_length.unwrap();
    let hopf = criticality(&s, &c).unwrap();
    for h in &hopf.samples {
        println!(
            "§6 valve, L_c = {l_c} m: ε = {}: {:?} {:?}, amplitude/lift {}",
            h.offset, h.outcome.class, h.outcome.trend, h.relative_amplitude
        );
    }
    println!("exponent {}", hopf.exponent);
    assert_eq!(hopf.criticality, Criticality::Supercritical, "{hopf:?}");
    assert!((hopf.exponent - 0.5).abs() < 0.15, "{}", hopf.exponent);
    for below in [0.995 * l_c, 0.99 * l_c] {
        let chatter = simulate(&s, 7.3e-3, below, Start::Chatter);
        let rest = simulate(&s, 7.3e-3, below, Start::Equilibrium);
        println!(
            "at {below} m: from rest {:?}, from chatter {:?}",
            rest.class, chatter.class
        );
        assert_eq!(rest.class, RegimeClass::Stable);
        assert_eq!(chatter.class, RegimeClass::Stable, "{chatter:?}");
    }
    let far = simulate(&s, 7.3e-3, 0.95 * l_c, Start::Chatter);
    println!("at 0.95 L_c from chatter: {far:?}");
}

/// The lowest length at which the equilibrium start does not end stable, by bisection (to
/// 1e-6 relative) between `lo` (stable) and `hi` (not).
fn rest_boundary(s: &ChartSpec, flow: f64, kick: f64, mut lo: f64, mut hi: f64) -> f64 {
    let stable =
        |l: f64| run_for(s, flow, l, Start::Equilibrium, kick, None).class == RegimeClass::Stable;
    assert!(
        stable(lo) && !stable(hi),
        "bracket [{lo}, {hi}] at kick {kick}"
    );
    while hi - lo > 1e-6 * hi {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// From the equilibrium with a shrinking kick the boundary converges (subcritical worked
/// example: a large kick jumps the unstable cycle below L_c, a small one does not), to L_c up
/// to the simulated circuit's own offset: the communication step (the wave held over a step)
/// damps the mode a little, so the simulation goes unstable some 5e-4 past the linear L_c at
/// 8 steps per delay, and closer with a finer step.
#[test]
fn the_boundary_from_rest_converges_to_critical_as_the_kick_shrinks() {
    let (s, c) = worked();
    let l_c = c.critical_length.unwrap();
    let gap = |s: &ChartSpec, kick: f64| {
        let b = rest_boundary(s, 8e-4, kick, 0.9 * l_c, 1.01 * l_c);
        let gap = (b - l_c) / l_c;
        println!(
            "kick {kick}, {} steps per delay: boundary {b} m, (L_b − L_c)/L_c = {gap:e}",
            s.run.steps_per_delay
        );
        gap
    };
    let gaps: Vec<f64> = [0.5, 0.1, 1e-2, 1e-3].iter().map(|&k| gap(&s, k)).collect();
    assert!(
        gaps[0] < -1e-3,
        "a large kick crosses the unstable cycle: {gaps:?}"
    );
    assert!(
        (gaps[2] - gaps[3]).abs() < 1e-4,
        "converged in the kick: {gaps:?}"
    );
    assert!(gaps[3].abs() < 1e-3, "{gaps:?}");
    let mut finer = s;
    finer.run.steps_per_delay = 32;
    let fine_gap = gap(&finer, 1e-3);
    assert!(
        fine_gap.abs() < 0.5 * gaps[3].abs(),
        "{fine_gap} vs {gaps:?}"
    );
}

/// The same chart on one thread and on two: the same bits.
#[test]
fn the_chart_does_not_depend_on_the_thread_count() {
    let (mut s, _) = worked();
    s.flows = ChartAxis {
        from: 6e-4,
        to: 8e-4,
        n: 2,
    };
    s.lengths = ChartAxis {
        from: 1.5,
        to: 2.5,
        n: 3,
    };
    s.run.cycles = 16.0;
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let c = pool.install(|| chart(&s, false, &|_| ())).unwrap();
        serde_json::to_string(&c).unwrap()
    };
    let one = on(1);
    assert_eq!(one, on(2));
    assert!(one.contains("\"points\""));
}

/// A chart shows the hysteresis as bistable cells just below L_c (worked example).
#[test]
fn the_chart_marks_bistable_cells_below_critical() {
    let (mut s, c) = worked();
    let l_c = c.critical_length.unwrap();
    s.lengths = ChartAxis {
        from: 0.98 * l_c,
        to: 1.04 * l_c,
        n: 4,
    };
    let out = chart(&s, false, &|_| ()).unwrap();
    let regions: Vec<Region> = out.points.iter().map(|p| p.region()).collect();
    println!("lengths {:?}: {regions:?}", s.lengths.values());
    assert_eq!(regions[0], Region::Bistable);
    assert_eq!(regions[3], Region::Flutter);
    let f = &out.flows[0];
    assert_eq!(f.bistable.unwrap()[0], s.lengths.from);
}

/// The 3 % length by hand: the §6 valve (p_set = 3 bar) at its 25 l/s on an 80 mm steel pipe
/// (ε = 45 µm, water ν = 1.004e-6 m²/s): u = Q/(π·0.04²) = 4.97359 m/s,
/// Re = u·d/ν = 396302, Colebrook–White by its fixed point 1/√f = −2·log10(ε/(3.7d) +
/// 2.51/(Re·√f)) gives f = 0.0182483, so Δp/L = f·ρu²/(2d) = 2821.26 Pa/m and
/// L = 0.03·3e5/2821.26 = 3.19007 m.
#[test]
fn the_three_percent_length_by_hand() {
    let s = spec(section6_valve(), steel(0.08, 1400.0), 0.025);
    let (d, eps, nu, q) = (0.08f64, 4.5e-5, 1.004e-6, 0.025);
    let u = q / (std::f64::consts::PI * d * d / 4.0);
    let re = u * d / nu;
    let mut x = 7.0f64;
    for _ in 0..100 {
        x = -2.0 * (eps / (3.7 * d) + 2.51 / re * x).log10();
    }
    let f = 1.0 / (x * x);
    let hand = 0.03 * 3e5 / (f * 1000.0 * u * u / (2.0 * d));
    assert!((hand - 3.19007).abs() < 1e-5, "{hand}");
    let l = three_percent_length(&s, q);
    assert!((l - hand).abs() <= 1e-10 * hand, "{l} vs {hand}");
}

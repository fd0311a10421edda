//! Column separation at the ends of a line (DVCM, hydraulics.md §7): at the TLM relief valve and
//! in a pump-fed volume. The valve end: tank → 20 m line → the example valve, open at a small
//! lift with the line's flow through it and the tank below the set pressure, so the spring shuts
//! it within a few ms; the reflected wave then pulls the valve end below the vapour pressure, a
//! cavity opens there and collapses with a spike above Joukowsky's. The floor holds everywhere,
//! the valve, the line and the plug see one pressure, and the volume (tank's delivery = line +
//! its cavities + the valve's cavity + the vented volume) is kept to 1e-12.

use relief_valve::components::circuit_ends::TlmValve;
use relief_valve::components::si_variables::SiVar;
use relief_valve::fmi::model_interface::FmiModel;
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::cavitation::{ATMOSPHERE, Cavitation};
use relief_valve::hydraulics::circuit::LineCircuit;
use relief_valve::hydraulics::friction::{FrictionModel, FrictionParams};
use relief_valve::hydraulics::line::LineParams;
use relief_valve::hydraulics::moc_line::{MocLine, MocParams};
use relief_valve::hydraulics::pipe::TlmLine;
use relief_valve::hydraulics::tank::Tank;
use relief_valve::hydraulics::volume::{PumpedVolume, VolumeParams};

const P: LineParams = LineParams {
    length: 20.0,
    ..LineParams::DEFAULT
}; // 20 mm water line, a = 1250 m/s: T = 16 ms, Zc = 3.98e9 Pa·s/m³
const TANK: f64 = 1e5;
const Q0: f64 = 6e-5; // Zc·Q0 = 2.39 bar: 1 bar − 2.39 bar is below the floor (−0.99 bar)

fn cavitation(enabled: bool) -> Cavitation {
    Cavitation {
        enabled,
        ..Cavitation::DEFAULT
    }
}

fn floor() -> f64 {
    cavitation(true).vapour_pressure - ATMOSPHERE
}

fn joukowsky() -> f64 {
    P.impedance() * Q0
}

#[derive(Debug)]
struct Outcome {
    lowest: f64,
    lowest_plug: f64,
    first_rise: f64,
    largest_cavity: f64,
    collapsed_at: Option<f64>,
    highest_after_collapse: f64,
    volume_error: f64,
    end_error: f64,
}

/// The valve at the lift that passes Q0 at the tank pressure, on a line carrying Q0.
fn valve_closure(model: FrictionModel, reaches: usize, enabled: bool, t_end: f64) -> Outcome {
    let params = MocParams {
        line: P,
        friction: FrictionParams {
            model,
            ..FrictionParams::DEFAULT
        },
        reaches,
        cavitation: cavitation(enabled),
    };
    let line = MocLine::new(params, TANK, Q0).unwrap();
    let before = line.stored_volume();
    let h = params.reach_time();
    let v = PoppetValve::EXAMPLE;
    let lift = Q0 / (v.flow_coefficient() * TANK.sqrt());
    let [_, c2] = line.wave_variables();
    let mut valve = TlmValve::new(
        &v,
        lift,
        0.0,
        [(SiVar::Wave, c2), (SiVar::Impedance, line.impedance())],
    )
    .unwrap();
    valve
        .fmu
        .set_integer(SiVar::CavitationSwitch, i32::from(enabled))
        .unwrap();
    valve.fmu.initialize(0.0).unwrap();
    let mut c = LineCircuit::new(Tank::new(TANK).unwrap(), line, valve, h).unwrap();
    let mut o = Outcome {
        lowest: f64::INFINITY,
        lowest_plug: f64::INFINITY,
        first_rise: f64::NEG_INFINITY,
        largest_cavity: 0.0,
        collapsed_at: None,
        highest_after_collapse: f64::NEG_INFINITY,
        volume_error: 0.0,
        end_error: 0.0,
    };
    let mut scale = before.abs();
    c.run_until(t_end, |c| {
        let t = c.time();
        let fmu = &c.downstream.fmu;
        let get = |key| fmu.get_real(key).unwrap();
        // What the line was handed (the step mean) and what the plug and the port show now.
        let valve_p = c.ports()[1].pressure;
        let plug_p = get(SiVar::Pressure);
        o.lowest = c
            .line
            .section_pressures()
            .iter()
            .copied()
            .chain([valve_p, plug_p])
            .fold(o.lowest, f64::min);
        o.lowest_plug = o.lowest_plug.min(plug_p);
        if t <= 2.0 * P.delay() {
            o.first_rise = o.first_rise.max(valve_p - TANK);
        }
        let cavity = get(SiVar::CavityVolume);
        o.largest_cavity = o.largest_cavity.max(cavity);
        if o.collapsed_at.is_none() && o.largest_cavity > 0.0 && cavity == 0.0 {
            o.collapsed_at = Some(t);
        }
        if o.collapsed_at.is_some() {
            o.highest_after_collapse = o.highest_after_collapse.max(valve_p - TANK);
        }
        let vented = get(SiVar::VentedVolume);
        let b = c.balance();
        scale = scale
            .max(c.line.cavity_volume())
            .max(cavity)
            .max(vented)
            .max(b.into_port[0].abs());
        let kept = before + b.into_port[0] + b.into_port[1];
        o.volume_error = o.volume_error.max((b.line_stored - kept).abs() / scale);
        // The valve end: what it let into the line is its cavity less what it vented.
        let end = c.delivered()[1] - (cavity - vented);
        o.end_error = o.end_error.max(end.abs() / scale);
    })
    .unwrap();
    o
}

#[test]
fn a_valve_closure_cavitates_at_the_valve_keeps_floor_and_volume_and_collapses_with_a_spike() {
    let (floor, joukowsky) = (floor(), joukowsky());
    for model in [FrictionModel::None, FrictionModel::Steady] {
        for reaches in [8, 16, 32, 64] {
            let o = valve_closure(model, reaches, true, 0.25);
            println!(
                "{model:?} N = {reaches}: lowest {:.1} Pa (floor {floor:.1}; plug {:.1}), first \
                 rise {:.0} Pa (Zc·Q0 {joukowsky:.0}), largest valve cavity {:.3e} m³, collapse \
                 at {:?} s, highest after it {:.0} Pa ({:.2}× Joukowsky), volume error {:.1e}, \
                 end {:.1e}",
                o.lowest,
                o.lowest_plug,
                o.first_rise,
                o.largest_cavity,
                o.collapsed_at,
                o.highest_after_collapse,
                o.highest_after_collapse / joukowsky,
                o.volume_error,
                o.end_error
            );
            assert!(o.lowest >= floor, "below the floor: {}", o.lowest);
            assert!(o.volume_error <= 1e-12, "volume {:e}", o.volume_error);
            assert!(o.end_error <= 1e-12, "valve end {:e}", o.end_error);
            // The valve shuts within a few ms, far less than 2L/a: nearly all of Joukowsky.
            assert!(
                o.first_rise > 0.9 * joukowsky && o.first_rise <= 1.001 * joukowsky,
                "first rise {}",
                o.first_rise
            );
            assert!(o.largest_cavity > 0.0 && o.collapsed_at.is_some(), "{o:?}");
            assert!(o.highest_after_collapse > joukowsky, "{o:?}");
        }
    }
}

/// The floor switched off: today's valve, the line pulled to 1 bar − Zc·Q0 and below the floor,
/// and no cavity ever reported.
#[test]
fn switched_off_the_valve_end_falls_through_the_floor() {
    let o = valve_closure(FrictionModel::None, 8, false, 0.1);
    println!("{o:?}");
    assert!(o.lowest < floor() - 0.3e5, "{}", o.lowest);
    assert_eq!(o.largest_cavity, 0.0);
    // The plug feels max(p, 0) there, as before the floor existed.
    assert!(o.lowest_plug >= 0.0);
    assert!(o.volume_error <= 1e-12 && o.end_error <= 1e-12, "{o:?}");
}

/// A vapour pressure at or above the outlet's is refused by the valve FMU, naming both.
#[test]
fn the_valve_refuses_a_vapour_pressure_above_the_outlet() {
    let v = PoppetValve::EXAMPLE;
    let mut valve = TlmValve::new(&v, 0.0, 0.0, [(SiVar::Wave, 0.0), (SiVar::Impedance, 1e9)])
        .unwrap()
        .fmu;
    let err = valve.set_real(SiVar::VapourPressure, 2e5).unwrap_err().0;
    assert!(
        err.contains("vapour_pressure") && err.contains("outlet_pressure") && err.contains("Pa"),
        "{err}"
    );
    assert_eq!(valve.get_real(SiVar::VapourPressure).unwrap(), 2339.2);
    let err = valve.set_integer(SiVar::CavitationSwitch, 2).unwrap_err().0;
    assert!(err.contains("cavitation"), "{err}");
}

/// Pump-fed volume → line → tank carrying Q0; the pump stops at once: the moving column pulls
/// the volume down to the floor, a cavity opens in it and closes again. Floor and volume kept.
#[test]
fn a_pump_stop_cavitates_in_the_volume_and_keeps_the_balance() {
    let params = MocParams {
        line: P,
        friction: FrictionParams::DEFAULT,
        reaches: 8,
        cavitation: cavitation(true),
    };
    // Steady: p_volume = p_tank = 1 bar, no friction, flow Q0.
    let line = MocLine::new(params, TANK, Q0).unwrap();
    let before = line.stored_volume();
    let volume =
        PumpedVolume::with_cavitation(VolumeParams::DEFAULT, TANK, Q0, cavitation(true)).unwrap();
    let stored0 = volume.stored_volume();
    let mut c =
        LineCircuit::new(volume, line, Tank::new(TANK).unwrap(), params.reach_time()).unwrap();
    c.upstream.set_pump_flow(0.0).unwrap();
    let (mut lowest, mut largest, mut closed, mut error) = (f64::INFINITY, 0.0f64, false, 0.0f64);
    let mut scale = before;
    c.run_until(0.3, |c| {
        let v = &c.upstream;
        lowest = lowest.min(v.pressure()).min(c.ports()[0].pressure);
        largest = largest.max(v.cavity());
        closed |= largest > 0.0 && v.cavity() == 0.0;
        // The volume: what the pump gave less what it let into the line is what it stored.
        let kept = v.pumped() - c.delivered()[0] - (v.stored_volume() - stored0);
        let b = c.balance();
        scale = scale.max(largest).max(v.let_out().abs());
        let line = before + b.into_port[0] + b.into_port[1] - b.line_stored;
        error = error.max(kept.abs() / scale).max(line.abs() / scale);
    })
    .unwrap();
    println!(
        "pump stop: lowest {lowest:.1} Pa (floor {:.1}), largest cavity {largest:.3e} m³, \
         closed {closed}, volume error {error:.1e}",
        floor()
    );
    assert!(lowest >= floor(), "{lowest}");
    assert!(largest > 0.0 && closed);
    assert!(error <= 1e-12, "{error:e}");
}

//! The hydraulic circuits, each described once as a [`System`]: `fmu-build` writes their SSP
//! files from these descriptions and `valve circuit` runs them natively
//! ([`super::system_run::NativeRun`]).
//!
//! - [`quarter_wave`]: tank → lossless line → TLM valve (the quarter-wave instability);
//! - [`quarter_wave_real_pipe`]: the same with a real pipe (method of characteristics, unsteady
//!   friction, reaches, column separation);
//! - [`water_hammer`]: tank → line → prescribed flow closing (the classic water hammer);
//! - [`thesis_split`]: pump → volume → pressure-driven valve (the thesis model in two FMUs);
//! - [`volume_line_tank`]: pump → volume → line → tank (the line's own oscillation).

use crate::hydraulics::friction::FrictionModel;
use crate::hydraulics::line::LineParams;
use crate::hydraulics::stability::{LineImpedance, LinearValve, QuarterWave as Linearisation};
use crate::hydraulics::{PoppetValve, Scales, VolumeValve};

use super::system::{Link, Part, System, SystemError};

/// What a valve reports of its events besides the system's signals: the counters and the time
/// of the last event of each kind (the engines' event times are compared on these). Not its
/// `mode`: libcosim 0.0.6's SSP loader aborts on an `ssc:Enumeration` connector ("Don't know
/// how to handle Enumeration type!").
pub const VALVE_EVENTS: [&str; 6] = [
    "impact_count",
    "bypass_count",
    "release_count",
    "last_impact_time",
    "last_bypass_time",
    "last_release_time",
];

/// The connectors of a valve: its signals, then [`VALVE_EVENTS`].
fn valve_connectors(signals: &[&'static str]) -> Vec<&'static str> {
    signals.iter().copied().chain(VALVE_EVENTS).collect()
}

/// The connections between a line's ports and the TLM ends (c, zc in; p, q out) at them.
fn line_links(line: &'static str, ends: [&'static str; 2]) -> Vec<Link> {
    let mut links = Vec::new();
    for (i, end) in ends.iter().enumerate() {
        let (p, q, c) = [("p1", "q1", "c1"), ("p2", "q2", "c2")][i];
        links.push(Link::new((end, "p"), (line, p)));
        links.push(Link::new((end, "q"), (line, q)));
        links.push(Link::new((line, c), (end, "c")));
        links.push(Link::new((line, "zc"), (end, "zc")));
    }
    links
}

/// The TLM valve at port 2 of a line: its ports are named after the valve, its flow leaves the
/// line, and it reports step means (exact, from the integrated flow), so the exchange
/// conserves volume.
fn valve_links(line: &'static str, valve: &'static str) -> Vec<Link> {
    vec![
        Link::new((line, "c2"), (valve, "wave")),
        Link::new((line, "zc"), (valve, "impedance")),
        Link::new((valve, "mean_pressure"), (line, "p2")),
        Link::new((valve, "mean_flow"), (line, "q2")).scaled(-1.0),
    ]
}

const TANK_CONNECTORS: [&str; 5] = ["c", "zc", "p", "q", "delivered"];
const LINE_CONNECTORS: [&str; 8] = ["p1", "q1", "p2", "q2", "c1", "c2", "zc", "stored_volume"];
const TLM_VALVE_SIGNALS: [&str; 6] = [
    "wave",
    "impedance",
    "mean_pressure",
    "mean_flow",
    "vented_volume",
    "lift",
];

/// pump → volume → line → tank: the line between two TLM ends without a valve.
pub fn volume_line_tank() -> System {
    const TANK: f64 = 2e5;
    let line = LineParams::DEFAULT;
    System {
        name: "VolumeLineTank",
        description: "pump-fed volume, lossless line, tank: the line's own oscillation",
        parts: vec![
            Part::new(
                "volume",
                "PumpedVolumeTlm",
                &["c", "zc", "p", "q", "pressure"],
            )
            .real("initial_pressure", TANK)
            .real("pump_flow", 3e-4),
            Part::new("line", "TlmLine", &LINE_CONNECTORS)
                .real("length", line.length)
                .real("initial_pressure", TANK),
            Part::new("tank", "Tank", &["c", "zc", "p", "q"]).real("p_tank", TANK),
        ],
        links: line_links("line", ["volume", "tank"]),
        step: line.delay() / 8.0,
        stop: 1.0,
    }
}

/// The tank pressure of the quarter-wave circuit: 20 % over the valve's set pressure.
pub const QUARTER_WAVE_TANK: f64 = 6e5;
/// Its line length: 2.25 m is 1.2·L_c for the valve of hydraulics.md §2 on the default line
/// (L_c = 1.8747 m), and its delay 1.8 ms divides into 16 steps of a whole number of
/// nanoseconds (libcosim's clock).
pub const QUARTER_WAVE_LENGTH: f64 = 2.25;
pub const QUARTER_WAVE_STEPS_PER_DELAY: f64 = 16.0;

/// A quarter-wave circuit: tank → line (`LineParams::DEFAULT` but for its length) → TLM valve
/// (the valve of hydraulics.md §2, the FMU's defaults), at a tank pressure, with a
/// communication step of T/`steps_per_delay`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterWaveCase {
    pub length: f64,
    pub tank_pressure: f64,
    pub steps_per_delay: f64,
    /// `None`: from rest (the valve shut, the line at the tank pressure), what a system file
    /// can describe. `Some(kick)`: at the open equilibrium with the lift disturbed by the
    /// relative `kick` (the valve's start lift: a native run only).
    pub kick: Option<f64>,
}

impl QuarterWaveCase {
    /// What QuarterWave.ssp describes.
    pub const FILE: QuarterWaveCase = QuarterWaveCase {
        length: QUARTER_WAVE_LENGTH,
        tank_pressure: QUARTER_WAVE_TANK,
        steps_per_delay: QUARTER_WAVE_STEPS_PER_DELAY,
        kick: None,
    };

    pub fn line(&self) -> LineParams {
        LineParams {
            length: self.length,
            ..LineParams::DEFAULT
        }
    }

    /// The circuit linearised about the valve's open equilibrium (refused where the valve
    /// would stay shut).
    pub fn linearisation(&self) -> Result<Linearisation, SystemError> {
        let line = self.line();
        Linearisation::new(
            LinearValve::from(&PoppetValve::EXAMPLE),
            LineImpedance {
                impedance: line.impedance(),
                wave_speed: line.wave_speed,
            },
            self.tank_pressure,
        )
        .map_err(|e| SystemError(e.to_string()))
    }
}

/// The quarter-wave circuit of `case` (see [`QuarterWaveCase`]). The line's `port2_sampling`
/// stays at its default `mean` (the valve reports step means).
pub fn quarter_wave(case: &QuarterWaveCase) -> Result<System, SystemError> {
    let linear = case.linearisation()?;
    if !(case.steps_per_delay.is_finite() && case.steps_per_delay > 0.0) {
        return Err(SystemError(format!(
            "steps per delay {} is not positive",
            case.steps_per_delay
        )));
    }
    let line = case.line();
    let mut line_part = Part::new("line", "TlmLine", &LINE_CONNECTORS)
        .real("length", line.length)
        .real("initial_pressure", case.tank_pressure);
    let mut valve = Part::new(
        "valve",
        "ReliefValveTLM",
        &valve_connectors(&TLM_VALVE_SIGNALS),
    );
    if let Some(kick) = case.kick {
        let eq = linear.equilibrium;
        line_part = line_part.real("initial_flow", eq.flow);
        valve = valve.start("lift", eq.lift * (1.0 + kick));
    }
    let mut links = line_links("line", ["tank", "valve"]);
    links.retain(|l| l.from.0 != "valve" && l.to.0 != "valve");
    links.extend(valve_links("line", "valve"));
    Ok(System {
        name: "QuarterWave",
        description: "tank, lossless line, TLM relief valve: the quarter-wave instability",
        parts: vec![
            Part::new("tank", "Tank", &TANK_CONNECTORS).real("p_tank", case.tank_pressure),
            line_part,
            valve,
        ],
        links,
        step: line.delay() / case.steps_per_delay,
        // 0.3 s rounded to whole delays (167: 0.3006 s), so the stop is a whole number of steps.
        stop: (0.3 / line.delay()).round() * line.delay(),
    })
}

/// The real pipe of [`quarter_wave_real_pipe`]: frequency-dependent friction on a line of 16
/// reaches (the reach time is the communication step T/16), with column separation.
pub const REAL_PIPE_REACHES: i32 = 16;

/// The quarter-wave circuit from rest with a real pipe: the line of QuarterWave.ssp (2.25 m of
/// 20 mm water pipe at 6 bar) by the method of characteristics with `friction`
/// (steady or unsteady; the FMU's water viscosity and drawn-steel roughness), 16 reaches
/// and cavitation on (the floor at 20 °C water's vapour pressure, outlet at one atmosphere).
pub fn quarter_wave_real_pipe(friction: FrictionModel) -> Result<System, SystemError> {
    let item = match friction {
        FrictionModel::Steady => "steady",
        FrictionModel::Unsteady => "unsteady",
        FrictionModel::None => {
            return Err(SystemError(
                "a real pipe has friction: steady or unsteady".into(),
            ));
        }
    };
    let mut system = quarter_wave(&QuarterWaveCase {
        steps_per_delay: f64::from(REAL_PIPE_REACHES),
        ..QuarterWaveCase::FILE
    })?;
    system.name = "QuarterWaveRealPipe";
    system.description = "tank, line with friction, reaches and column separation (method of characteristics), TLM relief valve";
    for part in system.parts.iter_mut().filter(|p| p.name == "line") {
        part.connectors.push("cavity_volume");
        *part = part
            .clone()
            .item("friction_model", item)
            .integer("reaches", REAL_PIPE_REACHES)
            .item("cavitation", "on");
    }
    Ok(system)
}

/// The classic water hammer: a reservoir at constant pressure, a horizontal pipe, and a valve
/// at its end that closes (a prescribed flow falling linearly to 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaterHammerCase {
    pub friction: FrictionModel,
    pub reaches: i32,
    /// The closure's start and duration (s; 0: at once).
    pub closure_start: f64,
    pub closure_duration: f64,
}

/// The pipe of the water hammer: 20 m of 20 mm water pipe, a = 1250 m/s (delay T = 16 ms).
pub const WATER_HAMMER_LINE: LineParams = LineParams {
    length: 20.0,
    ..LineParams::DEFAULT
};
/// The reservoir pressure (Pa, gauge).
pub const WATER_HAMMER_TANK: f64 = 3e5;
/// The flow velocity before the closure (m/s): Re ≈ 6000, Joukowsky's rise ρ·a·u = 3.75 bar,
/// so the first low pressure, 3 − 3.75 = −0.75 bar gauge, stays above the vapour floor.
pub const WATER_HAMMER_VELOCITY: f64 = 0.3;

impl WaterHammerCase {
    /// What WaterHammer.ssp describes: steady friction on 16 reaches (Δt = 1 ms, the step), the
    /// valve closing over 4 ms (a quarter of T: a rapid closure) from t = 10 ms.
    pub const FILE: WaterHammerCase = WaterHammerCase {
        friction: FrictionModel::Steady,
        reaches: 16,
        closure_start: 0.01,
        closure_duration: 0.004,
    };

    /// The flow before the closure (m³/s).
    pub fn flow() -> f64 {
        WATER_HAMMER_VELOCITY * WATER_HAMMER_LINE.area()
    }
}

/// The communication steps per delay of the water hammer: T/16 = 1 ms.
pub const WATER_HAMMER_STEPS_PER_DELAY: f64 = 16.0;

/// The water hammer of `case`: the line starts in the steady state of the flow, the
/// communication step is T/16 (the reaches must divide 16, so that the reach time is a whole
/// number of steps), the run 0.5 s (about 8 periods 4L/a).
pub fn water_hammer(case: &WaterHammerCase) -> Result<System, SystemError> {
    let line = WATER_HAMMER_LINE;
    let friction = match case.friction {
        FrictionModel::None => "none",
        FrictionModel::Steady => "steady",
        FrictionModel::Unsteady => "unsteady",
    };
    if case.reaches < 1 {
        return Err(SystemError(format!(
            "reaches {} is not a whole number >= 1",
            case.reaches
        )));
    }
    let flow = WaterHammerCase::flow();
    // The prescribed flow's ports are a TLM end's (its q is the flow into the line).
    let links = line_links("line", ["tank", "valve"]);
    Ok(System {
        name: "WaterHammer",
        description: "reservoir, pipe with friction, valve closing (prescribed flow): the classic water hammer",
        parts: vec![
            Part::new("tank", "Tank", &TANK_CONNECTORS).real("p_tank", WATER_HAMMER_TANK),
            Part::new(
                "line",
                "TlmLine",
                &[
                    "p1",
                    "q1",
                    "p2",
                    "q2",
                    "c1",
                    "c2",
                    "zc",
                    "stored_volume",
                    "cavity_volume",
                ],
            )
            .real("length", line.length)
            .real("initial_pressure", WATER_HAMMER_TANK)
            .real("initial_flow", flow)
            .item("friction_model", friction)
            .integer("reaches", case.reaches),
            Part::new(
                "valve",
                "PrescribedFlow",
                &["c", "zc", "p", "q", "cavity_volume", "drawn"],
            )
            .item("schedule", "closure")
            .real("initial_flow", flow)
            .real("start_time", case.closure_start)
            .real("duration", case.closure_duration),
        ],
        links,
        step: line.delay() / WATER_HAMMER_STEPS_PER_DELAY,
        stop: 0.5,
    })
}

/// The thesis's pump flow q = 0.01, in SI (m³/s) for the valve of hydraulics.md §2.
pub fn thesis_pump_flow() -> f64 {
    0.01 * Scales::of(&VolumeValve::EXAMPLE.valve).q_ref
}

/// The communication step of the split thesis system (s): about t_ref/220.
pub const THESIS_SPLIT_STEP: f64 = 1e-5;

/// pump → volume → pressure-driven valve (back pressure 0), the thesis model split into two
/// FMUs (`VolumeValve::EXAMPLE`, [`thesis_pump_flow`]), from the release state: the valve
/// shut, the volume at the set pressure; communication step `step`.
pub fn thesis_split(step: f64) -> System {
    let vv = VolumeValve::EXAMPLE;
    System {
        name: "ThesisSplit",
        description: "pump-fed volume and pressure-driven relief valve: the thesis model in two FMUs",
        parts: vec![
            Part::new("volume", "PumpedVolume", &["outflow", "p"])
                .real("volume", vv.volume)
                .real("bulk_modulus", vv.bulk_modulus)
                .real("initial_pressure", vv.valve.set_pressure)
                .real("pump_flow", thesis_pump_flow()),
            Part::new(
                "valve",
                "ReliefValvePressure",
                &valve_connectors(&["inlet_pressure", "valve_flow", "lift"]),
            )
            .real("back_pressure", 0.0),
        ],
        links: vec![
            Link::new(("volume", "p"), ("valve", "inlet_pressure")),
            Link::new(("valve", "valve_flow"), ("volume", "outflow")),
        ],
        step,
        stop: 0.1,
    }
}

/// Every system that `fmu-build` writes, as (file name, system).
pub fn all() -> Result<Vec<(String, System)>, SystemError> {
    let systems = vec![
        volume_line_tank(),
        quarter_wave(&QuarterWaveCase::FILE)?,
        thesis_split(THESIS_SPLIT_STEP),
        water_hammer(&WaterHammerCase::FILE)?,
        quarter_wave_real_pipe(FrictionModel::Unsteady)?,
    ];
    Ok(systems
        .into_iter()
        .map(|s| (format!("{}.ssp", s.name), s))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::components::relief_valve_port::{PortFmu, Tlm};
    use crate::components::si_variables::SiVar;
    use crate::fmi::model_interface::{FmiModel, Kind};

    #[test]
    fn every_system_holds_against_its_fmus_tables() {
        for (file, system) in all().unwrap() {
            system.check().unwrap_or_else(|e| panic!("{file}: {e}"));
        }
        let kicked = quarter_wave(&QuarterWaveCase {
            kick: Some(1e-4),
            ..QuarterWaveCase::FILE
        })
        .unwrap();
        kicked.check().unwrap();
    }

    #[test]
    fn the_valve_fmu_s_defaults_are_the_valve_the_linearisation_takes() {
        // The quarter-wave systems leave the valve at its FMU's defaults.
        let fmu = PortFmu::<Tlm>::new(Kind::CoSimulation);
        let v = PoppetValve::EXAMPLE;
        for (key, value) in [
            (SiVar::Mass, v.mass),
            (SiVar::Stiffness, v.stiffness),
            (SiVar::Damping, v.damping),
            (SiVar::SetPressure, v.set_pressure),
            (SiVar::SeatDiameter, v.seat_diameter),
            (SiVar::DischargeCoefficient, v.discharge_coefficient),
            (SiVar::Density, v.density),
            (SiVar::Restitution, v.restitution),
        ] {
            assert_eq!(fmu.get_real(key).unwrap(), value, "{key:?}");
        }
    }
}

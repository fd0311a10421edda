//! The pipe file (src/hydraulics/pipe_file.rs): the example parses to the pipe it describes,
//! Korteweg's wave speed against an independent evaluation, and every bad value refused with
//! its key, value and unit.

mod support;

use relief_valve::hydraulics::cavitation::{ATMOSPHERE, WATER_VAPOUR_PRESSURE_20C};
use relief_valve::hydraulics::friction::FrictionModel;
use relief_valve::hydraulics::pipe_file::{CavitationModel, PipeError, PipeSpec, korteweg};
use relief_valve::hydraulics::pipe_impedance::LineModel;
use relief_valve::hydraulics::valve_file::SiFile;

const EXAMPLE: &str = include_str!("../examples/pipe-steel-20mm.toml");

fn example() -> PipeSpec {
    toml::from_str(EXAMPLE).unwrap()
}

/// The example with the line `key = ...` replaced by `line` (or removed when empty).
fn edited(key: &str, line: &str) -> String {
    let mut out = String::new();
    let mut found = false;
    for l in EXAMPLE.lines() {
        if l.split('=').next().is_some_and(|k| k.trim() == key) {
            found = true;
            out.push_str(line);
        } else {
            out.push_str(l);
        }
        out.push('\n');
    }
    if !found {
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn refusal(text: &str) -> String {
    let spec: PipeSpec = toml::from_str(text).unwrap();
    spec.validate().unwrap_err().to_string()
}

#[test]
fn the_example_is_the_steel_pipe_it_describes() {
    let p = example();
    p.validate().unwrap();
    assert_eq!(p.length, 1.8);
    assert_eq!(p.inner_diameter, 0.02);
    assert_eq!(p.friction, FrictionModel::Steady);
    assert_eq!(p.reaches, 16);
    assert_eq!(p.cavitation, CavitationModel::None);
    assert_eq!(p.vapour_pressure, WATER_VAPOUR_PRESSURE_20C);
    assert_eq!(p.outlet_pressure, ATMOSPHERE);
    // sqrt(2.2e9/1000/(1 + 2.2e9*0.02/(2.1e11*0.002))), evaluated separately in Python.
    let a = 1411.1623968717518;
    assert!((p.wave_speed() - a).abs() < 1e-12 * a, "{}", p.wave_speed());
    let moc = p.moc_params();
    assert_eq!(moc.line.wave_speed, p.wave_speed());
    assert_eq!(moc.line.density, 1000.0);
    assert_eq!(moc.friction.roughness, 1.5e-6);
    assert_eq!(moc.reaches, 16);
    assert!(!moc.cavitation.enabled);
    assert_eq!(
        p.pipe_friction(true).map(|f| f.model),
        Some(LineModel::Steady)
    );
    assert_eq!(p.with_length(3.0).line_params().length, 3.0);
    assert!(p.with_length(3.0).line_params().wave_speed == p.wave_speed());
}

#[test]
fn korteweg_tends_to_the_liquid_alone_in_a_rigid_pipe() {
    let a = korteweg(2.2e9, 1000.0, 0.02, 1e30, 0.002);
    assert!((a - (2.2e6f64).sqrt()).abs() < 1e-9 * a);
    // A softer wall slows the wave.
    assert!(korteweg(2.2e9, 1000.0, 0.02, 3e9, 0.002) < 0.5 * a);
}

#[test]
fn a_given_wave_speed_is_taken_as_given() {
    let text = edited("young_modulus", "wave_speed = 1250.0");
    let text = text.replace("wall_thickness = 0.002", "");
    let p: PipeSpec = toml::from_str(&text).unwrap();
    p.validate().unwrap();
    assert_eq!(p.wave_speed(), 1250.0);
}

#[test]
fn every_bad_value_is_refused_naming_key_value_and_unit() {
    let cases: &[(&str, &str, &str)] = &[
        ("length", "length = 0.0", "length = 0 m"),
        ("length", "length = -1.0", "length = -1 m"),
        (
            "inner_diameter",
            "inner_diameter = 0.0",
            "inner_diameter = 0 m",
        ),
        ("density", "density = -1000.0", "density = -1000 kg/m3"),
        ("bulk_modulus", "bulk_modulus = 0.0", "bulk_modulus = 0 Pa"),
        ("viscosity", "viscosity = 0.0", "viscosity = 0 m2/s"),
        ("viscosity", "viscosity = nan", "viscosity = NaN m2/s"),
        ("roughness", "roughness = 0.01", "roughness = 0.01 m"),
        ("roughness", "roughness = -1e-6", "roughness = -0.000001 m"),
        ("reaches", "reaches = 0", "reaches = 0 1"),
        ("reaches", "reaches = 100001", "reaches = 100001 1"),
        (
            "young_modulus",
            "young_modulus = 0.0",
            "young_modulus = 0 Pa",
        ),
        (
            "wall_thickness",
            "wall_thickness = -0.002",
            "wall_thickness = -0.002 m",
        ),
        (
            "vapour_pressure",
            "vapour_pressure = 2e5",
            "vapour_pressure = 200000 Pa",
        ),
        (
            "outlet_pressure",
            "outlet_pressure = 0.0",
            "outlet_pressure = 0 Pa",
        ),
    ];
    for (key, line, expected) in cases {
        let message = refusal(&edited(key, line));
        assert!(message.contains(expected), "{line}: {message}");
    }
    // The outlet below the vapour pressure is refused as the vapour pressure above it.
    let message = refusal(&edited("outlet_pressure", "outlet_pressure = 1000.0"));
    assert!(
        message.contains("vapour_pressure = 2339.2 Pa") && message.contains("outlet_pressure"),
        "{message}"
    );
}

#[test]
fn the_wave_speed_must_be_given_once() {
    let both = edited("wave_speed", "wave_speed = 1250.0");
    assert!(matches!(
        toml::from_str::<PipeSpec>(&both).unwrap().validate(),
        Err(PipeError::WaveSpeedTwice { .. })
    ));
    let neither = edited("young_modulus", "").replace("wall_thickness = 0.002", "");
    assert_eq!(
        toml::from_str::<PipeSpec>(&neither).unwrap().validate(),
        Err(PipeError::NoWaveSpeed)
    );
    let half = edited("wall_thickness", "");
    let message = refusal(&half);
    assert!(message.contains("wall_thickness"), "{message}");
}

#[test]
fn unknown_and_missing_keys_are_refused_by_the_parser() {
    let unknown = edited("lenght", "lenght = 2.0");
    let e = toml::from_str::<PipeSpec>(&unknown)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lenght"), "{e}");
    let missing = edited("friction", "");
    let e = toml::from_str::<PipeSpec>(&missing)
        .unwrap_err()
        .to_string();
    assert!(e.contains("friction"), "{e}");
    let bad_choice = edited("friction", "friction = \"turbulent\"");
    let e = toml::from_str::<PipeSpec>(&bad_choice)
        .unwrap_err()
        .to_string();
    assert!(e.contains("turbulent"), "{e}");
}

#[test]
fn the_steps_per_delay_must_be_a_multiple_of_the_reaches() {
    let p = example();
    for ok in [16.0, 32.0, 48.0] {
        p.check_steps_per_delay(ok).unwrap();
    }
    for bad in [8.0, 20.0, 16.5, 0.0, -16.0, f64::NAN] {
        let e = p.check_steps_per_delay(bad).unwrap_err().to_string();
        assert!(e.contains("reaches = 16"), "{bad}: {e}");
    }
    let one = PipeSpec { reaches: 1, ..p };
    one.check_steps_per_delay(2.0).unwrap();
    assert!(one.check_steps_per_delay(1.0).is_err());
    assert!(one.check_steps_per_delay(2.5).is_err());
}

#[test]
fn files_are_read_by_name_and_their_errors_name_the_file() {
    let dir = support::scratch("pipe_file", "read");
    let good = dir.join("pipe.toml");
    std::fs::write(&good, EXAMPLE).unwrap();
    assert_eq!(PipeSpec::read(&good).unwrap(), example());
    let json = dir.join("pipe.json");
    std::fs::write(&json, serde_json::to_string(&example()).unwrap()).unwrap();
    assert_eq!(PipeSpec::read(&json).unwrap(), example());
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, edited("length", "length = 0.0")).unwrap();
    let e = PipeSpec::read(&bad).unwrap_err().to_string();
    assert!(e.contains("bad.toml") && e.contains("length = 0 m"), "{e}");
    let e = PipeSpec::read(&dir.join("absent.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cannot read") && e.contains("absent.toml"),
        "{e}"
    );
    // The valve file is read by the same reader.
    let valve = dir.join("valve.toml");
    std::fs::write(&valve, include_str!("../examples/valve-si.toml")).unwrap();
    let (vv, _) = SiFile::read(&valve).unwrap().volume_valve().unwrap();
    assert_eq!(vv.valve.set_pressure, 5e5);
}

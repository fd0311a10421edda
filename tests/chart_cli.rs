//! `valve chart` against `valve circuit --stability` (L_c at the same flow), and its refusals
//! of bad input before any simulation, with nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

use relief_valve::analysis::chart::linear::flow_critical;
use relief_valve::analysis::chart::{ChartAxis, ChartSpec, RunOptions};
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::friction::{FrictionModel, FrictionParams};
use relief_valve::hydraulics::line::LineParams;
use relief_valve::hydraulics::pipe_file::{CavitationModel, PipeSpec};

/// `valve circuit`'s own pipe (LineParams::DEFAULT and FrictionParams::DEFAULT's wall) with
/// the friction model `friction`.
fn circuit_pipe(friction: FrictionModel) -> PipeSpec {
    let line = LineParams::DEFAULT;
    PipeSpec {
        length: 1.0,
        inner_diameter: line.diameter,
        density: line.density,
        bulk_modulus: 2.2e9,
        viscosity: FrictionParams::DEFAULT.viscosity,
        roughness: FrictionParams::DEFAULT.roughness,
        friction,
        reaches: 1,
        cavitation: CavitationModel::None,
        vapour_pressure: 2339.2,
        outlet_pressure: 101_325.0,
        wave_speed: Some(line.wave_speed),
        young_modulus: None,
        wall_thickness: None,
    }
}

fn spec(pipe: PipeSpec) -> ChartSpec {
    ChartSpec {
        valve: PoppetValve::EXAMPLE,
        pipe,
        flows: ChartAxis {
            from: 3e-4,
            to: 8e-4,
            n: 2,
        },
        lengths: ChartAxis {
            from: 1.0,
            to: 3.0,
            n: 2,
        },
        rated_flow: 8e-4,
        run: RunOptions::default(),
        hopf: false,
    }
}

fn valve(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_valve"))
        .args(args)
        .output()
        .expect("valve runs")
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{out:?}");
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The chart's L_c(Q) and frequency equal `valve circuit --stability` at the tank pressure
/// that gives the flow Q at L_c, lossless and with steady friction, to 1e-9 relative.
#[test]
fn critical_length_equals_valve_circuit_stability() {
    for (friction, key) in [
        (FrictionModel::None, None),
        (FrictionModel::Steady, Some("with_friction")),
    ] {
        let spec = spec(circuit_pipe(friction));
        for flow in [3e-4, 5.983129695652257e-4, 8e-4] {
            let c = flow_critical(&spec, flow);
            let (length, frequency, tank) = (
                c.critical_length.unwrap(),
                c.critical_frequency.unwrap(),
                c.tank_pressure_at_critical.unwrap(),
            );
            let out = valve(&[
                "circuit",
                "--stability",
                "--tank-pressure",
                &format!("{tank}"),
                "--friction",
                if key.is_some() { "steady" } else { "none" },
            ]);
            let report = json(&out);
            let r = key.map_or(&report, |k| &report[k]);
            let l_circuit = r["critical_length_m"].as_f64().unwrap();
            let f_circuit = r["critical_frequency_hz"].as_f64().unwrap();
            println!(
                "{friction:?} Q = {flow:e} m³/s: chart L_c = {length} m, {frequency} Hz; \
                 circuit {l_circuit} m, {f_circuit} Hz (tank {tank} Pa)"
            );
            assert!(
                relative(length, l_circuit) <= 1e-9,
                "{length} vs {l_circuit}"
            );
            assert!(
                relative(frequency, f_circuit) <= 1e-9,
                "{frequency} vs {f_circuit}"
            );
        }
    }
    // The lossless worked example at 6 bar: the L_c the circuit has always printed.
    let c = flow_critical(
        &spec(circuit_pipe(FrictionModel::None)),
        5.983129695652257e-4,
    );
    assert!(relative(c.critical_length.unwrap(), 1.8747002159115085) <= 1e-9);
}

fn write_files(dir: &Path) -> (PathBuf, PathBuf) {
    let valve = dir.join("valve.toml");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/examples/valve-si.toml"),
        &valve,
    )
    .unwrap();
    let pipe = dir.join("pipe.toml");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/examples/pipe-steel-20mm.toml"),
        &pipe,
    )
    .unwrap();
    (valve, pipe)
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chart-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The CLI's curves file carries the library's L_c (a tiny chart, short runs).
#[test]
fn the_curves_file_carries_the_critical_length() {
    let dir = temp_dir("curves");
    let (valve_file, pipe_file) = write_files(&dir);
    let curves = dir.join("curves.csv");
    let out = valve(&[
        "chart",
        "--params",
        valve_file.to_str().unwrap(),
        "--pipe",
        pipe_file.to_str().unwrap(),
        "--flows",
        "4e-4..8e-4",
        "--lengths",
        "1..2",
        "--nflow",
        "2",
        "--nlength",
        "2",
        "--cycles",
        "8",
        "--no-hopf",
        "--output",
        dir.join("chart.csv").to_str().unwrap(),
        "--curves",
        curves.to_str().unwrap(),
    ]);
    let summary = json(&out);
    assert_eq!(summary["points"], 4);
    let pipe = PipeSpec::read(&pipe_file).unwrap();
    let text = std::fs::read_to_string(&curves).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2);
    for (row, flow) in rows.iter().zip([4e-4, 8e-4]) {
        let expected = flow_critical(&ChartSpec { pipe, ..spec(pipe) }, flow)
            .critical_length
            .unwrap();
        let written: f64 = row[3].parse().unwrap();
        assert_eq!(written, expected, "{row:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad input is refused with a message naming what is wrong, and nothing is written.
#[test]
fn bad_input_is_refused_before_any_simulation() {
    let dir = temp_dir("bad");
    let (valve_file, pipe_file) = write_files(&dir);
    let outputs = ["chart.csv", "curves.csv", "chart.svg", "chart.json"].map(|f| dir.join(f));
    let base = |flows: &str, lengths: &str, extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = [
            "chart",
            "--params",
            valve_file.to_str().unwrap(),
            "--pipe",
            pipe_file.to_str().unwrap(),
            "--flows",
            flows,
            "--lengths",
            lengths,
            "--output",
            outputs[0].to_str().unwrap(),
            "--curves",
            outputs[1].to_str().unwrap(),
            "--plot",
            outputs[2].to_str().unwrap(),
            "--json",
            outputs[3].to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    // examples/pipe-steel-20mm.toml: 1.8 m in 16 reaches, 0.1125 m each.
    let cases: Vec<(Vec<String>, &str)> = vec![
        (base("0..8e-4", "1..2", &[]), "cannot open"),
        (base("-1e-4..8e-4", "1..2", &[]), "cannot open"),
        (base("8e-4..4e-4", "1..2", &[]), "reversed"),
        (base("4e-4..8e-4", "2..1", &[]), "reversed"),
        (base("4e-4..8e-4", "0.05..2", &[]), "shorter than one reach"),
        (
            base(
                "4e-4..8e-4",
                "1..2",
                &["--nflow", "100", "--nlength", "100"],
            ),
            "force it",
        ),
        (
            base("4e-4..8e-4", "1..2", &["--steps-per-delay", "1"]),
            "steps per delay",
        ),
    ];
    for (args, needle) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = valve(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} ran: {out:?}");
        assert!(
            stderr.contains(needle),
            "{args:?}: {stderr:?} lacks {needle:?}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        for f in &outputs {
            assert!(!f.exists(), "{args:?} wrote {}", f.display());
        }
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(left.len(), 2, "{args:?} left files: {left:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

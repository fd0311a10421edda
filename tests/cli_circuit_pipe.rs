//! `valve circuit --params VALVE.toml --pipe PIPE.toml`: the user's valve and pipe in the
//! quarter-wave circuit, the linearisation with the pipe's own friction, and what is refused
//! (with nothing written).

mod cli_run;
mod support;

use cli_run::run;
use relief_valve::components::circuit_ends::quarter_wave_pipe;
use relief_valve::hydraulics::PoppetValve;
use relief_valve::hydraulics::pipe_file::PipeSpec;

const DEADLINE: f64 = 120.0;
const PIPE: &str = include_str!("../examples/pipe-steel-20mm.toml");
const VALVE: &str = include_str!("../examples/valve-si.toml");

struct Files {
    dir: support::Scratch,
}

impl Files {
    fn new(name: &str) -> Self {
        let dir = support::scratch("circuit-pipe", name);
        std::fs::write(dir.join("pipe.toml"), PIPE).unwrap();
        std::fs::write(dir.join("valve.toml"), VALVE).unwrap();
        Self { dir }
    }
    fn path(&self, name: &str) -> String {
        self.dir.join(name).to_str().unwrap().to_string()
    }
    fn write(&self, name: &str, text: &str) -> String {
        std::fs::write(self.dir.join(name), text).unwrap();
        self.path(name)
    }
}

fn json(args: &[&str]) -> serde_json::Value {
    let r = run(args, DEADLINE);
    assert_eq!(r.code, Some(0), "{r:?}");
    serde_json::from_str(&r.stdout).unwrap()
}

#[test]
fn stability_uses_the_pipes_own_friction() {
    let f = Files::new("stability");
    let (pipe, valve) = (f.path("pipe.toml"), f.path("valve.toml"));
    let report = json(&[
        "circuit",
        "--stability",
        "--params",
        &valve,
        "--pipe",
        &pipe,
    ]);
    let spec: PipeSpec = toml::from_str(PIPE).unwrap();
    let (_, linear) = quarter_wave_pipe(&PoppetValve::EXAMPLE, &spec, 6e5, 16.0, None).unwrap();
    let with = linear.critical(0.01, 1000.0).unwrap();
    let lossless = relief_valve::hydraulics::stability::QuarterWave {
        pipe: None,
        ..linear
    }
    .critical(0.01, 1000.0)
    .unwrap();
    println!("{report:#}");
    assert_eq!(report["length_m"], 1.8);
    // 1.2 × the valve file's set pressure of 5 bar.
    assert_eq!(report["tank_pressure_pa"], 6e5);
    assert_eq!(report["critical_length_m"], lossless.length);
    assert_eq!(report["with_friction"]["critical_length_m"], with.length);
    assert_eq!(report["with_friction"]["pipe"]["model"], "steady");
    // The steel pipe's wave speed, not the built-in line's 1250 m/s.
    let qw = report["quarter_wave_frequency_hz"].as_f64().unwrap();
    assert!((qw - spec.wave_speed() / (4.0 * 1.8)).abs() < 1e-9 * qw);
    // A lossless pipe has no second result.
    let lossless_pipe = f.write("lossless.toml", &PIPE.replace("\"steady\"", "\"none\""));
    let report = json(&["circuit", "--stability", "--pipe", &lossless_pipe]);
    assert!(report["with_friction"].is_null());
    // The linearisation needs no step: a pipe of 32 reaches with the default 16 steps per
    // delay (a run would refuse them), and --steps-per-delay has no effect there.
    let fine = f.write("fine.toml", &PIPE.replace("reaches = 16", "reaches = 32"));
    let report = json(&["circuit", "--stability", "--pipe", &fine]);
    assert!(report["with_friction"]["critical_length_m"].is_number());
    run(
        &[
            "circuit",
            "--stability",
            "--pipe",
            &fine,
            "--steps-per-delay",
            "64",
        ],
        DEADLINE,
    )
    .assert_refused("--steps-per-delay has no effect with --stability");
    // --length overrides the file's.
    let report = json(&["circuit", "--stability", "--pipe", &pipe, "--length", "3"]);
    assert_eq!(report["length_m"], 3.0);
}

#[test]
fn the_tank_pressure_follows_the_valves_set_pressure() {
    let f = Files::new("tank");
    let valve = f.write(
        "valve4.toml",
        &VALVE.replace("set_pressure = 5.0e5", "set_pressure = 4.0e5"),
    );
    let report = json(&["circuit", "--stability", "--params", &valve]);
    assert!((report["tank_pressure_pa"].as_f64().unwrap() - 4.8e5).abs() < 1e-6);
    let report = json(&[
        "circuit",
        "--stability",
        "--params",
        &valve,
        "--tank-pressure",
        "5e5",
    ]);
    assert_eq!(report["tank_pressure_pa"], 5e5);
}

#[test]
fn the_valve_file_alone_on_the_built_in_line_runs_as_the_built_in_circuit() {
    let f = Files::new("same");
    let (a, b) = (f.path("a.csv"), f.path("b.csv"));
    let valve = f.path("valve.toml");
    let r = run(
        &[
            "circuit", "--params", &valve, "--t-end", "0.02", "--output", &a,
        ],
        DEADLINE,
    );
    assert_eq!(r.code, Some(0), "{r:?}");
    let r = run(&["circuit", "--t-end", "0.02", "--output", &b], DEADLINE);
    assert_eq!(r.code, Some(0), "{r:?}");
    let (a, b) = (
        std::fs::read_to_string(a).unwrap(),
        std::fs::read_to_string(b).unwrap(),
    );
    assert!(a.lines().count() > 100);
    // Not byte for byte since the built-in circuit is the QuarterWave system's native run
    // (the fmpy master's clock t_k = k·h; this one adds h step by step): the same header and
    // counters, the signals within rounding (measured: 1.3e-10 of a column's scale over 0.3 s
    // of chatter).
    let table = |text: &str| -> Vec<Vec<f64>> {
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    assert_eq!(a.lines().next(), b.lines().next());
    let (ta, tb) = (table(&a), table(&b));
    assert_eq!(ta.len(), tb.len());
    for col in 0..tb[0].len() {
        let scale = tb.iter().map(|r| r[col].abs()).fold(1e-300, f64::max);
        for (ra, rb) in ta.iter().zip(&tb) {
            assert!(
                (ra[col] - rb[col]).abs() <= 1e-12 * scale,
                "column {col}: {} vs {}",
                ra[col],
                rb[col]
            );
        }
    }
}

#[test]
fn a_run_with_the_pipe_writes_its_csv_and_svg() {
    let f = Files::new("run");
    let (csv, svg) = (f.path("c.csv"), f.path("c.svg"));
    let pipe = f.path("pipe.toml");
    let r = run(
        &[
            "circuit", "--pipe", &pipe, "--t-end", "0.01", "--output", &csv, "--svg", &svg,
        ],
        DEADLINE,
    );
    assert_eq!(r.code, Some(0), "{r:?}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("time,tank_flow,valve_pressure,valve_flow,lift,"));
    // Started at the operating point behind the friction drop: the valve below the tank.
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .take(5)
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(first[2] < 6e5 && first[2] > 5.9e5, "{first:?}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn bad_pipes_and_steps_are_refused_and_nothing_is_written() {
    let f = Files::new("refused");
    let (csv, svg) = (f.path("c.csv"), f.path("c.svg"));
    let pipe = f.path("pipe.toml");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "--pipe".into(),
                pipe.clone(),
                "--steps-per-delay".into(),
                "20".into(),
            ],
            "--steps-per-delay 20",
        ),
        (
            vec![
                "--pipe".into(),
                f.write("p1.toml", &PIPE.replace("length = 1.8", "length = 0.0")),
            ],
            "length = 0 m",
        ),
        (
            vec![
                "--pipe".into(),
                f.write("p2.toml", &PIPE.replace("reaches = 16", "reaches = 0")),
            ],
            "reaches = 0 1",
        ),
        (
            vec![
                "--pipe".into(),
                f.write(
                    "p3.toml",
                    &PIPE.replace("roughness = 1.5e-6", "roughness = 0.01"),
                ),
            ],
            "roughness = 0.01 m",
        ),
        (
            vec![
                "--pipe".into(),
                f.write("p4.toml", &format!("{PIPE}\ncavitation_x = 1\n")),
            ],
            "cavitation_x",
        ),
        (
            vec![
                "--pipe".into(),
                f.write("p5.toml", &format!("{PIPE}\noutlet_pressure = 2000.0\n")),
            ],
            "vapour_pressure = 2339.2 Pa",
        ),
        (
            vec![
                "--pipe".into(),
                f.write(
                    "p6.toml",
                    &PIPE.replace("density = 1000.0", "density = 998.2"),
                ),
            ],
            "density",
        ),
        (
            vec![
                "--params".into(),
                f.write(
                    "shaped.toml",
                    &format!("{VALVE}\nmax_lift = 2e-3\narea_coefficients = [0.3, 0.0, 0.0]\n"),
                ),
            ],
            "start from rest",
        ),
        (
            vec![
                "--pipe".into(),
                pipe.clone(),
                "--length".into(),
                "-1".into(),
            ],
            "--length -1 m must be positive",
        ),
        (
            vec![
                "--pipe".into(),
                pipe.clone(),
                "--friction".into(),
                "laminar".into(),
            ],
            "--friction",
        ),
        (vec!["--pipe".into(), f.path("absent.toml")], "cannot read"),
    ];
    for (extra, needle) in cases {
        let mut args = vec![
            "circuit", "--t-end", "0.01", "--output", &csv, "--svg", &svg,
        ];
        args.extend(extra.iter().map(String::as_str));
        run(&args, DEADLINE).assert_refused(needle);
        assert!(
            std::fs::read_dir(&*f.dir).unwrap().all(|e| !e
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains("c.")),
            "{args:?} wrote a file"
        );
    }
}

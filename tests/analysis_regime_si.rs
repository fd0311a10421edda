//! The SI regime plane (issue 19): `valve regimes --params FILE --x flow --y set_pressure`
//! maps each point by the exact scaling (hydraulics.md §2) onto the dimensionless model and
//! classifies it there. A point must be the dimensionless regime of the groups it prints (and
//! those must be `valve scale`'s for that point); the map must not depend on the number of
//! threads; bad input is refused before any run, nothing written.

mod cli_run;

use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use relief_valve::analysis::poincare::ReturnOptions;
use relief_valve::analysis::regime::{RegimeKind, RegimeOptions, classify_valve};
use relief_valve::model::{ReliefValve, ValveParams, ValveShape};
use relief_valve::sim::SimOptions;

const DEADLINE: f64 = 300.0;

/// The §6 valve (m = 0.2 kg, D = 50 mm, x_max = 10 mm, k = A·0.1·(3 bar)/x_max) on a 10 m³
/// reservoir of water; `extra` lines are appended.
fn valve_file(dir: &Path, extra: &str) -> PathBuf {
    let text = format!(
        "mass = 0.2\nstiffness = {STIFFNESS}\ndamping = 9.73\nset_pressure = 3e5\n\
         seat_diameter = 0.05\ndischarge_coefficient = 0.7\ndensity = 1000.0\n\
         bulk_modulus = 1.96e9\nvolume = 10.0\npump_flow = 0.01\nmax_lift = 0.01\n\
         stop_restitution = 0.8\n{extra}"
    );
    let path = dir.join("valve.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// k = A·0.1·p_set/x_max for p_set = 3 bar, written out (N/m).
const STIFFNESS: f64 = 5890.486225480862;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "relief-valve-regime-si-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Short runs: the classification needs only to be the same both ways.
const OPTIONS: [&str; 6] = ["--transient", "40", "--samples", "16", "--max-period", "8"];

fn regime_options() -> RegimeOptions {
    RegimeOptions {
        returns: ReturnOptions {
            transient: 40,
            samples: 16,
            ..RegimeOptions::default().returns
        },
        max_period: 8,
        ..Default::default()
    }
}

/// What a run of `valve` did.
#[derive(Debug)]
struct Out {
    code: Option<i32>,
    stdout: String,
    #[allow(dead_code)] // shown when a run fails
    stderr: String,
}

/// `valve regimes --params FILE --x flow --y set_pressure` over `flows` × `pressures`,
/// written to `csv`, on `threads` threads.
fn si_map(
    file: &Path,
    csv: &Path,
    flows: (&str, &str, &str),
    pressures: (&str, &str, &str),
    threads: &str,
) -> Out {
    let mut args = vec![
        "regimes",
        "--params",
        file.to_str().unwrap(),
        "--x",
        "flow",
        "--x-from",
        flows.0,
        "--x-to",
        flows.1,
        "--nx",
        flows.2,
        "--y",
        "set_pressure",
        "--y-from",
        pressures.0,
        "--y-to",
        pressures.1,
        "--ny",
        pressures.2,
        "--output",
        csv.to_str().unwrap(),
    ];
    args.extend(OPTIONS);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_valve"))
        .args(&args)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    Out {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into(),
        stderr: String::from_utf8_lossy(&out.stderr).into(),
    }
}

fn rows(csv: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

/// A group as `valve scale` prints it, parsed by Rust's exact decimal parser (serde_json's
/// default float parser may be one ulp off).
fn printed_group(json: &str, key: &str) -> f64 {
    let groups = &json[json.find("\"groups\":{").unwrap()..];
    let from = groups.find(&format!("\"{key}\":")).unwrap() + key.len() + 3;
    let text = &groups[from..];
    let end = text.find([',', '}']).unwrap();
    text[..end].parse().unwrap()
}

#[test]
fn each_si_point_is_the_dimensionless_regime_of_its_printed_groups() {
    let d = dir("groups");
    let file = valve_file(&d, "");
    let csv = d.join("map.csv");
    // 10 % to 110 % of Q_nom ≈ 28.2 l/s at 3 bar, set pressures 2.5 to 3.5 bar: seat chatter,
    // chatter against the stop and resting on the stop.
    let r = si_map(
        &file,
        &csv,
        ("0.003", "0.031", "5"),
        ("2.5e5", "3.5e5", "3"),
        "2",
    );
    assert_eq!(r.code, Some(0), "{r:?}");
    let summary: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(summary["points"], 15);
    eprintln!("{summary}");
    let rows = rows(&csv);
    assert_eq!(rows.len(), 15);
    let mut kinds = std::collections::BTreeSet::new();
    for row in &rows {
        // The groups by hand: x0 = p_set·A/k, x_ref = x0/10, so δ = 10 and y1_max = x_max/x_ref.
        let (flow, p_set) = (num(row, "flow"), num(row, "set_pressure"));
        let area = PI * 0.05 * 0.05 / 4.0;
        let x_ref = p_set * area / STIFFNESS / 10.0;
        let y1_max = num(row, "y1_max");
        assert!((y1_max - 0.01 / x_ref).abs() <= 1e-12 * y1_max, "{row:?}");
        assert!((num(row, "delta") - 10.0).abs() <= 1e-12, "{row:?}");
        // `valve scale` prints the same groups for this point's file.
        let point = d.join(format!("point-{}-{}.toml", row["ix"], row["iy"]));
        let text = std::fs::read_to_string(&file)
            .unwrap()
            .replace("set_pressure = 3e5", &format!("set_pressure = {p_set:?}"))
            .replace("pump_flow = 0.01", &format!("pump_flow = {flow:?}"));
        std::fs::write(&point, text).unwrap();
        let scale = cli_run::run(&["scale", "--params", point.to_str().unwrap()], DEADLINE);
        assert_eq!(scale.code, Some(0), "{scale:?}");
        let groups: serde_json::Value = serde_json::from_str(&scale.stdout).unwrap();
        assert!(groups["groups"].is_object(), "{groups}");
        for key in ["kappa", "delta", "beta", "q", "y1_max"] {
            assert_eq!(
                printed_group(&scale.stdout, key),
                num(row, key),
                "{key} at {row:?}"
            );
        }
        // The dimensionless valve of those printed groups, classified on its own.
        let params = ValveParams {
            kappa: num(row, "kappa"),
            beta: num(row, "beta"),
            delta: num(row, "delta"),
            q: num(row, "q"),
            r: 0.8,
            bypass_tolerance: 1e-6,
        };
        let shape = ValveShape {
            max_lift: y1_max,
            stop_restitution: 0.8,
            ..ValveShape::THESIS
        };
        let valve = ReliefValve::with_shape(params, shape).unwrap();
        let own = classify_valve(&valve, &SimOptions::default(), &regime_options());
        assert_eq!(row["regime"], own.kind.name(), "{row:?} vs {own:?}");
        assert_eq!(
            num(row, "period") as usize,
            own.period.unwrap_or(0),
            "{row:?}"
        );
        assert_eq!(num(row, "impacts") as u64, own.impacts, "{row:?}");
        assert_eq!(num(row, "stop_impacts") as u64, own.stop_impacts, "{row:?}");
        assert_eq!(num(row, "distinct_points") as usize, own.distinct_points);
        kinds.insert(own.kind.name());
        if own.kind == RegimeKind::RestingOnStop {
            // Resting on the stop needs the flow the full lift passes at the spring's
            // balance there, Cq·x_max·√(1.1·p_set) (k·(x_max + x0)/A = 1.1·p_set here
            // only at 3 bar: in general p_set·(1 + x_max/x0)).
            let x0 = p_set * area / STIFFNESS;
            let cq = 0.7 * PI * 0.05 * (2.0f64 / 1000.0).sqrt();
            let q_top = cq * 0.01 * (p_set * (1.0 + 0.01 / x0)).sqrt();
            assert!(flow >= q_top * (1.0 - 1e-12), "{row:?}");
        }
    }
    assert!(kinds.contains("resting_on_stop"), "{kinds:?}");
    assert!(
        rows.iter()
            .any(|r| num(r, "stop_impacts") > 0.0 && r["regime"] != "unresolved"),
        "no point strikes the stop: {rows:?}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_si_map_is_the_same_on_one_thread_and_on_two() {
    let d = dir("threads");
    let file = valve_file(&d, "");
    let (one, two) = (d.join("one.csv"), d.join("two.csv"));
    let flows = ("0.005", "0.03", "4");
    let pressures = ("2.8e5", "3.2e5", "2");
    let a = si_map(&file, &one, flows, pressures, "1");
    let b = si_map(&file, &two, flows, pressures, "2");
    assert_eq!((a.code, b.code), (Some(0), Some(0)), "{a:?} {b:?}");
    let (ja, jb): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(&a.stdout).unwrap(),
        serde_json::from_str(&b.stdout).unwrap(),
    );
    assert_eq!(
        (ja["threads"].as_u64(), jb["threads"].as_u64()),
        (Some(1), Some(2))
    );
    let text = std::fs::read(&one).unwrap();
    assert_eq!(text, std::fs::read(&two).unwrap());
    assert!(text.len() > 100);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_input_is_refused_before_any_run_and_nothing_is_written() {
    let d = dir("bad");
    let good = valve_file(&d, "");
    let csv = d.join("never.csv");
    let with_y = |file: &Path, x: (&str, &str), y: (&str, &str), extra: &[&str]| {
        let mut args = vec![
            "regimes".to_string(),
            "--params".into(),
            file.to_str().unwrap().into(),
            "--x".into(),
            "flow".into(),
            "--x-from".into(),
            x.0.into(),
            "--x-to".into(),
            x.1.into(),
            "--y".into(),
            "set_pressure".into(),
            "--y-from".into(),
            y.0.into(),
            "--y-to".into(),
            y.1.into(),
            "--output".into(),
            csv.to_str().unwrap().into(),
        ];
        args.extend(extra.iter().map(|s| s.to_string()));
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        cli_run::run(&refs, DEADLINE)
    };
    let base =
        |file: &Path, x: (&str, &str), extra: &[&str]| with_y(file, x, ("2e5", "4e5"), extra);
    // A reversed range.
    base(&good, ("0.02", "0.01"), &[]).assert_refused("reversed");
    // A flow that never opens the valve, at either end.
    base(&good, ("0", "0.01"), &[]).assert_refused("--x-from: flow = 0 m3/s");
    base(&good, ("-0.01", "0.01"), &[]).assert_refused("m3/s");
    // A set pressure out of its domain names its flag and unit.
    with_y(&good, ("0.01", "0.02"), ("-1", "4e5"), &[]).assert_refused("--y-from");
    with_y(&good, ("0.01", "0.02"), ("0", "4e5"), &[]).assert_refused("set_pressure = 0 Pa");
    // Too large without --force (600 × 600 = 360 000 points).
    base(&good, ("0.01", "0.02"), &["--nx", "600", "--ny", "600"]).assert_refused("force");
    // Axes that are no SI quantities with a file, and SI axes without one.
    let path = good.to_str().unwrap();
    let r = cli_run::run(
        &[
            "regimes", "--params", path, "--x", "flow", "--x-from", "0.01", "--x-to", "0.02",
            "--y", "delta", "--y-from", "9", "--y-to", "10",
        ],
        DEADLINE,
    );
    r.assert_refused("--x flow --y set_pressure");
    let r = cli_run::run(
        &[
            "regimes", "--x", "flow", "--x-from", "0.01", "--x-to", "0.02", "--y-from", "9",
            "--y-to", "10",
        ],
        DEADLINE,
    );
    r.assert_refused("--params");
    // A model flag with a file.
    base(&good, ("0.01", "0.02"), &["--kappa", "1"]).assert_refused("--kappa");
    // File errors: the key, its value and unit; an unknown key; an initial state.
    let bad = valve_file(&d, "").with_file_name("bad.toml");
    for (extra, needle) in [
        ("mass = -1.0\n", "mass = -1 kg"),
        ("max_lift = -0.01\n", "max_lift = -0.01 m"),
        ("colour = 1.0\n", "colour"),
        ("lift = 0.001\n", "lift"),
    ] {
        let text = std::fs::read_to_string(&good).unwrap();
        // Replace a key rather than repeat it (TOML refuses duplicates).
        let key = extra.split(' ').next().unwrap();
        let text: String = text
            .lines()
            .filter(|l| !l.starts_with(&format!("{key} ")))
            .map(|l| format!("{l}\n"))
            .collect();
        std::fs::write(&bad, text + extra).unwrap();
        base(&bad, ("0.01", "0.02"), &[]).assert_refused(needle);
    }
    base(Path::new("/nonexistent/valve.toml"), ("0.01", "0.02"), &[])
        .assert_refused("/nonexistent/valve.toml");
    assert!(!csv.exists(), "a refused run wrote its output");
    let _ = std::fs::remove_dir_all(&d);
}

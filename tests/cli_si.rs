//! The `valve` command in SI units: `simulate --params` (CSV with units, the thesis model
//! through the scaling), `scale` both ways, and bad parameter files refused with exit status 2
//! and one line naming the parameter and its unit.

mod support;
use support::valve;

use std::path::{Path, PathBuf};
use std::process::Output;

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/valve-si.toml");

fn scratch(name: &str) -> support::Scratch {
    support::scratch("cli-si", name)
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "{out:?}");
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_str(&ok(out)).unwrap()
}

/// `time,kind` of an events CSV.
fn events(path: &Path) -> Vec<(f64, String)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let mut f = l.split(',');
            let t = f.next().unwrap().parse().unwrap();
            (t, f.next().unwrap().to_string())
        })
        .collect()
}

#[test]
fn an_si_run_is_the_dimensionless_run_of_its_groups_scaled_back() {
    let dir = scratch("run");
    let (samples, ev_si, ev) = (dir.join("s.csv"), dir.join("e.csv"), dir.join("e0.csv"));
    let scales = json(&valve(&["scale", "--params", EXAMPLE]));
    let t_ref = scales["scales"]["t_ref"].as_f64().unwrap();
    let g = &scales["groups"];
    let summary = json(&valve(&[
        "simulate",
        "--params",
        EXAMPLE,
        "--t-end",
        "0.04",
        "--dt",
        "1e-4",
        "--output",
        samples.to_str().unwrap(),
        "--events",
        ev_si.to_str().unwrap(),
        "--summary",
    ]));
    let csv = std::fs::read_to_string(&samples).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "time [s],lift [m],velocity [m/s],pressure [Pa],valve_flow [m3/s],mode"
    );
    assert_eq!(csv.lines().count(), 1 + 401);
    assert_eq!(summary["units"]["pressure"], "Pa");
    // The same valve as dimensionless flags: the groups `valve scale` printed.
    let flag = |k: &str| format!("{:e}", g[k].as_f64().unwrap());
    let tau_end = format!("{:e}", 0.04 / t_ref);
    ok(&valve(&[
        "simulate",
        "--t-end",
        &tau_end,
        "--kappa",
        &flag("kappa"),
        "--delta",
        &flag("delta"),
        "--beta",
        &flag("beta"),
        "--q",
        &flag("q"),
        "--r",
        &flag("r"),
        "--events",
        ev.to_str().unwrap(),
    ]));
    let (si, thesis) = (events(&ev_si), events(&ev));
    assert!(si.len() > 100, "{} events", si.len());
    assert_eq!(si.len(), thesis.len());
    let mut worst = 0.0f64;
    for ((t, k), (tau, k0)) in si.iter().zip(&thesis) {
        assert_eq!(k, k0);
        worst = worst.max((t / t_ref - tau).abs() / tau);
    }
    eprintln!(
        "{} events, worst relative time difference {worst:e}",
        si.len()
    );
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn scale_maps_both_ways() {
    let forward = json(&valve(&["scale", "--params", EXAMPLE]));
    let g = &forward["groups"];
    // hydraulics.md §2's worked example: κ ≈ 1.25, δ = 10, β ≈ 20, q ≈ 0.01.
    assert!((g["kappa"].as_f64().unwrap() - 1.25).abs() < 0.01);
    assert!((g["delta"].as_f64().unwrap() - 10.0).abs() < 1e-12);
    assert!((g["beta"].as_f64().unwrap() - 20.0).abs() < 0.3);
    assert!((g["q"].as_f64().unwrap() - 0.01).abs() < 5e-4);
    let s = &forward["scales"];
    assert!((s["p_ref"].as_f64().unwrap() - 0.5e5).abs() < 1e-6);
    // The reverse: the thesis point with the example's physical quantities, then forward again.
    let x0 = forward["derived"]["precompression"]
        .as_f64()
        .unwrap()
        .to_string();
    let text = ok(&valve(&[
        "scale",
        "--from-dimensionless",
        "--kappa",
        "1.25",
        "--delta",
        "10",
        "--beta",
        "20",
        "--q",
        "0.01",
        "--r",
        "0.8",
        "--precompression",
        &x0,
        "--mass",
        "0.05",
        "--stiffness",
        "1e4",
        "--seat-diameter",
        "0.01",
        "--discharge-coefficient",
        "0.7",
        "--density",
        "1000",
        "--bulk-modulus",
        "2e9",
    ]));
    let reverse = scratch("reverse");
    let file = reverse.join("valve.toml");
    std::fs::write(&file, &text).unwrap();
    let back = json(&valve(&["scale", "--params", file.to_str().unwrap()]));
    for (k, v) in [
        ("kappa", 1.25),
        ("delta", 10.0),
        ("beta", 20.0),
        ("q", 0.01),
        ("r", 0.8),
    ] {
        let got = back["groups"][k].as_f64().unwrap();
        assert!((got - v).abs() <= 1e-12 * v, "{k}: {got}");
    }
    // JSON files are read as well.
    let json_dir = scratch("json");
    let as_json = json_dir.join("valve.json");
    let value: toml::Value = toml::from_str(&text).unwrap();
    std::fs::write(&as_json, serde_json::to_string(&value).unwrap()).unwrap();
    let again = json(&valve(&["scale", "--params", as_json.to_str().unwrap()]));
    assert_eq!(again["groups"], back["groups"]);
}

/// The example with one line replaced, in its scratch folder (kept while the guard lives).
fn spoiled(name: &str, key: &str, value: &str) -> (support::Scratch, PathBuf) {
    let text = std::fs::read_to_string(EXAMPLE).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with(&format!("{key} ")) {
            out.push_str(&format!("{key} = {value}\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    let dir = scratch(name);
    let path = dir.join("valve.toml");
    std::fs::write(&path, out).unwrap();
    (dir, path)
}

fn refused(out: &Output, needles: &[&str]) {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "{err:?} does not mention {n:?}");
    }
}

#[test]
fn bad_parameter_files_exit_2_naming_the_parameter_and_its_unit() {
    for (key, value, needles) in [
        ("mass", "-0.05", &["mass", "kg"][..]),
        ("seat_diameter", "0.0", &["seat_diameter", "m"]),
        ("set_pressure", "0.0", &["set_pressure", "Pa"]),
        ("set_pressure", "-1e5", &["set_pressure", "Pa"]),
        ("stiffness", "nan", &["stiffness", "N/m"]),
        ("pump_flow", "-1e-6", &["pump_flow", "m3/s"]),
        ("density", "\"water\"", &["density"]),
    ] {
        let (_dir, file) = spoiled(key, key, value);
        for cmd in [
            &["simulate", "--t-end", "0.01", "--params"][..],
            &["scale", "--params"],
        ] {
            let mut args = cmd.to_vec();
            args.push(file.to_str().unwrap());
            refused(&valve(&args), needles);
        }
    }
    let unknown_dir = scratch("unknown");
    let unknown = unknown_dir.join("valve.toml");
    std::fs::write(
        &unknown,
        std::fs::read_to_string(EXAMPLE).unwrap() + "spring_rate = 3\n",
    )
    .unwrap();
    refused(
        &valve(&["scale", "--params", unknown.to_str().unwrap()]),
        &["spring_rate"],
    );
    refused(
        &valve(&["scale", "--params", "/nonexistent/valve.toml"]),
        &["cannot read"],
    );
    refused(
        &valve(&[
            "simulate", "--t-end", "1", "--params", EXAMPLE, "--kappa", "2",
        ]),
        &["--params"],
    );
    refused(&valve(&["scale"]), &["--params"]);
    refused(
        &valve(&["scale", "--from-dimensionless", "--mass", "1"]),
        &["--precompression"],
    );
}

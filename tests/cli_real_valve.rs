//! The `valve` command with a real valve's file (issue 18, hydraulics.md §6): the samples'
//! "stick at stop" mode, `valve scale`'s scaled shape, `valve equilibrium --params` against a
//! hand-derived Jacobian (f'(x) in the force, Cd'(x) in the flow) and the §6 ring-down
//! frequency, and `valve continue --params` with the stop's impacts in the branch file. The
//! valve is the §6 one: m = 0.2 kg, D = 50 mm, p_set = 3 bar, x_max = 10 mm,
//! k = A·0.1·p_set/x_max, c = 9.73 N·s/m, Cd = 0.7, water.

mod support;
use support::{scratch, valve};

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const M: f64 = 0.2;
const D: f64 = 0.05;
const P_SET: f64 = 3e5;
const X_MAX: f64 = 0.01;
const C: f64 = 9.73;
const CD: f64 = 0.7;
const RHO: f64 = 1000.0;
const E: f64 = RHO * 1400.0 * 1400.0;

fn area() -> f64 {
    PI * D * D / 4.0
}

fn stiffness() -> f64 {
    area() * 0.1 * P_SET / X_MAX
}

fn file(dir: &Path, name: &str, volume: f64, pump_flow: f64, extra: &str) -> PathBuf {
    let text = format!(
        "mass = {M}\nstiffness = {}\ndamping = {C}\nset_pressure = {P_SET}\n\
         seat_diameter = {D}\ndischarge_coefficient = {CD}\ndensity = {RHO}\n\
         bulk_modulus = {E}\nvolume = {volume}\npump_flow = {pump_flow}\nmax_lift = {X_MAX}\n\
         stop_restitution = 0.8\n{extra}",
        stiffness()
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn ok(args: &[&str]) -> String {
    let out = valve(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(args)).unwrap()
}

#[test]
fn samples_name_the_rest_against_the_stop() {
    // Above the stop's flow (28.25 l/s) on 1 m³: chatter against the stop, the bypass, rest.
    let dir = scratch("real-valve", "samples");
    let params = file(&dir, "v.toml", 1.0, 0.03, "");
    let (samples, events) = (dir.join("s.csv"), dir.join("e.csv"));
    let (s, e) = (samples.to_str().unwrap(), events.to_str().unwrap());
    let summary = json(&[
        "simulate",
        "--params",
        params.to_str().unwrap(),
        "--t-end",
        "0.3",
        "--dt",
        "1e-3",
        "--output",
        s,
        "--events",
        e,
        "--summary",
    ]);
    assert_eq!(summary["mode"], "stick at stop");
    let text = std::fs::read_to_string(&samples).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let resting: Vec<&Vec<&str>> = rows.iter().filter(|r| r[5] == "stick at stop").collect();
    assert!(resting.len() > 200, "{} samples at the stop", resting.len());
    for r in &resting {
        let (lift, velocity): (f64, f64) = (r[1].parse().unwrap(), r[2].parse().unwrap());
        assert!((lift - X_MAX).abs() < 1e-15, "{r:?}");
        assert_eq!(velocity, 0.0);
    }
    assert!(
        rows.iter()
            .all(|r| r[5] == "flight" || r[5] == "stick at stop")
    );
    let events = std::fs::read_to_string(&events).unwrap();
    assert!(
        events
            .lines()
            .any(|l| l.starts_with(|c: char| c.is_ascii_digit())
                && l.contains(",bypass,")
                && l.ends_with(",stop"))
    );
    // Below the set pressure's flow the plug rests on the seat: "stick" there.
    let closed = file(&dir, "closed.toml", 1.0, 0.0, "pressure = 1.0e5\n");
    let out = ok(&[
        "simulate",
        "--params",
        closed.to_str().unwrap(),
        "--t-end",
        "0.01",
        "--dt",
        "1e-3",
        "--output",
        s,
    ]);
    assert!(out.is_empty());
    let text = std::fs::read_to_string(&samples).unwrap();
    assert!(
        text.lines().skip(1).all(|l| l.ends_with(",stick")),
        "{text}"
    );
}

#[test]
fn scale_prints_the_scaled_shape_of_a_real_valve() {
    let dir = scratch("real-valve", "scale");
    let extra = "area_coefficients = [0.3, -0.2, 0.1]\narea_cap = 1.15\n\
                 discharge_coefficients = [0.07, -0.14]\n";
    let params = file(&dir, "v.toml", 10.0, 0.01, extra);
    let out = json(&["scale", "--params", params.to_str().unwrap()]);
    // x0 = A·p_set/k = x_max/0.1 and x_ref = x0/10 = x_max: y1_max = 1, x_max/x0 = 0.1.
    let x0 = area() * P_SET / stiffness();
    let y1_max = X_MAX / (x0 / 10.0);
    let shape = &out["shape"];
    assert!((shape["y1_max"].as_f64().unwrap() - y1_max).abs() < 1e-14);
    assert!((out["groups"]["y1_max"].as_f64().unwrap() - y1_max).abs() < 1e-14);
    assert!((out["essential"]["y1_max_over_delta"].as_f64().unwrap() - X_MAX / x0).abs() < 1e-15);
    assert_eq!(shape["stop_restitution"], 0.8);
    assert_eq!(shape["area_cap"], 1.15);
    assert_eq!(
        shape["area_coefficients"],
        serde_json::json!([0.3, -0.2, 0.1])
    );
    // Cd's coefficients relative to b0 = 0.7.
    let c = shape["discharge_factors"].as_array().unwrap();
    assert!(
        (c[0].as_f64().unwrap() - 0.1).abs() < 1e-15
            && (c[1].as_f64().unwrap() + 0.2).abs() < 1e-15
    );
    // The thesis valve prints no shape.
    let plain = dir.join("plain.toml");
    let text = std::fs::read_to_string(&params).unwrap();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| {
            !l.starts_with("max_lift")
                && !l.starts_with("stop_")
                && !l.starts_with("area")
                && !l.starts_with("discharge_coefficients")
        })
        .collect();
    std::fs::write(&plain, kept.join("\n")).unwrap();
    let out = json(&["scale", "--params", plain.to_str().unwrap()]);
    assert!(out["shape"].is_null() && out["groups"]["y1_max"].is_null());
}

#[test]
fn equilibrium_of_a_file_has_the_hand_derived_jacobian() {
    let dir = scratch("real-valve", "equilibrium");
    let (a, b) = ([0.3, -0.2, 0.1], [0.3, -0.25]);
    let extra = format!(
        "area_coefficients = [{}, {}, {}]\ndischarge_coefficients = [{}, {}]\n",
        a[0], a[1], a[2], b[0], b[1]
    );
    let params = file(&dir, "v.toml", 10.0, 0.01, &extra);
    let e = json(&["equilibrium", "--params", params.to_str().unwrap()]);
    let groups = json(&["scale", "--params", params.to_str().unwrap()]);
    let g = |k: &str| groups["groups"][k].as_f64().unwrap();
    let (kappa, beta, delta, q, y_max) = (g("kappa"), g("beta"), g("delta"), g("q"), g("y1_max"));
    let (y1, y3) = (e["lift"].as_f64().unwrap(), e["pressure"].as_f64().unwrap());
    assert!(y1 > 0.0 && y1 < y_max && e["on_stop"].is_null());
    // f(s) = 1 + a1·s + a2·s² + a3·s³, g(s) = 1 + (b1/b0)·s + (b2/b0)·s², s = y1/y1_max.
    let s = y1 / y_max;
    let f = 1.0 + a[0] * s + a[1] * s * s + a[2] * s * s * s;
    let df = (a[0] + 2.0 * a[1] * s + 3.0 * a[2] * s * s) / y_max;
    let (c1, c2) = (b[0] / CD, b[1] / CD);
    let gg = 1.0 + c1 * s + c2 * s * s;
    let dg = (c1 + 2.0 * c2 * s) / y_max;
    // At rest: the spring balances f·y3, the valve passes q.
    assert!((f * y3 - (y1 + delta)).abs() < 1e-12 * y3);
    assert!((gg * y1 * y3.sqrt() - q).abs() < 1e-12 * q);
    let root = y3.sqrt();
    let hand = [
        [0.0, 1.0, 0.0],
        [df * y3 - 1.0, -kappa, f],
        [
            -beta * (dg * y1 + gg) * root,
            0.0,
            -beta * gg * y1 / (2.0 * root),
        ],
    ];
    for i in 0..3 {
        for j in 0..3 {
            let cli = e["jacobian"][i][j].as_f64().unwrap();
            assert!(
                (cli - hand[i][j]).abs() <= 1e-12 * hand[i][j].abs().max(1.0),
                "J[{i}][{j}] = {cli} vs {}",
                hand[i][j]
            );
        }
    }
    // f' and g' are not negligible here.
    println!(
        "y1 {y1}, y3 {y3}: f'·y3 = {}, g'·y1·√y3 = {}",
        df * y3,
        dg * y1 * root
    );
    assert!(df * y3 > 0.5 && (dg * y1 * root).abs() > 0.1);
    // The eigenvalues in SI are the model's over t_ref = √(m/k).
    let t_ref = (M / stiffness()).sqrt();
    for (z, w) in e["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .zip(e["si"]["eigenvalues"].as_array().unwrap())
    {
        for k in 0..2 {
            let (model, si) = (z[k].as_f64().unwrap(), w[k].as_f64().unwrap());
            assert!((si - model / t_ref).abs() <= 1e-12 * (model / t_ref).abs().max(1e-9));
        }
    }
}

#[test]
fn equilibrium_on_a_huge_volume_rings_at_the_plug_s_own_frequency() {
    // §6 at 20 % of Q_nom on V = 1e5 m³: the pressure hardly moves, so the plug is a damped
    // oscillator about its equilibrium (f ≡ 1): ω_n = √(k/m), ζ = c/(2·√(k·m)); the pair is
    // ω_n·(−ζ ± i·√(1 − ζ²)) up to the volume's coupling (β ≈ 3e-6 here).
    let dir = scratch("real-valve", "ring");
    let q_nom = CD * PI * D * X_MAX * (2.0 * 1.1 * P_SET / RHO).sqrt();
    let params = file(&dir, "v.toml", 1e5, 0.2 * q_nom, "");
    let e = json(&["equilibrium", "--params", params.to_str().unwrap()]);
    let k = stiffness();
    let omega = (k / M).sqrt();
    let zeta = C / (2.0 * (k * M).sqrt());
    let pair = &e["si"]["eigenvalues"][1];
    let (re, im) = (pair[0].as_f64().unwrap(), pair[1].as_f64().unwrap());
    println!(
        "pair {re} ± {im}i 1/s ({} Hz) vs {} ± {}i",
        im / (2.0 * PI),
        -zeta * omega,
        omega * (1.0 - zeta * zeta).sqrt()
    );
    assert!((re + zeta * omega).abs() < 1e-3 * zeta * omega);
    assert!((im - omega * (1.0 - zeta * zeta).sqrt()).abs() < 1e-3 * omega);
    // The lift: x = (A·p − k·x0)/k with the flow Cd·π·D·x·√(2p/ρ) = Q (solved here by bisection).
    let x0 = area() * P_SET / k;
    let flow = |x: f64| CD * PI * D * x * (2.0 * (k * (x + x0) / area()) / RHO).sqrt();
    let (mut lo, mut hi) = (0.0, X_MAX);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if flow(mid) < 0.2 * q_nom {
            lo = mid
        } else {
            hi = mid
        }
    }
    let lift = e["si"]["lift"].as_f64().unwrap();
    assert!((lift - lo).abs() < 1e-12, "{lift} vs {lo}");
    // hydraulics.md §6 states 2.0762 mm for this equilibrium.
    assert!((lift - 2.0762e-3).abs() < 1e-7, "{lift}");
}

#[test]
fn continue_with_a_file_counts_the_stop_s_impacts() {
    // The §6 valve on V = 0.1 m³ at q = 1.3 (model units; 11.1 l/s): seat and stop once each.
    let dir = scratch("real-valve", "continue");
    let params = file(&dir, "v.toml", 0.1, 0.01, "");
    let out = dir.join("branch.csv");
    ok(&[
        "continue",
        "--params",
        params.to_str().unwrap(),
        "--from",
        "1.3",
        "--to",
        "1.32",
        "--section",
        "6.5",
        "--transient",
        "200",
        "--samples",
        "8",
        "--rtol",
        "1e-12",
        "--atol",
        "1e-14",
        "--output",
        out.to_str().unwrap(),
        "--doublings",
        "0",
    ]);
    let text = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header.last(), Some(&"stop_impacts"));
    let impacts = header.iter().position(|h| *h == "impacts").unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert!(rows.len() > 5);
    for r in &rows {
        assert_eq!((r[impacts], *r.last().unwrap()), ("2", "1"), "{r:?}");
    }
    // The same flags without the file (the thesis valve) keep the old columns.
    let refused = valve(&[
        "continue",
        "--params",
        params.to_str().unwrap(),
        "--q",
        "0.02",
        "--from",
        "1",
        "--to",
        "2",
    ]);
    assert_eq!(refused.status.code(), Some(2));
    // A bad shape in the file is refused before any work, with its unit.
    let bad = file(&dir, "bad.toml", 0.1, 0.01, "area_cap = 0.5\n");
    let refused = valve(&[
        "continue",
        "--params",
        bad.to_str().unwrap(),
        "--from",
        "1.3",
        "--to",
        "1.32",
    ]);
    assert_eq!(refused.status.code(), Some(2));
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(message.contains("area_cap = 0.5 1"), "{message}");
}

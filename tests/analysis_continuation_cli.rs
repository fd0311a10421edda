//! `valve continue` and `valve homoclinic` on the command line: outputs, the special points as
//! JSON, and failures named.

mod support;
use support::valve;

fn scratch(name: &str) -> support::Scratch {
    support::scratch("continue", name)
}

#[test]
fn continue_writes_the_branch_file_a_plot_and_the_special_points() {
    let dir = scratch("branch");
    let (csv, svg) = (dir.join("branch.csv"), dir.join("branch.svg"));
    let out = valve(&[
        "continue",
        "--param",
        "q",
        "--from",
        "0.0201",
        "--to",
        "0.020103",
        "--doublings",
        "0",
        "--json",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let special: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let list = special.as_array().unwrap();
    let pd = list
        .iter()
        .find(|s| s["kind"] == "period-doubling")
        .expect("a period doubling");
    assert_eq!(pd["parameter"], "q");
    let value = pd["value"].as_f64().unwrap();
    assert!(value > 0.0201 && value < 0.020103);
    let mu = pd["multipliers"].as_array().unwrap();
    assert_eq!(mu.len(), 2);
    assert!((mu[0][0].as_f64().unwrap() + 1.0).abs() < 1e-3);
    for s in list {
        let kind = s["kind"].as_str().unwrap();
        assert!(["saddle-node", "period-doubling", "grazing", "border"].contains(&kind));
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("branch,point,label,q,lift,velocity,period,returns,norm,stability"));
    assert!(text.lines().any(|l| l.split(',').nth(2) == Some("PD")));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn continue_through_grazings_reports_each_grazing_with_its_impacts() {
    let dir = scratch("grazings");
    let svg = dir.join("grazings.svg");
    let out = valve(&[
        "continue",
        "--from",
        "0.0201",
        "--to",
        "0.02012",
        "--through-grazings",
        "--step",
        "3e-8",
        "--step-max",
        "3e-7",
        "--step-min",
        "1e-13",
        "--json",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let special: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let grazings: Vec<&serde_json::Value> = special
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["kind"] == "grazing")
        .collect();
    // The 42nd impact vanishes at q = 0.0201176937 (measured; docs/reproducing-the-thesis.md).
    assert!(!grazings.is_empty());
    let g = grazings[0];
    assert_eq!(g["located"], true);
    assert_eq!(g["impacts"], serde_json::json!([42, 41]));
    let b = g["bracket"].as_array().unwrap();
    assert!(b[1].as_f64().unwrap() - b[0].as_f64().unwrap() <= 1e-10);
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.contains("Impacts per period along the branch"));
}

#[test]
fn a_lost_branch_is_named_and_exits_with_status_1() {
    let out = valve(&[
        "continue",
        "--from",
        "0.0201",
        "--to",
        "0.0205",
        "--doublings",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("lost the branch"), "{err}");
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["branches"][0]["stop"]["status"], "failed");
}

#[test]
fn a_plain_branch_that_jumps_across_a_grazing_exits_with_status_1_and_says_so() {
    let out = valve(&[
        "continue",
        "--from",
        "0.0195",
        "--to",
        "0.0202",
        "--doublings",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("jumped across a grazing"), "{err}");
    assert!(err.contains("rerun with --through-grazings"), "{err}");
}

#[test]
fn bad_input_is_refused_with_status_2() {
    for args in [
        vec!["continue", "--from", "0.0201", "--to", "0.0201"],
        vec!["continue", "--from", "nan", "--to", "0.02"],
        vec!["continue", "--from", "0.02", "--to", "-1"],
        vec![
            "continue",
            "--two-param",
            "border",
            "--from",
            "0.014",
            "--to",
            "0.0205",
        ],
        vec![
            "homoclinic",
            "--from",
            "0.02",
            "--to",
            "0.03",
            "--start",
            "1",
            "--radius",
            "0.01",
        ],
    ] {
        let out = valve(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
        assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
    }
}

#[test]
fn two_param_border_curve_passes_through_valve_border() {
    let out = valve(&[
        "continue",
        "--two-param",
        "border",
        "--second",
        "delta",
        "--second-from",
        "9.9",
        "--second-to",
        "10.1",
        "--n",
        "3",
        "--from",
        "0.014",
        "--to",
        "0.0205",
    ]);
    assert!(out.status.success(), "{out:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let points = v["points"].as_array().unwrap();
    let q: Vec<f64> = points.iter().map(|p| p["q"].as_f64().unwrap()).collect();
    let border = valve(&["border"]);
    let b: serde_json::Value = serde_json::from_slice(&border.stdout).unwrap();
    assert!((q[1] - b["q_c"].as_f64().unwrap()).abs() < 1e-9, "{q:?}");
    // More precompression needs more flow to keep the valve off the seat.
    assert!(q[0] < q[1] && q[1] < q[2], "{q:?}");
}

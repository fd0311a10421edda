//! The plots of the analysis commands: written, valid SVG, with labelled axes (issue 4).

mod support;

use std::path::Path;
use std::process::Command;

fn valve(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_valve"))
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{args:?}: {out:?}");
    out
}

fn scratch(name: &str) -> support::Scratch {
    support::scratch("plots", name)
}

/// Parses the SVG and returns the text of its `<text>` elements.
fn svg_texts(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    // Something is drawn besides text.
    assert!(
        doc.descendants()
            .any(|n| n.has_tag_name("circle") || n.has_tag_name("polyline")),
        "{path:?} has no data"
    );
    texts
}

fn assert_labels(path: &Path, labels: &[&str]) {
    let texts = svg_texts(path);
    for l in labels {
        assert!(
            texts.iter().any(|t| t == l),
            "{path:?}: no text {l:?} among {texts:?}"
        );
    }
    // Tick labels: numbers on the axes.
    let numbers = texts.iter().filter(|t| t.parse::<f64>().is_ok()).count();
    assert!(numbers >= 4, "{path:?}: only {numbers} numeric tick labels");
}

#[test]
fn family_poincare_and_bifurcation_plots_have_labelled_axes() {
    let dir = scratch("family");
    let family = dir.join("family.svg");
    valve(&["family", "--n", "6", "--plot", family.to_str().unwrap()]);
    assert_labels(&family, &["pump flow q", "stick time", "period"]);

    let section = dir.join("poincare.svg");
    valve(&[
        "poincare",
        "--q",
        "0.022",
        "--transient",
        "5",
        "--samples",
        "20",
        "--plot",
        section.to_str().unwrap(),
    ]);
    assert_labels(&section, &["lift y1", "velocity y2"]);

    let bif = dir.join("bif.svg");
    valve(&[
        "bifurcation",
        "--from",
        "0.0202",
        "--to",
        "0.022",
        "--n",
        "4",
        "--transient",
        "5",
        "--samples",
        "5",
        "--detrend",
        "--plot",
        bif.to_str().unwrap(),
    ]);
    assert_labels(&bif, &["q", "velocity at section − trend", "impacts"]);

    let (map, bif, cobweb) = (
        dir.join("map.svg"),
        dir.join("mapbif.svg"),
        dir.join("cobweb.svg"),
    );
    valve(&[
        "map",
        "--scan",
        "300",
        "--n",
        "20",
        "--cobweb",
        "0,1e-5",
        "--output",
        dir.join("map.json").to_str().unwrap(),
        "--plot-map",
        map.to_str().unwrap(),
        "--plot-bifurcation",
        bif.to_str().unwrap(),
        "--plot-cobweb",
        cobweb.to_str().unwrap(),
    ]);
    assert_labels(&map, &["Δy2", "Π(Δy2)", "measured", "approximation"]);
    assert_labels(&bif, &["q", "Δy2 − ρΔq"]);
    assert_labels(&cobweb, &["Δy2", "Π̃(Δy2 + σΔq) + ρΔq", "diagonal"]);
}

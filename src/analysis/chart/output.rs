//! The chart as files: a CSV of the grid points, a CSV of the per-flow curves, and the SVG
//! chart (regions coloured, the three curves drawn).

use super::{Chart, ChartPoint, FlowSummary, Region};
use crate::analysis::plot::{CategoryMap, Series, Style};

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        String::new()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), num)
}

fn text(s: &Option<String>) -> String {
    s.as_deref().unwrap_or("").replace([',', '\n'], ";")
}

/// The columns of one start's outcome, prefixed.
fn outcome_header(prefix: &str) -> String {
    [
        "class",
        "trend",
        "ratio",
        "amplitude_m",
        "period_returns",
        "period_s",
        "impacts",
        "returns",
        "lift_min_m",
        "lift_max_m",
        "error",
    ]
    .iter()
    .map(|c| format!("{prefix}_{c}"))
    .collect::<Vec<_>>()
    .join(",")
}

fn outcome_row(o: &super::Outcome) -> String {
    [
        o.class.name().to_owned(),
        o.trend.name().to_owned(),
        num(o.ratio),
        num(o.amplitude),
        o.period.map_or(String::new(), |p| p.to_string()),
        opt(o.period_time),
        o.impacts.to_string(),
        o.returns.to_string(),
        num(o.lift_range[0]),
        num(o.lift_range[1]),
        text(&o.error),
    ]
    .join(",")
}

/// One row per grid point (flow fastest): `i_flow,i_length,flow_m3_s,length_m,
/// tank_pressure_pa,region`, then each start's class, trend, amplitude ratio, amplitude,
/// period (returns and seconds), impacts, returns, lift range and error.
pub fn points_csv(chart: &Chart) -> String {
    let nf = chart.spec.flows.n;
    let mut csv = format!(
        "i_flow,i_length,flow_m3_s,length_m,tank_pressure_pa,region,{},{}\n",
        outcome_header("equilibrium"),
        outcome_header("chatter")
    );
    for (i, p) in chart.points.iter().enumerate() {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{}\n",
            i % nf,
            i / nf,
            num(p.flow),
            num(p.length),
            num(p.tank_pressure),
            p.region().name(),
            outcome_row(&p.from_equilibrium),
            outcome_row(&p.from_chatter)
        ));
    }
    csv
}

/// One row per flow: the equilibrium, `L_c` and its frequency, the tank pressure at `L_c`,
/// the grid brackets of the boundaries from rest and from chatter, the bistable lengths, the
/// 3 % length at this flow and at the rated flow, and the Hopf criticality with its exponent.
pub fn flows_csv(chart: &Chart) -> String {
    let mut csv = String::from(
        "flow_m3_s,valve_pressure_pa,lift_m,critical_length_m,critical_frequency_hz,\
         tank_pressure_at_critical_pa,rest_boundary_below_m,rest_boundary_m,\
         chatter_boundary_below_m,chatter_boundary_m,bistable_from_m,bistable_to_m,\
         three_percent_length_m,api_length_m,hopf,hopf_exponent,note\n",
    );
    let pair = |p: Option<[f64; 2]>| match p {
        Some([a, b]) => format!("{},{}", num(a), num(b)),
        None => ",".into(),
    };
    for f in &chart.flows {
        let l = &f.linear;
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            num(f.flow),
            num(l.valve_pressure),
            num(l.lift),
            opt(l.critical_length),
            opt(l.critical_frequency),
            opt(l.tank_pressure_at_critical),
            pair(f.rest_boundary),
            pair(f.chatter_boundary),
            pair(f.bistable),
            num(f.three_percent_length),
            num(chart.api_length),
            f.hopf.as_ref().map_or(",".into(), |h| format!(
                "{},{}",
                h.criticality.name(),
                num(h.exponent)
            )),
            text(&l.note)
        ));
    }
    csv
}

/// Fill colours of the regions, in the order of [`Region::ALL`].
pub const COLOURS: [(u8, u8, u8); 6] = [
    (178, 223, 138),
    (253, 191, 111),
    (166, 206, 227),
    (31, 120, 180),
    (202, 178, 214),
    (200, 200, 200),
];

fn region_code(p: &ChartPoint) -> usize {
    Region::ALL
        .iter()
        .position(|r| *r == p.region())
        .unwrap_or(Region::ALL.len() - 1)
}

/// The midpoint of a grid bracket.
fn middle(b: Option<[f64; 2]>) -> Option<f64> {
    b.map(|[a, b]| 0.5 * (a + b))
}

/// The chart figure: flow (l/s) across, pipe length (m) up; the regions, `L_c(Q)`, the
/// nonlinear boundary (the chatter start's, midway in its grid bracket) and the 3 % line.
pub fn figure(chart: &Chart, title: &str) -> CategoryMap {
    let lps = |q: f64| q * 1e3;
    let curve = |f: &dyn Fn(&FlowSummary) -> Option<f64>| -> Vec<(f64, f64)> {
        chart
            .flows
            .iter()
            .filter_map(|s| f(s).map(|l| (lps(s.flow), l)))
            .collect()
    };
    let (lo, hi) = (chart.spec.lengths.from, chart.spec.lengths.to);
    let in_range = |l: f64| (lo..=hi).contains(&l).then_some(l);
    let mut overlay = vec![
        Series::new(
            Style::Line,
            curve(&|s| s.linear.critical_length.and_then(in_range)),
        )
        .labelled("linear critical length L_c(Q)"),
        Series::new(Style::Line, curve(&|s| middle(s.chatter_boundary)))
            .labelled("nonlinear boundary (from chatter)"),
    ];
    if let Some(l) = in_range(chart.api_length) {
        overlay.push(
            Series::new(
                Style::Line,
                vec![
                    (lps(chart.spec.flows.from), l),
                    (lps(chart.spec.flows.to), l),
                ],
            )
            .labelled("API 520 3 % length at rated flow"),
        );
    }
    CategoryMap {
        title: title.to_owned(),
        x_label: "flow Q [l/s]".into(),
        y_label: "pipe length L [m]".into(),
        xs: chart.spec.flows.values().into_iter().map(lps).collect(),
        ys: chart.spec.lengths.values(),
        cells: chart.points.iter().map(region_code).collect(),
        categories: Region::ALL
            .iter()
            .zip(COLOURS)
            .map(|(r, c)| (r.label().to_owned(), c))
            .collect(),
        overlay: overlay
            .into_iter()
            .filter(|s| !s.points.is_empty())
            .collect(),
    }
}

//! The stability chart from Python (`relief_valve.chart`): the chart of
//! `relief_valve::analysis::chart` (`valve chart`) for an SI valve file and a pipe file, on
//! all cores (rayon) or point chunks at a time (one Dask task each). A chunk's points come back
//! as plain tuples of Python floats and ints, which pickle keeps exact, so the chart assembled
//! from chunks is the local chart bit for bit.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use relief_valve::analysis::chart::output::{flows_csv, points_csv};
use relief_valve::analysis::chart::{
    Chart, ChartAxis, ChartPoint, ChartSpec, Outcome, RegimeClass, RunOptions, Trend, chart, hopf,
    linear, point, summarise,
};
use relief_valve::hydraulics::pipe_file::PipeSpec;
use relief_valve::hydraulics::valve_file::SiFile;

fn invalid(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A chart as the Python layer passes it: plain values, so that a Dask task carries it.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct ChartSpecIn {
    /// The SI valve file's text, and whether it is JSON (else TOML).
    valve: (String, bool),
    /// The pipe file's text, and whether it is JSON (else TOML).
    pipe: (String, bool),
    flows: (f64, f64, usize),
    lengths: (f64, f64, usize),
    rated_flow: Option<f64>,
    kick: f64,
    steps_per_delay: usize,
    cycles: f64,
    hopf: bool,
}

fn parse<T: serde::de::DeserializeOwned>(what: &str, (text, json): &(String, bool)) -> PyResult<T> {
    let parsed = if *json {
        serde_json::from_str(text).map_err(|e| e.to_string())
    } else {
        toml::from_str(text).map_err(|e| e.to_string())
    };
    parsed.map_err(|e| invalid(format!("{what}: {e}")))
}

impl ChartSpecIn {
    /// The library's spec, the files parsed and checked as `valve chart` checks them.
    fn build(&self) -> PyResult<ChartSpec> {
        let file: SiFile = parse("valve", &self.valve)?;
        let (vv, _) = file
            .volume_valve()
            .map_err(|e| invalid(format!("valve: {e}")))?;
        let pipe: PipeSpec = parse("pipe", &self.pipe)?;
        pipe.validate().map_err(|e| invalid(format!("pipe: {e}")))?;
        let axis = |(from, to, n): (f64, f64, usize)| ChartAxis { from, to, n };
        Ok(ChartSpec {
            valve: vv.valve,
            pipe,
            flows: axis(self.flows),
            lengths: axis(self.lengths),
            rated_flow: self.rated_flow.unwrap_or(self.flows.1),
            run: RunOptions {
                kick: self.kick,
                steps_per_delay: self.steps_per_delay,
                cycles: self.cycles,
                ..RunOptions::default()
            },
            hopf: self.hopf,
        })
    }
}

/// One start's outcome as a tuple (class, trend, ratio, amplitude, period, period_s,
/// impacts, returns, lift_min, lift_max, duration, error).
type OutcomeTuple = (
    String,
    String,
    f64,
    f64,
    Option<usize>,
    Option<f64>,
    u64,
    usize,
    f64,
    f64,
    f64,
    Option<String>,
);
/// One point as a tuple (flow, length, tank pressure, from the equilibrium, from chatter).
type PointTuple = (f64, f64, f64, OutcomeTuple, OutcomeTuple);

const CLASSES: [RegimeClass; 5] = [
    RegimeClass::Stable,
    RegimeClass::Flutter,
    RegimeClass::Chatter,
    RegimeClass::OnStop,
    RegimeClass::Unresolved,
];
const TRENDS: [Trend; 4] = [Trend::Decaying, Trend::Steady, Trend::Growing, Trend::None];

fn outcome_out(o: &Outcome) -> OutcomeTuple {
    (
        o.class.name().to_owned(),
        o.trend.name().to_owned(),
        o.ratio,
        o.amplitude,
        o.period,
        o.period_time,
        o.impacts,
        o.returns,
        o.lift_range[0],
        o.lift_range[1],
        o.duration,
        o.error.clone(),
    )
}

fn outcome_in(t: OutcomeTuple) -> PyResult<Outcome> {
    let class = CLASSES
        .into_iter()
        .find(|c| c.name() == t.0)
        .ok_or_else(|| invalid(format!("unknown regime class {:?}", t.0)))?;
    let trend = TRENDS
        .into_iter()
        .find(|c| c.name() == t.1)
        .ok_or_else(|| invalid(format!("unknown trend {:?}", t.1)))?;
    Ok(Outcome {
        class,
        trend,
        ratio: t.2,
        amplitude: t.3,
        period: t.4,
        period_time: t.5,
        impacts: t.6,
        returns: t.7,
        lift_range: [t.8, t.9],
        duration: t.10,
        error: t.11,
    })
}

fn point_out(p: &ChartPoint) -> PointTuple {
    (
        p.flow,
        p.length,
        p.tank_pressure,
        outcome_out(&p.from_equilibrium),
        outcome_out(&p.from_chatter),
    )
}

/// Checks a chart (files, axes, options, every flow's equilibrium, its size unless forced)
/// without simulating; the number of points.
#[pyfunction]
fn check_chart(spec: ChartSpecIn, force: bool) -> PyResult<usize> {
    let spec = spec.build()?;
    spec.validate(force).map_err(invalid)?;
    Ok(spec.len())
}

/// The points `start..stop` (flow fastest), on the calling thread (one Dask task).
#[pyfunction]
fn chart_chunk(
    py: Python<'_>,
    spec: ChartSpecIn,
    start: usize,
    stop: usize,
) -> PyResult<Vec<PointTuple>> {
    let spec = spec.build()?;
    spec.validate(true).map_err(invalid)?;
    if !(start <= stop && stop <= spec.len()) {
        return Err(invalid(format!(
            "chunk {start}..{stop} is outside the chart's {} points",
            spec.len()
        )));
    }
    Ok(py.detach(|| (start..stop).map(|i| point_out(&point(&spec, i))).collect()))
}

/// The point and curve CSVs of a chart (as `valve chart --output --curves` writes them).
fn csvs(c: &Chart) -> (String, String) {
    (points_csv(c), flows_csv(c))
}

/// The whole chart on all cores (rayon, GIL released): its point and curve CSVs.
#[pyfunction]
fn chart_local(py: Python<'_>, spec: ChartSpecIn, force: bool) -> PyResult<(String, String)> {
    let spec = spec.build()?;
    let c = py
        .detach(|| chart(&spec, force, &|_| {}))
        .map_err(invalid)?;
    Ok(csvs(&c))
}

/// The chart from its points (all of them, in grid order, as the chunks return them): the
/// per-flow linear analysis, summaries and Hopf runs as `chart` computes them; the CSVs.
#[pyfunction]
fn chart_assemble(
    py: Python<'_>,
    spec: ChartSpecIn,
    points: Vec<PointTuple>,
) -> PyResult<(String, String)> {
    let spec = spec.build()?;
    spec.validate(true).map_err(invalid)?;
    if points.len() != spec.len() {
        return Err(invalid(format!(
            "{} points for a chart of {}",
            points.len(),
            spec.len()
        )));
    }
    let points = points
        .into_iter()
        .map(|(flow, length, tank_pressure, e, c)| {
            Ok(ChartPoint {
                flow,
                length,
                tank_pressure,
                from_equilibrium: outcome_in(e)?,
                from_chatter: outcome_in(c)?,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let c = py.detach(|| {
        let linear: Vec<_> = (0..spec.flows.n)
            .map(|i| linear::flow_critical(&spec, spec.flows.value(i)))
            .collect();
        let mut flows = summarise(&spec, &points, linear);
        if spec.hopf {
            for f in flows.iter_mut() {
                f.hopf = hopf::criticality(&spec, &f.linear);
            }
        }
        Chart {
            spec,
            flows,
            points,
            api_length: linear::three_percent_length(&spec, spec.rated_flow),
        }
    });
    Ok(csvs(&c))
}

/// Adds the chart functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_chart, m)?)?;
    m.add_function(wrap_pyfunction!(chart_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(chart_local, m)?)?;
    m.add_function(wrap_pyfunction!(chart_assemble, m)?)?;
    Ok(())
}

//! `relief_valve._native`: the Rust library seen from Python. Only translation lives here —
//! Python dicts in, the library's types through, columns of little-endian bytes out (the Python
//! layer views them as NumPy arrays without copying or rounding). Every long call releases the
//! GIL. Bad input raises `ValueError` with the library's message (the one `valve` prints);
//! a failed simulation raises `RuntimeError`. The Python layer (`relief_valve/_args.py`)
//! checks every argument's type, count and size bound, and the domains the library has no
//! validator for, before it calls in here.

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::todo)
)]

mod cancel;
mod chart;
mod convert;
mod maps_si;
mod si;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use relief_valve::analysis::bifurcation::{Sweep, sweep};
use relief_valve::analysis::border::find_border;
use relief_valve::analysis::equilibrium::shaped_equilibrium;
use relief_valve::analysis::orbit::measure_orbit;
use relief_valve::analysis::plot::{Series, render_category_map};
use relief_valve::analysis::poincare::{ReturnOptions, THESIS_SECTION, poincare as section_points};
use relief_valve::analysis::regime::{RegimeKind, RegimeOptions, classify};
use relief_valve::analysis::regime_map::{
    COLOURS, MAX_POINTS_UNFORCED, check_map, complete_chatter_edge, figure, map_chunk, to_csv,
};
use relief_valve::model::hybrid_model::Side;
use relief_valve::model::{LIFT, PRESSURE, ReliefValve, State, VELOCITY, ValveParams, ValveShape};
use relief_valve::sim::{Event, EventKind, Mode, Observer, Simulator};

use convert::{Columns, MapSpec, ParamsIn, RegimeIn, SolverIn, param_named, regimes_from};

fn invalid(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn failed(e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(e.to_string())
}

/// The defaults of every parameter and option, and the regime kinds: the one source of the
/// Python layer's defaults.
#[pyfunction]
fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let p = ValveParams::default();
    let s = SolverIn::default();
    let r = RegimeOptions::default();
    let d = PyDict::new(py);
    let params = PyDict::new(py);
    params.set_item("q", p.q)?;
    params.set_item("delta", p.delta)?;
    params.set_item("r", p.r)?;
    params.set_item("kappa", p.kappa)?;
    params.set_item("beta", p.beta)?;
    params.set_item("eps", p.bypass_tolerance)?;
    let shape = ValveShape::THESIS;
    params.set_item("max_lift", shape.max_lift)?;
    params.set_item("stop_restitution", shape.stop_restitution)?;
    params.set_item("area_coefficients", shape.area_coefficients.to_vec())?;
    params.set_item("area_cap", shape.area_cap)?;
    params.set_item("discharge_coefficients", shape.discharge_factors.to_vec())?;
    d.set_item("params", params)?;
    d.set_item("mode_names", MODE_NAMES)?;
    let solver = PyDict::new(py);
    solver.set_item("rtol", s.rtol)?;
    solver.set_item("atol", s.atol)?;
    solver.set_item("method", s.method)?;
    solver.set_item("bypass", s.bypass)?;
    solver.set_item("settle_speed", s.settle_speed)?;
    d.set_item("solver", solver)?;
    let regime = PyDict::new(py);
    regime.set_item("section", r.section)?;
    regime.set_item("transient", r.returns.transient)?;
    regime.set_item("samples", r.returns.samples)?;
    regime.set_item("max_return_time", r.returns.max_return_time)?;
    regime.set_item("tol", r.tol)?;
    regime.set_item("max_period", r.max_period)?;
    d.set_item("regime", regime)?;
    let returns = ReturnOptions::default();
    d.set_item("transient", returns.transient)?;
    d.set_item("samples", returns.samples)?;
    d.set_item("max_return_time", returns.max_return_time)?;
    d.set_item("thesis_section", THESIS_SECTION)?;
    d.set_item("max_points_unforced", MAX_POINTS_UNFORCED)?;
    let kinds = PyList::empty(py);
    for (k, c) in RegimeKind::ALL.iter().zip(COLOURS) {
        kinds.append((k.code(), k.name(), k.label(), c))?;
    }
    d.set_item("regime_kinds", kinds)?;
    d.set_item(
        "event_kinds",
        [
            EventKind::Impact,
            EventKind::Bypass,
            EventKind::Settle,
            EventKind::Release,
        ]
        .map(EventKind::name),
    )?;
    Ok(d)
}

/// Refuses parameters outside their domain (`Params` checks itself when built).
#[pyfunction]
fn check_params(params: ParamsIn) -> PyResult<()> {
    params.relief_valve().map(|_| ())
}

/// Refuses solver options a run cannot use (`Solver` checks itself when built).
#[pyfunction]
fn check_solver(solver: SolverIn) -> PyResult<()> {
    solver.options().map(|_| ())
}

/// Refuses regime options that cannot classify anything (`RegimeOptions` checks itself).
#[pyfunction]
fn check_regime_options(options: RegimeIn) -> PyResult<()> {
    options.options().map(|_| ())
}

/// Refuses return options a section run cannot use, before any simulation.
#[pyfunction]
fn check_returns(transient: usize, samples: usize, max_return_time: f64) -> PyResult<()> {
    returns(transient, samples, max_return_time).map(|_| ())
}

fn event_code(kind: EventKind) -> u8 {
    match kind {
        EventKind::Impact => 0,
        EventKind::Bypass => 1,
        EventKind::Settle => 2,
        EventKind::Release => 3,
    }
}

/// The samples' modes by their code: flight, resting on the seat, resting on the stop (the
/// names `valve simulate` writes).
const MODE_NAMES: [&str; 3] = ["flight", "stick", "stick at stop"];

/// The code of a sample's mode: resting on the stop is told from resting on the seat by the
/// lift, which the simulator puts exactly on the surface it rests on (0 on the seat).
fn mode_code(mode: Mode, y: &State<3>) -> u8 {
    match mode {
        Mode::Flight => 0,
        Mode::Stick if y[LIFT] > 0.0 => 2,
        Mode::Stick => 1,
    }
}

/// Samples and events of a run, as `valve simulate` writes them. It keeps at most
/// `max_events` events (none when 0) and ends the run when there would be more.
#[derive(Default)]
struct Recorder {
    valve: ReliefValve,
    max_events: usize,
    too_many_events: bool,
    time: Vec<f64>,
    state: [Vec<f64>; 3],
    flow: Vec<f64>,
    mode: Vec<u8>,
    event_time: Vec<f64>,
    event_kind: Vec<u8>,
    /// 0 at the seat, 1 at the stop.
    event_surface: Vec<u8>,
    event_state: [Vec<f64>; 3],
}

impl Observer<3> for Recorder {
    fn on_event(&mut self, e: &Event<3>) {
        if self.max_events == 0 || self.too_many_events {
            return;
        }
        if self.event_time.len() == self.max_events {
            self.too_many_events = true;
            return;
        }
        self.event_time.push(e.time);
        self.event_kind.push(event_code(e.kind));
        self.event_surface.push(u8::from(e.side == Side::Upper));
        for (c, v) in self.event_state.iter_mut().zip([LIFT, VELOCITY, PRESSURE]) {
            c.push(e.before[v]);
        }
    }

    fn on_sample(&mut self, t: f64, y: &State<3>, mode: Mode) {
        self.time.push(t);
        for (c, v) in self.state.iter_mut().zip([LIFT, VELOCITY, PRESSURE]) {
            c.push(y[v]);
        }
        self.flow.push(self.valve.valve_flow(y));
        self.mode.push(mode_code(mode, y));
    }

    fn done(&self) -> bool {
        self.too_many_events
    }
}

/// A run from `initial` (default release) to `t_end`, sampled every `dt` (no samples if None),
/// keeping at most `max_events` events (none if 0).
#[pyfunction]
#[pyo3(signature = (params, solver, t_end, dt, initial, max_events))]
fn simulate<'py>(
    py: Python<'py>,
    params: ParamsIn,
    solver: SolverIn,
    t_end: f64,
    dt: Option<f64>,
    initial: Option<(f64, f64, f64)>,
    max_events: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let valve = params.relief_valve()?;
    let options = solver.options()?;
    let start = initial.map_or_else(
        || State::<3>::from(valve.params.release_state()),
        |(l, v, pr)| State::<3>::new(l, v, pr),
    );
    // The parameters and options were checked by the Python layer: what is refused here is
    // the initial state.
    let mut sim =
        Simulator::new(valve, 0.0, start, options).map_err(|e| invalid(format!("initial: {e}")))?;
    let (rec, outcome) = py.detach(move || {
        let mut rec = Recorder {
            valve,
            max_events,
            ..Recorder::default()
        };
        let outcome = match dt {
            Some(dt) => sim.advance_sampled(t_end, dt, &mut rec),
            None => sim.advance_to(t_end, &mut rec),
        };
        (rec, outcome.map(|()| sim))
    });
    let sim = outcome.map_err(failed)?;
    if rec.too_many_events {
        return Err(invalid(format!(
            "t_end: the run made more than {max_events} events (the most a run keeps) by t = {}; \
             simulate a shorter time, or pass events=False to keep only the counts",
            sim.time()
        )));
    }
    let d = PyDict::new(py);
    let [lift, velocity, pressure] = &rec.state;
    let samples = Columns::default()
        .f64("time", &rec.time)
        .f64("lift", lift)
        .f64("velocity", velocity)
        .f64("pressure", pressure)
        .f64("valve_flow", &rec.flow)
        .u8("mode", &rec.mode);
    d.set_item("samples", samples.into_py(py)?)?;
    let [lift, velocity, pressure] = &rec.event_state;
    let events = Columns::default()
        .f64("time", &rec.event_time)
        .u8("kind", &rec.event_kind)
        .u8("surface", &rec.event_surface)
        .f64("lift", lift)
        .f64("velocity", velocity)
        .f64("pressure", pressure);
    d.set_item("events", events.into_py(py)?)?;
    let c = sim.counts();
    let counts = PyDict::new(py);
    counts.set_item("impacts", c.impacts)?;
    counts.set_item("bypasses", c.bypasses)?;
    counts.set_item("settles", c.settles)?;
    counts.set_item("releases", c.releases)?;
    counts.set_item("steps", c.steps)?;
    counts.set_item("rejected_steps", c.rejected_steps)?;
    counts.set_item("evaluations", c.evaluations)?;
    d.set_item("counts", counts)?;
    let y = sim.state();
    d.set_item("final_time", sim.time())?;
    d.set_item("final_state", (y[LIFT], y[VELOCITY], y[PRESSURE]))?;
    let at_stop = sim.mode() == Mode::Stick && sim.contact() == Side::Upper;
    d.set_item(
        "final_mode",
        if at_stop {
            MODE_NAMES[2]
        } else {
            sim.mode().name()
        },
    )?;
    Ok(d)
}

/// The free-flight equilibrium of a valve (with its shape), its Jacobian's eigenvalues and
/// their classification, as `valve equilibrium` prints them.
#[pyfunction]
fn equilibrium<'py>(py: Python<'py>, params: ParamsIn) -> PyResult<Bound<'py, PyDict>> {
    let valve = params.relief_valve()?;
    valve.params.check_scale().map_err(invalid)?;
    let e = shaped_equilibrium(&valve);
    let d = PyDict::new(py);
    d.set_item("lift", e.lift)?;
    d.set_item("velocity", e.velocity)?;
    d.set_item("pressure", e.pressure)?;
    d.set_item("on_stop", e.on_stop)?;
    d.set_item("jacobian", e.jacobian.map(|row| row.to_vec()).to_vec())?;
    d.set_item(
        "eigenvalues",
        e.eigenvalues
            .iter()
            .map(|z| (z[0], z[1]))
            .collect::<Vec<_>>(),
    )?;
    d.set_item("saddle_focus", e.saddle_focus)?;
    d.set_item("shilnikov", e.shilnikov)?;
    d.set_item("shilnikov_ratio", e.shilnikov_ratio)?;
    d.set_item("saddle_quantity", e.saddle_quantity)?;
    Ok(d)
}

/// The dimensionless valve of an SI parameter file's text (TOML, or JSON when `json`): its
/// parameters (the dict of `Params`), scales, initial state in model units, and the stop's
/// flow (m³/s) when it has a stop.
#[pyfunction]
fn si_valve<'py>(py: Python<'py>, text: &str, json: bool) -> PyResult<Bound<'py, PyDict>> {
    let s = si::SiValve::read(text, json)?;
    let (p, shape) = (s.valve.params, s.valve.shape());
    let params = PyDict::new(py);
    params.set_item("q", p.q)?;
    params.set_item("delta", p.delta)?;
    params.set_item("r", p.r)?;
    params.set_item("kappa", p.kappa)?;
    params.set_item("beta", p.beta)?;
    params.set_item("eps", p.bypass_tolerance)?;
    params.set_item("max_lift", shape.max_lift)?;
    params.set_item("stop_restitution", shape.stop_restitution)?;
    params.set_item("area_coefficients", shape.area_coefficients.to_vec())?;
    params.set_item("area_cap", shape.area_cap)?;
    params.set_item("discharge_coefficients", shape.discharge_factors.to_vec())?;
    let scales = PyDict::new(py);
    let sc = s.scales;
    scales.set_item("x_ref", sc.x_ref)?;
    scales.set_item("t_ref", sc.t_ref)?;
    scales.set_item("p_ref", sc.p_ref)?;
    scales.set_item("q_ref", sc.q_ref)?;
    scales.set_item("v_ref", sc.v_ref())?;
    let d = PyDict::new(py);
    d.set_item("params", params)?;
    d.set_item("scales", scales)?;
    d.set_item("initial", s.initial)?;
    d.set_item("stop_flow", s.stop_flow())?;
    Ok(d)
}

/// The static characteristic of an SI parameter file's valve at the pump flows `flows`
/// (m³/s), as `valve characteristic` computes it: columns flow, lift, gauge_pressure (SI),
/// on_stop, and the eigenvalues' real and imaginary parts (1/s; NaN on the stop).
#[pyfunction]
fn characteristic<'py>(
    py: Python<'py>,
    text: &str,
    json: bool,
    flows: Vec<f64>,
) -> PyResult<Bound<'py, PyList>> {
    let s = si::SiValve::read(text, json)?;
    let points = py.detach(|| {
        flows
            .iter()
            .map(|&q| s.characteristic_point(q))
            .collect::<PyResult<Vec<_>>>()
    })?;
    let col = |f: &dyn Fn(&si::CharacteristicSi) -> f64| points.iter().map(f).collect::<Vec<_>>();
    let eig = |k: usize, part: usize| {
        col(&|p: &si::CharacteristicSi| {
            p.eigenvalues
                .as_ref()
                .and_then(|ev| ev.get(k))
                .map_or(f64::NAN, |z| z[part])
        })
    };
    let mut c = Columns::default()
        .f64("flow", &col(&|p| p.flow))
        .f64("lift", &col(&|p| p.lift))
        .f64("gauge_pressure", &col(&|p| p.pressure))
        .bool(
            "on_stop",
            &points.iter().map(|p| p.on_stop).collect::<Vec<_>>(),
        );
    for k in 0..3 {
        c = c
            .f64(&format!("eig{}_re", k + 1), &eig(k, 0))
            .f64(&format!("eig{}_im", k + 1), &eig(k, 1));
    }
    c.into_py(py)
}

/// The complete-chatter orbit from release to release (`valve orbit`).
#[pyfunction]
fn orbit<'py>(
    py: Python<'py>,
    params: ParamsIn,
    solver: SolverIn,
    max_time: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params.valve()?;
    let options = solver.options()?;
    let o = py
        .detach(|| measure_orbit(&p, &options, max_time))
        .map_err(failed)?;
    let d = PyDict::new(py);
    let kind = match o.kind {
        relief_valve::analysis::orbit::OrbitKind::CompleteChatter => "complete_chatter",
        relief_valve::analysis::orbit::OrbitKind::NoCompleteChatter => "no_complete_chatter",
    };
    d.set_item("kind", kind)?;
    d.set_item("period", o.period)?;
    d.set_item("stick_time", o.stick_time)?;
    d.set_item("impacts", o.impacts)?;
    d.set_item("bypass_time", o.bypass_time)?;
    d.set_item("chatter_end_time", o.chatter_end_time)?;
    d.set_item("max_lift", o.max_lift)?;
    d.set_item("pressure_min", o.pressure_min)?;
    d.set_item("pressure_max", o.pressure_max)?;
    Ok(d)
}

/// The border orbit `q_c` by bisection in `[q_lo, q_hi]` (`valve border`).
#[pyfunction]
fn border<'py>(
    py: Python<'py>,
    params: ParamsIn,
    solver: SolverIn,
    section: f64,
    q_lo: f64,
    q_hi: f64,
    tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params.valve()?;
    let options = solver.options()?;
    let b = py
        .detach(|| find_border(&p, &options, section, q_lo, q_hi, tol))
        .map_err(convert::analysis_error)?;
    let d = PyDict::new(py);
    d.set_item("q_c", b.q_c)?;
    d.set_item("bracket", (b.q_lo, b.q_hi))?;
    d.set_item("iterations", b.iterations)?;
    d.set_item("tolerance", b.tolerance)?;
    d.set_item("stick_time_lo", b.lo.stick_time)?;
    d.set_item("impacts_lo", b.lo.impacts)?;
    d.set_item("impacts_hi", b.hi.impacts)?;
    d.set_item(
        "section_point",
        (b.lo.section_time, b.lo.section_lift, b.lo.section_velocity),
    )?;
    Ok(d)
}

fn returns(transient: usize, samples: usize, max_return_time: f64) -> PyResult<ReturnOptions> {
    if samples == 0 {
        return Err(invalid("samples must be at least 1"));
    }
    let r = ReturnOptions {
        transient,
        samples,
        max_return_time,
    };
    r.validate()
        .map_err(|e| convert::analysis_error(e.into()))?;
    Ok(r)
}

/// The kept crossings of the falling section `pressure = section` (`valve poincare`).
#[pyfunction]
#[pyo3(signature = (params, solver, section, transient, samples, max_return_time))]
fn poincare<'py>(
    py: Python<'py>,
    params: ParamsIn,
    solver: SolverIn,
    section: f64,
    transient: usize,
    samples: usize,
    max_return_time: f64,
) -> PyResult<Bound<'py, PyList>> {
    let p = params.valve()?;
    let options = solver.options()?;
    let r = returns(transient, samples, max_return_time)?;
    let points = py
        .detach(|| section_points(&p, &options, section, &r))
        .map_err(convert::analysis_error)?;
    Columns::section_points(&points, None).into_py(py)
}

/// The points of a diagram and the values that failed, with their errors.
type Diagram<'py> = (Bound<'py, PyList>, Vec<(f64, String)>);

/// Brute-force bifurcation diagram over `values` of one parameter (`valve bifurcation`):
/// every kept point with its parameter value, and the failed values with their errors.
#[pyfunction]
#[pyo3(signature = (params, solver, param, values, section, transient, samples, max_return_time, continuation, chains))]
#[allow(clippy::too_many_arguments)]
fn bifurcation<'py>(
    py: Python<'py>,
    params: ParamsIn,
    solver: SolverIn,
    param: &str,
    values: Vec<f64>,
    section: f64,
    transient: usize,
    samples: usize,
    max_return_time: f64,
    continuation: bool,
    chains: usize,
) -> PyResult<Diagram<'py>> {
    if values.is_empty() {
        return Err(invalid("no values to sweep"));
    }
    if chains == 0 {
        return Err(invalid("chains must be at least 1"));
    }
    let base = params.valve()?;
    let options = solver.options()?;
    let param = param_named(param)?;
    for &v in &values {
        param.set(&base, v).validate().map_err(invalid)?;
    }
    let spec = Sweep {
        param,
        values,
        section,
        returns: returns(transient, samples, max_return_time)?,
        continuation,
        chains,
    };
    let columns = py.detach(|| sweep(&base, &options, &spec, true, &|| {}));
    let failures = columns
        .iter()
        .filter_map(|c| c.error.clone().map(|e| (c.value, e)))
        .collect();
    let mut value = Vec::new();
    let mut points = Vec::new();
    for c in &columns {
        value.extend(std::iter::repeat_n(c.value, c.points.len()));
        points.extend_from_slice(&c.points);
    }
    Ok((
        Columns::section_points(&points, Some(&value)).into_py(py)?,
        failures,
    ))
}

/// The regime of one point.
#[pyfunction]
fn regime<'py>(
    py: Python<'py>,
    params: ParamsIn,
    solver: SolverIn,
    options: RegimeIn,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params.valve()?;
    let sim = solver.options()?;
    let o = options.options()?;
    let r = py.detach(|| classify(&p, &sim, &o));
    let d = PyDict::new(py);
    d.set_item("kind", r.kind.name())?;
    d.set_item("code", r.kind.code())?;
    d.set_item("period", r.period)?;
    d.set_item("impacts", r.impacts)?;
    d.set_item("distinct_points", r.distinct_points)?;
    d.set_item("error", r.error)?;
    Ok(d)
}

/// Checks a map (grid, every point's parameters, options) without simulating.
#[pyfunction]
fn check_regime_map(spec: MapSpec, force: bool) -> PyResult<usize> {
    let (plane, grid) = spec.build()?;
    check_map(&plane, &grid, force).map_err(invalid)?;
    Ok(grid.len())
}

/// The regimes of points `start..stop` of a map, on the calling thread (one Dask task).
#[pyfunction]
fn regime_chunk<'py>(
    py: Python<'py>,
    spec: MapSpec,
    start: usize,
    stop: usize,
) -> PyResult<Bound<'py, PyList>> {
    let (plane, grid) = spec.build()?;
    if !(start <= stop && stop <= grid.len()) {
        return Err(invalid(format!(
            "chunk {start}..{stop} is outside the map's {} points",
            grid.len()
        )));
    }
    check_map(&plane, &grid, true).map_err(invalid)?;
    let regimes = py.detach(|| map_chunk(&plane, &grid, start..stop));
    Columns::regimes(&regimes).into_py(py)
}

/// The border orbit `q_c(δ)` at `n` rows of a (q, δ) map spread over its δ axis, bracketed
/// by its q range, with where the map's complete chatter ends in each row: a list of dicts
/// `iy, delta, q_c, error, map_edge (q_lo, q_hi), on_edge`.
#[pyfunction]
fn border_curve<'py>(
    py: Python<'py>,
    spec: MapSpec,
    columns: &Bound<'py, PyDict>,
    n: usize,
) -> PyResult<Bound<'py, PyList>> {
    let (plane, grid) = spec.build()?;
    check_map(&plane, &grid, true).map_err(invalid)?;
    let regimes = regimes_from(columns, grid.len())?;
    let curve = py
        .detach(|| relief_valve::analysis::regime_map::border_curve(&plane, &grid, n))
        .map_err(convert::analysis_error)?;
    let out = PyList::empty(py);
    for b in curve {
        let edge = complete_chatter_edge(&grid, &regimes, b.iy);
        let d = PyDict::new(py);
        d.set_item("iy", b.iy)?;
        d.set_item("delta", b.delta)?;
        d.set_item("q_c", b.q_c)?;
        d.set_item("error", b.error)?;
        d.set_item("map_edge", edge)?;
        d.set_item(
            "on_edge",
            b.q_c.zip(edge).map(|(q, (lo, hi))| lo <= q && q <= hi),
        )?;
        out.append(d)?;
    }
    Ok(out)
}

/// The values on the two axes of a map, as the map computes them.
#[pyfunction]
fn regime_map_axes(spec: MapSpec) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let (_, grid) = spec.build()?;
    Ok((grid.x.values(), grid.y.values()))
}

/// The chunks of a map of `points` points, as `(start, stop)` pairs.
#[pyfunction]
fn chunk_ranges(points: usize) -> Vec<(usize, usize)> {
    relief_valve::analysis::regime_map::chunk_ranges(points)
        .into_iter()
        .map(|r| (r.start, r.end))
        .collect()
}

/// The whole map on all cores (rayon); `progress(points_done)` is called after each chunk. An
/// exception the callback raises ends the map (the chunks not yet started are skipped) and
/// is raised here.
#[pyfunction]
#[pyo3(signature = (spec, force, progress=None))]
fn regime_map<'py>(
    py: Python<'py>,
    spec: MapSpec,
    force: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let (plane, grid) = spec.build()?;
    let regimes = crate::cancel::map_with_progress(py, &plane, &grid, force, progress)?;
    Columns::regimes(&regimes).into_py(py)
}

/// The CSV of a map from its columns (as `valve regimes --output` writes it).
#[pyfunction]
fn regime_map_csv(spec: MapSpec, columns: &Bound<'_, PyDict>) -> PyResult<String> {
    let (_, grid) = spec.build()?;
    let regimes = regimes_from(columns, grid.len())?;
    Ok(to_csv(&grid, &regimes))
}

/// The SVG of a map from its columns, with an optional labelled curve over it.
#[pyfunction]
#[pyo3(signature = (spec, columns, curve=None, label=None))]
fn regime_map_svg(
    spec: MapSpec,
    columns: &Bound<'_, PyDict>,
    curve: Option<Vec<(f64, f64)>>,
    label: Option<String>,
) -> PyResult<String> {
    let (_, grid) = spec.build()?;
    let regimes = regimes_from(columns, grid.len())?;
    let label = label.unwrap_or_default();
    let mut map = figure(&grid, &regimes, None);
    if let Some(points) = curve {
        let series = Series::new(relief_valve::analysis::plot::Style::Line, points);
        map.overlay.push(if label.is_empty() {
            series
        } else {
            series.labelled(label)
        });
    }
    render_category_map(&map, 1000, 760).map_err(failed)
}

/// `target/fmu` of the checkout this module was built from (or of its `CARGO_TARGET_DIR`).
fn build_fmu_dir() -> String {
    let target = option_env!("CARGO_TARGET_DIR")
        .map(String::from)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../target").into());
    let target = std::path::Path::new(&target);
    let target = if target.is_absolute() {
        target.to_path_buf()
    } else {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(target)
    };
    let target = target.canonicalize().unwrap_or(target);
    target.join("fmu").to_string_lossy().into_owned()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BUILD_FMU_DIR", build_fmu_dir())?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(check_params, m)?)?;
    m.add_function(wrap_pyfunction!(check_solver, m)?)?;
    m.add_function(wrap_pyfunction!(check_regime_options, m)?)?;
    m.add_function(wrap_pyfunction!(check_returns, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(si_valve, m)?)?;
    m.add_function(wrap_pyfunction!(characteristic, m)?)?;
    m.add_function(wrap_pyfunction!(orbit, m)?)?;
    m.add_function(wrap_pyfunction!(border, m)?)?;
    m.add_function(wrap_pyfunction!(poincare, m)?)?;
    m.add_function(wrap_pyfunction!(bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(regime, m)?)?;
    m.add_function(wrap_pyfunction!(check_regime_map, m)?)?;
    m.add_function(wrap_pyfunction!(regime_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(chunk_ranges, m)?)?;
    m.add_function(wrap_pyfunction!(regime_map_axes, m)?)?;
    m.add_function(wrap_pyfunction!(border_curve, m)?)?;
    m.add_function(wrap_pyfunction!(regime_map, m)?)?;
    m.add_function(wrap_pyfunction!(regime_map_csv, m)?)?;
    m.add_function(wrap_pyfunction!(regime_map_svg, m)?)?;
    maps_si::register(m)?;
    chart::register(m)?;
    Ok(())
}

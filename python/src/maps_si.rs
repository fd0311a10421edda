//! The SI regime plane from Python (`relief_valve.si_regime_map`): the valve of an SI
//! parameter file over pump flow × set pressure, each point mapped by the exact scaling onto
//! the dimensionless model and classified there (the library's `SiPlane`, as
//! `valve regimes --params FILE --x flow --y set_pressure` runs it). A map's spec is plain
//! values (the file's text, the axes, the solver and regime options), so that a Dask task
//! carries it; chunks and their order are the library's, so every backend gives the same
//! bits.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use relief_valve::analysis::plot::render_category_map;
use relief_valve::analysis::regime::Regime;
use relief_valve::analysis::regime_map::{
    Axis, Grid, SiAxis, SiPlane, check_map, figure_si, map_chunk, to_csv_si,
};
use relief_valve::hydraulics::valve_file::SiFile;

use crate::convert::{Columns, RegimeIn, SolverIn, regimes_from};

fn invalid(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A map of the SI plane, as the Python layer passes it.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct SiMapSpec {
    /// The parameter file's text, and whether it is JSON (else TOML).
    valve: (String, bool),
    x: (String, f64, f64, usize),
    y: (String, f64, f64, usize),
    solver: SolverIn,
    regime: RegimeIn,
}

fn axis(which: &str, (name, from, to, n): &(String, f64, f64, usize)) -> PyResult<(SiAxis, Axis)> {
    let quantity = SiAxis::named(name).ok_or_else(|| {
        invalid(format!(
            "{which}: unknown quantity {name:?}: one of flow (m3/s), set_pressure (Pa)"
        ))
    })?;
    Ok((quantity, Axis::new(quantity.name(), *from, *to, *n)))
}

impl SiMapSpec {
    /// The plane and grid; the file is parsed and checked as `valve` checks it.
    pub fn build(&self) -> PyResult<(SiPlane, Grid)> {
        let (text, json) = &self.valve;
        let file: SiFile = if *json {
            serde_json::from_str(text).map_err(invalid)?
        } else {
            toml::from_str(text).map_err(invalid)?
        };
        if let Some((key, _)) = [
            ("lift", file.lift),
            ("velocity", file.velocity),
            ("pressure", file.pressure),
        ]
        .into_iter()
        .find(|(_, v)| v.is_some())
        {
            return Err(invalid(format!(
                "{key}: a regime map starts every point from release; remove the initial \
                 state (lift, velocity, pressure) from the valve"
            )));
        }
        let (base, pump_flow) = file.volume_valve().map_err(invalid)?;
        let (sx, gx) = axis("x", &self.x)?;
        let (sy, gy) = axis("y", &self.y)?;
        let plane = SiPlane {
            base,
            pump_flow,
            x: sx,
            y: sy,
            options: self.solver.options()?,
            regime: self.regime.options()?,
        };
        Ok((plane, Grid { x: gx, y: gy }))
    }
}

/// The columns of SI regimes: those of the thesis maps and `stop_impacts`.
fn columns(regimes: &[Regime]) -> Columns {
    let stop: Vec<u64> = regimes.iter().map(|r| r.stop_impacts).collect();
    Columns::regimes(regimes).u64("stop_impacts", &stop)
}

/// The regimes back from [`columns`].
fn regimes_back(columns: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<Regime>> {
    let mut regimes = regimes_from(columns, n)?;
    let bytes: Vec<u8> = columns
        .get_item("stop_impacts")?
        .ok_or_else(|| invalid("the map has no stop_impacts column"))?
        .extract()?;
    if bytes.len() != 8 * n {
        return Err(invalid(format!(
            "the stop_impacts column has {} bytes, not {} for {n} points",
            bytes.len(),
            8 * n
        )));
    }
    for (r, b) in regimes.iter_mut().zip(bytes.chunks_exact(8)) {
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        r.stop_impacts = u64::from_le_bytes(a);
    }
    Ok(regimes)
}

/// Checks an SI map (the file, the axes, every point's scaling, the options, its size unless
/// forced) without simulating; the number of points.
#[pyfunction]
fn check_si_regime_map(spec: SiMapSpec, force: bool) -> PyResult<usize> {
    let (plane, grid) = spec.build()?;
    check_map(&plane, &grid, force).map_err(invalid)?;
    Ok(grid.len())
}

/// The values on the two axes, as the map computes them.
#[pyfunction]
fn si_regime_map_axes(spec: SiMapSpec) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let (_, grid) = spec.build()?;
    Ok((grid.x.values(), grid.y.values()))
}

/// The regimes of points `start..stop`, on the calling thread (one Dask task).
#[pyfunction]
fn si_regime_chunk<'py>(
    py: Python<'py>,
    spec: SiMapSpec,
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
    columns(&regimes).into_py(py)
}

/// The whole SI map on all cores (rayon); `progress(points_done)` after each chunk, an
/// exception it raises ending the map and raised here (as `regime_map`).
#[pyfunction]
#[pyo3(signature = (spec, force, progress=None))]
fn si_regime_map<'py>(
    py: Python<'py>,
    spec: SiMapSpec,
    force: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let (plane, grid) = spec.build()?;
    let regimes = crate::cancel::map_with_progress(py, &plane, &grid, force, progress)?;
    columns(&regimes).into_py(py)
}

/// The CSV of an SI map from its columns (as `valve regimes --params --output` writes it).
#[pyfunction]
fn si_regime_map_csv(spec: SiMapSpec, columns: &Bound<'_, PyDict>) -> PyResult<String> {
    let (plane, grid) = spec.build()?;
    let regimes = regimes_back(columns, grid.len())?;
    Ok(to_csv_si(&plane, &grid, &regimes))
}

/// The SVG of an SI map from its columns (as `valve regimes --params --plot` draws it).
#[pyfunction]
fn si_regime_map_svg(spec: SiMapSpec, columns: &Bound<'_, PyDict>) -> PyResult<String> {
    let (plane, grid) = spec.build()?;
    let regimes = regimes_back(columns, grid.len())?;
    render_category_map(&figure_si(&plane, &grid, &regimes), 1000, 760)
        .map_err(PyRuntimeError::new_err)
}

/// Adds the SI map functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_si_regime_map, m)?)?;
    m.add_function(wrap_pyfunction!(si_regime_map_axes, m)?)?;
    m.add_function(wrap_pyfunction!(si_regime_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(si_regime_map, m)?)?;
    m.add_function(wrap_pyfunction!(si_regime_map_csv, m)?)?;
    m.add_function(wrap_pyfunction!(si_regime_map_svg, m)?)?;
    Ok(())
}

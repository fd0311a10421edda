//! Python values to the library's types and back: parameter and option dicts in, columns of
//! little-endian bytes (viewed by NumPy with the named dtype) out.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use relief_valve::analysis::bifurcation::Param;
use relief_valve::analysis::poincare::{AnalysisError, ReturnOptions, SectionPoint};
use relief_valve::analysis::regime::{Regime, RegimeKind, RegimeOptions};
use relief_valve::analysis::regime_map::{Axis, Grid, ValvePlane};
use relief_valve::model::{ReliefValve, ValveParams, ValveShape};
use relief_valve::sim::{ImpactPolicy, SimOptions};
use relief_valve::solver::{Method, Tolerances};

/// Bad input is a `ValueError`; a simulation that fails is a `RuntimeError`.
pub fn analysis_error(e: AnalysisError) -> PyErr {
    match e {
        AnalysisError::Invalid(_) | AnalysisError::Domain(_) => {
            PyValueError::new_err(e.to_string())
        }
        AnalysisError::Sim(_) | AnalysisError::NoReturn { .. } => {
            PyRuntimeError::new_err(e.to_string())
        }
    }
}

fn invalid(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The model parameters, by the names of the `valve` flags, and a real valve's shape
/// (hydraulics.md §6, dimensionless: `max_lift` is y1_max, `discharge_coefficients` are
/// relative to the closed valve's, c_i = b_i/b0).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct ParamsIn {
    q: f64,
    delta: f64,
    r: f64,
    kappa: f64,
    beta: f64,
    eps: f64,
    max_lift: f64,
    stop_restitution: f64,
    area_coefficients: [f64; 3],
    area_cap: f64,
    discharge_coefficients: [f64; 2],
}

impl ParamsIn {
    fn params(&self) -> PyResult<ValveParams> {
        let p = ValveParams {
            kappa: self.kappa,
            beta: self.beta,
            delta: self.delta,
            q: self.q,
            r: self.r,
            bypass_tolerance: self.eps,
        };
        p.validate().map_err(invalid)?;
        Ok(p)
    }

    pub fn shape(&self) -> ValveShape {
        ValveShape {
            max_lift: self.max_lift,
            stop_restitution: self.stop_restitution,
            area_coefficients: self.area_coefficients,
            area_cap: self.area_cap,
            discharge_factors: self.discharge_coefficients,
        }
    }

    /// The valve with its shape, both validated (the thesis shape gives the thesis valve).
    pub fn relief_valve(&self) -> PyResult<ReliefValve> {
        ReliefValve::with_shape(self.params()?, self.shape()).map_err(invalid)
    }

    /// The parameters of an analysis that takes the thesis valve only: a real valve's shape
    /// is refused (naming the first shape parameter given) rather than ignored.
    pub fn valve(&self) -> PyResult<ValveParams> {
        let p = self.params()?;
        self.shape().validate().map_err(invalid)?;
        let thesis = ValveShape::THESIS;
        let given = [
            ("max_lift", self.max_lift != thesis.max_lift),
            (
                "area_coefficients",
                self.area_coefficients != thesis.area_coefficients,
            ),
            (
                "discharge_coefficients",
                self.discharge_coefficients != thesis.discharge_factors,
            ),
            ("area_cap", self.area_cap != thesis.area_cap),
        ];
        if let Some((name, _)) = given.iter().find(|(_, g)| *g) {
            return Err(invalid(format!(
                "{name}: this analysis takes the thesis valve (no stop, f = 1, constant Cd); \
                 a real valve's shape is run by simulate(), equilibrium() and characteristic()"
            )));
        }
        Ok(p)
    }
}

/// The solver options, by the names of the `valve` flags.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct SolverIn {
    pub rtol: f64,
    pub atol: f64,
    pub method: String,
    pub bypass: bool,
    pub settle_speed: f64,
}

impl Default for SolverIn {
    fn default() -> Self {
        let t = Tolerances::default();
        let i = ImpactPolicy::default();
        Self {
            rtol: t.rtol,
            atol: t.atol,
            method: Method::default().name().into(),
            bypass: i.bypass,
            settle_speed: i.settle_speed,
        }
    }
}

impl SolverIn {
    pub fn options(&self) -> PyResult<SimOptions> {
        let options = SimOptions {
            method: self.method.parse().map_err(invalid)?,
            tolerances: Tolerances {
                rtol: self.rtol,
                atol: self.atol,
            },
            impacts: ImpactPolicy {
                bypass: self.bypass,
                settle_speed: self.settle_speed,
            },
            ..SimOptions::default()
        };
        options.validate::<3>().map_err(invalid)?;
        Ok(options)
    }
}

/// The regime options (see `RegimeOptions`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct RegimeIn {
    section: Option<f64>,
    transient: usize,
    samples: usize,
    max_return_time: f64,
    tol: f64,
    max_period: usize,
}

impl RegimeIn {
    pub fn options(&self) -> PyResult<RegimeOptions> {
        let o = RegimeOptions {
            section: self.section,
            returns: ReturnOptions {
                transient: self.transient,
                samples: self.samples,
                max_return_time: self.max_return_time,
            },
            tol: self.tol,
            max_period: self.max_period,
        };
        o.validate().map_err(analysis_error)?;
        Ok(o)
    }
}

pub fn param_named(name: &str) -> PyResult<Param> {
    match name {
        "q" => Ok(Param::Q),
        "delta" => Ok(Param::Delta),
        "r" => Ok(Param::R),
        other => Err(invalid(format!(
            "unknown parameter {other:?}: one of q, delta, r"
        ))),
    }
}

/// A regime map: two axes `(name, from, to, n)`, the other parameters, the solver and regime
/// options. Plain Python values, so a Dask task can carry it.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct MapSpec {
    x: (String, f64, f64, usize),
    y: (String, f64, f64, usize),
    params: ParamsIn,
    solver: SolverIn,
    regime: RegimeIn,
}

impl MapSpec {
    pub fn build(&self) -> PyResult<(ValvePlane, Grid)> {
        let (px, py) = (param_named(&self.x.0)?, param_named(&self.y.0)?);
        let plane = ValvePlane {
            base: self.params.valve()?,
            x: px,
            y: py,
            options: self.solver.options()?,
            regime: self.regime.options()?,
        };
        let grid = Grid {
            x: Axis::new(px.name(), self.x.1, self.x.2, self.x.3),
            y: Axis::new(py.name(), self.y.1, self.y.2, self.y.3),
        };
        Ok((plane, grid))
    }
}

/// Named columns: NumPy dtype strings with their little-endian bytes, or a list of strings.
#[derive(Default)]
pub struct Columns(Vec<(String, &'static str, Payload)>);

enum Payload {
    Bytes(Vec<u8>),
    Strings(Vec<Option<String>>),
}

impl Columns {
    fn push<const K: usize, T: Copy>(
        mut self,
        name: &str,
        dtype: &'static str,
        values: &[T],
        le: impl Fn(T) -> [u8; K],
    ) -> Self {
        let bytes = values.iter().flat_map(|&v| le(v)).collect();
        self.0.push((name.into(), dtype, Payload::Bytes(bytes)));
        self
    }

    pub fn f64(self, name: &str, values: &[f64]) -> Self {
        self.push(name, "<f8", values, f64::to_le_bytes)
    }

    pub fn u64(self, name: &str, values: &[u64]) -> Self {
        self.push(name, "<u8", values, u64::to_le_bytes)
    }

    pub fn u32(self, name: &str, values: &[u32]) -> Self {
        self.push(name, "<u4", values, u32::to_le_bytes)
    }

    pub fn u8(self, name: &str, values: &[u8]) -> Self {
        self.push(name, "u1", values, |v| [v])
    }

    pub fn bool(self, name: &str, values: &[bool]) -> Self {
        self.push(name, "?", values, |v| [u8::from(v)])
    }

    pub fn strings(mut self, name: &str, values: Vec<Option<String>>) -> Self {
        self.0.push((name.into(), "O", Payload::Strings(values)));
        self
    }

    /// Section points (with a parameter value per point, for a bifurcation diagram).
    pub fn section_points(points: &[SectionPoint], value: Option<&[f64]>) -> Self {
        let mut c = Columns::default();
        if let Some(v) = value {
            c = c.f64("value", v);
        }
        let col = |f: fn(&SectionPoint) -> f64| points.iter().map(f).collect::<Vec<_>>();
        c.u64(
            "index",
            &points.iter().map(|p| p.index as u64).collect::<Vec<_>>(),
        )
        .f64("time", &col(|p| p.time))
        .f64("lift", &col(|p| p.lift))
        .f64("velocity", &col(|p| p.velocity))
        .u64(
            "impacts",
            &points.iter().map(|p| p.impacts).collect::<Vec<_>>(),
        )
        .bool(
            "complete_chatter",
            &points
                .iter()
                .map(|p| p.complete_chatter)
                .collect::<Vec<_>>(),
        )
    }

    /// Regimes of map points; period 0 means none.
    pub fn regimes(regimes: &[Regime]) -> Self {
        let small = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        Columns::default()
            .u8(
                "code",
                &regimes.iter().map(|r| r.kind.code()).collect::<Vec<_>>(),
            )
            .u32(
                "period",
                &regimes
                    .iter()
                    .map(|r| small(r.period.unwrap_or(0)))
                    .collect::<Vec<_>>(),
            )
            .u64(
                "impacts",
                &regimes.iter().map(|r| r.impacts).collect::<Vec<_>>(),
            )
            .u32(
                "distinct_points",
                &regimes
                    .iter()
                    .map(|r| small(r.distinct_points))
                    .collect::<Vec<_>>(),
            )
            .strings("error", regimes.iter().map(|r| r.error.clone()).collect())
    }

    /// `[(name, dtype, bytes or list), ...]`.
    pub fn into_py(self, py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
        let list = PyList::empty(py);
        for (name, dtype, payload) in self.0 {
            match payload {
                Payload::Bytes(b) => list.append((name, dtype, PyBytes::new(py, &b)))?,
                Payload::Strings(s) => list.append((name, dtype, s))?,
            }
        }
        Ok(list)
    }
}

fn column<'py>(columns: &Bound<'py, PyDict>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    columns
        .get_item(name)?
        .ok_or_else(|| invalid(format!("the map has no {name} column")))
}

fn le_column<const K: usize>(
    columns: &Bound<'_, PyDict>,
    name: &str,
    n: usize,
) -> PyResult<Vec<[u8; K]>> {
    let bytes: Vec<u8> = column(columns, name)?.extract()?;
    if bytes.len() != n * K {
        return Err(invalid(format!(
            "the {name} column has {} bytes, not {} for {n} points",
            bytes.len(),
            n * K
        )));
    }
    Ok(bytes
        .chunks_exact(K)
        .map(|c| {
            let mut a = [0u8; K];
            a.copy_from_slice(c);
            a
        })
        .collect())
}

/// The regimes back from the columns of [`Columns::regimes`] (as bytes, and a list of errors).
pub fn regimes_from(columns: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<Regime>> {
    let code = le_column::<1>(columns, "code", n)?;
    let period = le_column::<4>(columns, "period", n)?;
    let impacts = le_column::<8>(columns, "impacts", n)?;
    let distinct = le_column::<4>(columns, "distinct_points", n)?;
    let errors: Vec<Option<String>> = column(columns, "error")?.extract()?;
    if errors.len() != n {
        return Err(invalid(format!(
            "the error column has {} entries, not {n}",
            errors.len()
        )));
    }
    (0..n)
        .map(|i| {
            let kind = RegimeKind::from_code(code[i][0])
                .ok_or_else(|| invalid(format!("unknown regime code {}", code[i][0])))?;
            let p = u32::from_le_bytes(period[i]) as usize;
            Ok(Regime {
                kind,
                period: (p > 0).then_some(p),
                impacts: u64::from_le_bytes(impacts[i]),
                stop_impacts: 0,
                distinct_points: u32::from_le_bytes(distinct[i]) as usize,
                error: errors[i].clone(),
            })
        })
        .collect()
}

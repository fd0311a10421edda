//! Regime maps: the [`regime`](super::regime) of every point of a grid in two parameters.
//!
//! The grid's points are numbered row by row (`index = iy·nx + ix`, x fastest) and cut into
//! chunks of consecutive indices whose size depends only on the grid ([`chunk_ranges`]). Each
//! point is classified on its own, so any schedule of the chunks — rayon threads here, Dask
//! tasks on a cluster from the Python package — gives the same map bit for bit.
//!
//! The plane is a trait so that other parameter spaces can be mapped by the same machinery:
//! the dimensionless valve ([`ValvePlane`]), and an SI volume + valve over pump flow and set
//! pressure ([`SiPlane`], the plane of the Bazsó–Hős 2013 experiments), each of whose points is
//! mapped by the exact scaling of `hydraulics.md` §2 onto the dimensionless model (its shape
//! included) and classified there.

use rayon::prelude::*;

use super::bifurcation::Param;
use super::border::find_border;
use super::family::linspace;
use super::plot::{CategoryMap, Series, Style};
use super::poincare::AnalysisError;
use super::regime::{Regime, RegimeKind, RegimeOptions, classify, classify_valve};
use crate::hydraulics::scaling::{ScalingError, to_dimensionless_valve};
use crate::hydraulics::si_params::{SiError, VolumeValve};
use crate::model::{ReliefValve, ValveParams};
use crate::sim::SimOptions;

/// Maps larger than this many points are refused unless forced: on one machine they take hours.
pub const MAX_POINTS_UNFORCED: usize = 250_000;

/// One axis of the grid: `n` evenly spaced values of a parameter, ends included.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

impl Axis {
    pub fn new(name: &str, from: f64, to: f64, n: usize) -> Self {
        Self {
            name: name.into(),
            from,
            to,
            n,
        }
    }

    pub fn values(&self) -> Vec<f64> {
        linspace(self.from, self.to, self.n)
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        let bad = |m: String| Err(AnalysisError::Invalid(m));
        if self.n == 0 {
            return bad(format!(
                "the {} axis has no points: the grid is empty",
                self.name
            ));
        }
        if !(self.from.is_finite() && self.to.is_finite()) {
            return bad(format!(
                "the {} range [{}, {}] must be finite",
                self.name, self.from, self.to
            ));
        }
        if self.n == 1 && self.from != self.to {
            return bad(format!(
                "the {} axis has one point but the range [{}, {}] is not a single value",
                self.name, self.from, self.to
            ));
        }
        if self.n > 1 && self.from >= self.to {
            return bad(format!(
                "the {} range [{}, {}] is reversed or empty: it needs from < to",
                self.name, self.from, self.to
            ));
        }
        Ok(())
    }
}

/// The grid: `x` varies fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub x: Axis,
    pub y: Axis,
}

impl Grid {
    pub fn len(&self) -> usize {
        self.x.n.saturating_mul(self.y.n)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The parameter values of point `index`.
    pub fn point(&self, index: usize) -> (f64, f64) {
        let (ix, iy) = (index % self.x.n, index / self.x.n);
        (value_at(&self.x, ix), value_at(&self.y, iy))
    }

    /// Refuses an empty or reversed grid, non-finite ends, and (unless `force`) a huge one.
    pub fn validate(&self, force: bool) -> Result<(), AnalysisError> {
        self.x.validate()?;
        self.y.validate()?;
        if !force && self.len() > MAX_POINTS_UNFORCED {
            return Err(AnalysisError::Invalid(format!(
                "a {} × {} map is {} points, more than {MAX_POINTS_UNFORCED} on one machine; \
                 force it (or run it on a cluster)",
                self.x.n,
                self.y.n,
                self.len()
            )));
        }
        Ok(())
    }
}

/// The `i`-th value of `axis`, exactly as [`Axis::values`] computes it.
fn value_at(axis: &Axis, i: usize) -> f64 {
    if axis.n == 1 {
        axis.from
    } else {
        axis.from + (axis.to - axis.from) * (i as f64 / (axis.n - 1) as f64)
    }
}

/// A parameter plane whose points can be classified.
pub trait RegimePlane: Sync {
    /// Checks a point's parameters without simulating (so bad input fails before any work).
    fn check(&self, x: f64, y: f64) -> Result<(), AnalysisError>;
    fn classify(&self, x: f64, y: f64) -> Regime;
}

/// The dimensionless valve with two of its parameters on the axes, the others from `base`.
#[derive(Debug, Clone, PartialEq)]
pub struct ValvePlane {
    pub base: ValveParams,
    pub x: Param,
    pub y: Param,
    pub options: SimOptions,
    pub regime: RegimeOptions,
}

impl ValvePlane {
    pub fn params(&self, x: f64, y: f64) -> ValveParams {
        self.y.set(&self.x.set(&self.base, x), y)
    }
}

impl RegimePlane for ValvePlane {
    fn check(&self, x: f64, y: f64) -> Result<(), AnalysisError> {
        if self.x == self.y {
            return Err(AnalysisError::Invalid(format!(
                "both axes are {}: a map needs two different parameters",
                self.x.name()
            )));
        }
        self.regime.validate()?;
        Ok(self.params(x, y).validate()?)
    }

    fn classify(&self, x: f64, y: f64) -> Regime {
        classify(&self.params(x, y), &self.options, &self.regime)
    }
}

/// An axis of the SI plane: a quantity of the volume + valve in SI units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SiAxis {
    /// The pump flow Q into the valve's volume (m³/s).
    Flow,
    /// The set pressure p_set = k·x0/A (Pa); the spring's precompression follows from it.
    SetPressure,
}

impl SiAxis {
    pub const ALL: [SiAxis; 2] = [SiAxis::Flow, SiAxis::SetPressure];

    pub fn name(self) -> &'static str {
        match self {
            SiAxis::Flow => "flow",
            SiAxis::SetPressure => "set_pressure",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            SiAxis::Flow => "m3/s",
            SiAxis::SetPressure => "Pa",
        }
    }

    /// An axis label for people, with the unit.
    pub fn label(self) -> &'static str {
        match self {
            SiAxis::Flow => "pump flow Q (m³/s)",
            SiAxis::SetPressure => "set pressure p_set (Pa)",
        }
    }

    pub fn named(name: &str) -> Option<SiAxis> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }
}

/// An SI volume + valve (`hydraulics.md` §1, its shape of §6 included) with two of its
/// quantities on the axes, the others (and the pump flow, when it is no axis) from `base`.
#[derive(Debug, Clone, PartialEq)]
pub struct SiPlane {
    pub base: VolumeValve,
    /// The pump flow (m³/s) when flow is not an axis.
    pub pump_flow: f64,
    pub x: SiAxis,
    pub y: SiAxis,
    pub options: SimOptions,
    pub regime: RegimeOptions,
}

/// Why a point of the SI plane has no dimensionless image.
fn si_refusal(e: ScalingError) -> AnalysisError {
    AnalysisError::Invalid(e.to_string())
}

impl SiPlane {
    /// The SI volume + valve and pump flow (m³/s) of point `(x, y)`.
    pub fn point(&self, x: f64, y: f64) -> (VolumeValve, f64) {
        let (mut vv, mut flow) = (self.base, self.pump_flow);
        for (axis, v) in [(self.x, x), (self.y, y)] {
            match axis {
                SiAxis::Flow => flow = v,
                SiAxis::SetPressure => vv.valve.set_pressure = v,
            }
        }
        (vv, flow)
    }

    /// The dimensionless valve of point `(x, y)` by the exact scaling (convention
    /// `x_ref = x0/10`), refused with the SI quantity's name, value and unit. A flow that is not
    /// positive never opens the valve: refused too.
    pub fn valve(&self, x: f64, y: f64) -> Result<ReliefValve, AnalysisError> {
        let (vv, flow) = self.point(x, y);
        if flow.is_nan() || flow <= 0.0 {
            return Err(si_refusal(
                SiError {
                    name: "flow",
                    value: flow,
                    unit: "m3/s",
                    domain: "flow > 0 m3/s (without flow the valve never opens)",
                }
                .into(),
            ));
        }
        let (valve, _) = to_dimensionless_valve(&vv, flow).map_err(si_refusal)?;
        valve.params.check_scale()?;
        Ok(valve)
    }
}

impl RegimePlane for SiPlane {
    fn check(&self, x: f64, y: f64) -> Result<(), AnalysisError> {
        if self.x == self.y {
            return Err(AnalysisError::Invalid(format!(
                "both axes are {}: a map needs two different quantities",
                self.x.name()
            )));
        }
        self.regime.validate()?;
        self.valve(x, y).map(|_| ())
    }

    fn classify(&self, x: f64, y: f64) -> Regime {
        match self.valve(x, y) {
            Ok(valve) => classify_valve(&valve, &self.options, &self.regime),
            Err(e) => Regime {
                kind: RegimeKind::Unresolved,
                period: None,
                impacts: 0,
                stop_impacts: 0,
                distinct_points: 0,
                error: Some(e.to_string()),
            },
        }
    }
}

/// Points per chunk: about 64 chunks per map (enough to balance a few dozen workers), at least
/// 1 and at most 256 points. A function of the number of points only.
pub fn chunk_size(points: usize) -> usize {
    points.div_ceil(64).clamp(1, 256)
}

/// The chunks of a map of `points` points, in order.
pub fn chunk_ranges(points: usize) -> Vec<std::ops::Range<usize>> {
    let size = chunk_size(points);
    (0..points.div_ceil(size))
        .map(|k| k * size..((k + 1) * size).min(points))
        .collect()
}

/// Checks the grid and every point's parameters; nothing is simulated.
pub fn check_map(plane: &dyn RegimePlane, grid: &Grid, force: bool) -> Result<(), AnalysisError> {
    grid.validate(force)?;
    // The axes are monotone and the domains are intervals, so each axis's values with the
    // other's ends cover every violation; checking all values is cheap anyway.
    let (xs, ys) = (grid.x.values(), grid.y.values());
    for &y in &ys {
        for &x in &xs {
            plane.check(x, y)?;
        }
    }
    Ok(())
}

/// The regimes of the points `range` of the grid, in order, on the calling thread.
pub fn map_chunk(
    plane: &dyn RegimePlane,
    grid: &Grid,
    range: std::ops::Range<usize>,
) -> Vec<Regime> {
    range
        .map(|i| {
            let (x, y) = grid.point(i);
            plane.classify(x, y)
        })
        .collect()
}

/// The whole map, its chunks run in parallel on rayon's pool; `progress` is called with the
/// number of points of each chunk done. Checks everything first.
pub fn regime_map(
    plane: &dyn RegimePlane,
    grid: &Grid,
    force: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Regime>, AnalysisError> {
    check_map(plane, grid, force)?;
    let chunks: Vec<Vec<Regime>> = chunk_ranges(grid.len())
        .into_par_iter()
        .map(|r| {
            let n = r.len();
            let out = map_chunk(plane, grid, r);
            progress(n);
            out
        })
        .collect();
    Ok(chunks.into_iter().flatten().collect())
}

/// The border orbit at one δ (a row of the map): `q_c`, or why it was not found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BorderPoint {
    /// The map row, and its δ.
    pub iy: usize,
    pub delta: f64,
    pub q_c: Option<f64>,
    pub error: Option<String>,
}

/// The border orbit `q_c(δ)` ([`find_border`]) at `n` rows of a (q, δ) map spread evenly over
/// its δ axis, each bracketed by the q axis (to 1e-9), in parallel: the curve on which the
/// complete-chatter region should end. The section is the plane's, at each δ.
pub fn border_curve(
    plane: &ValvePlane,
    grid: &Grid,
    n: usize,
) -> Result<Vec<BorderPoint>, AnalysisError> {
    if !(plane.x == Param::Q && plane.y == Param::Delta) {
        return Err(AnalysisError::Invalid(
            "the border curve needs q on the x axis and delta on the y axis".into(),
        ));
    }
    let (q_lo, q_hi) = (grid.x.from, grid.x.to);
    let ny = grid.y.n;
    let mut rows: Vec<usize> = match n {
        0 => Vec::new(),
        1 => vec![0],
        _ => (0..n).map(|k| k * (ny - 1) / (n - 1)).collect(),
    };
    rows.dedup();
    let ys = grid.y.values();
    Ok(rows
        .into_par_iter()
        .map(|iy| {
            let delta = ys[iy];
            let base = Param::Delta.set(&plane.base, delta);
            let section = plane.regime.section_at(&base);
            let (q_c, error) = match find_border(&base, &plane.options, section, q_lo, q_hi, 1e-9) {
                Ok(b) => (Some(b.q_c), None),
                Err(e) => (None, Some(e.to_string())),
            };
            BorderPoint {
                iy,
                delta,
                q_c,
                error,
            }
        })
        .collect())
}

/// Where complete chatter ends in row `iy` of a map with q on x: the last q of the run of
/// complete-chatter points from the left end and the first q after it, or `None` when the
/// row does not start in complete chatter or never leaves it.
pub fn complete_chatter_edge(grid: &Grid, regimes: &[Regime], iy: usize) -> Option<(f64, f64)> {
    let nx = grid.x.n;
    let row = regimes.get(iy * nx..(iy + 1) * nx)?;
    let run = row
        .iter()
        .take_while(|r| r.kind == RegimeKind::CompleteChatter)
        .count();
    if run == 0 || run == nx {
        return None;
    }
    Some((grid.point(run - 1).0, grid.point(run).0))
}

/// The CSV of a map, one row per point in grid order:
/// `ix,iy,X,Y,regime,code,period,impacts,distinct_points,error` (period 0: none).
pub fn to_csv(grid: &Grid, regimes: &[Regime]) -> String {
    let (xs, ys) = (grid.x.values(), grid.y.values());
    let mut csv = format!(
        "ix,iy,{},{},regime,code,period,impacts,distinct_points,error\n",
        grid.x.name, grid.y.name
    );
    for (i, r) in regimes.iter().enumerate() {
        let (ix, iy) = (i % grid.x.n, i / grid.x.n);
        csv.push_str(&format!(
            "{ix},{iy},{},{},{},{},{},{},{},{}\n",
            xs[ix],
            ys[iy],
            r.kind.name(),
            r.kind.code(),
            r.period.unwrap_or(0),
            r.impacts,
            r.distinct_points,
            r.error.as_deref().unwrap_or("").replace([',', '\n'], ";")
        ));
    }
    csv
}

/// The CSV of an SI map, one row per point in grid order: the columns of [`to_csv`] with the
/// axes in SI units (flow m³/s, set_pressure Pa), the stop's impacts after the seat's, and the
/// point's dimensionless image (κ, δ, β, q and the stop y1_max, empty without one):
/// `ix,iy,X,Y,regime,code,period,impacts,stop_impacts,distinct_points,kappa,delta,beta,q,y1_max,error`.
pub fn to_csv_si(plane: &SiPlane, grid: &Grid, regimes: &[Regime]) -> String {
    let (xs, ys) = (grid.x.values(), grid.y.values());
    let mut csv = format!(
        "ix,iy,{},{},regime,code,period,impacts,stop_impacts,distinct_points,\
         kappa,delta,beta,q,y1_max,error\n",
        grid.x.name, grid.y.name
    );
    for (i, r) in regimes.iter().enumerate() {
        let (ix, iy) = (i % grid.x.n, i / grid.x.n);
        let groups = match plane.valve(xs[ix], ys[iy]) {
            Ok(v) => {
                let p = v.params;
                let stop = v.shape();
                let y1_max = if stop.has_stop() {
                    stop.max_lift.to_string()
                } else {
                    String::new()
                };
                format!("{},{},{},{},{y1_max}", p.kappa, p.delta, p.beta, p.q)
            }
            Err(_) => ",,,,".into(),
        };
        csv.push_str(&format!(
            "{ix},{iy},{},{},{},{},{},{},{},{},{groups},{}\n",
            xs[ix],
            ys[iy],
            r.kind.name(),
            r.kind.code(),
            r.period.unwrap_or(0),
            r.impacts,
            r.stop_impacts,
            r.distinct_points,
            r.error.as_deref().unwrap_or("").replace([',', '\n'], ";")
        ));
    }
    csv
}

/// Fill colours of the kinds, in the order of [`RegimeKind::ALL`] (light/dark pairs: chatter
/// blue, other impacting red, no impacts green; unresolved grey; resting on the stop orange).
pub const COLOURS: [(u8, u8, u8); 7] = [
    (178, 223, 138),
    (31, 120, 180),
    (166, 206, 227),
    (227, 26, 28),
    (51, 160, 44),
    (200, 200, 200),
    (255, 127, 0),
];

/// The figure of a map, with a curve (say the border orbit) drawn over it.
pub fn figure(
    grid: &Grid,
    regimes: &[Regime],
    curve: Option<(&str, Vec<(f64, f64)>)>,
) -> CategoryMap {
    CategoryMap {
        title: format!("Regimes from release, {} × {} points", grid.x.n, grid.y.n),
        x_label: grid.x.name.clone(),
        y_label: grid.y.name.clone(),
        xs: grid.x.values(),
        ys: grid.y.values(),
        cells: regimes.iter().map(|r| usize::from(r.kind.code())).collect(),
        categories: RegimeKind::ALL
            .iter()
            .zip(COLOURS)
            .map(|(k, c)| (k.label().to_owned(), c))
            .collect(),
        overlay: curve
            .map(|(label, points)| Series::new(Style::Line, points).labelled(label))
            .into_iter()
            .collect(),
    }
}

/// The figure of an SI map: [`figure`] with the axes labelled in SI units.
pub fn figure_si(plane: &SiPlane, grid: &Grid, regimes: &[Regime]) -> CategoryMap {
    CategoryMap {
        title: format!(
            "Regimes from release (SI valve), {} × {} points",
            grid.x.n, grid.y.n
        ),
        x_label: plane.x.label().into(),
        y_label: plane.y.label().into(),
        ..figure(grid, regimes, None)
    }
}

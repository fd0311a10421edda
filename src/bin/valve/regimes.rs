//! `valve regimes`: the regime map over a grid of two parameters, in parallel, as CSV, a JSON
//! summary and an SVG map; with `--border K`, the border orbit `q_c(δ)` at K values of δ.
//! With `--params FILE`, the SI plane of that valve: pump flow × set pressure (the plane of the
//! Bazsó–Hős 2013 experiments), each point mapped by the exact scaling onto the dimensionless
//! model (its shape included) and classified there.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use relief_valve::analysis::bifurcation::Param;
use relief_valve::analysis::plot::render_category_map;
use relief_valve::analysis::poincare::ReturnOptions;
use relief_valve::analysis::regime::RegimeOptions;
use relief_valve::analysis::regime::{Regime, RegimeKind};
use relief_valve::analysis::regime_map::{
    Axis, Grid, RegimePlane, SiAxis, SiPlane, ValvePlane, border_curve, check_map,
    complete_chatter_edge, figure, figure_si, regime_map, to_csv, to_csv_si,
};

use relief_valve::limits::{MAX_MAP_POINTS, MAX_VALUES, readable};
use relief_valve::sim::SimOptions;

use crate::common::{
    CliError, CliResult, ModelArgs, OutputFile, SiFile, SolverArgs, count, domain, finite, flagged,
    progress_bar, write_text,
};

/// A quantity on an axis: a dimensionless parameter, or (with `--params`) an SI quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AxisArg {
    Q,
    Delta,
    R,
    Kappa,
    /// The pump flow into the valve's volume (m³/s), with --params.
    Flow,
    /// The set pressure (Pa), with --params.
    #[value(name = "set_pressure")]
    SetPressure,
}

impl AxisArg {
    fn param(self) -> Option<Param> {
        match self {
            AxisArg::Q => Some(Param::Q),
            AxisArg::Delta => Some(Param::Delta),
            AxisArg::R => Some(Param::R),
            AxisArg::Kappa => Some(Param::Kappa),
            AxisArg::Flow | AxisArg::SetPressure => None,
        }
    }

    fn si(self) -> Option<SiAxis> {
        match self {
            AxisArg::Flow => Some(SiAxis::Flow),
            AxisArg::SetPressure => Some(SiAxis::SetPressure),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match (self.param(), self.si()) {
            (Some(p), _) => p.name(),
            (_, Some(a)) => a.name(),
            (None, None) => "none",
        }
    }
}

#[derive(Args, Debug)]
pub struct RegimesArgs {
    /// The parameter on the horizontal axis (flow or set_pressure with --params).
    #[arg(long, value_enum, default_value = "q")]
    pub x: AxisArg,
    /// First value on the x axis.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub x_from: f64,
    /// Last value on the x axis.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub x_to: f64,
    /// Values on the x axis (evenly spaced, ends included).
    #[arg(long, default_value_t = 50)]
    pub nx: usize,
    /// The parameter on the vertical axis (flow or set_pressure with --params).
    #[arg(long, value_enum, default_value = "delta")]
    pub y: AxisArg,
    /// First value on the y axis.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub y_from: f64,
    /// Last value on the y axis.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub y_to: f64,
    /// Values on the y axis.
    #[arg(long, default_value_t = 50)]
    pub ny: usize,
    /// Section crossings discarded per point.
    #[arg(long, default_value_t = RegimeOptions::default().returns.transient)]
    pub transient: usize,
    /// Section crossings kept per point (a period p needs 2p of them).
    #[arg(long, default_value_t = RegimeOptions::default().returns.samples)]
    pub samples: usize,
    /// The falling section `pressure = VALUE`; by default each point's equilibrium pressure.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub section: Option<f64>,
    /// Section points closer than this in lift and velocity are one point.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = RegimeOptions::default().tol)]
    pub tol: f64,
    /// Longest period looked for.
    #[arg(long, default_value_t = RegimeOptions::default().max_period)]
    pub max_period: usize,
    /// A point is at rest (or unresolved) when no crossing comes within this time.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = RegimeOptions::default().returns.max_return_time)]
    pub max_return_time: f64,
    /// Run a map of more than 250 000 points on this machine.
    #[arg(long)]
    pub force: bool,
    /// CSV, one row per point: ix,iy,X,Y,regime,code,period,impacts,distinct_points,error
    /// (with --params: X, Y in m3/s and Pa, and stop_impacts and the point's kappa, delta,
    /// beta, q, y1_max besides).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// SVG of the map with a legend.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// With q on x and delta on y: locate the border orbit q_c at this many values of delta
    /// (bracketed by the q range), draw it on the map and report it.
    #[arg(long, default_value_t = 0)]
    pub border: usize,
    /// An SI valve file (TOML, or JSON by its .json name; hydraulics.md §1 and §6): map the
    /// plane --x flow --y set_pressure of that valve, in m3/s and Pa (its pump_flow and
    /// set_pressure are the axes'; the model flags do not apply).
    #[arg(long, conflicts_with_all = ["q", "delta", "r", "kappa", "beta", "eps", "section", "border"])]
    pub params: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
}

pub fn run(args: &RegimesArgs) -> CliResult {
    for (flag, v) in [
        ("x-from", args.x_from),
        ("x-to", args.x_to),
        ("y-from", args.y_from),
        ("y-to", args.y_to),
    ] {
        finite(flag, v)?;
    }
    if let Some(section) = args.section {
        finite("section", section)?;
    }
    if !(args.tol.is_finite() && args.tol >= 0.0) {
        return Err(CliError(format!(
            "--tol {} must be finite and >= 0",
            readable(args.tol)
        )));
    }
    count("nx", args.nx, 1, MAX_MAP_POINTS, "points")?;
    count("ny", args.ny, 1, MAX_MAP_POINTS, "points")?;
    if args.nx.saturating_mul(args.ny) > MAX_MAP_POINTS {
        return Err(CliError(format!(
            "--nx {} and --ny {} make {} points, more than {} even with --force",
            args.nx,
            args.ny,
            readable(args.nx as f64 * args.ny as f64),
            readable(MAX_MAP_POINTS as f64)
        )));
    }
    ReturnOptions {
        transient: args.transient,
        samples: args.samples,
        max_return_time: args.max_return_time,
    }
    .validate()
    .map_err(flagged)?;
    count(
        "max-period",
        args.max_period,
        1,
        args.samples,
        "(the samples kept)",
    )?;
    count("border", args.border, 0, MAX_VALUES, "values of delta")?;
    let options = args.solver.options()?;
    let regime = RegimeOptions {
        section: args.section,
        returns: ReturnOptions {
            transient: args.transient,
            samples: args.samples,
            max_return_time: args.max_return_time,
        },
        tol: args.tol,
        max_period: args.max_period,
    };
    if let Some(path) = &args.params {
        return run_si(args, path, options, regime);
    }
    let (Some(px), Some(py)) = (args.x.param(), args.y.param()) else {
        let si = if args.x.si().is_some() {
            args.x
        } else {
            args.y
        };
        return Err(CliError(format!(
            "--{} {} is an SI quantity: it needs --params FILE (an SI valve file)",
            if si == args.x { "x" } else { "y" },
            si.name()
        )));
    };
    let base = args.model.params()?;
    for (flag, param, v) in [
        ("x-from", px, args.x_from),
        ("x-to", px, args.x_to),
        ("y-from", py, args.y_from),
        ("y-to", py, args.y_to),
    ] {
        let p = param.set(&base, v);
        p.validate()
            .and_then(|()| p.check_scale())
            .map_err(|e| domain(flag, e))?;
    }
    let plane = ValvePlane {
        base,
        x: px,
        y: py,
        options,
        regime,
    };
    let grid = Grid {
        x: Axis::new(px.name(), args.x_from, args.x_to, args.nx),
        y: Axis::new(py.name(), args.y_from, args.y_to, args.ny),
    };
    if args.border > 0 && !(px == Param::Q && py == Param::Delta) {
        return Err(CliError("--border needs --x q --y delta".into()));
    }
    // Everything is checked, and the outputs opened, before the first simulation.
    check_map(&plane, &grid, args.force).map_err(|e| CliError(e.to_string()))?;
    let csv = args.output.as_deref().map(OutputFile::create).transpose()?;
    let bar = progress_bar(grid.len(), "points");
    let started = Instant::now();
    let regimes = regime_map(&plane, &grid, args.force, &|n| bar.inc(n as u64))
        .map_err(|e| CliError(e.to_string()))?;
    let wall = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    if let Some(mut out) = csv {
        let written = out.writer().write_all(to_csv(&grid, &regimes).as_bytes());
        written.map_err(|e| out.failed(e))?;
        out.finish()?;
    }
    let border = if args.border > 0 {
        border_curve(&plane, &grid, args.border).map_err(|e| CliError(e.to_string()))?
    } else {
        Vec::new()
    };
    if let Some(path) = &args.plot {
        let overlay: Vec<(f64, f64)> = border
            .iter()
            .filter_map(|b| b.q_c.map(|q_c| (q_c, b.delta)))
            .collect();
        let curve = (!overlay.is_empty()).then_some(("border orbit q_c(δ)", overlay));
        let map = figure(&grid, &regimes, curve);
        write_text(
            path,
            &render_category_map(&map, 1000, 760).map_err(CliError)?,
        )?;
    }
    let counts = counts(&regimes);
    let json = serde_json::json!({
        "x": px.name(),
        "y": py.name(),
        "nx": args.nx,
        "ny": args.ny,
        "points": regimes.len(),
        "counts": counts,
        "section": args.section.map_or("equilibrium pressure".into(), serde_json::Value::from),
        "transient": args.transient,
        "samples": args.samples,
        "threads": rayon::current_num_threads(),
        "wall_time_s": wall,
        "points_per_s": regimes.len() as f64 / wall,
        "border": border.iter().map(|b| {
            let edge = complete_chatter_edge(&grid, &regimes, b.iy);
            serde_json::json!({
                "delta": b.delta,
                "q_c": b.q_c,
                "error": b.error,
                // Where the map's complete chatter ends in that row.
                "map_edge": edge.map(|(lo, hi)| [lo, hi]),
                "on_edge": b.q_c.zip(edge).map(|(q, (lo, hi))| lo <= q && q <= hi),
            })
        }).collect::<Vec<_>>(),
    });
    crate::common::println(format!("{json}"))?;
    Ok(())
}

/// Points of each kind that occurs.
fn counts(regimes: &[Regime]) -> BTreeMap<&'static str, usize> {
    let mut counts = BTreeMap::new();
    for r in regimes {
        *counts.entry(r.kind.name()).or_default() += 1;
    }
    counts
}

/// The SI plane of a valve file: flow × set pressure (m³/s, Pa).
fn run_si(
    args: &RegimesArgs,
    path: &std::path::Path,
    options: SimOptions,
    regime: RegimeOptions,
) -> CliResult {
    let (Some(sx), Some(sy)) = (args.x.si(), args.y.si()) else {
        return Err(CliError(format!(
            "--params maps an SI valve over SI quantities: --x {} --y {} must be flow and \
             set_pressure (--x flow --y set_pressure)",
            args.x.name(),
            args.y.name()
        )));
    };
    let file = SiFile::read(path)?;
    if let Some((key, _)) = [
        ("lift", file.lift),
        ("velocity", file.velocity),
        ("pressure", file.pressure),
    ]
    .into_iter()
    .find(|(_, v)| v.is_some())
    {
        return Err(CliError(format!(
            "{}: {key}: a regime map starts every point from release; remove the initial \
             state (lift, velocity, pressure) from the file",
            path.display()
        )));
    }
    let (base, pump_flow) = file.volume_valve()?;
    let plane = SiPlane {
        base,
        pump_flow,
        x: sx,
        y: sy,
        options,
        regime,
    };
    // The corners first, so that a refusal names the flag of the quantity it is about.
    for (xf, x, yf, y) in [
        ("x-from", args.x_from, "y-from", args.y_from),
        ("x-to", args.x_to, "y-from", args.y_from),
        ("x-from", args.x_from, "y-to", args.y_to),
        ("x-to", args.x_to, "y-to", args.y_to),
    ] {
        plane.check(x, y).map_err(|e| {
            let e = e.to_string();
            let about = |axis: SiAxis| e.starts_with(&format!("{} = ", axis.name()));
            CliError(if about(sx) {
                format!("--{xf}: {e}")
            } else if about(sy) {
                format!("--{yf}: {e}")
            } else {
                format!("--{xf} {x} with --{yf} {y}: {e}")
            })
        })?;
    }
    let grid = Grid {
        x: Axis::new(sx.name(), args.x_from, args.x_to, args.nx),
        y: Axis::new(sy.name(), args.y_from, args.y_to, args.ny),
    };
    check_map(&plane, &grid, args.force).map_err(|e| CliError(e.to_string()))?;
    let csv = args.output.as_deref().map(OutputFile::create).transpose()?;
    let bar = progress_bar(grid.len(), "points");
    let started = Instant::now();
    let regimes = regime_map(&plane, &grid, args.force, &|n| bar.inc(n as u64))
        .map_err(|e| CliError(e.to_string()))?;
    let wall = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    if let Some(mut out) = csv {
        let written = out
            .writer()
            .write_all(to_csv_si(&plane, &grid, &regimes).as_bytes());
        written.map_err(|e| out.failed(e))?;
        out.finish()?;
    }
    if let Some(plot) = &args.plot {
        let map = figure_si(&plane, &grid, &regimes);
        write_text(
            plot,
            &render_category_map(&map, 1000, 760).map_err(CliError)?,
        )?;
    }
    let stop_chatter = regimes
        .iter()
        .filter(|r| r.stop_impacts > 0 && r.kind != RegimeKind::Unresolved)
        .count();
    let json = serde_json::json!({
        "x": sx.name(),
        "y": sy.name(),
        "units": {sx.name(): sx.unit(), sy.name(): sy.unit()},
        "nx": args.nx,
        "ny": args.ny,
        "points": regimes.len(),
        "counts": counts(&regimes),
        // Points whose steady state strikes the lift stop.
        "with_stop_impacts": stop_chatter,
        "section": "equilibrium pressure",
        "transient": args.transient,
        "samples": args.samples,
        "threads": rayon::current_num_threads(),
        "wall_time_s": wall,
        "points_per_s": regimes.len() as f64 / wall,
    });
    crate::common::println(format!("{json}"))?;
    Ok(())
}

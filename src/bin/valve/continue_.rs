//! `valve continue`: pseudo-arclength continuation of the periodic orbit found at `--from`, with
//! Floquet multipliers and special points; the branch file (CSV), a plot and a JSON summary (or,
//! with `--json`, the special points alone). With `--params FILE` the valve is an SI
//! parameter file's (its groups and a real valve's shape, hydraulics.md §6), `--from`/`--to`
//! still in model units: an orbit that strikes the lift stop counts those impacts in its
//! itinerary (the branch file's `stop_impacts` column).

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use nalgebra::Vector2;
use relief_valve::analysis::bifurcation::Param;
use relief_valve::analysis::continuation::branch::{
    Branch, BranchPoint, Settings, SpecialKind, Stop, continue_branch, doubled_start,
};
use relief_valve::analysis::continuation::grazing::continue_from;
use relief_valve::analysis::continuation::section_map::MapSetup;
use relief_valve::analysis::continuation::shooting::{attractor, fixed_point};
use relief_valve::analysis::continuation::two_param::{border_curve, period_doubling_curve};
use relief_valve::analysis::family::linspace;
use relief_valve::analysis::plot::{Panel, Series, Style, render_svg};
use relief_valve::analysis::poincare::THESIS_SECTION;

use crate::bifurcation::ParamArg;
use relief_valve::analysis::poincare::ReturnOptions;
use relief_valve::hydraulics::scaling::to_dimensionless_valve;
use relief_valve::limits::{MAX_VALUES, readable};
use relief_valve::model::params::SCALE_LIMIT;
use relief_valve::model::{ValveParams, ValveShape};

use crate::common::{
    CliError, CliResult, ModelArgs, SiFile, SolverArgs, analysis_value, bounded, count, domain,
    finite, flagged, run_time, write_text,
};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum CurveArg {
    Border,
    PeriodDoubling,
}

#[derive(Args, Debug)]
pub struct ContinueArgs {
    /// The continuation parameter (the others come from the model flags).
    #[arg(long, value_enum, default_value = "q")]
    pub param: ParamArg,
    /// Start value: the orbit is the forward attractor there (or --lift/--velocity).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub from: f64,
    /// End value: the branch stops when the parameter passes it.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub to: f64,
    /// The period (returns to the section) of the orbit; detected from the attractor if absent.
    #[arg(long)]
    pub period: Option<usize>,
    /// A start point on the section instead of the attractor (needs --velocity too).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, requires = "start_velocity")]
    pub start_lift: Option<f64>,
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, requires = "start_lift")]
    pub start_velocity: Option<f64>,
    /// Section crossings discarded before the attractor is taken.
    #[arg(long, default_value_t = 300)]
    pub transient: usize,
    /// Crossings in which the attractor's period is detected.
    #[arg(long, default_value_t = 64)]
    pub samples: usize,
    /// The section `pressure = VALUE`, falling.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = THESIS_SECTION)]
    pub section: f64,
    /// A return fails when it takes longer than this.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 50.0)]
    pub max_return_time: f64,
    /// First arclength step (default: 1/200 of the interval).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub step: Option<f64>,
    /// Smallest step before the branch is given up (default: 1e-9 of the interval).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub step_min: Option<f64>,
    /// Largest step (default: 1/20 of the interval).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub step_max: Option<f64>,
    #[arg(long, default_value_t = 2000)]
    pub max_points: usize,
    /// Newton tolerance on |P^k(x) − x|.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 1e-11)]
    pub newton_tol: f64,
    /// Width of the parameter bracket of a located special point.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 1e-10)]
    pub locate_tol: f64,
    /// Switch onto the doubled orbit at period doublings, this many times in a row
    /// (0: do not switch).
    #[arg(long, default_value_t = 1)]
    pub doublings: usize,
    /// Distance from the period-doubling point along the flip direction to start the doubled
    /// branch.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 1e-7)]
    pub switch_amplitude: f64,
    /// The branch file: one row per point and per special point (label column).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// SVG: section lift and largest |multiplier| against the parameter.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print the special points as a JSON list instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Continue across grazings on fixed impact itineraries (the number of impacts per period
    /// changes along the branch; each grazing located and reported with the impacts before
    /// and after). A start in complete chatter is continued by the plain branch to the border
    /// first. No branch switching at period doublings.
    #[arg(long)]
    pub through_grazings: bool,
    /// Follow a special point in a second parameter instead: the border q_c or the first
    /// period doubling q_PD, located in q (in --from..--to at the first value) at each value.
    #[arg(long, value_enum)]
    pub two_param: Option<CurveArg>,
    /// The second parameter of --two-param.
    #[arg(long, value_enum, default_value = "r")]
    pub second: ParamArg,
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub second_from: Option<f64>,
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub second_to: Option<f64>,
    /// Values of the second parameter (evenly spaced, ends included).
    #[arg(long, default_value_t = 11)]
    pub n: usize,
    /// An SI parameter file (TOML, or JSON by its .json name): the valve's groups and a real
    /// valve's shape (max_lift, ...) instead of the model flags; --from, --to and the section
    /// stay in model units (`valve scale --params FILE` prints the groups).
    #[arg(long, conflicts_with_all = ["q", "delta", "r", "kappa", "beta", "eps", "two_param"])]
    pub params: Option<PathBuf>,

    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// The longest period (returns per orbit) continued: each Newton iteration runs that many
/// returns, and a period-doubling cascade doubles it at each switch.
const MAX_PERIOD: usize = 4096;
/// The most branch switches at period doublings (the period is multiplied by 2 each time).
const MAX_DOUBLINGS: usize = 10;

/// A positive finite value of `--flag`.
fn positive(flag: &str, v: f64) -> CliResult<f64> {
    finite(flag, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(CliError(format!(
            "--{flag} {} must be positive",
            readable(v)
        )))
    }
}

fn settings(args: &ContinueArgs) -> CliResult<Settings> {
    let mut s = Settings::for_interval(args.from, args.to);
    if let Some(v) = args.step {
        s.step = positive("step", v)?;
    }
    if let Some(v) = args.step_min {
        s.step_min = positive("step-min", v)?;
    }
    if let Some(v) = args.step_max {
        s.step_max = positive("step-max", v)?;
    }
    s.step_max = s.step_max.max(s.step);
    s.step_min = s.step_min.min(s.step);
    s.max_points = count(
        "max-points",
        args.max_points,
        1,
        MAX_VALUES,
        "branch points",
    )?;
    s.newton.tolerance = positive("newton-tol", args.newton_tol)?;
    s.locate_tolerance = positive("locate-tol", args.locate_tol)?;
    Ok(s)
}

/// The checks every mode shares, before any work: the interval, the section and the returns.
fn check_common(args: &ContinueArgs) -> CliResult {
    analysis_value("from", args.from)?;
    analysis_value("to", args.to)?;
    let width = (args.to - args.from).abs();
    for (flag, v) in [("step", args.step), ("step-max", args.step_max)] {
        if let Some(v) = v
            && v.abs() > width
        {
            return Err(CliError(format!(
                "--{flag} {} is longer than the interval --from .. --to ({})",
                readable(v),
                readable(width)
            )));
        }
    }
    finite("section", args.section)?;
    run_time("max-return-time", args.max_return_time, true)?;
    positive("newton-tol", args.newton_tol)?;
    positive("locate-tol", args.locate_tol)?;
    Ok(())
}

/// `param` at `v` from the model flags, checked and named as `--flag`.
fn at(base: &ValveParams, param: Param, flag: &str, v: f64) -> CliResult<ValveParams> {
    let p = param.set(base, v);
    p.validate()
        .and_then(|()| p.check_scale())
        .map_err(|e| domain(flag, e))?;
    Ok(p)
}

/// The model's parameters and shape: the model flags', or an SI parameter file's groups and
/// shape.
fn model(args: &ContinueArgs) -> CliResult<(ValveParams, Option<ValveShape>)> {
    match &args.params {
        None => Ok((args.model.params()?, None)),
        Some(path) => {
            let (vv, pump_flow) = SiFile::read(path)?.volume_valve()?;
            let (valve, _) = to_dimensionless_valve(&vv, pump_flow)?;
            valve.params.check_scale()?;
            Ok((valve.params, valve.shape))
        }
    }
}

/// All branches: the first, then the doubled ones switched onto at period doublings.
pub fn branches(args: &ContinueArgs) -> CliResult<Vec<Branch>> {
    check_common(args)?;
    ReturnOptions {
        transient: args.transient,
        samples: args.samples,
        max_return_time: args.max_return_time,
    }
    .validate()
    .map_err(flagged)?;
    if let Some(period) = args.period {
        count("period", period, 1, MAX_PERIOD, "returns")?;
    }
    count("doublings", args.doublings, 0, MAX_DOUBLINGS, "switches")?;
    finite("switch-amplitude", args.switch_amplitude)?;
    for (flag, v) in [
        ("start-lift", args.start_lift),
        ("start-velocity", args.start_velocity),
    ] {
        if let Some(v) = v {
            bounded(flag, v, SCALE_LIMIT)?;
        }
    }
    let param = Param::from(args.param);
    let (model, shape) = model(args)?;
    let base = at(&model, param, "from", args.from)?;
    at(&base, param, "to", args.to)?;
    let settings = settings(args)?;
    let mut setup = MapSetup {
        params: base,
        shape,
        param,
        section: args.section,
        returns: 1,
        max_return_time: args.max_return_time,
        sim: args.solver.options()?,
    };
    let (x0, detected) = match (args.start_lift, args.start_velocity) {
        (Some(l), Some(v)) => (Vector2::new(l, v), 1),
        _ => attractor(&setup, args.transient, args.samples.max(2), 1e-7, 32)
            .map_err(|e| CliError(e.to_string()))?,
    };
    setup.returns = args.period.unwrap_or(detected);
    let start = fixed_point(&setup, x0, &settings.newton).map_err(|e| CliError(e.to_string()))?;
    if args.through_grazings {
        let (plain, across) = continue_from(&setup, &start, &settings)?;
        return Ok(plain.into_iter().chain([across.branch]).collect());
    }
    let first = continue_branch(&setup, &start, &settings, None)?;
    let mut out = vec![first];
    let mut frontier = 0;
    for _ in 0..args.doublings {
        let current = out[frontier].clone();
        let Some(pd) = current
            .special
            .iter()
            .find(|s| s.kind == SpecialKind::PeriodDoubling && s.smooth && s.located)
        else {
            break;
        };
        let from = MapSetup {
            returns: current.returns,
            ..setup
        };
        match doubled_start(&from, pd, args.switch_amplitude, &settings) {
            Ok((doubled, start, away)) => {
                let branch = continue_branch(&doubled, &start, &settings, Some(away))?;
                out.push(branch);
                frontier = out.len() - 1;
            }
            Err(e) => {
                out[frontier]
                    .warnings
                    .push(format!("branch switching failed: {e}"));
                break;
            }
        }
    }
    Ok(out)
}

fn row(label: &str, p: &BranchPoint) -> String {
    let impacts: Vec<String> = p.impacts.iter().map(|i| i.to_string()).collect();
    let mu_abs = (p.multipliers[0][0].powi(2) + p.multipliers[0][1].powi(2)).sqrt();
    format!(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        p.index,
        label,
        p.value,
        p.lift,
        p.velocity,
        p.period,
        p.returns,
        p.norm,
        if p.stable { "stable" } else { "unstable" },
        p.multipliers[0][0],
        p.multipliers[0][1],
        p.multipliers[1][0],
        p.multipliers[1][1],
        mu_abs,
        impacts.join(" "),
        p.complete_chatter,
        p.stick_time,
        p.min_impact_speed,
        p.newton_iterations,
        p.step,
    )
}

/// The branch file: every point, and each special point as a labelled row after the point
/// before it.
pub fn branch_csv(branches: &[Branch]) -> String {
    // A branch that strikes a lift stop gains a last column: the stop's share of the impacts.
    let stop = branches.iter().any(|b| {
        b.points
            .iter()
            .any(|p| p.stop_impacts.iter().any(|&n| n > 0))
    });
    let line = |b: usize, label: &str, p: &BranchPoint| {
        let mut text = format!("{b},{}", row(label, p));
        if stop {
            let counts: Vec<String> = p.stop_impacts.iter().map(|i| i.to_string()).collect();
            text.pop();
            text.push_str(&format!(",{}\n", counts.join(" ")));
        }
        text
    };
    let mut csv = String::new();
    for (b, branch) in branches.iter().enumerate() {
        if b == 0 {
            csv.push_str(&format!(
                "branch,point,label,{},lift,velocity,period,returns,norm,stability,mu1_re,mu1_im,\
                 mu2_re,mu2_im,mu_max_abs,impacts,complete_chatter,stick_time,min_impact_speed,\
                 newton_iterations,step{}\n",
                branch.parameter,
                if stop { ",stop_impacts" } else { "" }
            ));
        }
        for p in &branch.points {
            csv.push_str(&line(b, "", p));
            for s in branch.special.iter().filter(|s| s.point.index == p.index) {
                let point = BranchPoint {
                    value: s.value,
                    ..s.point.clone()
                };
                csv.push_str(&line(b, s.kind.label(), &point));
            }
        }
    }
    csv
}

fn plot(branches: &[Branch]) -> CliResult<String> {
    let name = branches.first().map_or("parameter", |b| b.parameter);
    let mut lift = Panel::new(
        "Continuation: section lift of the periodic orbits",
        name,
        "lift at section",
    );
    // On a log axis: a grazing sends |μ| to 1e11 while the stability boundary is |μ| = 1 (0 here).
    let mut stability = Panel::new("Largest Floquet multiplier", name, "log10 |μ|max");
    for branch in branches {
        let stable: Vec<(f64, f64)> = branch
            .points
            .iter()
            .filter(|p| p.stable)
            .map(|p| (p.value, p.lift))
            .collect();
        let unstable: Vec<(f64, f64)> = branch
            .points
            .iter()
            .filter(|p| !p.stable)
            .map(|p| (p.value, p.lift))
            .collect();
        let k = branch.returns;
        lift = lift
            .with(Series::new(Style::Dots, stable).labelled(format!("period {k}, stable")))
            .with(Series::new(Style::Dots, unstable).labelled(format!("period {k}, unstable")));
        stability = stability.with(
            Series::new(
                Style::Line,
                branch
                    .points
                    .iter()
                    .map(|p| {
                        let m = p.multipliers[0];
                        // A complete-chatter orbit's multipliers are 0 to rounding.
                        let magnitude = (m[0] * m[0] + m[1] * m[1]).sqrt().max(1e-16);
                        (p.value, magnitude.log10())
                    })
                    .collect(),
            )
            .labelled(format!("period {k}")),
        );
    }
    let specials: Vec<(f64, f64)> = branches
        .iter()
        .flat_map(|b| b.special.iter())
        .filter(|s| s.kind != SpecialKind::Grazing)
        .map(|s| (s.value, s.point.lift))
        .collect();
    lift = lift.with(Series::new(Style::Markers, specials).labelled("saddle-node, PD, border"));
    let xs: Vec<f64> = branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.value))
        .collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    // The stability boundary |μ| = 1.
    stability =
        stability.with(Series::new(Style::Thin, vec![(lo, 0.0), (hi, 0.0)]).labelled("|μ| = 1"));
    let crossed: Vec<(f64, f64)> = branches
        .iter()
        .flat_map(|b| b.special.iter())
        .filter_map(|s| s.impacts.map(|i| (s.value, i[0] as f64)))
        .collect();
    if crossed.is_empty() {
        return render_svg(&[lift, stability], 900, 800).map_err(CliError);
    }
    // Across grazings: the impacts per period along the branch, each grazing marked.
    let mut impacts = Panel::new("Impacts per period along the branch", name, "impacts");
    for branch in branches {
        impacts = impacts.with(
            Series::new(
                Style::Line,
                branch
                    .points
                    .iter()
                    .map(|p| (p.value, p.impacts.iter().sum::<u64>() as f64))
                    .collect(),
            )
            .labelled(format!("period {}", branch.returns)),
        );
    }
    impacts = impacts.with(Series::new(Style::Markers, crossed).labelled("grazing"));
    render_svg(&[lift, stability, impacts], 900, 1200).map_err(CliError)
}

/// `--two-param`: the curve of the border or of the first period doubling.
fn run_two_param(args: &ContinueArgs, curve: CurveArg) -> CliResult {
    let (Some(a), Some(b)) = (args.second_from, args.second_to) else {
        return Err(CliError(
            "--two-param needs --second-from and --second-to".into(),
        ));
    };
    analysis_value("second-from", a)?;
    analysis_value("second-to", b)?;
    check_common(args)?;
    count("n", args.n, 1, MAX_VALUES, "values of the second parameter")?;
    let second = Param::from(args.second);
    if second == Param::Q {
        return Err(CliError(
            "--second must be delta, r or kappa (q is the first)".into(),
        ));
    }
    let base = args.model.params()?;
    at(&base, Param::Q, "from", args.from)?;
    at(&base, Param::Q, "to", args.to)?;
    at(&base, second, "second-from", a)?;
    at(&base, second, "second-to", b)?;
    let values = linspace(a, b, args.n);
    let setup = MapSetup {
        params: base,
        shape: None,
        param: Param::Q,
        section: args.section,
        returns: 1,
        max_return_time: args.max_return_time,
        sim: args.solver.options()?,
    };
    let started = Instant::now();
    let (name, points) = match curve {
        CurveArg::Border => (
            "q_c",
            border_curve(&setup, second, &values, args.from, args.to, args.locate_tol),
        ),
        CurveArg::PeriodDoubling => (
            "q_pd",
            period_doubling_curve(&setup, second, &values, args.from, args.to, args.newton_tol),
        ),
    };
    let wall = started.elapsed().as_secs_f64();
    if let Some(path) = &args.output {
        let mut csv = format!("{},{name},width,lift,velocity,error\n", second.name());
        for p in &points {
            csv.push_str(&format!(
                "{},{},{},{},{},{}\n",
                p.second,
                p.q,
                p.width,
                p.lift,
                p.velocity,
                p.error.replace(',', ";")
            ));
        }
        write_text(path, &csv)?;
    }
    if let Some(path) = &args.plot {
        let found: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.q.is_finite())
            .map(|p| (p.second, p.q))
            .collect();
        let panel = Panel::new(
            &format!("{name} against {}", second.name()),
            second.name(),
            name,
        )
        .with(Series::new(Style::Line, found.clone()))
        .with(Series::new(Style::Markers, found));
        write_text(path, &render_svg(&[panel], 900, 500).map_err(CliError)?)?;
    }
    crate::common::println(format!(
        "{}",
        serde_json::json!({
            "curve": name,
            "second": second.name(),
            "points": points,
            "found": points.iter().filter(|p| p.q.is_finite()).count(),
            "wall_time_s": wall,
        })
    ))?;
    Ok(())
}

pub fn run(args: &ContinueArgs) -> CliResult {
    if let Some(curve) = args.two_param {
        return run_two_param(args, curve);
    }
    let started = Instant::now();
    let all = branches(args)?;
    let wall = started.elapsed().as_secs_f64();
    if let Some(path) = &args.output {
        write_text(path, &branch_csv(&all))?;
    }
    if let Some(path) = &args.plot {
        write_text(path, &plot(&all)?)?;
    }
    let special: Vec<serde_json::Value> = all
        .iter()
        .flat_map(|b| b.special.iter().map(move |s| (b.returns, s)))
        .map(|(k, s)| {
            serde_json::json!({
                "kind": s.kind.name(),
                "parameter": s.parameter,
                "value": s.value,
                "multipliers": s.multipliers,
                "bracket": s.bracket,
                "located": s.located,
                "smooth": s.smooth,
                "period": k,
                "lift": s.point.lift,
                "velocity": s.point.velocity,
                "detail": s.detail,
                "impacts": s.impacts,
            })
        })
        .collect();
    if args.json {
        crate::common::println(format!("{}", serde_json::Value::Array(special)))?;
    } else {
        let branches: Vec<serde_json::Value> = all
            .iter()
            .map(|b| {
                let count = |k: SpecialKind| b.special.iter().filter(|s| s.kind == k).count();
                serde_json::json!({
                    "period": b.returns,
                    "points": b.points.len(),
                    "first": b.points.first().map(|p| p.value),
                    "last": b.points.last().map(|p| p.value),
                    "stop": b.stop,
                    "saddle_nodes": count(SpecialKind::SaddleNode),
                    "period_doublings": count(SpecialKind::PeriodDoubling),
                    "grazings": count(SpecialKind::Grazing),
                    "borders": count(SpecialKind::Border),
                    "warnings": b.warnings,
                    "evaluations": b.evaluations,
                })
            })
            .collect();
        crate::common::println(format!(
            "{}",
            serde_json::json!({
                "parameter": all.first().map(|b| b.parameter),
                "branches": branches,
                "special": special,
                "wall_time_s": wall,
            })
        ))?;
    }
    let failed: Vec<String> = all
        .iter()
        .filter_map(|b| match &b.stop {
            Stop::Failed { reason } => Some(format!("period {}: {reason}", b.returns)),
            _ => None,
        })
        .collect();
    if !failed.is_empty() {
        // The outputs hold the branch up to its last good point; the status says it stopped.
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "valve: continue: {}", failed.join("; "));
        std::process::exit(1);
    }
    Ok(())
}

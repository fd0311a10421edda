//! `valve bench`: throughput of the native simulator for every method, checked against DOP853
//! at rtol 1e-12, and (`--sweep`) the cost and error of each method over tolerances 1e-6 …
//! 1e-14 (atol = rtol/100) against DOP853 at rtol 1e-14, atol 1e-16. A benchmark, never a test: the machines are shared and
//! noisy, so each number is the best of `--repeat` runs and the load average is printed.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use relief_valve::analysis::plot::{Panel, Series, Style, render_svg};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{Event, EventKind, SimOptions, Simulator};
use relief_valve::solver::{Method, Tolerances};

use relief_valve::limits::readable;

use crate::common::{CliError, CliResult, write_text};

/// The most runs per method.
const MAX_REPEAT: usize = 1000;
/// The target throughput (3× DOP853 as measured before the Taylor method).
const TARGET_IMPACTS_PER_SECOND: f64 = 3e6;
/// The tolerance of the reference run the events are checked against.
const REFERENCE_RTOL: f64 = 1e-12;
/// The tolerances of the sweep, and its reference.
const SWEEP: [f64; 9] = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14];
const SWEEP_REFERENCE: Tolerances = Tolerances {
    rtol: 1e-14,
    atol: 1e-16,
};
/// The sweep's atol is this fraction of its rtol: with a fixed atol (1e-12), the lift near the
/// seat limits every method, DOP853 at rtol 1e-14 included (its release times then differ by
/// 2e-10 from those at atol 1e-16).
const SWEEP_ATOL_PER_RTOL: f64 = 1e-2;

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// End time of each run (from release, q = 0.01).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 100.0)]
    pub t_end: f64,
    /// Relative tolerance.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = Tolerances::default().rtol)]
    pub rtol: f64,
    /// Absolute tolerance (not with --sweep, whose atol is rtol/100).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = Tolerances::default().atol)]
    pub atol: f64,
    /// Runs per method; the fastest is reported.
    #[arg(long, default_value_t = 20)]
    pub repeat: u32,
    /// Only this method (default: all).
    #[arg(long)]
    pub method: Option<Method>,
    /// Print one JSON object per method instead of the table (for `bench/peers.py`).
    #[arg(long)]
    pub json: bool,
    /// Run the tolerance sweep 1e-6 … 1e-14 instead, printing a Markdown table.
    #[arg(long)]
    pub sweep: bool,
    /// With --sweep: write the sweep as CSV here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// With --sweep: write the plot (error and cost against rtol) as SVG here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Time an N × N stability chart (both starts, Hopf runs) instead, phase by phase.
    #[arg(long)]
    pub chart: Option<usize>,
}

/// One timed configuration.
struct Measured {
    tol: Tolerances,
    /// Best wall time of the runs [s].
    wall: f64,
    counts: relief_valve::sim::Counts,
    events: Vec<Event<3>>,
    end: State<3>,
}

/// How a run's events compare with a reference run's.
struct Agreement {
    same_counts: bool,
    /// The largest difference of the release times [dimensionless time]; NaN if the counts differ.
    release_error: f64,
    /// `‖y(t_end) − y_ref(t_end)‖∞`.
    end_error: f64,
}

/// A run from release over `[0, t_end]`, its wall time, and the simulator at the end.
fn run_once(
    method: Method,
    tol: Tolerances,
    t_end: f64,
    events: &mut Vec<Event<3>>,
) -> CliResult<(f64, Simulator<ReliefValve, 3>)> {
    let params = ValveParams::default();
    let valve = ReliefValve::new(params)?;
    let start = State::<3>::from(params.release_state());
    let options = SimOptions {
        method,
        tolerances: tol,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(valve, 0.0, start, options)?;
    // The event list is kept with room to spare, so recording it does not allocate in the run.
    events.clear();
    let clock = Instant::now();
    sim.advance_to(t_end, events)?;
    Ok((clock.elapsed().as_secs_f64(), sim))
}

/// Best of `repeat` timed runs (recording the events into a list reserved beforehand).
fn measure(method: Method, tol: Tolerances, t_end: f64, repeat: u32) -> CliResult<Measured> {
    let mut events = Vec::with_capacity(1 << 16);
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeat {
        let (wall, sim) = run_once(method, tol, t_end, &mut events)?;
        best = best.min(wall);
        last = Some(sim);
    }
    let sim = last.ok_or_else(|| CliError("--repeat must be >= 1".into()))?;
    Ok(Measured {
        tol,
        wall: best,
        counts: sim.counts(),
        events,
        end: *sim.state(),
    })
}

fn compare(run: &Measured, reference: &Measured) -> Agreement {
    let of = |m: &Measured, kind: EventKind| -> Vec<f64> {
        m.events
            .iter()
            .filter(|e| e.kind == kind)
            .map(|e| e.time)
            .collect()
    };
    let same_counts = run.counts.impacts == reference.counts.impacts
        && run.counts.bypasses == reference.counts.bypasses
        && run.counts.releases == reference.counts.releases;
    let release_error = if same_counts {
        of(run, EventKind::Release)
            .iter()
            .zip(of(reference, EventKind::Release))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    } else {
        f64::NAN
    };
    Agreement {
        same_counts,
        release_error,
        end_error: (run.end - reference.end).amax(),
    }
}

/// The load average of the last minute, as the kernel reports it (0 if unreadable).
fn load_average() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0.0)
}

pub fn run(args: &BenchArgs) -> CliResult {
    if let Some(n) = args.chart {
        return crate::bench_chart::run(n);
    }
    crate::common::run_time("t-end", args.t_end, true)?;
    crate::common::count("repeat", args.repeat as usize, 1, MAX_REPEAT, "runs")?;
    let work = args.t_end * f64::from(args.repeat) * Method::ALL.len() as f64;
    if work > relief_valve::limits::MAX_RUN_TIME {
        return Err(CliError(format!(
            "--t-end {} times --repeat {} for every method is more than {} time units in all",
            relief_valve::limits::readable(args.t_end),
            args.repeat,
            relief_valve::limits::readable(relief_valve::limits::MAX_RUN_TIME)
        )));
    }
    // Named as the flags, as the other commands name them.
    let rtol_alone = Tolerances {
        rtol: args.rtol,
        ..Tolerances::default()
    };
    rtol_alone
        .validate()
        .map_err(|e| CliError(format!("--rtol {}: {e}", readable(args.rtol))))?;
    Tolerances {
        rtol: args.rtol,
        atol: args.atol,
    }
    .validate()
    .map_err(|e| CliError(format!("--atol {}: {e}", readable(args.atol))))?;
    let methods = args.method.map_or(Method::ALL.to_vec(), |m| vec![m]);
    if args.sweep {
        if args.atol != Tolerances::default().atol {
            return Err(CliError(
                "--atol does not go with --sweep (its atol is rtol/100)".into(),
            ));
        }
        return sweep(args, &methods);
    }
    if args.csv.is_some() || args.svg.is_some() {
        return Err(CliError("--csv and --svg go with --sweep".into()));
    }
    let reference = Tolerances {
        rtol: REFERENCE_RTOL,
        ..Tolerances::default()
    };
    let reference = measure(Method::Dop853, reference, args.t_end, 1)?;
    let tolerances = Tolerances {
        rtol: args.rtol,
        atol: args.atol,
    };
    let q = ValveParams::default().q;
    if !args.json {
        crate::common::println(format!(
            "native simulator, t in [0, {:e}], q = {q:e}, rtol = {:e}, best of {} runs, \
             load average {:.2} on {} cores",
            args.t_end,
            args.rtol,
            args.repeat,
            load_average(),
            std::thread::available_parallelism().map_or(1, |n| n.get()),
        ))?;
        crate::common::println(format!(
            "{:<8} {:>10} {:>8} {:>8} {:>7} {:>10} {:>8} {:>7} {:>14}",
            "method",
            "wall [s]",
            "impacts",
            "bypasses",
            "steps",
            "impacts/s",
            "evals/imp",
            "target",
            "release err*"
        ))?;
    }
    for method in methods {
        let m = measure(method, tolerances, args.t_end, args.repeat)?;
        let agreement = compare(&m, &reference);
        let c = m.counts;
        let rate = c.impacts as f64 / m.wall;
        if args.json {
            crate::common::println(format!(
                "{}",
                serde_json::json!({
                    "engine": format!("native {method}"),
                    "rtol": m.tol.rtol,
                    "atol": m.tol.atol,
                    "wall_s": m.wall,
                    "impacts": c.impacts,
                    "bypasses": c.bypasses,
                    "releases": c.releases,
                    "steps": c.steps,
                    "evaluations": c.evaluations,
                    "release_times": m.events.iter()
                        .filter(|e| e.kind == EventKind::Release)
                        .map(|e| e.time).collect::<Vec<f64>>(),
                })
            ))?;
            continue;
        }
        crate::common::println(format!(
            "{:<8} {:>10.3e} {:>8} {:>8} {:>7} {:>10.3e} {:>8.1} {:>6.2}x {:>14}",
            method.to_string(),
            m.wall,
            c.impacts,
            c.bypasses,
            c.steps,
            rate,
            c.evaluations as f64 / c.impacts.max(1) as f64,
            rate / TARGET_IMPACTS_PER_SECOND,
            if agreement.same_counts {
                format!("{:.1e}", agreement.release_error)
            } else {
                "counts differ".into()
            }
        ))?;
    }
    if !args.json {
        crate::common::println(format!(
            "target: {TARGET_IMPACTS_PER_SECOND:e} impacts/s; * largest release-time difference \
             from DOP853 at rtol {REFERENCE_RTOL:e} (same impact, bypass and release counts)"
        ))?;
    }
    Ok(())
}

/// The tolerance sweep: every method at every tolerance, against DOP853 at the tightest.
fn sweep(args: &BenchArgs, methods: &[Method]) -> CliResult {
    let repeat = args.repeat.clamp(1, 5);
    let reference = measure(Method::Dop853, SWEEP_REFERENCE, args.t_end, 1)?;
    crate::common::println(format!(
        "Tolerance sweep, t in [0, {:e}], q = {:e}, best of {repeat} runs, load average {:.2}; \
         atol = rtol/100; errors against DOP853 at rtol {:e}, atol {:e}.\n",
        args.t_end,
        ValveParams::default().q,
        load_average(),
        SWEEP_REFERENCE.rtol,
        SWEEP_REFERENCE.atol,
    ))?;
    crate::common::println(
        "| rtol | method | wall [s] | steps | evaluations | release-time error | end-state error |",
    )?;
    crate::common::println("|---|---|---|---|---|---|---|")?;
    let mut csv = String::from("rtol,method,wall_s,steps,evaluations,release_error,end_error\n");
    let mut rows = Vec::new();
    for &rtol in &SWEEP {
        for &method in methods {
            let tol = Tolerances {
                rtol,
                atol: rtol * SWEEP_ATOL_PER_RTOL,
            };
            let m = measure(method, tol, args.t_end, repeat)?;
            let a = compare(&m, &reference);
            let is_reference = method == Method::Dop853 && tol == SWEEP_REFERENCE;
            let show = |v: f64| {
                if is_reference {
                    "(reference)".to_string()
                } else if v.is_nan() {
                    "counts differ".to_string()
                } else {
                    format!("{v:.1e}")
                }
            };
            crate::common::println(format!(
                "| {rtol:.0e} | {method} | {:.3e} | {} | {} | {} | {} |",
                m.wall,
                m.counts.steps,
                m.counts.evaluations,
                show(a.release_error),
                show(a.end_error)
            ))?;
            csv.push_str(&format!(
                "{rtol:e},{method},{:e},{},{},{:e},{:e}\n",
                m.wall, m.counts.steps, m.counts.evaluations, a.release_error, a.end_error
            ));
            if !is_reference {
                rows.push(SweepRow {
                    method,
                    rtol,
                    wall: m.wall,
                    release_error: a.release_error,
                });
            }
        }
    }
    if let Some(path) = &args.csv {
        write_text(path, &csv)?;
    }
    if let Some(path) = &args.svg {
        write_text(path, &sweep_plot(methods, &rows)?)?;
    }
    Ok(())
}

/// One point of the sweep's plot.
struct SweepRow {
    method: Method,
    rtol: f64,
    wall: f64,
    release_error: f64,
}

/// Two panels against log10 rtol: the release-time error and the wall time, both as log10.
fn sweep_plot(methods: &[Method], rows: &[SweepRow]) -> CliResult<String> {
    // A release-time error of exactly 0 (a method at its own reference) has no logarithm:
    // it is drawn at the double precision of the release times instead.
    let floor = 1e-16;
    let mut error = Panel::new(
        "release-time error against DOP853 at rtol 1e-14, atol 1e-16",
        "log10 rtol",
        "log10 max |t_release - t_ref|",
    );
    let mut cost = Panel::new(
        "cost of t in [0, 100] (best of the runs)",
        "log10 rtol",
        "log10 wall time [s]",
    );
    for &method in methods {
        let pick = |f: &dyn Fn(&SweepRow) -> f64| -> Vec<(f64, f64)> {
            rows.iter()
                .filter(|r| r.method == method && f(r).is_finite())
                .map(|r| (r.rtol.log10(), f(r)))
                .collect()
        };
        let errors = pick(&|r| r.release_error.max(floor).log10());
        error = error.with(Series::new(Style::Line, errors).labelled(method.name()));
        let walls = pick(&|r| r.wall.log10());
        cost = cost.with(Series::new(Style::Line, walls).labelled(method.name()));
    }
    render_svg(&[error, cost], 800, 900).map_err(CliError)
}

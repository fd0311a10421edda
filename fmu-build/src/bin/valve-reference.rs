//! `valve-reference`: a native reference run for the fmpy tests, as JSON on stdout.
//!
//! ```text
//! valve-reference [--t-end T] [--dt DT] [--cut] [--schedule FILE] [--q Q] [--delta D] [--r R]
//!                 [--kappa K] [--beta B] [--eps E] [--lift L] [--velocity V] [--pressure P]
//! ```
//! `--cut` runs as a co-simulation master does, in steps of DT; `--schedule` is a CSV of
//! `time,q` rows: from each time on, the pump flow is that q (held over each step).

use std::process::ExitCode;

use fmu_build::reference::Run;
use relief_valve::model::State;
use serde_json::json;

fn parse(args: &[String]) -> Result<Run, String> {
    let mut run = Run::default();
    let mut pressure = None;
    let mut i = 0;
    while i < args.len() {
        let flag = args[i].as_str();
        if flag == "--cut" {
            run.cut = true;
            i += 1;
            continue;
        }
        let value = args
            .get(i + 1)
            .ok_or_else(|| format!("{flag} needs a value"))?;
        let num = || {
            value
                .parse::<f64>()
                .map_err(|e| format!("{flag} {value}: {e}"))
        };
        match flag {
            "--t-end" => run.t_end = num()?,
            "--dt" => run.dt = num()?,
            "--q" => run.params.q = num()?,
            "--delta" => run.params.delta = num()?,
            "--r" => run.params.r = num()?,
            "--kappa" => run.params.kappa = num()?,
            "--beta" => run.params.beta = num()?,
            "--eps" => run.params.bypass_tolerance = num()?,
            "--lift" => run.start[0] = num()?,
            "--velocity" => run.start[1] = num()?,
            "--pressure" => pressure = Some(num()?),
            "--schedule" => {
                let text = std::fs::read_to_string(value).map_err(|e| format!("{value}: {e}"))?;
                for line in text.lines().filter(|l| !l.trim().is_empty()) {
                    let mut parts = line.split(',').map(|s| s.trim().parse::<f64>());
                    match (parts.next(), parts.next()) {
                        (Some(Ok(t)), Some(Ok(q))) => run.schedule.push((t, q)),
                        _ => return Err(format!("{value}: bad line {line:?}")),
                    }
                }
            }
            _ => return Err(format!("unknown flag {flag}")),
        }
        i += 2;
    }
    run.start = State::<3>::new(
        run.start[0],
        run.start[1],
        pressure.unwrap_or(run.params.delta),
    );
    Ok(run)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = parse(&args).and_then(|run| run.simulate());
    match result {
        Ok(record) => {
            let column = |f: &dyn Fn(&fmu_build::reference::Sample) -> f64| -> Vec<f64> {
                record.samples.iter().map(f).collect()
            };
            let out = json!({
                "time": column(&|s| s.time),
                "lift": column(&|s| s.state[0]),
                "velocity": column(&|s| s.state[1]),
                "pressure": column(&|s| s.state[2]),
                "mode": column(&|s| if s.mode == relief_valve::sim::Mode::Stick { 1.0 } else { 0.0 }),
                "events": record.events.iter().map(|e| json!({
                    "time": e.time,
                    "kind": e.kind.name(),
                    "before": [e.before[0], e.before[1], e.before[2]],
                    "after": [e.after[0], e.after[1], e.after[2]],
                })).collect::<Vec<_>>(),
            });
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("valve-reference: {e}");
            ExitCode::from(2)
        }
    }
}

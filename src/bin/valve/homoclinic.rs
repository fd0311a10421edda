//! `valve homoclinic`: the search for the Shilnikov homoclinic orbit of the free-flight
//! equilibrium: the stable points and the returning unstable curve on a small sphere, over q.

use std::path::PathBuf;

use clap::Args;
use relief_valve::analysis::family::linspace;
use relief_valve::analysis::homoclinic::{SphereSetup, chart, scan};
use relief_valve::analysis::plot::{Panel, Series, Style, render_svg};

use crate::common::{CliError, CliResult, ModelArgs, SolverArgs, finite, write_text};

#[derive(Args, Debug)]
pub struct HomoclinicArgs {
    /// First value of q scanned.
    #[arg(long)]
    pub from: f64,
    /// Last value of q scanned.
    #[arg(long)]
    pub to: f64,
    /// Values of q (evenly spaced, ends included).
    #[arg(long, default_value_t = 11)]
    pub n: usize,
    /// Radius of the sphere around the equilibrium.
    #[arg(long, default_value_t = 1e-2)]
    pub radius: f64,
    /// Distance from the equilibrium at which the manifolds start.
    #[arg(long, default_value_t = 1e-7)]
    pub start: f64,
    /// Trajectories on the unstable circle.
    #[arg(long, default_value_t = 72)]
    pub points: usize,
    /// A trajectory that has not come back by then does not return.
    #[arg(long, default_value_t = 20.0)]
    pub max_time: f64,
    /// SVG: the returning curve on the sphere (chart at the stable point s−) at the first and
    /// last value, or at the ends of the first candidate bracket.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
}

pub fn run(args: &HomoclinicArgs) -> CliResult {
    finite("from", args.from)?;
    finite("to", args.to)?;
    finite("radius", args.radius)?;
    finite("start", args.start)?;
    finite("max-time", args.max_time)?;
    if args.n < 2 {
        return Err(CliError("--n must be at least 2".into()));
    }
    let base = args.model.params()?;
    let setup = SphereSetup {
        radius: args.radius,
        start: args.start,
        points: args.points,
        max_time: args.max_time,
        sim: args.solver.options()?,
    };
    let values = linspace(args.from, args.to, args.n);
    let result = scan(&base, &values, &setup)?;
    if let Some(path) = &args.plot {
        let (first, last) = match result.candidates.first() {
            Some(&(_, a, b)) => (a, b),
            None => (args.from, args.to),
        };
        let which = result.candidates.first().map_or(1, |c| c.0);
        let panels: Vec<Panel> = result
            .cuts
            .iter()
            .filter(|c| c.q == first || c.q == last)
            .map(|c| {
                Panel::new(
                    &format!(
                        "Returning unstable curve on the sphere ρ = {}, q = {}",
                        args.radius, c.q
                    ),
                    "along the sphere / ρ",
                    "across / ρ",
                )
                .with(Series::new(Style::Markers, chart(c, which)).labelled("returns"))
                .with(Series::new(Style::Markers, vec![(0.0, 0.0)]).labelled("stable point"))
            })
            .collect();
        write_text(path, &render_svg(&panels, 800, 900).map_err(CliError)?)?;
    }
    let rows: Vec<serde_json::Value> = result
        .cuts
        .iter()
        .map(|c| {
            serde_json::json!({
                "q": c.q,
                "returned": c.returns.iter().filter(|r| r.1.is_some()).count(),
                "nearest_distance": [c.nearest[0].1, c.nearest[1].1],
                "nearest_relative": [c.nearest[0].1 / args.radius, c.nearest[1].1 / args.radius],
                "signed_distance": c.signed_distance,
                "stable_points": c.stable,
                "equilibrium": c.equilibrium,
            })
        })
        .collect();
    let candidates: Vec<serde_json::Value> = result
        .candidates
        .iter()
        .map(|&(k, a, b)| serde_json::json!({"stable_point": if k == 0 {"s+"} else {"s-"}, "bracket": [a, b]}))
        .collect();
    println!(
        "{}",
        serde_json::json!({
            "radius": args.radius,
            "points": args.points,
            "scan": rows,
            "candidates": candidates,
            "located": result.located,
            "found": result.located.iter().any(|l| l.homoclinic),
        })
    );
    Ok(())
}

//! `valve orbit`: the complete-chatter periodic orbit from release to release.

use clap::Args;
use relief_valve::analysis::orbit::measure_orbit;

use crate::common::{CliError, CliResult, ModelArgs, SolverArgs};

#[derive(Args, Debug)]
pub struct OrbitArgs {
    /// Give up (kind no_complete_chatter) if the plug has not returned to release by this time.
    #[arg(long, default_value_t = 100.0)]
    pub max_time: f64,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
}

pub fn run(args: &OrbitArgs) -> CliResult {
    if !(args.max_time.is_finite() && args.max_time > 0.0) {
        return Err(CliError(format!(
            "--max-time {} must be a positive finite time",
            args.max_time
        )));
    }
    let summary = measure_orbit(
        &args.model.params()?,
        &args.solver.options()?,
        args.max_time,
    )?;
    println!("{}", serde_json::to_string(&summary)?);
    Ok(())
}

//! `valve equilibrium`: the free-flight equilibrium, its eigenvalues and the Shilnikov test;
//! dimensionless from the flags, or of an SI parameter file's valve (`--params`), a real
//! valve's shape included (hydraulics.md §6: the eigenvalues carry f'(x) in the force and
//! Cd'(x) in the flow), with the equilibrium and eigenvalues also in SI.

use std::path::PathBuf;

use clap::Args;
use relief_valve::analysis::equilibrium::{equilibrium, shaped_equilibrium};
use relief_valve::hydraulics::scaling::to_dimensionless_valve;

use crate::common::{CliResult, ModelArgs, SiFile};

#[derive(Args, Debug)]
pub struct EquilibriumArgs {
    /// An SI parameter file (TOML, or JSON by its .json name), with a real valve's keys
    /// (max_lift, area_coefficients, ...) if any: the equilibrium of its valve, in model
    /// units and in SI ("si"). Replaces the model flags.
    #[arg(long, conflicts_with_all = ["q", "delta", "r", "kappa", "beta", "eps"])]
    pub params: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
}

const CONDITION: &str = "saddle-focus (one real eigenvalue lambda, a complex pair rho ± i omega, \
    lambda·rho < 0) with |rho| < |lambda|";

pub fn run(args: &EquilibriumArgs) -> CliResult {
    if let Some(path) = &args.params {
        let (vv, pump_flow) = SiFile::read(path)?.volume_valve()?;
        let (valve, scales) = to_dimensionless_valve(&vv, pump_flow)?;
        valve.params.check_scale()?;
        let e = shaped_equilibrium(&valve);
        let mut json = serde_json::to_value(&e)?;
        json["q"] = valve.params.q.into();
        json["condition"] = CONDITION.into();
        let eigenvalues: Vec<[f64; 2]> = e
            .eigenvalues
            .iter()
            .map(|[re, im]| [re / scales.t_ref, im / scales.t_ref])
            .collect();
        json["si"] = serde_json::json!({
            "lift": e.lift * scales.x_ref,
            "pressure": e.pressure * scales.p_ref,
            "pump_flow": pump_flow,
            "on_stop": e.on_stop,
            "eigenvalues": eigenvalues,
            "units": {"lift": "m", "pressure": "Pa", "pump_flow": "m3/s", "eigenvalues": "1/s"},
        });
        crate::common::println(format!("{json}"))?;
        return Ok(());
    }
    let params = args.model.params()?;
    let e = equilibrium(&params);
    let mut json = serde_json::to_value(&e)?;
    json["q"] = params.q.into();
    json["condition"] = CONDITION.into();
    crate::common::println(format!("{json}"))?;
    Ok(())
}

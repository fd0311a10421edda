//! `valve scale`: where a real valve sits on the thesis's diagrams (hydraulics.md §2). With
//! `--params FILE`, the reference scales and the dimensionless groups of an SI parameter file,
//! as JSON; with `--from-dimensionless`, the reverse: a point (κ, δ, β, q, r, ε) of model.md
//! plus x0, m, k, D, Cd, ρ, E gives the SI parameter file (TOML, ready for `--params`).

use std::path::PathBuf;

use clap::Args;
use relief_valve::hydraulics::{Physical, from_dimensionless, groups};

use crate::common::{CliError, CliResult, ModelArgs, SiFile};

#[derive(Args, Debug)]
pub struct ScaleArgs {
    /// An SI parameter file (TOML, or JSON by its .json name): print its scales and groups.
    #[arg(long, conflicts_with = "from_dimensionless")]
    pub params: Option<PathBuf>,
    /// Map the dimensionless point of --kappa --delta --beta --q --r --eps, with the physical
    /// quantities below, to an SI parameter file printed on stdout.
    #[arg(long)]
    pub from_dimensionless: bool,
    #[command(flatten)]
    pub point: ModelArgs,
    /// Spring precompression x0 (m).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub precompression: Option<f64>,
    /// Moving mass m (kg).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub mass: Option<f64>,
    /// Spring stiffness k (N/m).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub stiffness: Option<f64>,
    /// Seat diameter D (m).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub seat_diameter: Option<f64>,
    /// Discharge coefficient Cd (1).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub discharge_coefficient: Option<f64>,
    /// Fluid density ρ (kg/m³).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub density: Option<f64>,
    /// Effective bulk modulus E (Pa).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub bulk_modulus: Option<f64>,
}

fn required(flag: &str, v: Option<f64>) -> CliResult<f64> {
    v.ok_or_else(|| CliError(format!("--from-dimensionless needs --{flag}")))
}

pub fn run(args: &ScaleArgs) -> CliResult {
    if let Some(path) = &args.params {
        let (vv, pump_flow) = SiFile::read(path)?.volume_valve()?;
        let g = groups(&vv, pump_flow);
        let s = g.scales;
        let v = &vv.valve;
        let mut out = serde_json::json!({
            "scales": {
                "x_ref": s.x_ref, "t_ref": s.t_ref, "p_ref": s.p_ref, "q_ref": s.q_ref,
                "v_ref": s.v_ref(),
                "units": {"x_ref": "m", "t_ref": "s", "p_ref": "Pa", "q_ref": "m3/s", "v_ref": "m/s"},
            },
            "groups": {"kappa": g.kappa, "delta": g.delta, "beta": g.beta, "q": g.q, "r": g.r},
            // Only these are essential (the one-parameter symmetry of hydraulics.md §2).
            "essential": {
                "kappa": g.kappa, "r": g.r,
                "beta_sqrt_delta": g.beta * g.delta.sqrt(),
                "q_over_delta_3_2": g.q / g.delta.powf(1.5),
            },
            "derived": {
                "precompression": v.precompression(), "area": v.area(),
                "flow_coefficient": v.flow_coefficient(),
                "units": {"precompression": "m", "area": "m2", "flow_coefficient": "m3/s per m.sqrt(Pa)"},
            },
        });
        // A real valve's shape on the same length scale (hydraulics.md §6): y1_max =
        // x_max/x_ref, the stop's restitution, f's coefficients and cap (dimensionless
        // already) and Cd's relative to b0. The symmetry y → λ·y carries y1_max with the
        // lift (s = y1/y1_max is unchanged), so x_max/x0 = y1_max/δ is one more essential group.
        if !v
            .shape
            .dimensionless(s.x_ref, v.discharge_coefficient)
            .is_thesis()
        {
            let shape = v.shape.dimensionless(s.x_ref, v.discharge_coefficient);
            out["groups"]["y1_max"] = serde_json::json!(shape.max_lift);
            out["shape"] = serde_json::json!({
                "y1_max": shape.max_lift,
                "stop_restitution": shape.stop_restitution,
                "area_coefficients": shape.area_coefficients,
                "area_cap": shape.area_cap,
                "discharge_factors": shape.discharge_factors,
            });
            if shape.has_stop() {
                out["essential"]["y1_max_over_delta"] = serde_json::json!(shape.max_lift / g.delta);
            }
        }
        crate::common::println(format!("{out}"))?;
        return Ok(());
    }
    if !args.from_dimensionless {
        return Err(CliError(
            "give --params FILE (SI to scales and groups) or --from-dimensionless (the reverse)"
                .into(),
        ));
    }
    let given = Physical {
        precompression: required("precompression", args.precompression)?,
        mass: required("mass", args.mass)?,
        stiffness: required("stiffness", args.stiffness)?,
        seat_diameter: required("seat-diameter", args.seat_diameter)?,
        discharge_coefficient: required("discharge-coefficient", args.discharge_coefficient)?,
        density: required("density", args.density)?,
        bulk_modulus: required("bulk-modulus", args.bulk_modulus)?,
    };
    let (vv, pump_flow) = from_dimensionless(&args.point.params()?, &given)?;
    let text = toml::to_string(&SiFile::of(&vv, pump_flow))?;
    crate::common::print(&text)?;
    Ok(())
}

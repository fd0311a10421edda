//! Flags that have no effect in the mode a command runs in: given on the command line there,
//! they are a usage error (the user meant something the run would silently not do), not
//! ignored. One table for every command, checked on clap's matches before any work.

use clap::ArgMatches;
use clap::parser::ValueSource;

use crate::common::{CliError, CliResult};

/// A flag and when it has an effect: `(subcommand, flag id, applies, "without ..." text)`.
type Rule = (
    &'static str,
    &'static str,
    fn(&ArgMatches) -> bool,
    &'static str,
);

/// Whether the user gave `id` (not its default).
fn given(m: &ArgMatches, id: &str) -> bool {
    m.try_get_raw(id).is_ok_and(|v| v.is_some())
        && m.value_source(id) == Some(ValueSource::CommandLine)
}

fn set(m: &ArgMatches, id: &str) -> bool {
    m.try_get_one::<bool>(id).ok().flatten().copied() == Some(true)
}

/// Whether `--friction` is one of `names` (its default counts: a roughness is as idle with
/// the default as with the value given).
fn friction_is(m: &ArgMatches, names: &[&str]) -> bool {
    m.try_get_raw("friction")
        .ok()
        .flatten()
        .and_then(|mut v| v.next())
        .and_then(|v| v.to_str())
        .is_some_and(|v| names.contains(&v))
}

const RULES: &[Rule] = &[
    ("simulate", "dt", |m| given(m, "output"), "without --output"),
    (
        "circuit",
        "kick",
        |m| !set(m, "from_rest"),
        "with --from-rest",
    ),
    (
        "circuit",
        "kick",
        |m| !set(m, "stability"),
        "with --stability",
    ),
    (
        "circuit",
        "from_rest",
        |m| !set(m, "stability"),
        "with --stability",
    ),
    (
        "circuit",
        "steps_per_delay",
        |m| !set(m, "stability"),
        "with --stability",
    ),
    (
        "circuit",
        "t_end",
        |m| !set(m, "stability"),
        "with --stability",
    ),
    (
        "circuit",
        "output",
        |m| !set(m, "stability"),
        "with --stability",
    ),
    (
        "circuit",
        "svg",
        |m| !set(m, "stability"),
        "with --stability",
    ),
    (
        "circuit",
        "friction",
        |m| set(m, "stability"),
        "without --stability",
    ),
    (
        "circuit",
        "viscosity",
        |m| set(m, "stability"),
        "without --stability",
    ),
    (
        "circuit",
        "roughness",
        |m| set(m, "stability"),
        "without --stability",
    ),
    (
        "circuit",
        "viscosity",
        |m| !friction_is(m, &["none"]),
        "with --friction none",
    ),
    (
        "circuit",
        "roughness",
        |m| !friction_is(m, &["none", "laminar"]),
        "with --friction none or laminar",
    ),
    (
        "bifurcation",
        "chains",
        |m| set(m, "continuation"),
        "without --continue",
    ),
    (
        "bifurcation",
        "coordinate",
        |m| given(m, "detrend") || given(m, "plot"),
        "without --detrend or --plot",
    ),
    ("bench", "json", |m| !set(m, "sweep"), "with --sweep"),
    (
        "map",
        "n",
        |m| given(m, "plot_bifurcation"),
        "without --plot-bifurcation",
    ),
    (
        "map",
        "transient",
        |m| given(m, "plot_bifurcation"),
        "without --plot-bifurcation",
    ),
    (
        "map",
        "samples",
        |m| given(m, "plot_bifurcation"),
        "without --plot-bifurcation",
    ),
    (
        "map",
        "dq_from",
        |m| given(m, "plot_bifurcation"),
        "without --plot-bifurcation",
    ),
    (
        "map",
        "dq_to",
        |m| given(m, "plot_bifurcation"),
        "without --plot-bifurcation",
    ),
    (
        "map",
        "compare",
        |m| given(m, "plot_bifurcation"),
        "without --plot-bifurcation",
    ),
    (
        "map",
        "cobweb",
        |m| given(m, "plot_cobweb"),
        "without --plot-cobweb",
    ),
    ("homoclinic", "plot", |m| !given(m, "along"), "with --along"),
    (
        "homoclinic",
        "circle",
        |m| given(m, "plot") && !given(m, "along"),
        "without --plot",
    ),
    (
        "homoclinic",
        "radius",
        |m| given(m, "plot") && !given(m, "along"),
        "without --plot",
    ),
    (
        "homoclinic",
        "plot_offset",
        |m| given(m, "plot") && !given(m, "along"),
        "without --plot",
    ),
    (
        "homoclinic",
        "plot_width",
        |m| given(m, "plot") && !given(m, "along"),
        "without --plot",
    ),
    (
        "homoclinic",
        "along_n",
        |m| given(m, "along"),
        "without --along",
    ),
    (
        "continue",
        "second",
        |m| given(m, "two_param"),
        "without --two-param",
    ),
    (
        "continue",
        "second_from",
        |m| given(m, "two_param"),
        "without --two-param",
    ),
    (
        "continue",
        "second_to",
        |m| given(m, "two_param"),
        "without --two-param",
    ),
    (
        "continue",
        "n",
        |m| given(m, "two_param"),
        "without --two-param",
    ),
    (
        "continue",
        "period",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "start_lift",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "start_velocity",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "transient",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "samples",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "step",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "step_min",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "step_max",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "max_points",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "json",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "through_grazings",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "doublings",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "doublings",
        |m| !set(m, "through_grazings"),
        "with --through-grazings",
    ),
    (
        "continue",
        "switch_amplitude",
        |m| !given(m, "two_param"),
        "with --two-param",
    ),
    (
        "continue",
        "switch_amplitude",
        |m| !set(m, "through_grazings"),
        "with --through-grazings",
    ),
    ("scale", "q", |m| !given(m, "params"), "with --params"),
    ("scale", "delta", |m| !given(m, "params"), "with --params"),
    ("scale", "r", |m| !given(m, "params"), "with --params"),
    ("scale", "kappa", |m| !given(m, "params"), "with --params"),
    ("scale", "beta", |m| !given(m, "params"), "with --params"),
    ("scale", "eps", |m| !given(m, "params"), "with --params"),
    (
        "scale",
        "precompression",
        |m| !given(m, "params"),
        "with --params",
    ),
    ("scale", "mass", |m| !given(m, "params"), "with --params"),
    (
        "scale",
        "stiffness",
        |m| !given(m, "params"),
        "with --params",
    ),
    (
        "scale",
        "seat_diameter",
        |m| !given(m, "params"),
        "with --params",
    ),
    (
        "scale",
        "discharge_coefficient",
        |m| !given(m, "params"),
        "with --params",
    ),
    ("scale", "density", |m| !given(m, "params"), "with --params"),
    (
        "scale",
        "bulk_modulus",
        |m| !given(m, "params"),
        "with --params",
    ),
];

/// The first flag given where it has no effect, as an error naming it and the mode.
pub fn check(matches: &ArgMatches) -> CliResult {
    let Some((name, m)) = matches.subcommand() else {
        return Ok(());
    };
    for &(command, id, applies, mode) in RULES {
        if command == name && given(m, id) && !applies(m) {
            return Err(CliError(format!(
                "--{} has no effect {mode} (valve {command} --help)",
                id.replace('_', "-")
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// Every flag of the table is a flag of its command: a renamed flag cannot leave a rule
    /// that never fires.
    #[test]
    fn every_rule_names_a_real_flag() {
        let cli = crate::Cli::command();
        for &(command, id, _, _) in RULES {
            let sub = cli
                .find_subcommand(command)
                .unwrap_or_else(|| panic!("no command {command}"));
            assert!(
                sub.get_arguments().any(|a| a.get_id() == id),
                "valve {command} has no flag {id}"
            );
        }
    }
}

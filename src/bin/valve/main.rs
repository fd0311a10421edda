//! The `valve` command line tool: argument parsing and output formats only; the work is done
//! by the library.

mod bench;
mod bench_chart;
mod bifurcation;
mod border;
mod characteristic;
mod chart;
mod circuit;
mod common;
mod continue_;
mod equilibrium;
mod family;
mod homoclinic;
mod map;
mod modes;
mod orbit;
mod poincare;
mod regimes;
mod scale;
mod simulate;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "valve",
    version,
    about = "Simulate and analyse the chattering relief-valve model"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate a trajectory: samples, events and a summary.
    Simulate(simulate::SimulateArgs),
    /// The complete-chatter periodic orbit from release to release, as JSON.
    Orbit(orbit::OrbitArgs),
    /// Throughput of the native simulator for both integrators.
    Bench(bench::BenchArgs),
    /// The family of complete-chatter orbits from release over a range of q, as CSV.
    Family(family::FamilyArgs),
    /// Locate the border orbit q_c where the family's stick time goes to zero, as JSON.
    Border(border::BorderArgs),
    /// Steady-state crossings of a Poincaré section, as CSV and a JSON summary.
    Poincare(poincare::PoincareArgs),
    /// Brute-force bifurcation diagram (section points against q, delta or r), in parallel.
    Bifurcation(bifurcation::BifurcationArgs),
    /// The free-flight equilibrium, its eigenvalues and the Shilnikov condition, as JSON.
    Equilibrium(equilibrium::EquilibriumArgs),
    /// The approximate 1-D Poincaré map at the border orbit: fitted constants and plots.
    Map(map::MapArgs),
    /// Continuation of a periodic orbit in one parameter: stability and special points.
    Continue(continue_::ContinueArgs),
    /// Locate the Shilnikov homoclinic orbits of the equilibrium (its stable manifold run
    /// backwards through the seat), and trace them in a second parameter.
    Homoclinic(homoclinic::HomoclinicArgs),
    /// Regime map over a grid of two parameters (chatter, periodic, chaotic, ...), in parallel.
    Regimes(regimes::RegimesArgs),
    /// Reference scales and dimensionless groups of an SI valve, or the SI valve of a point.
    Scale(scale::ScaleArgs),
    /// The valve at the end of a line from a tank (quarter-wave circuit): CSV, SVG, stability.
    Circuit(circuit::CircuitArgs),
    /// A real valve's static characteristic from an SI parameter file: equilibrium lift and
    /// pressure against flow, up to and along the stop, with stability (CSV and SVG).
    Characteristic(characteristic::CharacteristicArgs),
    /// The stability chart of a tank-fed valve over flow × pipe length: L_c(Q), the regimes
    /// from the equilibrium and from chatter, hysteresis, Hopf criticality, the 3 % line.
    Chart(chart::ChartArgs),
}

/// Parses the arguments; a usage error is reported in one line with exit status 2, and a flag
/// that has no effect in the chosen mode is such an error (see [`modes`]).
fn parse() -> Cli {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    use clap::{CommandFactory, FromArgMatches};
    let parsed = Cli::command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m).map(|cli| (cli, m)));
    let e = match parsed {
        Ok((cli, matches)) => {
            if let Err(common::CliError(message)) = modes::check(&matches) {
                fail(&format!("error: {message}"));
            }
            return cli;
        }
        Err(e) => e,
    };
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            if let Err(common::CliError(message)) = common::print(&e.render().to_string()) {
                fail(&format!("error: {message}"));
            }
            std::process::exit(0);
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            fail("error: a subcommand is required (see valve --help)")
        }
        ErrorKind::MissingRequiredArgument => {
            // clap lists the missing arguments on the lines after its first.
            let missing = match e.get(ContextKind::InvalidArg) {
                Some(ContextValue::Strings(names)) => names.join(", "),
                Some(ContextValue::String(name)) => name.clone(),
                _ => "(see --help)".to_owned(),
            };
            fail(&format!("error: missing required argument {missing}"))
        }
        _ => {
            let text = e.render().to_string();
            fail(text.lines().next().unwrap_or("error: invalid arguments"))
        }
    }
}

/// Reports `message` in one line on stderr (if it can) and exits with status 2.
fn fail(message: &str) -> ! {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "valve: {}", message.replace('\n', " "));
    std::process::exit(2);
}

/// A panic is a bug; it is still reported in one line (and exits with Rust's 101).
fn one_line_panics() {
    std::panic::set_hook(Box::new(|info| {
        use std::io::Write;
        let payload = info.payload();
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        let place = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let _ = writeln!(
            std::io::stderr(),
            "valve: internal error (a bug, please report it){place}: {}",
            what.replace('\n', " ")
        );
    }));
}

fn main() {
    one_line_panics();
    let cli = parse();
    let result = match &cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Orbit(args) => orbit::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Family(args) => family::run(args),
        Command::Border(args) => border::run(args),
        Command::Poincare(args) => poincare::run(args),
        Command::Bifurcation(args) => bifurcation::run(args),
        Command::Equilibrium(args) => equilibrium::run(args),
        Command::Map(args) => map::run(args),
        Command::Continue(args) => continue_::run(args),
        Command::Homoclinic(args) => homoclinic::run(args),
        Command::Regimes(args) => regimes::run(args),
        Command::Scale(args) => scale::run(args),
        Command::Circuit(args) => circuit::run(args),
        Command::Characteristic(args) => characteristic::run(args),
        Command::Chart(args) => chart::run(args),
    };
    if let Err(common::CliError(message)) = result {
        fail(&format!("error: {message}"));
    }
}

//! The `valve` command line tool: argument parsing and output formats only; the work is done
//! by the library.

mod bench;
mod bifurcation;
mod border;
mod circuit;
mod common;
mod continue_;
mod equilibrium;
mod family;
mod homoclinic;
mod map;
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
}

/// Parses the arguments; a usage error is reported in one line with exit status 2.
fn parse() -> Cli {
    use clap::error::ErrorKind;
    match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            e.exit()
        }
        Err(e) => {
            let message = if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                "error: a subcommand is required (see valve --help)".to_owned()
            } else {
                let text = e.render().to_string();
                text.lines()
                    .next()
                    .unwrap_or("error: invalid arguments")
                    .to_owned()
            };
            eprintln!("valve: {message}");
            std::process::exit(2);
        }
    }
}

fn main() {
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
    };
    if let Err(common::CliError(message)) = result {
        eprintln!("valve: error: {}", message.replace('\n', " "));
        std::process::exit(2);
    }
}

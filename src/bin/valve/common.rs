//! Flags shared by the subcommands, and the conversion of them into the library's types.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{ImpactPolicy, SimOptions, Simulator};
use relief_valve::solver::{Method, Tolerances};

/// A failure the user can act on: printed as one line, exit status 2.
#[derive(Debug)]
pub struct CliError(pub String);

impl<E: std::fmt::Display> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError(e.to_string())
    }
}

pub type CliResult<T = ()> = Result<T, CliError>;

#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Pump flow rate q (q >= 0).
    #[arg(long, default_value_t = ValveParams::default().q)]
    pub q: f64,
    /// Spring precompression δ (δ > 0).
    #[arg(long, default_value_t = ValveParams::default().delta)]
    pub delta: f64,
    /// Coefficient of restitution r (0 < r < 1).
    #[arg(long, default_value_t = ValveParams::default().r)]
    pub r: f64,
    /// Viscous damping κ (κ >= 0).
    #[arg(long, default_value_t = ValveParams::default().kappa)]
    pub kappa: f64,
    /// Compliance to stiffness ratio β (β > 0).
    #[arg(long, default_value_t = ValveParams::default().beta)]
    pub beta: f64,
    /// Bypass tolerance ε (ε > 0).
    #[arg(long, default_value_t = ValveParams::default().bypass_tolerance)]
    pub eps: f64,
}

impl ModelArgs {
    pub fn params(&self) -> CliResult<ValveParams> {
        let p = ValveParams {
            kappa: self.kappa,
            beta: self.beta,
            delta: self.delta,
            q: self.q,
            r: self.r,
            bypass_tolerance: self.eps,
        };
        p.validate()?;
        Ok(p)
    }
}

#[derive(Args, Debug, Clone)]
pub struct SolverArgs {
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = Tolerances::default().rtol)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = Tolerances::default().atol)]
    pub atol: f64,
    /// Integration method: taylor (the default, measured fastest), dop853 or dopri5.
    #[arg(long, default_value_t = Method::default())]
    pub method: Method,
    /// Resolve every impact instead of applying the chatter bypass.
    #[arg(long)]
    pub no_bypass: bool,
    /// Impact speed below which a chatter sequence is taken as complete when the bypass does not apply.
    #[arg(long, default_value_t = ImpactPolicy::default().settle_speed)]
    pub settle_speed: f64,
}

impl SolverArgs {
    pub fn options(&self) -> CliResult<SimOptions> {
        let tolerances = Tolerances {
            rtol: self.rtol,
            atol: self.atol,
        };
        tolerances.validate()?;
        if !(self.settle_speed.is_finite() && self.settle_speed >= 0.0) {
            return Err(CliError(format!(
                "--settle-speed {} must be finite and >= 0",
                self.settle_speed
            )));
        }
        Ok(SimOptions {
            method: self.method,
            tolerances,
            impacts: ImpactPolicy {
                bypass: !self.no_bypass,
                settle_speed: self.settle_speed,
            },
            ..SimOptions::default()
        })
    }
}

#[derive(Args, Debug, Clone)]
pub struct InitialArgs {
    /// Initial lift y1 (>= 0).
    #[arg(long, default_value_t = 0.0)]
    pub lift: f64,
    /// Initial velocity y2.
    #[arg(long, default_value_t = 0.0)]
    pub velocity: f64,
    /// Initial pressure y3 (>= 0); defaults to δ, the release state.
    #[arg(long)]
    pub pressure: Option<f64>,
}

impl InitialArgs {
    pub fn state(&self, params: &ValveParams) -> State<3> {
        State::<3>::new(
            self.lift,
            self.velocity,
            self.pressure.unwrap_or(params.delta),
        )
    }
}

/// A valve simulator from the shared flags.
pub fn simulator(
    model: &ModelArgs,
    solver: &SolverArgs,
    initial: &InitialArgs,
) -> CliResult<Simulator<ReliefValve, 3>> {
    let params = model.params()?;
    let options = solver.options()?;
    let start = initial.state(&params);
    Ok(Simulator::new(
        ReliefValve::new(params)?,
        0.0,
        start,
        options,
    )?)
}

/// A file written beside its final path and renamed into place only when complete, so a failed
/// run never leaves a partial file that looks finished.
pub struct OutputFile {
    path: PathBuf,
    /// The file written until `finish` renames it to `path`; `None` when `path` is not a
    /// regular file (a device or a pipe such as /dev/stdout), which is written directly.
    partial: Option<PathBuf>,
    writer: BufWriter<File>,
}

impl OutputFile {
    pub fn create(path: &Path) -> CliResult<Self> {
        let cannot = |e: std::io::Error| CliError(format!("cannot write {}: {e}", path.display()));
        let special = std::fs::metadata(path).is_ok_and(|m| !m.is_file());
        if special {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(cannot)?;
            return Ok(Self {
                path: path.to_owned(),
                partial: None,
                writer: BufWriter::new(file),
            });
        }
        let name = path
            .file_name()
            .ok_or_else(|| CliError(format!("{}: not a file path", path.display())))?;
        let partial = path.with_file_name(format!(
            ".{}.partial-{}",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = File::create(&partial).map_err(cannot)?;
        Ok(Self {
            path: path.to_owned(),
            partial: Some(partial),
            writer: BufWriter::new(file),
        })
    }

    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Flushes and moves the file into place.
    pub fn finish(mut self) -> CliResult {
        let cannot =
            |e: std::io::Error| CliError(format!("cannot write {}: {e}", self.path.display()));
        self.writer.flush().map_err(cannot)?;
        if let Some(partial) = self.partial.take() {
            std::fs::rename(&partial, &self.path).map_err(cannot)?;
        }
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        // Removes the partial file when the run failed; after finish() there is none.
        if let Some(partial) = &self.partial {
            let _ = std::fs::remove_file(partial);
        }
    }
}

/// Writes `text` to `path` through a partial file renamed into place.
pub fn write_text(path: &Path, text: &str) -> CliResult {
    let mut out = OutputFile::create(path)?;
    out.writer().write_all(text.as_bytes())?;
    out.finish()
}

/// Refuses a non-finite value with the flag's name.
pub fn finite(flag: &str, v: f64) -> CliResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CliError(format!("--{flag} {v} must be finite")))
    }
}

/// A progress bar of `n` items on stderr, drawn only when stderr is a terminal.
pub fn progress_bar(n: usize, unit: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(n as u64);
    let template = format!("{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {unit}, eta {{eta}}");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

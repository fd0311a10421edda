//! Flags shared by the subcommands, and the conversion of them into the library's types.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
pub use relief_valve::hydraulics::valve_file::SiFile;
use relief_valve::limits::{LimitError, readable};
use relief_valve::model::{DomainError, ReliefValve, State, ValveParams};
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

/// A work limit or domain refused for the flag `--flag`: "--flag VALUE REASON".
pub fn limit(flag: &str, e: LimitError) -> CliError {
    CliError(format!("--{flag} {} {}", readable(e.value), e.reason))
}

/// A limit check of the library, its quantity named as the flag of the same name (`max_return_time`
/// is `--max-return-time`).
pub fn flagged(e: LimitError) -> CliError {
    let flag = e.name.replace('_', "-");
    limit(&flag, e)
}

/// A parameter refused by its domain, named as the flag that set it.
pub fn domain(flag: &str, e: DomainError) -> CliError {
    CliError(format!("--{flag} {}: {e}", readable(e.value)))
}

/// Writes `text` to standard output; a full disk or a closed pipe is an error, not a panic.
pub fn print(text: &str) -> CliResult {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| CliError(format!("cannot write to standard output: {e}")))
}

/// [`print`] with a newline.
pub fn println(text: impl std::fmt::Display) -> CliResult {
    print(&format!("{text}\n"))
}

/// The flag that sets each model parameter, by the parameter's name in the library.
fn model_flag(name: &str) -> &str {
    match name {
        "bypass_tolerance" => "eps",
        other => other,
    }
}

#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Pump flow rate q (q >= 0).
    #[arg(value_parser = crate::common::parameter, allow_negative_numbers = true, long, default_value_t = ValveParams::default().q)]
    pub q: f64,
    /// Spring precompression δ (δ > 0).
    #[arg(value_parser = crate::common::parameter, allow_negative_numbers = true, long, default_value_t = ValveParams::default().delta)]
    pub delta: f64,
    /// Coefficient of restitution r (0 < r < 1).
    #[arg(value_parser = crate::common::parameter, allow_negative_numbers = true, long, default_value_t = ValveParams::default().r)]
    pub r: f64,
    /// Viscous damping κ (κ >= 0).
    #[arg(value_parser = crate::common::parameter, allow_negative_numbers = true, long, default_value_t = ValveParams::default().kappa)]
    pub kappa: f64,
    /// Compliance to stiffness ratio β (β > 0).
    #[arg(value_parser = crate::common::parameter, allow_negative_numbers = true, long, default_value_t = ValveParams::default().beta)]
    pub beta: f64,
    /// Bypass tolerance ε (ε > 0).
    #[arg(value_parser = crate::common::parameter, allow_negative_numbers = true, long, default_value_t = ValveParams::default().bypass_tolerance)]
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
        p.validate()
            .and_then(|()| p.check_scale())
            .map_err(|e| domain(model_flag(e.name), e))?;
        Ok(p)
    }
}

#[derive(Args, Debug, Clone)]
pub struct SolverArgs {
    /// Relative tolerance of the integrator.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = Tolerances::default().rtol)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = Tolerances::default().atol)]
    pub atol: f64,
    /// Integration method: taylor (the default, measured fastest), dop853 or dopri5.
    #[arg(long, default_value_t = Method::default())]
    pub method: Method,
    /// Resolve every impact instead of applying the chatter bypass.
    #[arg(long)]
    pub no_bypass: bool,
    /// Impact speed below which a chatter sequence is taken as complete when the bypass does not apply.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = ImpactPolicy::default().settle_speed)]
    pub settle_speed: f64,
}

impl SolverArgs {
    pub fn options(&self) -> CliResult<SimOptions> {
        let rtol_alone = Tolerances {
            rtol: self.rtol,
            ..Tolerances::default()
        };
        let prefixed = |flag: &str, e: relief_valve::solver::SolverError| {
            CliError(format!(
                "--{flag} {}: {e}",
                readable(self.rtol_or_atol(flag))
            ))
        };
        rtol_alone.validate().map_err(|e| prefixed("rtol", e))?;
        Tolerances {
            rtol: self.rtol,
            atol: self.atol,
        }
        .validate()
        .map_err(|e| prefixed("atol", e))?;
        bounded(
            "settle-speed",
            self.settle_speed,
            relief_valve::model::params::SCALE_LIMIT,
        )?;
        if self.settle_speed < 0.0 {
            return Err(CliError(format!(
                "--settle-speed {} must be >= 0",
                readable(self.settle_speed)
            )));
        }
        let options = SimOptions {
            method: self.method,
            tolerances: Tolerances {
                rtol: self.rtol,
                atol: self.atol,
            },
            impacts: ImpactPolicy {
                bypass: !self.no_bypass,
                settle_speed: self.settle_speed,
            },
            ..SimOptions::default()
        };
        options.validate::<3>()?;
        Ok(options)
    }

    fn rtol_or_atol(&self, flag: &str) -> f64 {
        if flag == "rtol" { self.rtol } else { self.atol }
    }
}

#[derive(Args, Debug, Clone)]
pub struct InitialArgs {
    /// Initial lift y1 (>= 0).
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 0.0)]
    pub lift: f64,
    /// Initial velocity y2.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long, default_value_t = 0.0)]
    pub velocity: f64,
    /// Initial pressure y3 (>= 0); defaults to δ, the release state.
    #[arg(value_parser = crate::common::number, allow_negative_numbers = true, long)]
    pub pressure: Option<f64>,
}

impl InitialArgs {
    /// The initial state, each value checked against its domain and the model's scale, named
    /// as its flag.
    pub fn state(&self, params: &ValveParams) -> CliResult<State<3>> {
        let y = [
            self.lift,
            self.velocity,
            self.pressure.unwrap_or(params.delta),
        ];
        relief_valve::model::params::validate_state(&y).map_err(|e| domain(e.name, e))?;
        for (flag, v) in [("lift", y[0]), ("velocity", y[1]), ("pressure", y[2])] {
            bounded(flag, v, relief_valve::model::params::SCALE_LIMIT)?;
        }
        Ok(State::<3>::new(y[0], y[1], y[2]))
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
    let start = initial.state(&params)?;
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

    /// A write error of this file, naming it.
    pub fn failed(&self, e: std::io::Error) -> CliError {
        CliError(format!("cannot write {}: {e}", self.path.display()))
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
    let written = out.writer().write_all(text.as_bytes());
    written.map_err(|e| out.failed(e))?;
    out.finish()
}

/// The parser of every number flag: a finite value within ±1e100. No quantity of the model or
/// of its runs is beyond that (parameters beyond it overflow the model's products, times
/// beyond the longest run), so NaN, the infinities and 1e308 are refused by clap, in one line
/// naming the flag, before any command looks at them.
pub fn number(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| "not a number".to_string())?;
    if !v.is_finite() {
        return Err("must be a finite number".into());
    }
    let limit = relief_valve::model::params::SCALE_LIMIT;
    if v.abs() > limit {
        return Err(format!(
            "{} is beyond ±{} (no quantity of the model is that large)",
            readable(v),
            readable(limit)
        ));
    }
    Ok(v)
}

/// The parser of the model parameters' flags: any number, NaN and the infinities included, so
/// that the parameter's own domain ([`ModelArgs::params`], which every command calls before any
/// work) refuses it with the message the library and the Python package give.
pub fn parameter(text: &str) -> Result<f64, String> {
    text.trim().parse().map_err(|_| "not a number".to_string())
}

/// Refuses a non-finite value with the flag's name.
pub fn finite(flag: &str, v: f64) -> CliResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CliError(format!("--{flag} {v} must be finite")))
    }
}

/// A finite value within `±limit`: beyond, the quantity is absurd for the model (its products
/// overflow) and the work it asks for has no bound.
pub fn bounded(flag: &str, v: f64, limit: f64) -> CliResult<f64> {
    finite(flag, v)?;
    if v.abs() > limit {
        return Err(CliError(format!(
            "--{flag} {} is beyond ±{}",
            readable(v),
            readable(limit)
        )));
    }
    Ok(v)
}

/// The largest magnitude of a parameter value an analysis continues or scans to. The fuzz of
/// `tests/cli_fuzz.rs` found `continue --to 1e9` (q) and `homoclinic --from 1e20` (δ) running for
/// more than a minute (every simulation there ends only at the progress guard); at 1e6 they end
/// in under a second.
pub const ANALYSIS_RANGE: f64 = 1e6;

/// A parameter value an analysis goes to: finite and within ±[`ANALYSIS_RANGE`].
pub fn analysis_value(flag: &str, v: f64) -> CliResult<f64> {
    bounded(flag, v, ANALYSIS_RANGE)
}

/// A count within `[min, max]`, named as its flag.
pub fn count(flag: &str, n: usize, min: usize, max: usize, what: &str) -> CliResult<usize> {
    relief_valve::limits::check_count("", n, min, max, what).map_err(|e| limit(flag, e))
}

/// A run time in `[0, MAX_RUN_TIME]`, positive when `positive`.
pub fn run_time(flag: &str, t: f64, positive: bool) -> CliResult<f64> {
    let t = relief_valve::limits::check_run_time("", t).map_err(|e| limit(flag, e))?;
    if positive && t == 0.0 {
        return Err(CliError(format!("--{flag} 0 must be positive")));
    }
    Ok(t)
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

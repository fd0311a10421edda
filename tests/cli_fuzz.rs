//! A fuzz of `valve`: every subcommand × every value flag × a set of hostile values, each run
//! under a deadline. The subcommands and flags come from the program's own help (`valve --help`,
//! `valve CMD --help`, which clap writes from its command description), so a new flag is fuzzed
//! without touching this file.
//!
//! What each run must do, decided by the value:
//! - every run: end before the deadline (no hang), by an exit status (no signal), never panic,
//!   and write at most one line to stderr;
//! - a value no number flag accepts (NaN, the infinities, ±1e308 — beyond the ±1e100 every number
//!   flag is parsed within —, an empty or garbage text): status 2, the line naming the flag;
//! - a value that may be in a flag's domain (0, -0, -1, tiny, 2⁶⁴, ...), and any value of a
//!   flag that names a file: status 0, or status 1 or 2 with the one line.
//!
//! CI runs a bounded, deterministic sample: every flag with `REFUSED_PER_FLAG` of the refused
//! values (rotating, so each value meets many flags), and every `IN_RANGE_STRIDE`-th run of the
//! in-range values (by a fixed order). `VALVE_FUZZ=full`
//! runs all of them (minutes) and prints the counts and every refusal that did not name its flag.

mod cli_run;
mod support;

use std::collections::BTreeMap;

use cli_run::{Run, run};

/// A run that takes longer than this hangs (the cheap base runs below take well under a
/// second; a refusal, milliseconds).
const DEADLINE: f64 = 60.0;

/// A real valve's parameter file (the §6 case), for the commands that need one.
const VALVE_FILE: &str = "valve.toml";
/// A pipe file (examples/pipe-steel-20mm.toml), for the commands that need one.
const PIPE_FILE: &str = "pipe.toml";

/// Values every number flag refuses (and every count and choice flag: they are no integers or
/// names either).
const REFUSED: &[&str] = &[
    "nan", "inf", "-inf", "1e308", "-1e308", "", "abc", "1e", "0x10",
];

/// Values that may be in a flag's domain.
const IN_RANGE: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e-308",
    "1e100",
    "-1e100",
    "4294967296",
    "18446744073709551616",
    "0.5",
    "7",
];

/// In the CI sample, this many of the refused values per flag.
const REFUSED_PER_FLAG: usize = 3;

/// In the CI sample, one in-range run in this many.
const IN_RANGE_STRIDE: usize = 23;

/// Options that make each subcommand's run cheap and complete (its required flags among them).
/// They are no list of the flags fuzzed: a flag missing here is fuzzed all the same (with the
/// command's defaults), and a subcommand missing here runs with none.
fn base(subcommand: &str) -> &'static [&'static str] {
    match subcommand {
        "simulate" => &["--t-end", "1"],
        "bench" => &["--t-end", "1", "--repeat", "1", "--method", "taylor"],
        "family" => &["--n", "2"],
        "border" => &["--tol", "1e-3"],
        "poincare" => &["--q", "0.02", "--transient", "2", "--samples", "2"],
        "bifurcation" => &[
            "--from",
            "0.01",
            "--to",
            "0.011",
            "--n",
            "2",
            "--transient",
            "2",
            "--samples",
            "2",
        ],
        "map" => &["--scan", "20"],
        "continue" => &[
            "--from",
            "0.0135",
            "--to",
            "0.0136",
            "--transient",
            "20",
            "--samples",
            "8",
            "--max-points",
            "3",
        ],
        "homoclinic" => &["--from", "9", "--to", "11", "--n", "2"],
        "regimes" => &[
            "--x-from",
            "0.01",
            "--x-to",
            "0.011",
            "--y-from",
            "9",
            "--y-to",
            "10",
            "--nx",
            "2",
            "--ny",
            "2",
            "--transient",
            "5",
            "--samples",
            "4",
            "--max-period",
            "2",
        ],
        "scale" => &[
            "--from-dimensionless",
            "--precompression",
            "0.002",
            "--mass",
            "0.1",
            "--stiffness",
            "1e4",
            "--seat-diameter",
            "0.01",
            "--discharge-coefficient",
            "0.7",
            "--density",
            "1000",
            "--bulk-modulus",
            "1e9",
        ],
        "circuit" => &["--t-end", "0.001", "--output", "circuit.csv"],
        // The valve file is written into the fuzz's working folder before the runs.
        "characteristic" => &["--params", VALVE_FILE, "--n", "3"],
        "chart" => &[
            "--params",
            VALVE_FILE,
            "--pipe",
            PIPE_FILE,
            "--flows",
            "1e-3..2e-3",
            "--lengths",
            "1..2",
            "--nflow",
            "2",
            "--nlength",
            "2",
            "--cycles",
            "8",
            "--no-hopf",
            "--output",
            "chart.csv",
        ],
        _ => &[],
    }
}

/// A flag that takes a value, from the help.
#[derive(Debug, Clone)]
struct Flag {
    name: String,
    /// Its help speaks of a file (its value is a path: any text is a name).
    path: bool,
}

fn help(args: &[&str]) -> String {
    let r = run(args, DEADLINE);
    assert_eq!(r.code, Some(0), "{r:?}");
    r.stdout
}

/// The subcommands `valve --help` lists (without `help`).
fn subcommands() -> Vec<String> {
    let text = help(&["--help"]);
    let mut names = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        if line.starts_with("Commands:") {
            inside = true;
            continue;
        }
        if inside {
            if !line.starts_with("  ") {
                break;
            }
            if let Some(name) = line.split_whitespace().next()
                && !line.starts_with("   ")
                && name != "help"
            {
                names.push(name.to_string());
            }
        }
    }
    assert!(names.len() >= 10, "subcommands parsed from help: {names:?}");
    names
}

/// The value flags of `valve SUBCOMMAND --help`: its option lines with a `<VALUE>`.
fn value_flags(subcommand: &str) -> Vec<Flag> {
    let text = help(&[subcommand, "--help"]);
    let mut flags: Vec<Flag> = Vec::new();
    let mut current: Option<(Flag, String)> = None;
    let finish = |current: &mut Option<(Flag, String)>, flags: &mut Vec<Flag>| {
        if let Some((mut flag, description)) = current.take() {
            flag.path = ["CSV", "SVG", "JSON", "TOML", "file"]
                .iter()
                .any(|w| description.contains(w));
            flags.push(flag);
        }
    };
    for line in text.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with('-') {
            finish(&mut current, &mut flags);
            let Some(long) = trimmed
                .split_whitespace()
                .find(|t| t.starts_with("--"))
                .map(|t| t.trim_end_matches(',').to_string())
            else {
                continue;
            };
            if trimmed.contains('<') && long != "--help" {
                // The description starts on the option's line when it fits there.
                current = Some((
                    Flag {
                        name: long,
                        path: false,
                    },
                    trimmed.to_string(),
                ));
            }
        } else if let Some((_, description)) = current.as_mut() {
            description.push_str(trimmed);
            description.push(' ');
        }
    }
    finish(&mut current, &mut flags);
    flags
}

/// The command line: the base without the fuzzed flag's own pair, then `--flag=value`.
fn command_line(subcommand: &str, flag: &str, value: &str) -> Vec<String> {
    let mut args = vec![subcommand.to_string()];
    let base = base(subcommand);
    let mut i = 0;
    while i < base.len() {
        let takes_value = i + 1 < base.len() && !base[i + 1].starts_with("--");
        if base[i] == flag {
            i += if takes_value { 2 } else { 1 };
            continue;
        }
        args.push(base[i].to_string());
        i += 1;
    }
    args.push(format!("{flag}={value}"));
    args
}

/// What went wrong with one run, if anything.
fn judge(r: &Run, flag: &Flag, must_refuse: bool) -> Result<(), String> {
    if r.hung {
        return Err(format!("hung (killed after {DEADLINE} s)"));
    }
    let Some(code) = r.code else {
        return Err("ended by a signal".into());
    };
    if r.stderr.contains("panicked") || r.stderr.contains("internal error") || code == 101 {
        return Err(format!("panicked: {}", r.stderr.trim()));
    }
    let lines = r.lines();
    if lines.len() > 1 {
        return Err(format!("{} lines on stderr", lines.len()));
    }
    if must_refuse {
        if code != 2 {
            return Err(format!("status {code}, not 2"));
        }
        if !lines.first().is_some_and(|l| l.contains(&flag.name)) {
            return Err(format!("the line does not name {}", flag.name));
        }
        return Ok(());
    }
    match code {
        0 => Ok(()),
        1 | 2 if lines.len() == 1 && lines[0].starts_with("valve: ") => Ok(()),
        _ => Err(format!("status {code} with {:?}", r.stderr)),
    }
}

#[test]
fn hostile_values_of_every_flag_of_every_subcommand() {
    let full = std::env::var("VALVE_FUZZ").is_ok_and(|v| v == "full");
    let dir = support::scratch("fuzz", "cwd");
    std::env::set_current_dir(&dir).unwrap();
    std::fs::write(
        VALVE_FILE,
        include_str!("../docs/figures/characteristic-s6.toml"),
    )
    .unwrap();
    std::fs::write(PIPE_FILE, include_str!("../examples/pipe-steel-20mm.toml")).unwrap();
    let started = std::time::Instant::now();
    let (mut runs, mut failures, mut flags_seen) = (0usize, Vec::new(), 0usize);
    let mut by_outcome: BTreeMap<String, usize> = BTreeMap::new();
    let mut unnamed = Vec::new();
    let mut in_range_index = 0usize;
    let mut slowest = (0.0f64, String::new());
    for subcommand in subcommands() {
        for flag in value_flags(&subcommand) {
            flags_seen += 1;
            // The CI sample: REFUSED_PER_FLAG of the refused values, rotating with the flag so
            // that every value is tried on some flags.
            let refused = (0..REFUSED.len())
                .filter(|k| full || (k + flags_seen) % REFUSED.len() < REFUSED_PER_FLAG)
                .map(|k| (REFUSED[k], !flag.path));
            let values = refused.chain(IN_RANGE.iter().map(|v| (*v, false)));
            for (value, must_refuse) in values {
                if IN_RANGE.contains(&value) {
                    in_range_index += 1;
                    if !full && !in_range_index.is_multiple_of(IN_RANGE_STRIDE) {
                        continue;
                    }
                }
                let args = command_line(&subcommand, &flag.name, value);
                let refs: Vec<&str> = args.iter().map(String::as_str).collect();
                let r = run(&refs, DEADLINE);
                runs += 1;
                if r.seconds > slowest.0 {
                    slowest = (r.seconds, args.join(" "));
                }
                let outcome = match r.code {
                    Some(c) => format!("exit {c}"),
                    None => "signal".into(),
                };
                *by_outcome.entry(outcome).or_default() += 1;
                if r.code == Some(2)
                    && !must_refuse
                    && !r.stderr.contains(&flag.name)
                    && !r.stderr.contains("missing required")
                {
                    unnamed.push(format!("{}: {}", args.join(" "), r.stderr.trim()));
                }
                if let Err(why) = judge(&r, &flag, must_refuse) {
                    failures.push(format!(
                        "valve {}: {why}: {}",
                        args.join(" "),
                        r.stderr.trim()
                    ));
                }
            }
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    eprintln!(
        "cli fuzz ({}): {flags_seen} value flags, {runs} runs in {seconds:.1} s; {by_outcome:?}; \
         slowest {:.2} s: valve {}",
        if full { "full" } else { "CI sample" },
        slowest.0,
        slowest.1
    );
    if full {
        eprintln!(
            "{} in-range refusals that do not name the fuzzed flag:",
            unnamed.len()
        );
        for u in &unnamed {
            eprintln!("  valve {u}");
        }
    }
    assert!(flags_seen > 100, "only {flags_seen} value flags parsed");
    assert!(
        failures.is_empty(),
        "{} of {runs} runs failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

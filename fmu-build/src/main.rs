//! `cargo run --release -p fmu-build`: builds the release cdylib and packages, for every FMU of
//! the registry (`relief_valve::components::ADAPTERS`), `target/fmu/<modelIdentifier>.fmu`
//! (FMI 2.0) and `target/fmu/<modelIdentifier>-fmi3.fmu` (FMI 3.0), each with the same shared
//! library copied under its `modelIdentifier` (it exports the `fmi2*` and `fmi3*` functions of
//! every model; `Instantiate` chooses the model by guid / instantiation token). Prints the path
//! of every `.fmu`, the thesis FMU's FMI 2.0 then FMI 3.0 first.
//!
//! `--update-model-description` also rewrites the checked-in
//! `modelDescription/<modelIdentifier>/fmi{2,3}/modelDescription.xml` from the Rust variable
//! tables (a test checks that they agree).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use fmu_build::{documentation, reference, systems};
use relief_valve::components::ADAPTERS;
use relief_valve::fmi::model_interface::Version;
use relief_valve::fmi::registry::Adapter;
use zip::write::SimpleFileOptions;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn build_library(root: &Path) -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "--lib", "-p", "relief_valve"])
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build --release --lib failed ({status})"));
    }
    let lib = target_dir(root).join("release").join("librelief_valve.so");
    if !lib.is_file() {
        return Err(format!("{} was not built", lib.display()));
    }
    Ok(lib)
}

/// The platform folder and file suffix of a version.
fn layout(version: Version) -> (&'static str, &'static str, &'static str) {
    match version {
        Version::Fmi2 => ("fmi2", "linux64", ""),
        Version::Fmi3 => ("fmi3", "x86_64-linux", "-fmi3"),
    }
}

/// Writes (with `update`) or compares the checked-in description of an adapter and version.
fn checked_in(
    root: &Path,
    adapter: &Adapter,
    version: Version,
    text: &str,
    update: bool,
) -> Result<(), String> {
    let (folder, _, _) = layout(version);
    let path = root
        .join("modelDescription")
        .join(adapter.model_identifier())
        .join(folder)
        .join("modelDescription.xml");
    if update {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text) {
        eprintln!(
            "warning: {} differs from the Rust variable table; run with --update-model-description",
            path.display()
        );
    }
    Ok(())
}

/// What goes under `extra/`: the native reference result of the thesis FMU's default experiment.
fn extras(adapter: &Adapter) -> Result<Vec<(String, Vec<u8>)>, String> {
    if adapter.model_identifier() != reference::IDENTIFIER {
        return Ok(Vec::new());
    }
    let (samples, events) = reference::default_experiment()?;
    Ok(vec![
        ("extra/reference/samples.csv".into(), samples.into_bytes()),
        ("extra/reference/events.csv".into(), events.into_bytes()),
    ])
}

fn package(fmu: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    let file = std::fs::File::create(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", fmu.display()))?;
    Ok(())
}

fn run() -> Result<Vec<PathBuf>, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let update = args.iter().any(|a| a == "--update-model-description");
    let skip_build = args.iter().any(|a| a == "--no-build");
    if let Some(bad) = args
        .iter()
        .find(|a| *a != "--update-model-description" && *a != "--no-build")
    {
        return Err(format!(
            "unknown argument {bad} (use --update-model-description, --no-build)"
        ));
    }
    let root = workspace_root();
    for adapter in ADAPTERS {
        (adapter.check)().map_err(|e| format!("{}: {e}", adapter.model_identifier()))?;
    }
    let lib = if skip_build {
        target_dir(&root).join("release").join("librelief_valve.so")
    } else {
        build_library(&root)?
    };
    let binary = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    let out_dir = target_dir(&root).join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let mut written = Vec::new();
    for adapter in ADAPTERS {
        let id = adapter.model_identifier();
        let html = documentation::index_html(adapter);
        let extra = extras(adapter)?;
        for version in [Version::Fmi2, Version::Fmi3] {
            let xml = (adapter.model_description)(version)
                .map_err(|e| format!("{id}: model description ({version:?}): {e}"))?;
            checked_in(&root, adapter, version, &xml, update)?;
            let (_, platform, suffix) = layout(version);
            let mut entries: Vec<(String, &[u8])> = vec![
                ("modelDescription.xml".into(), xml.as_bytes()),
                (format!("binaries/{platform}/{id}.so"), &binary),
                ("documentation/index.html".into(), html.as_bytes()),
            ];
            entries.extend(extra.iter().map(|(n, b)| (n.clone(), b.as_slice())));
            let fmu = out_dir.join(format!("{id}{suffix}.fmu"));
            package(&fmu, &entries)?;
            written.push(fmu);
        }
    }
    written.extend(systems::write_all(&out_dir)?);
    Ok(written)
}

fn main() -> ExitCode {
    match run() {
        Ok(fmus) => {
            for fmu in fmus {
                println!("{}", fmu.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}

//! `cargo run --release -p fmu-build`: builds the release cdylib and packages
//! `target/fmu/ReliefValve.fmu` (FMI 2.0) and `target/fmu/ReliefValve-fmi3.fmu` (FMI 3.0), both
//! Model Exchange and Co-Simulation, from the same shared library (it exports the `fmi2*` and the
//! `fmi3*` functions, which do not clash). Prints the FMI 2.0 path, then the FMI 3.0 path.
//!
//! `--update-model-description` also rewrites the checked-in `modelDescription/modelDescription.xml`
//! and `modelDescription/fmi3/modelDescription.xml` from the Rust variable table (a test checks
//! that they agree).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use fmu_build::{documentation, reference};
use relief_valve::fmi::model_description::{self, MODEL_IDENTIFIER};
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

fn run() -> Result<(PathBuf, PathBuf), String> {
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
    let xml =
        model_description::model_description().map_err(|e| format!("model description: {e}"))?;
    let xml3 = model_description::model_description_fmi3()
        .map_err(|e| format!("model description (FMI 3.0): {e}"))?;
    let md_dir = root.join("modelDescription");
    for (checked_in, text) in [
        (md_dir.join("modelDescription.xml"), &xml),
        (md_dir.join("fmi3").join("modelDescription.xml"), &xml3),
    ] {
        if update {
            if let Some(dir) = checked_in.parent() {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            std::fs::write(&checked_in, text)
                .map_err(|e| format!("{}: {e}", checked_in.display()))?;
            eprintln!("wrote {}", checked_in.display());
        } else if std::fs::read_to_string(&checked_in).ok().as_deref() != Some(text.as_str()) {
            eprintln!(
                "warning: {} differs from the Rust variable table; run with --update-model-description",
                checked_in.display()
            );
        }
    }
    let lib = if skip_build {
        target_dir(&root).join("release").join("librelief_valve.so")
    } else {
        build_library(&root)?
    };
    let binary = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    let (samples, events) = reference::default_experiment()?;
    let html = documentation::index_html();

    let out_dir = target_dir(&root).join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let package = |file_name: String, xml: &str, platform: &str| -> Result<PathBuf, String> {
        let fmu = out_dir.join(file_name);
        let file = std::fs::File::create(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
        let mut zip = zip::ZipWriter::new(file);
        let options =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        let entries: [(String, &[u8]); 5] = [
            ("modelDescription.xml".into(), xml.as_bytes()),
            (
                format!("binaries/{platform}/{MODEL_IDENTIFIER}.so"),
                &binary,
            ),
            ("documentation/index.html".into(), html.as_bytes()),
            ("extra/reference/samples.csv".into(), samples.as_bytes()),
            ("extra/reference/events.csv".into(), events.as_bytes()),
        ];
        for (name, bytes) in entries {
            zip.start_file(name.as_str(), options)
                .map_err(|e| format!("{name}: {e}"))?;
            zip.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
        }
        zip.finish()
            .map_err(|e| format!("{}: {e}", fmu.display()))?;
        Ok(fmu)
    };
    let fmu2 = package(format!("{MODEL_IDENTIFIER}.fmu"), &xml, "linux64")?;
    let fmu3 = package(
        format!("{MODEL_IDENTIFIER}-fmi3.fmu"),
        &xml3,
        "x86_64-linux",
    )?;
    Ok((fmu2, fmu3))
}

fn main() -> ExitCode {
    match run() {
        Ok((fmu2, fmu3)) => {
            println!("{}", fmu2.display());
            println!("{}", fmu3.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}

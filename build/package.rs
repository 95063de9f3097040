//! Packages the FMU: `cargo run --release --bin package-fmu [-- OUTPUT.fmu]`.
//!
//! Cargo builds the library (rlib and the cdylib) before this program; the packager takes the shared
//! library from next to its own executable and writes `<modelIdentifier>.fmu`, a zip of
//!
//! ```text
//! modelDescription.xml                 generated from the variable table (as modelDescription/ holds it)
//! binaries/linux64/<modelIdentifier>.so
//! resources/default.toml               the default rotor (the rotor_file parameter's default)
//! ```
//! With `--update-model-description` it only rewrites `modelDescription/modelDescription.xml`.

use rubsim::fmi::Slave;
use rubsim::fmi::model_description::model_description;
use rubsim::fmu::RotorSlave;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn package(output: &Path) -> Result<(), String> {
    let identifier = RotorSlave::info().model_identifier;
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let library = exe.parent().ok_or("no directory for the packager")?.join(format!("lib{identifier}.so"));
    let binary = std::fs::read(&library)
        .map_err(|e| format!("cannot read {}: {e} (build with cargo build --release)", library.display()))?;
    let rotor = std::fs::read(repository().join("rotors/default.toml")).map_err(|e| e.to_string())?;

    let file =
        std::fs::File::create(output).map_err(|e| format!("cannot create {}: {e}", output.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options =
        SimpleFileOptions::default().compression_method(CompressionMethod::Deflated).unix_permissions(0o644);
    let description = model_description::<RotorSlave>();
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (format!("binaries/linux64/{identifier}.so"), &binary),
        ("resources/default.toml".into(), &rotor),
    ];
    for (name, data) in entries {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = if args.iter().any(|a| a == "--update-model-description") {
        let path = repository().join("modelDescription/modelDescription.xml");
        std::fs::write(&path, model_description::<RotorSlave>()).map(|_| path).map_err(|e| e.to_string())
    } else {
        let output = args.first().map(PathBuf::from).unwrap_or_else(|| {
            repository().join("target").join(format!("{}.fmu", RotorSlave::info().model_identifier))
        });
        package(&output).map(|_| output)
    };
    match result {
        Ok(path) => {
            println!("{}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

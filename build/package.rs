//! Packages the FMU: `cargo run --release --bin package-fmu [-- [--rotor ROTOR.toml] [OUTPUT.fmu]]`.
//!
//! Cargo builds the library (rlib and the cdylib) before this program; the packager takes the shared
//! library from next to its own executable and writes a zip of
//!
//! ```text
//! modelDescription.xml                 the variables of the rotor (fmu::interface::RotorInterface)
//! binaries/linux64/<modelIdentifier>.so
//! resources/<stem>.toml                the rotor file (the rotor_file parameter's start value)
//! ```
//! Without `--rotor`, the rotor is `rotors/default.toml` shipped as `resources/default.toml`, and the
//! FMU is `target/rubsim.fmu`; with it, the FMU is `target/<stem>.fmu` unless OUTPUT is given. The
//! library builds the same variable table from the shipped file at fmi2Instantiate.
//! With `--update-model-description` it only rewrites `modelDescription/modelDescription.xml` (the
//! default rotor's).

use rubsim::config::RotorConfig;
use rubsim::fmu::interface::RotorInterface;
use rubsim::fmu::rotor_file::DEFAULT_NAME;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A rotor file to package: its text, and the name it is shipped under.
struct Rotor {
    text: Vec<u8>,
    name: String,
}

impl Rotor {
    fn default_rotor() -> Result<Rotor, String> {
        let path = repository().join("rotors").join(DEFAULT_NAME);
        let text = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Ok(Rotor { text, name: DEFAULT_NAME.into() })
    }

    /// `path`, shipped as `<stem>.toml`.
    fn from_file(path: &Path) -> Result<Rotor, String> {
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .filter(|s| !s.is_empty())
            .ok_or_else(|| format!("{} has no file name to name the FMU after", path.display()))?;
        let text = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Ok(Rotor { text, name: format!("{stem}.toml") })
    }

    fn stem(&self) -> &str {
        self.name.strip_suffix(".toml").unwrap_or(&self.name)
    }

    /// The interface the library will build from the shipped file.
    fn interface(&self) -> Result<RotorInterface, String> {
        let text = std::str::from_utf8(&self.text).map_err(|_| format!("{} is not UTF-8 text", self.name))?;
        let config = RotorConfig::from_toml_str(text).map_err(|e| format!("{}: {e}", self.name))?;
        RotorInterface::new(&config, &self.name).map_err(|e| format!("{}: {e}", self.name))
    }
}

fn package(rotor: &Rotor, output: &Path) -> Result<(), String> {
    let interface = rotor.interface()?;
    let identifier = &interface.description().info.model_identifier;
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let library = exe.parent().ok_or("no directory for the packager")?.join(format!("lib{identifier}.so"));
    let binary = std::fs::read(&library)
        .map_err(|e| format!("cannot read {}: {e} (build with cargo build --release)", library.display()))?;

    let file =
        std::fs::File::create(output).map_err(|e| format!("cannot create {}: {e}", output.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options =
        SimpleFileOptions::default().compression_method(CompressionMethod::Deflated).unix_permissions(0o644);
    let description = interface.description().xml();
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (format!("binaries/linux64/{identifier}.so"), &binary),
        (format!("resources/{}", rotor.name), &rotor.text),
    ];
    for (name, data) in entries {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// What the command line asks for.
enum Task {
    UpdateModelDescription,
    Package { rotor: Option<PathBuf>, output: Option<PathBuf> },
}

fn task(args: &[String]) -> Result<Task, String> {
    if args.iter().any(|a| a == "--update-model-description") {
        return Ok(Task::UpdateModelDescription);
    }
    let (mut rotor, mut output) = (None, None);
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--rotor" => rotor = Some(PathBuf::from(args.next().ok_or("--rotor needs a rotor file")?)),
            option if option.starts_with('-') => return Err(format!("unknown option {option}")),
            path if output.is_none() => output = Some(PathBuf::from(path)),
            extra => return Err(format!("one output only, got another: {extra}")),
        }
    }
    Ok(Task::Package { rotor, output })
}

fn run(args: &[String]) -> Result<PathBuf, String> {
    match task(args)? {
        Task::UpdateModelDescription => {
            let path = repository().join("modelDescription/modelDescription.xml");
            let xml = Rotor::default_rotor()?.interface()?.description().xml();
            std::fs::write(&path, xml).map_err(|e| e.to_string())?;
            Ok(path)
        }
        Task::Package { rotor, output } => {
            let (rotor, default_output) = match rotor {
                None => (Rotor::default_rotor()?, "rubsim".to_string()),
                Some(path) => {
                    let rotor = Rotor::from_file(&path)?;
                    let stem = rotor.stem().to_string();
                    (rotor, stem)
                }
            };
            let output =
                output.unwrap_or_else(|| repository().join("target").join(format!("{default_output}.fmu")));
            package(&rotor, &output)?;
            Ok(output)
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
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

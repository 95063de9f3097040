//! The `rubsim` command line: each command is a thin call into the library.

use clap::{Args, Parser, Subcommand, ValueEnum};
use rubsim::analysis::campbell::CampbellSettings;
use rubsim::analysis::mode_shapes::mode_shapes;
use rubsim::analysis::study::campbell_study;
use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::report::{csv, plot};
use rubsim::solve::modal::{ModalOptions, ModalProblem};
use rubsim::{Error, rpm_to_rad_s};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Rotordynamics of a counter-rotating aero-engine dual rotor with inter-shaft rub-impact.
///
/// Every command reads a rotor file (TOML; `rubsim config` prints the default one, which is used when
/// no --config is given), writes CSV tables and SVG pictures into --out, and prints what it wrote.
#[derive(Parser)]
#[command(name = "rubsim", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Campbell diagrams and critical speeds: each rotor alone without rub, and the coupled dual rotor
    /// with the rub treated as a linear spring (the paper's "with and without rubbing" comparison).
    ///
    /// Writes campbell.csv (every branch at every speed), critical_speeds.csv (every crossing of the
    /// unbalance excitation lines f = Ω_L/2π and f = |λ|Ω_L/2π, critical ones flagged) and one
    /// campbell_<case>.svg per case. Speeds are LPR speeds; the HPR turns at speed_ratio times it.
    Campbell(CampbellArgs),
    /// Mode shapes at one LPR speed: frequencies, damping, whirl, and each node's orbit and deflection.
    ///
    /// Writes modes_<speed>rpm.csv and modes_<speed>rpm.svg.
    Modes(ModesArgs),
    /// Checks a rotor file and prints it as the program reads it (the default rotor without --config).
    Config(ConfigArgs),
}

#[derive(Args)]
struct Common {
    /// Rotor file (TOML). Without it the built-in default rotor (rotors/default.toml) is used.
    #[arg(long, short)]
    config: Option<PathBuf>,
    /// Output directory (created if needed).
    #[arg(long, short, default_value = "results")]
    out: PathBuf,
}

#[derive(Args)]
struct CampbellArgs {
    #[command(flatten)]
    common: Common,
    /// Lowest LPR speed, rpm.
    #[arg(long, default_value_t = 0.0)]
    min_rpm: f64,
    /// Highest LPR speed, rpm.
    #[arg(long, default_value_t = 12000.0)]
    max_rpm: f64,
    /// Number of speeds in the grid (critical speeds are refined between grid points).
    #[arg(long, default_value_t = 121)]
    points: usize,
    /// Upper frequency of the diagram, Hz.
    #[arg(long, default_value_t = 400.0)]
    max_frequency_hz: f64,
    /// Rub spring stiffness for the coupled case, N/m. Default: Liu's tangent stiffness at
    /// rub.modal_penetration_m of the rotor file.
    #[arg(long)]
    rub_stiffness_n_m: Option<f64>,
    /// Include damping (bearings, Rayleigh) in the eigenproblem; default is undamped.
    #[arg(long)]
    damped: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum System {
    /// Both rotors, coupled by the rub spring.
    Coupled,
    /// The low-pressure rotor alone.
    Lpr,
    /// The high-pressure rotor alone.
    Hpr,
}

#[derive(Args)]
struct ModesArgs {
    #[command(flatten)]
    common: Common,
    /// LPR speed, rpm.
    #[arg(long, default_value_t = 5000.0)]
    speed_rpm: f64,
    /// Number of modes, lowest first.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Which system to analyse.
    #[arg(long, value_enum, default_value_t = System::Coupled)]
    system: System,
    /// Rub spring for the coupled system, N/m (0 for none). Default: Liu's tangent stiffness at
    /// rub.modal_penetration_m.
    #[arg(long)]
    rub_stiffness_n_m: Option<f64>,
    /// Include damping in the eigenproblem.
    #[arg(long)]
    damped: bool,
}

#[derive(Args)]
struct ConfigArgs {
    /// Rotor file to check; without it the default rotor is printed.
    #[arg(long, short)]
    config: Option<PathBuf>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Campbell(args) => run_campbell(&args),
        Command::Modes(args) => run_modes(&args),
        Command::Config(args) => run_config(&args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn load(config: &Option<PathBuf>) -> Result<RotorConfig, Error> {
    Ok(match config {
        Some(path) => RotorConfig::from_file(path)?,
        None => RotorConfig::default_rotor(),
    })
}

fn write(dir: &Path, name: &str, contents: &str) -> Result<PathBuf, Error> {
    let fail = |path: &Path, e: std::io::Error| Error::Output {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e))?;
    let path = dir.join(name);
    std::fs::write(&path, contents).map_err(|e| fail(&path, e))?;
    Ok(path)
}

fn picture(result: Result<String, String>, path: &str) -> Result<String, Error> {
    result.map_err(|reason| Error::Output { path: path.to_string(), reason })
}

fn run_campbell(args: &CampbellArgs) -> Result<(), Error> {
    let rotor = load(&args.common.config)?;
    if !(args.min_rpm >= 0.0 && args.max_rpm > args.min_rpm && args.max_rpm.is_finite()) {
        return Err(Error::Output {
            path: "--min-rpm/--max-rpm".into(),
            reason: "need 0 <= min < max, both finite".into(),
        });
    }
    let mut settings = CampbellSettings::new(args.min_rpm, args.max_rpm, args.points);
    settings.max_frequency_hz = args.max_frequency_hz;
    let started = Instant::now();
    let cases = campbell_study(&rotor, &settings, args.damped, args.rub_stiffness_n_m)?;

    let out = &args.common.out;
    let mut written = vec![
        write(out, "campbell.csv", &csv::campbell_table(&cases, rotor.speed_ratio))?,
        write(out, "critical_speeds.csv", &csv::crossings_table(&cases))?,
    ];
    for case in &cases {
        let name = format!("campbell_{}.svg", case.key);
        let title = format!("Campbell diagram: {} (speed ratio {})", case.name, rotor.speed_ratio);
        written.push(write(out, &name, &picture(plot::campbell_svg(case, &title), &name)?)?);
    }
    print!("{}", csv::critical_speed_summary(&cases));
    println!("computed in {:.1} s; wrote:", started.elapsed().as_secs_f64());
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

fn run_modes(args: &ModesArgs) -> Result<(), Error> {
    let rotor = load(&args.common.config)?;
    let model = match args.system {
        System::Coupled => Model::new(&rotor)?,
        System::Lpr => Model::single_rotor(&rotor, RotorId::Lpr)?,
        System::Hpr => Model::single_rotor(&rotor, RotorId::Hpr)?,
    };
    let rub_spring_n_m = match (&model.rub, args.rub_stiffness_n_m) {
        (Some(_), Some(k)) => k,
        (Some(rub), None) => rub.modal_spring_n_m(),
        (None, _) => 0.0,
    };
    let options = ModalOptions { damped: args.damped, rub_spring_n_m };
    let problem = ModalProblem::new(&model, &options)?;
    let result = problem.modes(rpm_to_rad_s(args.speed_rpm))?;
    let shapes = mode_shapes(&model, &result, args.count);

    let stem = format!("modes_{}rpm", args.speed_rpm);
    let system = match args.system {
        System::Coupled => format!("coupled, rub spring {rub_spring_n_m:.3e} N/m"),
        System::Lpr => "LPR alone".into(),
        System::Hpr => "HPR alone".into(),
    };
    let title = format!("Mode shapes at {} rpm LPR ({system})", args.speed_rpm);
    let svg_name = format!("{stem}.svg");
    let written = [
        write(&args.common.out, &format!("{stem}.csv"), &csv::mode_shapes_table(&shapes))?,
        write(&args.common.out, &svg_name, &picture(plot::mode_shapes_svg(&shapes, &title), &svg_name)?)?,
    ];
    println!("{title}");
    for shape in &shapes {
        println!(
            "  {:<45} damping ratio {:.4}  LPR energy {:.3}",
            shape.title(),
            shape.damping_ratio,
            shape.lpr_energy_fraction
        );
    }
    println!("wrote:");
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

fn run_config(args: &ConfigArgs) -> Result<(), Error> {
    match &args.config {
        Some(path) => {
            let rotor = RotorConfig::from_file(path)?;
            eprintln!("{} is valid", path.display());
            print!("{}", rotor.to_toml_string());
        }
        None => print!("{}", rubsim::config::DEFAULT_ROTOR_TOML),
    }
    Ok(())
}

//! The `rubsim` command line: argument parsing, progress, and a thin call into the library for each
//! command (modal.rs: campbell, modes, stability, config; response.rs: simulate; sweep.rs: sweep, study;
//! unbalance.rs: unbalance; static_deflection.rs: static; track.rs: track and simulate's run-up
//! tracking; bench.rs: bench).

mod bench;
mod checks;
mod modal;
mod output;
mod progress;
mod response;
mod static_deflection;
mod sweep;
mod track;
mod unbalance;

use clap::{Args, Parser, Subcommand, ValueEnum};
use rubsim::Error;
use rubsim::config::RotorConfig;
use std::path::PathBuf;
use std::process::ExitCode;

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
    /// campbell_<case>.svg per case, and with --damped overdamped_roots.csv (the roots that decay
    /// without vibrating: no modes, so neither branches nor crossings). Speeds are LPR speeds; the HPR
    /// turns at speed_ratio times it.
    Campbell(CampbellArgs),
    /// Stability against speed: every damped mode's frequency, damping ratio and log decrement,
    /// branch by branch, with the rub sections open and as linear springs, and the onset of
    /// instability (the lowest speed where a log decrement turns negative), refined between the grid
    /// speeds.
    ///
    /// Writes stability.csv (every branch at every speed), stability_onset.csv,
    /// stability_overdamped.csv (the roots that decay without vibrating, reported apart) and one
    /// stability_<case>.svg per case (log decrement against speed).
    Stability(StabilityArgs),
    /// Mode shapes at one LPR speed: frequencies, damping ratio and log decrement, whirl, and each
    /// node's orbit and deflection.
    ///
    /// Writes modes_<speed>rpm.csv, modes_<speed>rpm.svg (the deflected lines, supports and disks
    /// marked) and modes_<speed>rpm_orbits.svg (each lateral mode's whirl in 3-D), and with --damped
    /// modes_<speed>rpm_overdamped.csv (the roots that decay without vibrating, which are no modes).
    Modes(ModesArgs),
    /// Steady unbalance response against speed: each rotor's unbalances at its own speed (1×LPR and
    /// 1×HPR), at every disk, rub section and support, with the rub sections open and as linear
    /// springs; the peaks with their amplification factors (half-power) and, given an operating
    /// range, their API 684 separation margins.
    ///
    /// Writes unbalance_<case>.csv (x and y amplitude and phase lag, the orbit's axes and whirl of every
    /// probe), unbalance_forces_<case>.csv (each support's force), unbalance_combined_<case>.csv (both
    /// lines together: the largest displacement, and at a rub section the share of its clearance),
    /// unbalance_peaks.csv, and bode_<case>.svg and polar_<case>.svg. Speeds are LPR speeds.
    Unbalance(UnbalanceArgs),
    /// Static deflection under gravity (default 9.80665 m/s² along −y) and static loads: each node's
    /// sag, the supports' reactions, the shear force and bending moment along each shaft, and the
    /// clearance the sag leaves at each rub section.
    ///
    /// Writes static_nodes.csv, static_elements.csv, static_reactions.csv, static_rubs.csv and
    /// static.svg (the deflected lines and the bending moments).
    Static(StaticArgs),
    /// Time response at a constant speed or through a run-up: waveforms, orbit, spectrum, Poincaré
    /// maps of the lateral and torsional motion, rub force.
    ///
    /// Writes response.csv (every channel: rotor speeds and angles; x, y, θz of each disk and rub node;
    /// rub normal and friction force, torques, penetration, relative radial displacement, contact),
    /// poincare.csv (once per LPR revolution) and response.svg; through a run-up also tracking.csv
    /// and tracking.svg (the 1×LPR and 1×HPR lines tracked against speed beside the linear unbalance
    /// response, as `rubsim track` makes them).
    Simulate(SimulateArgs),
    /// Run-up tracking of a recorded time history: the 1×LPR and 1×HPR amplitude and phase of every
    /// recorded disk and rub section against speed (a rig test's tracking filter), beside the steady
    /// unbalance response of the linear system (rub sections open) at the same speeds.
    ///
    /// Reads a CSV with a header: `rubsim simulate`'s response.csv, or an FMU run's (fmpy's
    /// write_csv) with time, lpr_angle (and hpr_angle) and the disks' and rub nodes' _x and _y
    /// outputs. Writes tracking.csv (per point, line and probe: tracked and linear orbit, their
    /// deviation, the distance from the nearest peak in half-power bandwidths) and tracking.svg.
    Track(TrackArgs),
    /// Speed sweep: bifurcation diagram, rub-type map, waterfall and motion class per speed.
    ///
    /// At each LPR speed the transient is integrated and discarded, then a steady window recorded.
    /// Writes sweep_summary.csv (per speed: r_min, r_max, rub type, motion class, main spectral peaks),
    /// sweep_poincare.csv, waterfall.csv, bifurcation.svg, rub_map.svg and waterfall.svg.
    Sweep(SweepArgs),
    /// Parameter study: the same sweep for every combination of friction coefficients and coating
    /// moduli, each in its own folder, plus study_summary.csv and study_rub_map.svg side by side.
    ///
    /// --list-cases, --case K and --gather split a study into independent runs, one a case, for a
    /// cluster (scripts/study_dask.py runs them on dask.distributed workers).
    Study(StudyArgs),
    /// Benchmark: µs per time step, simulated seconds per wall second, and a speed sweep's wall time.
    Bench(BenchArgs),
    /// Checks a rotor file and prints it as the program reads it (the default rotor without --config).
    Config(ConfigArgs),
}

#[derive(Args)]
struct Common {
    /// Rotor file (TOML). Without it the built-in default rotor (rotors/default.toml) is used.
    #[arg(long, short)]
    config: Option<PathBuf>,
    /// Output directory (created if needed, and checked writable before any computation).
    #[arg(long, short, default_value = "results")]
    out: PathBuf,
    /// Change one value of the rotor file, e.g. --set rub.friction_coefficient=0.2 or
    /// --set lpr.disks[1].unbalance_kg_m=2e-4 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
}

/// The speed grid and the modes of a modal analysis over speed (campbell, stability).
#[derive(Args)]
struct ModalGrid {
    /// Lowest LPR speed, rpm (0 or more).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    min_rpm: f64,
    /// Highest LPR speed, rpm (at most 100 000).
    #[arg(long, default_value_t = 12000.0, allow_hyphen_values = true)]
    max_rpm: f64,
    /// Number of speeds in the grid, at least 2 (critical speeds and the onset of instability are
    /// refined between grid points; an instability narrower than the spacing can be missed).
    #[arg(long, default_value_t = 121, allow_negative_numbers = true)]
    points: usize,
    /// Upper frequency of the modes shown and considered, Hz.
    #[arg(long, default_value_t = 400.0, allow_hyphen_values = true)]
    max_frequency_hz: f64,
    /// Rub spring stiffness of the case with rub springs, N/m (0 or more). Default: Liu's tangent
    /// stiffness at rub.modal_penetration_m of the rotor file.
    #[arg(long, allow_hyphen_values = true)]
    rub_stiffness_n_m: Option<f64>,
}

#[derive(Args)]
struct CampbellArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    grid: ModalGrid,
    /// Include damping (bearings, Rayleigh) in the eigenproblem; default is undamped. Roots with a
    /// frequency below a tenth of their modulus (ζ > 0.995) are overdamped, reported apart.
    #[arg(long)]
    damped: bool,
    /// The eigensolver.
    #[arg(long, value_enum, default_value_t = Eigensolver::Auto)]
    eigensolver: Eigensolver,
}

/// The eigensolver of the modal commands.
#[derive(Clone, Copy, ValueEnum)]
enum Eigensolver {
    /// The complete basis up to 250 DOFs, shift-invert above.
    Auto,
    /// Every root, dense: O(n³), for models up to 3000 DOFs.
    Complete,
    /// The lowest roots, sparse shift-invert Arnoldi: linear in the mesh.
    ShiftInvert,
}

impl Eigensolver {
    fn method(self) -> rubsim::solve::modal::EigenMethod {
        use rubsim::solve::modal::EigenMethod;
        match self {
            Eigensolver::Auto => EigenMethod::Auto,
            Eigensolver::Complete => EigenMethod::Complete,
            Eigensolver::ShiftInvert => EigenMethod::ShiftInvert,
        }
    }
}

#[derive(Args)]
struct StabilityArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    grid: ModalGrid,
    /// The eigensolver.
    #[arg(long, value_enum, default_value_t = Eigensolver::Auto)]
    eigensolver: Eigensolver,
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
    /// LPR speed, rpm (signed: negative spins the LPR about −z; |speed| at most 100 000).
    #[arg(long, default_value_t = 5000.0, allow_hyphen_values = true)]
    speed_rpm: f64,
    /// Number of modes, lowest first.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    count: usize,
    /// Which system to analyse.
    #[arg(long, value_enum, default_value_t = System::Coupled)]
    system: System,
    /// Rub spring for the coupled system, N/m (0 for none). Default: Liu's tangent stiffness at
    /// rub.modal_penetration_m.
    #[arg(long, allow_hyphen_values = true)]
    rub_stiffness_n_m: Option<f64>,
    /// Include damping in the eigenproblem (overdamped roots, ζ > 0.995, are reported apart).
    #[arg(long)]
    damped: bool,
    /// The eigensolver.
    #[arg(long, value_enum, default_value_t = Eigensolver::Auto)]
    eigensolver: Eigensolver,
}

#[derive(Args)]
struct UnbalanceArgs {
    #[command(flatten)]
    common: Common,
    /// Lowest LPR speed, rpm (0 or more).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    min_rpm: f64,
    /// Highest LPR speed, rpm (at most 100 000).
    #[arg(long, default_value_t = 10000.0, allow_hyphen_values = true)]
    max_rpm: f64,
    /// Number of speeds, at least 3 (the peaks are refined between them).
    #[arg(long, default_value_t = 401, allow_negative_numbers = true)]
    points: usize,
    /// Operating speed range MIN:MAX of the LPR, rpm (the minimum operating speed and the maximum
    /// continuous one): the separation margins of the peaks are measured from it.
    #[arg(long, value_name = "MIN:MAX", allow_hyphen_values = true)]
    operating_rpm: Option<String>,
    /// More nodes to report, comma separated: node labels (L10, H5) or disk names. Every disk, rub
    /// section and support is reported anyway.
    #[arg(long, value_delimiter = ',')]
    probe: Vec<String>,
    /// Rub spring stiffness of the case with rub springs, N/m (0 or more). Default: Liu's tangent
    /// stiffness at rub.modal_penetration_m of the rotor file.
    #[arg(long, allow_hyphen_values = true)]
    rub_stiffness_n_m: Option<f64>,
}

#[derive(Args)]
struct StaticArgs {
    #[command(flatten)]
    common: Common,
    /// Gravitational acceleration, m/s² (0 for the static loads alone).
    #[arg(long, default_value_t = rubsim::analysis::static_deflection::STANDARD_GRAVITY_M_S2, allow_hyphen_values = true)]
    gravity_m_s2: f64,
    /// The direction gravity pulls in, X,Y in the rotor's cross-section (normalised).
    #[arg(long, default_value = "0,-1", allow_hyphen_values = true)]
    gravity_direction: String,
    /// A static load NODE:FX,FY in N at a node label or disk (repeatable), e.g. --load D4:0,-500.
    #[arg(long, allow_hyphen_values = true)]
    load: Vec<String>,
    /// LPR speed for speed-dependent bearings, rpm (the HPR at the speed ratio times it).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    speed_rpm: f64,
}

#[derive(Args)]
struct SimulateArgs {
    #[command(flatten)]
    common: Common,
    /// Constant LPR speed, rpm (default 5600; signed: negative spins the LPR about −z; |speed| at most
    /// 100 000).
    #[arg(long, conflicts_with = "run_up", allow_hyphen_values = true)]
    speed_rpm: Option<f64>,
    /// LPR speed profile as time:rpm points, linear in between and held after the last, e.g.
    /// --run-up 0:3000,2:7000: times from 0 s up, increasing. The HPR follows at the speed ratio.
    #[arg(long, value_name = "T:RPM,...", allow_hyphen_values = true)]
    run_up: Option<String>,
    /// Simulated time, s (default: 1 s, or the run-up's last time).
    #[arg(long, allow_hyphen_values = true)]
    duration_s: Option<f64>,
    /// Time step as steps per LPR revolution at the highest speed (default 512; exact Poincaré
    /// strobing at constant speed). At least 32 (fewer miss the rub), below 128 coarse (warned).
    #[arg(long, conflicts_with = "dt", allow_negative_numbers = true)]
    steps_per_rev: Option<usize>,
    /// Time step, s (instead of --steps-per-rev; held to the same bounds at the highest speed).
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
    /// Start recording at this time, s (the transient before it is discarded). Default: half the run at
    /// a constant speed (the first half, from rest, is the transient), 0 through a run-up.
    #[arg(long, allow_hyphen_values = true)]
    record_from_s: Option<f64>,
    /// Record every n-th step in response.csv, at least 1 (Poincaré samples are always exact).
    #[arg(long, default_value_t = 8, allow_negative_numbers = true)]
    record_every: usize,
    /// Nodes recorded in response.csv and poincare.csv, comma separated: disk names (D1), node labels
    /// (L10, H5) or a rub node by its section and body (rub_lpr, rub_hpr). Default: every disk and
    /// every rub section's nodes.
    #[arg(long, value_delimiter = ',')]
    watch: Vec<String>,
    /// The recorded node shown in the picture. Default: the LPR's rear-most disk (D4 on the default
    /// rotor).
    #[arg(long)]
    node: Option<String>,
    #[command(flatten)]
    tracking: TrackingOptions,
    #[command(flatten)]
    budget: Budget,
}

/// The tracking filter of a run-up (simulate --run-up, track).
#[derive(Args)]
struct TrackingOptions {
    /// Length of each tracking window, LPR revolutions (the 1×LPR and 1×HPR lines are fitted
    /// together over it, so it must hold one beat between them).
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    track_window_revs: f64,
    /// Spacing of the tracked points, LPR revolutions.
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    track_step_revs: f64,
}

#[derive(Args)]
struct TrackArgs {
    #[command(flatten)]
    common: Common,
    /// The recorded time history (CSV): response.csv of `rubsim simulate`, or an FMU run's.
    history: PathBuf,
    #[command(flatten)]
    tracking: TrackingOptions,
}

#[derive(Args)]
struct Budget {
    /// Refuse a run estimated at more time steps than this (the default is about an hour of one core).
    #[arg(long, default_value_t = checks::DEFAULT_MAX_STEPS, allow_hyphen_values = true)]
    max_steps: f64,
}

#[derive(Clone, Copy, ValueEnum)]
enum Start {
    /// Each speed from the previous speed's final state: up the grid, then back down from the run-up's end (one sequential run; a study runs its cases in parallel)
    Continuation,
    /// Each speed from rest (independent, run in parallel).
    Rest,
}

#[derive(Args)]
struct SweepOptions {
    /// Lowest LPR speed, rpm (above 0).
    #[arg(long, default_value_t = 4500.0, allow_hyphen_values = true)]
    min_rpm: f64,
    /// Highest LPR speed, rpm (at most 100 000).
    #[arg(long, default_value_t = 6500.0, allow_hyphen_values = true)]
    max_rpm: f64,
    /// Number of speeds (1 for a single speed, given as both --min-rpm and --max-rpm).
    #[arg(long, default_value_t = 21, allow_negative_numbers = true)]
    points: usize,
    /// How each speed starts.
    #[arg(long, value_enum, default_value_t = Start::Continuation)]
    start: Start,
    /// LPR revolutions integrated and discarded at each speed.
    #[arg(long, default_value_t = 150, allow_negative_numbers = true)]
    transient_revs: usize,
    /// LPR revolutions recorded at each speed (also the number of Poincaré samples: the 0–1 test for
    /// chaos needs a few hundred to tell quasi-periodic from chaotic motion reliably).
    #[arg(long, default_value_t = 300, allow_negative_numbers = true)]
    record_revs: usize,
    /// Time steps per LPR revolution: at least 32 (fewer miss the rub), below 128 coarse (warned).
    #[arg(long, default_value_t = 512, allow_negative_numbers = true)]
    steps_per_rev: usize,
    /// Disk whose lateral displacement and twist make the bifurcation diagram and the waterfall.
    /// Default: the LPR's rear-most disk (D4 on the default rotor).
    #[arg(long)]
    node: Option<String>,
    /// Highest order of the LPR frequency in the waterfall (at most 16: the spectra are sampled 32
    /// times a revolution).
    #[arg(long, default_value_t = 4.0, allow_hyphen_values = true)]
    max_order: f64,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    threads: usize,
    #[command(flatten)]
    budget: Budget,
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    sweep: SweepOptions,
}

#[derive(Args)]
struct StudyArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    sweep: SweepOptions,
    /// Friction coefficients, comma separated, each once.
    #[arg(long, value_delimiter = ',', default_value = "0.1,0.2", allow_hyphen_values = true)]
    friction: Vec<f64>,
    /// Coating elastic moduli, Pa, comma separated, each once.
    #[arg(long, value_delimiter = ',', default_value = "1e10,5e10", allow_hyphen_values = true)]
    coating_modulus_pa: Vec<f64>,
    /// Print the cases, one a line (its number from 0 and its folder), and run nothing: what a
    /// cluster's tasks are given (scripts/study_dask.py).
    #[arg(long, conflicts_with_all = ["case", "gather"])]
    list_cases: bool,
    /// Run case K alone (from 0, as --list-cases numbers them) into its folder of --out, with the
    /// result --gather reads (sweep_result.postcard).
    #[arg(long, value_name = "K", conflicts_with = "gather", allow_negative_numbers = true)]
    case: Option<usize>,
    /// Run nothing: read every case's result from its folder of --out, as --case leaves it, and write
    /// study_summary.csv and study_rub_map.svg.
    #[arg(long)]
    gather: bool,
}

#[derive(Args)]
struct BenchArgs {
    /// Rotor file (default: the built-in rotor).
    #[arg(long, short)]
    config: Option<PathBuf>,
    /// LPR speed of the stepping benchmark, rpm (5600 rubs continuously on the default rotor; signed,
    /// |speed| at most 100 000).
    #[arg(long, default_value_t = 5600.0, allow_hyphen_values = true)]
    speed_rpm: f64,
    /// Time step, s (held to the bounds of --steps-per-rev at --speed-rpm).
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
    dt: f64,
    /// Timed steps (after as many warm-up steps).
    #[arg(long, default_value_t = 100_000, allow_negative_numbers = true)]
    steps: usize,
    /// Cutoff of the Craig–Bampton model compared with the full one, Hz (default: the rotor file's
    /// integrator.reduction_cutoff_hz).
    #[arg(long, allow_hyphen_values = true)]
    reduction_cutoff_hz: Option<f64>,
    /// Also time the bifurcation sweep on the reduced model and compare its rub types with the full
    /// model's.
    #[arg(long)]
    reduced_sweep: bool,
    /// Speeds of the timed bifurcation sweep (from rest, 4500–6500 rpm, all cores), at least 2.
    #[arg(long, default_value_t = 200, allow_negative_numbers = true)]
    sweep_points: usize,
    /// Transient and recorded revolutions per speed of the timed sweep (each).
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    sweep_revs: usize,
    /// Time steps per LPR revolution in the timed sweep (256: Δt = 4.3e-5 s at 5600 rpm, 38 steps per
    /// period of the 630 Hz contact oscillation of a rub node).
    #[arg(long, default_value_t = 256, allow_negative_numbers = true)]
    sweep_steps_per_rev: usize,
    #[command(flatten)]
    budget: Budget,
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
        Command::Campbell(args) => modal::run_campbell(&args),
        Command::Modes(args) => modal::run_modes(&args),
        Command::Stability(args) => modal::run_stability(&args),
        Command::Unbalance(args) => unbalance::run_unbalance(&args),
        Command::Static(args) => static_deflection::run_static(&args),
        Command::Simulate(args) => response::run_simulate(&args),
        Command::Track(args) => track::run_track(&args),
        Command::Sweep(args) => sweep::run_sweep(&args),
        Command::Study(args) => sweep::run_study(&args),
        Command::Bench(args) => bench::run_bench(&args),
        Command::Config(args) => modal::run_config(&args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The rotor file (or the default rotor) with the --set overrides applied.
fn load(common: &Common) -> Result<RotorConfig, Error> {
    let rotor = load_file(&common.config)?;
    let overrides: Vec<&str> = common.overrides.iter().map(String::as_str).collect();
    let rotor = if overrides.is_empty() { rotor } else { rotor.with_overrides(&overrides)? };
    for warning in rotor.warnings() {
        checks::warn(&format!("rotor file: {warning}"));
    }
    Ok(rotor)
}

fn load_file(config: &Option<PathBuf>) -> Result<RotorConfig, Error> {
    Ok(match config {
        Some(path) => RotorConfig::from_file(path)?,
        None => RotorConfig::default_rotor(),
    })
}

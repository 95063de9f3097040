//! `rubsim sweep` and `rubsim study`.

use super::output::{prepare, write, write_picture};
use super::progress::Progress;
use super::{Start, StudyArgs, SweepArgs, SweepOptions, checks, load};
use rubsim::Error;
use rubsim::analysis::sweep::{SweepResult, SweepSettings, SweepStart, sweep};
use rubsim::config::{NormalLaw, RotorConfig};
use rubsim::model::Model;
use rubsim::report::sweep::{
    StudyCase, bifurcation_svg, poincare_table, rub_map_svg, study_summary_table, study_svg, summary_table,
    waterfall_svg, waterfall_table,
};
use rubsim::solve::newmark::NewmarkSettings;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The sweep settings of the options, checked; `cases` sweeps of them are to run (for the estimate of
/// the time steps; 0 when nothing runs).
fn settings(options: &SweepOptions, cases: usize) -> Result<SweepSettings, Error> {
    checks::speed_grid(
        ("--min-rpm", options.min_rpm),
        ("--max-rpm", options.max_rpm),
        options.points,
        1,
        true,
    )?;
    checks::at_least("--record-revs", options.record_revs, 1, "the recorded window")?;
    let spr = options.steps_per_rev;
    checks::steps_per_revolution("--steps-per-rev", spr, spr as f64)?;
    checks::positive("--max-order", options.max_order)?;
    // The sweep samples its spectra 32 times a revolution: orders up to the Nyquist order, 16.
    let nyquist_order =
        0.5 * SweepSettings::new(0.0, 0.0, 1, SweepStart::Rest).spectrum_samples_per_revolution as f64;
    if options.max_order > nyquist_order {
        return Err(Error::Usage(format!(
            "--max-order {}: the spectra are sampled {} times a revolution, so orders go up to {nyquist_order}",
            options.max_order,
            2.0 * nyquist_order
        )));
    }
    let legs = match options.start {
        Start::Continuation => 2.0,
        Start::Rest => 1.0,
    };
    let steps_per_speed = (options.transient_revs as f64 + options.record_revs as f64) * spr as f64;
    checks::time_steps(
        if cases > 1 { "the study" } else { "the sweep" },
        cases as f64 * options.points as f64 * legs * steps_per_speed,
        options.budget.max_steps,
        "lower --points, --transient-revs, --record-revs or --steps-per-rev (or the study's cases)",
    )?;
    let start = match options.start {
        Start::Continuation => SweepStart::Continuation,
        Start::Rest => SweepStart::Rest,
    };
    let mut settings = SweepSettings::new(options.min_rpm, options.max_rpm, options.points, start);
    settings.transient_revolutions = options.transient_revs;
    settings.record_revolutions = options.record_revs;
    settings.steps_per_revolution = options.steps_per_rev;
    settings.observed_disk = options.node.clone();
    settings.threads = options.threads;
    settings.spectrum_samples_per_revolution =
        [32, 16, 8, 4, 2, 1].into_iter().find(|n| options.steps_per_rev.is_multiple_of(*n)).unwrap_or(1);
    Ok(settings)
}

/// The speeds a sweep runs: each grid speed once from rest, twice (up and down) in continuation.
fn speeds_of(settings: &SweepSettings) -> usize {
    match settings.start {
        SweepStart::Rest => settings.speeds_rpm.len(),
        SweepStart::Continuation => 2 * settings.speeds_rpm.len(),
    }
}

/// Runs one sweep with a progress line.
fn run_one(rotor: &RotorConfig, settings: &SweepSettings, label: &str) -> Result<SweepResult, Error> {
    let model = Model::new(rotor)?;
    let progress = Progress::new(label, speeds_of(settings), "speeds");
    let result = sweep(&model, NewmarkSettings::from(&rotor.integrator), settings, &|done, total| {
        progress.update(done, total)
    })?;
    progress.finish();
    Ok(result)
}

/// One case of a study: its folder, its title, its friction coefficient and coating modulus, Pa, and
/// the rotor file with them.
struct StudyRotor {
    folder: String,
    title: String,
    friction: f64,
    modulus: f64,
    rotor: RotorConfig,
}

/// Runs the sweeps of a study with one progress line. A continuation sweep is one sequential run, so
/// the cases share the cores (one worker a case); sweeps from rest are parallel inside and run in turn.
fn run_cases(cases: &[StudyRotor], settings: &SweepSettings) -> Result<Vec<SweepResult>, Error> {
    let total = speeds_of(settings) * cases.len();
    let progress = Progress::new("study", total, "speeds");
    let done = AtomicUsize::new(0);
    let tick = |_: usize, _: usize| progress.update(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    let run = |rotor: &RotorConfig| -> Result<SweepResult, Error> {
        let model = Model::new(rotor)?;
        Ok(sweep(&model, NewmarkSettings::from(&rotor.integrator), settings, &tick)?)
    };
    let available = std::thread::available_parallelism().map_or(1, |n| n.get());
    let workers = if settings.threads == 0 { available } else { settings.threads };
    let results: Vec<Result<SweepResult, Error>> =
        if settings.start == SweepStart::Continuation && workers > 1 {
            let next = AtomicUsize::new(0);
            let slots: Vec<Mutex<Option<Result<SweepResult, Error>>>> =
                cases.iter().map(|_| Mutex::new(None)).collect();
            std::thread::scope(|scope| {
                for _ in 0..workers.min(cases.len()) {
                    scope.spawn(|| {
                        loop {
                            let i = next.fetch_add(1, Ordering::Relaxed);
                            let Some(case) = cases.get(i) else { break };
                            *slots[i].lock().expect("study slot") = Some(run(&case.rotor));
                        }
                    });
                }
            });
            slots
                .into_iter()
                .map(|slot| slot.into_inner().expect("study slot").expect("every case ran"))
                .collect()
        } else {
            cases.iter().map(|case| run(&case.rotor)).collect()
        };
    progress.finish();
    results.into_iter().collect()
}

/// Writes a sweep's tables and pictures into `dir`; returns the paths. Each rub section has its rub
/// map: `rub_map.svg` for a single one, `rub_map_<name>.svg` among several.
fn write_sweep(dir: &Path, result: &SweepResult, max_order: f64, title: &str) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    for (index, section) in result.sections.iter().enumerate() {
        let file = if result.sections.len() == 1 {
            "rub_map.svg".to_string()
        } else {
            format!("rub_map_{}.svg", section.name)
        };
        let svg = rub_map_svg(result, index, &format!("Rub type at {} — {title}", section.name));
        written.extend(write_picture(dir, &file, svg)?);
    }
    written.extend([
        write(dir, "sweep_summary.csv", &summary_table(result))?,
        write(dir, "sweep_poincare.csv", &poincare_table(result))?,
        write(dir, "waterfall.csv", &waterfall_table(result, max_order))?,
    ]);
    written.extend(write_picture(
        dir,
        "bifurcation.svg",
        bifurcation_svg(result, &format!("Bifurcation diagram — {title}")),
    )?);
    written.extend(write_picture(
        dir,
        "waterfall.svg",
        waterfall_svg(result, max_order, &format!("Waterfall of {} x — {title}", result.observed_disk)),
    )?);
    Ok(written)
}

/// The per-speed table printed after a sweep.
fn print_points(result: &SweepResult) {
    println!(
        "{:>8} {:<5} {:<10} {:>9} {:>9}  {:<13} {:<15} {:>6}  main peaks (× f_L)",
        "rpm", "dir", "rub", "r_min µm", "r_max µm", "rub type", "motion", "0-1 K"
    );
    for p in &result.points {
        let f_l = p.lpr_speed_rpm / 60.0;
        let peaks: Vec<String> =
            p.spectrum.peaks(0.05).iter().take(4).map(|(f, _)| format!("{:.2}", f / f_l)).collect();
        let head = format!("{:>8.0} {:<5}", p.lpr_speed_rpm, p.direction.to_string());
        let tail =
            format!("{:<15} {:>6.2}  {}", p.motion.motion.to_string(), p.motion.zero_one_k, peaks.join(" "));
        if p.sections.is_empty() {
            println!("{head} {:<10} {:>9} {:>9}  {:<13} {tail}", "-", "", "", "");
        }
        // One line per rub section; the disk's motion and peaks on each.
        for (point, section) in p.sections.iter().zip(&result.sections) {
            println!(
                "{head} {:<10} {:>9.1} {:>9.1}  {:<13} {tail}",
                section.name,
                point.r_min_m * 1e6,
                point.r_max_m * 1e6,
                point.rub.name()
            );
        }
    }
}

/// The rub sections' friction (and coating modulus, for Liu's law) for a title.
fn rub_title(rotor: &RotorConfig) -> String {
    if rotor.rub.is_empty() {
        return "no rub section".into();
    }
    let sections: Vec<String> = (0..rotor.rub.len())
        .map(|i| {
            let rub = &rotor.rub[i];
            let coating = rub
                .coating_youngs_modulus_pa
                .map(|e| format!(", coating E = {e:.3e} Pa"))
                .unwrap_or_default();
            let prefix = if rotor.rub.len() > 1 { format!("{}: ", rotor.rub_name(i)) } else { String::new() };
            format!("{prefix}μ = {}{coating}", rub.friction_coefficient)
        })
        .collect();
    sections.join("; ")
}

pub fn run_sweep(args: &SweepArgs) -> Result<(), Error> {
    let settings = settings(&args.sweep, 1)?;
    let rotor = load(&args.common)?;
    checks::warn_extrapolation(&rotor, args.sweep.min_rpm, args.sweep.max_rpm)?;
    prepare(&args.common.out)?;
    let result = run_one(&rotor, &settings, "sweep")?;
    print_points(&result);
    let title = rub_title(&rotor);
    let written = write_sweep(&args.common.out, &result, args.sweep.max_order, &title)?;
    println!("wrote:");
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

pub fn run_study(args: &StudyArgs) -> Result<(), Error> {
    checks::distinct("--friction", &args.friction)?;
    checks::distinct("--coating-modulus-pa", &args.coating_modulus_pa)?;
    // Listing and gathering run nothing: no step budget.
    let cases_run = match (args.list_cases || args.gather, args.case) {
        (true, _) => 0,
        (false, Some(_)) => 1,
        (false, None) => args.friction.len() * args.coating_modulus_pa.len(),
    };
    let settings = settings(&args.sweep, cases_run)?;
    let base = load(&args.common)?;
    let mut cases: Vec<StudyRotor> = Vec::new();
    // μ on every rub section, the coating modulus on every section of Liu's law (the others have none).
    let liu: Vec<usize> = (0..base.rub.len()).filter(|&i| base.rub[i].normal_law == NormalLaw::Liu).collect();
    if liu.is_empty() {
        return Err(Error::Usage(
            "study: the rotor has no rub section of Liu's law, whose friction and coating modulus a study varies"
                .into(),
        ));
    }
    for &friction in &args.friction {
        for &modulus in &args.coating_modulus_pa {
            let mut overrides: Vec<String> =
                (0..base.rub.len()).map(|i| format!("rub[{i}].friction_coefficient={friction}")).collect();
            overrides.extend(liu.iter().map(|i| format!("rub[{i}].coating_youngs_modulus_pa={modulus:e}")));
            let rotor = base.with_overrides(&overrides.iter().map(String::as_str).collect::<Vec<_>>())?;
            let name = format!("mu{friction}_E{modulus:e}");
            let title = format!("μ = {friction}, coating E = {modulus:.3e} Pa");
            cases.push(StudyRotor { folder: name, title, friction, modulus, rotor });
        }
    }
    let out = &args.common.out;
    if args.list_cases {
        for (k, case) in cases.iter().enumerate() {
            println!("{k} {}", case.folder);
        }
        return Ok(());
    }
    let mut written = Vec::new();
    if let Some(k) = args.case {
        if k >= cases.len() {
            return Err(Error::Usage(format!(
                "--case {k}: the study has {} cases, numbered from 0 (--list-cases lists them)",
                cases.len()
            )));
        }
        prepare(out)?;
        let case = &cases[k];
        let result = run_cases(std::slice::from_ref(case), &settings)?.remove(0);
        written.extend(write_case(out, case, &settings, &result, args.sweep.max_order)?);
        println!("\n{}", case.title);
        print_points(&result);
        print_written(&written);
        return Ok(());
    }
    let results: Vec<SweepResult> = if args.gather {
        cases.iter().map(|case| read_case(out, case, &settings)).collect::<Result<_, _>>()?
    } else {
        prepare(out)?;
        let swept = run_cases(&cases, &settings)?;
        assert_eq!(cases.len(), swept.len(), "one sweep per case");
        for (case, result) in cases.iter().zip(&swept) {
            written.extend(write_case(out, case, &settings, result, args.sweep.max_order)?);
        }
        swept
    };
    let results: Vec<(String, SweepResult)> =
        cases.iter().map(|case| case.title.clone()).zip(results).collect();
    let rows: Vec<StudyCase<'_>> = cases
        .iter()
        .zip(&results)
        .map(|(case, (_, result))| StudyCase {
            folder: &case.folder,
            friction_coefficient: case.friction,
            coating_modulus_pa: case.modulus,
            result,
        })
        .collect();
    let summary = study_summary_table(&rows);
    written.push(write(&args.common.out, "study_summary.csv", &summary)?);
    written.extend(write_picture(&args.common.out, "study_rub_map.svg", study_svg(&results))?);
    for (title, result) in &results {
        println!("\n{title}");
        print_points(result);
    }
    print_written(&written);
    Ok(())
}

/// The file in each case's folder that holds its sweep's result, for --gather.
const CASE_RESULT: &str = "sweep_result.postcard";

/// What a case leaves for --gather (serde, postcard): the record's layout version, what the case
/// was run with, and its sweep's result.
#[derive(serde::Serialize, serde::Deserialize)]
struct CaseRecord {
    format: u32,
    run_with: String,
    result: SweepResult,
}

/// The layout of [`CaseRecord`] and the sweep result in it: raised when either changes, so that an
/// older file is refused by its number instead of misread.
const CASE_RECORD_FORMAT: u32 = 1;

/// What makes a case's result: its rotor file (with the study's parameters and --set) and the sweep
/// settings but for the number of threads, which changes nothing in the result.
fn run_with(case: &StudyRotor, settings: &SweepSettings) -> String {
    let settings = SweepSettings { threads: 0, ..settings.clone() };
    format!("{settings:?}\n{}", case.rotor.to_toml_string())
}

/// Writes a case's sweep into its folder of `out`, with its result for --gather.
fn write_case(
    out: &Path,
    case: &StudyRotor,
    settings: &SweepSettings,
    result: &SweepResult,
    max_order: f64,
) -> Result<Vec<PathBuf>, Error> {
    let dir = out.join(&case.folder);
    let mut written = write_sweep(&dir, result, max_order, &case.title)?;
    let record =
        CaseRecord { format: CASE_RECORD_FORMAT, run_with: run_with(case, settings), result: result.clone() };
    let bytes = postcard::to_stdvec(&record).expect("a sweep result serializes");
    let path = dir.join(CASE_RESULT);
    std::fs::write(&path, bytes)
        .map_err(|e| Error::Output { path: path.display().to_string(), reason: e.to_string() })?;
    written.push(path);
    Ok(written)
}

/// A case's result as --case left it in its folder of `out`, refused unless it was run with `settings`
/// and this case's rotor file.
fn read_case(out: &Path, case: &StudyRotor, settings: &SweepSettings) -> Result<SweepResult, Error> {
    let path = out.join(&case.folder).join(CASE_RESULT);
    let refuse = |reason: String| Error::Usage(format!("--gather: {}: {reason}", path.display()));
    let bytes = std::fs::read(&path)
        .map_err(|e| refuse(format!("{e}: run the study's case {} with --case first", case.folder)))?;
    // The version first, read alone (postcard reads a prefix), so that another layout is named as such.
    let format: u32 = postcard::from_bytes(&bytes).map_err(|e| refuse(format!("not a case result ({e})")))?;
    if format != CASE_RECORD_FORMAT {
        return Err(refuse(format!(
            "a case result of layout {format}, this rubsim reads {CASE_RECORD_FORMAT}: run the case again with --case"
        )));
    }
    let record: CaseRecord = postcard::from_bytes(&bytes)
        .map_err(|e| refuse(format!("not a case result of this rubsim ({e})")))?;
    if record.run_with != run_with(case, settings) {
        return Err(refuse(
            "was run with other options or another rotor file than these: run the case again with --case"
                .into(),
        ));
    }
    Ok(record.result)
}

fn print_written(written: &[PathBuf]) {
    println!("wrote:");
    for path in written {
        println!("  {}", path.display());
    }
}

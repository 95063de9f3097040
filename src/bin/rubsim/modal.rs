//! The modal commands: `campbell`, `modes`, `config`.

use super::output::{picture, prepare, write};
use super::progress::Progress;
use super::{CampbellArgs, ConfigArgs, ModesArgs, System, checks, load};
use rubsim::analysis::campbell::CampbellSettings;
use rubsim::analysis::mode_shapes::mode_shapes;
use rubsim::analysis::study::{campbell_study_with_progress, springs_text};
use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::report::{csv, plot};
use rubsim::solve::modal::{ModalOptions, ModalProblem};
use rubsim::{Error, rpm_to_rad_s};

pub fn run_campbell(args: &CampbellArgs) -> Result<(), Error> {
    checks::speed_grid(("--min-rpm", args.min_rpm), ("--max-rpm", args.max_rpm), args.points, 2, false)?;
    checks::positive("--max-frequency-hz", args.max_frequency_hz)?;
    if let Some(k) = args.rub_stiffness_n_m {
        checks::non_negative("--rub-stiffness-n-m", k)?;
    }
    let rotor = load(&args.common)?;
    checks::warn_extrapolation(&rotor, args.min_rpm, args.max_rpm)?;
    prepare(&args.common.out)?;
    let mut settings = CampbellSettings::new(args.min_rpm, args.max_rpm, args.points);
    settings.max_frequency_hz = args.max_frequency_hz;
    // Three cases (each rotor alone, coupled) on the grid, then the crossings each grid shows.
    let progress = Progress::new("campbell", 3 * args.points, "grid speeds and crossings");
    let cases = campbell_study_with_progress(
        &rotor,
        &settings,
        args.damped,
        args.rub_stiffness_n_m,
        args.eigensolver.method(),
        &|done, total| progress.update(done, total),
    )?;
    progress.finish();

    let out = &args.common.out;
    let mut written = vec![
        write(out, "campbell.csv", &csv::campbell_table(&cases, rotor.speed_ratio()))?,
        write(out, "critical_speeds.csv", &csv::crossings_table(&cases))?,
    ];
    if args.damped {
        written.push(write(out, "overdamped_roots.csv", &csv::overdamped_campbell_table(&cases))?);
    }
    for case in &cases {
        let name = format!("campbell_{}.svg", case.key);
        let title = format!("Campbell diagram: {} (speed ratio {})", case.name, rotor.speed_ratio());
        written.push(write(out, &name, &picture(plot::campbell_svg(case, &title), &name)?)?);
    }
    print!("{}", csv::critical_speed_summary(&cases));
    print!("{}", csv::overdamped_campbell_summary(&cases));
    println!("computed in {:.1} s; wrote:", progress.elapsed_s());
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

pub fn run_modes(args: &ModesArgs) -> Result<(), Error> {
    checks::speed_rpm("--speed-rpm", args.speed_rpm)?;
    checks::at_least("--count", args.count, 1, "modes to describe")?;
    if let Some(k) = args.rub_stiffness_n_m {
        checks::non_negative("--rub-stiffness-n-m", k)?;
        if !matches!(args.system, System::Coupled) {
            checks::warn("--rub-stiffness-n-m is ignored: a rotor alone has no rub section");
        }
    }
    let rotor = load(&args.common)?;
    checks::warn_extrapolation(&rotor, args.speed_rpm, args.speed_rpm)?;
    prepare(&args.common.out)?;
    let model = match args.system {
        System::Coupled => Model::new(&rotor)?,
        System::Lpr => Model::single_rotor(&rotor, RotorId::Lpr)?,
        System::Hpr => Model::single_rotor(&rotor, RotorId::Hpr)?,
    };
    let options = match args.system {
        System::Coupled => ModalOptions::with_rub_springs(&model, args.damped, args.rub_stiffness_n_m),
        System::Lpr | System::Hpr => ModalOptions::without_rub(args.damped),
    };
    let options = ModalOptions { method: args.eigensolver.method(), ..options };
    let progress = Progress::new("modes", args.count, "mode shapes");
    let problem = ModalProblem::new(&model, &options)?;
    let result = problem.lowest_modes(rpm_to_rad_s(args.speed_rpm), args.count, &|done, total| {
        progress.update(done, total)
    })?;
    progress.finish();
    let shapes = mode_shapes(&model, &result, args.count);
    if shapes.len() < args.count {
        checks::warn(&format!("--count {}: the model has only {} modes", args.count, shapes.len()));
    }

    let stem = format!("modes_{}rpm", args.speed_rpm);
    let system = match args.system {
        System::Coupled if options.rub_springs_n_m.is_empty() => "whole rotor, no rub section".into(),
        System::Coupled => format!("whole rotor, {}", springs_text(&options.rub_springs_n_m)),
        System::Lpr => "LPR alone".into(),
        System::Hpr => "HPR alone".into(),
    };
    let title = format!("Mode shapes at {} rpm LPR ({system})", args.speed_rpm);
    let svg_name = format!("{stem}.svg");
    let mut written = vec![
        write(&args.common.out, &format!("{stem}.csv"), &csv::mode_shapes_table(&shapes))?,
        write(&args.common.out, &svg_name, &picture(plot::mode_shapes_svg(&shapes, &title), &svg_name)?)?,
    ];
    if args.damped {
        let name = format!("{stem}_overdamped.csv");
        written.push(write(&args.common.out, &name, &csv::overdamped_roots_table(&result))?);
    }
    println!("{title}");
    for shape in &shapes {
        println!(
            "  {:<45} damping ratio {:.4}  log decrement {:.4}  LPR energy {:.3}",
            shape.title(),
            shape.damping_ratio,
            shape.log_decrement,
            shape.lpr_energy_fraction
        );
    }
    let overdamped = csv::overdamped_summary(
        &result.overdamped_roots.len().to_string(),
        result.overdamped_decay_rates_1_s().into_iter(),
    );
    if !overdamped.is_empty() {
        println!("{overdamped}");
    }
    println!("wrote:");
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

pub fn run_config(args: &ConfigArgs) -> Result<(), Error> {
    match &args.config {
        Some(path) => {
            let rotor = RotorConfig::from_file(path)?;
            eprintln!("{} is valid", path.display());
            for warning in rotor.warnings() {
                crate::checks::warn(&format!("rotor file: {warning}"));
            }
            print!("{}", rotor.to_toml_string());
        }
        None => print!("{}", rubsim::config::DEFAULT_ROTOR_TOML),
    }
    Ok(())
}

//! The modal commands: `campbell`, `modes`, `stability`, `config`.

use super::output::{prepare, write, write_picture};
use super::progress::Progress;
use super::{CampbellArgs, ConfigArgs, ModalGrid, ModesArgs, StabilityArgs, System, checks, load};
use rubsim::analysis::campbell::CampbellSettings;
use rubsim::analysis::mode_shapes::{landmarks, mode_shapes};
use rubsim::analysis::stability::stability_map;
use rubsim::analysis::study::{CampbellCase, campbell_study_with_progress, springs_text};
use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::report::{csv, modal};
use rubsim::solve::modal::{ModalOptions, ModalProblem};
use rubsim::{Error, rpm_to_rad_s};

impl ModalGrid {
    /// The options checked, then the rotor file loaded and the output directory prepared: the rotor
    /// and the Campbell settings of the grid.
    fn prepare(&self, common: &super::Common) -> Result<(RotorConfig, CampbellSettings), Error> {
        checks::speed_grid(("--min-rpm", self.min_rpm), ("--max-rpm", self.max_rpm), self.points, 2, false)?;
        checks::positive("--max-frequency-hz", self.max_frequency_hz)?;
        if let Some(k) = self.rub_stiffness_n_m {
            checks::non_negative("--rub-stiffness-n-m", k)?;
        }
        let rotor = load(common)?;
        checks::warn_extrapolation(&rotor, self.min_rpm, self.max_rpm)?;
        prepare(&common.out)?;
        let mut settings = CampbellSettings::new(self.min_rpm, self.max_rpm, self.points);
        settings.max_frequency_hz = self.max_frequency_hz;
        Ok((rotor, settings))
    }
}

pub fn run_campbell(args: &CampbellArgs) -> Result<(), Error> {
    let (rotor, settings) = args.grid.prepare(&args.common)?;
    let (points, rub_stiffness_n_m) = (args.grid.points, args.grid.rub_stiffness_n_m);
    // Three cases (each rotor alone, coupled) on the grid, then the crossings each grid shows.
    let progress = Progress::new("campbell", 3 * points, "grid speeds and crossings");
    let cases = campbell_study_with_progress(
        &rotor,
        &settings,
        args.damped,
        rub_stiffness_n_m,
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
        written.extend(write_picture(out, &name, modal::campbell_svg(case, &title))?);
    }
    print!("{}", csv::critical_speed_summary(&cases));
    print!("{}", csv::overdamped_campbell_summary(&cases));
    println!("computed in {:.1} s; wrote:", progress.elapsed_s());
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

pub fn run_stability(args: &StabilityArgs) -> Result<(), Error> {
    let (rotor, settings) = args.grid.prepare(&args.common)?;
    let (points, rub_stiffness_n_m) = (args.grid.points, args.grid.rub_stiffness_n_m);
    let model = Model::new(&rotor)?;
    let method = args.eigensolver.method();
    let mut cases = vec![(
        "no_rub",
        "rub sections open".to_string(),
        ModalOptions { method, ..ModalOptions::without_rub(true) },
    )];
    if !model.rubs.is_empty() {
        let options =
            ModalOptions { method, ..ModalOptions::with_rub_springs(&model, true, rub_stiffness_n_m) };
        cases.push(("rub_springs", springs_text(&options.rub_springs_n_m), options));
    }
    let progress = Progress::new("stability", cases.len() * points, "grid speeds");
    let mut maps = Vec::new();
    for (c, (key, name, options)) in cases.into_iter().enumerate() {
        let done = c * points;
        let map =
            stability_map(&model, &settings, &options, &|k, total| progress.update(done + k, done + total))?;
        let case = CampbellCase {
            key,
            name,
            rub_springs_n_m: options.rub_springs_n_m.clone(),
            diagram: map.diagram,
            crossings: Vec::new(),
        };
        maps.push((case, map.onset));
    }
    progress.finish();

    let out = &args.common.out;
    let cases: Vec<CampbellCase> = maps.iter().map(|(case, _)| case.clone()).collect();
    let mut written = vec![
        write(out, "stability.csv", &csv::campbell_table(&cases, rotor.speed_ratio()))?,
        write(out, "stability_overdamped.csv", &csv::overdamped_campbell_table(&cases))?,
        write(out, "stability_onset.csv", &csv::onset_table(&maps, rotor.speed_ratio()))?,
    ];
    for (case, onset) in &maps {
        let name = format!("stability_{}.svg", case.key);
        let title = format!("Stability map: {} ({})", model.title, case.name);
        written.extend(write_picture(out, &name, modal::stability_svg(case, onset.as_ref(), &title))?);
    }
    for (case, onset) in &maps {
        let least = case
            .diagram
            .branches
            .iter()
            .flat_map(|b| b.points.iter().zip(&case.diagram.speeds_rpm))
            .filter(|(p, _)| p.frequency_hz <= case.diagram.max_frequency_hz)
            .min_by(|a, b| a.0.log_decrement.total_cmp(&b.0.log_decrement));
        match onset {
            None => println!("{}: stable from {} to {} rpm", case.name, args.grid.min_rpm, args.grid.max_rpm),
            Some(o) if o.at_first_speed => println!(
                "{}: UNSTABLE already at {} rpm ({:.2} Hz, log decrement {:.4})",
                case.name, o.lpr_speed_rpm, o.mode.frequency_hz, o.mode.log_decrement
            ),
            Some(o) => println!(
                "{}: onset of instability at {:.1} rpm: the {} mode at {:.2} Hz",
                case.name,
                o.lpr_speed_rpm,
                o.mode.whirl_of_dominant().short(),
                o.mode.frequency_hz
            ),
        }
        if let Some((point, rpm)) = least {
            println!(
                "  least log decrement {:.4} at {rpm:.0} rpm ({:.2} Hz, {} {})",
                point.log_decrement,
                point.frequency_hz,
                point.dominant_rotor,
                point.whirl_of_dominant().short()
            );
        }
    }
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
    let mut written =
        vec![write(&args.common.out, &format!("{stem}.csv"), &csv::mode_shapes_table(&shapes))?];
    written.extend(write_picture(
        &args.common.out,
        &svg_name,
        modal::mode_shapes_svg(&shapes, &landmarks(&model), &title),
    )?);
    let orbits_name = format!("{stem}_orbits.svg");
    let orbits_title =
        format!("Mode orbits at {} rpm LPR ({system}): each node's whirl along z", args.speed_rpm);
    written.extend(write_picture(
        &args.common.out,
        &orbits_name,
        modal::mode_orbits_svg(&shapes, &orbits_title),
    )?);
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

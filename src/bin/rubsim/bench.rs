//! `rubsim bench`: the performance figures of the README.

use super::progress::Progress;
use super::{BenchArgs, checks, load_file};
use rubsim::analysis::campbell::CampbellSettings;
use rubsim::analysis::study::campbell_study;
use rubsim::analysis::sweep::{SweepPoint, SweepResult, SweepSettings, SweepStart, sweep};
use rubsim::config::RotorConfig;
use rubsim::model::{Dof, Model};
use rubsim::solve::modal::{EigenMethod, ModalOptions, ModalProblem};
use rubsim::solve::newmark::{Newmark, NewmarkSettings, Reduction};
use rubsim::{Error, rpm_to_rad_s};
use std::time::Instant;

/// Peak resident memory of this process, MiB (from /proc; NaN elsewhere).
fn peak_memory_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| {
            status
                .lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

/// What one stepping run from rest measured: the timing over the second half, the D4 orbit over
/// the first [`EARLY_S`], and the rub over the second half.
struct SteppingRun {
    coordinates: usize,
    description: String,
    per_step_us: f64,
    simulated_per_wall: f64,
    iterations_per_step: f64,
    /// Factorisations of the iteration matrix over the timed window.
    factorizations: u64,
    /// D4 (x, y) at every step up to EARLY_S, m.
    early_orbit: Vec<[f64; 2]>,
    rub: RubWindow,
}

/// The rub over the timed window.
#[derive(Default)]
struct RubWindow {
    contact_fraction: f64,
    r_min_m: f64,
    r_max_m: f64,
    max_force_n: f64,
    mean_force_n: f64,
}

/// The early transient compared between the full and the reduced model: the approach to the first
/// contacts, before the rub's sensitivity to initial conditions (it is quasi-periodic or chaotic)
/// makes trajectories part.
const EARLY_S: f64 = 0.05;

/// Steps between two progress reports of a stepping run (a report costs far less than a step, but the
/// timed loop should measure the stepping alone).
const REPORT_EVERY: usize = 1024;

/// `2 steps` from rest at the speeds `speeds_at(t)`; the second half timed. `advance(done)` reports
/// the steps done so far.
fn stepping(
    model: &Model,
    settings: NewmarkSettings,
    speeds_at: &dyn Fn(f64) -> [f64; 2],
    dt: f64,
    steps: usize,
    advance: &dyn Fn(usize),
) -> Result<SteppingRun, Error> {
    let mut newmark = Newmark::new(model, settings)?;
    let observed = model.disks.iter().find(|d| d.name == "D4").or(model.disks.last()).map(|d| d.node);
    let free = |dof| observed.and_then(|node| model.free_dof(node, dof));
    let (x, y) = (free(Dof::X), free(Dof::Y));
    let mut state = newmark.state_at_rest(0.0, speeds_at(0.0))?;
    let mut early_orbit = Vec::new();
    for done in 0..steps {
        if done.is_multiple_of(REPORT_EVERY) {
            advance(done);
        }
        newmark.step(&mut state, dt, speeds_at((done + 1) as f64 * dt))?;
        if state.time_s <= EARLY_S + 0.5 * dt {
            let value = |dof: Option<usize>| dof.map_or(0.0, |i| newmark.coordinates().value(&state.q, i));
            early_orbit.push([value(x), value(y)]);
        }
    }
    let (mut iterations, mut rub) = (0usize, RubWindow { r_min_m: f64::INFINITY, ..Default::default() });
    let factorizations = newmark.factorizations();
    let started = Instant::now();
    for done in 0..steps {
        if done.is_multiple_of(REPORT_EVERY) {
            advance(steps + done);
        }
        iterations += newmark.step(&mut state, dt, speeds_at((steps + done + 1) as f64 * dt))?.iterations;
        // The first rub section (the default rotor's one).
        if let Some(r) = newmark.forces().rubs.first() {
            rub.contact_fraction += f64::from(u8::from(r.in_contact));
            rub.r_min_m = rub.r_min_m.min(r.radial_displacement_m);
            rub.r_max_m = rub.r_max_m.max(r.radial_displacement_m);
            rub.max_force_n = rub.max_force_n.max(r.normal_force_n);
            rub.mean_force_n += r.normal_force_n;
        }
    }
    let wall = started.elapsed().as_secs_f64();
    rub.contact_fraction /= steps as f64;
    rub.mean_force_n /= steps as f64;
    Ok(SteppingRun {
        coordinates: newmark.coordinate_count(),
        description: newmark.coordinates().describe(),
        per_step_us: 1e6 * wall / steps as f64,
        simulated_per_wall: steps as f64 * dt / wall,
        iterations_per_step: iterations as f64 / steps as f64,
        factorizations: newmark.factorizations() - factorizations,
        early_orbit,
        rub,
    })
}

fn print_stepping(label: &str, run: &SteppingRun) {
    let r = &run.rub;
    println!(
        "  {label}: {:.2} µs/step, {:.3} simulated s per wall s, {:.2} Newton iterations/step; rub over the timed \
         window: contact {:.0} % of the steps, r {:.1}–{:.1} µm, normal force mean {:.1} N, max {:.1} N",
        run.per_step_us,
        run.simulated_per_wall,
        run.iterations_per_step,
        100.0 * r.contact_fraction,
        1e6 * r.r_min_m,
        1e6 * r.r_max_m,
        r.mean_force_n,
        r.max_force_n
    );
}

/// The speeds of the timed bifurcation sweep, and those the timed run-up goes through, rpm.
const SWEEP_RPM: (f64, f64) = (4500.0, 6500.0);

/// Checks the options before any run: bounds, and the time steps of the whole benchmark.
fn check(args: &BenchArgs) -> Result<(), Error> {
    checks::speed_rpm("--speed-rpm", args.speed_rpm)?;
    checks::positive("--dt", args.dt)?;
    if args.speed_rpm != 0.0 {
        let revolution_s = 60.0 / args.speed_rpm.abs();
        checks::steps_per_revolution("--dt", args.dt, revolution_s / args.dt)?;
    }
    checks::at_least("--steps", args.steps, 1, "timed steps")?;
    if let Some(cutoff) = args.reduction_cutoff_hz {
        checks::positive("--reduction-cutoff-hz", cutoff)?;
    }
    checks::at_least("--sweep-points", args.sweep_points, 2, "speeds of the sweep over 4500–6500 rpm")?;
    checks::at_least("--sweep-revs", args.sweep_revs, 1, "recorded revolutions")?;
    let spr = args.sweep_steps_per_rev;
    checks::steps_per_revolution("--sweep-steps-per-rev", spr, spr as f64)?;
    checks::time_steps(
        "bench",
        total_steps(args),
        args.budget.max_steps,
        "lower --steps, --sweep-points, --sweep-revs or --sweep-steps-per-rev",
    )
}

/// Time steps of one speed of the timed sweep.
fn sweep_steps_per_speed(args: &BenchArgs) -> f64 {
    2.0 * args.sweep_revs as f64 * args.sweep_steps_per_rev as f64
}

/// Time steps of the whole benchmark: warm-up and timed steps of the full and the reduced model at
/// constant speed and in a run-up, then one or two sweeps.
fn total_steps(args: &BenchArgs) -> f64 {
    let sweeps = if args.reduced_sweep { 2.0 } else { 1.0 };
    8.0 * args.steps as f64 + sweeps * args.sweep_points as f64 * sweep_steps_per_speed(args)
}

pub fn run_bench(args: &BenchArgs) -> Result<(), Error> {
    check(args)?;
    let rotor = load_file(&args.config)?;
    let model = Model::new(&rotor)?;
    let integrator = NewmarkSettings::from(&rotor.integrator);
    let w = rpm_to_rad_s(args.speed_rpm);
    let speeds = [w, rotor.speed_ratio() * w];

    let total = total_steps(args) as usize;
    let progress = Progress::new("bench", total, "steps");
    let full_settings = NewmarkSettings { reduction: Reduction::Full, ..integrator };
    let constant = |_t: f64| speeds;
    let full = stepping(&model, full_settings, &constant, args.dt, args.steps, &|done| {
        progress.update(done, total)
    })?;
    let case = format!("at {} rpm, dt = {:e} s", args.speed_rpm, args.dt);
    progress.suspend(|| {
        println!("rubsim bench: default rotor with rub, {} free DOFs, single thread", model.dof_count());
        print_stepping(&format!("stepping {case}, full model ({} DOFs)", full.coordinates), &full);
    });

    let cutoff_hz = args.reduction_cutoff_hz.unwrap_or(rotor.integrator.reduction_cutoff_hz);
    let reduced_settings = NewmarkSettings { reduction: Reduction::CraigBampton { cutoff_hz }, ..integrator };
    let offset = 2 * args.steps;
    let reduced = stepping(&model, reduced_settings, &constant, args.dt, args.steps, &|done| {
        progress.update(offset + done, total)
    })?;
    let size = full.early_orbit.iter().fold(0.0f64, |m, p| m.max(p[0].hypot(p[1])));
    let deviation = full
        .early_orbit
        .iter()
        .zip(&reduced.early_orbit)
        .fold(0.0f64, |m, (a, b)| m.max((a[0] - b[0]).hypot(a[1] - b[1])));
    let relative = |reduced: f64, full: f64| 100.0 * (reduced - full) / full;
    progress.suspend(|| {
        print_stepping(&format!("reduced stepping {case}, {}", reduced.description), &reduced);
        println!(
            "    error against the full model: D4 orbit over the first {EARLY_S} s (first contacts) within \
         {:.3} µm of {:.1} µm ({:.2} %); timed window: r_max {:+.2} %, mean normal force {:+.2} %, \
         contact fraction {:+.2} points; {:.2}× faster",
            1e6 * deviation,
            1e6 * size,
            100.0 * deviation / size,
            relative(reduced.rub.r_max_m, full.rub.r_max_m),
            relative(reduced.rub.mean_force_n, full.rub.mean_force_n),
            100.0 * (reduced.rub.contact_fraction - full.rub.contact_fraction),
            full.per_step_us / reduced.per_step_us
        );
    });

    // The run-up: the warm-up half at the first speed, then the speed changing at every step up to
    // the second over the timed window.
    let window_s = args.steps as f64 * args.dt;
    let run_up = |t: f64| {
        let rpm = SWEEP_RPM.0 + (SWEEP_RPM.1 - SWEEP_RPM.0) * ((t - window_s) / window_s).clamp(0.0, 1.0);
        let w = rpm_to_rad_s(rpm);
        [w, rotor.speed_ratio() * w]
    };
    for (k, (settings, at_constant, label)) in
        [(full_settings, &full, "full model"), (reduced_settings, &reduced, "reduced model")]
            .into_iter()
            .enumerate()
    {
        let offset = (4 + 2 * k) * args.steps;
        let ramp = stepping(&model, settings, &run_up, args.dt, args.steps, &|done| {
            progress.update(offset + done, total)
        })?;
        progress.suspend(|| {
            println!(
                "  run-up stepping {:.0} → {:.0} rpm over the timed {window_s} s, dt = {:e} s, {label}: {:.2} \
                 µs/step ({:.2}× the constant speed), {:.2} Newton iterations/step, {} factorisations",
                SWEEP_RPM.0,
                SWEEP_RPM.1,
                args.dt,
                ramp.per_step_us,
                ramp.per_step_us / at_constant.per_step_us,
                ramp.iterations_per_step,
                ramp.factorizations
            )
        });
    }

    let mut settings = SweepSettings::new(SWEEP_RPM.0, SWEEP_RPM.1, args.sweep_points, SweepStart::Rest);
    settings.transient_revolutions = args.sweep_revs;
    settings.record_revolutions = args.sweep_revs;
    settings.steps_per_revolution = args.sweep_steps_per_rev;
    settings.spectrum_samples_per_revolution =
        [32, 16, 8, 4, 2, 1].into_iter().find(|n| args.sweep_steps_per_rev.is_multiple_of(*n)).unwrap_or(1);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per_speed = sweep_steps_per_speed(args) as usize;
    let steps = settings.speeds_rpm.len() * per_speed;
    let timed_sweep =
        |settings_of_model: NewmarkSettings, offset: usize| -> Result<(SweepResult, f64), Error> {
            let started = Instant::now();
            let result = sweep(&model, settings_of_model, &settings, &|done, _| {
                progress.update(offset + done * per_speed, total)
            })?;
            Ok((result, started.elapsed().as_secs_f64()))
        };
    let (full_sweep, full_wall) = timed_sweep(full_settings, 8 * args.steps)?;
    // The first rub section's (the default rotor's one).
    let first = |p: &SweepPoint| p.sections.first().cloned();
    let rubbing =
        full_sweep.points.iter().filter(|p| first(p).is_some_and(|s| s.max_normal_force_n > 0.0)).count();
    progress.suspend(|| {
        println!(
            "  bifurcation sweep: {} speeds 4500–6500 rpm from rest ({rubbing} rubbing), {} + {} revolutions \
         at {} steps/rev ({steps} steps) on {threads} threads: {full_wall:.1} s wall ({:.2} µs/step/thread)",
            settings.speeds_rpm.len(),
            args.sweep_revs,
            args.sweep_revs,
            settings.steps_per_revolution,
            1e6 * full_wall * threads as f64 / steps as f64
        )
    });
    if args.reduced_sweep {
        let (reduced_sweep, reduced_wall) = timed_sweep(reduced_settings, 8 * args.steps + steps)?;
        let pairs = full_sweep.points.iter().zip(&reduced_sweep.points);
        let same_rub =
            pairs.clone().filter(|(a, b)| first(a).map(|s| s.rub) == first(b).map(|s| s.rub)).count();
        let rubbing_pairs =
            pairs.filter_map(|(a, b)| first(a).zip(first(b))).filter(|(a, _)| a.max_normal_force_n > 0.0);
        let r_max_error =
            rubbing_pairs.fold(0.0f64, |m, (a, b)| m.max((b.r_max_m - a.r_max_m).abs() / a.r_max_m));
        progress.suspend(|| println!(
            "  the same sweep on the reduced model: {reduced_wall:.1} s wall; the rub type of {same_rub} of \
             {} speeds as the full model's, r_max of the rubbing speeds within {:.2} %",
            full_sweep.points.len(),
            100.0 * r_max_error
        ));
    }
    progress.finish();
    fine_mesh(&rotor, args, &full)?;
    println!("  peak memory: {:.1} MiB", peak_memory_mib());
    Ok(())
}

/// Each element of the rotor file cut into this many for the fine-mesh figures.
const REFINEMENT: usize = 20;

/// Modes, Campbell diagram and stepping of the rotor with a mesh [`REFINEMENT`] times finer: the
/// eigensolver's and the integrator's cost against the mesh. `default` is the stepping of the
/// rotor's own mesh at the same speed and step.
fn fine_mesh(rotor: &RotorConfig, args: &BenchArgs, default: &SteppingRun) -> Result<(), Error> {
    let mut fine = rotor.clone();
    for shaft in std::iter::once(&mut fine.lpr).chain(fine.hpr.as_mut()) {
        for section in &mut shaft.sections {
            section.elements *= REFINEMENT;
        }
    }
    let model = Model::new(&fine)?;
    let elements = fine.lpr.element_count() + fine.hpr.as_ref().map_or(0, |h| h.element_count());
    println!("  the mesh {REFINEMENT} times finer ({elements} elements, {} DOFs):", model.dof_count());

    let started = Instant::now();
    let options = ModalOptions::with_rub_springs(&model, false, None);
    let problem = ModalProblem::new(&model, &options)?;
    let modes = problem.lowest_modes(rpm_to_rad_s(5000.0), 20, &|_, _| {})?;
    println!(
        "    the lowest {} modes at 5000 rpm ({} eigensolver): {:.2} s",
        modes.modes.len(),
        if problem.method() == EigenMethod::ShiftInvert { "shift-invert" } else { "complete-basis" },
        started.elapsed().as_secs_f64()
    );

    let started = Instant::now();
    let settings = CampbellSettings::new(0.0, 12_000.0, 121);
    let cases = campbell_study(&fine, &settings, false, None)?;
    println!(
        "    Campbell diagram, 121 speeds 0–12 000 rpm, {} cases and their critical speeds (`rubsim \
         campbell`): {:.1} s wall",
        cases.len(),
        started.elapsed().as_secs_f64()
    );

    let steps = (args.steps / REFINEMENT).max(1);
    let w = rpm_to_rad_s(args.speed_rpm);
    let speeds = [w, rotor.speed_ratio() * w];
    let integrator =
        NewmarkSettings { reduction: Reduction::Full, ..NewmarkSettings::from(&rotor.integrator) };
    let run = stepping(&model, integrator, &|_| speeds, args.dt, steps, &|_| {})?;
    let per_dof = |r: &SteppingRun| r.per_step_us / r.coordinates as f64;
    println!(
        "    stepping at {} rpm, dt = {:e} s, full model: {:.2} µs/step, {:.2} Newton iterations/step; \
         {:.3} ns/step per DOF, {:.2}× the default mesh's",
        args.speed_rpm,
        args.dt,
        run.per_step_us,
        run.iterations_per_step,
        1e3 * per_dof(&run),
        per_dof(&run) / per_dof(default)
    );
    Ok(())
}

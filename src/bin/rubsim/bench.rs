//! `rubsim bench`: the performance figures of the README.

use super::{BenchArgs, load_file};
use rubsim::analysis::sweep::{SweepSettings, SweepStart, sweep};
use rubsim::model::Model;
use rubsim::solve::newmark::{Newmark, NewmarkSettings};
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

pub fn run_bench(args: &BenchArgs) -> Result<(), Error> {
    let rotor = load_file(&args.config)?;
    let model = Model::new(&rotor)?;
    let integrator = NewmarkSettings::from(&rotor.integrator);
    let w = rpm_to_rad_s(args.speed_rpm);
    let speeds = [w, rotor.speed_ratio * w];
    if args.dt.is_nan() || args.dt <= 0.0 || args.steps == 0 {
        return Err(Error::Usage("need --dt > 0 and --steps > 0".into()));
    }

    let mut newmark = Newmark::new(&model, integrator);
    let mut state = newmark.state_at_rest(0.0, speeds)?;
    for _ in 0..args.steps {
        newmark.step(&mut state, args.dt, speeds)?;
    }
    let (mut iterations, mut contact) = (0usize, 0usize);
    let started = Instant::now();
    for _ in 0..args.steps {
        iterations += newmark.step(&mut state, args.dt, speeds)?.iterations;
        contact += usize::from(newmark.forces().rub.as_ref().is_some_and(|r| r.in_contact));
    }
    let wall = started.elapsed().as_secs_f64();
    let per_step_us = 1e6 * wall / args.steps as f64;
    println!("rubsim bench: default rotor with rub, {} free DOFs, single thread", model.dof_count());
    println!(
        "  stepping at {} rpm, dt = {:e} s: {per_step_us:.2} µs/step, {:.3} simulated s per wall s, \
         {:.2} Newton iterations/step, in contact {:.0} % of the steps",
        args.speed_rpm,
        args.dt,
        args.steps as f64 * args.dt / wall,
        iterations as f64 / args.steps as f64,
        100.0 * contact as f64 / args.steps as f64
    );

    let mut settings = SweepSettings::new(4500.0, 6500.0, args.sweep_points, SweepStart::Rest);
    settings.transient_revolutions = args.sweep_revs;
    settings.record_revolutions = args.sweep_revs;
    settings.steps_per_revolution = args.sweep_steps_per_rev;
    settings.spectrum_samples_per_revolution =
        [32, 16, 8, 4, 2, 1].into_iter().find(|n| args.sweep_steps_per_rev.is_multiple_of(*n)).unwrap_or(1);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let started = Instant::now();
    let result = sweep(&model, integrator, &settings, &|_, _| {})?;
    let sweep_wall = started.elapsed().as_secs_f64();
    let steps = settings.speeds_rpm.len() * 2 * args.sweep_revs * settings.steps_per_revolution;
    let rubbing = result.points.iter().filter(|p| p.max_normal_force_n > 0.0).count();
    println!(
        "  bifurcation sweep: {} speeds 4500–6500 rpm from rest ({rubbing} rubbing), {} + {} revolutions \
         at {} steps/rev ({steps} steps) on {threads} threads: {sweep_wall:.1} s wall ({:.2} µs/step/thread)",
        settings.speeds_rpm.len(),
        args.sweep_revs,
        args.sweep_revs,
        settings.steps_per_revolution,
        1e6 * sweep_wall * threads as f64 / steps as f64
    );
    println!("  peak memory: {:.1} MiB", peak_memory_mib());
    Ok(())
}

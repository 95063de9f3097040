//! `rubsim simulate`: one time history.

use super::output::{prepare, write, write_picture};
use super::progress::Progress;
use super::{SimulateArgs, checks, load, track};
use rubsim::analysis::response::{
    Recording, SpeedProfile, default_watches, rub_relative_orbits, simulate, watches_by_name,
};
use rubsim::analysis::run_up::RecordedRun;
use rubsim::model::Model;
use rubsim::report::response::{poincare_table, response_svg, time_history_table};
use rubsim::solve::newmark::{Newmark, NewmarkSettings};
use rubsim::{Error, rpm_to_rad_s};
use std::f64::consts::TAU;

/// The constant speed when no --run-up is given, rpm.
const DEFAULT_SPEED_RPM: f64 = 5600.0;
/// The time step per LPR revolution when neither --dt nor --steps-per-rev is given.
const DEFAULT_STEPS_PER_REV: usize = 512;

/// Parses "t:rpm,t:rpm,..." into (time s, LPR rpm) points: times from 0 up, increasing, speeds within
/// the limit.
fn parse_profile(text: &str) -> Result<Vec<(f64, f64)>, Error> {
    let points = text
        .split(',')
        .map(|pair| {
            let (t, rpm) = pair
                .split_once(':')
                .ok_or_else(|| Error::Usage(format!("--run-up: `{pair}` is not time:rpm")))?;
            let number = |s: &str| {
                s.trim().parse::<f64>().map_err(|_| Error::Usage(format!("--run-up: `{s}` is not a number")))
            };
            let (t, rpm) = (number(t)?, number(rpm)?);
            if !(t.is_finite() && t >= 0.0) {
                return Err(Error::Usage(format!(
                    "--run-up `{pair}`: times must be finite and not negative (the run starts at 0 s)"
                )));
            }
            checks::speed_rpm(&format!("--run-up `{pair}`: the speed"), rpm)?;
            Ok((t, rpm))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    if let Some(w) = points.windows(2).find(|w| w[1].0 <= w[0].0) {
        return Err(Error::Usage(format!(
            "--run-up: times must increase, but {} s follows {} s",
            w[1].0, w[0].0
        )));
    }
    Ok(points)
}

pub fn run_simulate(args: &SimulateArgs) -> Result<(), Error> {
    let lpr_points = match &args.run_up {
        Some(text) => parse_profile(text)?,
        None => {
            vec![(0.0, checks::speed_rpm("--speed-rpm", args.speed_rpm.unwrap_or(DEFAULT_SPEED_RPM))?)]
        }
    };
    checks::at_least("--record-every", args.record_every, 1, "1 records every step")?;
    if let Some(from) = args.record_from_s {
        checks::non_negative("--record-from-s", from)?;
    }
    let tracking = track::settings(&args.tracking)?;
    if let Some(duration) = args.duration_s {
        checks::positive("--duration-s", duration)?;
    }
    let rotor = load(&args.common)?;
    let rpm = lpr_points.iter().map(|p| p.1);
    let (slowest, fastest) =
        rpm.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| (lo.min(r), hi.max(r)));
    checks::warn_extrapolation(&rotor, slowest, fastest)?;
    let model = Model::new(&rotor)?;
    let ratio = rotor.speed_ratio();
    let points: Vec<(f64, [f64; 2])> = lpr_points
        .iter()
        .map(|&(t, rpm)| {
            let w = rpm_to_rad_s(rpm);
            (t, [w, ratio * w])
        })
        .collect();
    let profile =
        SpeedProfile::piecewise_linear(points).map_err(|e| Error::Usage(format!("--run-up: {e}")))?;
    let duration = args.duration_s.unwrap_or_else(|| lpr_points.last().map_or(1.0, |p| p.0).max(1.0));
    // A run from rest at a constant speed is recorded after its transient, a run-up whole.
    let record_from_s =
        args.record_from_s.unwrap_or(if args.run_up.is_some() { 0.0 } else { 0.5 * duration });
    if record_from_s >= duration {
        return Err(Error::Usage(format!(
            "--record-from-s {record_from_s}: not before the end of the run ({duration} s), nothing would be recorded"
        )));
    }
    let revolution_s = TAU / profile.max_lpr_speed_rad_s();
    let dt = match args.dt {
        Some(dt) => {
            checks::positive("--dt", dt)?;
            if revolution_s.is_finite() {
                checks::steps_per_revolution("--dt", dt, revolution_s / dt)?;
            }
            dt
        }
        None => {
            let steps = args.steps_per_rev.unwrap_or(DEFAULT_STEPS_PER_REV);
            if !revolution_s.is_finite() {
                return Err(Error::Usage(
                    "the LPR does not turn (speed 0), so --steps-per-rev makes no time step: give --dt"
                        .into(),
                ));
            }
            checks::steps_per_revolution("--steps-per-rev", steps, steps as f64)?;
            revolution_s / steps as f64
        }
    };
    let steps = (duration / dt).ceil();
    checks::time_steps(
        "simulate",
        steps,
        args.budget.max_steps,
        "shorten --duration-s, lower the speed or --steps-per-rev, or lengthen --dt",
    )?;
    let recorded_steps = ((duration - record_from_s) / dt).floor();
    if (args.record_every as f64) > recorded_steps {
        checks::warn(&format!(
            "--record-every {}: more than the {recorded_steps} steps recorded, response.csv gets no rows",
            args.record_every
        ));
    }
    let watches = if args.watch.is_empty() {
        default_watches(&model)
    } else {
        let names: Vec<&str> = args.watch.iter().map(String::as_str).collect();
        watches_by_name(&model, &names).map_err(|e| Error::Usage(format!("--watch: {e}")))?
    };
    let node = match &args.node {
        Some(node) => node.clone(),
        None => model.rear_lpr_disk().or(model.disks.first()).map_or_else(
            || watches.first().map(|w| w.label.clone()).unwrap_or_default(),
            |disk| disk.name.clone(),
        ),
    };
    if !watches.iter().any(|w| w.label == node) {
        let known: Vec<&str> = watches.iter().map(|w| w.label.as_str()).collect();
        return Err(Error::Usage(format!("--node {node}: not a watched node ({})", known.join(", "))));
    }
    let recording = Recording { watches, from_s: record_from_s, every: args.record_every };
    prepare(&args.common.out)?;

    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&rotor.integrator))?;
    let mut state = newmark.state_at_rest(0.0, profile.at(0.0))?;
    let progress = Progress::new("simulate", steps as usize, "steps");
    let history = simulate(&model, &mut newmark, &mut state, &profile, dt, duration, &recording, |t| {
        progress.update((t / dt).round() as usize, steps as usize)
    })?;
    progress.finish();

    let out = &args.common.out;
    let title = format!(
        "{node} — {}",
        match (&args.run_up, rotor.hpr.is_some()) {
            (Some(text), true) => format!("run-up {text} (time:rpm), speed ratio {ratio}"),
            (Some(text), false) => format!("run-up {text} (time:rpm)"),
            (None, true) => format!("{} rpm LPR, {} rpm HPR", lpr_points[0].1, ratio * lpr_points[0].1),
            (None, false) => format!("{} rpm", lpr_points[0].1),
        }
    );
    let mut written = vec![
        write(out, "response.csv", &time_history_table(&history))?,
        write(out, "poincare.csv", &poincare_table(&history))?,
    ];
    written.extend(write_picture(
        out,
        "response.svg",
        response_svg(&history, &node, &rub_relative_orbits(&model, &recording.watches, &history), &title),
    )?);
    let stats = history.stats;
    let wall = progress.elapsed_s();
    println!(
        "{} steps of {:.3e} s in {wall:.1} s ({:.1} µs/step, {:.3} simulated s per wall s), Newton {:.2} \
         iterations/step (max {}), {} factorisations",
        stats.steps,
        dt,
        1e6 * wall / stats.steps.max(1) as f64,
        duration / wall,
        stats.newton_iterations as f64 / stats.steps.max(1) as f64,
        stats.max_newton_iterations,
        stats.factorizations
    );
    assert_eq!(history.rubs.len(), model.rubs.len(), "one history per rub section");
    for (rub, site) in history.rubs.iter().zip(&model.rubs) {
        let Some(r) = rub.radial_displacement_m.iter().copied().reduce(f64::max) else { continue };
        let r_min = rub.radial_displacement_m.iter().copied().fold(f64::INFINITY, f64::min);
        let contact = rub.in_contact.iter().filter(|c| **c).count() as f64 / rub.in_contact.len() as f64;
        println!(
            "rub section {}: r from {:.1} to {:.1} µm (clearance {:.1} µm), in contact {:.1} % of the recorded time",
            rub.name,
            r_min * 1e6,
            r * 1e6,
            site.law.contact.clearance_m() * 1e6,
            100.0 * contact
        );
    }
    if args.run_up.is_some() && track::has_unbalance(&model) {
        let run = RecordedRun::from_history(&model, &history, &recording.watches);
        let title = format!("Run-up tracking — {}", title.split_once(" — ").map_or(title.as_str(), |t| t.1));
        // The run itself succeeded: a run too short to track is said, not an error.
        match track::tracked(&model, &run, &tracking) {
            Ok(run_up) => written.extend(track::write_tracking(&model, &run_up, &tracking, out, &title)?),
            Err(e) => checks::warn(&e.to_string()),
        }
        if history.rubs.iter().any(|r| r.in_contact.iter().any(|&c| c)) {
            println!("  (the rub was in contact during the run: the linear response leaves it out)");
        }
    }
    println!("wrote:");
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

//! Run-up tracking against the linear system: a slow run-up of the default rotor without rub (its
//! clearance opened), tracked as a rig's tracking filter would, follows the steady unbalance response
//! of the linear system (an independent solve, tests/unbalance.rs checks it against ROSS) within 2 %
//! away from the critical speeds, and passes the critical speed as a run-up does: its peak lower than
//! the steady one and later.

use rubsim::analysis::order_tracking::TrackingSettings;
use rubsim::analysis::response::{Recording, SpeedProfile, default_watches, simulate};
use rubsim::analysis::run_up::{RecordedNode, RecordedRun, RunUpError, compare};
use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::newmark::{Newmark, NewmarkSettings};

/// 2000 to 4500 rpm in 20 s (125 rpm/s): through the LPR's critical speed (3375 rpm) and up the HPR
/// line towards its own (5560 rpm).
#[test]
fn a_slow_run_up_without_rub_follows_the_linear_unbalance_response() {
    let mut config = RotorConfig::default_rotor();
    config.rub[0].clearance_m = 0.010; // never closed: the linear system
    let model = Model::new(&config).unwrap();
    let ratio = model.speed_ratio;
    let speeds = |rpm: f64| [rpm_to_rad_s(rpm), ratio * rpm_to_rad_s(rpm)];
    let profile =
        SpeedProfile::piecewise_linear(vec![(0.0, speeds(2000.0)), (20.0, speeds(4500.0))]).unwrap();
    // 128 steps a revolution at the top speed: the integrator's phase error, (ωΔt)²/12 = 2e-4, is
    // far below the tolerance.
    let dt = 60.0 / (4500.0 * 128.0);
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, profile.at(0.0)).unwrap();
    let recording = Recording { watches: default_watches(&model), from_s: 0.0, every: 2 };
    let history = simulate(&model, &mut newmark, &mut state, &profile, dt, 20.0, &recording, |_| {}).unwrap();
    assert!(history.rubs[0].in_contact.iter().all(|c| !c), "the rub section stays open");
    let run = RecordedRun::from_history(&model, &history, &recording.watches);
    let run_up = compare(&model, &run, &TrackingSettings::default()).unwrap();
    let points = &run_up.tracking.points;
    assert!(points.len() > 300, "{} points", points.len());
    assert_eq!(run_up.linear_index.len(), points.len());
    assert!(
        (points[0].lpr_speed_rpm() - 2000.0).abs() < 50.0
            && (points.last().unwrap().lpr_speed_rpm() - 4500.0).abs() < 50.0
    );

    // The disks and the rub section's relative motion.
    let shown = run_up.shown_probes(&model);
    assert_eq!(shown.len(), model.disks.len() + 1);
    let mut compared = 0;
    for (l, rotor) in run_up.tracking.rotors.iter().enumerate() {
        for (k, point) in points.iter().enumerate() {
            for &p in &shown {
                let d = run_up.deviation(k, l, p).unwrap();
                if d.relative.is_nan() {
                    continue; // the linear line does not reach this probe (the rotors are not coupled)
                }
                if d.bandwidths_from_peak >= 3.0 {
                    compared += 1;
                    assert!(
                        d.relative < 0.02,
                        "1×{rotor} at {} ({:.0} rpm, {:.1} bandwidths from a peak): {:.2} % from the linear response",
                        run_up.probes[p].label,
                        point.lpr_speed_rpm(),
                        d.bandwidths_from_peak,
                        100.0 * d.relative
                    );
                }
            }
        }
    }
    assert!(compared > 1000, "{compared} comparisons");

    // The run-up's peak at the LPR's rear disk: lower than the steady response's, and later.
    let lpr = run_up.tracking.rotors.iter().position(|&r| r == RotorId::Lpr).unwrap();
    let d4 = run_up.probes.iter().position(|p| p.label == "D4").unwrap();
    let (tracked_rpm, tracked_peak) = points
        .iter()
        .map(|p| (p.lpr_speed_rpm(), p.orbits[lpr][d4].semi_major()))
        .fold((0.0, 0.0), |best, p| if p.1 > best.1 { p } else { best });
    let steady = run_up.linear_line(RotorId::Lpr).unwrap().peaks[d4][0].peak;
    assert!(tracked_peak < steady.amplitude, "{tracked_peak} against {}", steady.amplitude);
    assert!(tracked_rpm > steady.speed_rpm, "{tracked_rpm} against {}", steady.speed_rpm);
}

/// The linear response is the rotor file's speed ratio's: a run whose HPR turned otherwise (an FMU run
/// with `hpr_speed_from_ratio` off) is refused, saying both ratios.
#[test]
fn a_run_at_another_speed_ratio_is_refused() {
    let model = Model::new(&RotorConfig::default_rotor()).unwrap();
    let time: Vec<f64> = (0..20_000).map(|k| k as f64 * 5e-5).collect();
    let lpr: Vec<f64> = time.iter().map(|t| 400.0 * t).collect();
    let hpr: Vec<f64> = lpr.iter().map(|a| -1.5 * a).collect();
    let zeros = vec![0.0; time.len()];
    let watch = default_watches(&model).remove(0);
    let run = RecordedRun {
        time_s: time,
        angles_rad: vec![(RotorId::Lpr, lpr), (RotorId::Hpr, hpr)],
        nodes: vec![RecordedNode { watch, x_m: zeros.clone(), y_m: zeros }],
    };
    let error = compare(&model, &run, &TrackingSettings::default()).unwrap_err();
    assert!(matches!(error, RunUpError::SpeedRatio { .. }), "{error:?}");
    let message = error.to_string();
    assert!(
        message.contains("-1.500000 times the LPR") && message.contains("speed_ratio is -1.2"),
        "{message}"
    );
}

//! Response analyses: motion classification on known series, spectra, Poincaré strobing of a 5T-periodic
//! response, speed profiles and rotor-angle crossings.

use rubsim::analysis::motion::{Motion, classify, zero_one_test};
use rubsim::analysis::response::{Recording, SpeedProfile, default_watches, simulate};
use rubsim::analysis::spectrum::amplitude_spectrum;
use rubsim::config::RotorConfig;
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::newmark::{Newmark, NewmarkSettings};
use std::f64::consts::TAU;

#[test]
fn zero_one_test_separates_chaos_from_regular_motion() {
    // The logistic map at r = 4 is chaotic; a quasi-periodic rotation and a period-4 cycle are not.
    let mut x = 0.3;
    let chaotic: Vec<f64> = (0..2000)
        .map(|_| {
            x = 4.0 * x * (1.0 - x);
            x
        })
        .collect();
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    let torus: Vec<f64> =
        (0..2000).map(|k| (TAU * golden * k as f64).cos() + 0.5 * (TAU * 0.137 * k as f64).sin()).collect();
    let k_chaos = zero_one_test(&chaotic);
    let k_torus = zero_one_test(&torus);
    assert!(k_chaos > 0.9, "logistic map K = {k_chaos}");
    assert!(k_torus < 0.1, "quasi-periodic K = {k_torus}");
    assert!(zero_one_test(&chaotic[..40]).is_nan(), "too short to judge");

    let as_points = |series: &[f64]| series.iter().map(|v| vec![*v]).collect::<Vec<_>>();
    assert_eq!(classify(&as_points(&chaotic[..400]), 24, 1e-3).motion, Motion::Chaotic);
    assert_eq!(classify(&as_points(&torus[..400]), 24, 1e-3).motion, Motion::QuasiPeriodic);
    let cycle: Vec<f64> = (0..400).map(|k| [0.1, 0.5, -0.2, 0.9][k % 4]).collect();
    let class = classify(&as_points(&cycle), 24, 1e-3);
    assert_eq!(class.motion, Motion::Periodic { period: 4 });
    assert_eq!(class.distinct_points, 4);
    assert_eq!(classify(&as_points(&torus[..30]), 24, 1e-3).motion, Motion::Aperiodic);
}

#[test]
fn spectrum_finds_two_tones_with_their_amplitudes() {
    let rate = 2048.0;
    let samples: Vec<f64> = (0..4096)
        .map(|k| {
            let t = k as f64 / rate;
            0.7 + 3.0 * (TAU * 93.5 * t).cos() + 1.25 * (TAU * 112.0 * t + 0.4).sin()
        })
        .collect();
    let spectrum = amplitude_spectrum(&samples, rate);
    let peaks = spectrum.peaks(0.1);
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    assert!((peaks[0].0 - 93.5).abs() < 1e-9 && (peaks[0].1 - 3.0).abs() < 1e-9);
    assert!((peaks[1].0 - 112.0).abs() < 1e-9 && (peaks[1].1 - 1.25).abs() < 1e-9);
    assert!(spectrum.amplitude[0].abs() < 1e-9, "the mean is removed");
}

#[test]
fn speed_profiles_interpolate_and_hold() {
    let profile =
        SpeedProfile::piecewise_linear(vec![(1.0, [100.0, -120.0]), (3.0, [300.0, -360.0])]).unwrap();
    assert_eq!(profile.at(0.0), [100.0, -120.0]);
    assert_eq!(profile.at(2.0), [200.0, -240.0]);
    assert_eq!(profile.at(9.0), [300.0, -360.0]);
    assert_eq!(profile.max_lpr_speed_rad_s(), 300.0);
    assert!(SpeedProfile::piecewise_linear(vec![(1.0, [0.0; 2]), (1.0, [1.0; 2])]).is_err());
    assert!(SpeedProfile::piecewise_linear(vec![(0.0, [f64::NAN, 0.0])]).is_err());
}

#[test]
fn linear_response_strobes_to_five_poincare_points() {
    // Without contact (the seal far from the bore) and with |λ| = 6/5, the steady unbalance response
    // repeats every 5 LPR revolutions: the Poincaré section must show exactly 5 points. More damping
    // than the default makes the start-up transient die out within the run.
    let mut config = RotorConfig::default_rotor();
    config.rub[0].seal_radius_m = Some(0.020);
    config.rub[0].clearance_m = 0.010;
    config.damping.stiffness_proportional_s = 2e-4;
    let model = Model::new(&config).unwrap();
    let w = rpm_to_rad_s(5000.0);
    let speeds = [w, config.speed_ratio() * w];
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
    let revolution = TAU / w;
    let recording = Recording { watches: default_watches(&model), from_s: 150.0 * revolution, every: 64 };
    let history = simulate(
        &model,
        &mut newmark,
        &mut state,
        &SpeedProfile::constant(speeds),
        revolution / 512.0,
        250.0 * revolution,
        &recording,
        |_| {},
    )
    .unwrap();
    assert_eq!(history.poincare.len(), 100, "one sample per revolution of the recorded 100");
    // Samples fall on whole revolutions of the LPR.
    for sample in &history.poincare {
        let revolutions = sample.time_s / revolution;
        assert!((revolutions - revolutions.round()).abs() < 1e-6, "sample at {revolutions} revolutions");
    }
    // The rotors are uncoupled without contact: an LPR disk only answers the LPR unbalance, once per
    // revolution (one point); the relative displacement at the rub section carries both rotors and
    // repeats every 5 LPR revolutions (five points).
    let d4 = history.nodes.iter().position(|n| n.label == "D4").unwrap();
    let points: Vec<Vec<f64>> =
        history.poincare.iter().map(|p| vec![p.nodes[d4][0], p.nodes[d4][1]]).collect();
    let class = classify(&points, 24, 1e-3);
    assert_eq!(class.motion, Motion::Periodic { period: 1 }, "D4: {class:?}");
    let lpr = history.nodes.iter().position(|n| n.label.starts_with("rub_lpr")).unwrap();
    let hpr = history.nodes.iter().position(|n| n.label.starts_with("rub_hpr")).unwrap();
    let relative: Vec<Vec<f64>> = history
        .poincare
        .iter()
        .map(|p| vec![p.nodes[lpr][0] - p.nodes[hpr][0], p.nodes[lpr][1] - p.nodes[hpr][1]])
        .collect();
    let class = classify(&relative, 24, 1e-3);
    assert_eq!(class.motion, Motion::Periodic { period: 5 }, "rub section: {class:?}");
    assert_eq!(class.distinct_points, 5);
    assert!(history.rubs[0].in_contact.iter().all(|c| !c));
    // The recorded channels line up.
    assert_eq!(history.time_s.len(), history.nodes[d4].x_m.len());
    assert!(
        (history.lpr_speed_rpm[0] - 5000.0).abs() < 1e-9 && (history.hpr_speed_rpm[0] + 6000.0).abs() < 1e-9
    );
}

/// A mode-shape picture's landmarks: every disk and support of the default rotor, on its rotor, at its
/// node's axial position (the rotor file's: D1 at 0.15 m, B1 at 0 and B4 at 1 m of the LPR).
#[test]
fn landmarks_are_the_disks_and_supports_where_the_rotor_file_puts_them() {
    use rubsim::analysis::mode_shapes::{LandmarkKind, landmarks};
    use rubsim::config::RotorId;
    let model = Model::new(&RotorConfig::default_rotor()).unwrap();
    let marks = landmarks(&model);
    let count = |kind| marks.iter().filter(|m| m.kind == kind).count();
    assert_eq!((count(LandmarkKind::Disk), count(LandmarkKind::Support)), (4, 4));
    let find = |name: &str| marks.iter().find(|m| m.name == name).unwrap();
    assert_eq!(
        (find("D1").rotor, find("B1").rotor, find("B2").rotor),
        (RotorId::Lpr, RotorId::Lpr, RotorId::Hpr)
    );
    assert!(
        (find("D1").z_m - 0.15).abs() < 1e-12
            && find("B1").z_m.abs() < 1e-12
            && (find("B4").z_m - 1.0).abs() < 1e-12
    );
}

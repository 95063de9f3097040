//! Damped modes against closed forms: vibration modes and overdamped roots are told apart, and the
//! damping ratio and log decrement of the modes are the damped oscillator's.

mod common;

use common::mass_damped_pinned_shaft;
use rubsim::config::RotorConfig;
use rubsim::model::Model;
use rubsim::solve::modal::{ModalOptions, ModalProblem, ModeKind};
use std::f64::consts::PI;

#[test]
fn mass_proportional_damping_beyond_critical_gives_real_roots_apart_from_the_modes() {
    // C = αM keeps the undamped modes; mode k has s² + α s + ω_k² = 0. With α/2 = 2π · 60 rad/s the
    // first bending pair (25.4 Hz) is overdamped: four real roots −α/2 ± √(α²/4 − ω_1²), no mode. The
    // others vibrate with σ = α/2, ζ = α/(2ω_k), ω_d = ω_k √(1 − ζ²), δ = 2πσ/ω_d. The second bending
    // mode (101 Hz, ζ = 0.59) is heavily damped but well inside the modes.
    let alpha = 2.0 * 2.0 * PI * 60.0;
    let (reference, result) = mass_damped_pinned_shaft(alpha);

    let omega_1 = 2.0 * PI * reference.modes[0].frequency_hz;
    assert!(omega_1 < alpha / 2.0 && 2.0 * PI * reference.modes[2].frequency_hz > alpha / 2.0);
    let root = (alpha * alpha / 4.0 - omega_1 * omega_1).sqrt();
    let expected = [-alpha / 2.0 + root, -alpha / 2.0 + root, -alpha / 2.0 - root, -alpha / 2.0 - root];
    assert_eq!(result.overdamped_roots.len(), 4, "{:?}", result.overdamped_roots);
    for (s, exact) in result.overdamped_roots.iter().zip(expected) {
        assert!(s.im == 0.0, "an overdamped root at rest is real: {s}");
        assert!((s.re / exact - 1.0).abs() < 1e-8, "overdamped root {s} vs {exact}");
    }
    assert_eq!(result.overdamped_decay_rates_1_s()[0], -result.overdamped_roots[0].re);

    assert_eq!(result.modes.len(), reference.modes.len() - 2, "the overdamped pair is no mode");
    for (m, r) in result.modes.iter().zip(&reference.modes[2..]).take(8) {
        let omega = 2.0 * PI * r.frequency_hz;
        let zeta = alpha / (2.0 * omega);
        let omega_d = omega * (1.0 - zeta * zeta).sqrt();
        assert!((m.damping_ratio / zeta - 1.0).abs() < 1e-8, "ζ {} vs {zeta}", m.damping_ratio);
        assert!((2.0 * PI * m.frequency_hz / omega_d - 1.0).abs() < 1e-9, "{} Hz", m.frequency_hz);
        let delta = 2.0 * PI * (alpha / 2.0) / omega_d;
        assert!((m.log_decrement / delta - 1.0).abs() < 1e-8, "δ {} vs {delta}", m.log_decrement);
        let from_zeta = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
        assert!((m.log_decrement / from_zeta - 1.0).abs() < 1e-8);
    }
    assert!(result.modes[0].damping_ratio > 0.5, "the heavily damped 2nd bending mode is kept");
}

#[test]
fn damped_modes_of_the_shipped_rotor_start_with_its_first_vibration_mode() {
    // The coupled rotor with the 5e7 N/m rub spring at rest (tests/default_rotor.rs, its independent
    // reference): first the LPR torsion at 76.1 Hz, first bending 82.4 Hz. Its damping (1.5 % at 53 Hz) moves
    // them by ~1e-4. Stiffness-proportional damping β = 9e-5 s makes every shaft mode above 2/β =
    // 22 000 rad/s overdamped; the slow root of s² + βω²s + ω² = 0 decays at σ = 1/β + 1/(β³ω²) + …,
    // down to 1/β as ω grows: no overdamped root decays slower than 1/β = 11 111 1/s.
    let rotor = RotorConfig::default_rotor();
    let model = Model::new(&rotor).unwrap();
    let problem = ModalProblem::new(
        &model,
        &ModalOptions { damped: true, rub_springs_n_m: vec![5e7], ..Default::default() },
    )
    .unwrap();
    for rpm in [0.0, 5000.0] {
        let result = problem.modes(rubsim::rpm_to_rad_s(rpm)).unwrap();
        for m in &result.modes {
            assert!(m.frequency_hz > 10.0, "{rpm} rpm: a mode at {} Hz", m.frequency_hz);
            assert!(m.damping_ratio < 0.995, "{rpm} rpm: a mode with ζ = {}", m.damping_ratio);
        }
        let first = &result.modes[0];
        assert_eq!(first.kind(), ModeKind::Torsional);
        assert!((first.frequency_hz / 76.1 - 1.0).abs() < 2e-3, "{rpm} rpm: first {} Hz", first.frequency_hz);
        assert!(first.damping_ratio > 0.0 && first.damping_ratio < 0.05);
        let slowest = result.overdamped_decay_rates_1_s()[0];
        let beta = rotor.damping.stiffness_proportional_s;
        assert!(slowest >= 1.0 / beta && slowest < 1.01 / beta, "{rpm} rpm: slowest decay {slowest} 1/s");
        // Both roots of a mode damped beyond critical stay listed whatever the speed.
        // (No rigid-body modes: both drives are fixed, so the state has 2 per free DOF.)
        assert_eq!(result.overdamped_roots.len(), 2 * model.dof_count() - 2 * result.modes.len());
    }
    let at_rest = problem.modes(0.0).unwrap();
    let bending = at_rest.modes.iter().find(|m| m.kind() == ModeKind::Lateral).unwrap();
    assert!((bending.frequency_hz / 82.4 - 1.0).abs() < 2e-3, "first bending {} Hz", bending.frequency_hz);
}

#[test]
fn stiffness_proportional_damping_on_the_whole_structure_damps_each_mode_by_its_frequency() {
    // C = β K with K the whole assembled stiffness (bearings included) keeps the undamped modes:
    // mode k has s² + β ω_k² s + ω_k² = 0, so ζ_k = β ω_k / 2 and ω_d = ω_k √(1 − ζ_k²). On the
    // shafts' K alone (the default) the bearings' share is left out and ζ_k falls below β ω_k / 2.
    let beta = 1e-4;
    let mut config = RotorConfig::default_rotor();
    config.rub.clear();
    for rotor in std::iter::once(&mut config.lpr).chain(config.hpr.as_mut()) {
        for bearing in &mut rotor.bearings {
            bearing.coefficients.damping_xx_n_s_m = rubsim::config::Coefficient::Constant(0.0);
            bearing.coefficients.damping_yy_n_s_m = rubsim::config::Coefficient::Constant(0.0);
        }
    }
    config.damping.stiffness_proportional_s = beta;
    let undamped = ModalProblem::new(&Model::new(&config).unwrap(), &ModalOptions::without_rub(false))
        .unwrap()
        .modes(0.0)
        .unwrap();
    let ratios = |on| {
        let mut config = config.clone();
        config.damping.stiffness_proportional_on = on;
        let model = Model::new(&config).unwrap();
        let problem = ModalProblem::new(&model, &ModalOptions::without_rub(true)).unwrap();
        problem.modes(0.0).unwrap().modes
    };
    let whole = ratios(rubsim::config::RayleighStiffness::Structure);
    let shafts = ratios(rubsim::config::RayleighStiffness::Shafts);
    let lateral = |modes: &[rubsim::solve::modal::Mode]| -> Vec<(f64, f64)> {
        modes
            .iter()
            .filter(|m| m.kind() == ModeKind::Lateral && m.frequency_hz < 400.0)
            .map(|m| (m.frequency_hz, m.damping_ratio))
            .collect()
    };
    let (reference, whole, shafts) = (lateral(&undamped.modes), lateral(&whole), lateral(&shafts));
    assert!(reference.len() >= 8 && whole.len() == reference.len() && shafts.len() == reference.len());
    for ((f_n, _), ((f_d, zeta), (_, zeta_shafts))) in reference.iter().zip(whole.iter().zip(&shafts)) {
        let expected = beta * 2.0 * PI * f_n / 2.0;
        assert!((zeta / expected - 1.0).abs() < 1e-6, "{f_n} Hz: ζ {zeta} vs β ω/2 = {expected}");
        assert!((f_d / (f_n * (1.0 - expected * expected).sqrt()) - 1.0).abs() < 1e-6, "{f_n} Hz: {f_d} Hz");
        assert!(*zeta_shafts < 0.99 * expected, "{f_n} Hz: the shafts' β K alone damps less ({zeta_shafts})");
    }
}

//! Regression of the default rotor's rub regimes on a coarse speed grid: the rub-type changes of the
//! full sweep (README, "Default rotor regimes") on five speeds, up and back down by continuation.
//!
//! The expected values were measured with these settings (150 + 100 LPR revolutions a speed, 512 steps
//! a revolution). The rub types and the no-rub amplitudes are robust; r_min and r_max of the rubbing
//! points come from chaotic or quasi-periodic motion and get a few µm of room.

use rubsim::analysis::motion::Motion;
use rubsim::analysis::sweep::{Direction, RubType, SweepPoint, SweepSettings, SweepStart, sweep};
use rubsim::config::RotorConfig;
use rubsim::model::Model;
use rubsim::solve::newmark::NewmarkSettings;

/// (rpm, direction, rub type, r_min µm, r_max µm, tolerance µm)
type Expected = (f64, Direction, RubType, f64, f64, f64);

fn check(point: &SweepPoint, expected: &Expected) {
    let (rpm, direction, rub, r_min_um, r_max_um, tolerance_um) = *expected;
    let label = format!("{rpm} rpm {direction}");
    assert_eq!(point.lpr_speed_rpm, rpm, "{label}");
    assert_eq!(point.direction, direction, "{label}");
    assert_eq!(point.sections.len(), 1, "{label}: the default rotor's one rub section");
    let section = &point.sections[0];
    assert_eq!(section.rub, rub, "{label}: {point:?}");
    let (r_min, r_max) = (section.r_min_m * 1e6, section.r_max_m * 1e6);
    assert!((r_max - r_max_um).abs() <= tolerance_um, "{label}: r_max {r_max:.2} µm, expected {r_max_um}");
    // An intermittent rub's r_min is the deepest excursion away from the ring in a chaotic window and
    // says little; the rub type already puts it below the clearance.
    if rub != RubType::Intermittent {
        assert!(
            (r_min - r_min_um).abs() <= tolerance_um,
            "{label}: r_min {r_min:.2} µm, expected {r_min_um}"
        );
    }
    match rub {
        // Without contact the rotors are uncoupled: D4 answers the LPR unbalance only (period-1), the
        // rub section carries both rotors at |λ| = 6/5 (period-5).
        RubType::None => {
            assert_eq!(point.motion.motion, Motion::Periodic { period: 1 }, "{label}");
            assert_eq!(section.motion.motion, Motion::Periodic { period: 5 }, "{label}");
            assert_eq!(section.max_normal_force_n, 0.0);
        }
        // Rubbing couples the rotors and the motion is no longer periodic within 24 revolutions.
        RubType::Intermittent | RubType::Continuous => {
            assert!(!matches!(point.motion.motion, Motion::Periodic { .. }), "{label}: {:?}", point.motion);
            assert!(section.max_normal_force_n > 100.0, "{label}: {} N", section.max_normal_force_n);
            if rub == RubType::Continuous {
                assert_eq!(section.contact_fraction, 1.0, "{label}");
            }
        }
    }
}

#[test]
fn default_rotor_rub_regimes_on_a_coarse_grid() {
    let rotor = RotorConfig::default_rotor();
    let model = Model::new(&rotor).unwrap();
    let mut settings = SweepSettings::new(5000.0, 6500.0, 2, SweepStart::Continuation);
    settings.speeds_rpm = vec![5000.0, 5300.0, 5700.0, 6100.0, 6500.0];
    settings.transient_revolutions = 150;
    settings.record_revolutions = 100;
    let result = sweep(&model, NewmarkSettings::from(&rotor.integrator), &settings, &|_, _| {}).unwrap();
    use Direction::{Down, Up};
    use RubType::{Continuous, Intermittent, None as NoRub};
    let expected: [Expected; 10] = [
        (5000.0, Up, NoRub, 41.56, 73.84, 0.05),
        (5300.0, Up, Intermittent, 68.48, 130.31, 2.0),
        (5700.0, Up, Intermittent, 113.37, 137.11, 2.0),
        (6100.0, Up, Continuous, 123.63, 136.92, 2.0),
        (6500.0, Up, Continuous, 125.64, 136.27, 2.0),
        // Back down from the run-up's end: the rub persists below its onset speed (hysteresis).
        (5000.0, Down, Intermittent, 7.89, 133.64, 2.0),
        (5300.0, Down, Continuous, 127.33, 134.41, 2.0),
        (5700.0, Down, Intermittent, 113.88, 137.01, 2.0),
        (6100.0, Down, Continuous, 123.67, 136.94, 2.0),
        (6500.0, Down, Continuous, 125.65, 136.27, 2.0),
    ];
    assert_eq!(result.points.len(), expected.len());
    for (point, expected) in result.points.iter().zip(&expected) {
        check(point, expected);
    }
    assert_eq!(result.sections.len(), 1);
    assert_eq!(result.sections[0].clearance_m, 1.2e-4);
}

//! Rotors of other layouts than the default: several rub sections or none, rotor–stator rub against
//! the Jeffcott rotor's closed forms, supports (pedestals, inter-shaft and speed-dependent bearings)
//! against the harmonic steady state of the linear system, and the band structure of linked rotors.

mod common;

use faer::c64;
use rubsim::config::RotorConfig;
use rubsim::model::{Dof, Model};
use rubsim::rpm_to_rad_s;
use rubsim::solve::newmark::{Newmark, NewmarkSettings, State};
use std::f64::consts::{PI, TAU};

/// Steps `state` at constant speeds with `steps_per_revolution` steps an LPR revolution until `until_s`.
fn run(newmark: &mut Newmark, state: &mut State, speeds: [f64; 2], steps_per_revolution: usize, until_s: f64) {
    let dt = TAU / speeds[0].abs() / steps_per_revolution as f64;
    while state.time_s < until_s - 0.5 * dt {
        newmark.step(state, dt, speeds).unwrap();
    }
}

#[test]
fn a_second_rub_section_that_never_touches_changes_nothing() {
    let one = RotorConfig::default_rotor();
    // A second inter-shaft section at z = 0.45 m (L10 inside H3) with a 9 mm clearance: never touches.
    let mut two = one.clone();
    let mut far = two.rub[0].clone();
    far.name = "far".into();
    (far.lpr_z_m, far.hpr_z_m, far.clearance_m) = (Some(0.45), Some(0.45), 9e-3);
    two.rub[0].name = "rub".into();
    two.rub.push(far);
    two.validate().unwrap();

    let w = rpm_to_rad_s(5600.0);
    let speeds = [w, one.speed_ratio() * w];
    let mut results = Vec::new();
    for config in [&one, &two] {
        let model = Model::new(config).unwrap();
        let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
        let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
        // Past the first contact (0.032 s) and into continuous rub.
        run(&mut newmark, &mut state, speeds, 512, 0.08);
        let rub = newmark.forces().rubs[0].clone();
        assert!(rub.in_contact);
        results.push((state.q, rub));
    }
    let [(q_one, rub_one), (q_two, rub_two)] = [results.remove(0), results.remove(0)];
    assert_eq!(q_one.len(), q_two.len());
    let worst = q_one.iter().zip(&q_two).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let scale = q_one.iter().map(|a| a.abs()).fold(0.0, f64::max);
    assert!(q_one.iter().zip(&q_two).all(|(a, b)| a.to_bits() == b.to_bits()), "the displacements differ: {worst:e} of {scale:e}");
    assert_eq!(rub_one.normal_force_n.to_bits(), rub_two.normal_force_n.to_bits());
    assert_eq!(rub_one.penetration_m.to_bits(), rub_two.penetration_m.to_bits());
}

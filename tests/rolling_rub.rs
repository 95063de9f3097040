//! A rub driven into rolling (dry whip) by a friction coefficient far above the physical range: the
//! slip falls to zero, and Newton's method must still find each step's solution inside the
//! friction's regularisation band instead of cycling between the two flat sides of tanh.

use rubsim::config::RotorConfig;
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::newmark::{Newmark, NewmarkSettings};

fn rolling_state(friction: f64, reference_path: bool) -> (f64, f64) {
    // The whirl penetrates 3.5 mm, beyond the default 1 mm the contact law is trusted to: allow it
    // here, where the iteration is under test, not the model.
    let config = RotorConfig::default_rotor()
        .with_overrides(&[&format!("rub.friction_coefficient={friction}"), "rub.penetration_limit_m=1e-2"])
        .unwrap();
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    newmark.use_reference_path(reference_path);
    let w = rpm_to_rad_s(5600.0);
    let speeds = [w, config.speed_ratio() * w];
    let dt = std::f64::consts::TAU / w / 512.0;
    let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
    // The slip reaches zero at t = 0.0449 s with μ = 2 (the step that failed before).
    while state.time_s < 0.06 {
        newmark.step(&mut state, dt, speeds).unwrap();
    }
    let rub = newmark.forces().rubs[0].clone();
    assert!(rub.in_contact);
    (rub.slip_speed_m_s, rub.friction_force_n / rub.normal_force_n)
}

#[test]
fn a_rub_that_reaches_rolling_keeps_converging() {
    for (friction, reference_path) in [(2.0, false), (2.0, true), (1.8, false)] {
        let (slip, traction) = rolling_state(friction, reference_path);
        // Rolling: the traction the whirl needs (about 1.53 on the default rotor) is below μ, and the
        // slip sits where the regularised friction gives it, v_ε artanh(traction / μ).
        assert!(traction > 1.4 && traction < 1.6, "traction {traction}");
        let expected = 1e-3 * (traction / friction).atanh();
        assert!((slip / expected - 1.0).abs() < 0.05, "μ = {friction}: slip {slip}, expected {expected}");
    }
}

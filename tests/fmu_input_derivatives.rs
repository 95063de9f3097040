//! Speed inputs with derivatives (fmi2SetRealInputDerivatives, canInterpolateInputs): the FMU ramps
//! them linearly over each communication step, so a master's ramp reaches the integrator as the
//! continuous run-up it is, without a jump at every communication point.

use rubsim::config::RotorConfig;
use rubsim::fmi::{Log, LogCategory};
use rubsim::fmu::layout::Layout;
use rubsim::fmu::runtime::Runtime;
use rubsim::fmu::sites::Sites;
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::newmark::{Newmark, NewmarkSettings};

struct Quiet;

impl Log for Quiet {
    fn log(&mut self, _category: LogCategory, _message: &str) {}
}

const START_RPM: f64 = 5400.0;
const RATE_RPM_S: f64 = 2000.0;

/// LPR and HPR speeds of the ramp at t, rad/s.
fn ramp(config: &RotorConfig, t: f64) -> [f64; 2] {
    let w = rpm_to_rad_s(START_RPM + RATE_RPM_S * t);
    [w, config.speed_ratio() * w]
}

#[test]
fn a_ramp_with_its_derivatives_is_the_integrators_run_up() {
    // 0.1 s (into the rub) in communication steps of 1e-4 s on fmpy's grid, ten substeps each; each
    // step's inputs are the ramp's value at its start and its slope.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let sites = Sites::resolve(&Layout::of(&config, &model), &model).unwrap();
    let mut runtime = Runtime::build(config.clone(), model.clone(), sites, 0.0, ramp(&config, 0.0)).unwrap();
    let rates = [1.0, config.speed_ratio()].map(|f| f * rpm_to_rad_s(RATE_RPM_S));
    let (delta, substeps, steps) = (1e-4, 10, 1000);
    for k in 0..steps {
        let (t, next) = (k as f64 * delta, (k + 1) as f64 * delta);
        runtime.advance(t, next - t, substeps, (ramp(&config, t), rates), &mut Quiet).unwrap();
    }
    let end = steps as f64 * delta;
    let fmu = &runtime.dynamics.state;
    assert!(runtime.dynamics.last_contact_s[0] > 0.0, "it rubs");

    // The speeds are the ramp's, and the angles its exact integral (the trapezoid rule is exact for
    // a linear speed): Θ = Ω₀ t + ½ Ω̇ t².
    for (r, rate) in rates.iter().enumerate() {
        let speed = ramp(&config, end)[r];
        assert!((fmu.rotors.speed_rad_s[r] - speed).abs() < 1e-12 * speed.abs());
        let angle = ramp(&config, 0.0)[r] * end + 0.5 * rate * end * end;
        assert!(
            (fmu.rotors.angle_rad[r] - angle).abs() < 1e-9 * angle.abs(),
            "{} vs {angle}",
            fmu.rotors.angle_rad[r]
        );
    }

    // The integrator's own run-up over the same substeps, the speed at each substep's end: the same
    // motion to round-off, and no more factorisations (no jump at the communication points
    // to make the accelerations consistent anew).
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, ramp(&config, 0.0)).unwrap();
    let h = delta / substeps as f64;
    for j in 1..=steps * substeps {
        newmark.step(&mut state, h, ramp(&config, j as f64 * h)).unwrap();
    }
    assert_eq!(state.q.len(), fmu.q.len());
    let scale = state.q.iter().fold(0.0f64, |m, q| m.max(q.abs()));
    let deviation = state.q.iter().zip(&fmu.q).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    // Measured: 1.5e-14 of the largest q, the same 14 factorisations.
    assert!(deviation < 1e-12 * scale, "q differs by {deviation:e} of {scale:e}");
    assert!(
        runtime.factorizations() == newmark.factorizations(),
        "{} factorisations through the FMU, {} in the run-up",
        runtime.factorizations(),
        newmark.factorizations()
    );
}

#[test]
fn a_held_input_jumps_at_the_communication_point() {
    // Without derivatives the inputs are held: the speed jumps at the communication point and stays.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let sites = Sites::resolve(&Layout::of(&config, &model), &model).unwrap();
    let mut runtime = Runtime::build(config.clone(), model, sites, 0.0, ramp(&config, 0.0)).unwrap();
    runtime.advance(0.0, 1e-3, 10, (ramp(&config, 0.5), [0.0; 2]), &mut Quiet).unwrap();
    assert_eq!(runtime.dynamics.state.rotors.speed_rad_s, ramp(&config, 0.5));
}

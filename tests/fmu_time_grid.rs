//! The FMU's internal steps on a master's own time grid: fmpy passes h = t_{k+1} − t_k with
//! t_k = t_0 + k Δ, which varies in its last bits, and that must neither refactor the iteration
//! matrix nor change the dynamics against a bit-constant h.

use rubsim::config::RotorConfig;
use rubsim::fmi::{Log, LogCategory};
use rubsim::fmu::layout::Layout;
use rubsim::fmu::runtime::Runtime;
use rubsim::fmu::sites::Sites;
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;

struct Quiet;

impl Log for Quiet {
    fn log(&mut self, _category: LogCategory, _message: &str) {}
}

/// The default rotor's runtime at rest at t = 0, rubbing at 5600 rpm.
fn runtime() -> (Runtime, [f64; 2]) {
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let sites = Sites::resolve(&Layout::of(&config, &model), &model).unwrap();
    let w = rpm_to_rad_s(5600.0);
    let speeds = [w, config.speed_ratio() * w];
    (Runtime::build(config, model, sites, 0.0, speeds).unwrap(), speeds)
}

#[test]
fn a_step_that_varies_in_its_last_bits_is_the_bit_constant_one() {
    // Δ = 1e-4 s in ten substeps of 1e-5 s, 2000 communication steps (0.2 s, into the rub).
    let (delta, substeps, steps) = (1e-4, 10, 2000);
    let (mut on_grid, speeds) = runtime();
    let mut steps_seen = Vec::new();
    for k in 0..steps {
        let (t, next) = (k as f64 * delta, (k + 1) as f64 * delta);
        steps_seen.push((next - t).to_bits());
        on_grid.advance(t, next - t, substeps, (speeds, [0.0; 2]), &mut Quiet).unwrap();
    }
    steps_seen.sort_unstable();
    steps_seen.dedup();
    assert!(steps_seen.len() > 5, "fmpy's grid gives {} different step lengths", steps_seen.len());

    let (mut constant, _) = runtime();
    let mut t = 0.0;
    for _ in 0..steps {
        constant.advance(t, delta, substeps, (speeds, [0.0; 2]), &mut Quiet).unwrap();
        t += delta;
    }
    assert!(
        on_grid.rub(0).unwrap().normal_force_n > 0.0 || on_grid.dynamics.last_contact_s[0] > 0.0,
        "it rubs"
    );
    // The same dynamics bit for bit; only the clocks (the masters' own) differ in their last bits.
    let (mut a, b) = (on_grid.dynamics.state.clone(), &constant.dynamics.state);
    assert!((a.time_s - b.time_s).abs() < 1e-12, "{} vs {}", a.time_s, b.time_s);
    a.time_s = b.time_s;
    assert!(a == *b, "the state on fmpy's grid differs from the bit-constant one");
    assert_eq!(on_grid.dynamics.substep_s.to_bits(), constant.dynamics.substep_s.to_bits());
    assert_eq!(on_grid.factorizations(), constant.factorizations());
    assert!(
        constant.factorizations() <= 2,
        "{} factorisations at a constant speed",
        constant.factorizations()
    );
}

#[test]
fn a_step_that_really_changes_is_taken_as_given() {
    // A communication step of another length (here by 1e-9 relative, far beyond any clock's
    // rounding) is cut into substeps of its own length and ends exactly at t + h.
    let (mut runtime, speeds) = runtime();
    runtime.advance(0.0, 1e-4, 10, (speeds, [0.0; 2]), &mut Quiet).unwrap();
    let h = 1e-4 * (1.0 + 1e-9);
    runtime.advance(1e-4, h, 10, (speeds, [0.0; 2]), &mut Quiet).unwrap();
    assert_eq!(runtime.dynamics.substep_s, h / 10.0);
    assert_eq!(runtime.dynamics.state.time_s, 1e-4 + h);
}

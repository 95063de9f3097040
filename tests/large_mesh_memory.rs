//! A 20 000-element rotor initialises its time integration in memory linear in the mesh (the
//! issue's "well under 1 GB"; its time is for `rubsim bench`, not for a test). Alone in its test
//! binary: the process's peak memory is then this test's.

use rubsim::config::RotorConfig;
use rubsim::model::Model;
use rubsim::solve::newmark::{Newmark, NewmarkSettings};

/// The process's peak resident memory, bytes (Linux's VmHWM).
fn peak_resident_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).expect("VmHWM");
    let kib: u64 = line.split_whitespace().nth(1).and_then(|v| v.parse().ok()).expect("VmHWM in kB");
    kib * 1024
}

#[test]
#[cfg(target_os = "linux")]
fn a_20000_element_rotor_initialises_in_well_under_1_gb() {
    // LPR 14 280 + HPR 5 720 elements: the default rotor's mesh refined 714 and 715 times.
    let mut config = RotorConfig::default_rotor();
    config.lpr.sections[0].elements = 14_280;
    config.hpr.as_mut().unwrap().sections[0].elements = 5_720;
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let state = newmark.state_at_rest(0.0, [500.0, -600.0]).unwrap();
    assert_eq!(state.q.len(), 100_008);
    // Dense, the matrices alone would take 5 × 80 GB; sparse and banded, they take tens of MB.
    let peak = peak_resident_bytes();
    assert!(peak < 400 << 20, "peak resident memory {} MB", peak >> 20);
}

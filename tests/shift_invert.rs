//! The shift-invert eigensolver against the complete-basis one (an independent method: dense
//! eigendecomposition of the first-order problem in the undamped modes), on the default rotor and
//! on every rotor of the topology examples: the same lowest modes, frequencies and damping ratios
//! to 1e-9, the same shapes, the overdamped roots it finds among the complete list.

use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::modal::{EigenMethod, ModalError, ModalOptions, ModalProblem, ModalResult, mac};

const MODES: usize = 12;

fn solve(model: &Model, options: &ModalOptions, method: EigenMethod, rpm: f64, count: usize) -> ModalResult {
    let options = ModalOptions { method, ..options.clone() };
    let problem = ModalProblem::new(model, &options).unwrap();
    assert_eq!(problem.method(), method);
    problem.lowest_modes(rpm_to_rad_s(rpm), count, &|_, _| {}).unwrap()
}

fn compare(label: &str, model: &Model, options: &ModalOptions, rpm: f64) {
    // One more from the complete method, to see whether the last mode is one of a double root.
    let complete = solve(model, options, EigenMethod::Complete, rpm, MODES + 1);
    let sparse = solve(model, options, EigenMethod::ShiftInvert, rpm, MODES);
    assert_eq!(sparse.modes.len(), MODES, "{label} at {rpm} rpm: number of modes");
    assert_eq!(complete.modes.len(), MODES + 1, "{label} at {rpm} rpm: number of modes");
    for (k, (a, b)) in complete.modes.iter().zip(&sparse.modes).enumerate() {
        let context = format!("{label} at {rpm} rpm, mode {}", k + 1);
        let relative = (a.frequency_hz - b.frequency_hz).abs() / a.frequency_hz;
        assert!(relative < 1e-9, "{context}: {} against {} Hz", b.frequency_hz, a.frequency_hz);
        let zeta = (a.damping_ratio - b.damping_ratio).abs();
        assert!(zeta < 1e-9, "{context}: damping ratio {} against {}", b.damping_ratio, a.damping_ratio);
        // A double root (an axisymmetric rotor at rest) has a plane of shapes: compare with the
        // shapes of both roots of the pair.
        let degenerate = |j: usize| {
            (j as isize - k as isize).abs() <= 1
                && (complete.modes[j].frequency_hz - a.frequency_hz).abs() < 1e-9 * a.frequency_hz
        };
        if (0..complete.modes.len()).filter(|&j| degenerate(j)).count() == 1 {
            let m = mac(&a.shape, &b.shape);
            assert!(m > 1.0 - 1e-8, "{context}: MAC {m}");
            assert_eq!(a.whirl, b.whirl, "{context}: whirl");
            assert_eq!(a.kind(), b.kind(), "{context}: kind");
        }
    }
    // The overdamped roots found lie among the complete list.
    for s in &sparse.overdamped_roots {
        let nearest =
            complete.overdamped_roots.iter().map(|c| (c - s).norm() / c.norm()).fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-8, "{label} at {rpm} rpm: overdamped root {s} not in the complete list");
    }
}

fn topology(name: &str) -> RotorConfig {
    let path = format!("{}/tests/data/topology/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    RotorConfig::from_file(std::path::Path::new(&path)).unwrap()
}

#[test]
fn the_default_rotor_has_the_same_lowest_modes_by_both_methods() {
    let config = RotorConfig::default_rotor();
    let whole = Model::new(&config).unwrap();
    for damped in [false, true] {
        let with_rub = ModalOptions::with_rub_springs(&whole, damped, None);
        for rpm in [0.0, 5000.0, 12_000.0] {
            compare(&format!("coupled with rub, damped {damped}"), &whole, &with_rub, rpm);
            compare(&format!("coupled, damped {damped}"), &whole, &ModalOptions::without_rub(damped), rpm);
        }
        let lpr = Model::single_rotor(&config, RotorId::Lpr).unwrap();
        compare(&format!("LPR alone, damped {damped}"), &lpr, &ModalOptions::without_rub(damped), 8000.0);
    }
}

#[test]
fn every_topology_example_has_the_same_lowest_modes_by_both_methods() {
    for name in [
        "inter_shaft",
        "inter_shaft_counter",
        "cross_coupled",
        "pedestal",
        "speed_dependent",
        "modal_damping",
    ] {
        let config = topology(name);
        let model = Model::new(&config).unwrap();
        for damped in [false, true] {
            let options = ModalOptions::with_rub_springs(&model, damped, None);
            for rpm in [0.0, 7000.0] {
                compare(&format!("{name}, damped {damped}"), &model, &options, rpm);
            }
        }
    }
}

#[test]
fn a_free_torsional_drive_is_left_out_by_both_methods() {
    // Both rotors free in torsion: two rigid-body spins, s = 0, and with Rayleigh damping their
    // decay s = −α; neither is a mode, and neither is among the overdamped roots.
    let config = RotorConfig::default_rotor()
        .with_overrides(&["lpr.drive.kind=\"free\"", "hpr.drive.kind=\"free\""])
        .unwrap();
    let model = Model::new(&config).unwrap();
    for damped in [false, true] {
        let options = ModalOptions::with_rub_springs(&model, damped, None);
        for rpm in [0.0, 6000.0] {
            compare(&format!("free drives, damped {damped}"), &model, &options, rpm);
        }
    }
}

#[test]
fn a_twenty_times_finer_mesh_converges_to_the_default_one() {
    // The same rotor, each element cut into 20: its lowest frequencies move by no more than the
    // discretisation error of the default mesh (Timoshenko elements converge as h²: measured 1e-6
    // relative on the critical speeds).
    let default = RotorConfig::default_rotor();
    let fine =
        default.clone().with_overrides(&["lpr.sections[0].elements=400", "hpr.sections[0].elements=160"]);
    let fine = fine.unwrap();
    let (coarse, fine) = (Model::new(&default).unwrap(), Model::new(&fine).unwrap());
    assert!(fine.dof_count() > 2500, "{} DOFs", fine.dof_count());
    let options = |model: &Model| ModalOptions::with_rub_springs(model, true, None);
    let reference = solve(&coarse, &options(&coarse), EigenMethod::Complete, 7000.0, MODES);
    let refined = ModalProblem::new(&fine, &options(&fine)).unwrap();
    assert_eq!(refined.method(), EigenMethod::ShiftInvert, "Auto takes the shift-invert method");
    let refined = refined.lowest_modes(rpm_to_rad_s(7000.0), MODES, &|_, _| {}).unwrap();
    assert_eq!(reference.modes.len(), refined.modes.len());
    for (k, (a, b)) in reference.modes.iter().zip(&refined.modes).enumerate() {
        let relative = (a.frequency_hz - b.frequency_hz).abs() / a.frequency_hz;
        assert!(relative < 1e-4, "mode {}: {} Hz fine, {} Hz default", k + 1, b.frequency_hz, a.frequency_hz);
        assert_eq!((a.kind(), a.whirl), (b.kind(), b.whirl), "mode {}", k + 1);
    }
}

#[test]
fn the_shift_invert_method_asks_for_a_limit_and_refuses_a_bad_speed() {
    let model = Model::new(&RotorConfig::default_rotor()).unwrap();
    let options = ModalOptions { method: EigenMethod::ShiftInvert, ..ModalOptions::without_rub(false) };
    let problem = ModalProblem::new(&model, &options).unwrap();
    let every = problem.modes(0.0).unwrap_err();
    assert!(matches!(every, ModalError::NeedsLimit), "{every}");
    assert!(every.to_string().contains("a number of modes or a frequency limit"), "{every}");
    let nan = problem.lowest_modes(f64::NAN, 3, &|_, _| {}).unwrap_err();
    assert!(matches!(nan, ModalError::InvalidSpeed(_)), "{nan}");
    // A frequency limit: every mode up to it, and the number asked for above it.
    let below = problem.modes_below(rpm_to_rad_s(3000.0), 150.0, 2).unwrap();
    let reference = ModalProblem::new(&model, &ModalOptions::without_rub(false)).unwrap();
    let all = reference.modes(rpm_to_rad_s(3000.0)).unwrap();
    let expected = all.modes.iter().filter(|m| m.frequency_hz <= 150.0).count() + 2;
    assert_eq!(below.modes.len(), expected);
    for (a, b) in all.modes.iter().zip(&below.modes) {
        assert!((a.frequency_hz - b.frequency_hz).abs() < 1e-9 * a.frequency_hz);
    }
}

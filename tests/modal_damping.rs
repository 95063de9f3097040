//! Modal damping ratios (`[[damping.modal]]`): the damping matrix against its definition built here
//! from an independent eigensolution, each damped mode's roots against the closed form of a damped
//! oscillator, a free vibration's decay against its log decrement, and the time integration (band
//! matrices plus the dense low-rank term) against the harmonic solution.

mod common;

use common::follow_the_harmonic_solution;
use nalgebra::{DMatrix, SymmetricEigen};
use rubsim::config::{ModalDampingBand, RotorConfig};
use rubsim::model::{Dof, Model};
use rubsim::solve::modal::{AUTO_COMPLETE_MAX_DOFS, ModalOptions, ModalProblem};
use rubsim::solve::modal_damping::ModalDamping;
use rubsim::solve::newmark::{Newmark, NewmarkSettings, Reduction, State};
use std::f64::consts::PI;

/// tests/data/topology/modal_damping.toml: ζ = 3 % up to 150 Hz, 1 % up to 1 kHz, no other damping.
fn test_rotor() -> RotorConfig {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/topology/modal_damping.toml");
    RotorConfig::from_file(&path).unwrap()
}

/// The ratio a mode of `frequency_hz` takes from `bands` (0 above the last).
fn ratio_of(bands: &[ModalDampingBand], frequency_hz: f64) -> f64 {
    bands.iter().find(|b| frequency_hz <= b.up_to_hz).map_or(0.0, |b| b.damping_ratio)
}

fn dense(matrix: &rubsim::model::SparseMatrix) -> DMatrix<f64> {
    DMatrix::from_fn(matrix.size(), matrix.size(), |i, j| matrix[(i, j)])
}

/// The undamped modes at rest of (K_s, M), by nalgebra (Cholesky M = L Lᵀ, the symmetric eigenproblem
/// of L⁻¹ K_s L⁻ᵀ): natural frequencies, rad/s, ascending, and the M-orthonormal shapes as columns.
fn undamped_modes(model: &Model) -> (Vec<f64>, DMatrix<f64>) {
    let (mass, stiffness) = (dense(&model.mass), dense(&model.modal_basis_stiffness));
    let l = mass.cholesky().expect("M is positive definite").l();
    let l_inverse = l.clone().try_inverse().unwrap();
    let reduced = &l_inverse * &stiffness * l_inverse.transpose();
    let eigen = SymmetricEigen::new((&reduced + reduced.transpose()) * 0.5);
    let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let shapes = l_inverse.transpose() * eigen.eigenvectors.select_columns(&order);
    (order.iter().map(|&k| eigen.eigenvalues[k].max(0.0).sqrt()).collect(), shapes)
}

/// `config` with every element cut into `times`.
fn refined(mut config: RotorConfig, times: usize) -> RotorConfig {
    for rotor in std::iter::once(&mut config.lpr).chain(config.hpr.as_mut()) {
        for section in &mut rotor.sections {
            section.elements *= times;
        }
    }
    config
}

#[test]
fn the_damping_matrix_is_the_sum_over_the_damped_modes_of_2_zeta_omega_m_phi_phi_t_m() {
    // The refined rotors are beyond AUTO_COMPLETE_MAX_DOFS: their modes come from the shift-invert
    // method, the others' from the complete basis.
    let configs = [
        test_rotor(),
        default_rotor_damped_modally(),
        refined(test_rotor(), 3),
        refined(default_rotor_damped_modally(), 3),
    ];
    let mut sparse = 0;
    for config in configs {
        let model = Model::new(&config).unwrap();
        sparse += usize::from(model.dof_count() > AUTO_COMPLETE_MAX_DOFS);
        let (omegas, shapes) = undamped_modes(&model);
        let mass = dense(&model.mass);
        let mut expected = DMatrix::<f64>::zeros(model.dof_count(), model.dof_count());
        let mut damped = 0;
        for (j, &omega) in omegas.iter().enumerate() {
            let zeta = ratio_of(&model.modal_damping_ratios, omega / (2.0 * PI));
            if zeta > 0.0 && omega > 0.0 {
                let m_phi = &mass * shapes.column(j);
                expected += 2.0 * zeta * omega * &m_phi * m_phi.transpose();
                damped += 1;
            }
        }
        let modal = ModalDamping::of(&model).unwrap().unwrap();
        assert!(damped >= 8, "{damped} damped modes");
        assert_eq!(modal.modes().len(), damped);
        assert_eq!(modal.factor().rank(), damped);
        let built = modal.factor().to_dense();
        let built = DMatrix::from_fn(built.nrows(), built.ncols(), |i, j| built[(i, j)]);
        let error = (&built - &expected).norm() / expected.norm();
        assert!(error < 1e-9, "{}: ‖C_m − Σ 2ζω Mφφᵀ M‖ / ‖·‖ = {error:e}", config.title);
    }
    assert_eq!(sparse, 2, "two rotors through the shift-invert method");
}

/// The default rotor (two rotors on isotropic bearings: degenerate pairs) with all its damping
/// replaced by ζ = 2 % on the modes up to 300 Hz.
fn default_rotor_damped_modally() -> RotorConfig {
    let mut config = RotorConfig::default_rotor();
    config.damping.stiffness_proportional_s = 0.0;
    for rotor in std::iter::once(&mut config.lpr).chain(config.hpr.as_mut()) {
        for bearing in &mut rotor.bearings {
            bearing.coefficients.damping_xx_n_s_m = rubsim::config::Coefficient::Constant(0.0);
            bearing.coefficients.damping_yy_n_s_m = rubsim::config::Coefficient::Constant(0.0);
        }
    }
    config.damping.modal = vec![ModalDampingBand { up_to_hz: 300.0, damping_ratio: 0.02 }];
    config
}

#[test]
fn each_mode_at_rest_has_the_roots_of_an_oscillator_with_its_bands_ratio() {
    // Mode j alone: s² + 2ζω s + ω² = 0, so ω_d = ω √(1 − ζ²) and ζ exactly; above the last band no
    // damping at all. Also with degenerate pairs (the default rotor's two planes), whichever basis
    // of each pair the eigensolvers return.
    for config in [test_rotor(), default_rotor_damped_modally()] {
        let model = Model::new(&config).unwrap();
        let undamped =
            ModalProblem::new(&model, &ModalOptions::without_rub(false)).unwrap().modes(0.0).unwrap();
        let damped = ModalProblem::new(&model, &ModalOptions::without_rub(true)).unwrap().modes(0.0).unwrap();
        assert_eq!(damped.modes.len(), undamped.modes.len());
        assert!(damped.overdamped_roots.is_empty());
        let mut above = 0;
        for (natural, mode) in undamped.modes.iter().zip(&damped.modes) {
            let zeta = ratio_of(&model.modal_damping_ratios, natural.frequency_hz);
            above += usize::from(zeta == 0.0);
            let frequency = natural.frequency_hz * (1.0 - zeta * zeta).sqrt();
            assert!(
                (mode.frequency_hz / frequency - 1.0).abs() < 1e-9,
                "{}: {} Hz damped to {} Hz, expected {frequency}",
                config.title,
                natural.frequency_hz,
                mode.frequency_hz
            );
            assert!(
                (mode.damping_ratio - zeta).abs() < 1e-9,
                "{}: the {} Hz mode has ζ = {}, its band {zeta}",
                config.title,
                natural.frequency_hz,
                mode.damping_ratio
            );
        }
        assert!(above > 10, "{}: modes above the last band {above}", config.title);
    }
}

/// x of `dof` over a free vibration at rest started from mode `j`'s shape (q = 1e-5 φ_j, q̇ = 0),
/// `periods` undamped periods at `steps` steps each.
fn free_vibration(model: &Model, j: usize, dof: usize, periods: usize, steps: usize) -> Vec<f64> {
    let (omegas, shapes) = undamped_modes(model);
    let mut newmark = Newmark::new(model, NewmarkSettings::default()).unwrap();
    let mut state: State = newmark.state_at_rest(0.0, [0.0; 2]).unwrap();
    state.q = shapes.column(j).iter().map(|phi| 1e-5 * phi).collect();
    newmark.initialize(&mut state).unwrap();
    let dt = 2.0 * PI / omegas[j] / steps as f64;
    let mut x = vec![state.q[dof]];
    for _ in 0..periods * steps {
        newmark.step(&mut state, dt, [0.0; 2]).unwrap();
        x.push(state.q[dof]);
    }
    x
}

#[test]
fn a_free_vibration_in_a_damped_mode_decays_at_its_log_decrement() {
    // C_m φ_j = 2ζ_j ω_j M φ_j: the mode stays alone, x(t) = A e^{−ζωt} cos(ω_d t), and successive
    // maxima fall by δ = 2πζ/√(1 − ζ²) (0.1886 at ζ = 3 %).
    let model = Model::new(&test_rotor()).unwrap();
    let (omegas, _) = undamped_modes(&model);
    let dof = model.free_dof(model.disks[1].node, Dof::X).unwrap();
    for (j, zeta) in [(0, 0.03), (5, 0.01)] {
        assert_eq!(ratio_of(&model.modal_damping_ratios, omegas[j] / (2.0 * PI)), zeta);
        let x = free_vibration(&model, j, dof, 12, 400);
        // Maxima by parabolic interpolation through the largest sample and its neighbours.
        let peaks: Vec<f64> = (1..x.len() - 1)
            .filter(|&k| x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0)
            .map(|k| {
                let (a, b, c) = (x[k - 1], x[k], x[k + 1]);
                b + (a - c).powi(2) / (8.0 * (2.0 * b - a - c))
            })
            .collect();
        assert!(peaks.len() >= 10, "{} maxima", peaks.len());
        let expected = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
        for pair in peaks.windows(2) {
            let delta = (pair[0] / pair[1]).ln();
            assert!((delta / expected - 1.0).abs() < 2e-3, "mode {j}: δ = {delta}, expected {expected}");
        }
    }
}

#[test]
fn the_time_integration_follows_the_harmonic_solution_with_modal_damping() {
    // Unbalance response close to the first critical speed, where the damping sets the amplitude: the
    // integrator (band LU plus γΔt F Fᵀ by the Woodbury identity) on the condensed and on the general
    // Newton path, against the harmonic solution with C_m (and far from the one without).
    let mut config = test_rotor();
    config.dynamics.unbalance_torque = false;
    let model = Model::new(&config).unwrap();
    let spin = [520.0, 0.0];
    let mut without = config.clone();
    without.damping.modal.clear();
    let [(_, undamped), _] = common::harmonic_response(&Model::new(&without).unwrap(), spin);
    for reference_path in [false, true] {
        let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
        newmark.use_reference_path(reference_path);
        let comparisons = follow_the_harmonic_solution(&model, &mut newmark, spin, 6, 3);
        let lpr: Vec<_> = comparisons.iter().filter(|c| c.omega_rad_s == spin[0]).collect();
        assert_eq!(lpr.len(), 2 * model.disks.len());
        for c in lpr {
            c.assert_within(5e-3, &format!("reference path {reference_path}: "));
            let apart = (c.expected - undamped[c.dof]).norm() / c.expected.norm();
            assert!(apart > 0.1, "DOF {}: modal damping changes the response by only {apart}", c.dof);
        }
    }
}

#[test]
fn the_reduced_model_carries_the_modal_damping() {
    // The unbalance response from rest near the first critical speed. Keeping every fixed-interface
    // mode is an exact change of basis: the reduced response, read back on the disks' physical DOFs,
    // is the full one to round-off; a 2 kHz cutoff stays close to it.
    let config = test_rotor();
    let model = Model::new(&config).unwrap();
    let spin = [520.0, 0.0];
    let dt = 2.0 * PI / spin[0] / 256.0;
    let dofs: Vec<usize> = model.disks.iter().map(|d| model.free_dof(d.node, Dof::X).unwrap()).collect();
    let response = |reduction| {
        let settings = NewmarkSettings { reduction, ..NewmarkSettings::from(&config.integrator) };
        let mut newmark = Newmark::new(&model, settings).unwrap();
        let mut state = newmark.state_at_rest(0.0, spin).unwrap();
        let mut x = Vec::new();
        for _ in 0..4000 {
            newmark.step(&mut state, dt, spin).unwrap();
            x.extend(dofs.iter().map(|&dof| newmark.coordinates().value(&state.q, dof)));
        }
        x
    };
    let full = response(Reduction::Full);
    let scale = full.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e-6, "the response near the critical speed: {scale} m");
    for (cutoff_hz, tolerance) in [(f64::INFINITY, 1e-9), (2000.0, 1e-2)] {
        let reduced = response(Reduction::CraigBampton { cutoff_hz });
        assert_eq!(reduced.len(), full.len());
        let worst = full.iter().zip(&reduced).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
        assert!(worst < tolerance, "cutoff {cutoff_hz} Hz: {worst:e}");
    }
}

#[test]
fn every_step_solves_the_discrete_equations_with_the_modal_damping() {
    // R = M a + (C + C_m + Ω G) q̇ + K q − F = 0 at the end of each step, to round-off: at constant
    // speed (one factorisation, the condensed Newton) and in a run-up (the iteration matrix built at
    // rounded speeds, Newton on the full residual). A J without γΔt C_m would leave R at about
    // ζωΔt of the inertia forces.
    let mut config = test_rotor();
    config.dynamics.unbalance_torque = false;
    let model = Model::new(&config).unwrap();
    let n = model.dof_count();
    let modal = ModalDamping::of(&model).unwrap().unwrap().factor().to_dense();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, [400.0, 0.0]).unwrap();
    let dt = 2.0 * PI / 400.0 / 256.0;
    let mut worst = 0.0f64;
    for step in 0..600 {
        let speed = if step < 300 { 400.0 } else { 400.0 + (step - 300) as f64 * 0.5 };
        newmark.step(&mut state, dt, [speed, 0.0]).unwrap();
        let mut residual = vec![0.0; n];
        let mut inertia = 0.0f64;
        for (i, r) in residual.iter_mut().enumerate() {
            for j in 0..n {
                let damping = model.damping[(i, j)] + modal[(i, j)] + speed * model.gyroscopic_lpr[(i, j)];
                *r += model.mass[(i, j)] * state.a[j]
                    + damping * state.v[j]
                    + model.stiffness[(i, j)] * state.q[j];
            }
            inertia = inertia.max((0..n).map(|j| model.mass[(i, j)] * state.a[j]).sum::<f64>().abs());
        }
        let forces = &newmark.forces().force;
        assert_eq!(forces.len(), newmark.nonlinear_dofs().len());
        for (&dof, f) in newmark.nonlinear_dofs().iter().zip(forces) {
            residual[dof] -= f;
        }
        let largest = residual.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        worst = worst.max(largest / inertia);
    }
    assert!(worst < 1e-9, "largest residual {worst:e} of the inertia forces");
}

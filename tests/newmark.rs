//! The Newmark-β integrator against independent references: energy conservation of undamped free
//! vibration, second-order convergence in Δt, the harmonic steady state of the linear system, the
//! torsion driven by the unbalance torque (docs/physics.md section 4), rub-driven torsion, exact replay from
//! a saved state, and the band solver against a dense LU.

mod common;

use common::{amplitude_at, follow_the_harmonic_solution, harmonic_response};
use faer::{Mat, c64};
use rubsim::config::{Coefficient, RotorConfig, RotorId};
use rubsim::model::{Dof, Model, SparseMatrix};
use rubsim::rpm_to_rad_s;
use rubsim::solve::banded::{BandLu, BandMatrix};
use rubsim::solve::modal::{ModalOptions, ModalProblem};
use rubsim::solve::newmark::{HELD_STEPS, Newmark, NewmarkSettings, Reduction, State};
use std::f64::consts::PI;

/// The default rotor with the seal far from the bore (10 mm clearance): a linear system.
fn without_contact() -> RotorConfig {
    let mut config = RotorConfig::default_rotor();
    config.rub[0].seal_radius_m = Some(0.020);
    config.rub[0].clearance_m = 0.010;
    config
}

fn without_damping(config: &mut RotorConfig) {
    config.damping.stiffness_proportional_s = 0.0;
    config.damping.mass_proportional_1_s = 0.0;
    for rotor in std::iter::once(&mut config.lpr).chain(config.hpr.as_mut()) {
        for bearing in &mut rotor.bearings {
            bearing.coefficients.damping_xx_n_s_m = Coefficient::Constant(0.0);
            bearing.coefficients.damping_yy_n_s_m = Coefficient::Constant(0.0);
        }
    }
}

fn without_unbalance(config: &mut RotorConfig) {
    for rotor in std::iter::once(&mut config.lpr).chain(config.hpr.as_mut()) {
        for disk in &mut rotor.disks {
            disk.unbalance_kg_m = 0.0;
        }
    }
}

fn quadratic(matrix: &SparseMatrix, x: &[f64]) -> f64 {
    let n = x.len();
    (0..n).map(|i| x[i] * (0..n).map(|j| matrix[(i, j)] * x[j]).sum::<f64>()).sum()
}

/// The first mode at standstill as a real free-DOF vector, scaled to `amplitude` m.
fn first_mode(model: &Model, amplitude: f64) -> Vec<f64> {
    let problem = ModalProblem::new(model, &ModalOptions::default()).unwrap();
    let mode = problem.modes(0.0).unwrap().modes.remove(0);
    (0..model.dof_count()).map(|i| amplitude * mode.shape[model.dofs.full(i)].re).collect()
}

fn speeds(config: &RotorConfig, lpr_rpm: f64) -> [f64; 2] {
    let w = rpm_to_rad_s(lpr_rpm);
    [w, config.speed_ratio() * w]
}

/// A state with given displacements and rates and the consistent acceleration.
fn state_from(newmark: &mut Newmark, q: Vec<f64>, v: Vec<f64>, speeds: [f64; 2]) -> State {
    let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
    state.q = q;
    state.v = v;
    newmark.initialize(&mut state).unwrap();
    state
}

#[test]
fn undamped_free_vibration_conserves_energy_with_gyroscopics() {
    let mut config = without_contact();
    without_damping(&mut config);
    without_unbalance(&mut config);
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let spin = speeds(&config, 6000.0);
    // Both rotors deflected in their first modes (the LPR's is the first of the coupled system, the
    // HPR's comes from its own), plus a twist, so that every kind of DOF moves.
    let mut q = first_mode(&model, 1e-4);
    for (i, x) in q.iter_mut().enumerate() {
        *x += 1e-6 * ((i as f64) * 0.37).sin();
    }
    let mut state = state_from(&mut newmark, q, vec![0.0; model.dof_count()], spin);
    let energy = |s: &State| 0.5 * quadratic(&model.mass, &s.v) + 0.5 * quadratic(&model.stiffness, &s.q);
    let initial = energy(&state);
    let mut worst: f64 = 0.0;
    for _ in 0..3000 {
        newmark.step(&mut state, 2e-5, spin).unwrap();
        worst = worst.max((energy(&state) / initial - 1.0).abs());
    }
    // The average-acceleration rule conserves ½q̇ᵀMq̇ + ½qᵀKq of an undamped linear system exactly,
    // gyroscopic terms included (they do no work); what is left is round-off and the Newton tolerance.
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
}

#[test]
fn newmark_is_second_order_in_the_time_step() {
    let mut config = without_contact();
    without_unbalance(&mut config);
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 5000.0);
    let end_time = 0.02;
    let run = |dt: f64| -> Vec<f64> {
        let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
        let mut state =
            state_from(&mut newmark, first_mode(&model, 1e-4), vec![0.0; model.dof_count()], spin);
        let steps = (end_time / dt).round() as usize;
        for _ in 0..steps {
            newmark.step(&mut state, dt, spin).unwrap();
        }
        state.q
    };
    let reference = run(1e-4 / 64.0);
    let error = |q: &[f64]| q.iter().zip(&reference).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    let errors: Vec<f64> = [1e-4, 5e-5, 2.5e-5].iter().map(|&dt| error(&run(dt))).collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 2.0).abs() < 0.1, "observed order {order:.3} (errors {errors:?})");
    }
}

#[test]
fn linear_steady_state_equals_the_harmonic_solution() {
    let mut config = without_contact();
    config.dynamics.unbalance_torque = false; // the linear system exactly
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 5000.0);
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    // Start on the harmonic solution: the time integration must stay on it. |λ| = 6/5: 5 LPR
    // revolutions are 6 HPR revolutions, the common period.
    for c in follow_the_harmonic_solution(&model, &mut newmark, spin, 20, 5) {
        if c.expected.norm() < 1e-9 {
            continue; // the other rotor's unbalance does not reach this disk (no rub)
        }
        c.assert_within(5e-3, "");
    }
}

/// θz DOFs of one rotor and the torsional submatrices over them.
fn torsion_block(model: &Model, rotor: RotorId) -> (Vec<usize>, [Mat<f64>; 3]) {
    let dofs: Vec<usize> = (0..model.dof_count())
        .filter(|&i| model.rotor_of_dof(i) == Some(rotor) && model.dofs.node_dof(i).1 == Dof::ThetaZ)
        .collect();
    let pick = |m: &SparseMatrix| Mat::from_fn(dofs.len(), dofs.len(), |i, j| m[(dofs[i], dofs[j])]);
    let blocks = [pick(&model.stiffness), pick(&model.mass), pick(&model.damping)];
    (dofs, blocks)
}

#[test]
fn unbalance_torque_drives_the_torsion_section_4_1_predicts() {
    // Anisotropic LPR bearings make the orbits elliptical, so the unbalance torque
    // T_z = m e (ẍ sin ψ − ÿ cos ψ) has a steady part and a 2Ω part. Predicted from the harmonic lateral
    // response and the torsional subsystem (K_θ + i2Ω C_θ − 4Ω² M_θ) Θ = T̂, compared with the full
    // time integration (μ irrelevant: no contact).
    let mut config = without_contact();
    for bearing in &mut config.lpr.bearings {
        let kxx = bearing.coefficients.stiffness_xx_n_m.constant().unwrap();
        bearing.coefficients.stiffness_yy_n_m = Coefficient::Constant(2.0 * kxx);
    }
    for bearing in &mut config.hpr.as_mut().unwrap().bearings {
        let kxx = bearing.coefficients.stiffness_xx_n_m.constant().unwrap();
        bearing.coefficients.stiffness_yy_n_m = Coefficient::Constant(1.5 * kxx);
    }
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 3300.0); // near the LPR's first critical: large orbits, large torque
    let [(w_l, x_l), (w_h, x_h)] = harmonic_response(&model, spin);
    let n = model.dof_count();

    // Predicted torsion of each rotor: steady part and 2Ω amplitude.
    let mut twist_static = vec![0.0; n];
    let mut twist_double = vec![c64::new(0.0, 0.0); n];
    for (rotor, omega, x) in [(RotorId::Lpr, w_l, &x_l), (RotorId::Hpr, w_h, &x_h)] {
        let (dofs, [k, m, c]) = torsion_block(&model, rotor);
        let samples = 512;
        let period = 2.0 * PI / omega.abs();
        let mut torque_dc = vec![0.0; dofs.len()];
        let mut torque_2w = vec![c64::new(0.0, 0.0); dofs.len()];
        for disk in model.disks.iter().filter(|d| d.rotor == rotor) {
            // A disk on the drive node (D2 on H1) has no twist: its torque goes into the drive.
            let Some(theta) = model.free_dof(disk.node, Dof::ThetaZ) else { continue };
            let row = dofs.iter().position(|&d| d == theta).unwrap();
            let (ax, ay) = (
                x[model.free_dof(disk.node, Dof::X).unwrap()],
                x[model.free_dof(disk.node, Dof::Y).unwrap()],
            );
            for k in 0..samples {
                let t = period * k as f64 / samples as f64;
                let e = c64::new((omega * t).cos(), (omega * t).sin());
                let (xdd, ydd) = ((ax * e).re * -omega * omega, (ay * e).re * -omega * omega);
                let psi = omega * t + disk.unbalance_phase_rad;
                let torque = disk.unbalance_kg_m * (xdd * psi.sin() - ydd * psi.cos());
                torque_dc[row] += torque / samples as f64;
                torque_2w[row] += c64::new((2.0 * omega * t).cos(), -(2.0 * omega * t).sin())
                    * (torque * 2.0 / samples as f64);
            }
        }
        use faer::linalg::solvers::Solve;
        let dc = k.partial_piv_lu().solve(&Mat::from_fn(dofs.len(), 1, |i, _| torque_dc[i]));
        let w2 = 2.0 * omega;
        let dynamic = Mat::<c64>::from_fn(dofs.len(), dofs.len(), |i, j| {
            c64::new(k[(i, j)] - w2 * w2 * m[(i, j)], w2 * c[(i, j)])
        });
        let ac = dynamic.partial_piv_lu().solve(&Mat::from_fn(dofs.len(), 1, |i, _| torque_2w[i]));
        for (i, &dof) in dofs.iter().enumerate() {
            twist_static[dof] = dc[(i, 0)];
            twist_double[dof] = ac[(i, 0)];
        }
    }

    // Start on the predicted steady state and integrate.
    let q0: Vec<f64> = (0..n).map(|i| (x_l[i] + x_h[i]).re + twist_static[i] + twist_double[i].re).collect();
    let v0: Vec<f64> = (0..n)
        .map(|i| {
            let twist_rate = (twist_double[i]
                * c64::new(0.0, 2.0 * if model.rotor_of_dof(i) == Some(RotorId::Lpr) { w_l } else { w_h }))
            .re;
            (x_l[i] * c64::new(0.0, w_l) + x_h[i] * c64::new(0.0, w_h)).re + twist_rate
        })
        .collect();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = state_from(&mut newmark, q0, v0, spin);
    let dt = 2.0 * PI / w_l / 512.0;
    let d4 = model.free_dof(model.disks.iter().find(|d| d.name == "D4").unwrap().node, Dof::ThetaZ).unwrap();
    let d3 = model.free_dof(model.disks.iter().find(|d| d.name == "D3").unwrap().node, Dof::ThetaZ).unwrap();
    let (mut lpr, mut hpr) = (Vec::new(), Vec::new());
    for step in 0..20 * 512 {
        newmark.step(&mut state, dt, spin).unwrap();
        if step >= 15 * 512 {
            lpr.push((state.time_s, state.q[d4]));
            hpr.push((state.time_s, state.q[d3]));
        }
    }
    for (name, samples, dof, omega) in [("LPR D4", &lpr, d4, w_l), ("HPR D3", &hpr, d3, w_h)] {
        let mean = samples.iter().map(|s| s.1).sum::<f64>() / samples.len() as f64;
        assert!(twist_static[dof].abs() > 1e-12, "{name}: a steady twist is predicted");
        assert!(
            (mean / twist_static[dof] - 1.0).abs() < 0.01,
            "{name}: mean twist {mean:e} vs predicted {:e}",
            twist_static[dof]
        );
        let measured = amplitude_at(samples, 2.0 * omega);
        let expected = twist_double[dof];
        assert!(expected.norm() > 1e-11, "{name}: a 2Ω twist is predicted");
        let relative = (measured - expected).norm() / expected.norm();
        assert!(relative < 0.02, "{name}: 2Ω twist {measured:e} vs predicted {expected:e}");
    }
}

/// RMS and mean of the LPR twist at D4 over the last half of a 0.6 s run from rest at 5600 rpm.
fn rub_torsion(friction: f64) -> (f64, f64, bool) {
    let mut config = RotorConfig::default_rotor();
    config.rub[0].friction_coefficient = friction;
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let spin = speeds(&config, 5600.0);
    let mut state = newmark.state_at_rest(0.0, spin).unwrap();
    let dt = 2.0 * PI / spin[0] / 512.0;
    let d4 = model.free_dof(model.disks.iter().find(|d| d.name == "D4").unwrap().node, Dof::ThetaZ).unwrap();
    let steps = (0.6 / dt) as usize;
    let (mut sum, mut sum_sq, mut count, mut touched) = (0.0, 0.0, 0, false);
    for step in 0..steps {
        newmark.step(&mut state, dt, spin).unwrap();
        touched |= newmark.forces().rubs[0].in_contact;
        if step > steps / 2 {
            sum += state.q[d4];
            sum_sq += state.q[d4].powi(2);
            count += 1;
        }
    }
    let mean = sum / count as f64;
    ((sum_sq / count as f64 - mean * mean).max(0.0).sqrt(), mean, touched)
}

#[test]
fn friction_of_the_rub_drives_torsional_vibration() {
    let (rms_dry, mean_dry, touched_dry) = rub_torsion(0.0);
    let (rms, mean, touched) = rub_torsion(0.1);
    assert!(touched && touched_dry, "the rotor rubs at 5600 rpm");
    // The friction torque brakes the LPR: the twist at D4 (beyond the rub node, the drive at L1)
    // is negative, and far larger than what the unbalance torque alone produces.
    assert!(mean < 0.0, "mean twist {mean:e}");
    assert!(mean.abs() > 100.0 * mean_dry.abs(), "mean twist {mean:e} vs {mean_dry:e} without friction");
    assert!(rms > 10.0 * rms_dry, "torsional vibration {rms:e} rad RMS vs {rms_dry:e} without friction");
}

#[test]
fn a_saved_state_replays_bit_for_bit() {
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, speeds(&config, 5000.0)).unwrap();
    let dt = 1e-5;
    // A run-up, so that the factorisation changes along the way.
    let ramp = |k: usize| speeds(&config, 5000.0 + 2.0 * k as f64);
    for k in 0..500 {
        newmark.step(&mut state, dt, ramp(k)).unwrap();
    }
    let saved = state.clone();
    let mut first = Vec::new();
    for k in 500..1500 {
        newmark.step(&mut state, dt, ramp(k)).unwrap();
        first.push(state.q.clone());
    }
    // A fresh integrator (no cached factorisation) continues from the saved state identically.
    let mut other = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut replay = saved.clone();
    for (i, k) in (500..1500).enumerate() {
        other.step(&mut replay, dt, ramp(k)).unwrap();
        assert_eq!(replay.q, first[i], "step {k}");
    }
    assert_eq!(replay, state);
}

#[test]
fn bad_steps_fail_and_leave_the_state_unchanged() {
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let spin = speeds(&config, 5000.0);
    let mut state = newmark.state_at_rest(0.0, spin).unwrap();
    newmark.step(&mut state, 1e-5, spin).unwrap();
    let before = state.clone();
    for (dt, s) in [
        (-1e-5, spin),
        (0.0, spin),
        (f64::NAN, spin),
        (1e-5, [f64::NAN, spin[1]]),
        (1e-5, [spin[0], f64::INFINITY]),
    ] {
        let error = newmark.step(&mut state, dt, s).unwrap_err();
        assert!(error.to_string().contains("invalid step"), "{error}");
        assert_eq!(state, before);
    }
    // A state gone non-finite (as after a divergence) is reported, not stepped on.
    for bad in [f64::NAN, f64::INFINITY] {
        let mut broken = before.clone();
        broken.v[7] = bad;
        let kept = broken.clone();
        let error = newmark.step(&mut broken, 1e-5, spin).unwrap_err();
        assert!(error.to_string().contains("non-finite"), "{error}");
        assert_eq!(format!("{broken:?}"), format!("{kept:?}"), "the state is left as it was");
    }
}

#[test]
fn run_up_integrates_the_rotor_angle_exactly() {
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, [0.0, 0.0]).unwrap();
    // Ω_L = α t from rest: Θ_L = α t²/2, exactly with the trapezoid rule for a linear speed.
    let alpha = 200.0; // rad/s²
    let dt = 2e-5;
    for k in 1..=5000 {
        let t = k as f64 * dt;
        newmark.step(&mut state, dt, [alpha * t, config.speed_ratio() * alpha * t]).unwrap();
    }
    let t: f64 = 5000.0 * dt;
    assert!((state.rotors.angle_rad[0] - alpha * t * t / 2.0).abs() < 1e-9);
    assert!((state.rotors.angle_rad[1] - config.speed_ratio() * alpha * t * t / 2.0).abs() < 1e-9);
    assert!((state.rotors.acceleration_rad_s2[0] - alpha).abs() < 1e-6);
}

#[test]
fn band_lu_matches_a_dense_solve() {
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let (dt, w) = (1e-5, 600.0);
    let dense = Mat::from_fn(model.dof_count(), model.dof_count(), |i, j| {
        model.mass[(i, j)]
            + 0.25 * dt * dt * model.stiffness[(i, j)]
            + 0.5
                * dt
                * (model.damping[(i, j)] + w * model.gyroscopic_lpr[(i, j)]
                    - 1.2 * w * model.gyroscopic_hpr[(i, j)])
    });
    let (lower, upper) = BandMatrix::bandwidths(&dense);
    // Neighbouring nodes only: x of one node couples θy of the next at most, 8 DOFs away.
    assert_eq!((lower, upper), (8, 8));
    let mut lu = BandLu::factor(BandMatrix::from_dense(&dense, lower, upper)).unwrap();
    // It falls apart into independent blocks: bending and torsion of each rotor (the two lateral
    // planes are joined by the gyroscopic terms at speed). 84 + 20 free DOFs on the LPR (bearings and
    // the drive hold 4 + 1), 36 + 8 on the HPR.
    assert_eq!(lu.block_sizes(), vec![84, 36, 20, 8]);
    let rhs: Vec<f64> = (0..model.dof_count()).map(|i| (i as f64 * 0.1).cos()).collect();
    assert_solves_as_dense(&mut lu, &dense, &rhs, 1e-12, "the default rotor's J");
}

/// The band LU's solve of `rhs` against faer's dense LU of `dense`, entry by entry within `tolerance`
/// of the largest entry of the solution.
fn assert_solves_as_dense(lu: &mut BandLu, dense: &Mat<f64>, rhs: &[f64], tolerance: f64, what: &str) {
    use faer::linalg::solvers::Solve;
    let mut x = rhs.to_vec();
    lu.solve_in_place(&mut x);
    let reference = dense.partial_piv_lu().solve(&Mat::from_fn(rhs.len(), 1, |i, _| rhs[i]));
    assert_eq!(x.len(), reference.nrows());
    let scale = (0..rhs.len()).map(|i| reference[(i, 0)].abs()).fold(0.0, f64::max);
    for (i, xi) in x.iter().enumerate() {
        assert!((xi - reference[(i, 0)]).abs() < tolerance * scale, "{what}: entry {i}");
    }
}

#[test]
fn a_speed_jump_leaves_the_equation_of_motion_satisfied() {
    // change_speeds with q and q̇ ≠ 0 (in rub at 5600 rpm): the new acceleration satisfies
    // M a + (C + Ω_L G_L + Ω_H G_H) q̇ + K q = E F at the new speeds, checked with the model's own
    // matrices; the old acceleration does not.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, speeds(&config, 5600.0)).unwrap();
    for _ in 0..3000 {
        newmark.step(&mut state, 1e-5, speeds(&config, 5600.0)).unwrap();
    }
    let n = model.dof_count();
    let dofs = newmark.nonlinear_dofs().to_vec();
    let residual = |state: &State, a: &[f64], forces: &[f64]| -> (f64, f64) {
        let [w_l, w_h] = state.rotors.speed_rad_s;
        let mut r = vec![0.0; n];
        let mut scale = 0.0f64;
        for (i, ri) in r.iter_mut().enumerate() {
            assert!(a.len() == n && state.v.len() == n && state.q.len() == n);
            for (j, ((a_j, v_j), q_j)) in a.iter().zip(&state.v).zip(&state.q).enumerate() {
                let c_t = model.damping[(i, j)]
                    + w_l * model.gyroscopic_lpr[(i, j)]
                    + w_h * model.gyroscopic_hpr[(i, j)];
                let terms = [model.mass[(i, j)] * a_j, c_t * v_j, model.stiffness[(i, j)] * q_j];
                *ri += terms.iter().sum::<f64>();
                scale = terms.iter().fold(scale, |m, t| m.max(t.abs()));
            }
        }
        assert_eq!(dofs.len(), forces.len());
        for (&dof, f) in dofs.iter().zip(forces) {
            r[dof] -= f;
        }
        (r.iter().fold(0.0, |m: f64, x| m.max(x.abs())), scale)
    };
    assert!(state.v.iter().any(|v| v.abs() > 1e-3), "q̇ ≠ 0");
    let forces = newmark.forces().force.clone();
    let (before, scale) = residual(&state, &state.a, &forces);
    assert!(before < 1e-8 * scale, "consistent before the jump: {before:e} of {scale:e}");
    let old_acceleration = state.a.clone();
    newmark.change_speeds(&mut state, speeds(&config, 6000.0)).unwrap();
    let forces = newmark.forces().force.clone();
    let (after, scale) = residual(&state, &state.a, &forces);
    let (stale, _) = residual(&state, &old_acceleration, &forces);
    assert!(after < 1e-8 * scale, "consistent after the jump: {after:e} of {scale:e}");
    assert!(stale > 1e3 * after.max(1e-12 * scale), "the jump matters: {stale:e} against {after:e}");
}

#[test]
fn band_lu_matches_a_dense_solve_at_every_half_bandwidth() {
    // Full bands of half bandwidth 1 to 18 (the topology rotors' blocks have 10 to 15), on a size
    // just past and well past the windowed sweeps' threshold of 2H rows, against faer's dense LU.
    for half in 1..=18usize {
        for n in [2 * half + 1, 5 * half + 7] {
            // Diagonally dominant, non-symmetric, with no zero inside the band.
            let dense = Mat::from_fn(n, n, |i, j| {
                let d = i.abs_diff(j);
                if d > half {
                    0.0
                } else if d == 0 {
                    4.0 * half as f64 + (i as f64 * 0.37).sin()
                } else {
                    ((i * 31 + j * 17) as f64 * 0.11).cos() / d as f64
                }
            });
            assert_eq!(BandMatrix::bandwidths(&dense), (half, half));
            let band = BandMatrix::from_dense(&dense, half, half);
            let mut column = vec![f64::NAN; n];
            for j in 0..n {
                band.column_into(j, &mut column);
                assert!((0..n).all(|i| column[i] == dense[(i, j)]), "H = {half}, n = {n}, column {j}");
            }
            let mut lu = BandLu::factor(band).unwrap();
            assert_eq!(lu.block_sizes(), vec![n], "one block");
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.1).cos() + 0.5).collect();
            assert_solves_as_dense(&mut lu, &dense, &rhs, 1e-13, &format!("H = {half}, n = {n}"));
        }
    }
}

#[test]
fn condensed_newton_agrees_with_the_full_residual_reference() {
    // Through a rubbing transient at 5600 rpm, with friction, hysteresis off: both paths converge to
    // the same steps within the Newton tolerance.
    let mut config = RotorConfig::default_rotor();
    config.integrator.newton_tolerance = 1e-11;
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 5600.0);
    let dt = 2.0 * PI / spin[0] / 512.0;
    let mut fast = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut reference = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    reference.use_reference_path(true);
    let mut a = fast.state_at_rest(0.0, spin).unwrap();
    let mut b = reference.state_at_rest(0.0, spin).unwrap();
    let mut contact_steps = 0;
    let mut worst: f64 = 0.0;
    // 0.1 s: contact begins after 2 ms; longer, the rubbing motion's sensitivity to initial
    // conditions would amplify the round-off difference between the two paths.
    for _ in 0..8_000 {
        fast.step(&mut a, dt, spin).unwrap();
        reference.step(&mut b, dt, spin).unwrap();
        contact_steps += usize::from(fast.forces().rubs[0].in_contact);
        let scale = a.q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let difference = a.q.iter().zip(&b.q).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        worst = worst.max(difference / scale);
    }
    assert!(contact_steps > 1000, "the run must rub ({contact_steps} steps in contact)");
    // Measured: 3e-13.
    assert!(worst < 1e-10, "largest relative difference {worst:e}");
}

#[test]
fn a_run_up_on_the_condensed_path_agrees_with_the_full_residual_reference() {
    // The speeds change at every step (5400 → 5800 rpm in 0.1 s, rubbing), so the iteration matrix
    // is built at a reference speed and the condensed path carries the gyroscopic terms of the
    // offset in the step's equation; the reference path iterates on the full residual at the exact
    // speeds. Both converge to the same steps within the Newton tolerance, on the full model and on
    // the reduced one.
    let mut config = RotorConfig::default_rotor();
    config.integrator.newton_tolerance = 1e-11;
    let model = Model::new(&config).unwrap();
    for reduction in [Reduction::Full, Reduction::CraigBampton { cutoff_hz: 2000.0 }] {
        let settings = NewmarkSettings { reduction, ..NewmarkSettings::from(&config.integrator) };
        let mut fast = Newmark::new(&model, settings).unwrap();
        let mut reference = Newmark::new(&model, settings).unwrap();
        reference.use_reference_path(true);
        let start = speeds(&config, 5400.0);
        let mut a = fast.state_at_rest(0.0, start).unwrap();
        let mut b = reference.state_at_rest(0.0, start).unwrap();
        let (steps, dt) = (8_000, 1.25e-5);
        let (mut contact_steps, mut worst, mut refactored) = (0, 0.0f64, 0);
        for k in 1..=steps {
            let spin = speeds(&config, 5400.0 + 400.0 * k as f64 / steps as f64);
            refactored += usize::from(fast.step(&mut a, dt, spin).unwrap().refactored);
            reference.step(&mut b, dt, spin).unwrap();
            contact_steps += usize::from(fast.forces().rubs[0].in_contact);
            // The accelerations, on which the Newton tolerance is set (a displacement differs by
            // βΔt² times as much).
            let scale = a.a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let difference = a.a.iter().zip(&b.a).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            worst = worst.max(difference / scale);
        }
        assert!(contact_steps > 1000, "{reduction:?}: the run must rub ({contact_steps} steps in contact)");
        // 7 % of speed at 0.3 % a reference: about 24 matrices, not one a step.
        assert!(refactored < 40, "{reduction:?}: {refactored} factorisations");
        assert!(worst < 1e-10, "{reduction:?}: largest relative difference {worst:e}");
    }
}

#[test]
fn a_held_speed_and_a_new_step_length_take_the_iteration_matrix_back_to_the_speed() {
    // A small change of speed (within the reference drift) held afterwards, as an FMU's input is:
    // after HELD_STEPS steps the iteration matrix is built at the held speed, once, and the steps are
    // back on the constant-speed path. A step of another length, which needs a new matrix anyway,
    // builds it at its own speeds. The motion stays the full-residual reference's.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let settings = NewmarkSettings::from(&config.integrator);
    let (mut fast, mut reference) =
        (Newmark::new(&model, settings).unwrap(), Newmark::new(&model, settings).unwrap());
    reference.use_reference_path(true);
    let before = speeds(&config, 5600.0);
    let (mut a, mut b) =
        (fast.state_at_rest(0.0, before).unwrap(), reference.state_at_rest(0.0, before).unwrap());
    let dt = 1e-5;
    for _ in 0..200 {
        fast.step(&mut a, dt, before).unwrap();
        reference.step(&mut b, dt, before).unwrap();
    }
    let held = speeds(&config, 5605.0);
    fast.change_speeds(&mut a, held).unwrap();
    reference.change_speeds(&mut b, held).unwrap();
    let factorizations = fast.factorizations();
    let mut moved_at = None;
    for k in 1..=2 * HELD_STEPS {
        fast.step(&mut a, dt, held).unwrap();
        reference.step(&mut b, dt, held).unwrap();
        if moved_at.is_none() && a.reference_speeds_rad_s == held {
            moved_at = Some(k);
        }
    }
    assert_eq!(moved_at, Some(HELD_STEPS + 1), "the reference follows after HELD_STEPS held steps");
    assert_eq!(fast.factorizations(), factorizations + 1, "one factorisation at the held speed");
    let scale = a.a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let difference = a.a.iter().zip(&b.a).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(difference < 1e-8 * scale, "{difference:e} of {scale:e}");

    // Another step length: its matrix at its own (here unchanged) speeds, and held speeds count anew
    // only from a jump.
    let slower = speeds(&config, 5608.0);
    fast.change_speeds(&mut a, slower).unwrap();
    assert_eq!(a.steps_at_constant_speed, 0);
    fast.step(&mut a, dt / 2.0, slower).unwrap();
    assert_eq!(a.reference_speeds_rad_s, slower);
}

#[test]
fn a_saved_state_replays_bit_for_bit_at_constant_speed_in_contact() {
    // The condensed path (constant speed) starts Newton from the forces stored in the state, so a
    // fresh integrator continues a saved rubbing state identically.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 5600.0);
    let dt = 2.0 * PI / spin[0] / 512.0;
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, spin).unwrap();
    for _ in 0..3000 {
        newmark.step(&mut state, dt, spin).unwrap();
    }
    // Save where the state carries a Newton matrix into the next step (the replay must rebuild it).
    for _ in 0..1000 {
        if !state.newton_jacobian.is_empty() {
            break;
        }
        newmark.step(&mut state, dt, spin).unwrap();
    }
    assert!(!state.newton_jacobian.is_empty(), "no step carried its Newton matrix");
    let saved = state.clone();
    let mut contact_steps = 0;
    for _ in 0..2000 {
        newmark.step(&mut state, dt, spin).unwrap();
        contact_steps += usize::from(newmark.forces().rubs[0].in_contact);
    }
    assert!(contact_steps > 100, "the replayed stretch rubs ({contact_steps} steps in contact)");
    let mut other = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut replay = saved;
    for _ in 0..2000 {
        other.step(&mut replay, dt, spin).unwrap();
    }
    assert_eq!(replay, state);
}

#[test]
fn the_small_lu_inverse_is_the_inverse_under_pivoting() {
    // The condensed Newton carries (I − D Z_S)⁻¹ built by SmallLu::inverse_into. Matrices whose small
    // diagonal forces row exchanges in cycles (not single swaps, which are their own inverse), of the
    // Newton matrix's size and beyond the 64 of an earlier fixed-size version: A X = I.
    use rubsim::solve::small::SmallLu;
    for n in [18usize, 70] {
        let entry = |i: usize, j: usize| {
            let x = ((i * 31 + j * 17 + 7) % 101) as f64 / 101.0 - 0.5;
            if i == j { 1e-3 * x } else { x }
        };
        let mut lu = SmallLu::new(n);
        for (k, a) in lu.matrix_mut().iter_mut().enumerate() {
            *a = entry(k / n, k % n);
        }
        lu.factor().unwrap();
        let mut inverse = vec![0.0; n * n];
        lu.inverse_into(&mut inverse);
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let product: f64 = (0..n).map(|k| entry(i, k) * inverse[k * n + j]).sum();
                worst = worst.max((product - if i == j { 1.0 } else { 0.0 }).abs());
            }
        }
        assert!(worst < 1e-10, "n = {n}: |A X − I| = {worst:e}");
        // And each column is what a solve gives.
        let mut column: Vec<f64> = (0..n).map(|i| if i == 3 { 1.0 } else { 0.0 }).collect();
        lu.solve_in_place(&mut column);
        for (i, x) in column.iter().enumerate() {
            assert!((x - inverse[i * n + 3]).abs() < 1e-12 * x.abs().max(1.0), "n = {n}, row {i}");
        }
    }
}

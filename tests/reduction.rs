//! The Craig–Bampton reduced-order model against the full finite-element model: an exact change of
//! basis when every mode is kept, Rayleigh–Ritz bounds on the natural frequencies, the harmonic
//! unbalance response, and the rubbing time response.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side, c64};
use rubsim::config::{ReductionMethod, RotorConfig, RotorId};
use rubsim::model::{Dof, Model, SparseMatrix};
use rubsim::rpm_to_rad_s;
use rubsim::solve::newmark::{Newmark, NewmarkSettings, Reduction};
use rubsim::solve::reduction::CraigBampton;
use std::f64::consts::PI;

fn speeds(config: &RotorConfig, lpr_rpm: f64) -> [f64; 2] {
    let w = rpm_to_rad_s(lpr_rpm);
    [w, config.speed_ratio() * w]
}

fn settings(config: &RotorConfig, reduction: Reduction) -> NewmarkSettings {
    NewmarkSettings { reduction, ..NewmarkSettings::from(&config.integrator) }
}

/// Undamped, non-rotating natural frequencies (Hz, ascending) of K x = ω² M x.
fn natural_frequencies_hz(mass: &Mat<f64>, stiffness: &Mat<f64>) -> Vec<f64> {
    let n = mass.nrows();
    let l = mass.llt(Side::Lower).unwrap().L().to_owned();
    let l_inverse = l.as_ref().partial_piv_lu().solve(Mat::<f64>::identity(n, n));
    let a = &l_inverse * stiffness * l_inverse.transpose();
    let symmetric = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let mut hz: Vec<f64> = symmetric
        .self_adjoint_eigenvalues(Side::Lower)
        .unwrap()
        .iter()
        .map(|w2| w2.max(0.0).sqrt() / (2.0 * PI))
        .collect();
    hz.sort_by(f64::total_cmp);
    hz
}

#[test]
fn keeping_every_mode_is_an_exact_change_of_basis() {
    // With all fixed-interface modes T is square and invertible: the same equations in other
    // coordinates. Through a rubbing transient every free DOF, read back through T, must follow the
    // full model to round-off.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 5600.0);
    let dt = 2.0 * PI / spin[0] / 512.0;
    let mut full = Newmark::new(&model, settings(&config, Reduction::Full)).unwrap();
    let every_mode = Reduction::CraigBampton { cutoff_hz: f64::INFINITY };
    let mut reduced = Newmark::new(&model, settings(&config, every_mode)).unwrap();
    assert_eq!(reduced.coordinate_count(), model.dof_count());
    let mut a = full.state_at_rest(0.0, spin).unwrap();
    let mut b = reduced.state_at_rest(0.0, spin).unwrap();
    let (mut worst, mut contact_steps) = (0.0f64, 0);
    for step in 0..4000 {
        full.step(&mut a, dt, spin).unwrap();
        reduced.step(&mut b, dt, spin).unwrap();
        contact_steps += usize::from(full.forces().rubs[0].in_contact);
        if step % 10 == 0 {
            let scale = a.q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (i, qi) in a.q.iter().enumerate() {
                worst = worst.max((reduced.coordinates().value(&b.q, i) - qi).abs() / scale);
            }
        }
    }
    assert!(contact_steps > 500, "the run must rub ({contact_steps} steps in contact)");
    assert!(worst < 1e-8, "largest relative difference {worst:e}");
}

#[test]
fn natural_frequencies_converge_from_above_as_modes_are_added() {
    // A Craig–Bampton basis is a Rayleigh–Ritz subspace: every reduced frequency lies above the full
    // model's, and the error falls as the cutoff rises.
    let model = Model::new(&RotorConfig::default_rotor()).unwrap();
    let full = natural_frequencies_hz(&model.mass.to_dense(), &model.stiffness.to_dense());
    let boundary = CraigBampton::physical_dofs(&model);
    let mut previous_error = f64::INFINITY;
    for cutoff_hz in [500.0, 1000.0, 2000.0, 4000.0] {
        let cb = CraigBampton::new(&model, &boundary, cutoff_hz).unwrap();
        let reduced = natural_frequencies_hz(&cb.project(&model.mass), &cb.project(&model.stiffness));
        // The modes up to 600 Hz: the first 16, to the third LPR bending pair.
        let mut error = 0.0f64;
        for (r, f) in reduced.iter().zip(&full).take(16) {
            assert!(*r >= f * (1.0 - 1e-9), "cutoff {cutoff_hz} Hz: {r} Hz below the full model's {f} Hz");
            error = error.max((r - f) / f);
        }
        assert!(error <= previous_error, "cutoff {cutoff_hz} Hz: error {error:e} grew");
        previous_error = error;
        if cutoff_hz == 2000.0 {
            // Measured: 3.3e-4 (the HPR's second bending pair, 183 Hz).
            assert!(error < 5e-4, "at the default cutoff the frequencies to 600 Hz are within {error:e}");
        }
    }
}

/// Complex amplitudes of the linear steady unbalance response of one rotor, (K − Ω²M + iΩC_t) X = F,
/// in the coordinates of `basis` (the identity for the full model), read back on the free DOFs.
fn harmonic_response(model: &Model, basis: &Mat<f64>, spin: [f64; 2], rotor: RotorId) -> Vec<c64> {
    let omega = spin[rotor.index()];
    let project = |m: &SparseMatrix| basis.transpose() * m.to_dense() * basis;
    let (mass, stiffness) = (project(&model.mass), project(&model.stiffness));
    let damping = project(&model.damping)
        + spin[0] * project(&model.gyroscopic_lpr)
        + spin[1] * project(&model.gyroscopic_hpr);
    let r = basis.ncols();
    let dynamic = Mat::<c64>::from_fn(r, r, |i, j| {
        c64::new(stiffness[(i, j)] - omega * omega * mass[(i, j)], omega * damping[(i, j)])
    });
    let n = model.dof_count();
    let mut force = vec![c64::new(0.0, 0.0); n];
    for disk in model.disks.iter().filter(|d| d.rotor == rotor) {
        let amplitude = disk.unbalance_kg_m * omega * omega;
        let phase = c64::new(disk.unbalance_phase_rad.cos(), disk.unbalance_phase_rad.sin());
        force[model.free_dof(disk.node, Dof::X).unwrap()] += phase * amplitude;
        force[model.free_dof(disk.node, Dof::Y).unwrap()] += phase * c64::new(0.0, -amplitude);
    }
    let generalised = Mat::<c64>::from_fn(r, 1, |j, _| (0..n).map(|i| force[i] * basis[(i, j)]).sum());
    let x = dynamic.partial_piv_lu().solve(&generalised);
    (0..n).map(|i| (0..r).map(|j| x[(j, 0)] * basis[(i, j)]).sum()).collect()
}

#[test]
fn harmonic_unbalance_response_matches_the_full_model_through_the_critical_speeds() {
    // The 1× response of the linear system from 2000 to 10000 rpm, through the critical speeds of both
    // rotors (3374, 5557, 7686, 9183 rpm), at every disk and rub node: the reduced model's amplitude
    // against the full model's, relative to the largest amplitude at that speed.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let n = model.dof_count();
    let identity = Mat::<f64>::identity(n, n);
    let cb = CraigBampton::new(
        &model,
        &CraigBampton::physical_dofs(&model),
        config.integrator.reduction_cutoff_hz,
    )
    .unwrap();
    let watched: Vec<usize> = CraigBampton::physical_dofs(&model);
    let mut worst = 0.0f64;
    for rpm in (0..=80).map(|k| 2000.0 + 100.0 * k as f64) {
        let spin = speeds(&config, rpm);
        for rotor in [RotorId::Lpr, RotorId::Hpr] {
            let full = harmonic_response(&model, &identity, spin, rotor);
            let reduced = harmonic_response(&model, cb.basis(), spin, rotor);
            let scale = watched.iter().fold(0.0f64, |m, &i| m.max(full[i].norm()));
            for &i in &watched {
                worst = worst.max((reduced[i] - full[i]).norm() / scale);
            }
        }
    }
    // Measured: 6.1e-4 (the resonances sit slightly higher in the reduced model).
    assert!(worst < 2e-3, "largest relative amplitude error {worst:e}");
}

#[test]
fn the_reduced_model_rubs_like_the_full_one() {
    // Continuous rub at 5600 rpm from rest. The first contacts (to 0.05 s) follow the full model's
    // trajectory; later the rubbing whirl's sensitivity to initial conditions parts the trajectories,
    // so the steady window is compared by its statistics.
    let mut config = RotorConfig::default_rotor();
    config.integrator.reduction = ReductionMethod::CraigBampton;
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 5600.0);
    let dt = 2.0 * PI / spin[0] / 512.0;
    let d4 = model.disks.iter().find(|d| d.name == "D4").unwrap().node;
    let (x, y) = (model.free_dof(d4, Dof::X).unwrap(), model.free_dof(d4, Dof::Y).unwrap());
    struct Run {
        early: Vec<[f64; 2]>,
        contact: f64,
        r_max: f64,
        mean_force: f64,
    }
    let run = |reduction| {
        let mut newmark = Newmark::new(&model, settings(&config, reduction)).unwrap();
        let mut state = newmark.state_at_rest(0.0, spin).unwrap();
        let mut out = Run { early: Vec::new(), contact: 0.0, r_max: 0.0, mean_force: 0.0 };
        let (window_start, end) = (0.2, 0.5);
        let mut window_steps = 0.0;
        while state.time_s < end {
            newmark.step(&mut state, dt, spin).unwrap();
            let coordinates = newmark.coordinates();
            if state.time_s <= 0.05 {
                out.early.push([coordinates.value(&state.q, x), coordinates.value(&state.q, y)]);
            } else if state.time_s >= window_start {
                let rub = &newmark.forces().rubs[0];
                window_steps += 1.0;
                out.contact += f64::from(u8::from(rub.in_contact));
                out.r_max = out.r_max.max(rub.radial_displacement_m);
                out.mean_force += rub.normal_force_n;
            }
        }
        out.contact /= window_steps;
        out.mean_force /= window_steps;
        out
    };
    let full = run(Reduction::Full);
    let reduced = run(NewmarkSettings::from(&config.integrator).reduction);
    let size = full.early.iter().fold(0.0f64, |m, p| m.max(p[0].hypot(p[1])));
    let deviation = full
        .early
        .iter()
        .zip(&reduced.early)
        .fold(0.0f64, |m, (a, b)| m.max((a[0] - b[0]).hypot(a[1] - b[1])));
    assert!(full.contact > 0.5, "the window must rub most of the time, contact {:.3}", full.contact);
    // Measured: 0.07 % of the orbit; contact 84.7 % against 84.8 % of the steps, r_max within 0.006 %,
    // mean force within 0.03 %.
    assert!(deviation < 5e-3 * size, "early orbit deviation {deviation:e} m of {size:e} m");
    assert!(
        (reduced.r_max - full.r_max).abs() < 2e-3 * full.r_max,
        "r_max {} vs {}",
        reduced.r_max,
        full.r_max
    );
    let force_error = (reduced.mean_force - full.mean_force).abs() / full.mean_force;
    assert!(force_error < 0.02, "mean force {} vs {} N", reduced.mean_force, full.mean_force);
    assert!((reduced.contact - full.contact).abs() < 0.02, "contact {} vs {}", reduced.contact, full.contact);
}

#[test]
fn a_bad_cutoff_is_refused() {
    let model = Model::new(&RotorConfig::default_rotor()).unwrap();
    for cutoff_hz in [0.0, -1.0, f64::NAN] {
        let error = CraigBampton::new(&model, &CraigBampton::physical_dofs(&model), cutoff_hz).unwrap_err();
        assert!(error.to_string().contains("cutoff"), "{error}");
    }
    let bad = RotorConfig::default_rotor().with_overrides(&["integrator.reduction_cutoff_hz=0"]).unwrap_err();
    assert!(bad.to_string().contains("integrator.reduction_cutoff_hz"), "{bad}");
    let chosen =
        RotorConfig::default_rotor().with_overrides(&["integrator.reduction=craig_bampton"]).unwrap();
    assert_eq!(chosen.integrator.reduction, ReductionMethod::CraigBampton);
    let unknown = RotorConfig::default_rotor().with_overrides(&["integrator.reduction=modal"]).unwrap_err();
    assert!(unknown.to_string().contains("reduction"), "{unknown}");
}

#[test]
fn the_band_lu_solves_the_reduced_iteration_matrix_through_its_dense_blocks() {
    // The reduced matrices are block diagonal with dense blocks (each rotor's bending and torsion),
    // which the band LU solves through their inverses: against a dense LU of the whole.
    use rubsim::solve::banded::{BandLu, BandMatrix};
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let cb = CraigBampton::new(&model, &CraigBampton::physical_dofs(&model), 2000.0).unwrap();
    let spin = speeds(&config, 5600.0);
    let (dt, gamma, beta) = (1e-5, 0.5, 0.25);
    let damping = cb.project(&model.damping)
        + spin[0] * cb.project(&model.gyroscopic_lpr)
        + spin[1] * cb.project(&model.gyroscopic_hpr);
    let j =
        cb.project(&model.mass) + (gamma * dt) * damping + (beta * dt * dt) * cb.project(&model.stiffness);
    let (lower, upper) = BandMatrix::bandwidths(&j);
    let mut lu = BandLu::factor(BandMatrix::from_dense(&j, lower, upper)).unwrap();
    // LPR bending (6 physical + 12 modes), HPR bending (6 + 4), LPR torsion (3), HPR torsion (2).
    assert_eq!(lu.block_sizes(), vec![18, 10, 3, 2]);
    let r = j.nrows();
    let rhs: Vec<f64> = (0..r).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut x = rhs.clone();
    lu.solve_in_place(&mut x);
    let reference = j.partial_piv_lu().solve(Mat::from_fn(r, 1, |i, _| rhs[i]));
    let scale = (0..r).map(|i| reference[(i, 0)].abs()).fold(0.0, f64::max);
    for (i, xi) in x.iter().enumerate() {
        assert!(
            (xi - reference[(i, 0)]).abs() < 1e-12 * scale,
            "entry {i}: {xi} against {}",
            reference[(i, 0)]
        );
    }
}

#[test]
fn a_state_of_the_other_model_is_refused() {
    // The full model's state vectors have 148 entries, the reduced model's 33: stepping one with the
    // other's integrator is an error that names the mismatch, and the state is left as it was.
    let config = RotorConfig::default_rotor();
    let model = Model::new(&config).unwrap();
    let spin = speeds(&config, 5600.0);
    let mut full = Newmark::new(&model, settings(&config, Reduction::Full)).unwrap();
    let reduced_settings = settings(&config, Reduction::CraigBampton { cutoff_hz: 2000.0 });
    let mut reduced = Newmark::new(&model, reduced_settings).unwrap();
    let mut state = full.state_at_rest(0.0, spin).unwrap();
    for _ in 0..200 {
        full.step(&mut state, 1e-5, spin).unwrap();
    }
    let kept = state.clone();
    let error = reduced.step(&mut state, 1e-5, spin).unwrap_err();
    assert!(error.to_string().contains("does not fit this model"), "{error}");
    assert_eq!(state, kept);
    // A carried Newton matrix of the wrong size is refused too, not indexed.
    let mut broken = kept.clone();
    broken.newton_jacobian = vec![0.0; 5];
    assert!(full.check_state(&broken).is_err());
    assert!(full.check_state(&kept).is_ok());
}

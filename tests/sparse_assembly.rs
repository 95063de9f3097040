//! The sparse global matrices: bit for bit the dense assembly they replace, linear in the mesh, and
//! the dense analyses refusing a model too large for them before they allocate anything.

use faer::Mat;
use nalgebra::SMatrix;
use rubsim::config::{DriveKind, RotorConfig, RotorId};

use rubsim::model::dofs::DOF_PER_NODE;
use rubsim::model::{Dof, Model, SparseMatrix, beam_element};
use rubsim::solve::banded::BandMatrix;
use rubsim::solve::modal::{EigenMethod, MODAL_MAX_DOFS, ModalError, ModalOptions, ModalProblem};
use rubsim::solve::newmark::{Newmark, NewmarkSettings, Reduction, SetupError};
use rubsim::solve::reduction::{CraigBampton, REDUCTION_MAX_DOFS, ReductionError};

/// The model's five matrices, dense, as the reference assembly below builds them.
struct DenseModel {
    mass: Mat<f64>,
    stiffness: Mat<f64>,
    damping: Mat<f64>,
    gyroscopic: [Mat<f64>; 2],
}

/// `target[(i, j)] += block` over the consecutive DOFs of `nodes` (full numbering).
fn scatter<const N: usize>(target: &mut Mat<f64>, nodes: &[usize], block: &SMatrix<f64, N, N>) {
    let index = |local: usize| nodes[local / DOF_PER_NODE] * DOF_PER_NODE + local % DOF_PER_NODE;
    for r in 0..N {
        for c in 0..N {
            target[(index(r), index(c))] += block[(r, c)];
        }
    }
}

/// The reference: every element matrix scattered into dense matrices over all DOFs in the order the
/// assembly visits them (rotor by rotor: beam elements, disks, bearings, drive), Rayleigh damping
/// added densely, then the free-DOF submatrix taken.
fn dense_assembly(config: &RotorConfig, model: &Model) -> DenseModel {
    let full = model.dofs.full_count();
    let zeros = || Mat::<f64>::zeros(full, full);
    let (mut mass, mut support_stiffness, mut shaft_stiffness, mut support_damping) =
        (zeros(), zeros(), zeros(), zeros());
    let mut gyroscopic = [zeros(), zeros()];
    for info in &model.rotors {
        let shaft = config.shaft(info.id).unwrap();
        let gyro = &mut gyroscopic[info.id.index()];
        for element in shaft.mesh_elements() {
            let beam = beam_element(config, element.length_m, element.section);
            let pair = [info.nodes[element.first_node], info.nodes[element.first_node + 1]];
            scatter(&mut mass, &pair, &beam.mass_matrix());
            scatter(&mut shaft_stiffness, &pair, &beam.stiffness_matrix());
            scatter(gyro, &pair, &beam.gyroscopic_matrix());
        }
        for site in model.disks.iter().filter(|d| d.rotor == info.id) {
            scatter(&mut mass, &[site.node], &site.disk.mass_matrix());
            scatter(gyro, &[site.node], &site.disk.gyroscopic_matrix());
        }
        for bearing in &shaft.bearings {
            let node = info.nodes[shaft.locate(bearing.node, bearing.z_m).unwrap()];
            let c = &bearing.coefficients;
            let value = |k: &rubsim::config::Coefficient| k.constant().unwrap();
            // The bearing's 2×2 blocks on x, y of its node (to ground).
            let mut k = SMatrix::<f64, 5, 5>::zeros();
            let mut d = SMatrix::<f64, 5, 5>::zeros();
            (k[(0, 0)], k[(0, 1)], k[(1, 0)], k[(1, 1)]) = (
                value(&c.stiffness_xx_n_m),
                value(&c.stiffness_xy_n_m),
                value(&c.stiffness_yx_n_m),
                value(&c.stiffness_yy_n_m),
            );
            (d[(0, 0)], d[(0, 1)], d[(1, 0)], d[(1, 1)]) = (
                value(&c.damping_xx_n_s_m),
                value(&c.damping_xy_n_s_m),
                value(&c.damping_yx_n_s_m),
                value(&c.damping_yy_n_s_m),
            );
            scatter(&mut support_stiffness, &[node], &k);
            scatter(&mut support_damping, &[node], &d);
        }
        scatter(&mut support_stiffness, &[info.drive_node], &info.drive.stiffness_matrix());
        scatter(&mut support_damping, &[info.drive_node], &info.drive.damping_matrix());
    }
    let (alpha, beta) = (config.damping.mass_proportional_1_s, config.damping.stiffness_proportional_s);
    let damping = &support_damping + alpha * &mass + beta * &shaft_stiffness;
    let stiffness = &support_stiffness + &shaft_stiffness;
    let n = model.dof_count();
    let free = |m: &Mat<f64>| Mat::from_fn(n, n, |i, j| m[(model.dofs.full(i), model.dofs.full(j))]);
    let [gyro_lpr, gyro_hpr] = &gyroscopic;
    DenseModel {
        mass: free(&mass),
        stiffness: free(&stiffness),
        damping: free(&damping),
        gyroscopic: [free(gyro_lpr), free(gyro_hpr)],
    }
}

/// Every entry of `sparse` (through `to_dense`, `get` and indexing) has the bits of `dense`'s.
fn assert_same_bits(what: &str, sparse: &SparseMatrix, dense: &Mat<f64>) {
    let n = dense.nrows();
    assert_eq!(sparse.size(), n, "{what}: size");
    let converted = sparse.to_dense();
    for i in 0..n {
        for j in 0..n {
            let expected = dense[(i, j)].to_bits();
            assert_eq!(converted[(i, j)].to_bits(), expected, "{what}[({i}, {j})] via to_dense");
            assert_eq!(sparse.get(i, j).to_bits(), expected, "{what}[({i}, {j})] via get");
            assert_eq!(sparse[(i, j)].to_bits(), expected, "{what}[({i}, {j})] via indexing");
        }
    }
}

fn assert_model_matches_dense_assembly(what: &str, config: &RotorConfig, model: &Model) {
    let dense = dense_assembly(config, model);
    assert_same_bits(&format!("{what} mass"), &model.mass, &dense.mass);
    assert_same_bits(&format!("{what} stiffness"), &model.stiffness, &dense.stiffness);
    assert_same_bits(&format!("{what} damping"), &model.damping, &dense.damping);
    assert_same_bits(&format!("{what} G_L"), &model.gyroscopic_lpr, &dense.gyroscopic[0]);
    assert_same_bits(&format!("{what} G_H"), &model.gyroscopic_hpr, &dense.gyroscopic[1]);
}

/// The default rotor with every section cut into `factor` times as many elements (the disks,
/// bearings and rub section stay on nodes).
fn refined_default(factor: usize) -> RotorConfig {
    let mut config = RotorConfig::default_rotor();
    for section in config.lpr.sections.iter_mut().chain(config.hpr.as_mut().unwrap().sections.iter_mut()) {
        section.elements *= factor;
    }
    config
}

#[test]
fn the_sparse_matrices_equal_the_dense_assembly_bit_for_bit() {
    let config = RotorConfig::default_rotor();
    assert_model_matches_dense_assembly("coupled", &config, &Model::new(&config).unwrap());
    for rotor in RotorId::BOTH {
        let model = Model::single_rotor(&config, rotor).unwrap();
        assert_model_matches_dense_assembly(&format!("{rotor:?} alone"), &config, &model);
    }

    // Mass-proportional damping on, a torsional spring drive (its θz stays free) and a free drive
    // (a torsional rigid-body mode), on a mesh refined 3 times.
    let mut varied = refined_default(3);
    varied.damping.mass_proportional_1_s = 2.5;
    varied.lpr.drive.kind = DriveKind::Spring;
    varied.lpr.drive.stiffness_n_m_rad = Some(4.0e4);
    varied.lpr.drive.damping_n_m_s_rad = Some(3.0);
    varied.hpr.as_mut().unwrap().drive.kind = DriveKind::Free;
    let model = Model::new(&varied).unwrap();
    assert_eq!(model.dof_count(), model.dofs.full_count(), "no DOF constrained");
    assert_model_matches_dense_assembly("varied", &varied, &model);
}

#[test]
fn the_rub_spring_stiffness_equals_the_dense_sum() {
    let model = Model::new(&RotorConfig::default_rotor()).unwrap();
    let rub = &model.rubs[0];
    let k_spring = 3.7e6;
    let mut expected = model.stiffness.to_dense();
    // K[p,p] += k, K[h,h] += k, K[p,h] = K[h,p] −= k in x and in y, on [p (5 DOFs), h (5 DOFs)].
    let mut spring = SMatrix::<f64, 10, 10>::zeros();
    for direction in [0, 1] {
        let (p, h) = (direction, 5 + direction);
        (spring[(p, p)], spring[(h, h)], spring[(p, h)], spring[(h, p)]) =
            (k_spring, k_spring, -k_spring, -k_spring);
    }
    let nodes = [rub.inner_node, rub.outer_node.unwrap()];
    for r in 0..10 {
        for c in 0..10 {
            let i = model.free_dof(nodes[r / 5], Dof::ALL[r % 5]);
            let j = model.free_dof(nodes[c / 5], Dof::ALL[c % 5]);
            if let (Some(i), Some(j)) = (i, j) {
                expected[(i, j)] += spring[(r, c)];
            }
        }
    }
    let with_spring = model.stiffness_with_rub_springs(&[k_spring]);
    assert_same_bits("K + rub spring", &with_spring, &expected);
    // The spring couples the two rotors, which K alone does not.
    let (i, j) = (
        model.free_dof(rub.inner_node, Dof::X).unwrap(),
        model.free_dof(rub.outer_node.unwrap(), Dof::X).unwrap(),
    );
    assert_eq!((model.stiffness.get(i, j), with_spring.get(i, j)), (0.0, -k_spring));
}

#[test]
fn products_iteration_and_band_storage_agree_with_the_dense_matrix() {
    let model = Model::new(&RotorConfig::default_rotor()).unwrap();
    let n = model.dof_count();
    let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    for (what, sparse) in [("M", &model.mass), ("K", &model.stiffness), ("G_H", &model.gyroscopic_hpr)] {
        let dense = sparse.to_dense();
        // y += s A x against the dense product.
        let mut y = vec![1.0; n];
        sparse.mul_add(-2.0, &x, &mut y);
        for (i, yi) in y.iter().enumerate() {
            let reference = 1.0 - 2.0 * (0..n).map(|j| dense[(i, j)] * x[j]).sum::<f64>();
            assert!((yi - reference).abs() <= 1e-12 * (1.0 + reference.abs()), "{what} row {i}");
        }
        // The iteration visits exactly the nonzeros, rows then columns ascending.
        let entries: Vec<(usize, usize, f64)> = sparse.iter().collect();
        assert_eq!(entries.len(), sparse.nonzero_count());
        assert!(entries.windows(2).all(|w| (w[0].0, w[0].1) < (w[1].0, w[1].1)), "{what}: order");
        let nonzeros =
            (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).filter(|&(i, j)| dense[(i, j)] != 0.0);
        assert_eq!(nonzeros.count(), entries.iter().filter(|e| e.2 != 0.0).count(), "{what}: nonzeros");
        // Band storage: the bandwidths and every entry of the dense conversion.
        let (lower, upper) = sparse.bandwidths();
        assert_eq!((lower, upper), BandMatrix::bandwidths(&dense), "{what}: bandwidths");
        // Neighbouring nodes only: DOF k of a node and DOF k' of the next lie within 2 · 5 − 1.
        assert!(lower < 2 * DOF_PER_NODE && upper < 2 * DOF_PER_NODE, "{what}: neighbours only");
        assert_eq!(
            BandMatrix::from_sparse(sparse, lower, upper),
            BandMatrix::from_dense(&dense, lower, upper)
        );
    }
}

#[test]
fn a_20000_element_rotor_is_sparse_and_the_dense_analyses_refuse_it() {
    // LPR 14 280 + HPR 5 720 elements (714 and 715 times the default's 20 and 8: every disk,
    // bearing and rub position stays a node), 100 008 DOFs.
    let mut config = RotorConfig::default_rotor();
    config.lpr.sections[0].elements = 14_280;
    config.hpr.as_mut().unwrap().sections[0].elements = 5_720;
    let model = Model::new(&config).unwrap();
    let n = model.dof_count();
    assert_eq!(n, (14_281 + 5_721) * DOF_PER_NODE - 2);
    // A node couples with itself and its two neighbours: 5.4 entries a row on average (x, y, θx, θy
    // with 2 DOFs of 3 nodes, θz with 3), whatever the mesh.
    for (what, matrix) in [
        ("M", &model.mass),
        ("K", &model.stiffness),
        ("C", &model.damping),
        ("G_L", &model.gyroscopic_lpr),
        ("G_H", &model.gyroscopic_hpr),
    ] {
        assert!(matrix.nonzero_count() <= 6 * n, "{what}: {} entries for {n} DOFs", matrix.nonzero_count());
        assert!(matrix.memory_bytes() <= 6 * n * 16 + 8 * (n + 1), "{what}: {} bytes", matrix.memory_bytes());
    }

    // The dense analyses say why they refuse (dense, they would need terabytes).
    let complete = ModalOptions { method: EigenMethod::Complete, ..ModalOptions::default() };
    let modal = ModalProblem::new(&model, &complete).err().expect("refused");
    let ModalError::TooLarge(size) = &modal else { panic!("{modal}") };
    assert_eq!((size.dofs, size.limit_dofs), (n, MODAL_MAX_DOFS));
    assert!(size.bytes > 1e12, "{} bytes", size.bytes);
    let message = modal.to_string();
    assert!(
        message.starts_with(&format!("the model's {n} DOFs need dense matrices of "))
            && message.contains(&format!(
                "the complete-basis modal analysis is limited to {MODAL_MAX_DOFS} DOFs (about 600 elements)"
            ))
            && message.contains("use fewer elements, or the shift-invert eigensolver"),
        "{message}"
    );
    let reduction =
        CraigBampton::new(&model, &CraigBampton::physical_dofs(&model), 2000.0).expect_err("refused");
    let ReductionError::TooLarge(size) = &reduction else { panic!("{reduction}") };
    assert_eq!((size.dofs, size.limit_dofs), (n, REDUCTION_MAX_DOFS));
    assert!(reduction.to_string().contains("integrator.reduction = \"full\""), "{reduction}");
    let settings = NewmarkSettings {
        reduction: Reduction::CraigBampton { cutoff_hz: 2000.0 },
        ..NewmarkSettings::from(&config.integrator)
    };
    assert!(matches!(
        Newmark::new(&model, settings),
        Err(SetupError::Reduction(ReductionError::TooLarge(_)))
    ));

    // The shift-invert eigensolver (the default for it) is sparse: its lowest modes are the default
    // mesh's, to the default mesh's discretisation error.
    let problem = ModalProblem::new(&model, &ModalOptions::default()).unwrap();
    assert_eq!(problem.method(), EigenMethod::ShiftInvert);
    let fine = problem.lowest_frequencies_hz(0.0, 4).unwrap();
    let coarse_model = Model::new(&RotorConfig::default_rotor()).unwrap();
    let coarse = ModalProblem::new(&coarse_model, &ModalOptions::default()).unwrap();
    let coarse = coarse.lowest_frequencies_hz(0.0, 4).unwrap();
    assert_eq!((fine.len(), coarse.len()), (4, 4));
    for (f, c) in fine.iter().zip(&coarse) {
        assert!((f - c).abs() < 1e-4 * c, "{f} Hz on 20 000 elements, {c} Hz on the default mesh");
    }

    // The full model integrates: a consistent start and a step in rub-free motion.
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    assert_eq!(newmark.coordinate_count(), n);
    let speeds = [rubsim::rpm_to_rad_s(3000.0), config.speed_ratio() * rubsim::rpm_to_rad_s(3000.0)];
    let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
    newmark.step(&mut state, 2e-5, speeds).unwrap();
    assert!(state.q.iter().any(|&q| q != 0.0) && state.q.iter().all(|q| q.is_finite()));
}

#[test]
fn the_dense_limits_admit_models_of_a_few_thousand_dofs() {
    // 21 times the default mesh (588 elements, 2948 DOFs) is within both limits: checked by the
    // limits alone, as its modal analysis takes minutes.
    let model = Model::new(&refined_default(21)).unwrap();
    assert_eq!(model.dof_count(), 2948);
    assert!(model.dof_count() <= MODAL_MAX_DOFS && model.dof_count() <= REDUCTION_MAX_DOFS);
    // 22 times (616 elements, 3088 DOFs) is over the modal analysis's limit, not the reduction's.
    let over = Model::new(&refined_default(22)).unwrap();
    assert!(over.dof_count() > MODAL_MAX_DOFS && over.dof_count() <= REDUCTION_MAX_DOFS);
    let complete = ModalOptions { method: EigenMethod::Complete, ..ModalOptions::default() };
    assert!(matches!(ModalProblem::new(&over, &complete), Err(ModalError::TooLarge(_))));
}

#[test]
fn a_section_of_100000_elements_assembles() {
    let mut config = RotorConfig::default_rotor();
    config.lpr.sections[0].elements = 100_000;
    let model = Model::new(&config).unwrap();
    assert_eq!(model.dof_count(), (100_001 + 9) * DOF_PER_NODE - 2);
    assert!(model.mass.nonzero_count() <= 6 * model.dof_count());
}

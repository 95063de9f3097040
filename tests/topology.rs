//! Rotors of other layouts than the default: several rub sections or none, rotor–stator rub against
//! the Jeffcott rotor's closed forms, supports (pedestals, inter-shaft and speed-dependent bearings)
//! against the harmonic steady state of the linear system, and the band structure of linked rotors.

mod common;

use common::follow_the_harmonic_solution;
use faer::Mat;
use rubsim::config::RotorConfig;
use rubsim::model::{Dof, Model};
use rubsim::rpm_to_rad_s;
use rubsim::solve::modal::{ModalOptions, ModalProblem, ModeKind};
use rubsim::solve::newmark::{Newmark, NewmarkSettings, State};
use std::f64::consts::TAU;

fn example(name: &str) -> RotorConfig {
    RotorConfig::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors").join(name))
        .unwrap()
}

/// Steps `state` at constant speeds with `steps_per_revolution` steps an LPR revolution until `until_s`.
fn run(
    newmark: &mut Newmark,
    state: &mut State,
    speeds: [f64; 2],
    steps_per_revolution: usize,
    until_s: f64,
) {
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
    assert!(
        q_one.iter().zip(&q_two).all(|(a, b)| a.to_bits() == b.to_bits()),
        "the displacements differ: {worst:e} of {scale:e}"
    );
    assert_eq!(rub_one.normal_force_n.to_bits(), rub_two.normal_force_n.to_bits());
    assert_eq!(rub_one.penetration_m.to_bits(), rub_two.penetration_m.to_bits());
}

#[test]
fn without_rub_sections_the_supports_follow_the_harmonic_solution() {
    // The example engine without its rub sections: an inter-shaft bearing, a pedestal, a squeeze-film
    // damper and (here) an LP turbine bearing whose stiffness follows the speed; then the same with
    // the damper's bearing on a pedestal too (the film between the journal and the pedestal's mass).
    // The unbalances are cut to 1e-4 so that the damper's orbit stays within 1e-4 of its clearance,
    // where the film is its centred linear damping (the harmonic solution takes that: on an orbit of
    // ε the film adds a stiffness of about 4ε/π of its damping force, 0.6 % at ε = 0.005); no
    // unbalance torque: linear.
    let mut config = example("engine.toml")
        .with_overrides(&[
            "lpr.bearings[lpt_bearing].speeds_rpm=[0.0, 10000.0]",
            "lpr.bearings[lpt_bearing].stiffness_xx_n_m=[1.0e7, 1.4e7]",
            "lpr.bearings[lpt_bearing].stiffness_yy_n_m=[1.0e7, 1.2e7]",
        ])
        .unwrap();
    config.rub.clear();
    config.dynamics.unbalance_torque = false;
    for disk in config.lpr.disks.iter_mut().chain(config.hpr.as_mut().unwrap().disks.iter_mut()) {
        disk.unbalance_kg_m *= 1e-4;
    }
    let mut on_pedestal = config.clone();
    assert!(on_pedestal.lpr.bearings[0].squeeze_film_damper.is_some());
    on_pedestal.lpr.bearings[0].pedestal = on_pedestal.lpr.bearings[1].pedestal.clone();
    for (config, pedestals) in [(config, 1), (on_pedestal, 2)] {
        let model = Model::new(&config).unwrap();
        assert!(model.rubs.is_empty() && model.has_speed_dependent_supports() && model.dampers.len() == 1);
        let on_pedestal = model.dampers[0].nodes.1.is_some();
        assert_eq!(on_pedestal, pedestals == 2);
        assert_eq!(
            model.nodes.iter().filter(|n| n.kind == rubsim::model::NodeKind::Pedestal).count(),
            pedestals
        );
        let w = rpm_to_rad_s(5000.0);
        let spin = [w, config.speed_ratio() * w];
        let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
        // |λ| = 6/5: 5 LPR revolutions are 6 HPR ones, the common period; sample the last 5 of 15.
        let comparisons = follow_the_harmonic_solution(&model, &mut newmark, spin, 15, 5);
        let eccentricity = newmark.forces().dampers[0];
        assert!(eccentricity > 0.0 && eccentricity < 1e-4, "the damper's ε {eccentricity}");
        for c in &comparisons {
            c.assert_within(5e-3, &format!("{pedestals} pedestals: "));
        }
    }
}

/// A Jeffcott rotor in rotor–stator rub: a rigid, light shaft on two equal bearings with half the
/// mass, unbalance and contact at each end, so that it moves as one mass m on k, c against a rigid
/// stator of contact stiffness k_c and clearance δ (the cylindrical mode; the conical one is not
/// excited). The case of topology.md's note: ω_n = √(k/m) = 316.2 rad/s, ζ = 0.05, k_c/k = 20,
/// δ = 0.1 mm, e_u = 25 µm.
fn jeffcott(friction: f64) -> RotorConfig {
    let (mass, stiffness, damping, contact) = (10.0, 1.0e6, 316.227766, 2.0e7);
    let eccentricity = 25e-6;
    let end = |z: f64, name: &str| {
        format!(
            "[[lpr.disks]]\nname = \"{name}\"\nz_m = {z}\nmass_kg = {}\npolar_inertia_kg_m2 = 1e-4\n\
             diametral_inertia_kg_m2 = 1e-4\nunbalance_kg_m = {}\n\
             [[lpr.bearings]]\nz_m = {z}\nstiffness_xx_n_m = {}\nstiffness_yy_n_m = {}\n\
             damping_xx_n_s_m = {}\ndamping_yy_n_s_m = {}\n\
             [[rub]]\nname = \"stator_{name}\"\nkind = \"rotor_stator\"\nrotor = \"lpr\"\nz_m = {z}\n\
             clearance_m = 1.0e-4\nnormal_law = \"linear\"\ncontact_stiffness = {}\n\
             friction_coefficient = {friction}\nmodal_penetration_m = 0.0\npenetration_limit_m = 1.0e-2\n",
            mass / 2.0,
            mass * eccentricity / 2.0,
            stiffness / 2.0,
            stiffness / 2.0,
            damping / 2.0,
            damping / 2.0,
            contact / 2.0,
        )
    };
    let text = format!(
        "[materials.stiff]\nyoungs_modulus_pa = 1.0e12\ndensity_kg_m3 = 100.0\npoisson_ratio = 0.3\n\
         [dynamics]\nunbalance_torque = false\n\
         [lpr]\n[[lpr.sections]]\nlength_m = 0.1\nouter_diameter_m = 0.05\nelements = 1\nmaterial = \"stiff\"\n\
         [lpr.drive]\nz_m = 0.0\nkind = \"fixed\"\n{}{}",
        end(0.0, "front"),
        end(0.1, "rear")
    );
    RotorConfig::from_toml_str(&text).unwrap()
}

/// The synchronous forward full rub of topology.md's Jeffcott rotor in closed form: radius r and
/// lag β behind the unbalance, from [(k − mΩ² + k_c) r − k_c δ]² + [(cΩ + μ k_c) r − μ k_c δ]² = (m e Ω²)²
/// (the root above δ) and β = atan2(cΩ + μκ, k + κ − mΩ²), κ = k_c (1 − δ/r).
fn synchronous_full_rub(speed_rad_s: f64, friction: f64) -> (f64, f64) {
    let (m, k, c, kc, delta, e) = (10.0, 1.0e6, 316.227766, 2.0e7, 1.0e-4, 25e-6);
    let p = k - m * speed_rad_s * speed_rad_s + kc;
    let q = c * speed_rad_s + friction * kc;
    let a = p * p + q * q;
    let b = kc * delta * (p + friction * q);
    let c0 = (1.0 + friction * friction) * (kc * delta).powi(2) - (m * e * speed_rad_s * speed_rad_s).powi(2);
    let r = (b + (b * b - a * c0).sqrt()) / a;
    let kappa = kc * (1.0 - delta / r);
    (r, (c * speed_rad_s + friction * kappa).atan2(k + kappa - m * speed_rad_s * speed_rad_s))
}

/// The whirl radius and the lag behind the unbalance at the end of a long run at `ratio` ω_n, and
/// the relative spread of the radius over the last 20 revolutions.
fn jeffcott_orbit(ratio: f64, friction: f64) -> (f64, f64, f64) {
    let config = jeffcott(friction);
    let model = Model::new(&config).unwrap();
    let w = ratio * (1.0e6f64 / 10.0).sqrt();
    let speeds = [w, 0.0];
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
    let node = model.rubs[0].inner_node;
    let (x, y) = (model.free_dof(node, Dof::X).unwrap(), model.free_dof(node, Dof::Y).unwrap());
    let revolution = TAU / w;
    // 400 revolutions from rest, the last 20 watched.
    run(&mut newmark, &mut state, speeds, 512, 380.0 * revolution);
    let (mut smallest, mut largest) = (f64::INFINITY, 0.0f64);
    let dt = revolution / 512.0;
    for _ in 0..20 * 512 {
        newmark.step(&mut state, dt, speeds).unwrap();
        let r = state.q[x].hypot(state.q[y]);
        (smallest, largest) = (smallest.min(r), largest.max(r));
    }
    let r = state.q[x].hypot(state.q[y]);
    let lag = (state.rotors.angle_rad[0] - state.q[y].atan2(state.q[x])).rem_euclid(TAU);
    (r, lag, (largest - smallest) / largest)
}

#[test]
fn a_jeffcott_rotor_in_full_rub_on_its_stator_whirls_as_the_closed_form_says() {
    for ratio in [0.95, 1.10] {
        let w = ratio * (1.0e6f64 / 10.0).sqrt();
        let (expected_r, expected_lag) = synchronous_full_rub(w, 0.05);
        let (r, lag, spread) = jeffcott_orbit(ratio, 0.05);
        assert!(spread < 1e-3, "Ω/ω_n = {ratio}: the orbit is not circular ({spread:e})");
        assert!(
            (r / expected_r - 1.0).abs() < 0.01,
            "Ω/ω_n = {ratio}: r = {r:e} m, closed form {expected_r:e} m"
        );
        assert!(
            (lag - expected_lag).abs() < 0.01 * expected_lag,
            "Ω/ω_n = {ratio}: lag {:.4}°, closed form {:.4}°",
            lag.to_degrees(),
            expected_lag.to_degrees()
        );
    }
}

#[test]
fn friction_destabilises_the_synchronous_full_rub_where_the_literature_says() {
    // topology.md's note: at Ω/ω_n = 1.10 the synchronous rub loses stability (Hopf) between μ = 0.05
    // and 0.06, and the motion is no longer synchronous from μ = 0.07.
    let (_, _, steady) = jeffcott_orbit(1.10, 0.04);
    assert!(steady < 1e-3, "μ = 0.04: the synchronous full rub must hold ({steady:e})");
    let (_, _, unsteady) = jeffcott_orbit(1.10, 0.08);
    assert!(unsteady > 0.05, "μ = 0.08: the orbit must leave the synchronous circle ({unsteady:e})");
}

#[test]
fn counter_rotating_rotors_on_an_inter_shaft_bearing_have_the_gyroscopic_eigenvalues() {
    // ROSS cannot turn one rotor against the other with an inter-shaft bearing in one Rotor: here the
    // undamped eigenproblem built directly from the model's matrices, M q̈ + Ω_L G_L q̇ + Ω_H G_H q̇ + K q
    // = 0 as [0 I; −M⁻¹K −M⁻¹G] with a general eigensolver, against the modal analysis's (modal basis)
    // eigenvalues.
    let config = RotorConfig::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/topology/inter_shaft_counter.toml"),
    )
    .unwrap();
    let model = Model::new(&config).unwrap();
    let w = rpm_to_rad_s(6000.0);
    let spin = [w, config.speed_ratio() * w];
    let direct = direct_frequencies_hz(&model, spin);
    let problem = ModalProblem::new(&model, &ModalOptions::without_rub(false)).unwrap();
    let ours: Vec<f64> =
        problem.frequencies_hz(w).unwrap().into_iter().filter(|&f| f > 1.0 && f < 400.0).collect();
    assert_eq!(ours.len(), direct.len(), "{ours:?}\n{direct:?}");
    // The direct solution is good to about 1e-6: its matrix spans the stiff shear modes (‖K̃‖ ~ 1e12).
    for (a, b) in ours.iter().zip(&direct) {
        assert!((a / b - 1.0).abs() < 5e-6, "{a} Hz vs {b} Hz");
    }
    // The link couples the rotors: modes carry both.
    let modes = problem.modes(w).unwrap().modes;
    let shared = modes
        .iter()
        .filter(|m| m.kind() == ModeKind::Lateral && m.rotor_energy_fraction.iter().all(|&e| e > 0.05))
        .count();
    assert!(shared >= 2, "{shared} lateral modes shared by the rotors");
}

#[test]
fn rotors_joined_by_an_inter_shaft_bearing_stay_banded() {
    // Numbered together by axial position, the engine's matrices keep a band of a few nodes, where
    // rotor-by-rotor numbering would make the link span the whole LPR.
    let engine = Model::new(&example("engine.toml")).unwrap();
    let default = Model::new(&RotorConfig::default_rotor()).unwrap();
    let (lower, upper) = engine.stiffness.bandwidths();
    let (default_lower, _) = default.stiffness.bandwidths();
    assert!(lower == upper && lower <= 2 * default_lower, "engine {lower}, default {default_lower}");
    assert!(engine.dof_count() > 150);
}

#[test]
fn a_state_with_a_squeeze_film_journal_on_its_housing_is_refused_with_a_message() {
    // The film force grows without bound as ε → 1, so a journal is not driven there smoothly; a state
    // beyond (restored, or reached by a step too long) is outside the model, and the rule every step
    // obeys refuses it.
    let config = example("engine.toml");
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let w = rpm_to_rad_s(6000.0);
    let mut state = newmark.state_at_rest(0.0, [w, config.speed_ratio() * w]).unwrap();
    newmark.evaluate_at(&state).unwrap();
    let journal = model.free_dof(model.dampers[0].nodes.0, Dof::X).unwrap();
    state.q[journal] = 1.2 * model.dampers[0].damper.clearance_m;
    let error = newmark.evaluate_at(&state).unwrap_err();
    assert!(error.to_string().contains("runs on its housing"), "{error}");
}

#[test]
fn an_inter_shaft_bearing_with_a_vanishing_clearance_is_the_linear_bearing() {
    // The default rotor with an inter-shaft bearing at z = 0.75 m (L16, H9): linear, in K and C, or
    // behind a 1 nm radial clearance, as a force on the nonlinear set; through the first contacts
    // the two follow each other to the size of the clearance (within ten of it).
    let linked = |clearance_m: f64| {
        let mut config = RotorConfig::default_rotor();
        let constant = rubsim::config::Coefficient::Constant;
        config.inter_shaft_bearings.push(rubsim::config::InterShaftBearingConfig {
            name: "link".into(),
            lpr_node: None,
            lpr_z_m: Some(0.75),
            hpr_node: None,
            hpr_z_m: Some(0.75),
            coefficients: rubsim::config::Coefficients {
                stiffness_xx_n_m: constant(3e7),
                stiffness_yy_n_m: constant(3e7),
                damping_xx_n_s_m: constant(500.0),
                damping_yy_n_s_m: constant(500.0),
                ..Default::default()
            },
            radial_clearance_m: clearance_m,
        });
        config.validate().unwrap();
        config
    };
    let w = rpm_to_rad_s(5600.0);
    let mut orbits = Vec::new();
    for config in [linked(0.0), linked(1e-9)] {
        let model = Model::new(&config).unwrap();
        let speeds = [w, config.speed_ratio() * w];
        let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
        let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
        run(&mut newmark, &mut state, speeds, 512, 0.1);
        let disk = model.disks.iter().find(|d| d.name == "D3").unwrap().node;
        orbits.push([Dof::X, Dof::Y].map(|dof| state.q[model.free_dof(disk, dof).unwrap()]));
    }
    let scale = orbits[0][0].hypot(orbits[0][1]);
    let difference = (orbits[0][0] - orbits[1][0]).hypot(orbits[0][1] - orbits[1][1]);
    assert!(
        scale > 1e-6 && difference < 1e-8,
        "D3 at {:?} and {:?}: {difference:e} of {scale:e}",
        orbits[0],
        orbits[1]
    );
}

/// The undamped frequencies below 400 Hz (above 1 Hz) of M q̈ + (Ω_L G_L + Ω_H G_H) q̇ + K(Ω) q = 0,
/// solved directly from the model's matrices as a first-order problem with a general eigensolver.
fn direct_frequencies_hz(model: &Model, spin: [f64; 2]) -> Vec<f64> {
    let n = model.dof_count();
    // With M = L Lᵀ and q = L⁻ᵀ y: ÿ + G̃ ẏ + K̃ y = 0, K̃ = L⁻¹ K L⁻ᵀ, G̃ = L⁻¹ G L⁻ᵀ (scaled so that
    // the first-order matrix is nearly normal, where a general eigensolver is accurate).
    use faer::Side;
    use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
    let mass = model.mass.to_dense();
    let llt = mass.llt(Side::Lower).unwrap();
    let scaled = |matrix: Mat<f64>| {
        let mut half = matrix;
        solve_lower_triangular_in_place(llt.L(), half.as_mut(), faer::Par::Seq);
        let mut both = half.transpose().to_owned();
        solve_lower_triangular_in_place(llt.L(), both.as_mut(), faer::Par::Seq);
        both.transpose().to_owned()
    };
    let gyroscopic = Mat::from_fn(n, n, |i, j| {
        spin[0] * model.gyroscopic_lpr[(i, j)] + spin[1] * model.gyroscopic_hpr[(i, j)]
    });
    let (stiffness, gyroscopic) = (scaled(model.stiffness_at(spin).to_dense()), scaled(gyroscopic));
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -stiffness[(i - n, j)],
        (false, false) => -gyroscopic[(i - n, j - n)],
    });
    let mut direct: Vec<f64> =
        a.eigenvalues().unwrap().iter().map(|l| l.im / TAU).filter(|&f| f > 1.0 && f < 400.0).collect();
    direct.sort_by(f64::total_cmp);
    direct
}

#[test]
fn the_modal_basis_holds_for_any_cross_coupling_and_extrapolated_table() {
    // A cross-coupling that is not skew (kxy = 3e7, kyx = 0: the symmetric part of K is indefinite),
    // and a stiffness tabulated from 1000 rpm up whose extrapolation to rest is negative: the modal
    // analysis builds its basis on the direct stiffnesses and adds the rest, against the direct
    // solution at 0, 600 and 6000 rpm.
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/topology");
    let cross = RotorConfig::from_file(&data.join("cross_coupled.toml"))
        .unwrap()
        .with_overrides(&["lpr.bearings[0].stiffness_xy_n_m=3e7", "lpr.bearings[0].stiffness_yx_n_m=0.0"])
        .unwrap();
    let table = RotorConfig::from_file(&data.join("speed_dependent.toml"))
        .unwrap()
        .with_overrides(&[
            "lpr.bearings[0].speeds_rpm=[1000.0, 2500.0, 5000.0, 7500.0, 10000.0]",
            "lpr.bearings[0].stiffness_xx_n_m=[1e6, 7e6, 1.2e7, 1.6e7, 2e7]",
            "lpr.bearings[0].stiffness_yy_n_m=[1e6, 7e6, 1.2e7, 1.6e7, 2e7]",
        ])
        .unwrap();
    for config in [cross, table] {
        let model = Model::new(&config).unwrap();
        let problem = ModalProblem::new(&model, &ModalOptions::without_rub(false)).unwrap();
        for rpm in [0.0, 600.0, 6000.0] {
            let w = rpm_to_rad_s(rpm);
            let direct = direct_frequencies_hz(&model, [w, config.speed_ratio() * w]);
            let ours: Vec<f64> =
                problem.frequencies_hz(w).unwrap().into_iter().filter(|&f| f > 1.0 && f < 400.0).collect();
            assert_eq!(ours.len(), direct.len(), "{} at {rpm} rpm: {ours:?}\n{direct:?}", config.title);
            for (a, b) in ours.iter().zip(&direct) {
                assert!((a / b - 1.0).abs() < 5e-6, "{} at {rpm} rpm: {a} Hz vs {b} Hz", config.title);
            }
        }
    }
}

/// The balanced Jeffcott rotor (`jeffcott` without its unbalance) at Ω = 300 rad/s, started in
/// contact on a circular backward whirl of radius `radius_m` at `whirl_rad_s`; its node's radius and
/// whirl speed after `duration_s`.
fn balanced_whirl(friction: f64, radius_m: f64, whirl_rad_s: f64, duration_s: f64) -> (f64, f64) {
    let mut config = jeffcott(friction);
    for disk in &mut config.lpr.disks {
        disk.unbalance_kg_m = 0.0;
    }
    let model = Model::new(&config).unwrap();
    let speeds = [300.0, 0.0];
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let mut state = newmark.state_at_rest(0.0, speeds).unwrap();
    let dofs = |node: usize| [Dof::X, Dof::Y].map(|dof| model.free_dof(node, dof).unwrap());
    for rub in &model.rubs {
        let [x, y] = dofs(rub.inner_node);
        state.q[x] = radius_m;
        state.v[y] = whirl_rad_s * radius_m;
    }
    newmark.initialize(&mut state).unwrap();
    run(&mut newmark, &mut state, speeds, 1024, duration_s);
    let [x, y] = dofs(model.rubs[0].inner_node);
    let r = state.q[x].hypot(state.q[y]);
    (r, (state.q[x] * state.v[y] - state.q[y] * state.v[x]) / (r * r))
}

#[test]
fn dry_friction_backward_whirl_sets_in_past_the_slipping_branch_and_rolls() {
    // topology.md's note, μ = 0.3: the slipping backward whirl |ω_b| = ω_n [ζ/μ + √(1 + (ζ/μ)²)],
    // r_b = k_c δ / (k + k_c − m ω_b²), is a saddle: started just inside it the rotor leaves the
    // casing, just outside it the whirl grows into rolling (v_slip = 0) at ω = −R_r Ω / r with
    // r = [k_c δ + √((k_c δ)² + 4 (k + k_c) m (R_r Ω)²)] / [2 (k + k_c)].
    let (m, k, kc, delta, zeta, mu): (f64, f64, f64, f64, f64, f64) = (10.0, 1.0e6, 2.0e7, 1.0e-4, 0.05, 0.3);
    let omega_n = (k / m).sqrt();
    let whirl = -omega_n * (zeta / mu + (1.0 + (zeta / mu) * (zeta / mu)).sqrt());
    let r_b = kc * delta / (k + kc - m * whirl * whirl);
    // The contact radius is the shaft's, 25 mm.
    let rolling_speed: f64 = 0.025 * 300.0;
    let r_rolling = (kc * delta + ((kc * delta).powi(2) + 4.0 * (k + kc) * m * rolling_speed.powi(2)).sqrt())
        / (2.0 * (k + kc));
    let (r, w) = balanced_whirl(mu, 1.001 * r_b, whirl, 1.0);
    assert!((r / r_rolling - 1.0).abs() < 0.01, "rolling radius {r:e} m, closed form {r_rolling:e} m");
    let expected = -rolling_speed / r_rolling;
    assert!((w / expected - 1.0).abs() < 0.01, "rolling whirl {w} rad/s, closed form {expected} rad/s");
    let (r, _) = balanced_whirl(mu, 0.999 * r_b, whirl, 0.2);
    assert!(r < delta, "started inside the saddle the rotor leaves the casing: r = {r:e} m");
}

#[test]
fn a_time_history_records_every_bearing_load() {
    // The default rotor with B1 undamped: its load is −k x at its node, L1, to rounding.
    let config =
        RotorConfig::default_rotor().with_overrides(&["lpr.bearings[B1].damping_xx_n_s_m=0.0"]).unwrap();
    let model = Model::new(&config).unwrap();
    let mut newmark = Newmark::new(&model, NewmarkSettings::from(&config.integrator)).unwrap();
    let w = rpm_to_rad_s(5600.0);
    let profile = rubsim::analysis::response::SpeedProfile::constant([w, config.speed_ratio() * w]);
    let mut state = newmark.state_at_rest(0.0, profile.at(0.0)).unwrap();
    let watches = rubsim::analysis::response::watches_by_name(&model, &["L1"]).unwrap();
    let recording = rubsim::analysis::response::Recording { watches, from_s: 0.0, every: 1 };
    let dt = TAU / w / 512.0;
    let history = rubsim::analysis::response::simulate(
        &model,
        &mut newmark,
        &mut state,
        &profile,
        dt,
        0.05,
        &recording,
        |_| {},
    )
    .unwrap();
    let names: Vec<&str> = history.supports.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["B1", "B4", "B2", "B3"]);
    let b1 = &history.supports[0];
    let x = &history.nodes[0].x_m;
    assert_eq!(b1.force_x_n.len(), x.len());
    assert!(x.iter().any(|x| x.abs() > 1e-7));
    for (f, x) in b1.force_x_n.iter().zip(x) {
        assert!((f + 1e7 * x).abs() <= 1e-9 * (1e7 * x).abs() + 1e-12, "{f} N at x = {x} m");
    }
    let columns: Vec<String> = history.channels().into_iter().map(|(name, _)| name).collect();
    assert!(columns.contains(&"B3_force_y_n".to_string()), "{columns:?}");
}

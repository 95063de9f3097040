//! The nonlinear forces: Liu's law against its closed forms, the rub's friction and torques, the
//! unbalance with torsion, and every Jacobian Newton uses against central finite differences.

use rubsim::config::RotorConfig;
use rubsim::model::Model;
use rubsim::model::contact::LiuContact;
use rubsim::model::forces::{NonlinearForces, RotorMotion};
use rubsim::model::rub::{Hysteresis, RubKinematics, RubLaw};
use rubsim::model::unbalance::{DiskMotion, Unbalance};
use std::f64::consts::PI;

fn default_contact() -> LiuContact {
    LiuContact::new(2.1e11, 0.3, 1.0e10, 0.3, 0.010, 1.2e-4)
}

fn law(friction: f64, hysteresis: Option<Hysteresis>) -> RubLaw {
    RubLaw {
        contact: rubsim::model::contact::ContactLaw::Liu(default_contact()),
        seal_radius_m: 0.02988,
        friction_coefficient: friction,
        slip_regularisation_m_s: 1e-3,
        hysteresis,
        penetration_limit_m: 1e-3,
    }
}

#[test]
fn liu_law_matches_its_closed_forms_and_limits() {
    let c = default_contact();
    // E* for steel on a 10 GPa coating: 1/E* = 0.91/2.1e11 + 0.91/1e10.
    let e_star = 1.0 / (0.91 / 2.1e11 + 0.91 / 1e10);
    assert!((c.effective_modulus_pa / e_star - 1.0).abs() < 1e-12);
    for delta in [1e-7, 1e-6, 1e-5, 1e-4, 1e-3] {
        let gap = 1.2e-4;
        let expected = PI / 2.0 * e_star * 0.01 * delta * (delta / (2.0 * (gap + delta))).sqrt();
        assert!((c.normal_force_n(delta) / expected - 1.0).abs() < 1e-12, "F_n({delta})");
        // The closed-form tangent stiffness equals the derivative of the force.
        let h = delta * 1e-6;
        let slope = (c.normal_force_n(delta + h) - c.normal_force_n(delta - h)) / (2.0 * h);
        assert!((c.tangent_stiffness_n_m(delta) / slope - 1.0).abs() < 1e-7, "dF/dδ at {delta}");
    }
    // Small penetration: Hertz-like δ^1.5; large: linear with slope (π/4)√2 E* L.
    let small = c.normal_force_n(1e-9) / c.normal_force_n(1e-10);
    assert!((small / 10f64.powf(1.5) - 1.0).abs() < 1e-3);
    let slope_large = c.tangent_stiffness_n_m(1.0);
    assert!((slope_large / (PI / 4.0 * 2f64.sqrt() * e_star * 0.01) - 1.0).abs() < 1e-3);
    assert_eq!(c.normal_force_n(0.0), 0.0);
    assert_eq!(c.tangent_stiffness_n_m(-1e-6), 0.0);
}

fn motion(
    displacement: [f64; 2],
    velocity: [f64; 2],
    twist_rates: [f64; 2],
    speeds: [f64; 2],
) -> RubKinematics {
    RubKinematics {
        displacement_m: displacement,
        velocity_m_s: velocity,
        twist_rate_rad_s: twist_rates,
        inner_speed_rad_s: speeds[0],
        outer_speed_rad_s: speeds[1],
    }
}

#[test]
fn no_force_inside_the_clearance() {
    let rub = law(0.2, None).evaluate(&motion([8e-5, 8e-5], [0.1, -0.2], [0.0; 2], [500.0, -600.0]), None);
    assert!(!rub.in_contact);
    assert_eq!(rub.generalized_forces(), [0.0; 6]);
    assert!(rub.stiffness.iter().chain(rub.damping.iter()).all(|v| *v == 0.0));
    assert!((rub.penetration_m - ((8e-5f64).hypot(8e-5) - 1.2e-4)).abs() < 1e-18);
}

#[test]
fn counter_rotation_friction_brakes_both_shafts() {
    let law = law(0.1, None);
    // Contact in every direction around the bore.
    for angle in (0..12).map(|k| k as f64 * PI / 6.0) {
        let d = [1.3e-4 * angle.cos(), 1.3e-4 * angle.sin()];
        let rub = law.evaluate(&motion(d, [0.0; 2], [0.0; 2], [523.6, -628.3]), None);
        assert!(rub.in_contact);
        // Slip ≈ Ω_L R_L + |Ω_H| R_H > 0, and the torques oppose each shaft's spin.
        let slip = 523.6 * 0.02988 + 628.3 * 0.030;
        assert!((rub.slip_speed_m_s - slip).abs() < 1e-9);
        assert!(rub.torque_on_inner_n_m < 0.0 && rub.torque_on_outer_n_m > 0.0);
        let fn_ = rub.normal_force_n;
        assert!((rub.torque_on_inner_n_m + 0.1 * fn_ * 0.02988).abs() < 1e-9 * fn_);
        assert!((rub.torque_on_outer_n_m - 0.1 * fn_ * 0.030).abs() < 1e-9 * fn_);
        // Force on the LPR: −F_n n − μ F_n t (the LPR surface slides along +t).
        let (n, t) = ([angle.cos(), angle.sin()], [-angle.sin(), angle.cos()]);
        for i in 0..2 {
            let expected = -fn_ * n[i] - 0.1 * fn_ * t[i];
            assert!((rub.force_on_inner_n[i] - expected).abs() < 1e-9 * fn_);
            assert_eq!(rub.force_on_outer_n()[i], -rub.force_on_inner_n[i]);
        }
    }
}

/// Central finite differences of the six generalized rub forces with respect to one input.
fn rub_fd(
    law: &RubLaw,
    base: &RubKinematics,
    approach: Option<f64>,
    perturb: impl Fn(&mut RubKinematics, f64),
    h: f64,
) -> [f64; 6] {
    let (mut plus, mut minus) = (*base, *base);
    perturb(&mut plus, h);
    perturb(&mut minus, -h);
    let (fp, fm) = (
        law.evaluate(&plus, approach).generalized_forces(),
        law.evaluate(&minus, approach).generalized_forces(),
    );
    std::array::from_fn(|i| (fp[i] - fm[i]) / (2.0 * h))
}

fn assert_jacobian_column(name: &str, analytic: impl Fn(usize) -> f64, fd: [f64; 6], scale: f64) {
    for (i, &f) in fd.iter().enumerate() {
        let a = analytic(i);
        assert!(
            (a - f).abs() <= 1e-5 * scale + 1e-6 * a.abs(),
            "{name}, row {i}: analytic {a:e} vs finite difference {f:e}"
        );
    }
}

#[test]
fn rub_jacobians_match_finite_differences() {
    // Counter-rotation, co-rotation near zero slip (where tanh matters) and hysteresis damping.
    let (d, d_dot, twist_rates) = ([1.1e-4, 0.6e-4], [0.03, -0.02], [0.4, -0.3]);
    // Co-rotation with the HPR speed chosen for a slip of 0.4 v_ε, inside the tanh regularisation.
    let slip_without_hpr = {
        let r = f64::hypot(d[0], d[1]);
        let n = [d[0] / r, d[1] / r];
        -n[1] * d_dot[0] + n[0] * d_dot[1] + (500.0 + twist_rates[0]) * 0.02988 - twist_rates[1] * 0.030
    };
    let co_rotating_hpr = (slip_without_hpr - 0.4e-3) / 0.030;
    let cases = [
        (law(0.1, None), [500.0, -600.0], None),
        (law(0.3, None), [500.0, co_rotating_hpr], None),
        (law(0.2, Some(Hysteresis { restitution: 0.7 })), [500.0, -600.0], Some(0.05)),
    ];
    for (law, speeds, approach) in cases {
        let base = motion(d, d_dot, twist_rates, speeds);
        let rub = law.evaluate(&base, approach);
        assert!(rub.in_contact);
        if speeds[1] > 0.0 {
            assert!((rub.slip_speed_m_s - 0.4e-3).abs() < 1e-12, "slip {}", rub.slip_speed_m_s);
        }
        let scale_k = rub.stiffness.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scale_c = rub.damping.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // Displacement columns: x_p, y_p (d += h) and x_h, y_h (d −= h); θz columns are zero.
        for (col, component, sign) in [(0, 0, 1.0), (1, 1, 1.0), (3, 0, -1.0), (4, 1, -1.0)] {
            let fd = rub_fd(&law, &base, approach, |m, h| m.displacement_m[component] += sign * h, 1e-9);
            assert_jacobian_column(
                &format!("∂f/∂q col {col} (speeds {speeds:?})"),
                |i| rub.stiffness[(i, col)],
                fd,
                scale_k,
            );
        }
        for (col, component, sign) in [(0, 0, 1.0), (1, 1, 1.0), (3, 0, -1.0), (4, 1, -1.0)] {
            let fd = rub_fd(&law, &base, approach, |m, h| m.velocity_m_s[component] += sign * h, 1e-7);
            assert_jacobian_column(
                &format!("∂f/∂q̇ col {col} (speeds {speeds:?})"),
                |i| rub.damping[(i, col)],
                fd,
                scale_c,
            );
        }
        for (col, rotor) in [(2, 0), (5, 1)] {
            let fd = rub_fd(&law, &base, approach, |m, h| m.twist_rate_rad_s[rotor] += h, 1e-5);
            assert_jacobian_column(
                &format!("∂f/∂θ̇z col {col} (speeds {speeds:?})"),
                |i| rub.damping[(i, col)],
                fd,
                scale_c,
            );
        }
        for col in [2, 5] {
            assert!(
                (0..6).all(|i| rub.stiffness[(i, col)] == 0.0),
                "the twist itself does not enter the rub"
            );
        }
    }
}

#[test]
fn unbalance_force_rotates_with_the_twisted_disk() {
    let unbalance = Unbalance { mass_eccentricity_kg_m: 2e-4, phase_rad: 0.3 };
    // HPR-like counter-rotation with a twist, twist rate and accelerations.
    let motion = DiskMotion {
        rotor_angle_rad: 1.7,
        rotor_speed_rad_s: -600.0,
        rotor_acceleration_rad_s2: 50.0,
        twist_rad: 1e-3,
        twist_rate_rad_s: 0.2,
        twist_acceleration_rad_s2: 30.0,
        acceleration_m_s2: [3.0, -2.0],
    };
    let f = unbalance.evaluate(&motion, true);
    let psi: f64 = 1.7 + 0.3 + 1e-3;
    let (w, alpha) = (-600.0 + 0.2, 50.0 + 30.0);
    assert!((f.force_n[0] - 2e-4 * (w * w * psi.cos() + alpha * psi.sin())).abs() < 1e-12);
    assert!((f.force_n[1] - 2e-4 * (w * w * psi.sin() - alpha * psi.cos())).abs() < 1e-12);
    assert!((f.torque_n_m - 2e-4 * (3.0 * psi.sin() + 2.0 * psi.cos())).abs() < 1e-15);
    assert_eq!(unbalance.evaluate(&motion, false).torque_n_m, 0.0);

    // Jacobians against central differences, for each input of [x, y, θz] (q), rates and accelerations.
    type Perturbation = (&'static str, fn(&mut DiskMotion, f64), usize, usize);
    let perturbations: [Perturbation; 5] = [
        ("θz", |m, h| m.twist_rad += h, 0, 2),
        ("θ̇z", |m, h| m.twist_rate_rad_s += h, 1, 2),
        ("θ̈z", |m, h| m.twist_acceleration_rad_s2 += h, 2, 2),
        ("ẍ", |m, h| m.acceleration_m_s2[0] += h, 2, 0),
        ("ÿ", |m, h| m.acceleration_m_s2[1] += h, 2, 1),
    ];
    for (name, perturb, kind, col) in perturbations {
        let h = 1e-6;
        let (mut plus, mut minus) = (motion, motion);
        perturb(&mut plus, h);
        perturb(&mut minus, -h);
        let (fp, fm) = (
            unbalance.evaluate(&plus, true).generalized_forces(),
            unbalance.evaluate(&minus, true).generalized_forces(),
        );
        for row in 0..3 {
            let fd = (fp[row] - fm[row]) / (2.0 * h);
            let analytic = match kind {
                0 => f.d_displacement[(row, col)],
                1 => f.d_rate[(row, col)],
                _ => f.d_acceleration[(row, col)],
            };
            assert!(
                (analytic - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "∂/∂{name}, row {row}: {analytic} vs {fd}"
            );
        }
    }
}

#[test]
fn gathered_forces_jacobians_match_finite_differences_on_the_default_rotor() {
    // The forces as the integrator sees them: all unbalances and the rub on the DOF set S.
    let mut config = RotorConfig::default_rotor();
    config.rub[0].friction_coefficient = 0.2;
    let model = Model::new(&config).unwrap();
    let forces = NonlinearForces::new(&model);
    let s = forces.dofs().len();
    let rub_nodes = {
        let rub = &model.rubs[0];
        [rub.inner_node, rub.outer_node.unwrap()]
    };
    // A state in contact: push the LPR rub node 0.13 mm along a diagonal, give everything some rates.
    let mut q = vec![0.0; s];
    let v: Vec<f64> = (0..s).map(|k| 0.01 * ((k as f64) * 0.7).sin()).collect();
    let a: Vec<f64> = (0..s).map(|k| 5.0 * ((k as f64) * 1.3).cos()).collect();
    for (k, &dof) in forces.dofs().iter().enumerate() {
        let (node, kind) = model.dofs.node_dof(dof);
        if node == rub_nodes[0] && kind == rubsim::model::Dof::X {
            q[k] = 1.0e-4;
        }
        if node == rub_nodes[0] && kind == rubsim::model::Dof::Y {
            q[k] = 0.9e-4;
        }
        if kind == rubsim::model::Dof::ThetaZ {
            q[k] = 1e-4;
        }
    }
    let speed = 2.0 * PI * 5500.0 / 60.0;
    let rotors = RotorMotion {
        angle_rad: [0.4, -0.5],
        speed_rad_s: [speed, -1.2 * speed],
        acceleration_rad_s2: [20.0, -24.0],
    };
    let mut base = forces.new_evaluation();
    forces.evaluate(&rotors, &q, &v, &a, &[None], &mut base);
    assert!(base.rubs[0].in_contact);

    check_jacobians(&forces, &rotors, (&q, &v, &a), &[None]);
}

/// Every Jacobian of `forces` at (q, v, a) against central differences of its forces.
fn check_jacobians(
    forces: &NonlinearForces,
    rotors: &RotorMotion,
    (q, v, a): (&[f64], &[f64], &[f64]),
    approach: &[Option<f64>],
) {
    let s = forces.dofs().len();
    let (q, v, a) = (q.to_vec(), v.to_vec(), a.to_vec());
    let mut base = forces.new_evaluation();
    forces.evaluate(rotors, &q, &v, &a, approach, &mut base);
    let mut plus = forces.new_evaluation();
    let mut minus = forces.new_evaluation();
    for (which, h) in [(0usize, 1e-10), (1, 1e-7), (2, 1e-4)] {
        for col in 0..s {
            let (mut qp, mut vp, mut ap) = (q.clone(), v.clone(), a.clone());
            let (mut qm, mut vm, mut am) = (q.clone(), v.clone(), a.clone());
            match which {
                0 => {
                    qp[col] += h;
                    qm[col] -= h;
                }
                1 => {
                    vp[col] += h;
                    vm[col] -= h;
                }
                _ => {
                    ap[col] += h;
                    am[col] -= h;
                }
            }
            forces.evaluate(rotors, &qp, &vp, &ap, approach, &mut plus);
            forces.evaluate(rotors, &qm, &vm, &am, approach, &mut minus);
            let jacobian = [&base.d_displacement, &base.d_rate, &base.d_acceleration][which];
            let scale = jacobian.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for row in 0..s {
                let fd = (plus.force[row] - minus.force[row]) / (2.0 * h);
                let analytic = jacobian[(row, col)];
                assert!(
                    (analytic - fd).abs() <= 1e-5 * scale + 1e-6 * analytic.abs(),
                    "jacobian {which} ({row}, {col}): analytic {analytic:e} vs finite difference {fd:e}"
                );
            }
        }
    }
}

#[test]
fn every_kind_of_nonlinear_force_has_the_jacobians_of_its_forces() {
    // The example engine with a speed-dependent LP turbine bearing and a 10 µm clearance in its
    // inter-shaft bearing: unbalances, a tabulated bearing, a deadband, a squeeze-film damper, a
    // rotor–rotor and a rotor–stator rub section on a flexible casing, all on S.
    let config =
        RotorConfig::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors/engine.toml"))
            .unwrap()
            .with_overrides(&[
                "lpr.bearings[lpt_bearing].speeds_rpm=[0.0, 5000.0, 10000.0]",
                "lpr.bearings[lpt_bearing].stiffness_xx_n_m=[1.0e7, 1.3e7, 1.4e7]",
                "lpr.bearings[lpt_bearing].damping_yx_n_s_m=[0.0, 50.0, 80.0]",
                "inter_shaft_bearings[inter_shaft].radial_clearance_m=1e-5",
                "inter_shaft_bearings[inter_shaft].stiffness_xy_n_m=1e6",
            ])
            .unwrap();
    let model = Model::new(&config).unwrap();
    let forces = NonlinearForces::new(&model);
    let s = forces.dofs().len();
    // Deflections of tens of µm with a pattern, so that the deadband is engaged, the damper off-centre
    // and both rub sections in contact.
    let mut q: Vec<f64> = (0..s).map(|k| 2e-5 * ((k as f64) * 2.1).sin()).collect();
    for (k, &dof) in forces.dofs().iter().enumerate() {
        let (node, kind) = model.dofs.node_dof(dof);
        // Each rub section's inner node 40 µm beyond its clearance along x.
        for rub in &model.rubs {
            if node == rub.inner_node && kind == rubsim::model::Dof::X {
                q[k] = rub.law.contact.clearance_m() + 4e-5;
            }
        }
    }
    let v: Vec<f64> = (0..s).map(|k| 0.01 * ((k as f64) * 0.7).sin()).collect();
    let a: Vec<f64> = (0..s).map(|k| 5.0 * ((k as f64) * 1.3).cos()).collect();
    let speed = 2.0 * PI * 5500.0 / 60.0;
    let rotors = RotorMotion {
        angle_rad: [0.4, -0.5],
        speed_rad_s: [speed, -1.2 * speed],
        acceleration_rad_s2: [0.0; 2],
    };
    let mut base = forces.new_evaluation();
    forces.evaluate(&rotors, &q, &v, &a, &[None, None], &mut base);
    assert!(
        base.rubs.iter().all(|r| r.in_contact),
        "{:?}",
        base.rubs.iter().map(|r| r.penetration_m).collect::<Vec<_>>()
    );
    assert!(base.dampers[0] > 0.05 && base.dampers[0] < 1.0, "damper ε {}", base.dampers[0]);
    // The deadband engaged: the link's relative displacement beyond its 10 µm.
    let link = model.supports.iter().find(|s| s.name == "inter_shaft").unwrap();
    let at = |node: usize, dof| {
        let free = model.free_dof(node, dof).unwrap();
        q[forces.dofs().iter().position(|&d| d == free).unwrap()]
    };
    let (lpr, hpr) = (link.nodes.0, link.nodes.1.unwrap());
    let relative = (at(lpr, rubsim::model::Dof::X) - at(hpr, rubsim::model::Dof::X))
        .hypot(at(lpr, rubsim::model::Dof::Y) - at(hpr, rubsim::model::Dof::Y));
    assert!(relative > 1.2e-5, "the deadband is open: {relative:e} m");
    check_jacobians(&forces, &rotors, (&q, &v, &a), &[None, None]);

    // Newton's D = ∂F/∂a + c_v ∂F/∂q̇ + c_q ∂F/∂q is written only inside the sparsity pattern (which
    // is all evaluate_newton clears): entries outside it keep what they held (NaN here), those inside
    // are the Jacobians' sum.
    let pattern = forces.pattern();
    let (c_q, c_v) = (2.5e-11, 5e-6);
    let (mut force, mut jacobian) = (vec![0.0; s], vec![f64::NAN; s * s]);
    let mut detail = (Vec::new(), Vec::new());
    forces.evaluate_newton(
        &rotors,
        &q,
        &v,
        &a,
        &[None, None],
        (c_q, c_v),
        &mut force,
        &mut jacobian,
        (&mut detail.0, &mut detail.1),
    );
    assert_eq!(force, base.force);
    let mut inside = 0;
    for (i, row) in pattern.iter().enumerate() {
        for j in 0..s {
            let d = jacobian[i * s + j];
            if row.contains(&j) {
                inside += 1;
                let expected = base.d_acceleration[(i, j)]
                    + c_v * base.d_rate[(i, j)]
                    + c_q * base.d_displacement[(i, j)];
                assert!(
                    (d - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                    "D({i}, {j}) = {d:e}, expected {expected:e}"
                );
            } else {
                assert!(d.is_nan(), "D({i}, {j}) outside the pattern was written: {d:e}");
            }
        }
    }
    assert!(inside < s * s, "a sparse pattern: {inside} of {} entries", s * s);
}

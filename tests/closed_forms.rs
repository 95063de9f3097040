//! The finite-element model against closed-form solutions: a pinned–pinned Timoshenko beam, a
//! fixed–free torsional shaft, a Jeffcott rotor, and the convergence of the mesh.

mod common;

use common::{Shaft, mass_damped_pinned_shaft, pinned_ends};
use rubsim::analysis::campbell::{CampbellSettings, campbell};
use rubsim::analysis::critical::crossings;
use rubsim::config::RotorId;
use rubsim::model::Model;
use rubsim::solve::modal::{ModalOptions, ModalProblem, ModeKind, Whirl};
use std::f64::consts::PI;

/// Frequencies (Hz) of the modes of one kind of a single shaft at standstill, ascending.
fn frequencies(shaft: &Shaft, extra: &str, kind: ModeKind) -> Vec<f64> {
    let model = Model::single_rotor(&shaft.config(extra), RotorId::Lpr).unwrap();
    let problem = ModalProblem::new(&model, &ModalOptions::default()).unwrap();
    problem.modes(0.0).unwrap().modes.iter().filter(|m| m.kind() == kind).map(|m| m.frequency_hz).collect()
}

/// Pinned–pinned Timoshenko beam, mode n (k = nπ/L): from
/// κGA(w'' − ψ') = ρAẅ and EIψ'' + κGA(w' − ψ) = ρIψ̈ with w = W sin kz, ψ = Ψ cos kz,
/// ρA·ρI ω⁴ − [κGA k² ρI + ρA (EI k² + κGA)] ω² + κGA EI k⁴ = 0; the bending mode is the lower root.
fn timoshenko_pinned_hz(shaft: &Shaft, n: usize) -> f64 {
    let k = n as f64 * PI / shaft.length_m;
    let (a, i, e, rho) =
        (shaft.area_m2(), shaft.second_moment_m4(), shaft.youngs_modulus_pa, shaft.density_kg_m3);
    let kga = shaft.shear_coefficient() * shaft.shear_modulus_pa() * a;
    let qa = rho * a * rho * i;
    let qb = kga * k * k * rho * i + rho * a * (e * i * k * k + kga);
    let qc = kga * e * i * k.powi(4);
    let omega_squared = (qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    omega_squared.sqrt() / (2.0 * PI)
}

/// Euler–Bernoulli pinned–pinned beam: ω_n = (nπ/L)² sqrt(EI/ρA).
fn euler_bernoulli_pinned_hz(shaft: &Shaft, n: usize) -> f64 {
    let k = n as f64 * PI / shaft.length_m;
    k * k
        * (shaft.youngs_modulus_pa * shaft.second_moment_m4() / (shaft.density_kg_m3 * shaft.area_m2()))
            .sqrt()
        / (2.0 * PI)
}

#[test]
fn pinned_pinned_beam_matches_timoshenko_closed_form() {
    // The specification's numpy reference: L = 2 m, D = 50 mm, 40 elements: 25.37, 101.25, 226.97 Hz (EB 25.39, 101.56, 228.50).
    let shaft = Shaft::steel(2.0, 0.05, 40);
    let lateral = frequencies(&shaft, &pinned_ends(41), ModeKind::Lateral);
    for n in 1..=3 {
        let fe = lateral[2 * (n - 1)]; // each bending mode is a degenerate x/y pair
        assert!((lateral[2 * n - 1] - fe).abs() < 1e-7 * fe, "mode {n}: x and y frequencies differ");
        let exact = timoshenko_pinned_hz(&shaft, n);
        let euler = euler_bernoulli_pinned_hz(&shaft, n);
        // 40 elements: measured 2e-6, 6e-6 and 2.5e-5 for modes 1–3.
        assert!((fe / exact - 1.0).abs() < 5e-5, "mode {n}: FE {fe} Hz vs Timoshenko {exact} Hz");
        // Shear and rotary inertia soften the beam: below Euler–Bernoulli, more so for higher modes.
        assert!(fe < euler, "mode {n}: FE {fe} Hz not below Euler–Bernoulli {euler} Hz");
        assert!((fe / euler - 1.0).abs() < 0.01 * n as f64, "mode {n}: FE {fe} vs EB {euler}");
    }
    assert!(
        (lateral[0] - 25.37).abs() < 0.01
            && (lateral[2] - 101.25).abs() < 0.01
            && (lateral[4] - 226.97).abs() < 0.01
    );
}

#[test]
fn fixed_free_torsion_matches_closed_form() {
    // f_n = (2n − 1)/(4L) · sqrt(G/ρ); the specification's numpy reference: FE 400.98 Hz against 401.0 Hz for L = 2 m.
    let shaft = Shaft::steel(2.0, 0.05, 40);
    let torsional = frequencies(&shaft, &pinned_ends(41), ModeKind::Torsional);
    let wave_speed = (shaft.shear_modulus_pa() / shaft.density_kg_m3).sqrt();
    for n in 1..=3 {
        let exact = (2 * n - 1) as f64 * wave_speed / (4.0 * shaft.length_m);
        let fe = torsional[n - 1];
        // Linear elements with consistent mass: error ≈ (k h)²/24 with k = ω/c, from above.
        let h = shaft.length_m / 40.0;
        let k = 2.0 * PI * exact / wave_speed;
        let predicted = (k * h).powi(2) / 24.0;
        assert!(fe > exact, "mode {n}: consistent-mass FE must be stiff, {fe} vs {exact}");
        assert!(((fe / exact - 1.0) / predicted - 1.0).abs() < 0.05, "mode {n}: FE {fe}, exact {exact}");
    }
    assert!((torsional[0] - 400.98).abs() < 0.01, "first torsion mode {}", torsional[0]);
}

#[test]
fn mesh_refinement_converges_at_the_expected_rates() {
    // Linear torsion elements converge as h². The bending error falls by more than 4× per halving
    // (measured: orders 3.6, 3.1, 2.5 from 4 to 32 elements, the h⁴ term of the cubic interpolation
    // giving way to a smaller h² term from the shear and rotary-inertia coupling).
    let mut bending_errors = Vec::new();
    let mut torsion_errors = Vec::new();
    for elements in [4, 8, 16, 32] {
        let shaft = Shaft::steel(2.0, 0.05, elements);
        let extra = pinned_ends(elements + 1);
        let bending = frequencies(&shaft, &extra, ModeKind::Lateral)[0];
        bending_errors.push((bending / timoshenko_pinned_hz(&shaft, 1) - 1.0).abs());
        let wave_speed = (shaft.shear_modulus_pa() / shaft.density_kg_m3).sqrt();
        let torsion = frequencies(&shaft, &extra, ModeKind::Torsional)[0];
        torsion_errors.push((torsion / (wave_speed / (4.0 * shaft.length_m)) - 1.0).abs());
    }
    for pair in bending_errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(order > 2.3, "bending convergence order {order:.2} (errors {bending_errors:?})");
    }
    assert!(bending_errors[0] / bending_errors[3] > 500.0, "bending errors {bending_errors:?}");
    assert!(bending_errors[3] < 1e-6, "bending errors {bending_errors:?}");
    for pair in torsion_errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (order - 2.0).abs() < 0.1,
            "torsion convergence order {order:.2} (errors {torsion_errors:?})"
        );
    }
}

#[test]
fn jeffcott_rotor_critical_speed() {
    // A 10 kg disk at mid-span of a light pinned shaft: ω = sqrt(k/m_eff) with the static mid-span
    // stiffness including shear, 1/k = L³/(48EI) + L/(4κGA), and Rayleigh's effective mass
    // m_eff = m + (17/35) m_shaft for the static deflection shape (its error is second order in the
    // mass ratio, 2.5e-3 here). At mid-span the disk does not tilt in the first mode, so the gyroscopic
    // moment leaves it alone: the forward critical speed is 60·f rpm.
    let mut shaft = Shaft::steel(0.8, 0.02, 16);
    shaft.density_kg_m3 = 100.0;
    let disk_mass = 10.0;
    let disk = format!(
        "[[lpr.disks]]\nnode = 9\nmass_kg = {disk_mass}\npolar_inertia_kg_m2 = 0.04\ndiametral_inertia_kg_m2 = 0.02\n"
    );
    let extra = format!("{disk}{}", pinned_ends(17));
    let (l, e, i) = (shaft.length_m, shaft.youngs_modulus_pa, shaft.second_moment_m4());
    let shear = shaft.shear_coefficient() * shaft.shear_modulus_pa() * shaft.area_m2();
    let stiffness = 1.0 / (l.powi(3) / (48.0 * e * i) + l / (4.0 * shear));
    let shaft_mass = shaft.density_kg_m3 * shaft.area_m2() * l;
    let exact_hz = (stiffness / (disk_mass + 17.0 / 35.0 * shaft_mass)).sqrt() / (2.0 * PI);

    let model = Model::single_rotor(&shaft.config(&extra), RotorId::Lpr).unwrap();
    let options = ModalOptions::default();
    let problem = ModalProblem::new(&model, &options).unwrap();
    let first = problem.frequencies_hz(0.0).unwrap()[0];
    assert!((first / exact_hz - 1.0).abs() < 1e-5, "first frequency {first} Hz vs Jeffcott {exact_hz} Hz");

    let exact_rpm = 60.0 * exact_hz;
    let diagram = campbell(&model, &CampbellSettings::new(0.0, 2.0 * exact_rpm, 9), &options).unwrap();
    let critical: Vec<_> = crossings(&problem, &diagram, RotorId::Lpr)
        .unwrap()
        .into_iter()
        .filter(|c| c.is_critical())
        .collect();
    assert_eq!(critical.len(), 1, "one forward critical speed below 2ω: {critical:?}");
    assert_eq!(critical[0].whirl(), Whirl::Forward);
    let rpm = critical[0].lpr_speed_rpm;
    assert!((rpm / exact_rpm - 1.0).abs() < 1e-5, "critical {rpm} rpm vs {exact_rpm} rpm");
}

#[test]
fn mass_proportional_damping_gives_the_damped_oscillator_roots() {
    // C = αM keeps the undamped modes: each becomes s = −α/2 ± i ω sqrt(1 − ζ²) with ζ = α/(2ω).
    // This exercises the damped (non-Hermitian) path of the solver.
    let alpha = 20.0;
    let (reference, result) = mass_damped_pinned_shaft(alpha);
    for (m, r) in result.modes.iter().zip(&reference.modes).take(8) {
        let omega = 2.0 * PI * r.frequency_hz;
        let zeta = alpha / (2.0 * omega);
        assert!((m.damping_ratio / zeta - 1.0).abs() < 1e-8, "ζ {} vs {zeta}", m.damping_ratio);
        let damped_hz = r.frequency_hz * (1.0 - zeta * zeta).sqrt();
        assert!((m.frequency_hz / damped_hz - 1.0).abs() < 1e-9, "{} Hz vs {damped_hz} Hz", m.frequency_hz);
    }
}

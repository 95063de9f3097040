//! Helpers shared by the integration tests: rotor files for single-shaft reference cases.
#![allow(dead_code)]

use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::solve::modal::{ModalOptions, ModalProblem, ModalResult};

/// A uniform steel-like shaft studied alone (as `Model::single_rotor(.., RotorId::Lpr)`).
pub struct Shaft {
    pub length_m: f64,
    pub diameter_m: f64,
    pub elements: usize,
    pub youngs_modulus_pa: f64,
    pub density_kg_m3: f64,
    pub poisson_ratio: f64,
}

impl Shaft {
    pub fn steel(length_m: f64, diameter_m: f64, elements: usize) -> Shaft {
        Shaft {
            length_m,
            diameter_m,
            elements,
            youngs_modulus_pa: 2.1e11,
            density_kg_m3: 7850.0,
            poisson_ratio: 0.3,
        }
    }

    /// A rotor file whose LPR is this shaft, with `lpr_extra` (disks, bearings, drive) appended to the
    /// `[lpr]` table. The file format needs an HPR and a rub section: a short tube around the shaft's
    /// front end, which single-rotor models leave out.
    pub fn rotor_file(&self, lpr_extra: &str) -> String {
        let seal_radius = self.diameter_m / 2.0 + 0.005;
        format!(
            r#"
speed_ratio = -1.0
[materials.shaft]
youngs_modulus_pa = {e}
density_kg_m3 = {rho}
poisson_ratio = {nu}

[lpr]
start_z_m = 0.0
[[lpr.sections]]
length_m = {length}
outer_diameter_m = {diameter}
elements = {elements}
material = "shaft"
{lpr_extra}

[hpr]
start_z_m = 0.0
[[hpr.sections]]
length_m = 0.1
outer_diameter_m = {hpr_outer}
inner_diameter_m = {hpr_inner}
elements = 2
material = "shaft"
[hpr.drive]
node = 1
kind = "fixed"

[rub]
lpr_z_m = 0.0
hpr_z_m = 0.0
clearance_m = 1e-3
seal_radius_m = {seal_radius}
seal_length_m = 0.01
seal_youngs_modulus_pa = 2.1e11
seal_poisson_ratio = 0.3
coating_youngs_modulus_pa = 1e10
coating_poisson_ratio = 0.3
friction_coefficient = 0.1
modal_penetration_m = 1e-5
"#,
            e = self.youngs_modulus_pa,
            rho = self.density_kg_m3,
            nu = self.poisson_ratio,
            length = self.length_m,
            diameter = self.diameter_m,
            elements = self.elements,
            hpr_inner = 2.0 * (seal_radius + 1e-3),
            hpr_outer = 2.0 * (seal_radius + 1e-3) + 0.02,
        )
    }

    pub fn config(&self, lpr_extra: &str) -> RotorConfig {
        RotorConfig::from_toml_str(&self.rotor_file(lpr_extra)).expect("test rotor file is valid")
    }

    /// Section properties: A, I, shear modulus G and the Hutchinson shear coefficient κ of a solid section.
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m.powi(2) / 4.0
    }
    pub fn second_moment_m4(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m.powi(4) / 64.0
    }
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }
    pub fn shear_coefficient(&self) -> f64 {
        6.0 * (1.0 + self.poisson_ratio) / (7.0 + 6.0 * self.poisson_ratio)
    }
}

/// Two bearings stiff enough to act as pins (x and y held, rotations free) at both ends of a shaft of
/// `nodes` nodes, and the torsion held at node 1 (fixed–free).
pub fn pinned_ends(nodes: usize) -> String {
    let mut text = String::from("[lpr.drive]\nnode = 1\nkind = \"fixed\"\n");
    for node in [1, nodes] {
        text +=
            &format!("[[lpr.bearings]]\nnode = {node}\nstiffness_xx_n_m = 1e13\nstiffness_yy_n_m = 1e13\n");
    }
    text
}

/// The modes at rest of a pinned–pinned steel shaft (2 m, 50 mm, 20 elements) undamped, and damped
/// by C = α M, which keeps the undamped mode shapes: the reference cases of mass-proportional
/// damping. Returns (undamped, damped).
pub fn mass_damped_pinned_shaft(alpha_1_s: f64) -> (ModalResult, ModalResult) {
    let shaft = Shaft::steel(2.0, 0.05, 20);
    let undamped_config = shaft.config(&pinned_ends(21));
    let mut damped_config = undamped_config.clone();
    damped_config.damping.mass_proportional_1_s = alpha_1_s;
    let undamped = Model::single_rotor(&undamped_config, RotorId::Lpr).unwrap();
    let damped = Model::single_rotor(&damped_config, RotorId::Lpr).unwrap();
    let reference = ModalProblem::new(&undamped, &ModalOptions::default()).unwrap().modes(0.0).unwrap();
    let options = ModalOptions::without_rub(true);
    (reference, ModalProblem::new(&damped, &options).unwrap().modes(0.0).unwrap())
}

/// Complex amplitudes X of the steady unbalance response of the linear model, one per exciting rotor:
/// (K − Ω²M + iΩ C_t) X = F with Ω the rotor's signed speed, so that q(t) = Re(X e^{iΩt}). K and C
/// are taken at the speeds (speed-dependent bearings, squeeze-film dampers' centred coefficients);
/// C includes the modal damping ratios' C_m.
pub fn harmonic_response(model: &Model, spin: [f64; 2]) -> [(f64, Vec<faer::c64>); 2] {
    use faer::{Mat, c64};
    use rubsim::model::Dof;
    let n = model.dof_count();
    let (stiffness, damping) = (model.stiffness_at(spin), model.damping_at(spin));
    let modal_damping = rubsim::solve::modal_damping::ModalDamping::of(model)
        .unwrap()
        .map_or_else(|| Mat::zeros(n, n), |m| m.factor().to_dense());
    [RotorId::Lpr, RotorId::Hpr].map(|rotor| {
        let omega = spin[rotor.index()];
        let dynamic = Mat::<c64>::from_fn(n, n, |i, j| {
            let damping = damping[(i, j)]
                + modal_damping[(i, j)]
                + spin[0] * model.gyroscopic_lpr[(i, j)]
                + spin[1] * model.gyroscopic_hpr[(i, j)];
            c64::new(stiffness[(i, j)] - omega * omega * model.mass[(i, j)], omega * damping)
        });
        let mut force = Mat::<c64>::zeros(n, 1);
        for disk in model.disks.iter().filter(|d| d.rotor == rotor) {
            let amplitude = disk.unbalance_kg_m * omega * omega;
            let phase = c64::new(disk.unbalance_phase_rad.cos(), disk.unbalance_phase_rad.sin());
            force[(model.free_dof(disk.node, Dof::X).unwrap(), 0)] += phase * amplitude;
            force[(model.free_dof(disk.node, Dof::Y).unwrap(), 0)] += phase * c64::new(0.0, -amplitude);
        }
        use faer::linalg::solvers::Solve;
        let x = dynamic.partial_piv_lu().solve(&force);
        (omega, (0..n).map(|i| x[(i, 0)]).collect())
    })
}

/// Complex amplitude at `omega` of samples x(t_k) covering whole periods: (2/N) Σ x e^{−iΩt}.
pub fn amplitude_at(samples: &[(f64, f64)], omega: f64) -> faer::c64 {
    use faer::c64;
    let sum: c64 = samples.iter().map(|&(t, x)| c64::new((omega * t).cos(), -(omega * t).sin()) * x).sum();
    sum * (2.0 / samples.len() as f64)
}

/// One disk DOF's steady response at one exciting rotor's speed Ω: the time integration's complex
/// amplitude and the harmonic solution's.
pub struct HarmonicComparison {
    pub dof: usize,
    pub omega_rad_s: f64,
    pub measured: faer::c64,
    pub expected: faer::c64,
}

impl HarmonicComparison {
    pub fn relative_error(&self) -> f64 {
        (self.measured - self.expected).norm() / self.expected.norm()
    }

    /// Fails, naming the DOF, the speed and both amplitudes (and `context`), unless the measured
    /// amplitude is within `tolerance` of the harmonic one, relatively.
    pub fn assert_within(&self, tolerance: f64, context: &str) {
        assert!(
            self.relative_error() < tolerance,
            "{context}DOF {} at {:.1} rad/s: time integration {:.4e} vs harmonic {:.4e} ({:.2e})",
            self.dof,
            self.omega_rad_s,
            self.measured,
            self.expected,
            self.relative_error()
        );
    }
}

/// Starts `newmark` (of `model`) on the harmonic solution at `spin` ([`harmonic_response`]),
/// integrates `revolutions` LPR revolutions at 512 steps each, and compares every disk's x and y over
/// the last `window` revolutions with the harmonic amplitudes at both rotors' speeds. `window` must
/// span whole common periods of the two lines (5 LPR revolutions at |λ| = 6/5).
pub fn follow_the_harmonic_solution(
    model: &Model,
    newmark: &mut rubsim::solve::newmark::Newmark,
    spin: [f64; 2],
    revolutions: usize,
    window: usize,
) -> Vec<HarmonicComparison> {
    use faer::c64;
    use rubsim::model::Dof;
    let [(w_l, x_l), (w_h, x_h)] = harmonic_response(model, spin);
    let n = model.dof_count();
    let mut state = newmark.state_at_rest(0.0, spin).unwrap();
    state.q = (0..n).map(|i| (x_l[i] + x_h[i]).re).collect();
    state.v = (0..n).map(|i| (x_l[i] * c64::new(0.0, w_l) + x_h[i] * c64::new(0.0, w_h)).re).collect();
    newmark.initialize(&mut state).unwrap();
    let per_revolution = 512;
    let dt = std::f64::consts::TAU / w_l / per_revolution as f64;
    let watched: Vec<usize> = model
        .disks
        .iter()
        .flat_map(|d| [Dof::X, Dof::Y].map(|dof| model.free_dof(d.node, dof).unwrap()))
        .collect();
    let mut samples: Vec<Vec<(f64, f64)>> = vec![Vec::new(); watched.len()];
    for step in 0..revolutions * per_revolution {
        newmark.step(&mut state, dt, spin).unwrap();
        if step >= (revolutions - window) * per_revolution {
            for (k, &dof) in watched.iter().enumerate() {
                samples[k].push((state.time_s, state.q[dof]));
            }
        }
    }
    watched
        .iter()
        .zip(&samples)
        .flat_map(|(&dof, samples)| {
            [(w_l, x_l[dof]), (w_h, x_h[dof])].map(|(omega_rad_s, expected)| HarmonicComparison {
                dof,
                omega_rad_s,
                measured: amplitude_at(samples, omega_rad_s),
                expected,
            })
        })
        .collect()
}

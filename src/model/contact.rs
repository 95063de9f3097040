//! The normal contact force of a rub section against its penetration δ ([`ContactLaw`]): Liu et al.'s
//! cylindrical law (docs/physics.md section 5.2), a linear spring or a Hertzian power law. Its tangent
//! stiffness is the rub spring of the modal analysis (section 5).
//!
//! Internal contact of the LPR seal (radius R_L) inside the coated HPR bore (R_H = R_L + ΔR), axial
//! contact length L, penetration δ = r − ΔR where r is the relative radial displacement of the rub nodes:
//!
//! ```text
//! F_n(δ) = (π/2) E* L δ sqrt(δ / (2(ΔR + δ)))                   δ > 0, else 0
//! 1/E*   = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂                           (seal 1, coating 2)
//! dF_n/dδ = (π/8) E* L sqrt(2δ (3ΔR + 2δ)² / (ΔR + δ)³)
//! ```
//! (C.-S. Liu, K. Zhang, R. Yang, Mech. Mach. Theory 42 (2007) 183–197, as reviewed by Pereira,
//! Ramalho & Ambrósio, Nonlinear Dyn. 63 (2011) 681–697.)
//!
//! ```
//! use rubsim::model::contact::LiuContact;
//! let contact = LiuContact::new(2.1e11, 0.3, 1.0e10, 0.3, 0.010, 1.2e-4);
//! // docs/physics.md section 5.2: about 4.7e7 N/m at 10 µm for the default rotor.
//! let k = contact.tangent_stiffness_n_m(1e-5);
//! assert!((k / 4.72e7 - 1.0).abs() < 0.01);
//! assert_eq!(contact.normal_force_n(-1e-6), 0.0);
//! ```

use std::f64::consts::PI;

/// Liu's cylindrical contact law for one seal/coating pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiuContact {
    /// Effective modulus E*, Pa.
    pub effective_modulus_pa: f64,
    /// Axial contact length L, m.
    pub length_m: f64,
    /// Radial clearance ΔR, m.
    pub clearance_m: f64,
}

impl LiuContact {
    /// From the two materials (seal 1, coating 2), the contact length and the clearance.
    pub fn new(
        seal_youngs_modulus_pa: f64,
        seal_poisson_ratio: f64,
        coating_youngs_modulus_pa: f64,
        coating_poisson_ratio: f64,
        length_m: f64,
        clearance_m: f64,
    ) -> LiuContact {
        let compliance = (1.0 - seal_poisson_ratio.powi(2)) / seal_youngs_modulus_pa
            + (1.0 - coating_poisson_ratio.powi(2)) / coating_youngs_modulus_pa;
        LiuContact { effective_modulus_pa: 1.0 / compliance, length_m, clearance_m }
    }

    /// Normal contact force F_n(δ), N; zero when there is no penetration.
    pub fn normal_force_n(&self, penetration_m: f64) -> f64 {
        if penetration_m <= 0.0 {
            return 0.0;
        }
        let delta = penetration_m;
        0.5 * PI
            * self.effective_modulus_pa
            * self.length_m
            * delta
            * (delta / (2.0 * (self.clearance_m + delta))).sqrt()
    }

    /// Tangent stiffness dF_n/dδ, N/m; zero when there is no penetration.
    pub fn tangent_stiffness_n_m(&self, penetration_m: f64) -> f64 {
        if penetration_m <= 0.0 {
            return 0.0;
        }
        let (delta, gap) = (penetration_m, self.clearance_m);
        PI / 8.0
            * self.effective_modulus_pa
            * self.length_m
            * (2.0 * delta * (3.0 * gap + 2.0 * delta).powi(2) / (gap + delta).powi(3)).sqrt()
    }
}

/// The normal force law of a rub section, with its clearance ΔR.
///
/// ```text
/// Liu:     F = (π/2) E* L δ sqrt(δ / (2(ΔR + δ)))
/// Linear:  F = k δ
/// Power:   F = K δ^n          (n = 3/2: Hertz; with hysteresis damping, Lankarani–Nikravesh)
/// ```
/// all for δ > 0, else 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactLaw {
    Liu(LiuContact),
    Linear {
        stiffness_n_m: f64,
        clearance_m: f64,
    },
    /// `stiffness` K in N/m^n.
    Power {
        stiffness: f64,
        exponent: f64,
        clearance_m: f64,
    },
}

impl ContactLaw {
    /// Radial clearance ΔR, m.
    pub fn clearance_m(&self) -> f64 {
        match *self {
            ContactLaw::Liu(liu) => liu.clearance_m,
            ContactLaw::Linear { clearance_m, .. } | ContactLaw::Power { clearance_m, .. } => clearance_m,
        }
    }

    /// Normal force F(δ), N; zero when there is no penetration.
    pub fn normal_force_n(&self, penetration_m: f64) -> f64 {
        if penetration_m <= 0.0 {
            return 0.0;
        }
        match *self {
            ContactLaw::Liu(liu) => liu.normal_force_n(penetration_m),
            ContactLaw::Linear { stiffness_n_m, .. } => stiffness_n_m * penetration_m,
            ContactLaw::Power { stiffness, exponent, .. } => stiffness * penetration_m.powf(exponent),
        }
    }

    /// Tangent stiffness dF/dδ, N/m; zero when there is no penetration.
    pub fn tangent_stiffness_n_m(&self, penetration_m: f64) -> f64 {
        if penetration_m <= 0.0 {
            return 0.0;
        }
        match *self {
            ContactLaw::Liu(liu) => liu.tangent_stiffness_n_m(penetration_m),
            ContactLaw::Linear { stiffness_n_m, .. } => stiffness_n_m,
            ContactLaw::Power { stiffness, exponent, .. } => {
                stiffness * exponent * penetration_m.powf(exponent - 1.0)
            }
        }
    }
}

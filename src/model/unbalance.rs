//! Unbalance forces coupled to torsion (docs/physics.md section 4).
//!
//! A point mass m_u at eccentricity e on a disk turns with the disk: its angle is
//! ψ = Θ(t) + φ + θz, where Θ = ∫Ω dt is the rotor's rigid rotation (signed: the counter-rotating HPR
//! turns about −z), φ the unbalance phase and θz the disk's twist. Lagrange's equations for
//! (x + e cos ψ, y + e sin ψ) give, with w = Ω + θ̇z and α = Ω̇ + θ̈z,
//!
//! ```text
//! F_x = m_u e (w² cos ψ + α sin ψ)
//! F_y = m_u e (w² sin ψ − α cos ψ)
//! T_z = m_u e (ẍ sin ψ − ÿ cos ψ)          (torque on θz; the m_u e² ψ̈ term is dropped:
//!                                           m_u e² ≪ I_p and only m_u e is known)
//! ```
//! The torque is the reaction of the disk's lateral acceleration on the unbalance: through it the
//! lateral vibration drives the torsion even without rub. It can be switched off.
//!
//! ```
//! use rubsim::model::unbalance::{Unbalance, DiskMotion};
//! let unbalance = Unbalance { mass_eccentricity_kg_m: 1e-4, phase_rad: 0.0 };
//! let motion = DiskMotion { rotor_angle_rad: 0.0, rotor_speed_rad_s: 500.0, ..Default::default() };
//! let f = unbalance.evaluate(&motion, true);
//! assert!((f.force_n[0] - 1e-4 * 500.0 * 500.0).abs() < 1e-9); // m e Ω² along the unbalance
//! ```

use nalgebra::SMatrix;

/// One unbalance, on one disk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unbalance {
    /// m_u e, kg·m.
    pub mass_eccentricity_kg_m: f64,
    /// φ, rad.
    pub phase_rad: f64,
}

/// The motion of the disk the unbalance sits on.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiskMotion {
    /// Θ, rad (signed).
    pub rotor_angle_rad: f64,
    /// Ω, rad/s (signed).
    pub rotor_speed_rad_s: f64,
    /// Ω̇, rad/s².
    pub rotor_acceleration_rad_s2: f64,
    /// θz, θ̇z, θ̈z of the disk.
    pub twist_rad: f64,
    pub twist_rate_rad_s: f64,
    pub twist_acceleration_rad_s2: f64,
    /// ẍ, ÿ of the disk centre, m/s².
    pub acceleration_m_s2: [f64; 2],
}

/// Generalized forces `[F_x, F_y, T_z]` on `[x, y, θz]` of the disk, with their derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct UnbalanceForce {
    pub force_n: [f64; 2],
    pub torque_n_m: f64,
    /// ∂[F_x, F_y, T_z]/∂[x, y, θz].
    pub d_displacement: SMatrix<f64, 3, 3>,
    /// ∂[F_x, F_y, T_z]/∂[ẋ, ẏ, θ̇z].
    pub d_rate: SMatrix<f64, 3, 3>,
    /// ∂[F_x, F_y, T_z]/∂[ẍ, ÿ, θ̈z].
    pub d_acceleration: SMatrix<f64, 3, 3>,
}

impl UnbalanceForce {
    pub fn generalized_forces(&self) -> [f64; 3] {
        [self.force_n[0], self.force_n[1], self.torque_n_m]
    }
}

impl Unbalance {
    /// Forces at one instant; `with_torque` includes T_z.
    pub fn evaluate(&self, motion: &DiskMotion, with_torque: bool) -> UnbalanceForce {
        let me = self.mass_eccentricity_kg_m;
        let psi = motion.rotor_angle_rad + self.phase_rad + motion.twist_rad;
        let (sin, cos) = psi.sin_cos();
        let w = motion.rotor_speed_rad_s + motion.twist_rate_rad_s;
        let alpha = motion.rotor_acceleration_rad_s2 + motion.twist_acceleration_rad_s2;
        let fx = me * (w * w * cos + alpha * sin);
        let fy = me * (w * w * sin - alpha * cos);
        let [ax, ay] = motion.acceleration_m_s2;

        let mut d_displacement = SMatrix::<f64, 3, 3>::zeros();
        let mut d_rate = SMatrix::<f64, 3, 3>::zeros();
        let mut d_acceleration = SMatrix::<f64, 3, 3>::zeros();
        // ∂/∂θz: ∂F_x/∂ψ = −F_y, ∂F_y/∂ψ = F_x.
        d_displacement[(0, 2)] = -fy;
        d_displacement[(1, 2)] = fx;
        d_rate[(0, 2)] = 2.0 * me * w * cos;
        d_rate[(1, 2)] = 2.0 * me * w * sin;
        d_acceleration[(0, 2)] = me * sin;
        d_acceleration[(1, 2)] = -me * cos;

        let mut torque = 0.0;
        if with_torque {
            torque = me * (ax * sin - ay * cos);
            d_displacement[(2, 2)] = me * (ax * cos + ay * sin);
            d_acceleration[(2, 0)] = me * sin;
            d_acceleration[(2, 1)] = -me * cos;
        }
        UnbalanceForce { force_n: [fx, fy], torque_n_m: torque, d_displacement, d_rate, d_acceleration }
    }
}

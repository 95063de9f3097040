//! Rub forces: a normal contact force, Coulomb friction and the friction torques on both bodies
//! (docs/physics.md section 5.4), with their Jacobians for Newton's method.
//!
//! With p the inner body's rub node (the LPR seal, or a rotor inside a casing) and h the outer one's
//! (the HPR bore, or the casing ring, which neither spins nor twists: Ω_H = θ̇z_h = 0):
//!
//! ```text
//! d = (x_p − x_h, y_p − y_h),   r = |d|,   δ = r − ΔR,   n = d/r,   t = (−n_y, n_x)
//! v_slip = ḋ·t + (Ω_L + θ̇z_p) R_L − (Ω_H + θ̇z_h) R_H        (inner surface relative to outer surface)
//! s = tanh(v_slip / v_ε)                                   (regularised sign of the slip)
//! F_n = F(δ) · [1 + 3(1 − c_e²)/4 · δ̇/δ̇⁻]                   (the bracket only with hysteresis damping)
//! f_p = −F_n n − μ F_n s t,   f_h = −f_p                   (forces on the nodes, x and y)
//! T_p = −μ F_n R_L s,   T_h = +μ F_n R_H s                  (torques about +z on θz_p and θz_h)
//! ```
//! F(δ) is Liu's cylindrical law, a linear spring or a Hertzian power law ([`ContactLaw`]). In
//! counter-rotation (Ω_H < 0) the slip is about Ω_L (R_L + |λ| R_H) > 0 and never reverses: both
//! torques brake their shaft (T_p < 0 against the LPR's +z spin, T_h > 0 against the HPR's −z spin).
//! The tanh regularisation only matters near zero slip (co-rotation, or a rotor rolling on its
//! casing in dry-friction backward whirl).
//!
//! ```
//! use rubsim::model::{contact::{ContactLaw, LiuContact}, rub::{RubLaw, RubKinematics}};
//! let law = RubLaw {
//!     contact: ContactLaw::Liu(LiuContact::new(2.1e11, 0.3, 1.0e10, 0.3, 0.010, 1.2e-4)),
//!     seal_radius_m: 0.02988,
//!     friction_coefficient: 0.1,
//!     slip_regularisation_m_s: 1e-3,
//!     hysteresis: None,
//!     penetration_limit_m: 1e-3,
//! };
//! // LPR centre 0.13 mm off the HPR's along +x: 10 µm penetration.
//! let motion = RubKinematics {
//!     inner_speed_rad_s: 500.0,
//!     outer_speed_rad_s: -600.0,
//!     displacement_m: [1.3e-4, 0.0],
//!     ..Default::default()
//! };
//! let rub = law.evaluate(&motion, None);
//! assert!(rub.in_contact && rub.force_on_inner_n[0] < 0.0); // pushed back towards the HPR axis
//! assert!(rub.torque_on_inner_n_m < 0.0 && rub.torque_on_outer_n_m > 0.0); // both shafts braked
//! ```

use super::contact::ContactLaw;
use nalgebra::{Matrix2, SMatrix, Vector2};

/// Lankarani–Nikravesh hysteresis damping of the normal force (off by default; not in the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hysteresis {
    /// Coefficient of restitution c_e in [0, 1).
    pub restitution: f64,
}

impl Hysteresis {
    /// Approach speeds below this are raised to it, m/s: the factor δ̇/δ̇⁻ would blow up for a grazing
    /// contact that begins with almost no radial speed.
    pub const MIN_APPROACH_SPEED_M_S: f64 = 1e-4;
}

/// The rub law of one seal/coating pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RubLaw {
    pub contact: ContactLaw,
    /// Radius R_L of the inner body's contact surface (the LPR seal, or the rotor against a casing),
    /// m; the outer surface (the coated HPR bore, or the casing ring) is R_H = R_L + ΔR.
    pub seal_radius_m: f64,
    pub friction_coefficient: f64,
    /// v_ε of the regularised sign tanh(v_slip / v_ε), m/s.
    pub slip_regularisation_m_s: f64,
    pub hysteresis: Option<Hysteresis>,
    /// Largest penetration the law is trusted at, m: the integrator refuses a step that goes deeper.
    pub penetration_limit_m: f64,
}

/// The motion the rub law needs: relative lateral motion of the rub nodes, their twist rates and the
/// signed spins of the two bodies. The inner body is the LPR seal (rotor–rotor) or the rotor
/// (rotor–stator); the outer one the HPR bore or the casing, which neither spins nor twists.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RubKinematics {
    /// d = (x_p − x_h, y_p − y_h), m.
    pub displacement_m: [f64; 2],
    /// ḋ, m/s.
    pub velocity_m_s: [f64; 2],
    /// θ̇z of the inner and of the outer rub node, rad/s.
    pub twist_rate_rad_s: [f64; 2],
    pub inner_speed_rad_s: f64,
    pub outer_speed_rad_s: f64,
}

/// Forces, contact state and Jacobians at one instant.
///
/// The Jacobians are over the generalized forces `[f_p,x, f_p,y, T_p, f_h,x, f_h,y, T_h]` with respect
/// to `[x_p, y_p, θz_p, x_h, y_h, θz_h]` (displacements) and to their rates.
#[derive(Debug, Clone, PartialEq)]
pub struct RubResponse {
    pub in_contact: bool,
    /// δ = r − ΔR (negative: open clearance), m.
    pub penetration_m: f64,
    /// r = |d|, m.
    pub radial_displacement_m: f64,
    /// d·n per unit time: the radial approach speed, m/s.
    pub radial_speed_m_s: f64,
    pub normal_force_n: f64,
    /// μ F_n s (signed along t), N.
    pub friction_force_n: f64,
    pub slip_speed_m_s: f64,
    pub force_on_inner_n: [f64; 2],
    pub torque_on_inner_n_m: f64,
    pub torque_on_outer_n_m: f64,
    /// ∂(forces)/∂(displacements).
    pub stiffness: SMatrix<f64, 6, 6>,
    /// ∂(forces)/∂(rates).
    pub damping: SMatrix<f64, 6, 6>,
}

impl RubResponse {
    /// The force on the outer node, equal and opposite to the inner one's.
    pub fn force_on_outer_n(&self) -> [f64; 2] {
        [-self.force_on_inner_n[0], -self.force_on_inner_n[1]]
    }

    /// `[f_p,x, f_p,y, T_p, f_h,x, f_h,y, T_h]`.
    pub fn generalized_forces(&self) -> [f64; 6] {
        let [fx, fy] = self.force_on_inner_n;
        [fx, fy, self.torque_on_inner_n_m, -fx, -fy, self.torque_on_outer_n_m]
    }
}

impl RubLaw {
    /// R_H, m.
    pub fn bore_radius_m(&self) -> f64 {
        self.seal_radius_m + self.contact.clearance_m()
    }

    /// The slip speed v_slip at `motion` (defined whenever the rub nodes are off-centre, in contact or
    /// not), m/s.
    pub fn slip_speed_m_s(&self, motion: &RubKinematics) -> Option<f64> {
        let d = Vector2::from(motion.displacement_m);
        let r = d.norm();
        if r == 0.0 {
            return None;
        }
        Some(self.slip_along(motion, Vector2::new(-d.y / r, d.x / r)))
    }

    /// v_slip = ḋ·t + (Ω_L + θ̇z_p) R_L − (Ω_H + θ̇z_h) R_H, for the unit tangent `t`.
    fn slip_along(&self, motion: &RubKinematics, t: Vector2<f64>) -> f64 {
        let [twist_rate_l, twist_rate_h] = motion.twist_rate_rad_s;
        Vector2::from(motion.velocity_m_s).dot(&t)
            + (motion.inner_speed_rad_s + twist_rate_l) * self.seal_radius_m
            - (motion.outer_speed_rad_s + twist_rate_h) * self.bore_radius_m()
    }

    /// Forces and Jacobians. `approach_speed_m_s` is δ̇⁻, the radial speed when the current contact
    /// began (used only with hysteresis).
    pub fn evaluate(&self, motion: &RubKinematics, approach_speed_m_s: Option<f64>) -> RubResponse {
        let d = Vector2::from(motion.displacement_m);
        let d_dot = Vector2::from(motion.velocity_m_s);
        let r = d.norm();
        let penetration = r - self.contact.clearance_m();
        let mut response = RubResponse {
            in_contact: false,
            penetration_m: penetration,
            radial_displacement_m: r,
            radial_speed_m_s: if r > 0.0 { d.dot(&d_dot) / r } else { 0.0 },
            normal_force_n: 0.0,
            friction_force_n: 0.0,
            slip_speed_m_s: 0.0,
            force_on_inner_n: [0.0; 2],
            torque_on_inner_n_m: 0.0,
            torque_on_outer_n_m: 0.0,
            stiffness: SMatrix::zeros(),
            damping: SMatrix::zeros(),
        };
        if penetration <= 0.0 {
            return response; // r > ΔR > 0 below, so n is defined
        }

        let n = d / r;
        let t = Vector2::new(-n.y, n.x);
        let (r_l, r_h, mu) = (self.seal_radius_m, self.bore_radius_m(), self.friction_coefficient);

        // Normal force F = Liu(δ)·h(δ̇) and its gradients with respect to d and ḋ.
        let elastic = self.contact.normal_force_n(penetration);
        let elastic_slope = self.contact.tangent_stiffness_n_m(penetration);
        let radial_speed = response.radial_speed_m_s;
        let (mut force, mut force_d, mut force_v) = (elastic, elastic_slope * n, Vector2::zeros());
        if let Some(hysteresis) = self.hysteresis {
            let approach = approach_speed_m_s.unwrap_or(radial_speed).max(Hysteresis::MIN_APPROACH_SPEED_M_S);
            let c = 3.0 * (1.0 - hysteresis.restitution.powi(2)) / 4.0 / approach;
            let factor = 1.0 + c * radial_speed;
            if factor <= 0.0 {
                // Separating faster than the damping allows: the bodies do not pull on each other.
                response.in_contact = true;
                return response;
            }
            force = elastic * factor;
            // δ̇ = ḋ·n: ∂δ̇/∂d = (ḋ·t) t / r, ∂δ̇/∂ḋ = n.
            force_d = elastic_slope * factor * n + elastic * c * d_dot.dot(&t) / r * t;
            force_v = elastic * c * n;
        }

        // Slip and its regularised sign.
        let slip = self.slip_along(motion, t);
        let v_eps = self.slip_regularisation_m_s;
        let s = (slip / v_eps).tanh();
        let s_slope = (1.0 - s * s) / v_eps;
        // ∂t/∂d = −n tᵀ/r, so ∂v_slip/∂d = −(ḋ·n) t/r; ∂v_slip/∂ḋ = t; ∂v_slip/∂θ̇z = (R_L, −R_H).
        let slip_d = -(d_dot.dot(&n)) / r * t;
        let slip_v = t;

        // f_p = −F n − μ F s t.
        let f = -force * n - mu * force * s * t;
        // ∂n/∂d = t tᵀ/r (= (I − n nᵀ)/r), ∂t/∂d = −n tᵀ/r.
        let dn_dd = t * t.transpose() / r;
        let dt_dd = -(n * t.transpose()) / r;
        let df_dd: Matrix2<f64> = -(n * force_d.transpose())
            - force * dn_dd
            - mu * (s * t * force_d.transpose()
                + force * s_slope * t * slip_d.transpose()
                + force * s * dt_dd);
        let df_dv: Matrix2<f64> = -(n * force_v.transpose())
            - mu * (s * t * force_v.transpose() + force * s_slope * t * slip_v.transpose());
        let df_dtwist = -mu * force * s_slope * t; // ∂f_p/∂v_slip; times ∂v_slip/∂θ̇z below

        // T_p = R_L·(−μ F s) and T_h = −R_H·(−μ F s): gradients of (−μ F s).
        let torque_grad_d = -mu * (s * force_d + force * s_slope * slip_d);
        let torque_grad_v = -mu * (s * force_v + force * s_slope * slip_v);
        let torque_twist = -mu * force * s_slope; // ∂(−μ F s)/∂v_slip

        response.in_contact = true;
        response.normal_force_n = force;
        response.friction_force_n = mu * force * s;
        response.slip_speed_m_s = slip;
        response.force_on_inner_n = [f.x, f.y];
        response.torque_on_inner_n_m = -mu * force * r_l * s;
        response.torque_on_outer_n_m = mu * force * r_h * s;

        // Assemble the 6×6 Jacobians. Columns: d = q_p − q_h, so ∂/∂q_h = −∂/∂d; rows for the outer
        // node's force are the negated inner rows; torque rows scale by −R_L (inner) and +R_H (outer).
        let twist_slope = [r_l, -r_h]; // ∂v_slip/∂θ̇z_p, ∂v_slip/∂θ̇z_h
        let (k, c) = (&mut response.stiffness, &mut response.damping);
        for (row_sign, row0) in [(1.0, 0usize), (-1.0, 3)] {
            for (col_sign, col0) in [(1.0, 0usize), (-1.0, 3)] {
                for i in 0..2 {
                    for j in 0..2 {
                        k[(row0 + i, col0 + j)] = row_sign * col_sign * df_dd[(i, j)];
                        c[(row0 + i, col0 + j)] = row_sign * col_sign * df_dv[(i, j)];
                    }
                }
            }
            for (twist_col, slope) in [(2usize, twist_slope[0]), (5, twist_slope[1])] {
                for i in 0..2 {
                    c[(row0 + i, twist_col)] = row_sign * df_dtwist[i] * slope;
                }
            }
        }
        for (row, radius) in [(2usize, r_l), (5, -r_h)] {
            // T_p = R_L·(−μ F s), T_h = −R_H·(−μ F s)
            for (col_sign, col0) in [(1.0, 0usize), (-1.0, 3)] {
                for j in 0..2 {
                    k[(row, col0 + j)] = radius * col_sign * torque_grad_d[j];
                    c[(row, col0 + j)] = radius * col_sign * torque_grad_v[j];
                }
            }
            c[(row, 2)] = radius * torque_twist * twist_slope[0];
            c[(row, 5)] = radius * torque_twist * twist_slope[1];
        }
        response
    }
}

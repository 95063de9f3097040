//! Squeeze-film damper: the force of a short, open-ended, isoviscous oil film on a non-spinning
//! journal, its exact Jacobians for Newton's method, and the linear coefficients of a modal analysis.
//!
//! The journal (the outer ring of a rolling bearing, kept from turning) whirls inside a housing with
//! radial clearance c; the oil fills that clearance over a land of length L at radius R. The centring
//! spring that carries the journal (squirrel cage, O-rings) acts in parallel as a linear bearing
//! stiffness, which the assembly adds: it is not part of this module.
//!
//! Assumptions: laminar flow, constant viscosity μ, no fluid inertia, c ≪ R, a short land (L/D ≲ 0.5:
//! the circumferential pressure flow is neglected), ambient pressure p = 0 at both ends z = ±L/2, and
//! no journal spin. With the journal centre at (x, y) from the housing's, θ measured from +x towards +y:
//!
//! ```text
//! h(θ) = c − x cosθ − y sinθ,   ∂h/∂t = −(ẋ cosθ + ẏ sinθ)                     film thickness
//! ∂z(h³ ∂z p) = 12 μ ∂h/∂t   ⇒   p = (6μ/h³)(ẋ cosθ + ẏ sinθ)(L²/4 − z²)         Reynolds, short land
//! F = −R ∫_Θ ∫ p (cosθ, sinθ) dz dθ = −μRL³ ∫_Θ (ẋ cosθ + ẏ sinθ)(cosθ, sinθ) / h³ dθ
//! ```
//! [`Film::Full`] keeps the whole circle Θ = [0, 2π), negative pressures included. [`Film::Cavitated`]
//! is Gümbel's π film: the oil cannot hold the negative pressure, which is set to zero; what is left is
//! the half circle the journal moves towards, Θ = (φ_v − π/2, φ_v + π/2), φ_v = atan2(ẏ, ẋ).
//!
//! In the journal's polar frame (e = εc at angle φ, e_r = (cosφ, sinφ), e_t = (−sinφ, cosφ), the
//! velocity split into v_r = v·e_r and v_t = v·e_t, ψ = θ − φ, u = 1 − ε cosψ, s = √(1 − ε²)) and with
//! the film's damping scale k = μRL³/c³ (N·s/m):
//!
//! ```text
//! (F_r, F_t) = −k M (v_r, v_t),   M = [I_cc I_cs; I_cs I_ss],   I_ab = ∫ a b / u³ dψ,   a, b ∈ {cosψ, sinψ}
//! ```
//! Jacobians, the exact derivatives of the force returned, with Q = [e_r e_t]:
//!
//! ```text
//! ∂F/∂(ẋ, ẏ) = −k Q M Qᵀ                    (symmetric, negative definite; F = (∂F/∂v) v)
//! ∂F/∂(x, y) = −(3k/c) Q N Qᵀ,   N_ab = ∫ (v_r cosψ + v_t sinψ) a b / u⁴ dψ
//! ```
//! The π film's arc turns with the direction of the velocity, but its ends add nothing to the
//! derivatives: the integrand is proportional to ẋ cosθ + ẏ sinθ, which vanishes there. The arc does
//! not depend on the position at all, so ∂F/∂(x, y) only differentiates 1/h³ (∂h/∂x = −cosθ).
//!
//! Sommerfeld's substitution cosγ = (cosψ − ε)/u, sinγ = s sinψ/u, dψ/u = dγ/s turns the seven
//! integrands into trigonometric polynomials of degree 2 and 3 in γ (C = cosγ, S = sinγ, W = C + ε):
//!
//! ```text
//! I_cc = ∫W² dγ/s⁵    I_cs = ∫S W dγ/s⁴    I_ss = ∫S² dγ/s³
//! ∫cos³ψ/u⁴ dψ = ∫W³ dγ/s⁷    ∫cos²ψ sinψ/u⁴ dψ = ∫W² S dγ/s⁶
//! ∫cosψ sin²ψ/u⁴ dψ = ∫W S² dγ/s⁵    ∫sin³ψ/u⁴ dψ = ∫S³ dγ/s⁴
//! γ(ψ) = ψ + 2 atan(ε sinψ / (1 + s − ε cosψ))             continuous and increasing in ψ
//! ```
//! Over the full film they close: I_cc = π(1 + 2ε²)/s⁵, I_cs = 0, I_ss = π/s³, ∫cos³ψ/u⁴ =
//! πε(3 + 2ε²)/s⁷, ∫cosψ sin²ψ/u⁴ = πε/s⁵, the odd ones 0. On a forward circular orbit (v_r = 0,
//! v_t = eω) the π film spans ψ ∈ (0, π) and gives F_r = −2kcω ε²/s⁴ (inward), F_t = −πkcω ε/(2s³).
//!
//! Over the π film's arc the polynomials are integrated by a 20-point Gauss–Legendre rule in
//! β = γ − π, with W = 2 sin²(β/2) − (1 − ε). The rule's remainder, at most
//! (b − a)^(2n+1) (n!)⁴ / ((2n + 1)((2n)!)³) · 8·3^(2n) for an arc b − a ≤ 2π, is below 1e-19 and
//! falls as (b − a)^41 where the arc is short in β (over the thick film, where the integrals are
//! small): the result is exact to rounding for every ε < 1 (a few 1e-14 relative at ε = 0.999). The
//! elementary antiderivatives would be exact too, but they cancel: over the thick film (γ near π) W
//! is O(s²) and S is O(s) while the terms of the antiderivative are O(1), which leaves about 1e-11 of
//! the Jacobian at ε = 0.95. A Gauss rule in ψ would have to resolve the peak of 1/u³ at the thinnest
//! film, some sixty points for 1e-10 at ε = 0.95 and more nearer the wall.
//!
//! Degenerate states:
//! - Centred journal, ε = 0: nothing is singular. F is analytic in (x, y) there, and the frame,
//!   arbitrary, is taken along +x. The π film then gives F = −(πk/2) v in every direction.
//! - π film at rest, v = 0: F = 0 and ∂F/∂(x, y) = 0, exactly (the force is 0 at every position).
//!   ∂F/∂v does not exist there: F is continuous and positively homogeneous in v, and its derivative
//!   along the direction α of the first motion, −k Q M(α) Qᵀ, depends on α. The value returned is
//!   the mean over all directions, which is half the full film's, −(k/2) Q M_full Qᵀ, because the arcs
//!   ahead of α and of α + π make up the whole circle. It belongs to Clarke's generalized Jacobian,
//!   is symmetric and negative definite, and stands for the film whichever way the journal starts;
//!   the force itself stays exact, so Newton still converges to the right state.
//! - ε ≥ 1 (or a non-finite displacement): the journal reaches the housing, the film has no thickness
//!   left and the model does not hold. [`SqueezeFilmDamper::evaluate`] returns [`JournalOnHousing`];
//!   the integrator refuses the step. Below it the force against a radial approach grows as
//!   (1 − ε)^(−5/2), which keeps the journal off the wall. A non-finite velocity gives a non-finite
//!   force, left to the integrator's check of its state.
//!
//! Linear coefficients for a modal analysis, with the convention f = −K u − C u̇ (u = (x, y)):
//! - Centred, at rest: K = 0, C = πk I (full film) or (πk/2) I (π film), the exact derivative.
//! - Circular centred orbit u = e (cos ωt, sin ωt): the film force F_r e_r + F_t e_t, with e_r = u/e
//!   and e_t = u̇/(eω), is exactly −K u − C u̇ for K = K_rr I, C = C_tt I, K_rr = −F_r/e,
//!   C_tt = −F_t/(eω): the radial force is in phase with the displacement, the tangential one with the
//!   velocity, so the direct terms carry both and the cross terms are zero. π film: K_rr = 2k|ω|ε/s⁴,
//!   C_tt = πk/(2s³); full film: K_rr = 0, C_tt = πk/s³. A backward orbit is the mirror image of a
//!   forward one, so the same matrices hold with |ω|. They are the orbit's equivalent coefficients,
//!   not the tangent at one point of it (which is anisotropic: see `evaluate`).
//!
//! (L. San Andrés, *Squeeze Film Dampers: Operation, Models and Technical Issues*, Modern Lubrication
//! Theory Notes 13, Texas A&M University, 2010; J.F. Booker, ASME J. Basic Eng. 87 (1965) 537–546,
//! for the substitution.)
//!
//! ```
//! use rubsim::model::squeeze_film::{Film, SqueezeFilmDamper};
//! let damper = SqueezeFilmDamper {
//!     radius_m: 0.05,
//!     land_length_m: 0.02,
//!     clearance_m: 1.5e-4,
//!     viscosity_pa_s: 0.01,
//!     film: Film::Cavitated,
//! };
//! // A forward circular orbit at ε = 0.5 and ω = 1000 rad/s, the journal on +x moving along +y.
//! let (c, epsilon, omega) = (1.5e-4, 0.5, 1000.0);
//! let e = epsilon * c;
//! let film = damper.evaluate([e, 0.0], [0.0, e * omega]).unwrap();
//! let k = 0.01 * 0.05 * 0.02f64.powi(3) / c.powi(3);
//! let s2 = 1.0 - epsilon * epsilon;
//! let radial = -2.0 * k * c * omega * epsilon.powi(2) / s2.powi(2);
//! let tangential = -std::f64::consts::PI * k * c * omega * epsilon / (2.0 * s2.powf(1.5));
//! assert!((film.force_n[0] / radial - 1.0).abs() < 1e-12); // inward
//! assert!((film.force_n[1] / tangential - 1.0).abs() < 1e-12); // against the motion
//! // The orbit's modal coefficients give the same force as −K u − C u̇.
//! let linear = damper.circular_orbit_coefficients(epsilon, omega).unwrap();
//! let f_y = -linear.damping_n_s_m[(1, 1)] * e * omega;
//! assert!((film.force_n[0] / (-linear.stiffness_n_m[(0, 0)] * e) - 1.0).abs() < 1e-12);
//! assert!((film.force_n[1] / f_y - 1.0).abs() < 1e-12);
//! // On the housing the film model does not hold.
//! assert!(damper.evaluate([c, 0.0], [0.0, 1.0]).is_err());
//! ```

use nalgebra::{Matrix2, Vector2};
use std::f64::consts::PI;
use std::fmt;

/// How the film treats the pressure below ambient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Film {
    /// Uncavitated 2π film: the negative pressure of the widening half is kept (a pressurised,
    /// sealed damper).
    Full,
    /// Gümbel's π film: the negative pressure is set to zero (the usual open damper, whose oil
    /// cavitates).
    Cavitated,
}

/// A squeeze-film damper land.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqueezeFilmDamper {
    /// Journal radius R, m.
    pub radius_m: f64,
    /// Axial length L of the land between its open ends, m.
    pub land_length_m: f64,
    /// Radial clearance c, m.
    pub clearance_m: f64,
    /// Dynamic viscosity μ of the oil, Pa·s.
    pub viscosity_pa_s: f64,
    pub film: Film,
}

/// The film's force on the journal at one instant, with its Jacobians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqueezeFilmResponse {
    /// ε = e/c, in [0, 1).
    pub eccentricity_ratio: f64,
    /// Force on the journal (x, y), N; the housing takes the opposite.
    pub force_n: [f64; 2],
    /// ∂F_i/∂(x, y)_j, N/m (row i the force component).
    pub d_displacement_n_m: Matrix2<f64>,
    /// ∂F_i/∂(ẋ, ẏ)_j, N·s/m (the π film at rest: the mean over the directions of the first motion,
    /// see the module doc).
    pub d_rate_n_s_m: Matrix2<f64>,
}

/// Linear film coefficients in the sense f = −K u − C u̇, u = (x, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearCoefficients {
    /// K, N/m.
    pub stiffness_n_m: Matrix2<f64>,
    /// C, N·s/m.
    pub damping_n_s_m: Matrix2<f64>,
}

/// The journal is on (or beyond) the housing, ε ≥ 1, or ε is not a number: the film model does not
/// hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JournalOnHousing {
    pub eccentricity_ratio: f64,
}

impl fmt::Display for JournalOnHousing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the squeeze-film journal is at {} of the clearance: the film model holds below 1 only",
            self.eccentricity_ratio
        )
    }
}

impl std::error::Error for JournalOnHousing {}

/// The positive nodes of the 20-point Gauss–Legendre rule on [−1, 1] and their weights (the rule is
/// symmetric).
const GAUSS_LEGENDRE_20: [(f64, f64); 10] = [
    (0.07652652113349734, 0.15275338713072584),
    (0.22778585114164507, 0.14917298647260374),
    (0.37370608871541955, 0.14209610931838204),
    (0.5108670019508271, 0.13168863844917664),
    (0.636053680726515, 0.11819453196151841),
    (0.7463319064601508, 0.10193011981724044),
    (0.8391169718222188, 0.08327674157670475),
    (0.912234428251326, 0.06267204833410907),
    (0.9639719272779138, 0.04060142980038694),
    (0.9931285991850949, 0.017614007139152118),
];

/// The polar-frame film integrals over the active arc: M's entries for the force and the cubic
/// moments of 1/u⁴ for the displacement Jacobian.
#[derive(Debug, Clone, Copy)]
struct ArcIntegrals {
    cc: f64,
    cs: f64,
    ss: f64,
    ccc: f64,
    ccs: f64,
    css: f64,
    sss: f64,
}

impl ArcIntegrals {
    /// Over the whole circle, in closed form.
    fn full(epsilon: f64, s: f64) -> ArcIntegrals {
        let (e, s2) = (epsilon, s * s);
        ArcIntegrals {
            cc: PI * (1.0 + 2.0 * e * e) / (s2 * s2 * s),
            cs: 0.0,
            ss: PI / (s2 * s),
            ccc: PI * e * (3.0 + 2.0 * e * e) / (s2 * s2 * s2 * s),
            ccs: 0.0,
            css: PI * e / (s2 * s2 * s),
            sss: 0.0,
        }
    }

    /// Over the half circle ψ ∈ (ψ₁, ψ₁ + π), given cosψ₁ and sinψ₁: Gauss in β = γ − π.
    fn half(epsilon: f64, s: f64, cos_start: f64, sin_start: f64) -> ArcIntegrals {
        let psi_start = sin_start.atan2(cos_start);
        let shift =
            |cos_psi: f64, sin_psi: f64| 2.0 * (epsilon * sin_psi / (1.0 + s - epsilon * cos_psi)).atan();
        // The far end is the antipode: cosψ₂ = −cosψ₁, sinψ₂ = −sinψ₁, ψ₂ − π = ψ₁.
        let beta_start = psi_start - PI + shift(cos_start, sin_start);
        let beta_stop = psi_start + shift(-cos_start, -sin_start);
        let (mid, half_length) = (0.5 * (beta_start + beta_stop), 0.5 * (beta_stop - beta_start));
        let wide_film = 1.0 - epsilon;
        let mut sums = [0.0; 7];
        for (node, weight) in GAUSS_LEGENDRE_20 {
            for beta in [mid - half_length * node, mid + half_length * node] {
                let (sin_half, cos_half) = (0.5 * beta).sin_cos();
                // S = sinγ = −sinβ; W = cosγ + ε = ε − cosβ, written so that it does not cancel
                // where it is small (γ near π, the thick film).
                let sin_gamma = -2.0 * sin_half * cos_half;
                let w = 2.0 * sin_half * sin_half - wide_film;
                let values = [
                    w * w,
                    sin_gamma * w,
                    sin_gamma * sin_gamma,
                    w * w * w,
                    w * w * sin_gamma,
                    w * sin_gamma * sin_gamma,
                    sin_gamma * sin_gamma * sin_gamma,
                ];
                for (sum, value) in sums.iter_mut().zip(values) {
                    *sum += weight * value;
                }
            }
        }
        let s2 = s * s;
        let s_powers = [s2 * s2 * s, s2 * s2, s2 * s, s2 * s2 * s2 * s, s2 * s2 * s2, s2 * s2 * s, s2 * s2];
        let [cc, cs, ss, ccc, ccs, css, sss] = std::array::from_fn(|i| half_length * sums[i] / s_powers[i]);
        ArcIntegrals { cc, cs, ss, ccc, ccs, css, sss }
    }

    fn m(&self) -> Matrix2<f64> {
        Matrix2::new(self.cc, self.cs, self.cs, self.ss)
    }

    /// N for the polar velocity (v_r, v_t).
    fn n(&self, v_r: f64, v_t: f64) -> Matrix2<f64> {
        let rr = v_r * self.ccc + v_t * self.ccs;
        let rt = v_r * self.ccs + v_t * self.css;
        let tt = v_r * self.css + v_t * self.sss;
        Matrix2::new(rr, rt, rt, tt)
    }
}

impl SqueezeFilmDamper {
    /// k = μRL³/c³, N·s/m: the film force per unit velocity scale (the full film's centred damping
    /// is πk).
    pub fn damping_scale_n_s_m(&self) -> f64 {
        self.viscosity_pa_s * self.radius_m * self.land_length_m.powi(3) / self.clearance_m.powi(3)
    }

    /// ε = |(x, y)|/c.
    pub fn eccentricity_ratio(&self, displacement_m: [f64; 2]) -> f64 {
        displacement_m[0].hypot(displacement_m[1]) / self.clearance_m
    }

    /// The film's force on the journal at displacement (x, y), m, and velocity (ẋ, ẏ), m/s, both
    /// relative to the housing, with ∂F/∂(x, y) and ∂F/∂(ẋ, ẏ). Fails when ε ≥ 1.
    pub fn evaluate(
        &self,
        displacement_m: [f64; 2],
        velocity_m_s: [f64; 2],
    ) -> Result<SqueezeFilmResponse, JournalOnHousing> {
        let e = displacement_m[0].hypot(displacement_m[1]);
        let epsilon = e / self.clearance_m;
        if epsilon.is_nan() || epsilon >= 1.0 {
            return Err(JournalOnHousing { eccentricity_ratio: epsilon });
        }
        let s = ((1.0 - epsilon) * (1.0 + epsilon)).sqrt();
        let k = self.damping_scale_n_s_m();
        let (cos_phi, sin_phi) =
            if e > 0.0 { (displacement_m[0] / e, displacement_m[1] / e) } else { (1.0, 0.0) };
        // Columns e_r and e_t: polar components to x, y.
        let frame = Matrix2::new(cos_phi, -sin_phi, sin_phi, cos_phi);
        let v = Vector2::from(velocity_m_s);
        let polar = frame.transpose() * v;
        let (v_r, v_t) = (polar.x, polar.y);

        let integrals = match self.film {
            Film::Full => ArcIntegrals::full(epsilon, s),
            Film::Cavitated => {
                let speed = v_r.hypot(v_t);
                if speed == 0.0 {
                    // No active arc: the mean of the one-sided derivatives (see the module doc).
                    let d_rate = -0.5 * k * frame * ArcIntegrals::full(epsilon, s).m() * frame.transpose();
                    return Ok(SqueezeFilmResponse {
                        eccentricity_ratio: epsilon,
                        force_n: [0.0; 2],
                        d_displacement_n_m: Matrix2::zeros(),
                        d_rate_n_s_m: d_rate,
                    });
                }
                // ψ₁ = α − π/2 with α = atan2(v_t, v_r): cosψ₁ = sinα, sinψ₁ = −cosα.
                ArcIntegrals::half(epsilon, s, v_t / speed, -v_r / speed)
            }
        };
        let d_rate = -k * frame * integrals.m() * frame.transpose();
        let d_displacement = -3.0 * k / self.clearance_m * frame * integrals.n(v_r, v_t) * frame.transpose();
        let force = d_rate * v;
        Ok(SqueezeFilmResponse {
            eccentricity_ratio: epsilon,
            force_n: [force.x, force.y],
            d_displacement_n_m: d_displacement,
            d_rate_n_s_m: d_rate,
        })
    }

    /// About the centre at rest: K = 0, C = πk (full film) or πk/2 (π film), isotropic.
    pub fn centred_coefficients(&self) -> LinearCoefficients {
        LinearCoefficients {
            stiffness_n_m: Matrix2::zeros(),
            damping_n_s_m: Matrix2::identity() * self.tangential_damping_n_s_m(1.0),
        }
    }

    /// The equivalent coefficients of a circular centred orbit of eccentricity ratio ε in [0, 1) at
    /// whirl speed ω, rad/s (either sense: only |ω| matters): K = K_rr I, C = C_tt I, which give the
    /// film force on that orbit exactly as −K u − C u̇ (see the module doc). Fails outside [0, 1).
    pub fn circular_orbit_coefficients(
        &self,
        eccentricity_ratio: f64,
        whirl_speed_rad_s: f64,
    ) -> Result<LinearCoefficients, JournalOnHousing> {
        let epsilon = eccentricity_ratio;
        if !(0.0..1.0).contains(&epsilon) {
            return Err(JournalOnHousing { eccentricity_ratio: epsilon });
        }
        let s2 = (1.0 - epsilon) * (1.0 + epsilon);
        let radial_stiffness = match self.film {
            Film::Full => 0.0,
            Film::Cavitated => {
                2.0 * self.damping_scale_n_s_m() * whirl_speed_rad_s.abs() * epsilon / (s2 * s2)
            }
        };
        Ok(LinearCoefficients {
            stiffness_n_m: Matrix2::identity() * radial_stiffness,
            damping_n_s_m: Matrix2::identity() * self.tangential_damping_n_s_m(s2 * s2.sqrt()),
        })
    }

    /// C_tt = πk/s³ (full film) or πk/(2s³) (π film), given s³ (1 at the centre).
    fn tangential_damping_n_s_m(&self, s_cubed: f64) -> f64 {
        let share = match self.film {
            Film::Full => 1.0,
            Film::Cavitated => 0.5,
        };
        share * PI * self.damping_scale_n_s_m() / s_cubed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CLEARANCE_M: f64 = 1.5e-4;

    /// A damper of aero-engine size: R = 50 mm, L = 20 mm (L/D = 0.2), c = 150 µm, μ = 10 mPa·s.
    fn damper(film: Film) -> SqueezeFilmDamper {
        SqueezeFilmDamper {
            radius_m: 0.05,
            land_length_m: 0.02,
            clearance_m: CLEARANCE_M,
            viscosity_pa_s: 0.01,
            film,
        }
    }

    /// μRL³, N·s·m².
    fn mu_r_l3(damper: &SqueezeFilmDamper) -> f64 {
        damper.viscosity_pa_s * damper.radius_m * damper.land_length_m.powi(3)
    }

    /// Knuth's MMIX linear congruential generator: a fixed seed makes every run the same.
    struct Lcg(u64);

    impl Lcg {
        /// Uniform in [0, 1).
        fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        fn between(&mut self, low: f64, high: f64) -> f64 {
            low + (high - low) * self.uniform()
        }
    }

    /// A random state: ε uniform in [0, `max_epsilon`], any position angle, a speed between 1 mm/s
    /// and 1 m/s (log-uniform) in any direction.
    fn random_state(random: &mut Lcg, max_epsilon: f64) -> ([f64; 2], [f64; 2]) {
        let e = random.between(0.0, max_epsilon) * CLEARANCE_M;
        let phi = random.between(0.0, 2.0 * PI);
        let speed = 10f64.powf(random.between(-3.0, 0.0));
        let direction = random.between(0.0, 2.0 * PI);
        ([e * phi.cos(), e * phi.sin()], [speed * direction.cos(), speed * direction.sin()])
    }

    /// The state at ε, φ and their rates: u = cε e_r, u̇ = cε̇ e_r + cεφ̇ e_t.
    fn polar_state(epsilon: f64, phi: f64, epsilon_rate: f64, phi_rate: f64) -> ([f64; 2], [f64; 2]) {
        let (e_r, e_t) = ([phi.cos(), phi.sin()], [-phi.sin(), phi.cos()]);
        let (v_r, v_t) = (CLEARANCE_M * epsilon_rate, CLEARANCE_M * epsilon * phi_rate);
        (
            [CLEARANCE_M * epsilon * e_r[0], CLEARANCE_M * epsilon * e_r[1]],
            [v_r * e_r[0] + v_t * e_t[0], v_r * e_r[1] + v_t * e_t[1]],
        )
    }

    /// (F_r, F_t) of `force` for the journal at angle φ.
    fn polar_components(force: [f64; 2], phi: f64) -> [f64; 2] {
        [force[0] * phi.cos() + force[1] * phi.sin(), -force[0] * phi.sin() + force[1] * phi.cos()]
    }

    fn relative_error(value: [f64; 2], reference: [f64; 2]) -> f64 {
        (value[0] - reference[0]).hypot(value[1] - reference[1]) / reference[0].hypot(reference[1])
    }

    fn force(damper: &SqueezeFilmDamper, q: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        damper.evaluate(q, v).unwrap().force_n
    }

    /// Gauss–Legendre nodes and weights on [−1, 1], by Newton's iteration on P_n.
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        // P_n(x) and P_n'(x) by the three-term recurrence.
        let legendre = |x: f64| {
            let (mut p0, mut p1) = (1.0, x);
            for j in 2..=n {
                let j = j as f64;
                (p0, p1) = (p1, ((2.0 * j - 1.0) * x * p1 - (j - 1.0) * p0) / j);
            }
            (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
        };
        (0..n)
            .map(|i| {
                let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                for _ in 0..50 {
                    let (p, dp) = legendre(x);
                    x -= p / dp;
                }
                let (_, dp) = legendre(x);
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// ∫ f over [a, b] by the rule `nodes`, and ∫ |f| (the larger component) for the noise floor.
    fn gauss(f: &dyn Fn(f64) -> [f64; 2], a: f64, b: f64, nodes: &[(f64, f64)]) -> ([f64; 2], f64) {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        nodes.iter().fold(([0.0; 2], 0.0), |(sum, magnitude), &(x, w)| {
            let value = f(mid + half * x);
            (
                [sum[0] + w * half * value[0], sum[1] + w * half * value[1]],
                magnitude + w * half * value[0].abs().max(value[1].abs()),
            )
        })
    }

    /// ∫ f over [a, b], bisecting until the halves agree with the whole within `tolerance_per_rad`
    /// per unit length, or within the noise of f.
    fn adaptive(
        f: &dyn Fn(f64) -> [f64; 2],
        (a, b): (f64, f64),
        whole: [f64; 2],
        tolerance_per_rad: f64,
        nodes: &[(f64, f64)],
    ) -> [f64; 2] {
        let mid = 0.5 * (a + b);
        let ((left, left_magnitude), (right, right_magnitude)) =
            (gauss(f, a, mid, nodes), gauss(f, mid, b, nodes));
        let halves = [left[0] + right[0], left[1] + right[1]];
        let change = (halves[0] - whole[0]).abs().max((halves[1] - whole[1]).abs());
        // h = c − x cosθ − y sinθ carries a relative noise of about 1e-16/(1 − ε) near the thinnest
        // film, which no bisection removes; panels narrower than a µrad are far below the film's
        // scale (1 − ε ≥ 1e-3 rad here).
        let noise = 1e-13 * (left_magnitude + right_magnitude);
        if change <= tolerance_per_rad * (b - a) || change <= noise || b - a < 1e-6 {
            return halves;
        }
        let left = adaptive(f, (a, mid), left, tolerance_per_rad, nodes);
        let right = adaptive(f, (mid, b), right, tolerance_per_rad, nodes);
        [left[0] + right[0], left[1] + right[1]]
    }

    /// The π film's force straight from its definition: the pressure p = (6μ/h³)(ẋcosθ + ẏsinθ)
    /// (L²/4 − z²), h = c − x cosθ − y sinθ, integrated across the land by 2-point Gauss (exact for the
    /// parabola in z) and over the half circle ahead of the velocity by adaptive Gauss.
    fn reference_cavitated_force(damper: &SqueezeFilmDamper, q: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let half_land = 0.5 * damper.land_length_m;
        let z_nodes = [-half_land / 3f64.sqrt(), half_land / 3f64.sqrt()];
        let integrand = |theta: f64| {
            let (cos, sin) = (theta.cos(), theta.sin());
            let h = damper.clearance_m - q[0] * cos - q[1] * sin;
            let squeeze = v[0] * cos + v[1] * sin;
            let pressure_over_land: f64 = z_nodes
                .iter()
                .map(|z| {
                    half_land * 6.0 * damper.viscosity_pa_s / h.powi(3)
                        * squeeze
                        * (half_land.powi(2) - z * z)
                })
                .sum();
            [-damper.radius_m * pressure_over_land * cos, -damper.radius_m * pressure_over_land * sin]
        };
        let phi_v = v[1].atan2(v[0]);
        let arc = (phi_v - 0.5 * PI, phi_v + 0.5 * PI);
        let nodes = gauss_legendre(12);
        let panels = 64;
        let width = PI / panels as f64;
        let rough = (0..panels).fold([0.0; 2], |sum, i| {
            let (part, _) =
                gauss(&integrand, arc.0 + i as f64 * width, arc.0 + (i + 1) as f64 * width, &nodes);
            [sum[0] + part[0], sum[1] + part[1]]
        });
        let tolerance_per_rad = 1e-15 * rough[0].hypot(rough[1]) / PI;
        adaptive(&integrand, arc, gauss(&integrand, arc.0, arc.1, &nodes).0, tolerance_per_rad, &nodes)
    }

    #[test]
    fn the_gauss_rules_integrate_exactly_what_they_should() {
        // The production table against Newton's iteration, and exact on x^k up to k = 39.
        let newton = gauss_legendre(20);
        for (node, weight) in GAUSS_LEGENDRE_20 {
            let (x, w) = newton.iter().copied().find(|(x, _)| (x - node).abs() < 1e-6).unwrap();
            assert!((x - node).abs() < 1e-15 && (w - weight).abs() < 1e-15, "{node} {weight}");
        }
        for power in 0..40 {
            let value: f64 =
                GAUSS_LEGENDRE_20.iter().map(|(x, w)| w * (x.powi(power) + (-x).powi(power))).sum();
            let exact = if power % 2 == 0 { 2.0 / (power as f64 + 1.0) } else { 0.0 };
            assert!((value - exact).abs() < 1e-14, "x^{power}: {value} against {exact}");
        }
        // The reference's adaptive rule on a peak like the film's at ε = 0.99:
        // ∫₀^{2π} dψ/(1 − ε cosψ)³ = π(2 + ε²)/(1 − ε²)^{5/2}.
        let nodes = gauss_legendre(12);
        let peak = |x: f64| [1.0 / (1.0 - 0.99 * x.cos()).powi(3), 0.0];
        let exact = PI * (2.0 + 0.99f64.powi(2)) / (1.0 - 0.99f64.powi(2)).powf(2.5);
        let whole = gauss(&peak, 0.0, 2.0 * PI, &nodes).0;
        let value = adaptive(&peak, (0.0, 2.0 * PI), whole, 1e-15 * exact, &nodes)[0];
        assert!((value / exact - 1.0).abs() < 1e-12, "{}", value / exact - 1.0);
    }

    #[test]
    fn circular_orbit_forces_match_the_closed_forms() {
        let mut worst = [0.0f64; 2];
        for (index, film) in [Film::Full, Film::Cavitated].into_iter().enumerate() {
            let d = damper(film);
            let c = CLEARANCE_M;
            for step in 1..=19 {
                let epsilon = 0.05 * step as f64;
                let s2 = 1.0 - epsilon * epsilon;
                for omega in [-2000.0, -300.0, 300.0, 2000.0] {
                    // F_t against the motion for either whirl sense, F_r inward (π film only).
                    let (radial, tangential) = match film {
                        Film::Full => (0.0, -PI * mu_r_l3(&d) * epsilon * omega / (c * c * s2.powf(1.5))),
                        Film::Cavitated => (
                            -2.0 * mu_r_l3(&d) * omega.abs() * epsilon.powi(2) / (c * c * s2 * s2),
                            -PI * mu_r_l3(&d) * epsilon * omega / (2.0 * c * c * s2.powf(1.5)),
                        ),
                    };
                    for phi in [0.0, 0.7, 2.5, -1.9] {
                        let (q, v) = polar_state(epsilon, phi, 0.0, omega);
                        let polar = polar_components(force(&d, q, v), phi);
                        let error = relative_error(polar, [radial, tangential]);
                        worst[index] = worst[index].max(error);
                        assert!(error < 1e-10, "{film:?} ε = {epsilon} ω = {omega} φ = {phi}: {error:e}");
                    }
                }
            }
        }
        println!(
            "circular orbits ε = 0.05 … 0.95, largest relative error: full {:e}, π {:e}",
            worst[0], worst[1]
        );
    }

    #[test]
    fn full_film_matches_the_closed_forms_for_any_motion() {
        let d = damper(Film::Full);
        let c = CLEARANCE_M;
        let mut random = Lcg(7);
        let mut worst = 0.0f64;
        for _ in 0..500 {
            let epsilon = random.between(0.0, 0.95);
            let phi = random.between(-PI, PI);
            let epsilon_rate = random.between(-3000.0, 3000.0);
            let phi_rate = random.between(-3000.0, 3000.0);
            let s2 = 1.0 - epsilon * epsilon;
            let radial =
                -PI * mu_r_l3(&d) * (1.0 + 2.0 * epsilon * epsilon) * epsilon_rate / (c * c * s2.powf(2.5));
            let tangential = -PI * mu_r_l3(&d) * epsilon * phi_rate / (c * c * s2.powf(1.5));
            let (q, v) = polar_state(epsilon, phi, epsilon_rate, phi_rate);
            let error = relative_error(polar_components(force(&d, q, v), phi), [radial, tangential]);
            worst = worst.max(error);
        }
        println!("full film, 500 random motions, largest relative error {worst:e}");
        assert!(worst < 1e-10, "{worst:e}");
    }

    #[test]
    fn cavitated_film_matches_direct_quadrature_of_the_pressure() {
        let d = damper(Film::Cavitated);
        let mut random = Lcg(2024);
        // Up to ε = 0.95, and a sixth of the states up to 0.99.
        let mut states: Vec<_> =
            (0..300).map(|i| random_state(&mut random, if i % 6 == 0 { 0.99 } else { 0.95 })).collect();
        // Arcs ahead of the journal at 0.9–0.999: over the thin film, over the thick film (the
        // journal moving back towards the centre), and ending at either.
        for epsilon in [0.9, 0.95, 0.99, 0.999] {
            for alpha in [0.0, 0.5 * PI, 0.6 * PI, PI, -0.75 * PI, -0.3 * PI] {
                let (q, _) = polar_state(epsilon, 0.4, 0.0, 0.0);
                let (e_r, e_t) = ([0.4f64.cos(), 0.4f64.sin()], [-0.4f64.sin(), 0.4f64.cos()]);
                let (v_r, v_t) = (0.2 * alpha.cos(), 0.2 * alpha.sin());
                states.push((q, [v_r * e_r[0] + v_t * e_t[0], v_r * e_r[1] + v_t * e_t[1]]));
            }
        }
        let mut worst = [0.0f64; 2];
        for (q, v) in states {
            let error = relative_error(force(&d, q, v), reference_cavitated_force(&d, q, v));
            let band = usize::from(d.eccentricity_ratio(q) > 0.95);
            worst[band] = worst[band].max(error);
        }
        println!(
            "π film against quadrature, largest relative error: ε ≤ 0.95 {:e}, 0.95 < ε ≤ 0.999 {:e}",
            worst[0], worst[1]
        );
        assert!(worst[0] < 1e-10 && worst[1] < 1e-10, "{worst:?}");
    }

    /// Largest entry of |J − J_fd| over the largest entry of |J|, for the displacement and the rate
    /// Jacobians, by central differences of `evaluate`.
    fn jacobian_errors(d: &SqueezeFilmDamper, q: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let response = d.evaluate(q, v).unwrap();
        let step_q = 1e-6 * CLEARANCE_M;
        let step_v = 1e-6 * v[0].hypot(v[1]);
        let mut errors = [0.0; 2];
        for (which, (jacobian, step)) in
            [(response.d_displacement_n_m, step_q), (response.d_rate_n_s_m, step_v)].into_iter().enumerate()
        {
            let mut difference = 0.0f64;
            for j in 0..2 {
                let (mut plus, mut minus) = ((q, v), (q, v));
                if which == 0 {
                    plus.0[j] += step;
                    minus.0[j] -= step;
                } else {
                    plus.1[j] += step;
                    minus.1[j] -= step;
                }
                let (f_plus, f_minus) = (force(d, plus.0, plus.1), force(d, minus.0, minus.1));
                for i in 0..2 {
                    let fd = (f_plus[i] - f_minus[i]) / (2.0 * step);
                    difference = difference.max((fd - jacobian[(i, j)]).abs());
                }
            }
            errors[which] = difference / jacobian.amax();
        }
        errors
    }

    #[test]
    fn jacobians_are_the_derivatives_of_the_force() {
        let mut random = Lcg(99);
        for film in [Film::Full, Film::Cavitated] {
            let d = damper(film);
            let mut worst = [0.0f64; 2];
            let mut states: Vec<_> = (0..300).map(|_| random_state(&mut random, 0.95)).collect();
            // The centre, and a circular orbit whose arc ends at the thinnest film.
            states.push(([0.0, 0.0], [0.3, -0.2]));
            states.push(polar_state(0.9, 0.4, 0.0, 1500.0));
            for (q, v) in states {
                let errors = jacobian_errors(&d, q, v);
                worst = [worst[0].max(errors[0]), worst[1].max(errors[1])];
            }
            println!(
                "{film:?}: Jacobians vs central differences, largest error / |J|: ∂F/∂u {:e}, ∂F/∂u̇ {:e}",
                worst[0], worst[1]
            );
            assert!(worst[0] < 1e-6 && worst[1] < 1e-6, "{film:?}: {worst:?}");
        }
    }

    #[test]
    fn centred_journal_is_a_linear_isotropic_damper() {
        for (film, share) in [(Film::Full, 1.0), (Film::Cavitated, 0.5)] {
            let d = damper(film);
            let damping = share * PI * mu_r_l3(&d) / CLEARANCE_M.powi(3);
            let centred = d.centred_coefficients();
            assert_eq!(centred.stiffness_n_m, Matrix2::zeros());
            assert!((centred.damping_n_s_m - Matrix2::identity() * damping).amax() < 1e-12 * damping);
            for i in 0..16 {
                let angle = 2.0 * PI * i as f64 / 16.0 + 0.1;
                let v = [0.2 * angle.cos(), 0.2 * angle.sin()];
                let response = d.evaluate([0.0, 0.0], v).unwrap();
                let error = relative_error(response.force_n, [-damping * v[0], -damping * v[1]]);
                assert!(error < 1e-13, "{film:?} at {angle} rad: {error:e}");
                assert!((response.d_rate_n_s_m + Matrix2::identity() * damping).amax() < 1e-13 * damping);
            }
        }
    }

    #[test]
    fn rotating_the_state_rotates_the_force_and_jacobians() {
        let mut random = Lcg(5);
        for film in [Film::Full, Film::Cavitated] {
            let d = damper(film);
            let mut worst = 0.0f64;
            for _ in 0..100 {
                let (q, v) = random_state(&mut random, 0.95);
                let beta = random.between(-PI, PI);
                let rotation = Matrix2::new(beta.cos(), -beta.sin(), beta.sin(), beta.cos());
                let turn = |a: [f64; 2]| -> [f64; 2] { (rotation * Vector2::from(a)).into() };
                let (original, turned) = (d.evaluate(q, v).unwrap(), d.evaluate(turn(q), turn(v)).unwrap());
                worst = worst.max(relative_error(turned.force_n, turn(original.force_n)));
                for (a, b) in [
                    (turned.d_displacement_n_m, original.d_displacement_n_m),
                    (turned.d_rate_n_s_m, original.d_rate_n_s_m),
                ] {
                    let expected = rotation * b * rotation.transpose();
                    worst = worst.max((a - expected).amax() / expected.amax());
                }
            }
            println!("{film:?}: rotated states, largest relative error {worst:e}");
            assert!(worst < 1e-12, "{film:?}: {worst:e}");
        }
    }

    #[test]
    fn cavitated_film_at_rest_has_no_force_and_half_the_full_damping() {
        let (pi_film, full) = (damper(Film::Cavitated), damper(Film::Full));
        for q in [[0.0, 0.0], [6e-5, -2e-5], [-1.0e-4, 9.0e-5]] {
            let rest = pi_film.evaluate(q, [0.0, 0.0]).unwrap();
            assert_eq!(rest.force_n, [0.0, 0.0]);
            assert_eq!(rest.d_displacement_n_m, Matrix2::zeros());
            let full_rate = full.evaluate(q, [0.1, 0.0]).unwrap().d_rate_n_s_m;
            assert!((rest.d_rate_n_s_m - 0.5 * full_rate).amax() < 1e-13 * full_rate.amax());
            // The mean of the one-sided derivatives over the directions of the first motion.
            let directions = 64;
            let mean = (0..directions).fold(Matrix2::zeros(), |sum, i| {
                let angle = 2.0 * PI * (i as f64 + 0.3) / directions as f64;
                sum + pi_film.evaluate(q, [1e-3 * angle.cos(), 1e-3 * angle.sin()]).unwrap().d_rate_n_s_m
            }) / directions as f64;
            assert!((rest.d_rate_n_s_m - mean).amax() < 1e-12 * mean.amax());
            // Symmetric and dissipative.
            let eigen = rest.d_rate_n_s_m.symmetric_eigen();
            assert!(eigen.eigenvalues.iter().all(|&l| l < 0.0));
            let asymmetry = (rest.d_rate_n_s_m[(0, 1)] - rest.d_rate_n_s_m[(1, 0)]).abs();
            assert!(asymmetry < 1e-14 * rest.d_rate_n_s_m.amax());
        }
    }

    #[test]
    fn the_journal_on_the_housing_is_refused() {
        for film in [Film::Full, Film::Cavitated] {
            let d = damper(film);
            for q in [[CLEARANCE_M, 0.0], [0.0, -1.3 * CLEARANCE_M], [f64::NAN, 0.0]] {
                let refused = d.evaluate(q, [0.0, 0.1]).unwrap_err();
                let expected = q[0].hypot(q[1]) / CLEARANCE_M;
                assert!(refused.eccentricity_ratio == expected || expected.is_nan());
            }
            // Just inside: finite and huge.
            let near = d.evaluate([0.999 * CLEARANCE_M, 0.0], [0.1, 0.0]).unwrap();
            assert!(near.force_n.iter().all(|f| f.is_finite()) && near.force_n[0] < 0.0);
            for epsilon in [1.0, -0.1, f64::NAN] {
                assert!(d.circular_orbit_coefficients(epsilon, 1000.0).is_err());
            }
        }
    }

    #[test]
    fn circular_orbit_coefficients_give_the_orbit_force() {
        let c = CLEARANCE_M;
        for film in [Film::Full, Film::Cavitated] {
            let d = damper(film);
            assert_eq!(d.circular_orbit_coefficients(0.0, 800.0).unwrap(), d.centred_coefficients());
            for step in 0..=19 {
                let epsilon = 0.05 * step as f64;
                let s2 = 1.0 - epsilon * epsilon;
                for omega in [-1200.0, 500.0] {
                    let linear = d.circular_orbit_coefficients(epsilon, omega).unwrap();
                    // K_rr = −F_r/e, C_tt = −F_t/(eω) from the closed forms.
                    let (k_rr, c_tt) = match film {
                        Film::Full => (0.0, PI * mu_r_l3(&d) / (c.powi(3) * s2.powf(1.5))),
                        Film::Cavitated => (
                            2.0 * mu_r_l3(&d) * omega.abs() * epsilon / (c.powi(3) * s2 * s2),
                            PI * mu_r_l3(&d) / (2.0 * c.powi(3) * s2.powf(1.5)),
                        ),
                    };
                    assert!((linear.stiffness_n_m - Matrix2::identity() * k_rr).amax() <= 1e-12 * k_rr);
                    assert!((linear.damping_n_s_m - Matrix2::identity() * c_tt).amax() <= 1e-12 * c_tt);
                    if epsilon == 0.0 {
                        continue;
                    }
                    for phi in [0.3, 2.0, -2.8] {
                        let (q, v) = polar_state(epsilon, phi, 0.0, omega);
                        let linear_force = -linear.stiffness_n_m * Vector2::from(q)
                            - linear.damping_n_s_m * Vector2::from(v);
                        let error = relative_error(linear_force.into(), force(&d, q, v));
                        assert!(error < 1e-10, "{film:?} ε = {epsilon} ω = {omega}: {error:e}");
                    }
                }
            }
        }
    }
}

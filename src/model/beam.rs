//! Timoshenko beam element with torsion: 2 nodes, 5 DOF each (x, y, θx, θy, θz).
//!
//! Uniform tubular section. Lateral matrices after Nelson (1980) in the form of Friswell et al., *Dynamics
//! of Rotating Machines* (2010) ch. 5, identical to the cylindrical limit of ROSS's `ShaftElement`
//! (docs/physics.md section 2.1). The 10×10 matrices use the order `[x1, y1, θx1, θy1, θz1, x2, y2, θx2,
//! θy2, θz2]`; the 8×8 lateral blocks sit at [`LATERAL`] and the 2×2 torsion blocks at [`TORSION`].
//!
//! Section properties for outer diameter D, inner diameter d, length l:
//!
//! ```text
//! A = π(D² − d²)/4    I = π(D⁴ − d⁴)/64    J = 2I    G = E/(2(1+ν))    r = d/D
//! κ = 6(1+ν)(1+r²)² / [(7+6ν)(1+r²)² + (20+12ν)r²]      (Hutchinson / Cowper)
//! φ = 12EI / (κGAl²)                                     (shear parameter)
//! ```
//!
//! ```
//! use rubsim::model::{beam::BeamElement, Material};
//! let steel = Material { youngs_modulus_pa: 2.1e11, density_kg_m3: 7850.0, poisson_ratio: 0.3 };
//! let element = BeamElement { length_m: 0.05, outer_diameter_m: 0.05, inner_diameter_m: 0.0, material: steel };
//! // A solid section as long as it is thick has φ = 2.2 (κ = 0.886 for ν = 0.3).
//! assert!((element.shear_parameter() - 2.2).abs() < 1e-12);
//! // The mass matrix carries the element's mass in each translation direction.
//! let m = element.mass_matrix();
//! let mass_x: f64 = [0, 5].iter().flat_map(|&i| [0, 5].map(move |j| m[(i, j)])).sum();
//! assert!((mass_x - element.mass_kg()).abs() < 1e-12 * element.mass_kg());
//! ```

use super::material::Material;
use nalgebra::SMatrix;
use std::f64::consts::PI;

/// A 10×10 element matrix.
pub type Matrix10 = SMatrix<f64, 10, 10>;
type Matrix8 = SMatrix<f64, 8, 8>;

/// Positions of the lateral DOFs `[x1, y1, θx1, θy1, x2, y2, θx2, θy2]` in the 10-DOF element order.
pub const LATERAL: [usize; 8] = [0, 1, 2, 3, 5, 6, 7, 8];
/// Positions of the torsion DOFs `[θz1, θz2]` in the 10-DOF element order.
pub const TORSION: [usize; 2] = [4, 9];

/// A uniform Timoshenko shaft element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamElement {
    pub length_m: f64,
    pub outer_diameter_m: f64,
    pub inner_diameter_m: f64,
    pub material: Material,
}

impl BeamElement {
    /// Cross-section area A, m².
    pub fn area_m2(&self) -> f64 {
        PI * (self.outer_diameter_m.powi(2) - self.inner_diameter_m.powi(2)) / 4.0
    }

    /// Diametral second moment of area I, m⁴.
    pub fn second_moment_m4(&self) -> f64 {
        PI * (self.outer_diameter_m.powi(4) - self.inner_diameter_m.powi(4)) / 64.0
    }

    /// Polar second moment of area J = 2I, m⁴.
    pub fn polar_moment_m4(&self) -> f64 {
        2.0 * self.second_moment_m4()
    }

    /// Element mass ρAl, kg.
    pub fn mass_kg(&self) -> f64 {
        self.material.density_kg_m3 * self.area_m2() * self.length_m
    }

    /// Shear coefficient κ of a tube (Hutchinson / Cowper form, as ROSS).
    pub fn shear_coefficient(&self) -> f64 {
        let nu = self.material.poisson_ratio;
        let r2 = (self.inner_diameter_m / self.outer_diameter_m).powi(2);
        let a = (1.0 + r2).powi(2);
        6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * r2)
    }

    /// Shear parameter φ = 12EI/(κGAl²); zero would be Euler–Bernoulli.
    pub fn shear_parameter(&self) -> f64 {
        12.0 * self.material.youngs_modulus_pa * self.second_moment_m4()
            / (self.shear_coefficient()
                * self.material.shear_modulus_pa()
                * self.area_m2()
                * self.length_m.powi(2))
    }

    /// Consistent mass matrix: translational inertia M_T + rotary inertia M_R + torsional inertia M_t.
    pub fn mass_matrix(&self) -> Matrix10 {
        let (l, phi) = (self.length_m, self.shear_parameter());
        let rho = self.material.density_kg_m3;

        // M_T = ρAl / (420 (1+φ)²) · [...]
        let a = 156.0 + 294.0 * phi + 140.0 * phi * phi;
        let b = (22.0 + 38.5 * phi + 17.5 * phi * phi) * l;
        let c = 54.0 + 126.0 * phi + 70.0 * phi * phi;
        let d = (13.0 + 31.5 * phi + 17.5 * phi * phi) * l;
        let e = (4.0 + 7.0 * phi + 3.5 * phi * phi) * l * l;
        let f = (3.0 + 7.0 * phi + 3.5 * phi * phi) * l * l;
        #[rustfmt::skip]
        let translational = Matrix8::from_row_slice(&[
             a,  0., 0.,  b,  c,  0., 0., -d,
             0., a, -b,  0., 0.,  c,  d,  0.,
             0., -b,  e,  0., 0., -d, -f,  0.,
             b,  0., 0.,  e,  d,  0., 0., -f,
             c,  0., 0.,  d,  a,  0., 0., -b,
             0., c, -d,  0., 0.,  a,  b,  0.,
             0., d, -f,  0., 0.,  b,  e,  0.,
            -d,  0., 0., -f, -b,  0., 0.,  e,
        ]) * (rho * self.area_m2() * l / (420.0 * (1.0 + phi).powi(2)));

        // M_R = ρI / (30 l (1+φ)²) · [...]
        let rotary =
            self.rotary_pattern(false) * (rho * self.second_moment_m4() / (30.0 * l * (1.0 + phi).powi(2)));

        let mut m = Matrix10::zeros();
        place(&mut m, &LATERAL, &(translational + rotary));
        // M_t = ρJl/6 · [2 1; 1 2]
        let torsion = rho * self.polar_moment_m4() * l / 6.0;
        place_torsion(&mut m, [[2.0 * torsion, torsion], [torsion, 2.0 * torsion]]);
        m
    }

    /// Stiffness matrix: bending with shear K_B + torsion K_t.
    pub fn stiffness_matrix(&self) -> Matrix10 {
        let (l, phi) = (self.length_m, self.shear_parameter());
        let (l2, s) = (l * l, 6.0 * l);
        let (p, q) = ((4.0 + phi) * l2, (2.0 - phi) * l2);
        // K_B = EI / (l³ (1+φ)) · [...]
        #[rustfmt::skip]
        let bending = Matrix8::from_row_slice(&[
             12.,  0.,  0.,   s, -12.,  0.,  0.,   s,
              0., 12.,  -s,  0.,   0., -12., -s,  0.,
              0.,  -s,   p,  0.,   0.,   s,   q,  0.,
               s,  0.,  0.,   p,   -s,  0.,  0.,   q,
            -12.,  0.,  0.,  -s,  12.,  0.,  0.,  -s,
              0., -12.,  s,  0.,   0., 12.,   s,  0.,
              0.,  -s,   q,  0.,   0.,   s,   p,  0.,
               s,  0.,  0.,   q,   -s,  0.,  0.,   p,
        ]) * (self.material.youngs_modulus_pa * self.second_moment_m4() / (l.powi(3) * (1.0 + phi)));

        let mut k = Matrix10::zeros();
        place(&mut k, &LATERAL, &bending);
        // K_t = GJ/l · [1 −1; −1 1]
        let torsion = self.material.shear_modulus_pa() * self.polar_moment_m4() / l;
        place_torsion(&mut k, [[torsion, -torsion], [-torsion, torsion]]);
        k
    }

    /// Gyroscopic matrix G (skew-symmetric), to be multiplied by the rotor's signed spin Ω:
    /// G = ρJ / (30 l (1+φ)²) · [...], the rotary-inertia pattern rearranged.
    pub fn gyroscopic_matrix(&self) -> Matrix10 {
        let (l, phi) = (self.length_m, self.shear_parameter());
        let gyro = self.rotary_pattern(true)
            * (self.material.density_kg_m3 * self.polar_moment_m4() / (30.0 * l * (1.0 + phi).powi(2)));
        let mut g = Matrix10::zeros();
        place(&mut g, &LATERAL, &gyro);
        g
    }

    /// The common entries g, h, i, j of the rotary-inertia matrix (`gyroscopic = false`) and of the
    /// gyroscopic matrix (`gyroscopic = true`), without their prefactors.
    fn rotary_pattern(&self, gyroscopic: bool) -> Matrix8 {
        let (l, phi) = (self.length_m, self.shear_parameter());
        let g = 36.0;
        let h = (3.0 - 15.0 * phi) * l;
        let i = (4.0 + 5.0 * phi + 10.0 * phi * phi) * l * l;
        let j = (-1.0 - 5.0 * phi + 5.0 * phi * phi) * l * l;
        #[rustfmt::skip]
        let matrix = if gyroscopic {
            Matrix8::from_row_slice(&[
                 0.,  g, -h,  0.,  0., -g, -h,  0.,
                -g,  0., 0., -h,   g,  0., 0., -h,
                 h,  0., 0.,  i,  -h,  0., 0.,  j,
                 0.,  h, -i,  0.,  0., -h, -j,  0.,
                 0., -g,  h,  0.,  0.,  g,  h,  0.,
                 g,  0., 0.,  h,  -g,  0., 0.,  h,
                 h,  0., 0.,  j,  -h,  0., 0.,  i,
                 0.,  h, -j,  0.,  0., -h, -i,  0.,
            ])
        } else {
            Matrix8::from_row_slice(&[
                 g,  0., 0.,  h,  -g,  0., 0.,  h,
                 0.,  g, -h,  0.,  0., -g, -h,  0.,
                 0., -h,  i,  0.,  0.,  h,  j,  0.,
                 h,  0., 0.,  i,  -h,  0., 0.,  j,
                -g,  0., 0., -h,   g,  0., 0., -h,
                 0., -g,  h,  0.,  0.,  g,  h,  0.,
                 0., -h,  j,  0.,  0.,  h,  i,  0.,
                 h,  0., 0.,  j,  -h,  0., 0.,  i,
            ])
        };
        matrix
    }
}

/// Adds an 8×8 lateral block into a 10×10 element matrix at the given positions.
fn place(target: &mut Matrix10, at: &[usize; 8], block: &Matrix8) {
    for (r, &i) in at.iter().enumerate() {
        for (c, &j) in at.iter().enumerate() {
            target[(i, j)] += block[(r, c)];
        }
    }
}

/// Adds a 2×2 torsion block into a 10×10 element matrix.
fn place_torsion(target: &mut Matrix10, block: [[f64; 2]; 2]) {
    for (r, &i) in TORSION.iter().enumerate() {
        for (c, &j) in TORSION.iter().enumerate() {
            target[(i, j)] += block[r][c];
        }
    }
}

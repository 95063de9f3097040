//! Rigid disk lumped at a node (docs/physics.md section 2.2, as ROSS's `DiskElement`).
//!
//! ```text
//! M_d = diag(m, m, Id, Id, Ip)          on [x, y, θx, θy, θz]
//! G_d[θx, θy] = +Ip,  G_d[θy, θx] = −Ip  (times the rotor's signed spin Ω)
//! ```
//! so that for small tilts `Id θ̈x + Ip Ω θ̇y = Mx` and `Id θ̈y − Ip Ω θ̇x = My`: the forward whirl
//! frequency rises with speed.
//!
//! ```
//! use rubsim::model::disk::RigidDisk;
//! let disk = RigidDisk { mass_kg: 10.0, diametral_inertia_kg_m2: 0.05, polar_inertia_kg_m2: 0.10 };
//! let g = disk.gyroscopic_matrix();
//! assert_eq!((g[(2, 3)], g[(3, 2)]), (0.10, -0.10));
//! ```

use nalgebra::SMatrix;

/// A 5×5 nodal matrix on `[x, y, θx, θy, θz]`.
pub type Matrix5 = SMatrix<f64, 5, 5>;

/// A rigid disk: mass, diametral (transverse) and polar moments of inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidDisk {
    pub mass_kg: f64,
    pub diametral_inertia_kg_m2: f64,
    pub polar_inertia_kg_m2: f64,
}

impl RigidDisk {
    pub fn mass_matrix(&self) -> Matrix5 {
        Matrix5::from_diagonal(&nalgebra::vector![
            self.mass_kg,
            self.mass_kg,
            self.diametral_inertia_kg_m2,
            self.diametral_inertia_kg_m2,
            self.polar_inertia_kg_m2
        ])
    }

    pub fn gyroscopic_matrix(&self) -> Matrix5 {
        let mut g = Matrix5::zeros();
        g[(2, 3)] = self.polar_inertia_kg_m2;
        g[(3, 2)] = -self.polar_inertia_kg_m2;
        g
    }
}

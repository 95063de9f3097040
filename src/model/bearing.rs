//! Linear spring–damper bearing to ground, x and y uncoupled (docs/physics.md section 2.3).
//!
//! `K[x,x] += kxx, K[y,y] += kyy, C[x,x] += cxx, C[y,y] += cyy`; no pedestal mass, no cross-coupling.

use super::disk::Matrix5;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearBearing {
    pub stiffness_xx_n_m: f64,
    pub stiffness_yy_n_m: f64,
    pub damping_xx_n_s_m: f64,
    pub damping_yy_n_s_m: f64,
}

impl LinearBearing {
    pub fn stiffness_matrix(&self) -> Matrix5 {
        translational(self.stiffness_xx_n_m, self.stiffness_yy_n_m)
    }

    pub fn damping_matrix(&self) -> Matrix5 {
        translational(self.damping_xx_n_s_m, self.damping_yy_n_s_m)
    }
}

fn translational(xx: f64, yy: f64) -> Matrix5 {
    let mut m = Matrix5::zeros();
    m[(0, 0)] = xx;
    m[(1, 1)] = yy;
    m
}

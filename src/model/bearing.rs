//! Linear spring–damper supports (docs/physics.md section 2.3): a bearing to ground, a bearing
//! between two nodes (a shaft and its pedestal, or the two shafts of an inter-shaft bearing), and a
//! pedestal to ground.
//!
//! On the node's (x, y), with u = (x, y): `f = −K u − C u̇`, `K = [[kxx, kxy], [kyx, kyy]]` and C
//! alike. Between nodes a and b, with d = u_a − u_b: `f_a = −K d − C ḋ`, `f_b = −f_a`, so the
//! 10×10 block on [a (5 DOFs), b (5 DOFs)] is `[[K, −K], [−K, K]]` on the x, y rows and columns
//! (ROSS's `BearingElement(n, n_link)` pattern). No moment stiffness, no gyroscopic term. A bearing
//! to ground or to its pedestal may follow its rotor's speed ([`BearingTable`]).
//!
//! ```
//! use nalgebra::Matrix2;
//! use rubsim::model::bearing::LinearBearing;
//! let bearing = LinearBearing {
//!     stiffness_n_m: Matrix2::new(1.0e7, 2.0e6, -2.0e6, 1.5e7),
//!     damping_n_s_m: Matrix2::zeros(),
//! };
//! let linked = bearing.linked_stiffness_matrix();
//! assert_eq!(linked[(0, 1)], 2.0e6); // kxy on the first node
//! assert_eq!(linked[(0, 6)], -2.0e6); // −kxy towards the second node's y
//! assert_eq!(linked[(6, 5)], -2.0e6); // kyx: the second node's y against its own x
//! ```

use super::beam::Matrix10;
use super::coefficient_table::CoefficientTable;
use super::disk::Matrix5;
use nalgebra::Matrix2;

/// The 2×2 stiffness and damping of a linear support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearBearing {
    /// K, N/m.
    pub stiffness_n_m: Matrix2<f64>,
    /// C, N·s/m.
    pub damping_n_s_m: Matrix2<f64>,
}

impl LinearBearing {
    /// The same stiffness and damping in x and y, uncoupled.
    pub fn isotropic(stiffness_n_m: f64, damping_n_s_m: f64) -> LinearBearing {
        LinearBearing {
            stiffness_n_m: Matrix2::identity() * stiffness_n_m,
            damping_n_s_m: Matrix2::identity() * damping_n_s_m,
        }
    }

    /// K on one node, to ground.
    pub fn grounded_stiffness_matrix(&self) -> Matrix5 {
        grounded(&self.stiffness_n_m)
    }

    /// C on one node, to ground.
    pub fn grounded_damping_matrix(&self) -> Matrix5 {
        grounded(&self.damping_n_s_m)
    }

    /// K between two nodes.
    pub fn linked_stiffness_matrix(&self) -> Matrix10 {
        linked(&self.stiffness_n_m)
    }

    /// C between two nodes.
    pub fn linked_damping_matrix(&self) -> Matrix10 {
        linked(&self.damping_n_s_m)
    }

    /// The force on the first node for the relative displacement d = u_a − u_b and its rate, N.
    pub fn force_n(&self, displacement_m: [f64; 2], velocity_m_s: [f64; 2]) -> [f64; 2] {
        let f = -(self.stiffness_n_m * nalgebra::Vector2::from(displacement_m)
            + self.damping_n_s_m * nalgebra::Vector2::from(velocity_m_s));
        [f.x, f.y]
    }
}

/// A bearing behind a radial clearance δ, for the relative motion d = u_a − u_b, ḋ: nothing while
/// r = |d| ≤ δ; beyond, with n = d/r, the force f_a = −K (d − δ n) − C ḋ and the slope
/// ∂(d − δ n)/∂d = I − (δ/r)(I − n nᵀ) (the stiffness Jacobian is −K times it).
pub fn deadband(
    bearing: &LinearBearing,
    clearance_m: f64,
    displacement_m: [f64; 2],
    velocity_m_s: [f64; 2],
) -> Option<([f64; 2], Matrix2<f64>)> {
    let d = nalgebra::Vector2::from(displacement_m);
    let r = d.norm();
    if r <= clearance_m {
        return None;
    }
    let n = d / r;
    let engaged = d - clearance_m * n;
    let slope = Matrix2::identity() - (clearance_m / r) * (Matrix2::identity() - n * n.transpose());
    Some((bearing.force_n([engaged.x, engaged.y], velocity_m_s), slope))
}

fn grounded(block: &Matrix2<f64>) -> Matrix5 {
    let mut m = Matrix5::zeros();
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(block);
    m
}

fn linked(block: &Matrix2<f64>) -> Matrix10 {
    let mut m = Matrix10::zeros();
    for (row, col, sign) in [(0, 0, 1.0), (0, 5, -1.0), (5, 0, -1.0), (5, 5, 1.0)] {
        m.fixed_view_mut::<2, 2>(row, col).copy_from(&(block * sign));
    }
    m
}

/// A bearing whose eight coefficients follow the speed of its rotor ([`CoefficientTable`]s, looked
/// up at |Ω|).
#[derive(Debug, Clone, PartialEq)]
pub struct BearingTable {
    /// kxx, kxy, kyx, kyy, N/m.
    pub stiffness_n_m: [CoefficientTable; 4],
    /// cxx, cxy, cyx, cyy, N·s/m.
    pub damping_n_s_m: [CoefficientTable; 4],
    /// β of a Rayleigh damping β K on the whole structure, s (0: the shafts' alone): C(Ω) + β K(Ω).
    pub stiffness_proportional_s: f64,
}

impl BearingTable {
    /// The coefficients at the rotor speed `speed_rad_s`.
    pub fn at(&self, speed_rad_s: f64) -> LinearBearing {
        let matrix = |t: &[CoefficientTable; 4]| {
            let [xx, xy, yx, yy] = t.each_ref().map(|c| c.value_at(speed_rad_s));
            Matrix2::new(xx, xy, yx, yy)
        };
        let stiffness_n_m = matrix(&self.stiffness_n_m);
        let damping_n_s_m = matrix(&self.damping_n_s_m) + self.stiffness_proportional_s * stiffness_n_m;
        LinearBearing { stiffness_n_m, damping_n_s_m }
    }
}

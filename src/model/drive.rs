//! Torsional drive condition of a rotor (docs/physics.md sections 2.4 and 3).
//!
//! The rotor's rigid spin Ω t is imposed; θz is the twist relative to it. Without a restraint the one-sided
//! friction torque would make θz drift, so one node is tied to the drive: either rigidly (the θz DOF is
//! removed) or through a torsional spring–damper (motor/load compliance).

use super::disk::Matrix5;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TorsionalDrive {
    /// θz = 0 at the node.
    Fixed,
    /// Spring–damper between θz of the node and the ideal drive.
    Spring { stiffness_n_m_rad: f64, damping_n_m_s_rad: f64 },
    /// No restraint (torsional rigid-body mode).
    Free,
}

impl TorsionalDrive {
    /// True when the node's θz is removed from the model.
    pub fn constrains_twist(&self) -> bool {
        matches!(self, TorsionalDrive::Fixed)
    }

    pub fn stiffness_matrix(&self) -> Matrix5 {
        match self {
            TorsionalDrive::Spring { stiffness_n_m_rad, .. } => twist_only(*stiffness_n_m_rad),
            _ => Matrix5::zeros(),
        }
    }

    pub fn damping_matrix(&self) -> Matrix5 {
        match self {
            TorsionalDrive::Spring { damping_n_m_s_rad, .. } => twist_only(*damping_n_m_s_rad),
            _ => Matrix5::zeros(),
        }
    }
}

fn twist_only(value: f64) -> Matrix5 {
    let mut m = Matrix5::zeros();
    m[(4, 4)] = value;
    m
}

//! The nonlinear forces of the time response, gathered on the few DOFs they act on.
//!
//! The rub acts on x, y, θz of the two rub nodes and each unbalance on x, y, θz of its disk: a set S
//! of at most 18 free DOFs. [`NonlinearForces::evaluate`] gives the forces on S and their derivatives
//! with respect to the displacements, rates and accelerations of S, which is all Newton's method needs
//! (the integrator condenses the linear rest of the system onto S).

use super::rub::{RubKinematics, RubLaw, RubResponse};
use super::unbalance::{DiskMotion, Unbalance};
use super::{Dof, Model};
use crate::config::RotorId;
use nalgebra::DMatrix;

const SITE_DOFS: [Dof; 3] = [Dof::X, Dof::Y, Dof::ThetaZ];

/// The rigid motion of both rotors at one instant: angle Θ = ∫Ω dt, speed Ω, acceleration Ω̇ (signed,
/// indexed LPR, HPR).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorMotion {
    pub angle_rad: [f64; 2],
    pub speed_rad_s: [f64; 2],
    pub acceleration_rad_s2: [f64; 2],
}

impl RotorMotion {
    pub fn speed(&self, rotor: RotorId) -> f64 {
        self.speed_rad_s[rotor.index()]
    }
}

/// Forces on S and their Jacobians, written in place by [`NonlinearForces::evaluate`].
#[derive(Debug, Clone)]
pub struct ForceEvaluation {
    /// Generalized forces on each DOF of S.
    pub force: Vec<f64>,
    /// ∂force/∂q_S, ∂force/∂q̇_S, ∂force/∂q̈_S.
    pub d_displacement: DMatrix<f64>,
    pub d_rate: DMatrix<f64>,
    pub d_acceleration: DMatrix<f64>,
    /// The rub's detail (forces, penetration, contact), when the model has a rub section.
    pub rub: Option<RubResponse>,
}

/// x, y, θz of a node as positions in S (`None` where the DOF is constrained).
type SiteSlots = [Option<usize>; 3];

struct RubElement {
    law: RubLaw,
    lpr: SiteSlots,
    hpr: SiteSlots,
}

struct UnbalanceElement {
    unbalance: Unbalance,
    rotor: RotorId,
    slots: SiteSlots,
}

/// The nonlinear force elements of a model and the DOF set S they act on.
pub struct NonlinearForces {
    /// Free-DOF index of each member of S.
    dofs: Vec<usize>,
    rub: Option<RubElement>,
    unbalances: Vec<UnbalanceElement>,
    unbalance_torque: bool,
}

impl NonlinearForces {
    pub fn new(model: &Model) -> NonlinearForces {
        let mut dofs: Vec<usize> = Vec::new();
        let mut slots_of = |node: usize| -> SiteSlots {
            SITE_DOFS.map(|dof| {
                model.free_dof(node, dof).map(|free| match dofs.iter().position(|&d| d == free) {
                    Some(slot) => slot,
                    None => {
                        dofs.push(free);
                        dofs.len() - 1
                    }
                })
            })
        };
        let rub = model.rub.as_ref().map(|site| RubElement {
            law: site.law,
            lpr: slots_of(site.lpr_node),
            hpr: slots_of(site.hpr_node),
        });
        let unbalances = model
            .disks
            .iter()
            .filter(|disk| disk.unbalance_kg_m != 0.0)
            .map(|disk| UnbalanceElement {
                unbalance: disk.unbalance(),
                rotor: disk.rotor,
                slots: slots_of(disk.node),
            })
            .collect();
        NonlinearForces { dofs, rub, unbalances, unbalance_torque: model.unbalance_torque }
    }

    /// The free-DOF index of each member of S.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    /// A zeroed evaluation of the right size.
    pub fn new_evaluation(&self) -> ForceEvaluation {
        let s = self.dofs.len();
        ForceEvaluation {
            force: vec![0.0; s],
            d_displacement: DMatrix::zeros(s, s),
            d_rate: DMatrix::zeros(s, s),
            d_acceleration: DMatrix::zeros(s, s),
            rub: None,
        }
    }

    /// Forces on S for the displacements, rates and accelerations of S. `approach_speed_m_s` is the
    /// rub's radial speed when the current contact began (hysteresis only).
    pub fn evaluate(
        &self,
        rotors: &RotorMotion,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        approach_speed_m_s: Option<f64>,
        out: &mut ForceEvaluation,
    ) {
        out.force.fill(0.0);
        out.d_displacement.fill(0.0);
        out.d_rate.fill(0.0);
        out.d_acceleration.fill(0.0);
        let value = |x: &[f64], slot: Option<usize>| slot.map_or(0.0, |s| x[s]);

        for element in &self.unbalances {
            let slot = element.rotor.index();
            let [sx, sy, sz] = element.slots;
            let motion = DiskMotion {
                rotor_angle_rad: rotors.angle_rad[slot],
                rotor_speed_rad_s: rotors.speed_rad_s[slot],
                rotor_acceleration_rad_s2: rotors.acceleration_rad_s2[slot],
                twist_rad: value(q, sz),
                twist_rate_rad_s: value(v, sz),
                twist_acceleration_rad_s2: value(a, sz),
                acceleration_m_s2: [value(a, sx), value(a, sy)],
            };
            let f = element.unbalance.evaluate(&motion, self.unbalance_torque);
            scatter(out, &element.slots, &element.slots, &f.generalized_forces(), |i, j| {
                (f.d_displacement[(i, j)], f.d_rate[(i, j)], f.d_acceleration[(i, j)])
            });
        }

        out.rub = self.rub.as_ref().map(|element| {
            let [lx, ly, lz] = element.lpr;
            let [hx, hy, hz] = element.hpr;
            let motion = RubKinematics {
                displacement_m: [value(q, lx) - value(q, hx), value(q, ly) - value(q, hy)],
                velocity_m_s: [value(v, lx) - value(v, hx), value(v, ly) - value(v, hy)],
                twist_rate_rad_s: [value(v, lz), value(v, hz)],
                lpr_speed_rad_s: rotors.speed(RotorId::Lpr),
                hpr_speed_rad_s: rotors.speed(RotorId::Hpr),
            };
            element.law.evaluate(&motion, approach_speed_m_s)
        });
        if let (Some(element), Some(rub)) = (&self.rub, out.rub.take()) {
            let slots = [element.lpr, element.hpr].concat();
            scatter(out, &slots, &slots, &rub.generalized_forces(), |i, j| {
                (rub.stiffness[(i, j)], rub.damping[(i, j)], 0.0)
            });
            out.rub = Some(rub);
        }
    }
}

/// Adds local forces and Jacobians (a closure giving (∂/∂q, ∂/∂q̇, ∂/∂q̈) of local row i, column j)
/// into S; constrained local DOFs are skipped.
fn scatter(
    out: &mut ForceEvaluation,
    rows: &[Option<usize>],
    cols: &[Option<usize>],
    force: &[f64],
    jacobian: impl Fn(usize, usize) -> (f64, f64, f64),
) {
    for (i, row) in rows.iter().enumerate() {
        let Some(r) = *row else { continue };
        out.force[r] += force[i];
        for (j, col) in cols.iter().enumerate() {
            let Some(c) = *col else { continue };
            let (dq, dv, da) = jacobian(i, j);
            out.d_displacement[(r, c)] += dq;
            out.d_rate[(r, c)] += dv;
            out.d_acceleration[(r, c)] += da;
        }
    }
}

//! The nonlinear forces of the time response, gathered on the few DOFs they act on.
//!
//! The rub acts on x, y, θz of the two rub nodes and each unbalance on x, y, θz of its disk: a set S
//! of 6 + 3 per unbalanced disk free DOFs, less those a fixed drive removes (17 on the default rotor:
//! D2 sits on the HPR's drive node, whose twist is fixed). [`NonlinearForces::evaluate`] gives the
//! forces on S and their derivatives with respect to the displacements, rates and accelerations of
//! S, which is all Newton's method needs (the integrator condenses the linear rest of the system onto
//! S).

use super::rub::{RubKinematics, RubLaw, RubResponse};
use super::unbalance::{DiskMotion, Unbalance};
use super::{Dof, Model};
use crate::config::RotorId;
use nalgebra::DMatrix;

const SITE_DOFS: [Dof; 3] = [Dof::X, Dof::Y, Dof::ThetaZ];

/// The rigid motion of both rotors at one instant: angle Θ = ∫Ω dt, speed Ω, acceleration Ω̇ (signed,
/// indexed LPR, HPR).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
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

/// The value in `x` at a position of S (0 for a constrained DOF).
fn value(x: &[f64], slot: Option<usize>) -> f64 {
    slot.map_or(0.0, |s| x[s])
}

impl RubElement {
    /// The relative motion of the rub nodes at displacements `q` and rates `v` of S.
    fn kinematics(&self, rotors: &RotorMotion, q: &[f64], v: &[f64]) -> RubKinematics {
        let [lx, ly, lz] = self.lpr;
        let [hx, hy, hz] = self.hpr;
        RubKinematics {
            displacement_m: [value(q, lx) - value(q, hx), value(q, ly) - value(q, hy)],
            velocity_m_s: [value(v, lx) - value(v, hx), value(v, ly) - value(v, hy)],
            twist_rate_rad_s: [value(v, lz), value(v, hz)],
            lpr_speed_rad_s: rotors.speed(RotorId::Lpr),
            hpr_speed_rad_s: rotors.speed(RotorId::Hpr),
        }
    }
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

    /// The free-DOF index of each member of S (or, after [`Self::renumber`], its coordinate).
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    /// Moves S to other coordinates in which the same DOFs are kept as they are (a reduced model's
    /// physical coordinates): `coordinate` maps each free-DOF index to its new index.
    pub fn renumber(&mut self, coordinate: impl Fn(usize) -> usize) {
        for dof in &mut self.dofs {
            *dof = coordinate(*dof);
        }
    }

    /// The deepest rub penetration the contact law is trusted at, m (`None` without a rub).
    pub fn rub_penetration_limit_m(&self) -> Option<f64> {
        self.rub.as_ref().map(|rub| rub.law.penetration_limit_m)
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

    /// Forces on S for the displacements, rates and accelerations of S, with the three Jacobians.
    /// `approach_speed_m_s` is the rub's radial speed when the current contact began (hysteresis only).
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
        out.rub = self.visit(rotors, q, v, a, approach_speed_m_s, out);
    }

    /// What Newton needs, and no more: the forces and D = ∂F/∂a + c_v ∂F/∂q̇ + c_q ∂F/∂q (row-major
    /// |S| × |S|), written in place. Returns the rub's detail.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_newton(
        &self,
        rotors: &RotorMotion,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        approach_speed_m_s: Option<f64>,
        (c_q, c_v): (f64, f64),
        force: &mut [f64],
        jacobian: &mut [f64],
    ) -> Option<RubResponse> {
        force.fill(0.0);
        jacobian.fill(0.0);
        let mut sink = NewtonTerms { force, jacobian, size: self.dofs.len(), c_q, c_v };
        self.visit(rotors, q, v, a, approach_speed_m_s, &mut sink)
    }

    /// The rub's slip speed at displacements and rates of S (`None` without a rub or with the rub
    /// nodes exactly centred).
    pub fn rub_slip(&self, rotors: &RotorMotion, q: &[f64], v: &[f64]) -> Option<f64> {
        let element = self.rub.as_ref()?;
        element.law.slip_speed_m_s(&element.kinematics(rotors, q, v))
    }

    /// v_ε of the rub's regularised sign of the slip (`None` without a rub).
    pub fn slip_regularisation_m_s(&self) -> Option<f64> {
        self.rub.as_ref().map(|e| e.law.slip_regularisation_m_s)
    }

    /// The positions in S of x, y, θz of the LPR and of the HPR rub node (`None` without a rub; an
    /// entry is `None` where its DOF is constrained).
    pub fn rub_slots(&self) -> Option<[Option<usize>; 6]> {
        self.rub.as_ref().map(|e| [e.lpr[0], e.lpr[1], e.lpr[2], e.hpr[0], e.hpr[1], e.hpr[2]])
    }

    /// The positions in S of the lateral displacements x and y of every site (rub nodes and disks).
    pub fn lateral_slots(&self) -> Vec<usize> {
        let rub = self.rub.iter().flat_map(|e| [e.lpr, e.hpr]);
        let disks = self.unbalances.iter().map(|e| e.slots);
        let mut slots: Vec<usize> = rub.chain(disks).flat_map(|[x, y, _]| [x, y]).flatten().collect();
        slots.sort_unstable();
        slots.dedup();
        slots
    }

    /// For each DOF of S, the DOFs of S its force may depend on (the Jacobians' sparsity pattern).
    pub fn pattern(&self) -> Vec<Vec<usize>> {
        let mut pattern = vec![Vec::new(); self.dofs.len()];
        let mut couple = |slots: &[Option<usize>]| {
            for row in slots.iter().flatten() {
                for col in slots.iter().flatten() {
                    if !pattern[*row].contains(col) {
                        pattern[*row].push(*col);
                    }
                }
            }
        };
        for element in &self.unbalances {
            couple(&element.slots);
        }
        if let Some(element) = &self.rub {
            couple(&[element.lpr, element.hpr].concat());
        }
        for row in &mut pattern {
            row.sort_unstable();
        }
        pattern
    }

    /// Runs every element, handing its forces and Jacobian entries to `sink`; returns the rub's detail.
    fn visit(
        &self,
        rotors: &RotorMotion,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        approach_speed_m_s: Option<f64>,
        sink: &mut impl Sink,
    ) -> Option<RubResponse> {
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
            scatter(sink, &element.slots, &f.generalized_forces(), |i, j| {
                (f.d_displacement[(i, j)], f.d_rate[(i, j)], f.d_acceleration[(i, j)])
            });
        }

        let element = self.rub.as_ref()?;
        let rub = element.law.evaluate(&element.kinematics(rotors, q, v), approach_speed_m_s);
        if rub.in_contact {
            let [lx, ly, lz] = element.lpr;
            let [hx, hy, hz] = element.hpr;
            let slots = [lx, ly, lz, hx, hy, hz];
            scatter(sink, &slots, &rub.generalized_forces(), |i, j| {
                (rub.stiffness[(i, j)], rub.damping[(i, j)], 0.0)
            });
        }
        Some(rub)
    }
}

/// Where the elements' forces and Jacobian entries go.
trait Sink {
    fn force(&mut self, slot: usize, value: f64);
    /// (∂/∂q, ∂/∂q̇, ∂/∂q̈) of the force at `row` with respect to the DOF at `col`.
    fn jacobian(&mut self, row: usize, col: usize, d_q: f64, d_v: f64, d_a: f64);
}

impl Sink for ForceEvaluation {
    fn force(&mut self, slot: usize, value: f64) {
        self.force[slot] += value;
    }

    fn jacobian(&mut self, row: usize, col: usize, d_q: f64, d_v: f64, d_a: f64) {
        self.d_displacement[(row, col)] += d_q;
        self.d_rate[(row, col)] += d_v;
        self.d_acceleration[(row, col)] += d_a;
    }
}

/// The forces and the combined Jacobian D of Newton's iteration matrix.
struct NewtonTerms<'a> {
    force: &'a mut [f64],
    jacobian: &'a mut [f64],
    size: usize,
    c_q: f64,
    c_v: f64,
}

impl Sink for NewtonTerms<'_> {
    fn force(&mut self, slot: usize, value: f64) {
        self.force[slot] += value;
    }

    fn jacobian(&mut self, row: usize, col: usize, d_q: f64, d_v: f64, d_a: f64) {
        self.jacobian[row * self.size + col] += d_a + self.c_v * d_v + self.c_q * d_q;
    }
}

/// Hands local forces and Jacobians (a closure giving (∂/∂q, ∂/∂q̇, ∂/∂q̈) of local row i, column j)
/// to the sink at their S positions; constrained local DOFs are skipped.
fn scatter(
    sink: &mut impl Sink,
    slots: &[Option<usize>],
    force: &[f64],
    jacobian: impl Fn(usize, usize) -> (f64, f64, f64),
) {
    for (i, row) in slots.iter().enumerate() {
        let Some(r) = *row else { continue };
        sink.force(r, force[i]);
        for (j, col) in slots.iter().enumerate() {
            let Some(c) = *col else { continue };
            let (d_q, d_v, d_a) = jacobian(i, j);
            sink.jacobian(r, c, d_q, d_v, d_a);
        }
    }
}

//! The nonlinear forces of the time response, gathered on the few DOFs they act on.
//!
//! Each unbalance acts on x, y, θz of its disk, each rub section on x, y, θz of its two nodes (a
//! casing ring has x and y only; the rigid casing none), and each support that is not a constant
//! linear one (a speed-dependent bearing, an inter-shaft bearing with a clearance, a squeeze-film
//! damper) on x, y of its nodes: a small set S of free DOFs, less those a fixed drive removes (17 on
//! the default rotor: D2 sits on the HPR's drive node, whose twist is fixed). [`NonlinearForces::evaluate`] gives the
//! forces on S and their derivatives with respect to the displacements, rates and accelerations of
//! S, which is all Newton's method needs (the integrator condenses the linear rest of the system onto
//! S).

use super::bearing::{BearingTable, LinearBearing, deadband};
use super::rub::{RubKinematics, RubLaw, RubResponse};
use super::squeeze_film::SqueezeFilmDamper;
use super::unbalance::{DiskMotion, Unbalance};
use super::{Dof, Model, SupportCoefficients};
use crate::config::RotorId;
use nalgebra::{DMatrix, Matrix2};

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
    /// Each rub section's detail (forces, penetration, contact), in the model's order.
    pub rubs: Vec<RubResponse>,
    /// Each squeeze-film damper's eccentricity ratio ε, in the model's order (≥ 1: the journal is on
    /// its housing, where the film model does not hold).
    pub dampers: Vec<f64>,
}

/// x, y, θz of a node as positions in S (`None` where the DOF is constrained or absent).
type SiteSlots = [Option<usize>; 3];

struct RubElement {
    law: RubLaw,
    inner: SiteSlots,
    outer: SiteSlots,
    inner_rotor: RotorId,
    /// `None`: the outer body is a stator, which does not spin.
    outer_rotor: Option<RotorId>,
}

/// The value in `x` at a position of S (0 for a constrained DOF).
fn value(x: &[f64], slot: Option<usize>) -> f64 {
    slot.map_or(0.0, |s| x[s])
}

impl RubElement {
    /// The relative motion of the rub nodes at displacements `q` and rates `v` of S.
    fn kinematics(&self, rotors: &RotorMotion, q: &[f64], v: &[f64]) -> RubKinematics {
        let [ix, iy, iz] = self.inner;
        let [ox, oy, oz] = self.outer;
        RubKinematics {
            displacement_m: [value(q, ix) - value(q, ox), value(q, iy) - value(q, oy)],
            velocity_m_s: [value(v, ix) - value(v, ox), value(v, iy) - value(v, oy)],
            twist_rate_rad_s: [value(v, iz), value(v, oz)],
            inner_speed_rad_s: rotors.speed(self.inner_rotor),
            outer_speed_rad_s: self.outer_rotor.map_or(0.0, |rotor| rotors.speed(rotor)),
        }
    }

    /// `[x, y, θz]` of the inner node, then of the outer one.
    fn slots(&self) -> [Option<usize>; 6] {
        let ([a, b, c], [d, e, f]) = (self.inner, self.outer);
        [a, b, c, d, e, f]
    }
}

struct UnbalanceElement {
    unbalance: Unbalance,
    rotor: RotorId,
    slots: SiteSlots,
}

/// x, y of the two nodes a and b of a support-like element (b's `None` for ground), as positions in S.
struct Link {
    a: [Option<usize>; 2],
    b: [Option<usize>; 2],
}

impl Link {
    /// d = u_a − u_b in `x` (displacements or rates of S).
    fn relative(&self, x: &[f64]) -> [f64; 2] {
        [0, 1].map(|k| value(x, self.a[k]) - value(x, self.b[k]))
    }

    fn slots(&self) -> [Option<usize>; 4] {
        let ([ax, ay], [bx, by]) = (self.a, self.b);
        [ax, ay, bx, by]
    }

    /// Hands the force `force` on a (and −`force` on b) to `sink`, with its derivatives with respect to
    /// d and ḋ: on (a, b) the 4×4 blocks are [J, −J; −J, J].
    fn scatter(
        &self,
        sink: &mut impl Sink,
        force: [f64; 2],
        d_displacement: &Matrix2<f64>,
        d_rate: &Matrix2<f64>,
    ) {
        let [fx, fy] = force;
        let sign = |i: usize| if i < 2 { 1.0 } else { -1.0 };
        scatter(sink, &self.slots(), &[fx, fy, -fx, -fy], |i, j| {
            let s = sign(i) * sign(j);
            (s * d_displacement[(i % 2, j % 2)], s * d_rate[(i % 2, j % 2)], 0.0)
        });
    }
}

/// A squeeze-film damper: the film's force on the journal node a, and its reaction on the housing b.
struct DamperElement {
    damper: SqueezeFilmDamper,
    link: Link,
}

/// A bearing behind a radial clearance ([`deadband`]).
struct DeadbandElement {
    bearing: LinearBearing,
    clearance_m: f64,
    link: Link,
}

/// A support whose coefficients follow its rotor's speed: linear in the motion, but with a K and C
/// that change with the speed, so it is a force on S rather than part of the integrator's matrices
/// (which then need no refactorisation when the speed changes). `f_a = −K(Ω) d − C(Ω) ḋ`, d = u_a − u_b.
struct SupportElement {
    table: BearingTable,
    rotor: RotorId,
    link: Link,
}

/// The nonlinear force elements of a model and the DOF set S they act on.
pub struct NonlinearForces {
    /// Free-DOF index of each member of S.
    dofs: Vec<usize>,
    rubs: Vec<RubElement>,
    unbalances: Vec<UnbalanceElement>,
    supports: Vec<SupportElement>,
    dampers: Vec<DamperElement>,
    deadbands: Vec<DeadbandElement>,
    unbalance_torque: bool,
    /// The entries of D (row-major, |S| × |S|) that a force can write: [`Self::pattern`], flattened.
    jacobian_entries: Vec<usize>,
}

impl NonlinearForces {
    pub fn new(model: &Model) -> NonlinearForces {
        let mut dofs: Vec<usize> = Vec::new();
        // x, y, θz of a node in S (θz left out for a support, which has no torque).
        let mut slots_of = |node: Option<usize>, with_twist: bool| -> SiteSlots {
            SITE_DOFS.map(|dof| {
                if dof == Dof::ThetaZ && !with_twist {
                    return None;
                }
                let free = model.free_dof(node?, dof)?;
                Some(match dofs.iter().position(|&d| d == free) {
                    Some(slot) => slot,
                    None => {
                        dofs.push(free);
                        dofs.len() - 1
                    }
                })
            })
        };
        // S in the order: unbalanced disks, speed-dependent supports, rub sections as listed. A rub
        // section added after the others adds its DOFs at the end of S: while it does not touch, its
        // rows of Newton's matrix are those of the identity, eliminated last, so the others' results
        // stay the same to the bit.
        let unbalances = model
            .disks
            .iter()
            .filter(|disk| disk.unbalance_kg_m != 0.0)
            .map(|disk| UnbalanceElement {
                unbalance: disk.unbalance(),
                rotor: disk.rotor,
                slots: slots_of(Some(disk.node), true),
            })
            .collect();
        let supports = model
            .supports
            .iter()
            .filter_map(|site| match &site.coefficients {
                SupportCoefficients::Constant(_) | SupportCoefficients::Deadband { .. } => None,
                SupportCoefficients::SpeedDependent { rotor, table } => {
                    let [ax, ay, _] = slots_of(Some(site.nodes.0), false);
                    let [bx, by, _] = slots_of(site.nodes.1, false);
                    Some(SupportElement {
                        table: (**table).clone(),
                        rotor: *rotor,
                        link: Link { a: [ax, ay], b: [bx, by] },
                    })
                }
            })
            .collect();
        let deadbands = model
            .supports
            .iter()
            .filter_map(|site| match &site.coefficients {
                SupportCoefficients::Deadband { bearing, clearance_m } => {
                    let [ax, ay, _] = slots_of(Some(site.nodes.0), false);
                    let [bx, by, _] = slots_of(site.nodes.1, false);
                    Some(DeadbandElement {
                        bearing: *bearing,
                        clearance_m: *clearance_m,
                        link: Link { a: [ax, ay], b: [bx, by] },
                    })
                }
                _ => None,
            })
            .collect();
        let dampers = model
            .dampers
            .iter()
            .map(|site| {
                let [ax, ay, _] = slots_of(Some(site.nodes.0), false);
                let [bx, by, _] = slots_of(site.nodes.1, false);
                DamperElement { damper: site.damper, link: Link { a: [ax, ay], b: [bx, by] } }
            })
            .collect();
        let rubs = model
            .rubs
            .iter()
            .map(|site| RubElement {
                law: site.law,
                inner: slots_of(Some(site.inner_node), true),
                outer: slots_of(site.outer_node, true),
                inner_rotor: site.inner_rotor,
                outer_rotor: site.outer_rotor,
            })
            .collect();
        let mut forces = NonlinearForces {
            dofs,
            rubs,
            unbalances,
            supports,
            dampers,
            deadbands,
            unbalance_torque: model.unbalance_torque,
            jacobian_entries: Vec::new(),
        };
        let s = forces.dofs.len();
        forces.jacobian_entries = forces
            .pattern()
            .iter()
            .enumerate()
            .flat_map(|(i, row)| row.iter().map(move |&j| i * s + j))
            .collect();
        forces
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

    /// Number of rub sections.
    pub fn rub_count(&self) -> usize {
        self.rubs.len()
    }

    /// The first rub section of `responses` (one per section) that penetrates deeper than its
    /// contact law is trusted at: its penetration and that limit, m.
    pub fn beyond_contact_law(&self, responses: &[RubResponse]) -> Option<(f64, f64)> {
        debug_assert_eq!(responses.len(), self.rubs.len());
        self.rubs
            .iter()
            .zip(responses)
            .map(|(element, rub)| (rub.penetration_m, element.law.penetration_limit_m))
            .find(|(penetration, limit)| penetration > limit)
    }

    /// A zeroed evaluation of the right size.
    pub fn new_evaluation(&self) -> ForceEvaluation {
        let s = self.dofs.len();
        ForceEvaluation {
            force: vec![0.0; s],
            d_displacement: DMatrix::zeros(s, s),
            d_rate: DMatrix::zeros(s, s),
            d_acceleration: DMatrix::zeros(s, s),
            rubs: Vec::with_capacity(self.rubs.len()),
            dampers: Vec::with_capacity(self.dampers.len()),
        }
    }

    /// Forces on S for the displacements, rates and accelerations of S, with the three Jacobians.
    /// `approach_speeds_m_s` holds, per rub section, its radial speed when the current contact began
    /// (hysteresis only).
    pub fn evaluate(
        &self,
        rotors: &RotorMotion,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        approach_speeds_m_s: &[Option<f64>],
        out: &mut ForceEvaluation,
    ) {
        out.force.fill(0.0);
        out.d_displacement.fill(0.0);
        out.d_rate.fill(0.0);
        out.d_acceleration.fill(0.0);
        let (mut rubs, mut dampers) = (std::mem::take(&mut out.rubs), std::mem::take(&mut out.dampers));
        self.visit(rotors, (q, v, a), approach_speeds_m_s, out, (&mut rubs, &mut dampers));
        (out.rubs, out.dampers) = (rubs, dampers);
    }

    /// What Newton needs, and no more: the forces and D = ∂F/∂a + c_v ∂F/∂q̇ + c_q ∂F/∂q (row-major
    /// |S| × |S|), written in place, and each rub section's detail and each damper's eccentricity
    /// into `detail`. Only D's entries in [`Self::pattern`] are written (cleared first): the others
    /// keep what `jacobian` held, zero for a buffer that started so.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_newton(
        &self,
        rotors: &RotorMotion,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        approach_speeds_m_s: &[Option<f64>],
        (c_q, c_v): (f64, f64),
        force: &mut [f64],
        jacobian: &mut [f64],
        detail: (&mut Vec<RubResponse>, &mut Vec<f64>),
    ) {
        force.fill(0.0);
        // Only the entries a force writes (the rest stay zero): a fraction of |S|² on most rotors.
        for &entry in &self.jacobian_entries {
            jacobian[entry] = 0.0;
        }
        let mut sink = NewtonTerms { force, jacobian, size: self.dofs.len(), c_q, c_v };
        self.visit(rotors, (q, v, a), approach_speeds_m_s, &mut sink, detail)
    }

    /// Rub section `index`'s slip speed at displacements and rates of S (`None` with the rub nodes
    /// exactly centred).
    pub fn rub_slip(&self, index: usize, rotors: &RotorMotion, q: &[f64], v: &[f64]) -> Option<f64> {
        let element = &self.rubs[index];
        element.law.slip_speed_m_s(&element.kinematics(rotors, q, v))
    }

    /// v_ε of rub section `index`'s regularised sign of the slip.
    pub fn slip_regularisation_m_s(&self, index: usize) -> f64 {
        self.rubs[index].law.slip_regularisation_m_s
    }

    /// The positions in S of x, y, θz of rub section `index`'s inner and outer node (an entry is
    /// `None` where its DOF is constrained or absent).
    pub fn rub_slots(&self, index: usize) -> [Option<usize>; 6] {
        self.rubs[index].slots()
    }

    /// The positions in S of the lateral displacements x and y of every site (rub nodes and disks).
    pub fn lateral_slots(&self) -> Vec<usize> {
        let rubs = self.rubs.iter().flat_map(|e| [e.inner, e.outer]);
        let disks = self.unbalances.iter().map(|e| e.slots);
        let mut slots: Vec<usize> = rubs.chain(disks).flat_map(|[x, y, _]| [x, y]).flatten().collect();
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
        let links = self.supports.iter().map(|e| &e.link);
        for link in
            links.chain(self.dampers.iter().map(|e| &e.link)).chain(self.deadbands.iter().map(|e| &e.link))
        {
            couple(&link.slots());
        }
        for element in &self.rubs {
            couple(&element.slots());
        }
        for row in &mut pattern {
            row.sort_unstable();
        }
        pattern
    }

    /// Runs every element, handing its forces and Jacobian entries to `sink`, each rub section's
    /// detail to `rubs` and each damper's eccentricity ratio to `dampers` (both cleared first: their
    /// storage is reused).
    fn visit(
        &self,
        rotors: &RotorMotion,
        (q, v, a): (&[f64], &[f64], &[f64]),
        approach_speeds_m_s: &[Option<f64>],
        sink: &mut impl Sink,
        (rubs, dampers): (&mut Vec<RubResponse>, &mut Vec<f64>),
    ) {
        debug_assert_eq!(approach_speeds_m_s.len(), self.rubs.len());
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

        // Linear supports and deadbands: f_a = −K d − C ḋ (beyond the clearance, with K times its slope).
        for element in &self.supports {
            let bearing = element.table.at(rotors.speed(element.rotor));
            let (d, d_rate) = (element.link.relative(q), element.link.relative(v));
            let force = bearing.force_n(d, d_rate);
            element.link.scatter(sink, force, &-bearing.stiffness_n_m, &-bearing.damping_n_s_m);
        }

        for element in &self.deadbands {
            let (d, d_rate) = (element.link.relative(q), element.link.relative(v));
            let Some((force, slope)) = deadband(&element.bearing, element.clearance_m, d, d_rate) else {
                continue;
            };
            let k = element.bearing.stiffness_n_m * slope;
            element.link.scatter(sink, force, &-k, &-element.bearing.damping_n_s_m);
        }

        dampers.clear();
        for element in &self.dampers {
            let (d, d_rate) = (element.link.relative(q), element.link.relative(v));
            dampers.push(element.damper.eccentricity_ratio(d));
            // On the housing (ε ≥ 1) the film has no force to give: the step is refused after Newton
            // (the integrator checks the eccentricities), so an iterate there contributes nothing.
            let Ok(film) = element.damper.evaluate(d, d_rate) else { continue };
            element.link.scatter(sink, film.force_n, &film.d_displacement_n_m, &film.d_rate_n_s_m);
        }

        rubs.clear();
        for (element, &approach) in self.rubs.iter().zip(approach_speeds_m_s) {
            let rub = element.law.evaluate(&element.kinematics(rotors, q, v), approach);
            if rub.in_contact {
                scatter(sink, &element.slots(), &rub.generalized_forces(), |i, j| {
                    (rub.stiffness[(i, j)], rub.damping[(i, j)], 0.0)
                });
            }
            rubs.push(rub);
        }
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

//! Newmark-β time integration with Newton iterations on the nonlinear forces (docs/physics.md section 7).
//!
//! The equations of motion, with the rotor speeds Ω_L(t), Ω_H(t) as inputs:
//!
//! ```text
//! M q̈ + (C + Ω_L G_L + Ω_H G_H) q̇ + K q = F(t, q, q̇, q̈)       F: unbalance (with torsion) and rub
//! ```
//! Each step from t to t + Δt solves for a = q̈(t + Δt) with
//!
//! ```text
//! q = q̃ + βΔt² a,   q̇ = ṽ + γΔt a,   q̃ = q_n + Δt q̇_n + (½ − β)Δt² q̈_n,   ṽ = q̇_n + (1 − γ)Δt q̈_n
//! R(a) = M a + C_t q̇ + K q − F(t + Δt, q, q̇, a) = 0,    C_t = C + Ω_L G_L + Ω_H G_H at t + Δt
//! ```
//! by Newton's method. F acts only on a small DOF set S (rub nodes and disks), so the Newton matrix is
//! the banded linear part J = M + γΔt C_t + βΔt² K minus a low-rank term E D Eᵀ, where
//! D = ∂F_S/∂a + γΔt ∂F_S/∂q̇ + βΔt² ∂F_S/∂q is |S|×|S|. It is inverted with the Woodbury identity
//! from one band LU of J and Z = J⁻¹E (computed with the factorisation):
//!
//! ```text
//! (J − E D Eᵀ)⁻¹ R = y + Z (I − D Z_S)⁻¹ D y_S,   y = J⁻¹ R,  Z_S = Eᵀ Z
//! ```
//! Every step solves the linear part once and runs Newton on the nonlinear forces alone: with
//! a_lin = −J⁻¹(C_t ṽ + K q̃), a = a_lin + Z f and f = F(a_S) is a system of |S| unknowns
//! (iteration matrix I − D Z_S), after which a = a_lin + Z f costs one n × |S| product. The general
//! path above, on the full residual, is kept as the reference it is tested against. The condensed
//! Newton starts from the forces
//! extrapolated (quadratically) from the last three steps, and its matrix I − D Z_S is carried from
//! step to step while it converges at once ([`Carry`]); both are part of the [`State`].
//!
//! The same integration runs on the full model or on its Craig–Bampton reduction
//! ([`super::reduction`]), whose coordinates then fill the state vectors.
//!
//! Modal damping ratios add C_m = F Fᵀ to C ([`super::modal_damping`]): dense, so it stays out of the
//! band matrices, J is factorised as band plus γΔt F Fᵀ ([`super::low_rank`]), and each product C_t v
//! adds F (Fᵀ v).
//!
//! At constant speed J is exact and factorised once. During speed changes it is built at reference
//! speeds kept in the state and moved when a speed drifts beyond [`REFERENCE_DRIFT`] of them; the
//! step carries the gyroscopic terms of the offset in its equation ([`Newmark::solve_condensed`]),
//! so it converges to the exact step either way.
//! The speeds vary linearly within a step, so the rotor angles Θ = ∫Ω dt are exact (trapezoid) for
//! the piecewise-linear speed profiles a run-up is made of.
//!
//! Stop: ‖Δa‖ ≤ tolerance · (1 + ‖a_n‖), Euclidean norms over the coordinates (on a reduced model
//! the physical and the mass-normalised modal ones, so the same tolerance is not quite the same test
//! there), a_n the acceleration the step starts from
//! (the scale of the step, known before it; with the converging ‖a‖ in its place the condensed path
//! would need Zᵀa_lin, an n × |S| product a step, for no better test). A step that does not converge
//! within the iteration limit, or that produces a non-finite number, fails with an error and leaves
//! the state as it was.

use super::banded::{BandMatrix, subtract_products};
use super::low_rank::{BandLowRankLu, LowRank};
use super::modal::ModalError;
use super::modal_damping::ModalDamping;
use super::reduction::{Coordinates, CraigBampton, ReductionError};
use super::small::{Singular, SmallLu};
use super::vector::dot;
use crate::config::{IntegratorConfig, ReductionMethod};
use crate::model::forces::{ForceEvaluation, NonlinearForces, RotorMotion};
use crate::model::{Model, SparseMatrix};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::fmt;

/// γ, β, the Newton settings and the model the integration runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkSettings {
    pub gamma: f64,
    pub beta: f64,
    pub tolerance: f64,
    pub max_iterations: usize,
    pub reduction: Reduction,
}

/// The model the time integration runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reduction {
    /// Every free DOF.
    Full,
    /// Craig–Bampton coordinates ([`super::reduction`]): x, y, θz of the disk and rub nodes kept
    /// physical, the fixed-interface modes up to `cutoff_hz`.
    CraigBampton { cutoff_hz: f64 },
}

impl From<&IntegratorConfig> for NewmarkSettings {
    fn from(config: &IntegratorConfig) -> Self {
        NewmarkSettings {
            gamma: config.newmark_gamma,
            beta: config.newmark_beta,
            tolerance: config.newton_tolerance,
            max_iterations: config.newton_max_iterations,
            reduction: match config.reduction {
                ReductionMethod::Full => Reduction::Full,
                ReductionMethod::CraigBampton => {
                    Reduction::CraigBampton { cutoff_hz: config.reduction_cutoff_hz }
                }
            },
        }
    }
}

impl Default for NewmarkSettings {
    fn default() -> Self {
        NewmarkSettings::from(&IntegratorConfig::default())
    }
}

/// Everything that evolves: copy it to save a state, assign it back to restore one exactly (also
/// through serde, bit for bit).
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub time_s: f64,
    /// Free-DOF displacements, rates and accelerations.
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    /// Rigid rotation of both rotors (angle, signed speed, acceleration over the last step).
    pub rotors: RotorMotion,
    /// Per rub section, the radial speed of its nodes when the current contact began (`None` out
    /// of contact).
    pub rub_approach_speeds_m_s: Vec<Option<f64>>,
    /// The nonlinear forces on the DOF set S at this state (the condensed Newton starts from them, so
    /// a restored state replays exactly).
    pub nonlinear_forces: Vec<f64>,
    /// The force Jacobian D (|S| × |S|, row-major) the condensed Newton matrix I − D Z_S carried
    /// into the next step was formed from (empty: the next step forms its own). Part of the state so
    /// that a restored state iterates with the same matrix and replays exactly.
    pub newton_jacobian: Vec<f64>,
    /// Steps left that form their own Newton matrix before carrying one is tried again.
    pub newton_fresh_steps: u32,
    /// The forces on S at the two accepted steps before this one, most recent first, each with the
    /// length of the step that followed it, s (the forces empty where there is none yet): the
    /// condensed Newton starts from the quadratic through these and `nonlinear_forces`, extrapolated
    /// to the step's end. Step lengths rather than times, so that the extrapolation depends on the
    /// steps alone, not on how the clock's round-off accumulated.
    pub force_history: [(f64, Vec<f64>); 2],
    /// The signed speeds the iteration matrix is built at ([`Newmark::step`]): the end speeds of the
    /// step that last moved them, kept while the speeds stay within [`REFERENCE_DRIFT`] of them; a
    /// step of a new length, and a speed held [`HELD_STEPS`] steps, move them too.
    pub reference_speeds_rad_s: [f64; 2],
    /// The accelerations at the two accepted steps before this one, most recent first, each with
    /// the length of the step that followed it (0: none yet): the estimate of the step's end
    /// acceleration that the gyroscopic terms of a speed off the reference act on. Unlike the
    /// forces they are kept through [`Newmark::initialize`] (they are an estimate, corrected in the
    /// step).
    pub acceleration_history: [(f64, Vec<f64>); 2],
    /// Accepted steps in a row at one constant speed (a step that starts and ends at the same
    /// speeds; a speed jump starts the count anew): after [`HELD_STEPS`] of them the reference is
    /// the held speed.
    pub steps_at_constant_speed: u32,
}

impl Clone for State {
    fn clone(&self) -> State {
        let mut copy = State {
            time_s: 0.0,
            q: Vec::new(),
            v: Vec::new(),
            a: Vec::new(),
            rotors: self.rotors,
            rub_approach_speeds_m_s: Vec::new(),
            nonlinear_forces: Vec::new(),
            newton_jacobian: Vec::new(),
            newton_fresh_steps: 0,
            force_history: Default::default(),
            reference_speeds_rad_s: [0.0; 2],
            acceleration_history: Default::default(),
            steps_at_constant_speed: 0,
        };
        copy.clone_from(self);
        copy
    }

    /// Field by field into the vectors already there: a state kept beside a run (the one before a
    /// step) is copied at every step without allocating.
    fn clone_from(&mut self, source: &State) {
        let State {
            time_s,
            q,
            v,
            a,
            rotors,
            rub_approach_speeds_m_s,
            nonlinear_forces,
            newton_jacobian,
            newton_fresh_steps,
            force_history,
            reference_speeds_rad_s,
            acceleration_history,
            steps_at_constant_speed,
        } = source;
        self.time_s = *time_s;
        self.q.clone_from(q);
        self.v.clone_from(v);
        self.a.clone_from(a);
        self.rotors = *rotors;
        self.rub_approach_speeds_m_s.clone_from(rub_approach_speeds_m_s);
        self.nonlinear_forces.clone_from(nonlinear_forces);
        self.newton_jacobian.clone_from(newton_jacobian);
        self.newton_fresh_steps = *newton_fresh_steps;
        self.reference_speeds_rad_s = *reference_speeds_rad_s;
        self.steps_at_constant_speed = *steps_at_constant_speed;
        let histories = [
            (&mut self.force_history, force_history),
            (&mut self.acceleration_history, acceleration_history),
        ];
        for (mine, theirs) in histories {
            for ((length, values), (source_length, source_values)) in mine.iter_mut().zip(theirs) {
                *length = *source_length;
                values.clone_from(source_values);
            }
        }
    }
}

/// How a step converged.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    pub iterations: usize,
    /// ‖Δa‖ / (1 + ‖a_n‖) at the last iteration.
    pub increment: f64,
    /// ‖R‖ at the last iterate, N (generalised).
    pub residual: f64,
    /// Whether the step refactored the iteration matrix.
    pub refactored: bool,
}

/// Why a step failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    NotConverged {
        time_s: f64,
        iterations: usize,
        increment: f64,
    },
    NonFinite {
        time_s: f64,
    },
    InvalidStep {
        time_s: f64,
        reason: String,
    },
    SingularMatrix {
        time_s: f64,
    },
    /// A rub node or a disk moved farther than the small deflections of the beam model.
    BeyondSmallDeflections {
        time_s: f64,
        displacement_m: f64,
        limit_m: f64,
    },
    /// The rub penetrated deeper than its contact law holds: the response has left the model.
    BeyondContactLaw {
        time_s: f64,
        penetration_m: f64,
        limit_m: f64,
    },
    /// A squeeze-film damper's journal reached its housing (ε ≥ 1), where the film model ends.
    DamperOnHousing {
        time_s: f64,
        eccentricity_ratio: f64,
    },
}

impl StepError {
    /// Whether a shorter step may succeed where this one failed (a numerical failure, not a bad
    /// request).
    pub fn is_numerical(&self) -> bool {
        !matches!(self, StepError::InvalidStep { .. })
    }
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::NotConverged { time_s, iterations, increment } => write!(
                f,
                "Newton did not converge in {iterations} iterations at t = {time_s} s (last relative \
                 increment {increment:.3e})"
            ),
            StepError::NonFinite { time_s } => {
                write!(f, "the response became non-finite at t = {time_s} s (diverged)")
            }
            StepError::InvalidStep { time_s, reason } => {
                write!(f, "invalid step at t = {time_s} s: {reason}")
            }
            StepError::SingularMatrix { time_s } => {
                write!(f, "the iteration matrix is singular at t = {time_s} s")
            }
            StepError::BeyondSmallDeflections { time_s, displacement_m, limit_m } => write!(
                f,
                "at t = {time_s} s a rub node or a disk moved {displacement_m:.3e} m off the axis, beyond the \
                 {limit_m:.3e} m (a tenth of the shortest rotor) the small-deflection beam model holds to: the \
                 response has left the model"
            ),
            StepError::DamperOnHousing { time_s, eccentricity_ratio } => write!(
                f,
                "at t = {time_s} s a squeeze-film damper's journal reached {eccentricity_ratio:.3} of its \
                 clearance: it runs on its housing (the bearing's stop), where the film model does not hold"
            ),
            StepError::BeyondContactLaw { time_s, penetration_m, limit_m } => write!(
                f,
                "at t = {time_s} s the rub penetration reached {penetration_m:.3e} m, deeper than the \
                 {limit_m:.3e} m up to which the contact law holds (rub.penetration_limit_m): the response \
                 has left the model"
            ),
        }
    }
}

impl std::error::Error for StepError {}

/// Why an integrator could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum SetupError {
    /// The Craig–Bampton reduction failed.
    Reduction(ReductionError),
    /// The modes the modal damping ratios damp could not be computed.
    ModalDamping(ModalError),
}

impl fmt::Display for SetupError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SetupError::Reduction(e) => e.fmt(f),
            SetupError::ModalDamping(e) => {
                write!(f, "time integration: modal damping ratios (damping.modal): {e}")
            }
        }
    }
}

impl std::error::Error for SetupError {}

/// The largest lateral displacement of a rub node or disk, as a share of the shortest rotor's length,
/// that the small-deflection beam model is taken to hold to.
const SMALL_DEFLECTION: f64 = 0.1;

/// The length of the shortest rotor of `model`, m.
fn shortest_rotor_m(model: &Model) -> f64 {
    model
        .rotors
        .iter()
        .map(|r| model.nodes[r.nodes[r.nodes.len() - 1]].z_m - model.nodes[r.nodes[0]].z_m)
        .fold(f64::INFINITY, f64::min)
}

/// The factorised iteration matrix and Z = J⁻¹E for one (Δt, speeds).
struct Factorization {
    /// Tells factorisations apart (the Newton matrix built on this one's Z_S remembers it).
    generation: u64,
    dt: f64,
    speeds: [f64; 2],
    lu: BandLowRankLu,
    /// Z = J⁻¹E (n × |S|).
    z: Influence,
    /// Z_S = Eᵀ Z.
    z_s: DMatrix<f64>,
    /// C + Ω_L G_L + Ω_H G_H at `speeds` (for the mass-only factorisation of the consistent
    /// accelerations, C: its `speeds` are zero, and the gyroscopic terms come in as the offset).
    damping_total: BandMatrix,
    /// ‖J⁻¹ g_j‖ for each nonzero column g_j of G_r (in the order of `Newmark::gyroscopic_columns`),
    /// computed by the first step off the reference speeds ([`gyroscopic_column_norms`]).
    gyroscopic_column_norms: Option<[Vec<f64>; 2]>,
    /// The condensed Newton matrix I − D Z_S on this factorisation's Z_S.
    newton: NewtonMatrix,
}

/// The integrator of one model (it keeps its own band copies of the matrices, so it does not borrow
/// the model).
pub struct Newmark {
    /// Positions in S of the rub nodes' and disks' x and y, and the largest displacement the
    /// small-deflection beam model holds to there, m.
    lateral_slots: Vec<usize>,
    deflection_limit_m: f64,
    /// Number of coordinates: the free DOFs, or the reduced coordinates.
    dofs: usize,
    /// What the state vectors hold.
    coordinates: Coordinates,
    settings: NewmarkSettings,
    mass: BandMatrix,
    stiffness: BandMatrix,
    damping: BandMatrix,
    /// F of the modal damping C_m = F Fᵀ, in the integration's coordinates (`None` without).
    modal_damping: Option<LowRank>,
    gyroscopic: [BandMatrix; 2],
    /// The columns of G_L and G_H that hold a nonzero entry.
    gyroscopic_columns: [Vec<usize>; 2],
    /// G_L + G_H and the rotor (0, 1; 2 for none) of each coordinate, when no coordinate is in
    /// both (always on the full model: each rotor's gyroscopic terms couple its own DOFs).
    gyroscopic_sum: Option<(BandMatrix, Vec<u8>)>,
    forces: NonlinearForces,
    factorization: Option<Factorization>,
    /// M factorised, for consistent accelerations ([`Newmark::initialize`], [`Newmark::change_speeds`]).
    mass_factorization: Option<Factorization>,
    /// Forces at the last accepted state.
    evaluation: ForceEvaluation,
    scratch: Scratch,
    /// Always take the general (full-residual) Newton path; for tests of the condensed one.
    reference_path: bool,
    /// Factorisations built so far (the next one's generation).
    generations: u64,
}

/// Work vectors reused from step to step.
struct Scratch {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    q_pred: Vec<f64>,
    v_pred: Vec<f64>,
    residual: Vec<f64>,
    q_s: Vec<f64>,
    v_s: Vec<f64>,
    a_s: Vec<f64>,
    evaluation: ForceEvaluation,
    damping_now: BandMatrix,
    /// Nonlinear forces being iterated on by the condensed path.
    force: Vec<f64>,
    /// D = ∂F/∂a + c_v ∂F/∂q̇ + c_q ∂F/∂q (|S| × |S|, row-major).
    jacobian: Vec<f64>,
    /// g(f) = f − F, then the Newton step.
    newton_step: Vec<f64>,
    /// The condensed Newton's last step.
    last_step: Vec<f64>,
    /// Each rub section's slip at the condensed Newton's last iterate, in contact.
    last_slips: Vec<Option<f64>>,
    /// For each DOF of S, the DOFs its force depends on (D's sparsity pattern).
    pattern: Vec<Vec<usize>>,
    /// Off the reference speeds: the estimated end acceleration e, the rate the offset's gyroscopic
    /// terms act on (ṽ + c_v e, then a − e), and the correction of a ([`Newmark::solve_condensed`]).
    estimate: Vec<f64>,
    gyroscopic_rate: Vec<f64>,
    gyroscopic_correction: Vec<f64>,
    /// The forces before a jump of the speeds ([`Newmark::change_speeds`]).
    forces_before: Vec<f64>,
}

impl Newmark {
    /// The integrator of `model`, on the full model or its reduction as `settings.reduction` says.
    pub fn new(model: &Model, settings: NewmarkSettings) -> Result<Newmark, SetupError> {
        let mut forces = NonlinearForces::new(model);
        let modal_damping = ModalDamping::of(model).map_err(SetupError::ModalDamping)?;
        let mut modal_damping = modal_damping.map(|m| m.factor().clone());
        let full =
            [&model.mass, &model.stiffness, &model.damping, &model.gyroscopic_lpr, &model.gyroscopic_hpr];
        let (coordinates, reduced) = match settings.reduction {
            Reduction::Full => (Coordinates::Physical, None),
            Reduction::CraigBampton { cutoff_hz } => {
                let mut physical = CraigBampton::physical_dofs(model);
                physical.extend_from_slice(forces.dofs());
                physical.sort_unstable();
                physical.dedup();
                let cb = CraigBampton::new(model, &physical, cutoff_hz).map_err(SetupError::Reduction)?;
                let projected = full.map(|m| SparseMatrix::from_dense(&cb.project(m)));
                modal_damping = modal_damping.map(|f| f.project(cb.basis()));
                forces.renumber(|dof| cb.coordinate(dof).expect("the forces act on physical coordinates"));
                (Coordinates::Reduced(cb), Some(projected))
            }
        };
        let matrices = match &reduced {
            Some(projected) => projected.each_ref(),
            None => full,
        };
        // One band for all five (they are summed into J), from their nonzeros: O(nnz) time and
        // O(n b) memory on the full model.
        let (lower, upper) = matrices
            .iter()
            .map(|m| m.bandwidths())
            .fold((0, 0), |(lower, upper), (l, u)| (lower.max(l), upper.max(u)));
        let band = |m| BandMatrix::from_sparse(m, lower, upper);
        let [mass, stiffness, damping, gyroscopic_lpr, gyroscopic_hpr] = matrices.map(band);
        let gyroscopic_columns = [matrices[3], matrices[4]].map(|g| {
            let mut columns: Vec<usize> = g.iter().filter(|(_, _, v)| *v != 0.0).map(|(_, j, _)| j).collect();
            columns.sort_unstable();
            columns.dedup();
            columns
        });
        let mut owner = vec![2u8; mass.size()];
        let mut disjoint = true;
        for (rotor, columns) in gyroscopic_columns.iter().enumerate() {
            for &j in columns {
                disjoint &= owner[j] == 2;
                owner[j] = rotor as u8;
            }
        }
        let gyroscopic_sum = disjoint.then(|| {
            let mut sum = gyroscopic_lpr.clone();
            sum.add_scaled(1.0, &gyroscopic_hpr);
            (sum, owner)
        });
        let n = mass.size();
        let s = forces.dofs().len();
        let lateral_slots = forces.lateral_slots();
        Ok(Newmark {
            dofs: n,
            coordinates,
            settings,
            mass,
            stiffness,
            gyroscopic: [gyroscopic_lpr, gyroscopic_hpr],
            evaluation: forces.new_evaluation(),
            scratch: Scratch {
                q: vec![0.0; n],
                v: vec![0.0; n],
                a: vec![0.0; n],
                q_pred: vec![0.0; n],
                v_pred: vec![0.0; n],
                residual: vec![0.0; n],
                q_s: vec![0.0; s],
                v_s: vec![0.0; s],
                a_s: vec![0.0; s],
                evaluation: forces.new_evaluation(),
                damping_now: damping.clone(),
                force: vec![0.0; s],
                jacobian: vec![0.0; s * s],
                newton_step: vec![0.0; s],
                last_step: vec![0.0; s],
                last_slips: vec![None; forces.rub_count()],
                pattern: forces.pattern(),
                estimate: vec![0.0; n],
                gyroscopic_rate: vec![0.0; n],
                gyroscopic_correction: vec![0.0; n],
                forces_before: vec![0.0; s],
            },
            damping,
            modal_damping,
            forces,
            factorization: None,
            mass_factorization: None,
            reference_path: false,
            generations: 0,
            lateral_slots,
            gyroscopic_columns,
            gyroscopic_sum,
            deflection_limit_m: SMALL_DEFLECTION * shortest_rotor_m(model),
        })
    }

    /// What the state vectors q, q̇, q̈ hold: [`Coordinates::value`] reads a free DOF from them.
    pub fn coordinates(&self) -> &Coordinates {
        &self.coordinates
    }

    /// Length of the state vectors (the free DOFs, or the reduced coordinates).
    pub fn coordinate_count(&self) -> usize {
        self.dofs
    }

    /// Whether `state` fits this integrator, for states that come from outside (a restored FMU
    /// state): the sizes of all its vectors, and positive step lengths in its force history; the
    /// reason if not. Sizes cannot tell every two models apart (a reduction that keeps every mode
    /// has as many coordinates as the full model): a state must come from an integrator of the same
    /// model and settings, as the FMU ensures by restoring the parameters with it.
    pub fn check_state(&self, state: &State) -> Result<(), String> {
        let (n, s) = (self.dofs, self.forces.dofs().len());
        let fits = [state.q.len(), state.v.len(), state.a.len()].iter().all(|&len| len == n)
            && state.nonlinear_forces.len() == s
            && state.rub_approach_speeds_m_s.len() == self.forces.rub_count()
            && (state.newton_jacobian.is_empty() || state.newton_jacobian.len() == s * s)
            && state.newton_fresh_steps <= FRESH_STEPS_AFTER_A_MISS
            && state
                .force_history
                .iter()
                .all(|(h, forces)| forces.is_empty() || (forces.len() == s && h.is_finite() && *h > 0.0))
            && state.acceleration_history.iter().all(|(h, a)| a.len() == n && h.is_finite() && *h >= 0.0)
            && state.reference_speeds_rad_s.iter().all(|w| w.is_finite());
        if fits {
            Ok(())
        } else {
            Err(format!(
                "the state does not fit this model ({n} coordinates, {s} nonlinear DOFs): it belongs to another \
                 model or integration"
            ))
        }
    }

    /// Makes every step take the general Newton path on the full residual instead of the condensed
    /// one (the reference the condensed path is tested against; slower).
    pub fn use_reference_path(&mut self, on: bool) {
        self.reference_path = on;
    }

    /// Factorisations of iteration matrices (and of M, for consistent accelerations) so far.
    pub fn factorizations(&self) -> u64 {
        self.generations
    }

    pub fn settings(&self) -> &NewmarkSettings {
        &self.settings
    }

    /// The coordinates the nonlinear forces act on.
    pub fn nonlinear_dofs(&self) -> &[usize] {
        self.forces.dofs()
    }

    /// Forces (unbalance, rub) at the last accepted state.
    pub fn forces(&self) -> &ForceEvaluation {
        &self.evaluation
    }

    /// Whether the displacements of S and the rub forces last evaluated (in the scratch) lie where the
    /// model holds: the rub penetration within its contact law's limit, the lateral displacements of
    /// the rub nodes and disks within the small deflections of the beam model.
    fn check_validity(&self, time_s: f64) -> Result<(), StepError> {
        let sc = &self.scratch;
        if let Some((penetration_m, limit_m)) = self.forces.beyond_contact_law(&sc.evaluation.rubs) {
            return Err(StepError::BeyondContactLaw { time_s, penetration_m, limit_m });
        }
        if let Some(&eccentricity_ratio) = sc.evaluation.dampers.iter().find(|e| **e >= 1.0 || e.is_nan()) {
            return Err(StepError::DamperOnHousing { time_s, eccentricity_ratio });
        }
        for &slot in &self.lateral_slots {
            let displacement_m = sc.q_s[slot];
            if displacement_m.abs() > self.deflection_limit_m {
                return Err(StepError::BeyondSmallDeflections {
                    time_s,
                    displacement_m,
                    limit_m: self.deflection_limit_m,
                });
            }
        }
        Ok(())
    }

    /// The forces and Jacobians at `state`, into the scratch (its q_s, v_s, a_s and evaluation).
    fn evaluate_in_scratch(&mut self, state: &State) {
        let sc = &mut self.scratch;
        gather(self.forces.dofs(), &state.q, &mut sc.q_s);
        gather(self.forces.dofs(), &state.v, &mut sc.v_s);
        gather(self.forces.dofs(), &state.a, &mut sc.a_s);
        self.forces.evaluate(
            &state.rotors,
            &sc.q_s,
            &sc.v_s,
            &sc.a_s,
            &state.rub_approach_speeds_m_s,
            &mut sc.evaluation,
        );
    }

    /// Evaluates the forces at `state` and checks that it lies where the model holds (the rule every
    /// step obeys); if it does, [`Self::forces`] reports them from then on. For a state taken from
    /// outside (a restored one), whose forces this integrator has not seen. The state is unchanged.
    pub fn evaluate_at(&mut self, state: &State) -> Result<(), StepError> {
        self.evaluate_in_scratch(state);
        self.check_validity(state.time_s)?;
        std::mem::swap(&mut self.evaluation, &mut self.scratch.evaluation);
        Ok(())
    }

    /// A state at rest (q = q̇ = 0) at time `time_s`, with the rotors at the given signed speeds and
    /// angles zero, and the consistent acceleration M a = F − C_t q̇ − K q.
    pub fn state_at_rest(&mut self, time_s: f64, speeds_rad_s: [f64; 2]) -> Result<State, StepError> {
        let n = self.dofs;
        let mut state = State {
            time_s,
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            rotors: RotorMotion {
                angle_rad: [0.0; 2],
                speed_rad_s: speeds_rad_s,
                acceleration_rad_s2: [0.0; 2],
            },
            rub_approach_speeds_m_s: vec![None; self.forces.rub_count()],
            nonlinear_forces: vec![0.0; self.forces.dofs().len()],
            newton_jacobian: Vec::new(),
            newton_fresh_steps: 0,
            force_history: [(0.0, Vec::new()), (0.0, Vec::new())],
            reference_speeds_rad_s: speeds_rad_s,
            acceleration_history: [(0.0, vec![0.0; n]), (0.0, vec![0.0; n])],
            steps_at_constant_speed: 0,
        };
        self.initialize(&mut state)?;
        Ok(state)
    }

    /// Recomputes the acceleration of `state` from its displacements and rates (M a = F − C_t q̇ − K q)
    /// and the forces reported by [`Self::forces`].
    pub fn initialize(&mut self, state: &mut State) -> Result<(), StepError> {
        self.make_consistent(state, false)
    }

    /// The rotor speeds jump to `speeds_rad_s` at the state's time, q and q̇ kept: the acceleration is
    /// made consistent with them as by [`Self::initialize`], the rotors' angular accelerations zero.
    /// The motion is continuous, so the histories the next step's Newton starts from (its forces,
    /// its matrix) are kept: they are estimates, which the step corrects. The acceleration history
    /// and the force history take the jumps of the acceleration and the forces too, so that their
    /// extrapolations keep only the smooth trend. On error the state is unchanged.
    pub fn change_speeds(&mut self, state: &mut State, speeds_rad_s: [f64; 2]) -> Result<(), StepError> {
        let before = state.rotors;
        state.rotors.speed_rad_s = speeds_rad_s;
        state.rotors.acceleration_rad_s2 = [0.0; 2];
        let held_before = std::mem::take(&mut state.steps_at_constant_speed);
        self.scratch.estimate.copy_from_slice(&state.a);
        self.scratch.forces_before.copy_from_slice(&state.nonlinear_forces);
        if let Err(e) = self.make_consistent(state, true) {
            state.rotors = before;
            state.steps_at_constant_speed = held_before;
            return Err(e);
        }
        // Both histories take the jump, so that their extrapolations keep only the smooth trend.
        let jumps = [
            (&mut state.acceleration_history, &state.a, &self.scratch.estimate),
            (&mut state.force_history, &state.nonlinear_forces, &self.scratch.forces_before),
        ];
        for (history, new, old) in jumps {
            for (_, values) in
                history.iter_mut().filter(|(length, values)| *length > 0.0 && values.len() == new.len())
            {
                for ((h, new), old) in values.iter_mut().zip(new).zip(old) {
                    *h += new - old;
                }
            }
        }
        Ok(())
    }

    /// M a = F − C_t q̇ − K q at `state`, into its acceleration and forces; `continuing` keeps the
    /// force history and the carried Newton matrix, which a fresh start clears.
    fn make_consistent(&mut self, state: &mut State, continuing: bool) -> Result<(), StepError> {
        let sc = &mut self.scratch;
        sc.q_pred.copy_from_slice(&state.q);
        sc.v_pred.copy_from_slice(&state.v);
        sc.a.copy_from_slice(&state.a);
        // With q and q̇ given, the Newton matrix is M alone.
        let mut factorization = match self.mass_factorization.take() {
            Some(f) => f,
            None => {
                let mut lu = BandLowRankLu::factor(self.mass.clone(), None)
                    .map_err(|_| StepError::SingularMatrix { time_s: state.time_s })?;
                let z = Influence::new(&mut lu, self.forces.dofs());
                self.generations += 1;
                Factorization {
                    generation: self.generations,
                    dt: 0.0,
                    speeds: [0.0; 2],
                    z_s: z.on(self.forces.dofs()),
                    z,
                    lu,
                    damping_total: self.damping.clone(),
                    gyroscopic_column_norms: None,
                    newton: NewtonMatrix::new(self.forces.dofs().len()),
                }
            }
        };
        self.scratch.force.copy_from_slice(&state.nonlinear_forces);
        // Its Newton matrix (D = ∂F/∂a alone) is of no use to the steps: formed here, not carried.
        // The gyroscopic terms are the offset from its zero speeds, exact at once (q̇ is given).
        let result = self.solve_condensed(
            &mut factorization,
            &state.rotors,
            &state.rub_approach_speeds_m_s,
            (0.0, 0.0, state.rotors.speed_rad_s),
            Carry::FreshFor(1),
            state.time_s,
        );
        self.mass_factorization = Some(factorization);
        result?;
        if !continuing {
            state.newton_jacobian.clear();
            state.newton_fresh_steps = 0;
            // The forces before do not belong to this (possibly discontinuous) start.
            for (length, forces) in &mut state.force_history {
                *length = 0.0;
                forces.clear();
            }
        }
        state.a.copy_from_slice(&self.scratch.a);
        let evaluated = !self.forces.dofs().is_empty();
        self.accept(state, evaluated);
        Ok(())
    }

    /// Advances `state` by `dt` while the rotor speeds go linearly to `end_speeds_rad_s` (signed, LPR
    /// then HPR). On error the state is unchanged.
    pub fn step(
        &mut self,
        state: &mut State,
        dt: f64,
        end_speeds_rad_s: [f64; 2],
    ) -> Result<StepReport, StepError> {
        let time_s = state.time_s + dt;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(StepError::InvalidStep {
                time_s: state.time_s,
                reason: format!("Δt must be positive, got {dt}"),
            });
        }
        if end_speeds_rad_s.iter().any(|s| !s.is_finite()) {
            return Err(StepError::InvalidStep {
                time_s: state.time_s,
                reason: format!("the speeds must be finite, got {end_speeds_rad_s:?}"),
            });
        }
        self.check_state(state).map_err(|reason| StepError::InvalidStep { time_s: state.time_s, reason })?;
        let start = state.rotors.speed_rad_s;
        let rotors = RotorMotion {
            angle_rad: [0, 1]
                .map(|r| state.rotors.angle_rad[r] + 0.5 * dt * (start[r] + end_speeds_rad_s[r])),
            speed_rad_s: end_speeds_rad_s,
            acceleration_rad_s2: [0, 1].map(|r| (end_speeds_rad_s[r] - start[r]) / dt),
        };

        // The reference follows the speeds where a factorisation is due anyway (a step length other
        // than the last step's) and where they have been held (the step's own speeds, kept), else
        // when they drift. All of it is read off the state, so a restored state replays.
        let new_length = state.acceleration_history[0].0 != dt;
        let held = start == end_speeds_rad_s && state.steps_at_constant_speed >= HELD_STEPS;
        let reference = if new_length || held {
            end_speeds_rad_s
        } else {
            moved_reference(state.reference_speeds_rad_s, end_speeds_rad_s)
        };
        let refactored = self.ensure_factorization(dt, reference, time_s)?;
        let (beta, gamma) = (self.settings.beta, self.settings.gamma);
        let sc = &mut self.scratch;
        let (c_qa, c_va) = ((0.5 - beta) * dt * dt, (1.0 - gamma) * dt);
        let predictors = sc.q_pred.iter_mut().zip(sc.v_pred.iter_mut());
        for ((qp, vp), ((q, v), a)) in predictors.zip(state.q.iter().zip(&state.v).zip(&state.a)) {
            *qp = q + dt * v + c_qa * a;
            *vp = v + c_va * a;
        }
        sc.a.copy_from_slice(&state.a);
        let mut factorization = self.factorization.take().expect("ensured");
        let (c_q, c_v, approach) = (beta * dt * dt, gamma * dt, &state.rub_approach_speeds_m_s);
        let condensed = !self.reference_path;
        let result = if condensed {
            // Everything the condensed Newton starts from is in the state (a restored state replays).
            extrapolate_forces(state, dt, &mut self.scratch.force);
            let offset = [0, 1].map(|r| end_speeds_rad_s[r] - factorization.speeds[r]);
            if offset != [0.0; 2] {
                extrapolate_acceleration(state, dt, &mut self.scratch.estimate);
            }
            let carry = if state.newton_jacobian.is_empty() {
                Carry::FreshFor(state.newton_fresh_steps)
            } else {
                Carry::Matrix(&state.newton_jacobian)
            };
            self.solve_condensed(&mut factorization, &rotors, approach, (c_q, c_v, offset), carry, time_s)
                .map(|(report, next)| (report, Some(next)))
        } else {
            self.solve_acceleration(&mut factorization, &rotors, approach, c_q, c_v, time_s)
                .map(|report| (report, None))
        };
        self.factorization = Some(factorization);
        let (mut report, next_carry) = result?;
        report.refactored = refactored;
        // The last iterate's displacements and forces are within the tolerance of the step's.
        self.check_validity(time_s)?;

        // The forces of the state left behind join the history.
        state.force_history.swap(0, 1);
        let (length, forces) = &mut state.force_history[0];
        *length = dt;
        forces.clone_from(&state.nonlinear_forces);
        state.time_s = time_s;
        state.rotors = rotors;
        state.reference_speeds_rad_s = reference;
        state.steps_at_constant_speed =
            if start == end_speeds_rad_s { state.steps_at_constant_speed.saturating_add(1) } else { 0 };
        // The new vectors change places with the old (the scratch is rewritten before it is read),
        // the old acceleration with the oldest of the history.
        std::mem::swap(&mut state.q, &mut self.scratch.q);
        std::mem::swap(&mut state.v, &mut self.scratch.v);
        std::mem::swap(&mut state.a, &mut self.scratch.a);
        state.acceleration_history.swap(0, 1);
        let (length, acceleration) = &mut state.acceleration_history[0];
        *length = dt;
        std::mem::swap(acceleration, &mut self.scratch.a);
        match next_carry {
            Some(NextCarry::Matrix { new: true }) => {
                let factorization = self.factorization.as_ref().expect("the step's");
                state.newton_jacobian.clone_from(&factorization.newton.from);
                state.newton_fresh_steps = 0;
            }
            // The state carries it already.
            Some(NextCarry::Matrix { new: false }) | None => {}
            Some(NextCarry::FreshFor(steps)) => {
                state.newton_jacobian.clear();
                state.newton_fresh_steps = steps;
            }
        }
        self.accept(state, condensed && !self.forces.dofs().is_empty());
        Ok(report)
    }

    /// Evaluates the forces at an accepted state and updates the contact memory.
    ///
    /// After the condensed Newton the forces need not be evaluated again: the last iteration's
    /// evaluation is within the tolerance of the accepted state, and the converged forces f (the ones
    /// the next step starts from) are kept exactly.
    fn accept(&mut self, state: &mut State, condensed: bool) {
        if condensed {
            std::mem::swap(&mut self.evaluation, &mut self.scratch.evaluation);
            state.nonlinear_forces.copy_from_slice(&self.scratch.force);
        } else {
            self.evaluate_in_scratch(state);
            std::mem::swap(&mut self.evaluation, &mut self.scratch.evaluation);
            state.nonlinear_forces.clone_from(&self.evaluation.force);
        }
        for (approach, rub) in state.rub_approach_speeds_m_s.iter_mut().zip(&self.evaluation.rubs) {
            *approach = rub.in_contact.then(|| approach.unwrap_or(rub.radial_speed_m_s));
        }
    }

    /// Makes sure the factorisation fits Δt and the reference speeds; returns whether it was
    /// refactored. Which J a step uses depends only on its Δt and the state's reference speeds, never
    /// on the integrator's history: a saved and restored state replays bit for bit.
    fn ensure_factorization(&mut self, dt: f64, speeds: [f64; 2], time_s: f64) -> Result<bool, StepError> {
        if let Some(f) = &self.factorization
            && f.dt == dt
            && f.speeds == speeds
        {
            return Ok(false);
        }
        let (beta, gamma) = (self.settings.beta, self.settings.gamma);
        let mut j = self.mass.clone();
        j.add_scaled(beta * dt * dt, &self.stiffness);
        j.add_scaled(gamma * dt, &self.damping);
        j.add_scaled(gamma * dt * speeds[0], &self.gyroscopic[0]);
        j.add_scaled(gamma * dt * speeds[1], &self.gyroscopic[1]);
        let modal_damping = self.modal_damping.as_ref().map(|f| f.weighted(gamma * dt));
        let mut lu =
            BandLowRankLu::factor(j, modal_damping).map_err(|_| StepError::SingularMatrix { time_s })?;
        let z = Influence::new(&mut lu, self.forces.dofs());
        let mut damping_total = self.damping.clone();
        add_gyroscopic(&mut damping_total, &self.gyroscopic, speeds);
        self.generations += 1;
        self.factorization = Some(Factorization {
            generation: self.generations,
            dt,
            speeds,
            z_s: z.on(self.forces.dofs()),
            z,
            lu,
            damping_total,
            gyroscopic_column_norms: None,
            newton: NewtonMatrix::new(self.forces.dofs().len()),
        });
        Ok(true)
    }

    /// The condensed Newton iteration: the linear part is solved once, then Newton runs on the
    /// nonlinear forces f of S, starting from `scratch.force`, with the Newton matrix `carry` says
    /// (see [`Carry`]). Predictors in `scratch.q_pred`, `scratch.v_pred`; q = q̃ + c_q a and
    /// q̇ = ṽ + c_v a. The result is left in `scratch`, the matrix to carry into the next step in
    /// `factorization.newton`.
    ///
    /// J is built at the reference speeds Ω_ref; `offset` is δ = Ω − Ω_ref of each rotor. Off the
    /// reference the step's equation J(Ω) a = r + E f is J a = r − Σ δ_r G_r q̇ + E f with J at Ω_ref
    /// and q̇ = ṽ + c_v a: it is solved with q̇ from an estimate e of a (`scratch.estimate`, the
    /// extrapolated acceleration), and then corrected, a ← a − J⁻¹ c_v Σ δ_r G_r (a − e), e ← a, Newton
    /// resuming from its forces, until the correction is within the Newton tolerance. Its size is at
    /// most c_v Σ_r |δ_r| Σ_j |a_j − e_j| ‖J⁻¹ g_j‖ over the columns g_j of G_r: where that bound is
    /// within the tolerance, the correction is not computed at all. With c_v = 0 (the consistent
    /// acceleration, q̇ given) the offset's terms are exact and there is no correction.
    fn solve_condensed(
        &mut self,
        factorization: &mut Factorization,
        rotors: &RotorMotion,
        approach_speeds: &[Option<f64>],
        (c_q, c_v, offset): (f64, f64, [f64; 2]),
        carry: Carry,
        time_s: f64,
    ) -> Result<(StepReport, NextCarry), StepError> {
        let singular = |_| StepError::SingularMatrix { time_s };
        let sc = &mut self.scratch;
        let dofs = self.forces.dofs();
        let s = dofs.len();
        // a_lin = −J⁻¹ (C_t ṽ + K q̃), kept in `residual`.
        let damping = &factorization.damping_total;
        sc.residual.fill(0.0);
        let linear = [(damping, sc.v_pred.as_slice()), (&self.stiffness, sc.q_pred.as_slice())];
        let off_reference = offset != [0.0; 2];
        // q̇ = ṽ + c_v e; with c_v = 0 (q̇ given) the estimate is not read at all.
        let estimated = c_v != 0.0;
        match (&self.gyroscopic_sum, off_reference) {
            (_, false) => subtract_products(&mut sc.residual, linear),
            // Σ_r δ_r G_r q̇ = G (w ⊙ q̇), w the offset of each coordinate's rotor: in the same pass.
            (Some((sum, owner)), true) => {
                let rates = sc.gyroscopic_rate.iter_mut().zip(&sc.v_pred).zip(&sc.estimate).zip(owner);
                for (((rate, v), a), &rotor) in rates {
                    let q_dot = if estimated { v + c_v * a } else { *v };
                    *rate = offset.get(usize::from(rotor)).map_or(0.0, |delta| delta * q_dot);
                }
                let [c, k] = linear;
                subtract_products(&mut sc.residual, [c, k, (sum, sc.gyroscopic_rate.as_slice())]);
            }
            (None, true) => {
                subtract_products(&mut sc.residual, linear);
                for ((rate, v), a) in sc.gyroscopic_rate.iter_mut().zip(&sc.v_pred).zip(&sc.estimate) {
                    *rate = if estimated { v + c_v * a } else { *v };
                }
                for (g, &delta) in self.gyroscopic.iter().zip(&offset).filter(|(_, d)| **d != 0.0) {
                    g.mul_add(-delta, &sc.gyroscopic_rate, &mut sc.residual);
                }
            }
        }
        if let Some(modal) = &self.modal_damping {
            modal.mul_add(-1.0, &sc.v_pred, &mut sc.residual);
        }
        factorization.lu.solve_in_place(&mut sc.residual);
        // a_lin stays in `residual`.
        // ‖Δa‖² = Δfᵀ ZᵀZ Δf: the convergence measure costs O(|S|²) an iteration, and a on all DOFs
        // is formed once, at the end. `sc.a` still holds the step's starting acceleration.
        let scale = 1.0 + norm(&sc.a);
        let z_s = factorization.z.rows_on(); // Z_S row-major: (k, j) at k s + j
        let generation = factorization.generation;
        let carried = match carry {
            Carry::Matrix(d) => {
                factorization.newton.carry(d, &sc.pattern, z_s, generation).map_err(singular)?;
                true
            }
            Carry::FreshFor(_) => false,
        };
        let mut report = StepReport::default();
        // The iterations of a pass (one, or more off the reference speeds) continue the count.
        let mut first = 1;
        // The iterations of the first pass decide what the next step carries.
        let mut first_pass_iterations = 0;
        loop {
            // Each rub section's slip at the last iterate, in contact: watched afresh in each pass
            // (a correction moves a_lin).
            sc.last_slips.iter_mut().for_each(|slip| *slip = None);
            if first > self.settings.max_iterations {
                return Err(StepError::NotConverged {
                    time_s,
                    iterations: report.iterations,
                    increment: report.increment,
                });
            }
            for iteration in first..=self.settings.max_iterations {
                report.iterations = iteration;
                if s == 0 {
                    break;
                }
                // a on S: a_S = a_lin,S + Z_S f.
                for (k, &dof) in dofs.iter().enumerate() {
                    let a = sc.residual[dof] + dot(&z_s[k * s..(k + 1) * s], &sc.force);
                    sc.a_s[k] = a;
                    sc.q_s[k] = sc.q_pred[dof] + c_q * a;
                    sc.v_s[k] = sc.v_pred[dof] + c_v * a;
                }
                self.forces.evaluate_newton(
                    rotors,
                    &sc.q_s,
                    &sc.v_s,
                    &sc.a_s,
                    approach_speeds,
                    (c_q, c_v),
                    &mut sc.evaluation.force,
                    &mut sc.jacobian,
                    (&mut sc.evaluation.rubs, &mut sc.evaluation.dampers),
                );
                // A step that carried a rub section's slip across the friction's regularisation band is
                // taken back to where the slip crossed zero ([`slip_crossing_fraction`]), the earliest
                // crossing when several sections cross.
                let mut crossing: Option<f64> = None;
                for (index, (rub, last)) in
                    sc.evaluation.rubs.iter().zip(sc.last_slips.iter_mut()).enumerate()
                {
                    let slip = rub.in_contact.then_some(rub.slip_speed_m_s);
                    let band = self.forces.slip_regularisation_m_s(index);
                    if let (Some(before), Some(after)) = (*last, slip)
                        && let Some(fraction) = slip_crossing_fraction(before, after, band)
                    {
                        crossing = Some(crossing.map_or(fraction, |f| f.min(fraction)));
                    }
                    *last = slip;
                }
                if let Some(fraction) = crossing {
                    take_back(&mut sc.force, &sc.last_step, 1.0 - fraction);
                    sc.last_slips.iter_mut().for_each(|slip| *slip = None);
                    if iteration == self.settings.max_iterations {
                        return Err(StepError::NotConverged {
                            time_s,
                            iterations: iteration,
                            increment: report.increment,
                        });
                    }
                    continue;
                }
                // g(f) = f − F(a_S(f)).
                let mut g_norm = 0.0;
                for ((g, f), force) in sc.newton_step.iter_mut().zip(&sc.force).zip(&sc.evaluation.force) {
                    *g = f - force;
                    g_norm += *g * *g;
                }
                report.residual = g_norm.sqrt();
                if !g_norm.is_finite() {
                    return Err(StepError::NonFinite { time_s });
                }
                // ∂g/∂f = I − D Z_S, formed at the first iteration unless carried, kept for the second
                // (the chord method: it hardly moves within a step), formed anew from the third on.
                // A later pass (a gyroscopic correction) goes on with the matrix it has.
                let in_pass = iteration + 1 - first;
                if (iteration == 1 && !carried) || in_pass >= 3 {
                    factorization
                        .newton
                        .form(&sc.jacobian, &sc.pattern, z_s, generation)
                        .map_err(singular)?;
                }
                factorization.newton.solve_in_place(&mut sc.newton_step, &mut sc.a_s);
                // The step is kept (the next iteration writes g into the other buffer).
                std::mem::swap(&mut sc.newton_step, &mut sc.last_step);
                let z = &factorization.z;
                let increment = z.gram_form(&sc.last_step, &sc.last_step).max(0.0).sqrt();
                for (f, df) in sc.force.iter_mut().zip(&sc.last_step) {
                    *f -= df;
                }
                let relative = increment / scale;
                report.increment = relative;
                if !relative.is_finite() {
                    return Err(StepError::NonFinite { time_s });
                }
                if relative <= self.settings.tolerance {
                    break;
                }
                if iteration == self.settings.max_iterations {
                    return Err(StepError::NotConverged {
                        time_s,
                        iterations: iteration,
                        increment: relative,
                    });
                }
            }
            if first == 1 {
                first_pass_iterations = report.iterations;
            }
            sc.a.copy_from_slice(&sc.residual);
            factorization.z.add_product(&sc.force, &mut sc.a);
            // With c_v = 0 (q̇ given) the offset's terms were exact. (It also leaves `estimate`
            // alone, which `change_speeds` reads afterwards.)
            if !off_reference || !estimated {
                break;
            }
            // The correction J⁻¹ c_v Σ δ_r G_r (a − e), taken off a_lin and a; a is the next estimate.
            // Its size is at most c_v Σ_r |δ_r| Σ_j |a_j − e_j| ‖J⁻¹ g_j‖ over the columns g_j of G_r
            // (the triangle inequality): below the tolerance, it is left out.
            for ((rate, a), e) in sc.gyroscopic_rate.iter_mut().zip(&sc.a).zip(&sc.estimate) {
                *rate = a - e;
            }
            let column_norms = match &mut factorization.gyroscopic_column_norms {
                Some(norms) => &*norms,
                None => factorization.gyroscopic_column_norms.insert(gyroscopic_column_norms(
                    &self.gyroscopic,
                    &self.gyroscopic_columns,
                    &mut factorization.lu,
                    &mut sc.gyroscopic_correction,
                )),
            };
            let bound: f64 = (0..2)
                .map(|r| {
                    let columns = self.gyroscopic_columns[r].iter().zip(&column_norms[r]);
                    let sum: f64 = columns.map(|(&j, norm)| sc.gyroscopic_rate[j].abs() * norm).sum();
                    offset[r].abs() * sum
                })
                .sum();
            if c_v * bound <= self.settings.tolerance * scale {
                break;
            }
            sc.gyroscopic_correction.fill(0.0);
            match &self.gyroscopic_sum {
                Some((sum, owner)) => {
                    for (rate, &rotor) in sc.gyroscopic_rate.iter_mut().zip(owner) {
                        *rate *= offset.get(usize::from(rotor)).map_or(0.0, |delta| c_v * delta);
                    }
                    sum.mul_add(1.0, &sc.gyroscopic_rate, &mut sc.gyroscopic_correction);
                }
                None => {
                    for (g, &delta) in self.gyroscopic.iter().zip(&offset).filter(|(_, d)| **d != 0.0) {
                        g.mul_add(c_v * delta, &sc.gyroscopic_rate, &mut sc.gyroscopic_correction);
                    }
                }
            }
            factorization.lu.solve_in_place(&mut sc.gyroscopic_correction);
            sc.estimate.copy_from_slice(&sc.a);
            let corrected = sc.residual.iter_mut().zip(sc.a.iter_mut()).zip(&sc.gyroscopic_correction);
            for ((a_lin, a), d) in corrected {
                *a_lin -= d;
                *a -= d;
            }
            // Within the tolerance, the forces of the last iterate stand for the corrected a's.
            if norm(&sc.gyroscopic_correction) <= self.settings.tolerance * scale {
                break;
            }
            first = report.iterations + 1;
        }
        if !correct(&sc.a, (&sc.q_pred, c_q, &mut sc.q), (&sc.v_pred, c_v, &mut sc.v)) {
            return Err(StepError::NonFinite { time_s });
        }
        // What the next step starts with.
        let next = if s == 0 {
            NextCarry::FreshFor(0)
        } else if carried && first_pass_iterations <= 2 {
            if report.increment > CARRY_REFRESH_FRACTION * self.settings.tolerance {
                // Close to needing a third iteration: refresh it from the last Jacobian now.
                factorization.newton.form(&sc.jacobian, &sc.pattern, z_s, generation).map_err(singular)?;
                factorization.newton.prepare_inverse();
                NextCarry::Matrix { new: true }
            } else {
                NextCarry::Matrix { new: false }
            }
        } else if carried {
            // The carried matrix fell short (a third iteration): form it fresh for a while.
            NextCarry::FreshFor(FRESH_STEPS_AFTER_A_MISS - 1)
        } else {
            match carry {
                Carry::FreshFor(0) | Carry::Matrix(_) => {
                    factorization.newton.prepare_inverse();
                    NextCarry::Matrix { new: true }
                }
                Carry::FreshFor(n) => NextCarry::FreshFor(n - 1),
            }
        };
        Ok((report, next))
    }

    /// Newton iterations for the acceleration; the starting guess is in `scratch.a` and the predictors
    /// in `scratch.q_pred`, `scratch.v_pred`; q = q̃ + c_q a and q̇ = ṽ + c_v a.
    fn solve_acceleration(
        &mut self,
        factorization: &mut Factorization,
        rotors: &RotorMotion,
        approach_speeds: &[Option<f64>],
        c_q: f64,
        c_v: f64,
        time_s: f64,
    ) -> Result<StepReport, StepError> {
        let sc = &mut self.scratch;
        let dofs = self.forces.dofs();
        let s = dofs.len();
        // C_t at the end of the step.
        sc.damping_now.clone_from(&self.damping);
        add_gyroscopic(&mut sc.damping_now, &self.gyroscopic, rotors.speed_rad_s);

        // The starting guess is the step's starting acceleration: the scale of the convergence test.
        let scale = 1.0 + norm(&sc.a);
        let mut report = StepReport::default();
        for iteration in 1..=self.settings.max_iterations {
            for i in 0..sc.a.len() {
                sc.q[i] = sc.q_pred[i] + c_q * sc.a[i];
                sc.v[i] = sc.v_pred[i] + c_v * sc.a[i];
            }
            // R = M a + C_t q̇ + K q − E F_S
            sc.residual.fill(0.0);
            self.mass.mul_add(1.0, &sc.a, &mut sc.residual);
            sc.damping_now.mul_add(1.0, &sc.v, &mut sc.residual);
            if let Some(modal) = &self.modal_damping {
                modal.mul_add(1.0, &sc.v, &mut sc.residual);
            }
            self.stiffness.mul_add(1.0, &sc.q, &mut sc.residual);
            gather(dofs, &sc.q, &mut sc.q_s);
            gather(dofs, &sc.v, &mut sc.v_s);
            gather(dofs, &sc.a, &mut sc.a_s);
            self.forces.evaluate(rotors, &sc.q_s, &sc.v_s, &sc.a_s, approach_speeds, &mut sc.evaluation);
            for (k, &dof) in dofs.iter().enumerate() {
                sc.residual[dof] -= sc.evaluation.force[k];
            }
            report.residual = norm(&sc.residual);
            if !report.residual.is_finite() {
                return Err(StepError::NonFinite { time_s });
            }

            // y = J⁻¹ R, then the Woodbury correction for the nonlinear part.
            factorization.lu.solve_in_place(&mut sc.residual);
            let y = &mut sc.residual;
            if s > 0 {
                let e = &sc.evaluation;
                let d = &e.d_acceleration + c_v * &e.d_rate + c_q * &e.d_displacement;
                let y_s = DMatrix::from_fn(s, 1, |k, _| y[dofs[k]]);
                let system = DMatrix::identity(s, s) - &d * &factorization.z_s;
                let correction =
                    system.lu().solve(&(&d * &y_s)).ok_or(StepError::SingularMatrix { time_s })?;
                factorization.z.add_product(correction.as_slice(), y);
            }
            // Against a step across the friction's regularisation band, as in the condensed path: here
            // the step is shortened before it is taken (to where the slip crosses zero), there the
            // part beyond is taken back after.
            let mut crossing: Option<f64> = None;
            if sc.evaluation.rubs.iter().any(|r| r.in_contact) {
                // S where the step would take it (re-gathered before it is read again).
                for (k, &dof) in dofs.iter().enumerate() {
                    sc.q_s[k] -= c_q * y[dof];
                    sc.v_s[k] -= c_v * y[dof];
                }
            }
            for (index, rub) in sc.evaluation.rubs.iter().enumerate().filter(|(_, r)| r.in_contact) {
                let band = self.forces.slip_regularisation_m_s(index);
                if let Some(after) = self.forces.rub_slip(index, rotors, &sc.q_s, &sc.v_s)
                    && let Some(fraction) = slip_crossing_fraction(rub.slip_speed_m_s, after, band)
                {
                    crossing = Some(crossing.map_or(fraction, |f| f.min(fraction)));
                }
            }
            let shortened = crossing.is_some();
            if let Some(fraction) = crossing {
                y.iter_mut().for_each(|yi| *yi *= fraction);
            }
            // a ← a − Δ
            let mut increment = 0.0;
            for (ai, yi) in sc.a.iter_mut().zip(y.iter()) {
                *ai -= yi;
                increment += yi * yi;
            }
            let relative = increment.sqrt() / scale;
            report.iterations = iteration;
            report.increment = relative;
            if !relative.is_finite() {
                return Err(StepError::NonFinite { time_s });
            }
            if relative <= self.settings.tolerance && !shortened {
                if !correct(&sc.a, (&sc.q_pred, c_q, &mut sc.q), (&sc.v_pred, c_v, &mut sc.v)) {
                    return Err(StepError::NonFinite { time_s });
                }
                return Ok(report);
            }
        }
        Err(StepError::NotConverged { time_s, iterations: report.iterations, increment: report.increment })
    }
}

/// f += fraction · step: part of the last Newton step taken back.
#[cold]
fn take_back(force: &mut [f64], step: &[f64], fraction: f64) {
    for (f, d) in force.iter_mut().zip(step) {
        *f += fraction * d;
    }
}

/// The fraction of a Newton step that lands the rub's slip on zero, when the step took it from
/// `before` to `after` across the friction's regularisation band (|v_slip| ≲ v_ε = `band`), from
/// one flat side of tanh(v_slip/v_ε) to the other; `None` otherwise.
///
/// Outside the band the Jacobian does not see the friction's dependence on the slip, so such a step
/// reverses the whole friction, and the next one reverses it back: an undamped Newton iteration
/// cycles between the two sides around a root inside the band (the step's equation for the slip,
/// w + κ tanh(w/v_ε) = w̃ with κ = γΔt μ F_n / m_slip, has exactly one root), and a shorter time
/// step does not help unless κ < v_ε, i.e. Δt < v_ε m_slip / (γ μ F_n): about 1e-9 s when the rub
/// reaches rolling at μ = 2 on the default rotor (F_n = 3e5 N, m_slip = 0.29 kg). The slip is
/// nearly linear along the step, so its shortened version lands close to zero, where the Jacobian
/// sees the band and Newton converges.
fn slip_crossing_fraction(before: f64, after: f64, band: f64) -> Option<f64> {
    (before * after < 0.0 && before.abs() > band && after.abs() > band).then(|| before / (before - after))
}

/// How a step's condensed Newton gets its matrix I − D Z_S.
///
/// D Z_S is small (the contact stiffness times βΔt² against the masses) and changes little from step
/// to step, so a matrix formed at an earlier step still converges at once when the step starts close
/// to its solution, as it does from the extrapolated forces ([`extrapolate_forces`], error O(Δt³)):
/// the chord method across steps, which spares forming and factoring it. Whether it does depends on
/// how fast the contact changes against Δt, so it is decided step by step from the state: a step
/// that needed a third iteration with a carried matrix makes the next [`FRESH_STEPS_AFTER_A_MISS`]
/// steps form their own at their first iteration (Newton's method proper), then carrying is tried
/// again. Measured on the default rotor in continuous rub at 5600 rpm over 2e5 steps: at Δt = 1e-5 s
/// the matrix is carried at nearly every step (2.00 iterations a step; formed anew at 9 % of them,
/// a miss at 0.08 %); at Δt = 2e-5 s (the FMU's default) about half the steps form their own (2.02
/// iterations a step).
#[derive(Debug, Clone, Copy)]
enum Carry<'a> {
    /// The matrix formed at an earlier step from this D.
    Matrix(&'a [f64]),
    /// Form it at the first iteration; try carrying again after this step and this many more.
    FreshFor(u32),
}

/// What a step hands to the next.
#[derive(Debug, Clone, Copy)]
enum NextCarry {
    /// The matrix the step ended with ([`NewtonMatrix::from`]): `new` when it is not the one the
    /// step was given.
    Matrix {
        new: bool,
    },
    FreshFor(u32),
}

/// How far, relative to 1 + |Ω| (rad/s), a rotor's speed may drift from the reference speed its
/// iteration matrix was built at before the matrix is built at the step's own speeds: the
/// gyroscopic terms of the offset are carried in the step's equation instead
/// ([`Newmark::solve_condensed`]). A run-up refactors every 0.3 % of speed.
const REFERENCE_DRIFT: f64 = 3e-3;

/// Steps at one held speed after which the reference moves to it: a factorisation costs about as
/// much as a few steps, and each step off the reference pays its gyroscopic correction.
pub const HELD_STEPS: u32 = 100;

/// Steps that form their own Newton matrix after a carried one fell short.
const FRESH_STEPS_AFTER_A_MISS: u32 = 32;

/// A carried matrix whose step converged with a last increment above this fraction of the
/// tolerance is formed anew for the next step (from the last Jacobian, at no extra iteration): it is
/// about to fall short.
const CARRY_REFRESH_FRACTION: f64 = 0.6;

/// The condensed Newton matrix I − D Z_S: its LU factors, and its inverse while it is carried from
/// step to step (a Newton step is then one product with it, a short chain of independent sums where
/// the triangular solves are a long dependent one; forming it costs about two factorisations).
struct NewtonMatrix {
    lu: SmallLu,
    inverse: Vec<f64>,
    /// Whether `inverse` belongs to the current factors.
    inverse_ready: bool,
    /// The D and the factorisation generation (of Z_S) the factors were formed from.
    from: Vec<f64>,
    generation: Option<u64>,
}

impl NewtonMatrix {
    fn new(s: usize) -> NewtonMatrix {
        NewtonMatrix {
            lu: SmallLu::new(s),
            inverse: vec![0.0; s * s],
            inverse_ready: false,
            from: Vec::new(),
            generation: None,
        }
    }

    /// Forms and factors I − D Z_S; D sparse with the given row `pattern`, Z_S row-major.
    fn form(
        &mut self,
        d: &[f64],
        pattern: &[Vec<usize>],
        z_s: &[f64],
        generation: u64,
    ) -> Result<(), Singular> {
        let s = pattern.len();
        for (i, row) in self.lu.matrix_mut().chunks_exact_mut(s).enumerate() {
            row.fill(0.0);
            row[i] = 1.0;
            for &k in &pattern[i] {
                let d_ik = d[i * s + k];
                for (entry, z) in row.iter_mut().zip(&z_s[k * s..(k + 1) * s]) {
                    *entry -= d_ik * z;
                }
            }
        }
        self.from.clear();
        self.from.extend_from_slice(d);
        self.generation = Some(generation);
        self.inverse_ready = false;
        self.lu.factor()
    }

    /// The matrix carried in by a state (formed from `d` on the same Z_S): reused when this one was
    /// formed from exactly that, else formed again (a restored state, a new factorisation), so the
    /// iteration depends on the state alone.
    fn carry(
        &mut self,
        d: &[f64],
        pattern: &[Vec<usize>],
        z_s: &[f64],
        generation: u64,
    ) -> Result<(), Singular> {
        // Compared bit for bit: the same bits are the same matrix (and no NaN test per entry).
        let same_d =
            self.from.len() == d.len() && self.from.iter().zip(d).all(|(a, b)| a.to_bits() == b.to_bits());
        if !(self.inverse_ready && self.generation == Some(generation) && same_d) {
            self.form(d, pattern, z_s, generation)?;
            self.prepare_inverse();
        }
        Ok(())
    }

    fn prepare_inverse(&mut self) {
        if !self.inverse_ready {
            self.lu.inverse_into(&mut self.inverse);
            self.inverse_ready = true;
        }
    }

    /// g ← (I − D Z_S)⁻¹ g (`work`: a vector of the same length).
    fn solve_in_place(&self, g: &mut Vec<f64>, work: &mut Vec<f64>) {
        if self.inverse_ready {
            let s = g.len();
            for (w, row) in work.iter_mut().zip(self.inverse.chunks_exact(s)) {
                *w = dot(row, g);
            }
            std::mem::swap(g, work);
        } else {
            self.lu.solve_in_place(g);
        }
    }
}

/// The forces a step of length `dt` ends with, extrapolated from the state's and its history,
/// into `out` ([`extrapolate`]).
fn extrapolate_forces(state: &State, dt: f64, out: &mut [f64]) {
    let length = out.len();
    let history = state
        .force_history
        .each_ref()
        .map(|(h, f)| (!f.is_empty() && f.len() == length).then_some((*h, f.as_slice())));
    extrapolate(&state.nonlinear_forces, history, dt, out);
}

/// The acceleration a step of length `dt` ends with, extrapolated from the state's and its history,
/// into `out` ([`extrapolate`]).
fn extrapolate_acceleration(state: &State, dt: f64, out: &mut [f64]) {
    let history =
        state.acceleration_history.each_ref().map(|(h, a)| (*h > 0.0).then_some((*h, a.as_slice())));
    extrapolate(&state.a, history, dt, out);
}

/// Lagrange extrapolation to `dt` through `current` at 0 and the known values of `history` at −h₁
/// and −h₁ − h₂ (most recent first; a quadratic through all three, a line through two, `current`
/// alone without history), into `out`.
fn extrapolate(current: &[f64], history: [Option<(f64, &[f64])>; 2], dt: f64, out: &mut [f64]) {
    out.copy_from_slice(current);
    let Some((h1, f1)) = history[0] else {
        return;
    };
    let t1 = -h1;
    let (w0, w1, w2, f2) = match history[1] {
        None => ((dt - t1) / (-t1), dt / t1, 0.0, f1),
        Some((h2, f2)) => {
            let t2 = -h1 - h2;
            (
                (dt - t1) * (dt - t2) / (t1 * t2),
                dt * (dt - t2) / (t1 * (t1 - t2)),
                dt * (dt - t1) / (t2 * (t2 - t1)),
                f2,
            )
        }
    };
    for ((o, a), b) in out.iter_mut().zip(f1).zip(f2) {
        *o = w0 * *o + w1 * a + w2 * b;
    }
}

/// The reference speeds a step to `end_speeds` builds its iteration matrix at: the state's, while
/// each rotor's speed stays within [`REFERENCE_DRIFT`] of its reference, else the step's own.
fn moved_reference(reference: [f64; 2], end_speeds: [f64; 2]) -> [f64; 2] {
    let drifted = (0..2).any(|r| {
        let scale = 1.0 + reference[r].abs().max(end_speeds[r].abs());
        (end_speeds[r] - reference[r]).abs() > REFERENCE_DRIFT * scale
    });
    if drifted { end_speeds } else { reference }
}

/// Z = J⁻¹ E, the response of the linear system to a unit load on each DOF of S, stored by columns:
/// Z c is |S| sweeps of y += c_k z_k over contiguous memory.
struct Influence {
    /// |S|.
    count: usize,
    /// n.
    dofs: usize,
    /// Column k at k n .. (k + 1) n.
    columns: Vec<f64>,
    /// Z_S = Eᵀ Z, row-major.
    rows_on_s: Vec<f64>,
    /// ZᵀZ (|S| × |S|, row-major): norms of Z c in O(|S|²).
    gram: Vec<f64>,
}

impl Influence {
    fn new(lu: &mut BandLowRankLu, dofs: &[usize]) -> Influence {
        let (n, s) = (lu.size(), dofs.len());
        let mut columns = vec![0.0; n * s];
        for (column, &dof) in columns.chunks_exact_mut(n).zip(dofs) {
            column[dof] = 1.0;
            lu.solve_in_place(column);
        }
        let mut gram = vec![0.0; s * s];
        for a in 0..s {
            for b in 0..s {
                gram[a * s + b] = dot(&columns[a * n..(a + 1) * n], &columns[b * n..(b + 1) * n]);
            }
        }
        let rows_on_s = dofs
            .iter()
            .flat_map(|&dof| (0..s).map(move |k| (k, dof)))
            .map(|(k, dof)| columns[k * n + dof])
            .collect();
        Influence { count: s, dofs: n, columns, rows_on_s, gram }
    }

    /// Z_S = Eᵀ Z, row-major (|S| × |S|).
    fn rows_on(&self) -> &[f64] {
        &self.rows_on_s
    }

    /// uᵀ ZᵀZ v.
    fn gram_form(&self, u: &[f64], v: &[f64]) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        self.gram.chunks_exact(self.count).zip(u).map(|(row, ua)| ua * dot(row, v)).sum()
    }

    /// out += Z c, four columns a sweep (a quarter of the loads and stores of `out`).
    fn add_product(&self, c: &[f64], out: &mut [f64]) {
        let n = self.dofs;
        let mut quads = self.columns.chunks_exact(4 * n).zip(c.chunks_exact(4));
        for (columns, c4) in quads.by_ref() {
            let (z0, rest) = columns.split_at(n);
            let (z1, rest) = rest.split_at(n);
            let (z2, z3) = rest.split_at(n);
            let (z0, z1, z2, z3) = (&z0[..n], &z1[..n], &z2[..n], &z3[..n]);
            for ((((o, a), b), c), d) in out[..n].iter_mut().zip(z0).zip(z1).zip(z2).zip(z3) {
                *o += (c4[0] * a + c4[1] * b) + (c4[2] * c + c4[3] * d);
            }
        }
        let done = 4 * (c.len() / 4);
        for (column, &ck) in self.columns[done * n..].chunks_exact(n).zip(&c[done..]) {
            for (o, z) in out.iter_mut().zip(column) {
                *o += ck * z;
            }
        }
    }

    /// Z_S = Eᵀ Z.
    fn on(&self, dofs: &[usize]) -> DMatrix<f64> {
        DMatrix::from_fn(dofs.len(), self.count, |i, k| self.columns[k * self.dofs + dofs[i]])
    }
}

/// ‖J⁻¹ g_j‖ for each column j of `columns[r]` of G_r, one solve a column (`work`: n long).
fn gyroscopic_column_norms(
    gyroscopic: &[BandMatrix; 2],
    columns: &[Vec<usize>; 2],
    lu: &mut BandLowRankLu,
    work: &mut [f64],
) -> [Vec<f64>; 2] {
    [0, 1].map(|r| {
        columns[r]
            .iter()
            .map(|&j| {
                gyroscopic[r].column_into(j, work);
                lu.solve_in_place(work);
                norm(work)
            })
            .collect()
    })
}

/// C + Ω_L G_L + Ω_H G_H at the signed speeds: `damping` (holding C) gets the gyroscopic terms.
fn add_gyroscopic(damping: &mut BandMatrix, gyroscopic: &[BandMatrix; 2], speeds: [f64; 2]) {
    damping.add_scaled(speeds[0], &gyroscopic[0]);
    damping.add_scaled(speeds[1], &gyroscopic[1]);
}

/// The Newmark correction q = q̃ + c_q a, q̇ = ṽ + c_v a; whether every q and q̇ is finite (a NaN or
/// infinity anywhere in a, q or q̇ makes their sum non-finite: one test instead of 3n).
fn correct(
    a: &[f64],
    (q_pred, c_q, q): (&[f64], f64, &mut [f64]),
    (v_pred, c_v, v): (&[f64], f64, &mut [f64]),
) -> bool {
    let mut sum = 0.0;
    for ((((ai, qp), vp), qi), vi) in a.iter().zip(q_pred).zip(v_pred).zip(q.iter_mut()).zip(v.iter_mut()) {
        *qi = qp + c_q * ai;
        *vi = vp + c_v * ai;
        sum += *qi + *vi;
    }
    sum.is_finite()
}

fn gather(dofs: &[usize], full: &[f64], out: &mut [f64]) {
    for (o, &d) in out.iter_mut().zip(dofs) {
        *o = full[d];
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

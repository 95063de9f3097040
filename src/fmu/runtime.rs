//! The built model of one instance: the rotor configuration in use, the model, its integrator, and
//! the dynamics that evolve from step to step.
//!
//! A communication step is cut into equal substeps no longer than `time_step`. A substep in
//! numerical trouble (Newton not converging, a singular matrix, a non-finite or diverged response)
//! is retried as two halves, each of which may be halved again, down to 1/2^[`MAX_HALVINGS`] of it;
//! what succeeds is kept. Where even the shortest piece fails, the simulation ends at the last
//! piece that succeeded, with a message that says what happened and what to change.

use super::variables::WATCHED;
use crate::config::{RotorConfig, RotorId};
use crate::fmi::{Log, LogCategory};
use crate::model::{Dof, Model};
use crate::solve::newmark::{Newmark, NewmarkSettings, State, StepError};
use serde::{Deserialize, Serialize};

/// How many times a failing substep is halved before the simulation ends (down to 1/16 of it).
pub const MAX_HALVINGS: u32 = 4;

/// The rub quantities reported as outputs, from the last internal step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RubOutputs {
    pub normal_force_n: f64,
    pub friction_force_n: f64,
    pub lpr_torque_n_m: f64,
    pub hpr_torque_n_m: f64,
    pub penetration_m: f64,
    pub radial_displacement_m: f64,
    pub in_contact: bool,
}

/// What evolves once the model is built; the model's part of a saved FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dynamics {
    pub state: State,
    pub rub: RubOutputs,
    /// Time of the last internal step in contact (−∞ before the first) and out of contact, s.
    pub last_contact_s: f64,
    pub last_gap_s: f64,
    pub newton_iterations: i32,
}

impl Dynamics {
    /// Whether every number is finite where it must be (a restored state may come from anywhere).
    fn is_sound(&self) -> bool {
        let s = &self.state;
        let r = &self.rub;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        s.time_s.is_finite()
            && finite(&s.q)
            && finite(&s.v)
            && finite(&s.a)
            && finite(&s.rotors.angle_rad)
            && finite(&s.rotors.speed_rad_s)
            && finite(&s.rotors.acceleration_rad_s2)
            && s.rub_approach_speed_m_s.is_none_or(f64::is_finite)
            && finite(&s.nonlinear_forces)
            && finite(&s.newton_jacobian)
            && s.force_history.iter().all(|(_, forces)| finite(forces))
            && finite(&[
                r.normal_force_n,
                r.friction_force_n,
                r.lpr_torque_n_m,
                r.hpr_torque_n_m,
                r.penetration_m,
                r.radial_displacement_m,
            ])
            && !self.last_contact_s.is_nan()
            && self.last_contact_s < f64::INFINITY
            && self.last_gap_s.is_finite()
            && self.newton_iterations >= 0
    }
}

/// Why a communication step stopped short.
pub struct Stopped {
    pub reason: String,
}

/// The built model of an instance.
pub struct Runtime {
    pub config: RotorConfig,
    pub model: Model,
    newmark: Newmark,
    /// Free DOFs (x, y, θz) of the watched nodes, in [`WATCHED`] order.
    watched: [[Option<usize>; 3]; 6],
    pub dynamics: Dynamics,
}

impl Runtime {
    /// Builds the model of `config` and its state at rest at `time_s`, the rotors at `speeds`.
    pub fn build(config: RotorConfig, time_s: f64, speeds: [f64; 2]) -> Result<Runtime, String> {
        let model = Model::new(&config).map_err(|e| e.to_string())?;
        let rub = model.rub.as_ref().ok_or("the model has no rub section")?;
        let mut watched = [[None; 3]; 6];
        for (k, name) in WATCHED.iter().enumerate() {
            let node = match *name {
                "rub_lpr" => rub.lpr_node,
                "rub_hpr" => rub.hpr_node,
                disk => {
                    model
                        .disks
                        .iter()
                        .find(|d| d.name == disk)
                        .ok_or_else(|| {
                            let names: Vec<&str> = model.disks.iter().map(|d| d.name.as_str()).collect();
                            format!("the FMU reports disks D1 to D4; the rotor file has {}", names.join(", "))
                        })?
                        .node
                }
            };
            watched[k] = [Dof::X, Dof::Y, Dof::ThetaZ].map(|dof| model.free_dof(node, dof));
        }
        let mut newmark =
            Newmark::new(&model, NewmarkSettings::from(&config.integrator)).map_err(|e| e.to_string())?;
        let state = newmark.state_at_rest(time_s, speeds).map_err(|e| e.to_string())?;
        let mut runtime = Runtime {
            config,
            model,
            newmark,
            watched,
            dynamics: Dynamics {
                state,
                rub: RubOutputs::default(),
                last_contact_s: f64::NEG_INFINITY,
                last_gap_s: time_s,
                newton_iterations: 0,
            },
        };
        // The outputs at the start: the rub forces of the state at rest (an open clearance).
        runtime.record_rub();
        Ok(runtime)
    }

    /// Full or Craig–Bampton, for the log.
    pub fn describe(&self) -> String {
        format!(
            "{} free DOFs ({}), speed ratio {}",
            self.model.dof_count(),
            self.newmark.coordinates().describe(),
            self.config.speed_ratio
        )
    }

    /// Takes `dynamics` as the state, if it fits this model, every number in it is finite, and it lies
    /// where the model holds (see [`Self::check_validity`]).
    pub fn adopt(&mut self, dynamics: &Dynamics) -> Result<(), String> {
        self.newmark.check_state(&dynamics.state)?;
        if !dynamics.is_sound() {
            return Err("the saved state holds non-finite numbers".into());
        }
        let now = dynamics.state.time_s;
        if dynamics.last_contact_s > now || dynamics.last_gap_s > now {
            return Err(format!(
                "the saved contact times ({} s, {} s) are later than the state's time {now} s",
                dynamics.last_contact_s, dynamics.last_gap_s
            ));
        }
        self.check_validity(&dynamics.state.q)?;
        self.dynamics = dynamics.clone();
        Ok(())
    }

    /// Whether displacements `q` lie where the model holds: the rub penetration within the contact
    /// law's limit (the rule every step obeys), lateral displacements below a tenth of the shortest
    /// rotor's length and bending rotations below 0.1 rad (the small-deflection beam model).
    fn check_validity(&self, q: &[f64]) -> Result<(), String> {
        let coordinates = self.newmark.coordinates();
        let value =
            |node: usize, dof: Dof| self.model.free_dof(node, dof).map_or(0.0, |i| coordinates.value(q, i));
        if let Some(rub) = &self.model.rub {
            let d = [Dof::X, Dof::Y].map(|dof| value(rub.lpr_node, dof) - value(rub.hpr_node, dof));
            let penetration = d[0].hypot(d[1]) - rub.law.contact.clearance_m;
            if penetration > rub.law.penetration_limit_m {
                return Err(format!(
                    "its rub penetration {penetration:.3e} m is beyond the {:.3e} m the contact law holds to",
                    rub.law.penetration_limit_m
                ));
            }
        }
        let shortest_rotor_m = self
            .model
            .rotors
            .iter()
            .map(|r| self.model.nodes[r.nodes().end - 1].z_m - self.model.nodes[r.first_node].z_m)
            .fold(f64::INFINITY, f64::min);
        for node in 0..self.model.nodes.len() {
            // The twist is not bounded: a rotor with a free drive turns away from Θ at will.
            for dof in [Dof::X, Dof::Y, Dof::ThetaX, Dof::ThetaY] {
                let (x, limit, what) = match dof {
                    Dof::X | Dof::Y => (value(node, dof), 0.1 * shortest_rotor_m, "m"),
                    _ => (value(node, dof), 0.1, "rad"),
                };
                if x.abs() > limit {
                    return Err(format!(
                        "{dof:?} of node {} is {x:.3e} {what}, beyond the small deflections of the beam model \
                         ({limit:.3e} {what})",
                        self.model.nodes[node].label()
                    ));
                }
            }
        }
        Ok(())
    }

    /// A coordinate of a watched node: `k` in [`WATCHED`] order, `component` x, y or θz.
    pub fn node_output(&self, k: usize, component: usize) -> f64 {
        self.watched[k][component]
            .map_or(0.0, |dof| self.newmark.coordinates().value(&self.dynamics.state.q, dof))
    }

    /// The rotor angles Θ_L, Θ_H, rad.
    pub fn angle_rad(&self, rotor: RotorId) -> f64 {
        self.dynamics.state.rotors.angle_rad[rotor.index()]
    }

    /// rub_state over the window ending now: 0 none, 1 intermittent, 2 continuous.
    pub fn rub_state(&self, window_s: f64) -> i32 {
        let d = &self.dynamics;
        let window_start = d.state.time_s - window_s;
        match (d.last_contact_s >= window_start, d.last_gap_s >= window_start) {
            (false, _) => 0,
            (true, true) => 1,
            (true, false) => 2,
        }
    }

    /// Advances from `time_s` by `step_s` in `substeps` equal substeps at the constant `speeds`.
    /// On an error the state is where the last successful internal step left it.
    pub fn advance(
        &mut self,
        time_s: f64,
        step_s: f64,
        substeps: usize,
        speeds: [f64; 2],
        log: &mut dyn Log,
    ) -> Result<(), Stopped> {
        let state = &mut self.dynamics.state;
        state.time_s = time_s;
        if state.rotors.speed_rad_s != speeds {
            // A new input applies from the start of the step; make the accelerations consistent.
            let before = state.rotors;
            state.rotors.speed_rad_s = speeds;
            state.rotors.acceleration_rad_s2 = [0.0; 2];
            if let Err(e) = self.newmark.initialize(state) {
                state.rotors = before;
                return Err(Stopped { reason: format!("{e} (when the speeds changed to {speeds:?} rad/s)") });
            }
        }
        let h = step_s / substeps as f64;
        for k in 1..=substeps {
            self.substep(h, speeds, 0, log)?;
            // The substep times are t + k h, not a running sum.
            self.dynamics.state.time_s = time_s + step_s * k as f64 / substeps as f64;
        }
        Ok(())
    }

    /// One internal step of `h`, halved where it fails (`depth` halvings so far).
    fn substep(&mut self, h: f64, speeds: [f64; 2], depth: u32, log: &mut dyn Log) -> Result<(), Stopped> {
        match self.newmark.step(&mut self.dynamics.state, h, speeds) {
            Ok(report) => {
                self.dynamics.newton_iterations = report.iterations as i32;
                self.record_rub();
                Ok(())
            }
            Err(e) if e.is_numerical() && depth < MAX_HALVINGS => {
                if depth == 0 {
                    log.log(
                        LogCategory::Events,
                        &format!("{e}; retrying the internal step of {h:.3e} s in shorter pieces"),
                    );
                }
                self.substep(h / 2.0, speeds, depth + 1, log)?;
                self.substep(h / 2.0, speeds, depth + 1, log)
            }
            Err(e) => Err(Stopped { reason: self.explain(&e, h) }),
        }
    }

    /// What happened, and what to change, after the internal step failed down to pieces of `h`.
    fn explain(&self, error: &StepError, h: f64) -> String {
        let speeds = self.dynamics.state.rotors.speed_rad_s;
        let rub = &self.config.rub;
        let cause = match error {
            StepError::InvalidStep { .. } => return format!("{error}; this is a bug, please report it"),
            StepError::BeyondContactLaw { .. } => format!(
                "the rub drove the seal deeper than its contact law holds: the speeds ({:.1}, {:.1} rad/s), the \
                 unbalances or the friction coefficient ({}) are beyond what this rotor can run at",
                speeds[0], speeds[1], rub.friction_coefficient
            ),
            _ => format!(
                "the response has no solution the iteration can find here (friction coefficient {}, coating \
                 modulus {:e} Pa, speeds {:.1}, {:.1} rad/s)",
                rub.friction_coefficient, rub.coating_youngs_modulus_pa, speeds[0], speeds[1]
            ),
        };
        format!(
            "{error}; it failed at every internal step down to {h:.3e} s, so a smaller time_step will not help: {cause}"
        )
    }

    /// The rub outputs and contact times of the state just reached.
    fn record_rub(&mut self) {
        let d = &mut self.dynamics;
        if let Some(rub) = &self.newmark.forces().rub {
            d.rub = RubOutputs {
                normal_force_n: rub.normal_force_n,
                friction_force_n: rub.friction_force_n,
                lpr_torque_n_m: rub.torque_on_lpr_n_m,
                hpr_torque_n_m: rub.torque_on_hpr_n_m,
                penetration_m: rub.penetration_m,
                radial_displacement_m: rub.radial_displacement_m,
                in_contact: rub.in_contact,
            };
            if rub.in_contact {
                d.last_contact_s = d.state.time_s;
            } else {
                d.last_gap_s = d.state.time_s;
            }
        }
    }
}

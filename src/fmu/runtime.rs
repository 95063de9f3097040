//! The built model of one instance: the rotor configuration in use, the model, its integrator, and
//! the dynamics that evolve from step to step.
//!
//! A communication step is cut into equal substeps no longer than `time_step`. A substep that fails
//! (Newton not converging, a singular matrix, a non-finite response, or one beyond where the model
//! holds) is retried as two halves, each of which may be halved again, down to 1/2^[`MAX_HALVINGS`]
//! of it; what succeeds is kept, and the rest of the communication step takes the shorter pieces.
//! Where even the shortest piece fails, the simulation ends at the last piece that succeeded, with a
//! message that says what happened and what to change.
//!
//! Masters pass h = t_{k+1} − t_k from their own time grid (fmpy: t_k = t_0 + k Δ), which varies in
//! its last bits from step to step. A communication step whose substeps come within the rounding of
//! the master's clock of the last substep length ([`CLOCK_ULPS`] ulps of t) takes that length again:
//! the iteration matrix is not refactored for it, and the dynamics are bit for bit those of a
//! bit-constant h. The substeps then fall short of or overshoot the step by that rounding, below
//! the clock's resolution; the clock itself is set to the master's t + h.

use super::layout::SupportKind;
use super::sites::Sites;
use crate::config::{RotorConfig, RotorId};
use crate::fmi::{Log, LogCategory};
use crate::model::Model;
use crate::model::rub::RubResponse;
use crate::solve::newmark::{Newmark, NewmarkSettings, State, StepError};
use serde::{Deserialize, Serialize};

/// An input's value at the start of a step within this many ulps (of the speed plus rate · t, the
/// rounding of a ramp's value) of the speed the last step ended at continues from it: no jump, no
/// new consistent acceleration.
const RAMP_ULPS: f64 = 8.0;

/// How many times a failing substep is halved before the simulation ends (down to 1/16 of it).
pub const MAX_HALVINGS: u32 = 4;

/// The rounding of a master's clock, in ulps (of machine ε relative to t), within which a substep
/// length counts as the last one (module documentation): t_{k+1} − t_k errs by up to an ulp of t,
/// and t_0 + k Δ by another.
pub const CLOCK_ULPS: f64 = 4.0;

/// What evolves once the model is built; the model's part of a saved FMU state. (The rub's
/// outputs are not part of it: they are the forces at the state, evaluated again on restore.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dynamics {
    pub state: State,
    /// Time of the last internal step in contact (−∞ before the first) and out of contact of each
    /// rub section of the model, s.
    pub last_contact_s: Vec<f64>,
    pub last_gap_s: Vec<f64>,
    pub newton_iterations: i32,
    /// The length of the last internal steps, s (0 before the first), which a communication step
    /// within the rounding of the master's clock takes again (module documentation).
    pub substep_s: f64,
}

impl Dynamics {
    /// Whether every number is finite where it must be (a restored state may come from anywhere).
    fn is_sound(&self) -> bool {
        let s = &self.state;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        s.time_s.is_finite()
            && finite(&s.q)
            && finite(&s.v)
            && finite(&s.a)
            && finite(&s.rotors.angle_rad)
            && finite(&s.rotors.speed_rad_s)
            && finite(&s.rotors.acceleration_rad_s2)
            && s.rub_approach_speeds_m_s.iter().all(|a| a.is_none_or(f64::is_finite))
            && finite(&s.nonlinear_forces)
            && finite(&s.newton_jacobian)
            && s.force_history.iter().all(|(_, forces)| finite(forces))
            && finite(&s.reference_speeds_rad_s)
            && s.acceleration_history.iter().all(|(_, a)| finite(a))
            && self.last_contact_s.iter().all(|t| !t.is_nan() && *t < f64::INFINITY)
            && finite(&self.last_gap_s)
            && self.newton_iterations >= 0
            && self.substep_s.is_finite()
            && self.substep_s >= 0.0
    }
}

/// The internal steps of a communication step that failed and were retried in halves.
#[derive(Default)]
struct Retried {
    count: usize,
    /// Why the first one failed.
    first: Option<String>,
}

/// Why a communication step stopped short.
#[derive(Debug)]
pub struct Stopped {
    pub reason: String,
}

/// The built model of an instance.
pub struct Runtime {
    pub config: RotorConfig,
    pub model: Model,
    newmark: Newmark,
    /// Where the FMU's outputs are read.
    pub sites: Sites,
    pub dynamics: Dynamics,
    /// The speed-dependent bearings whose tables the speeds have left (warned of once each).
    extrapolated: Vec<String>,
}

impl Runtime {
    /// The integrator of `model` (built from `config`, its outputs read at `sites`) and its state at
    /// rest at `time_s`, the rotors at `speeds`.
    pub fn build(
        config: RotorConfig,
        model: Model,
        sites: Sites,
        time_s: f64,
        speeds: [f64; 2],
    ) -> Result<Runtime, String> {
        let mut newmark =
            Newmark::new(&model, NewmarkSettings::from(&config.integrator)).map_err(|e| e.to_string())?;
        let state = newmark.state_at_rest(time_s, speeds).map_err(|e| e.to_string())?;
        let rubs = model.rubs.len();
        let mut runtime = Runtime {
            config,
            model,
            newmark,
            sites,
            extrapolated: Vec::new(),
            dynamics: Dynamics {
                state,
                last_contact_s: vec![f64::NEG_INFINITY; rubs],
                last_gap_s: vec![time_s; rubs],
                newton_iterations: 0,
                substep_s: 0.0,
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
            self.config.speed_ratio()
        )
    }

    /// Takes `dynamics` as the state, if it fits this model, every number in it is finite, and it lies
    /// where the model holds (by the rule every step obeys: [`Newmark::evaluate_at`]).
    pub fn adopt(&mut self, dynamics: &Dynamics) -> Result<(), String> {
        self.newmark.check_state(&dynamics.state)?;
        if !dynamics.is_sound() {
            return Err("the saved state holds non-finite numbers".into());
        }
        let now = dynamics.state.time_s;
        let rubs = self.model.rubs.len();
        if dynamics.last_contact_s.len() != rubs || dynamics.last_gap_s.len() != rubs {
            return Err(format!(
                "the saved state has contact times of {} and {} rub sections, the model {rubs}",
                dynamics.last_contact_s.len(),
                dynamics.last_gap_s.len()
            ));
        }
        if dynamics.last_contact_s.iter().chain(&dynamics.last_gap_s).any(|&t| t > now) {
            return Err(format!(
                "the saved contact times ({:?} s, {:?} s) are later than the state's time {now} s",
                dynamics.last_contact_s, dynamics.last_gap_s
            ));
        }
        if dynamics.newton_iterations > self.config.integrator.newton_max_iterations as i32 {
            return Err(format!(
                "the saved Newton iteration count {} is beyond the limit",
                dynamics.newton_iterations
            ));
        }
        // The outputs are the forces at the restored state.
        self.newmark.evaluate_at(&dynamics.state).map_err(|e| e.to_string())?;
        self.dynamics = dynamics.clone();
        Ok(())
    }

    /// The value of free DOF `dof` in the state reached (0 for a constrained one); its rate with
    /// `rate`.
    pub fn dof_value(&self, dof: Option<usize>, rate: bool) -> f64 {
        let state = &self.dynamics.state;
        let vector = if rate { &state.v } else { &state.q };
        dof.map_or(0.0, |dof| self.newmark.coordinates().value(vector, dof))
    }

    /// The force support `j` (of [`Sites::supports`]) exerts on its first node, N: a linear
    /// support's −K d − C ḋ, a squeeze-film damper's film force (d = u_a − u_b, the journal relative
    /// to its housing).
    pub fn support_force_n(&self, j: usize) -> [f64; 2] {
        let site = &self.sites.supports[j];
        let relative = |rate: bool| {
            let at = |dofs: [Option<usize>; 2]| dofs.map(|dof| self.dof_value(dof, rate));
            let (a, b) = (at(site.first), site.second.map_or([0.0; 2], at));
            [a[0] - b[0], a[1] - b[1]]
        };
        let (d, rate) = (relative(false), relative(true));
        match site.kind {
            SupportKind::Linear => {
                let speeds = self.dynamics.state.rotors.speed_rad_s;
                self.model.supports[site.index].force_n(d, rate, speeds)
            }
            // Every state reached or restored has its journals off their housings (a step that
            // reaches one fails), so the film model holds here.
            SupportKind::Damper => self.model.dampers[site.index].force_n(d, rate),
        }
    }

    /// The rotor angles Θ_L, Θ_H, rad.
    pub fn angle_rad(&self, rotor: RotorId) -> f64 {
        self.dynamics.state.rotors.angle_rad[rotor.index()]
    }

    /// The state of rub section `index` (of the model) over the window ending now: 0 none, 1
    /// intermittent, 2 continuous.
    pub fn rub_state(&self, index: usize, window_s: f64) -> i32 {
        let d = &self.dynamics;
        let window_start = d.state.time_s - window_s;
        match (d.last_contact_s[index] >= window_start, d.last_gap_s[index] >= window_start) {
            (false, _) => 0,
            (true, true) => 1,
            (true, false) => 2,
        }
    }

    /// Advances from `time_s` by `step_s` in `substeps` equal substeps, ending exactly at
    /// `time_s + step_s`, with the rotor speeds `speeds + rates (t − time_s)`: held for rates of 0,
    /// ramped linearly otherwise. On an error the state and the outputs are where the last successful
    /// internal step left them.
    pub fn advance(
        &mut self,
        time_s: f64,
        step_s: f64,
        substeps: usize,
        (speeds, rates): ([f64; 2], [f64; 2]),
        log: &mut dyn Log,
    ) -> Result<(), Stopped> {
        let state = &mut self.dynamics.state;
        state.time_s = time_s;
        // A ramp continued from the last step ends that step at the input's value up to the rounding
        // of the speed and of rate · t (the master's clock and ours): that is no jump.
        let continued = |now: f64, input: f64, rate: f64| {
            let scale = now.abs().max(input.abs()) + rate.abs() * (time_s.abs() + step_s);
            (now - input).abs() <= RAMP_ULPS * f64::EPSILON * scale
        };
        let now = state.rotors.speed_rad_s;
        let continues = (0..2).all(|r| continued(now[r], speeds[r], rates[r]));
        if now != speeds && !continues {
            // A new input applies from the start of the step; make the accelerations consistent.
            if let Err(e) = self.newmark.change_speeds(state, speeds) {
                return Err(Stopped { reason: format!("{e} (when the speeds changed to {speeds:?} rad/s)") });
            }
        }
        let speed_at = |t: f64| -> [f64; 2] {
            let elapsed = t - time_s;
            [speeds[0] + rates[0] * elapsed, speeds[1] + rates[1] * elapsed]
        };
        let ends = [speeds, speed_at(time_s + step_s)];
        for (name, low, high) in self.model.extrapolated_supports_at(&ends) {
            if !self.extrapolated.contains(&name) {
                log.log(
                    LogCategory::Warning,
                    &format!(
                        "bearing {name}: the speeds ({:.1}, {:.1} rad/s) leave its table ({low:.1} to {high:.1} \
                         rad/s), where its coefficients are extrapolated linearly with the end slope",
                        speeds[0], speeds[1]
                    ),
                );
                self.extrapolated.push(name);
            }
        }
        let h = self.substep_length(time_s, step_s, substeps);
        self.dynamics.substep_s = h;
        // Once a substep needed shorter pieces, the rest of this communication step takes them from
        // the start (each change of length costs a factorisation).
        let mut depth = 0;
        let mut retried = Retried::default();
        for k in 1..=substeps {
            let pieces = 1u32 << depth;
            let mut needed = depth;
            for _ in 0..pieces {
                let start = self.dynamics.state.time_s;
                match self.piece(start, h / f64::from(pieces), &speed_at, depth, &mut retried) {
                    Ok(d) => needed = needed.max(d),
                    Err(stopped) => {
                        self.record_rub();
                        return Err(stopped);
                    }
                }
            }
            depth = needed;
            // The substep times are t + k h, not a running sum, and the last is exactly t + step.
            self.dynamics.state.time_s =
                if k == substeps { time_s + step_s } else { time_s + step_s * k as f64 / substeps as f64 };
            self.record_rub();
        }
        if let Some(first) = retried.first {
            log.log(
                LogCategory::Warning,
                &format!(
                    "{} internal steps between t = {time_s} s and {} s failed and were retried in halves (the \
                     first: {first}); the rest of the communication step took pieces of {:.3e} s (1/{} of the \
                     internal step)",
                    retried.count,
                    time_s + step_s,
                    h / f64::from(1u32 << depth),
                    1u32 << depth
                ),
            );
        }
        Ok(())
    }

    /// The length of each of the `substeps` internal steps of the communication step from `time_s`
    /// of `step_s`: step_s / substeps, or the last substeps' length where it differs from that by no
    /// more than the master's clock can round (the h it passes is the difference of two times t,
    /// each rounded to half an ulp of t, and then divided).
    fn substep_length(&self, time_s: f64, step_s: f64, substeps: usize) -> f64 {
        let h = step_s / substeps as f64;
        let last = self.dynamics.substep_s;
        let rounding = CLOCK_ULPS * f64::EPSILON * ((time_s + step_s).abs() / substeps as f64 + h);
        if last > 0.0 && (h - last).abs() <= rounding { last } else { h }
    }

    /// Factorisations of the integrator's iteration matrices so far.
    pub fn factorizations(&self) -> u64 {
        self.newmark.factorizations()
    }

    /// One internal step of `h` from `start_s` at `depth` halvings, to the speeds `speed_at` its end,
    /// halved again where it fails; returns the deepest level it needed and notes the failed attempts
    /// in `retried`.
    fn piece(
        &mut self,
        start_s: f64,
        h: f64,
        speed_at: &dyn Fn(f64) -> [f64; 2],
        depth: u32,
        retried: &mut Retried,
    ) -> Result<u32, Stopped> {
        match self.newmark.step(&mut self.dynamics.state, h, speed_at(start_s + h)) {
            Ok(report) => {
                self.dynamics.newton_iterations = report.iterations as i32;
                Ok(depth)
            }
            Err(e) if e.is_numerical() && depth < MAX_HALVINGS => {
                retried.count += 1;
                retried.first.get_or_insert_with(|| e.to_string());
                let first = self.piece(start_s, h / 2.0, speed_at, depth + 1, retried)?;
                let second = self.piece(start_s + h / 2.0, h / 2.0, speed_at, depth + 1, retried)?;
                Ok(first.max(second))
            }
            Err(e) => Err(Stopped { reason: self.explain(&e, h) }),
        }
    }

    /// What happened, and what to change, after a piece of `h`, the shortest tried, failed.
    fn explain(&self, error: &StepError, h: f64) -> String {
        let speeds = self.dynamics.state.rotors.speed_rad_s;
        let rubs: Vec<String> = (0..self.config.rub.len())
            .map(|i| {
                let rub = &self.config.rub[i];
                let coating = rub
                    .coating_youngs_modulus_pa
                    .map(|e| format!(", coating modulus {e:e} Pa"))
                    .unwrap_or_default();
                format!(
                    "{}: friction coefficient {}{coating}",
                    self.config.rub_name(i),
                    rub.friction_coefficient
                )
            })
            .collect();
        let rubs = if rubs.is_empty() { "no rub section".to_string() } else { rubs.join("; ") };
        let cause = match error {
            StepError::InvalidStep { .. } => return format!("{error}; this is a bug, please report it"),
            StepError::BeyondContactLaw { .. }
            | StepError::BeyondSmallDeflections { .. }
            | StepError::DamperOnHousing { .. } => format!(
                "the response left what the model holds: the speeds ({:.1}, {:.1} rad/s), the unbalances or the \
                 friction ({rubs}) are beyond what this rotor can run at",
                speeds[0], speeds[1]
            ),
            _ => format!(
                "the response has no solution the iteration can find here ({rubs}; speeds {:.1}, {:.1} rad/s)",
                speeds[0], speeds[1]
            ),
        };
        format!(
            "{error}; it failed even in pieces of {h:.3e} s, 1/{} of the internal step, so a smaller time_step \
             will not help: {cause}",
            1u32 << MAX_HALVINGS
        )
    }

    /// Rub section `index` of the model (forces, penetration, contact) at the state reached.
    pub fn rub(&self, index: usize) -> Option<&RubResponse> {
        self.newmark.forces().rubs.get(index)
    }

    /// The contact times of the state just reached.
    fn record_rub(&mut self) {
        let d = &mut self.dynamics;
        for (k, rub) in self.newmark.forces().rubs.iter().enumerate() {
            if rub.in_contact {
                d.last_contact_s[k] = d.state.time_s;
            } else {
                d.last_gap_s[k] = d.state.time_s;
            }
        }
    }
}

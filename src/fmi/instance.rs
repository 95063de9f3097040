//! One FMU instance: the co-simulation state machine, the values the master set, stepping and FMU
//! states.
//!
//! The state machine is the one of the FMI 2.0.5 standard for co-simulation (section 4.2.4). Every
//! FMI function is one method here, run through [`Instance::call`] with the mask of the states it
//! may be called in; `call` is the one error policy:
//!
//! - a call outside its mask is an "illegal call sequence": fmi2Error;
//! - fmi2Error (from any function) moves the instance to the Error state, from which only
//!   fmi2Reset, fmi2SetFMUstate, fmi2FreeInstance and the getters help (fmi2Terminate there returns
//!   fmi2Error quietly, for the masters that call it anyway);
//! - fmi2Discard comes from fmi2DoStep, when the model cannot go on (the instance is then in
//!   StepFailed with fmi2Terminated true and fmi2LastSuccessfulTime where the model stopped), and
//!   from the status getters asked for a status the FMU does not keep (the state unchanged);
//! - a panic is caught and moves the instance to Fatal (only fmi2FreeInstance is left).
//!
//! Every problem's message goes to the master's logger. The asynchronous states of the standard
//! (StepInProgress, StepCanceled) do not exist here: fmi2DoStep returns when the step is done.

use super::fmu_states::{self, FmuStates, Freed};
use super::logger::{Logger, capture_panics};
use super::types::Status;
use super::values::{Ramp, Value, Values};
use super::variables::{Table, ValueRef, Variable};
use super::{LogCategory, Slave, StepFailure};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashSet};
use std::ffi::{CString, c_void};
use std::path::PathBuf;
use std::sync::Arc;

/// Co-simulation states (as bits, so that masks can be made of them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepFailed = 1 << 3,
    Terminated = 1 << 4,
    Error = 1 << 5,
    Fatal = 1 << 6,
}

/// A set of states.
pub type Mask = u32;

const fn mask(states: &[State]) -> Mask {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i] as u32;
        i += 1;
    }
    m
}

use State::{Error as ErrorState, InitializationMode, Instantiated, StepComplete, StepFailed, Terminated};

/// The allowed states of each function (FMI 2.0.5, the table of section 4.2.4, without the
/// asynchronous states).
pub mod masks {
    use super::*;
    pub const SET_DEBUG_LOGGING: Mask =
        mask(&[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, ErrorState]);
    pub const SETUP_EXPERIMENT: Mask = mask(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: Mask = mask(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: Mask = mask(&[InitializationMode]);
    pub const TERMINATE: Mask = mask(&[StepComplete, StepFailed]);
    pub const RESET: Mask = SET_DEBUG_LOGGING;
    pub const GET: Mask = mask(&[InitializationMode, StepComplete, StepFailed, Terminated, ErrorState]);
    pub const SET: Mask = mask(&[Instantiated, InitializationMode, StepComplete]);
    pub const FMU_STATE: Mask = SET_DEBUG_LOGGING;
    pub const DIRECTIONAL_DERIVATIVE: Mask = GET;
    pub const SET_INPUT_DERIVATIVES: Mask = SET;
    pub const GET_OUTPUT_DERIVATIVES: Mask = mask(&[StepComplete, StepFailed, Terminated, ErrorState]);
    pub const DO_STEP: Mask = mask(&[StepComplete]);
    /// Only in StepInProgress, which a synchronous step never leaves the instance in.
    pub const CANCEL_STEP: Mask = 0;
    pub const GET_STATUS: Mask = mask(&[StepComplete, StepFailed, Terminated]);
}

/// Whether `time` is past the stop time, beyond round-off.
fn past_stop(time: f64, stop: f64) -> bool {
    time > stop * (1.0 + 1e-12) + 1e-12
}

/// Why a call did not return fmi2OK: its status and the message for the master's logger.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub status: Status,
    pub message: String,
}

/// The result of a call.
pub type Outcome<T = ()> = Result<T, Problem>;

/// An fmi2Error with its message.
pub fn error(message: impl Into<String>) -> Problem {
    Problem { status: Status::Error, message: message.into() }
}

/// Everything fmi2GetFMUstate saves: the instance's clock and state, the values set, the model's
/// state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedState<M> {
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    terminated: bool,
    values: BTreeMap<ValueRef, Value>,
    /// The ramps of the inputs given derivatives.
    ramps: BTreeMap<ValueRef, Ramp>,
    model: M,
}

/// One instance of the FMU.
pub struct Instance<S: Slave> {
    logger: Logger,
    state: State,
    resources: Option<PathBuf>,
    interface: Arc<S::Interface>,
    /// The interface's variable table: what this instance serves.
    table: Arc<Table>,
    slave: S,
    values: Values,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// fmi2Terminated: the model cannot go on (after a Discard, or fmi2Terminate).
    terminated: bool,
    /// The strings handed out by the last fmi2GetString (valid until the next call).
    strings: Vec<CString>,
    fmu_states: FmuStates<SavedState<S::State>>,
}

impl<S: Slave> Instance<S> {
    pub fn new(logger: Logger, resources: Option<PathBuf>, interface: Arc<S::Interface>) -> Instance<S> {
        let table = S::description(&interface).table.clone();
        Instance {
            logger,
            state: State::Instantiated,
            slave: S::instantiate(interface.clone(), resources.clone()),
            resources,
            interface,
            values: Values::new(table.clone()),
            table,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            strings: Vec::new(),
            fmu_states: FmuStates::default(),
        }
    }

    pub fn state(&self) -> State {
        self.state
    }

    /// Runs one FMI function: checks that it may be called in the current state, runs `body` with
    /// panics caught, logs what went wrong and applies the error policy of the module doc.
    pub fn call(&mut self, function: &str, mask: Mask, body: impl FnOnce(&mut Self) -> Outcome) -> Status {
        if self.state == State::Fatal {
            return Status::Fatal;
        }
        self.logger.send(Status::Ok, LogCategory::Calls, function);
        let outcome = if mask & self.state as u32 == 0 {
            Err(error(format!("{function}: illegal call sequence (called in state {:?})", self.state)))
        } else {
            match capture_panics(|| body(&mut *self)) {
                Ok(outcome) => outcome,
                Err(panic) => Err(Problem {
                    status: Status::Fatal,
                    message: format!("{function}: internal error (a bug; please report it): {panic}"),
                }),
            }
        };
        let Err(problem) = outcome else { return Status::Ok };
        let category =
            if problem.status >= Status::Error { LogCategory::Error } else { LogCategory::Warning };
        self.logger.send(problem.status, category, &problem.message);
        match problem.status {
            Status::Error => self.state = State::Error,
            Status::Fatal => self.state = State::Fatal,
            _ => {}
        }
        problem.status
    }

    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Outcome {
        let mut enabled = HashSet::new();
        for name in categories {
            let category = LogCategory::ALL
                .into_iter()
                .find(|c| c.name() == *name)
                .ok_or_else(|| error(format!("fmi2SetDebugLogging: unknown log category \"{name}\"")))?;
            enabled.insert(category.name());
        }
        self.logger.set_debug_logging(logging_on, enabled);
        Ok(())
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Outcome {
        if !start_time.is_finite() || stop_time.is_some_and(|t| !t.is_finite() || t < start_time) {
            return Err(error(format!(
                "fmi2SetupExperiment: invalid start {start_time} / stop {stop_time:?} time"
            )));
        }
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = State::InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.slave
            .initialize(&self.values, self.start_time, &mut self.logger)
            .map_err(|m| error(format!("fmi2ExitInitializationMode: {m}")))?;
        self.time = self.start_time;
        self.state = State::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state = State::Terminated;
        self.terminated = true;
        Ok(())
    }

    /// fmi2Reset: back to the state right after fmi2Instantiate, every value at its start. FMU states
    /// handed out stay valid.
    pub fn reset(&mut self) -> Outcome {
        self.slave = S::instantiate(self.interface.clone(), self.resources.clone());
        self.values = Values::new(self.table.clone());
        self.state = State::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.terminated = false;
        Ok(())
    }

    fn variable<'t>(table: &'t Table, vr: ValueRef, type_name: &str) -> Outcome<&'t Variable> {
        let variable = table
            .find(vr)
            .ok_or_else(|| error(format!("no {type_name} variable with value reference {vr}")))?;
        if variable.kind.type_name() != type_name {
            return Err(error(format!(
                "{} (value reference {vr}) is a {}, not a {type_name}",
                variable.name,
                variable.kind.type_name()
            )));
        }
        Ok(variable)
    }

    /// fmi2Set*: one value, checked for the state it may be set in and by [`Values::check`].
    pub fn set(&mut self, vr: ValueRef, value: Value) -> Outcome {
        let variable = Self::variable(&self.table, vr, value.type_name())?;
        let settable = match self.state {
            State::Instantiated | State::InitializationMode => variable.settable_before_start(),
            State::StepComplete => variable.settable_while_stepping(),
            _ => false,
        };
        if !settable {
            return Err(error(format!(
                "{} ({} {}) cannot be set in state {:?}",
                variable.name,
                variable.variability.name(),
                variable.causality.name(),
                self.state
            )));
        }
        Values::check(variable, &value, |vr, v| self.slave.check(vr, v)).map_err(error)?;
        self.values.set(vr, value, self.time);
        Ok(())
    }

    /// fmi2SetRealInputDerivatives: the `order`-th time derivatives of continuous Real inputs. Order
    /// 1 makes the input a [`Ramp`] from its value at the current time (set again, the value moves
    /// the ramp's start; a rate of 0 holds it); higher orders are accepted and ignored (fmi2Warning):
    /// the interpolation is linear. All or nothing: one bad entry sets none.
    pub fn set_input_derivatives(&mut self, entries: &[(ValueRef, i32, f64)]) -> Outcome {
        let mut ignored = Vec::new();
        for &(vr, order, value) in entries {
            let variable = Self::variable(&self.table, vr, "Real")?;
            if order < 1 {
                return Err(error(format!(
                    "fmi2SetRealInputDerivatives: the derivative order of {} must be 1 or more, got {order}",
                    variable.name
                )));
            }
            Values::check_derivative(variable, value)
                .map_err(|m| error(format!("fmi2SetRealInputDerivatives: {m}")))?;
            if order > 1 {
                ignored.push(format!("order {order} of {}", variable.name));
            }
        }
        for &(vr, order, value) in entries {
            if order == 1 {
                self.values.set_derivative(vr, value, self.time);
            }
        }
        if ignored.is_empty() {
            return Ok(());
        }
        Err(Problem {
            status: Status::Warning,
            message: format!(
                "fmi2SetRealInputDerivatives: ignored {} (the FMU ramps its inputs linearly, with the first \
                 derivatives)",
                ignored.join(", ")
            ),
        })
    }

    /// fmi2Get*: the model's value, or the value set, or the start value.
    pub fn get(&self, vr: ValueRef, type_name: &str) -> Outcome<Value> {
        Self::variable(&self.table, vr, type_name)?;
        self.slave
            .get(&self.values, vr)
            .or_else(|| self.values.value(vr))
            .ok_or_else(|| error(format!("value reference {vr} has no value yet")))
    }

    /// Keeps the strings of one fmi2GetString until the next; returns pointers to them.
    pub fn hand_out_strings(&mut self, strings: Vec<CString>) -> &[CString] {
        self.strings = strings;
        &self.strings
    }

    pub fn do_step(&mut self, current: f64, step: f64) -> Outcome {
        let tolerance = 1e-9 * self.time.abs().max(1.0);
        if !current.is_finite() || (current - self.time).abs() > tolerance {
            return Err(error(format!(
                "fmi2DoStep: the communication point {current} is not the FMU's time {}",
                self.time
            )));
        }
        if !(step > 0.0 && step.is_finite()) {
            return Err(error(format!("fmi2DoStep: the step size must be positive and finite, got {step}")));
        }
        if let Some(stop) = self.stop_time
            && past_stop(current + step, stop)
        {
            return Err(error(format!(
                "fmi2DoStep: t + h = {} is past the stop time {stop}",
                current + step
            )));
        }
        if current + step == current {
            return Err(error(format!(
                "fmi2DoStep: the step size {step} is below the resolution of the clock at t = {current}"
            )));
        }
        // The model steps from the master's communication point, so that both clocks end at tc + h.
        match self.slave.do_step(&self.values, current, step, &mut self.logger) {
            Ok(()) => {
                // t = tc + h, not an accumulated sum.
                self.time = current + step;
                Ok(())
            }
            Err(StepFailure::Refused(reason)) => {
                Err(error(format!("fmi2DoStep from t = {} s refused: {reason}", self.time)))
            }
            Err(StepFailure::Ended { reached_s, reason }) => {
                self.time = reached_s;
                self.terminated = true;
                self.state = State::StepFailed;
                Err(Problem {
                    status: Status::Discard,
                    message: format!(
                        "fmi2DoStep: the simulation ends at t = {reached_s} s (the outputs there are valid): {reason}"
                    ),
                })
            }
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime): the time the last step reached, where the
    /// instance's clock stands (a step that ends the simulation stops the clock where it got).
    pub fn last_successful_time(&self) -> f64 {
        self.time
    }

    /// fmi2GetBooleanStatus(fmi2Terminated).
    pub fn terminated(&self) -> bool {
        self.terminated
    }

    fn save(&self) -> SavedState<S::State> {
        SavedState {
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            terminated: self.terminated,
            values: self.values.set_values().clone(),
            ramps: self.values.ramps().clone(),
            model: self.slave.save(),
        }
    }

    /// The clock, instance state and values of a saved state, checked: the values by the rules
    /// that setting them obeys, the instance state against the model's (a state before
    /// initialization has no model, a stepping one has; a failed or terminated one is terminated).
    fn checked_values(&self, saved: &SavedState<S::State>) -> Result<Values, String> {
        if !saved.time.is_finite()
            || !saved.start_time.is_finite()
            || saved.stop_time.is_some_and(|stop| !stop.is_finite() || stop < saved.start_time)
            || saved.time < saved.start_time
            || saved.stop_time.is_some_and(|stop| past_stop(saved.time, stop))
        {
            return Err(format!(
                "the saved clock is not valid (time {}, start {}, stop {:?})",
                saved.time, saved.start_time, saved.stop_time
            ));
        }
        let started = S::started(&saved.model);
        let consistent = match saved.state {
            State::Instantiated | State::InitializationMode => {
                !started && !saved.terminated && saved.time == saved.start_time
            }
            State::StepComplete => started && !saved.terminated,
            State::StepFailed | State::Terminated => started && saved.terminated,
            State::Error => true,
            State::Fatal => false,
        };
        if !consistent {
            return Err(format!(
                "the saved instance state {:?} does not fit the rest of the state (model {}, terminated {}, time {} \
                 from {})",
                saved.state,
                if started { "started" } else { "not started" },
                saved.terminated,
                saved.time,
                saved.start_time
            ));
        }
        Values::restored(self.table.clone(), saved.values.clone(), saved.ramps.clone(), |vr, v| {
            self.slave.check(vr, v)
        })
    }

    /// fmi2GetFMUstate: saves into `reuse` when it is a live state of this instance (as the standard
    /// asks), else into a new one; returns its handle.
    pub fn get_fmu_state(&mut self, reuse: *const c_void) -> *mut c_void {
        let saved = self.save();
        self.fmu_states.store(reuse, saved)
    }

    /// fmi2SetFMUstate. All or nothing: a state that does not pass its checks leaves the model, the
    /// values and the clock as they were (and, by the error policy, the instance in the Error state,
    /// from which a good state or fmi2Reset recovers it).
    pub fn set_fmu_state(&mut self, handle: *const c_void) -> Outcome {
        let saved = self
            .fmu_states
            .get(handle)
            .ok_or_else(|| error("fmi2SetFMUstate: not an FMU state of this instance"))?
            .clone();
        let values = self.checked_values(&saved).map_err(|m| error(format!("fmi2SetFMUstate: {m}")))?;
        self.slave
            .restore(&values, saved.time, &saved.model, &mut self.logger)
            .map_err(|m| error(format!("fmi2SetFMUstate: {m}")))?;
        self.values = values;
        self.state = saved.state;
        self.time = saved.time;
        self.start_time = saved.start_time;
        self.stop_time = saved.stop_time;
        self.terminated = saved.terminated;
        Ok(())
    }

    /// Whether `pointer` is the address of one of this instance's FMU states, live or freed
    /// (compared as an address, never read).
    pub fn is_fmu_state(&self, pointer: *const c_void) -> bool {
        self.fmu_states.is_ours(pointer)
    }

    /// fmi2FreeFMUstate of a handle.
    pub fn free_fmu_state(&mut self, handle: *const c_void) -> Outcome {
        match self.fmu_states.free(handle) {
            Freed::Live => Ok(()),
            Freed::Already => {
                self.logger.send(
                    Status::Ok,
                    LogCategory::Events,
                    "fmi2FreeFMUstate: that state was freed before",
                );
                Ok(())
            }
            Freed::Unknown => Err(error("fmi2FreeFMUstate: not an FMU state of this instance")),
        }
    }

    /// fmi2SerializeFMUstate's bytes.
    pub fn serialize_fmu_state(&self, handle: *const c_void) -> Outcome<Vec<u8>> {
        let saved = self.fmu_states.get(handle).ok_or_else(|| error("not an FMU state of this instance"))?;
        Ok(fmu_states::serialize(saved))
    }

    /// fmi2DeSerializeFMUstate: into `reuse` when it is a live state of this instance, else a new
    /// one; returns its handle. The clock, instance state and values are checked here already; the
    /// model's state when it is restored.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8], reuse: *const c_void) -> Outcome<*mut c_void> {
        let fail = |m: String| error(format!("fmi2DeSerializeFMUstate: {m}"));
        let saved: SavedState<S::State> = fmu_states::deserialize(bytes).map_err(fail)?;
        self.checked_values(&saved).map_err(fail)?;
        Ok(self.fmu_states.store(reuse, saved))
    }
}

//! One FMU instance: the co-simulation state machine, the master's callbacks and logging, value access
//! checked against the variable table, stepping and FMU states.
//!
//! The state machine is the one of the FMI 2.0.5 standard for co-simulation (section 4.2.4): every
//! function has a mask of the states it may be called in, and a call outside it returns fmi2Error
//! with "illegal call sequence". fmi2Error moves the instance to the Error state (from which only
//! fmi2Reset, fmi2SetFMUstate, fmi2Terminate, fmi2FreeInstance and the getters help), a panic to Fatal.

use super::types::{Status, fmi2CallbackFunctions};
use super::variables::{Kind, ValueRef, Variable};
use super::{Log, LogCategory, Slave};
use std::collections::HashSet;
use std::ffi::CString;
use std::path::PathBuf;

/// Co-simulation states (as bits, so that masks can be made of them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepFailed = 1 << 3,
    StepCanceled = 1 << 4,
    Terminated = 1 << 5,
    Error = 1 << 6,
    Fatal = 1 << 7,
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

use State::{
    Error as ErrorState, InitializationMode, Instantiated, StepCanceled, StepComplete, StepFailed, Terminated,
};

/// The allowed states of each function (FMI 2.0.5, table of section 4.2.4).
pub mod masks {
    use super::*;
    pub const SET_DEBUG_LOGGING: Mask = mask(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        ErrorState,
    ]);
    pub const SETUP_EXPERIMENT: Mask = mask(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: Mask = mask(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: Mask = mask(&[InitializationMode]);
    pub const TERMINATE: Mask = mask(&[StepComplete, StepFailed, StepCanceled]);
    pub const RESET: Mask = mask(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        ErrorState,
    ]);
    pub const GET: Mask =
        mask(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, ErrorState]);
    pub const SET: Mask = mask(&[Instantiated, InitializationMode, StepComplete]);
    pub const FMU_STATE: Mask = mask(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        ErrorState,
    ]);
    pub const DIRECTIONAL_DERIVATIVE: Mask =
        mask(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, ErrorState]);
    pub const SET_INPUT_DERIVATIVES: Mask = mask(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_OUTPUT_DERIVATIVES: Mask =
        mask(&[StepComplete, StepFailed, StepCanceled, Terminated, ErrorState]);
    pub const DO_STEP: Mask = mask(&[StepComplete]);
    pub const CANCEL_STEP: Mask = 0; // never: steps are synchronous
    pub const GET_STATUS: Mask = mask(&[StepComplete, StepFailed, StepCanceled, Terminated]);
}

/// A saved FMU state: the instance's clock and the model's own state.
pub struct SavedState<S: Slave> {
    pub state: State,
    pub time: f64,
    pub model: S::State,
}

/// The master's logger, behind [`Log`].
pub struct Logger {
    pub instance_name: CString,
    pub callbacks: fmi2CallbackFunctions,
    pub logging_on: bool,
    /// Categories enabled by fmi2SetDebugLogging (all when logging is on and none were named).
    pub enabled: Option<HashSet<&'static str>>,
}

impl Logger {
    fn category_enabled(&self, category: LogCategory) -> bool {
        // Errors and warnings always reach the master; the rest only with debug logging.
        if matches!(category, LogCategory::Error | LogCategory::Warning) {
            return true;
        }
        self.logging_on && self.enabled.as_ref().is_none_or(|set| set.contains(category.name()))
    }

    /// Sends `message` to the master's logger through a "%s" format, `#` escaped as `##`.
    pub fn send(&self, status: Status, category: LogCategory, message: &str) {
        if !self.category_enabled(category) {
            return;
        }
        let Some(logger) = self.callbacks.logger else { return };
        let escaped = message.replace('#', "##").replace('\0', " ");
        let (Ok(text), Ok(name)) = (CString::new(escaped), CString::new(category.name())) else { return };
        // SAFETY: the master's logger takes (environment, instance name, status, category, format, ...);
        // every string is NUL-terminated and lives through the call; "%s" consumes exactly one argument.
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status.code(),
                name.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

impl Log for Logger {
    fn log(&mut self, category: LogCategory, message: &str) {
        let status = match category {
            LogCategory::Error => Status::Error,
            LogCategory::Warning => Status::Warning,
            _ => Status::Ok,
        };
        self.send(status, category, message);
    }
}

/// One instance of the FMU.
pub struct Instance<S: Slave> {
    pub logger: Logger,
    pub state: State,
    pub resources: Option<PathBuf>,
    pub slave: S,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The strings handed out by the last fmi2GetString (valid until the next call).
    pub strings: Vec<CString>,
    /// FMU state pointers issued by fmi2GetFMUstate and not yet freed.
    pub issued_states: HashSet<usize>,
    pub terminated: bool,
}

/// The result of a call: a status, and a message for the logger when it is not OK.
pub type Outcome = Result<(), (Status, String)>;

fn error(message: impl Into<String>) -> (Status, String) {
    (Status::Error, message.into())
}

impl<S: Slave> Instance<S> {
    pub fn new(logger: Logger, resources: Option<PathBuf>) -> Result<Instance<S>, String> {
        let slave = S::instantiate(resources.clone())?;
        Ok(Instance {
            logger,
            state: State::Instantiated,
            resources,
            slave,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            strings: Vec::new(),
            issued_states: HashSet::new(),
            terminated: false,
        })
    }

    /// Checks that `function` may be called now.
    pub fn allowed(&self, function: &str, mask: Mask) -> Outcome {
        if mask & self.state as u32 != 0 {
            Ok(())
        } else {
            Err(error(format!("{function}: illegal call sequence (called in state {:?})", self.state)))
        }
    }

    fn variable(vr: ValueRef) -> Option<&'static Variable> {
        S::variables().iter().find(|v| v.value_reference == vr)
    }

    /// The variable behind `vr`, checked for its type and, when `setting`, for the current state.
    pub fn checked(
        &self,
        vr: ValueRef,
        type_name: &str,
        setting: bool,
    ) -> Result<&'static Variable, (Status, String)> {
        let variable = Self::variable(vr)
            .ok_or_else(|| error(format!("no {type_name} variable with value reference {vr}")))?;
        if variable.kind.type_name() != type_name {
            return Err(error(format!(
                "{} (value reference {vr}) is a {}, not a {type_name}",
                variable.name,
                variable.kind.type_name()
            )));
        }
        if setting {
            let ok = match self.state {
                State::Instantiated | State::InitializationMode => variable.settable_before_start(),
                State::StepComplete => variable.settable_while_stepping(),
                _ => false,
            };
            if !ok {
                return Err(error(format!(
                    "{} ({} {}) cannot be set in state {:?}",
                    variable.name,
                    variable.variability.name(),
                    variable.causality.name(),
                    self.state
                )));
            }
        }
        Ok(variable)
    }

    pub fn set_real(&mut self, vr: ValueRef, value: f64) -> Outcome {
        let variable = self.checked(vr, "Real", true)?;
        if !value.is_finite() {
            return Err(error(format!("{} must be finite, got {value}", variable.name)));
        }
        if let Kind::Real { min, max, .. } = variable.kind
            && (min.is_some_and(|m| value < m) || max.is_some_and(|m| value > m))
        {
            return Err(error(format!(
                "{} = {value} is out of its range [{}, {}]",
                variable.name,
                min.map_or("-inf".into(), |m| m.to_string()),
                max.map_or("inf".into(), |m| m.to_string())
            )));
        }
        self.slave.set_real(vr, value).map_err(|m| error(format!("{}: {m}", variable.name)))
    }

    pub fn set_integer(&mut self, vr: ValueRef, value: i32) -> Outcome {
        let variable = self.checked(vr, "Integer", true)?;
        if let Kind::Integer { min, max, .. } = variable.kind
            && (min.is_some_and(|m| value < m) || max.is_some_and(|m| value > m))
        {
            return Err(error(format!("{} = {value} is out of its range", variable.name)));
        }
        self.slave.set_integer(vr, value).map_err(|m| error(format!("{}: {m}", variable.name)))
    }

    pub fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Outcome {
        let variable = self.checked(vr, "Boolean", true)?;
        self.slave.set_boolean(vr, value).map_err(|m| error(format!("{}: {m}", variable.name)))
    }

    pub fn set_string(&mut self, vr: ValueRef, value: &str) -> Outcome {
        let variable = self.checked(vr, "String", true)?;
        self.slave.set_string(vr, value).map_err(|m| error(format!("{}: {m}", variable.name)))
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

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.slave
            .initialize(self.start_time, &mut self.logger)
            .map_err(|m| error(format!("initialization failed: {m}")))?;
        self.time = self.start_time;
        Ok(())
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
            && current + step > stop * (1.0 + 1e-12) + 1e-12
        {
            return Err(error(format!(
                "fmi2DoStep: t + h = {} is past the stop time {stop}",
                current + step
            )));
        }
        match self.slave.do_step(self.time, step, &mut self.logger) {
            Ok(()) => {
                // t = tc + h, not an accumulated sum.
                self.time = current + step;
                Ok(())
            }
            Err(failure) => Err(error(format!("fmi2DoStep failed at t = {}: {}", self.time, failure.0))),
        }
    }

    pub fn save(&self) -> SavedState<S> {
        SavedState { state: self.state, time: self.time, model: self.slave.save() }
    }

    pub fn restore(&mut self, saved: &SavedState<S>) -> Outcome {
        self.slave.restore(&saved.model).map_err(|m| error(format!("fmi2SetFMUstate: {m}")))?;
        self.time = saved.time;
        self.state = saved.state;
        Ok(())
    }

    /// Bytes of a saved state: magic, format version, time, state, length, the model's bytes.
    pub fn serialize(saved: &SavedState<S>) -> Vec<u8> {
        let model = S::serialize(&saved.model);
        let mut bytes = Vec::with_capacity(model.len() + 32);
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        bytes.extend_from_slice(&saved.time.to_le_bytes());
        bytes.extend_from_slice(&(saved.state as u32).to_le_bytes());
        bytes.extend_from_slice(&(model.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&model);
        bytes
    }

    pub fn deserialize(bytes: &[u8]) -> Result<SavedState<S>, String> {
        let header = MAGIC.len() + 4 + 8 + 4 + 8;
        if bytes.len() < header || &bytes[..MAGIC.len()] != MAGIC {
            return Err("not a serialized rubsim FMU state".into());
        }
        let mut at = MAGIC.len();
        let mut take = |n: usize| {
            let slice = &bytes[at..at + n];
            at += n;
            slice
        };
        let version = u32::from_le_bytes(take(4).try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return Err(format!("serialized state format {version}, this FMU reads {FORMAT_VERSION}"));
        }
        let time = f64::from_le_bytes(take(8).try_into().expect("8 bytes"));
        let state_bits = u32::from_le_bytes(take(4).try_into().expect("4 bytes"));
        let length = u64::from_le_bytes(take(8).try_into().expect("8 bytes")) as usize;
        if bytes.len() != header + length {
            return Err(format!(
                "serialized state has {} bytes, its header says {}",
                bytes.len(),
                header + length
            ));
        }
        let state = [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            StepCanceled,
            Terminated,
            ErrorState,
        ]
        .into_iter()
        .find(|s| *s as u32 == state_bits)
        .ok_or("serialized state has an unknown instance state")?;
        Ok(SavedState { state, time, model: S::deserialize(&bytes[header..])? })
    }
}

const MAGIC: &[u8] = b"RUBSIM-FMU-STATE";
const FORMAT_VERSION: u32 = 1;

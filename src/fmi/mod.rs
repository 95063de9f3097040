//! An FMI 2.0 Co-Simulation layer that knows nothing of rotors.
//!
//! A model plugs in through the [`Slave`] trait: its variable table ([`variables`]), how to set and
//! get values, how to start, step and reset, and how to save and restore its state. This module does
//! the rest, after the FMI 2.0.5 standard and the way the Reference FMUs (modelica/Reference-FMUs) do
//! it:
//!
//! - [`instance`]: one FMU instance — the state machine of the co-simulation interface with a mask of
//!   allowed states per function ("illegal call sequence" otherwise), the master's callbacks, logging
//!   by category, the FMU states handed out, the strings returned by fmi2GetString;
//! - [`ffi`]: the 34 C functions, each checking its pointers and catching panics so that none crosses
//!   the C ABI (a panic turns the instance to fmi2Fatal), generated for a concrete model by
//!   [`export_fmi2!`](crate::export_fmi2);
//! - [`model_description`]: `modelDescription.xml` written from the same variable table, so the two
//!   can never drift;
//! - [`types`]: the C types of fmi2TypesPlatform.h and fmi2FunctionTypes.h.

pub mod ffi;
pub mod instance;
pub mod model_description;
pub mod types;
pub mod variables;

use variables::{Unit, ValueRef, Variable};

/// Categories of log messages, declared in the model description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogCategory {
    /// Illegal call sequences, invalid arguments, failed steps (always logged).
    Error,
    /// Warnings.
    Warning,
    /// Calls and their arguments (only with debug logging on).
    Calls,
    /// What the model does: building, stepping statistics.
    Events,
}

impl LogCategory {
    pub const ALL: [LogCategory; 4] =
        [LogCategory::Error, LogCategory::Warning, LogCategory::Calls, LogCategory::Events];

    pub fn name(self) -> &'static str {
        match self {
            LogCategory::Error => "logStatusError",
            LogCategory::Warning => "logStatusWarning",
            LogCategory::Calls => "logCalls",
            LogCategory::Events => "logEvents",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            LogCategory::Error => "Errors: illegal call sequences, invalid values, failed steps",
            LogCategory::Warning => "Warnings",
            LogCategory::Calls => "FMI function calls",
            LogCategory::Events => "What the model does: building the model, stepping statistics",
        }
    }
}

/// Where a model's messages go (the instance forwards them to the master's logger).
pub trait Log {
    fn log(&mut self, category: LogCategory, message: &str);
}

/// The static facts of a model that the model description states.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub generation_tool: &'static str,
    /// DefaultExperiment.
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// A step that did not complete.
#[derive(Debug, Clone, PartialEq)]
pub struct StepFailure(pub String);

/// A model served as an FMI 2.0 co-simulation slave.
///
/// Values are exchanged by value reference; the instance has already checked that the reference
/// exists, has the right type, and may be set in the current state (causality and variability).
pub trait Slave: Sized + Send {
    /// Saved state for fmi2GetFMUstate.
    type State: Clone + Send;

    fn info() -> &'static ModelInfo;
    fn variables() -> &'static [Variable];
    fn units() -> &'static [Unit];

    /// A fresh model; `resources` is the FMU's resources directory, if the master gave one.
    fn instantiate(resources: Option<std::path::PathBuf>) -> Result<Self, String>;

    fn set_real(&mut self, vr: ValueRef, value: f64) -> Result<(), String>;
    fn set_integer(&mut self, vr: ValueRef, value: i32) -> Result<(), String>;
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), String>;
    fn set_string(&mut self, vr: ValueRef, value: &str) -> Result<(), String>;
    fn get_real(&self, vr: ValueRef) -> f64;
    fn get_integer(&self, vr: ValueRef) -> i32;
    fn get_boolean(&self, vr: ValueRef) -> bool;
    fn get_string(&self, vr: ValueRef) -> String;

    /// Leaves initialization mode at `start_time`: build what the parameters describe.
    fn initialize(&mut self, start_time: f64, log: &mut dyn Log) -> Result<(), String>;
    /// Advances from `time` to `time + step` (the instance checked both).
    fn do_step(&mut self, time: f64, step: f64, log: &mut dyn Log) -> Result<(), StepFailure>;

    fn save(&self) -> Self::State;
    fn restore(&mut self, state: &Self::State) -> Result<(), String>;
    fn serialize(state: &Self::State) -> Vec<u8>;
    fn deserialize(bytes: &[u8]) -> Result<Self::State, String>;
}

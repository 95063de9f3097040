//! An FMI 2.0 Co-Simulation layer that knows nothing of rotors.
//!
//! A model plugs in through the [`Slave`] trait: the interfaces it can have (each a model description
//! with its variable table, [`model_description::Description`]), how to start, step and read it, and
//! how to save and restore its state. The variable table comes in at fmi2Instantiate, the one whose
//! GUID the master gives, and the instance serves exactly that table. This module does the rest,
//! after the FMI 2.0.5 standard and the way the Reference FMUs (modelica/Reference-FMUs) do it:
//!
//! - [`instance`]: one FMU instance — the co-simulation state machine, each transition a method
//!   with the states it may be called in, and the one error policy ([`instance::Instance::call`]);
//! - [`values`]: the values the master set, checked against the variable table by one rule, on
//!   fmi2Set* and when a saved state is restored;
//! - [`fmu_states`]: the FMU states handed to the master, recognised by address without ever
//!   dereferencing a pointer that is not a live one, and their serialized form (serde, versioned,
//!   checksummed);
//! - [`logger`]: the master's logger, and the panic hook that sends a panic's message there instead
//!   of to stderr;
//! - [`ffi`]: the 34 C functions, each checking its pointers and calling one instance method inside
//!   `catch_unwind`, generated for a concrete model by [`export_fmi2!`](crate::export_fmi2);
//! - [`model_description`]: `modelDescription.xml` written from the same variable table, so the two
//!   can never drift, and its GUID;
//! - [`types`]: the C types of fmi2TypesPlatform.h and fmi2FunctionTypes.h.

pub mod ffi;
pub mod fmu_states;
pub mod instance;
pub mod logger;
pub mod model_description;
pub mod types;
pub mod values;
pub mod variables;

use model_description::Description;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use values::{Value, Values};
use variables::ValueRef;

/// Categories of log messages, declared in the model description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogCategory {
    /// Illegal call sequences, invalid arguments, failed steps (always logged).
    Error,
    /// Warnings (always logged).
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

/// The facts of a model that the model description states besides its variables.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    pub model_name: String,
    pub model_identifier: String,
    pub description: String,
    pub author: String,
    pub version: String,
    pub generation_tool: String,
    /// DefaultExperiment.
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// A communication step that did not complete.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// Nothing was done and the model is as it was (the request cannot be carried out): fmi2Error.
    Refused(String),
    /// The model got as far as `reached_s` and cannot go on; its state there is sound (the outputs
    /// read there are valid): fmi2Discard, with fmi2Terminated reported true and
    /// fmi2LastSuccessfulTime = `reached_s`, so that masters end the simulation there.
    Ended { reached_s: f64, reason: String },
}

/// One interface an FMU may have been packaged with: where it comes from (for messages), and the
/// interface or why it could not be made.
pub struct Candidate<I> {
    pub source: String,
    pub interface: Result<I, String>,
}

/// A model served as an FMI 2.0 co-simulation slave.
///
/// The instance keeps the values the master set ([`Values`]) and checks each one (its type,
/// range, the state it may be set in, and [`Slave::check`]) against the interface's variable table
/// before the model sees it; the model reads them when it starts and steps.
pub trait Slave: Sized + Send {
    /// What fmi2GetFMUstate saves besides the instance's clock and the values: the model's
    /// evolving state. Serialized through serde.
    type State: Clone + Send + Serialize + DeserializeOwned;

    /// The model's interface: its model description, and what the model needs to serve it (what
    /// each variable stands for). Shared by the instances made from it.
    type Interface: Send + Sync + 'static;

    fn description(interface: &Self::Interface) -> &Description;

    /// The interfaces the FMU can have, from its resources directory (`None`: the master gave
    /// none); fmi2Instantiate takes the one whose description has the GUID the master gives.
    fn interfaces(resources: Option<&Path>) -> Vec<Candidate<Self::Interface>>;

    /// A fresh model of `interface`; `resources` is the FMU's resources directory, if the master
    /// gave one.
    fn instantiate(interface: Arc<Self::Interface>, resources: Option<PathBuf>) -> Self;

    /// The model's own rule for a value, beyond the type and range the table gives (on set and on
    /// restore alike).
    fn check(&self, _vr: ValueRef, _value: &Value) -> Result<(), String> {
        Ok(())
    }

    /// Leaves initialization mode at `start_time`: build what the values describe.
    fn initialize(&mut self, values: &Values, start_time: f64, log: &mut dyn Log) -> Result<(), String>;

    /// Advances from `time` to `time + step` (the instance checked both).
    fn do_step(
        &mut self,
        values: &Values,
        time: f64,
        step: f64,
        log: &mut dyn Log,
    ) -> Result<(), StepFailure>;

    /// The value of an output, or of a parameter as the built model uses it; `None` leaves it to the
    /// instance (the value set, or the start value).
    fn get(&self, values: &Values, vr: ValueRef) -> Option<Value>;

    fn save(&self) -> Self::State;

    /// Whether a saved state is one of a started model (saved after fmi2ExitInitializationMode).
    fn started(state: &Self::State) -> bool;

    /// Restores a saved state that came with `values` at `time` (both already checked). All or
    /// nothing: on an error the model is as it was.
    fn restore(
        &mut self,
        values: &Values,
        time: f64,
        state: &Self::State,
        log: &mut dyn Log,
    ) -> Result<(), String>;
}

//! The rotor as an FMI 2.0 co-simulation slave: the [`crate::fmi::Slave`] the FMU exports.
//!
//! An FMU is packaged for one rotor file: its variables are that rotor's ([`interface`], built from
//! its [`layout`] by [`variables`]), and fmi2Instantiate builds the same table again from the file in
//! the FMU's resources. Life of an instance: the master sets parameters and inputs (the FMI layer
//! keeps and checks them); at fmi2ExitInitializationMode the rotor file is read ([`rotor_file`]), the
//! parameters the master set are applied to it as `--set` would apply them
//! ([`variables::Meaning::Key`]), its layout is checked against the variables', the model is built
//! and the rotors start at rest at the input speeds ([`runtime`]). fmi2DoStep integrates exactly to
//! t + h in equal Newmark substeps no longer than `time_step`, with the speed inputs held over the
//! communication step (a change of input applies at the start of the step, the accelerations made
//! consistent), or, when the master gives their derivatives (fmi2SetRealInputDerivatives,
//! `canInterpolateInputs`), ramped linearly from their values with them. The outputs are read off the
//! state after each step.
//!
//! Each rub section's state judges the rub type over the last `rub_window` seconds from two times: the
//! last substep in contact and the last one out of contact (none: no contact in the window; continuous: no gap in
//! it; intermittent: both).

pub mod interface;
pub mod layout;
mod outputs;
pub mod rotor_file;
pub mod runtime;
pub mod sites;
pub mod variables;
pub mod vr;

use crate::config::{RotorConfig, limits};
use crate::fmi::model_description::Description;
use crate::fmi::values::{Value, Values};
use crate::fmi::variables::{Causality, Kind, ValueRef};
use crate::fmi::{Candidate, Log, LogCategory, Slave, StepFailure};
use crate::model::Model;
use interface::RotorInterface;
use layout::Layout;
use runtime::{Dynamics, Runtime};
use sites::Sites;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use variables::{MAX_SUBSTEPS, Meaning, Output};

/// The built model, with the parameter values it was built from.
struct Built {
    parameters: BTreeMap<ValueRef, Value>,
    runtime: Runtime,
}

/// The FMU's model.
pub struct RotorSlave {
    interface: Arc<RotorInterface>,
    resources: Option<PathBuf>,
    built: Option<Built>,
}

/// The parameters among the values set (what the built model depends on).
fn parameters_of(values: &Values) -> BTreeMap<ValueRef, Value> {
    values
        .set_values()
        .iter()
        .filter(|(vr, _)| values.table().find(**vr).is_some_and(|v| v.causality == Causality::Parameter))
        .map(|(vr, value)| (*vr, value.clone()))
        .collect()
}

/// The signed rotor speeds from the inputs at `time_s` (the HPR's 0 without an HPR), and their rates
/// from the inputs' derivatives (fmi2SetRealInputDerivatives; 0 for an input held), rad/s and
/// rad/s²; each speed checked against the range the inputs have (the HPR's when it follows the
/// ratio, or a ramp's).
fn speeds_and_rates(
    values: &Values,
    config: &RotorConfig,
    time_s: f64,
) -> Result<([f64; 2], [f64; 2]), String> {
    let (lpr, lpr_rate) = values.input_at(vr::LPR_SPEED, time_s);
    let (speeds, rates) = match (&config.hpr, values.boolean(vr::HPR_SPEED_FROM_RATIO)) {
        (None, _) => ([lpr, 0.0], [lpr_rate, 0.0]),
        (Some(_), false) => {
            let (hpr, hpr_rate) = values.input_at(vr::HPR_SPEED, time_s);
            ([lpr, hpr], [lpr_rate, hpr_rate])
        }
        (Some(_), true) => ([lpr, config.speed_ratio() * lpr], [lpr_rate, config.speed_ratio() * lpr_rate]),
    };
    for (rotor, speed) in ["LPR", "HPR"].iter().zip(speeds) {
        if speed.abs() > limits::MAX_SPEED_RAD_S {
            return Err(format!(
                "the {rotor} speed {speed:.1} rad/s at t = {time_s} s (its input, the speed ratio's or the ramp \
                 its derivative makes) is beyond the {} rad/s the model accepts",
                limits::MAX_SPEED_RAD_S
            ));
        }
    }
    Ok((speeds, rates))
}

impl RotorSlave {
    /// The parameters the master set, as rotor-file values at their keys.
    fn overrides<'a>(&'a self, values: &Values) -> Vec<(&'a str, toml::Value)> {
        values
            .set_values()
            .iter()
            .filter_map(|(vr, value)| match (self.interface.meaning(*vr)?, value) {
                (Meaning::Key(key), Value::Real(v)) => Some((key.as_str(), toml::Value::Float(*v))),
                (Meaning::Choice { key, when_true, when_false }, Value::Boolean(on)) => {
                    Some((*key, toml::Value::String(if *on { when_true } else { when_false }.to_string())))
                }
                _ => None,
            })
            .collect()
    }

    /// The rotor file with the parameters the master set applied, built at `time_s`; refused when its
    /// layout is not the one of the FMU's variables.
    fn build(&self, values: &Values, time_s: f64, log: &mut dyn Log) -> Result<Built, String> {
        let (rotor, source) = rotor_file::load(self.resources.as_deref(), &values.string(vr::ROTOR_FILE))?;
        let config = rotor.with_values(self.overrides(values)).map_err(|e| e.to_string())?;
        log.log(LogCategory::Events, &format!("rotor file: {source}"));
        for warning in config.warnings() {
            log.log(LogCategory::Warning, &format!("rotor file: {warning}"));
        }
        let model = Model::new(&config).map_err(|e| e.to_string())?;
        let layout = self.interface.layout();
        if let Some(difference) = layout.difference(&Layout::of(&config, &model)) {
            return Err(format!("rotor file {source} does not fit this FMU's variables: {difference}"));
        }
        let sites = Sites::resolve(layout, &model)?;
        let (speeds, _) = speeds_and_rates(values, &config, time_s)?;
        let runtime = Runtime::build(config, model, sites, time_s, speeds)?;
        Ok(Built { parameters: parameters_of(values), runtime })
    }

    fn runtime(&self) -> Option<&Runtime> {
        self.built.as_ref().map(|b| &b.runtime)
    }

    /// An output read off the state reached (zero before the model is built).
    fn output(&self, values: &Values, output: &Output, kind: &Kind) -> Value {
        match (self.runtime(), kind) {
            (Some(runtime), _) => runtime.output(output, values.real(vr::RUB_WINDOW)),
            (None, Kind::Integer { .. }) => Value::Integer(0),
            (None, Kind::Boolean { .. }) => Value::Boolean(false),
            (None, _) => Value::Real(0.0),
        }
    }

    /// A parameter bound to the rotor file, read back from the configuration in use.
    fn parameter_in_use(&self, meaning: &Meaning) -> Option<Value> {
        let config = &self.runtime()?.config;
        match meaning {
            Meaning::Key(key) => {
                let value = config.value_at(key).ok()?;
                value.as_float().or_else(|| value.as_integer().map(|i| i as f64)).map(Value::Real)
            }
            Meaning::Choice { key, when_true, .. } => {
                Some(Value::Boolean(config.value_at(key).ok()?.as_str() == Some(*when_true)))
            }
            Meaning::Own | Meaning::Output(_) => None,
        }
    }
}

impl Slave for RotorSlave {
    type State = Option<Dynamics>;
    type Interface = RotorInterface;

    fn description(interface: &RotorInterface) -> &Description {
        interface.description()
    }

    fn interfaces(resources: Option<&Path>) -> Vec<Candidate<RotorInterface>> {
        RotorInterface::candidates(resources)
    }

    fn instantiate(interface: Arc<RotorInterface>, resources: Option<PathBuf>) -> Self {
        RotorSlave { interface, resources, built: None }
    }

    fn check(&self, vr: ValueRef, value: &Value) -> Result<(), String> {
        match (vr, value) {
            (vr::ROTOR_FILE, Value::String(name)) => rotor_file::check_name(name),
            _ => Ok(()),
        }
    }

    fn initialize(&mut self, values: &Values, start_time: f64, log: &mut dyn Log) -> Result<(), String> {
        let built = self.build(values, start_time, log)?;
        log.log(
            LogCategory::Events,
            &format!(
                "built the model: {}, internal step {} s",
                built.runtime.describe(),
                values.real(vr::TIME_STEP)
            ),
        );
        self.built = Some(built);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &Values,
        time: f64,
        step: f64,
        log: &mut dyn Log,
    ) -> Result<(), StepFailure> {
        let built =
            self.built.as_mut().ok_or_else(|| StepFailure::Refused("the model is not built".into()))?;
        let time_step = values.real(vr::TIME_STEP);
        let substeps = (step / time_step - 1e-9).ceil().max(1.0);
        if substeps > MAX_SUBSTEPS {
            return Err(StepFailure::Refused(format!(
                "a communication step of {step} s needs {substeps:.3e} internal steps of at most time_step = \
                 {time_step} s, more than the {MAX_SUBSTEPS:e} one fmi2DoStep takes: take shorter communication \
                 steps"
            )));
        }
        let runtime = &mut built.runtime;
        // The speeds at both ends of the step within range (a ramp is linear between them).
        let (speeds, rates) =
            speeds_and_rates(values, &runtime.config, time).map_err(StepFailure::Refused)?;
        speeds_and_rates(values, &runtime.config, time + step).map_err(StepFailure::Refused)?;
        runtime.advance(time, step, substeps as usize, (speeds, rates), log).map_err(|stopped| {
            StepFailure::Ended { reached_s: runtime.dynamics.state.time_s, reason: stopped.reason }
        })
    }

    fn get(&self, values: &Values, vr: ValueRef) -> Option<Value> {
        match self.interface.meaning(vr)? {
            Meaning::Output(output) => {
                let variable = values.table().find(vr)?;
                Some(self.output(values, output, &variable.kind))
            }
            meaning => self.parameter_in_use(meaning),
        }
    }

    fn save(&self) -> Option<Dynamics> {
        self.runtime().map(|r| r.dynamics.clone())
    }

    fn started(state: &Option<Dynamics>) -> bool {
        state.is_some()
    }

    /// All or nothing: on an error the instance keeps its model.
    fn restore(
        &mut self,
        values: &Values,
        time: f64,
        saved: &Option<Dynamics>,
        log: &mut dyn Log,
    ) -> Result<(), String> {
        let Some(dynamics) = saved else {
            self.built = None;
            return Ok(());
        };
        if dynamics.state.time_s != time {
            return Err(format!(
                "the model's time {} s is not the saved state's time {time} s",
                dynamics.state.time_s
            ));
        }
        let misfit = |reason: String| format!("the saved state does not fit the model: {reason}");
        // Rebuild only if the model came from other parameters.
        let parameters = parameters_of(values);
        if let Some(built) = self.built.as_mut().filter(|b| b.parameters == parameters) {
            return built.runtime.adopt(dynamics).map_err(misfit);
        }
        let mut built = self.build(values, time, log)?;
        built.runtime.adopt(dynamics).map_err(misfit)?;
        self.built = Some(built);
        Ok(())
    }
}

//! The dual rotor as an FMI 2.0 co-simulation slave: the [`crate::fmi::Slave`] the FMU exports.
//!
//! Life of an instance: the master sets parameters and inputs (the FMI layer keeps and checks them);
//! at fmi2ExitInitializationMode the rotor file is read ([`rotor_file`]), the parameters the master
//! set are applied to it as `--set` would apply them ([`variables::Binding`]), the model is built and
//! the rotors start at rest at the input speeds ([`runtime`]). fmi2DoStep integrates exactly to
//! t + h in equal Newmark substeps no longer than `time_step`, with the speed inputs held over the
//! communication step (a change of input applies at the start of the step, the accelerations made
//! consistent). The outputs are read off the state after each step.
//!
//! rub_state judges the rub type over the last `rub_window` seconds from two times: the last substep
//! in contact and the last one out of contact (none: no contact in the window; continuous: no gap in
//! it; intermittent: both).

pub mod rotor_file;
pub mod runtime;
pub mod variables;

use crate::config::{RotorConfig, RotorId, limits};
use crate::fmi::values::{Value, Values};
use crate::fmi::variables::{Causality, Unit, ValueRef, Variable};
use crate::fmi::{Log, LogCategory, ModelInfo, Slave, StepFailure};
use crate::model::rub::RubResponse;
use runtime::{Dynamics, Runtime};
use std::collections::BTreeMap;
use std::path::PathBuf;
use variables::*;

static INFO: ModelInfo = ModelInfo {
    model_name: "rubsim",
    model_identifier: "rubsim",
    description: "Counter-rotating aero-engine dual rotor with inter-shaft rub-impact: Timoshenko FE, \
                  coupled bending-torsion, Liu contact with Coulomb friction, Newmark-beta",
    author: "rubsim",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("rubsim ", env!("CARGO_PKG_VERSION")),
    start_time: 0.0,
    stop_time: 1.0,
    step_size: 1e-4,
};

/// The built model, with the parameter values it was built from.
struct Built {
    parameters: BTreeMap<ValueRef, Value>,
    runtime: Runtime,
}

/// The FMU's model.
pub struct RotorSlave {
    resources: Option<PathBuf>,
    built: Option<Built>,
}

/// The parameters among the values set (what the built model depends on).
fn parameters_of(values: &Values) -> BTreeMap<ValueRef, Value> {
    values
        .set_values()
        .iter()
        .filter(|(vr, _)| {
            VARIABLES.iter().any(|v| v.value_reference == **vr && v.causality == Causality::Parameter)
        })
        .map(|(vr, value)| (*vr, value.clone()))
        .collect()
}

/// The parameters the master set, as rotor-file values at their keys.
fn overrides(values: &Values) -> Vec<(&'static str, toml::Value)> {
    values
        .set_values()
        .iter()
        .filter_map(|(vr, value)| match (binding(*vr), value) {
            (Binding::Key(key), Value::Real(v)) => Some((key, toml::Value::Float(*v))),
            (Binding::Choice { key, when_true, when_false }, Value::Boolean(on)) => {
                Some((key, toml::Value::String(if *on { when_true } else { when_false }.to_string())))
            }
            _ => None,
        })
        .collect()
}

/// Signed rotor speeds from the inputs; the HPR's, when it follows the ratio, checked against the
/// range the inputs have.
fn speeds(values: &Values, config: &RotorConfig) -> Result<[f64; 2], String> {
    let lpr = values.real(LPR_SPEED);
    if !values.boolean(HPR_SPEED_FROM_RATIO) {
        return Ok([lpr, values.real(HPR_SPEED)]);
    }
    let hpr = config.speed_ratio() * lpr;
    if hpr.abs() > limits::MAX_SPEED_RAD_S {
        return Err(format!(
            "the HPR speed speed_ratio × lpr_speed = {hpr:.1} rad/s is beyond the {} rad/s the model accepts",
            limits::MAX_SPEED_RAD_S
        ));
    }
    Ok([lpr, hpr])
}

impl RotorSlave {
    /// The rotor file with the parameters the master set applied, built at `time_s`.
    fn build(&self, values: &Values, time_s: f64, log: &mut dyn Log) -> Result<Built, String> {
        let (rotor, source) = rotor_file::load(self.resources.as_deref(), &values.string(ROTOR_FILE))?;
        let config = rotor.with_values(overrides(values)).map_err(|e| e.to_string())?;
        log.log(LogCategory::Events, &format!("rotor file: {source}"));
        for warning in config.warnings() {
            log.log(LogCategory::Warning, &format!("rotor file: {warning}"));
        }
        let speeds = speeds(values, &config)?;
        let runtime = Runtime::build(config, time_s, speeds)?;
        Ok(Built { parameters: parameters_of(values), runtime })
    }

    fn runtime(&self) -> Option<&Runtime> {
        self.built.as_ref().map(|b| &b.runtime)
    }
}

impl Slave for RotorSlave {
    type State = Option<Dynamics>;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable] {
        &*VARIABLES
    }

    fn units() -> &'static [Unit] {
        &UNITS
    }

    fn instantiate(resources: Option<PathBuf>) -> Self {
        RotorSlave { resources, built: None }
    }

    fn check(vr: ValueRef, value: &Value) -> Result<(), String> {
        match (vr, value) {
            (ROTOR_FILE, Value::String(name)) => rotor_file::check_name(name),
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
                values.real(TIME_STEP)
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
        let time_step = values.real(TIME_STEP);
        let substeps = (step / time_step - 1e-9).ceil().max(1.0);
        if substeps > MAX_SUBSTEPS {
            return Err(StepFailure::Refused(format!(
                "a communication step of {step} s needs {substeps:.3e} internal steps of at most time_step = \
                 {time_step} s, more than the {MAX_SUBSTEPS:e} one fmi2DoStep takes: take shorter communication \
                 steps"
            )));
        }
        let runtime = &mut built.runtime;
        let speeds = speeds(values, &runtime.config).map_err(StepFailure::Refused)?;
        runtime.advance(time, step, substeps as usize, speeds, log).map_err(|stopped| StepFailure::Ended {
            reached_s: runtime.dynamics.state.time_s,
            reason: stopped.reason,
        })
    }

    fn get(&self, values: &Values, vr: ValueRef) -> Option<Value> {
        // Outputs (all at NODE_OUTPUTS and above) first: masters read them at every step.
        if vr < NODE_OUTPUTS {
            return self.parameter_in_use(vr);
        }
        let runtime = self.runtime();
        let rub = runtime.and_then(|r| r.rub());
        let rub_real = |f: fn(&RubResponse) -> f64| Some(Value::Real(rub.map_or(0.0, f)));
        let real = |v: f64| Some(Value::Real(v));
        match vr {
            v if (NODE_OUTPUTS..NODE_OUTPUTS + 18).contains(&v) => {
                let k = (v - NODE_OUTPUTS) as usize;
                real(runtime.map_or(0.0, |r| r.node_output(k / 3, k % 3)))
            }
            RUB_NORMAL_FORCE => rub_real(|r| r.normal_force_n),
            RUB_FRICTION_FORCE => rub_real(|r| r.friction_force_n),
            RUB_LPR_TORQUE => rub_real(|r| r.torque_on_inner_n_m),
            RUB_HPR_TORQUE => rub_real(|r| r.torque_on_outer_n_m),
            RUB_PENETRATION => rub_real(|r| r.penetration_m),
            RUB_RADIAL_DISPLACEMENT => rub_real(|r| r.radial_displacement_m),
            LPR_ANGLE => real(runtime.map_or(0.0, |r| r.angle_rad(RotorId::Lpr))),
            HPR_ANGLE => real(runtime.map_or(0.0, |r| r.angle_rad(RotorId::Hpr))),
            RUB_STATE => Some(Value::Integer(runtime.map_or(0, |r| r.rub_state(values.real(RUB_WINDOW))))),
            NEWTON_ITERATIONS => Some(Value::Integer(runtime.map_or(0, |r| r.dynamics.newton_iterations))),
            RUB_CONTACT => Some(Value::Boolean(rub.is_some_and(|r| r.in_contact))),
            _ => None,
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

impl RotorSlave {
    /// A parameter bound to the rotor file, read back from the configuration in use.
    fn parameter_in_use(&self, vr: ValueRef) -> Option<Value> {
        let config = &self.runtime()?.config;
        match binding(vr) {
            Binding::Key(key) => {
                let value = config.value_at(key).ok()?;
                value.as_float().or_else(|| value.as_integer().map(|i| i as f64)).map(Value::Real)
            }
            Binding::Choice { key, when_true, .. } => {
                Some(Value::Boolean(config.value_at(key).ok()?.as_str() == Some(when_true)))
            }
            Binding::Own => None,
        }
    }
}

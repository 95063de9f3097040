//! The dual rotor as an FMI 2.0 co-simulation slave: the [`crate::fmi::Slave`] the FMU exports.
//!
//! Life of an instance: parameters are set (only those the master sets override the rotor file), at
//! fmi2ExitInitializationMode the rotor file is read from `resources/` (or an absolute path), the
//! model is built and the rotors start at rest at the input speeds. fmi2DoStep integrates exactly to
//! t + h in equal Newmark substeps no longer than `time_step`, with the speed inputs held over the
//! communication step (a change of input applies at the start of the step, the accelerations made
//! consistent). The outputs are read off the state after each step.
//!
//! rub_state judges the rub type over the last `rub_window` seconds from two times: the last substep
//! in contact and the last one out of contact (none: no contact in the window; continuous: no gap in
//! it; intermittent: both).

pub mod variables;

use crate::config::{ReductionMethod, RotorConfig, RotorId};
use crate::fmi::variables::{Kind, Unit, ValueRef, Variable};
use crate::fmi::{Log, LogCategory, ModelInfo, Slave, StepFailure};
use crate::model::{Dof, Model};
use crate::solve::newmark::{Newmark, NewmarkSettings, State};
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

/// Values of the parameters, and which ones the master set.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters {
    pub rotor_file: String,
    pub reals: Vec<(ValueRef, f64)>,
    pub hpr_speed_from_ratio: bool,
    pub reduced_order_model: bool,
    /// Value references the master set (these override the rotor file).
    pub set_by_master: Vec<ValueRef>,
}

impl Default for Parameters {
    fn default() -> Self {
        let reals = VARIABLES
            .iter()
            .filter(|v| v.causality == crate::fmi::variables::Causality::Parameter)
            .filter_map(|v| match v.kind {
                Kind::Real { start: Some(start), .. } => Some((v.value_reference, start)),
                _ => None,
            })
            .collect();
        Parameters {
            rotor_file: "default.toml".into(),
            reals,
            hpr_speed_from_ratio: true,
            reduced_order_model: false,
            set_by_master: Vec::new(),
        }
    }
}

impl Parameters {
    fn real(&self, vr: ValueRef) -> f64 {
        self.reals.iter().find(|(r, _)| *r == vr).map_or(f64::NAN, |(_, v)| *v)
    }

    fn set_real(&mut self, vr: ValueRef, value: f64) {
        if let Some(slot) = self.reals.iter_mut().find(|(r, _)| *r == vr) {
            slot.1 = value;
        }
        self.mark(vr);
    }

    fn mark(&mut self, vr: ValueRef) {
        if !self.set_by_master.contains(&vr) {
            self.set_by_master.push(vr);
        }
    }

    fn is_set(&self, vr: ValueRef) -> bool {
        self.set_by_master.contains(&vr)
    }
}

/// The rub quantities reported as outputs, kept from the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RubOutputs {
    pub normal_force_n: f64,
    pub friction_force_n: f64,
    pub lpr_torque_n_m: f64,
    pub hpr_torque_n_m: f64,
    pub penetration_m: f64,
    pub radial_displacement_m: f64,
    pub in_contact: bool,
}

/// What evolves once the model is built.
#[derive(Debug, Clone, PartialEq)]
pub struct Dynamics {
    pub state: State,
    pub rub: RubOutputs,
    /// Time of the last substep in contact (−∞ before the first) and out of contact.
    pub last_contact_s: f64,
    pub last_gap_s: f64,
    pub newton_iterations: i32,
}

/// Everything fmi2GetFMUstate saves.
#[derive(Debug, Clone, PartialEq)]
pub struct SlaveState {
    pub parameters: Parameters,
    pub inputs: [f64; 2],
    pub dynamics: Option<Dynamics>,
}

/// The built model and its integrator.
struct Runtime {
    /// The parameters it was built from.
    parameters: Parameters,
    config: RotorConfig,
    model: Model,
    newmark: Newmark,
    /// Free DOFs (x, y, θz) of the watched nodes, in [`WATCHED`] order.
    watched: [[Option<usize>; 3]; 6],
    dynamics: Dynamics,
}

/// The FMU's model.
pub struct RotorSlave {
    resources: Option<PathBuf>,
    parameters: Parameters,
    /// lpr_speed, hpr_speed inputs, rad/s.
    inputs: [f64; 2],
    runtime: Option<Runtime>,
}

impl RotorSlave {
    /// The rotor file: an absolute or existing path, else a file of the resources directory; the
    /// default rotor is also built in.
    fn load_rotor(&self, name: &str) -> Result<RotorConfig, String> {
        let direct = PathBuf::from(name);
        let candidate = if direct.is_absolute() || direct.exists() {
            Some(direct)
        } else {
            self.resources.as_ref().map(|dir| dir.join(name)).filter(|p| p.exists())
        };
        match candidate {
            Some(path) => RotorConfig::from_file(&path).map_err(|e| e.to_string()),
            None if name == "default.toml" => Ok(RotorConfig::default_rotor()),
            None => Err(format!(
                "rotor file \"{name}\" not found (looked for it as a path and in the resources directory {:?})",
                self.resources
            )),
        }
    }

    /// The rotor file with the parameters the master set applied.
    fn effective_config(&self, parameters: &Parameters) -> Result<RotorConfig, String> {
        let mut config = self.load_rotor(&parameters.rotor_file)?;
        let set = |vr| parameters.is_set(vr).then(|| parameters.real(vr));
        if let Some(v) = set(SPEED_RATIO) {
            config.speed_ratio = v;
        }
        if let Some(v) = set(FRICTION) {
            config.rub.friction_coefficient = v;
        }
        if let Some(v) = set(COATING_MODULUS) {
            config.rub.coating_youngs_modulus_pa = v;
        }
        if let Some(v) = set(CLEARANCE) {
            config.rub.clearance_m = v;
        }
        if let Some(v) = set(SHAFT_DAMPING) {
            config.damping.stiffness_proportional_s = v;
        }
        if let Some(v) = set(NEWMARK_GAMMA) {
            config.integrator.newmark_gamma = v;
        }
        if let Some(v) = set(NEWMARK_BETA) {
            config.integrator.newmark_beta = v;
        }
        if let Some(v) = set(HYSTERESIS_RESTITUTION) {
            config.rub.hysteresis_restitution = (v > 0.0).then_some(v);
        }
        if parameters.is_set(REDUCED_ORDER_MODEL) {
            config.integrator.reduction = if parameters.reduced_order_model {
                ReductionMethod::CraigBampton
            } else {
                ReductionMethod::Full
            };
        }
        if let Some(v) = set(REDUCTION_CUTOFF) {
            config.integrator.reduction_cutoff_hz = v;
        }
        for k in 0..4 {
            if let Some(v) = set(UNBALANCE + k) {
                let name = WATCHED[k as usize];
                let disk = [&mut config.lpr, &mut config.hpr]
                    .into_iter()
                    .flat_map(|shaft| shaft.disks.iter_mut())
                    .find(|d| d.name == name)
                    .ok_or_else(|| format!("unbalance_{name}: the rotor file has no disk named {name}"))?;
                disk.unbalance_kg_m = v;
            }
        }
        config.validate().map_err(|e| e.to_string())?;
        Ok(config)
    }

    /// Builds the model and the state at rest at `time` with the input speeds.
    fn build(&self, parameters: &Parameters, time: f64) -> Result<Runtime, String> {
        let config = self.effective_config(parameters)?;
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
        let speeds = self.speeds(&config, parameters);
        let state = newmark.state_at_rest(time, speeds).map_err(|e| e.to_string())?;
        Ok(Runtime {
            parameters: parameters.clone(),
            config,
            model,
            newmark,
            watched,
            dynamics: Dynamics {
                state,
                rub: RubOutputs::default(),
                last_contact_s: f64::NEG_INFINITY,
                last_gap_s: time,
                newton_iterations: 0,
            },
        })
    }

    /// Signed rotor speeds from the inputs.
    fn speeds(&self, config: &RotorConfig, parameters: &Parameters) -> [f64; 2] {
        let lpr = self.inputs[0];
        let hpr = if parameters.hpr_speed_from_ratio { config.speed_ratio * lpr } else { self.inputs[1] };
        [lpr, hpr]
    }

    fn node_output(&self, vr: ValueRef) -> f64 {
        let Some(runtime) = &self.runtime else { return 0.0 };
        let k = ((vr - NODE_OUTPUTS) / 3) as usize;
        let component = ((vr - NODE_OUTPUTS) % 3) as usize;
        runtime.watched[k][component]
            .map_or(0.0, |dof| runtime.newmark.coordinates().value(&runtime.dynamics.state.q, dof))
    }

    fn rub_state(&self) -> i32 {
        let Some(runtime) = &self.runtime else { return 0 };
        let d = &runtime.dynamics;
        let window_start = d.state.time_s - self.parameters.real(RUB_WINDOW);
        let contact = d.last_contact_s >= window_start;
        let gap = d.last_gap_s >= window_start;
        match (contact, gap) {
            (false, _) => 0,
            (true, true) => 1,
            (true, false) => 2,
        }
    }
}

impl Slave for RotorSlave {
    type State = SlaveState;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn units() -> &'static [Unit] {
        &UNITS
    }

    fn instantiate(resources: Option<PathBuf>) -> Result<Self, String> {
        Ok(RotorSlave {
            resources,
            parameters: Parameters::default(),
            inputs: [DEFAULT_LPR_SPEED, -1.2 * DEFAULT_LPR_SPEED],
            runtime: None,
        })
    }

    fn set_real(&mut self, vr: ValueRef, value: f64) -> Result<(), String> {
        match vr {
            LPR_SPEED | HPR_SPEED => self.inputs[vr as usize] = value,
            _ => self.parameters.set_real(vr, value),
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: ValueRef, _value: i32) -> Result<(), String> {
        Err(format!("no settable Integer with value reference {vr}"))
    }

    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), String> {
        match vr {
            HPR_SPEED_FROM_RATIO => self.parameters.hpr_speed_from_ratio = value,
            REDUCED_ORDER_MODEL => self.parameters.reduced_order_model = value,
            _ => return Err(format!("no settable Boolean with value reference {vr}")),
        }
        self.parameters.mark(vr);
        Ok(())
    }

    fn set_string(&mut self, vr: ValueRef, value: &str) -> Result<(), String> {
        if vr == ROTOR_FILE {
            self.parameters.rotor_file = value.to_string();
            self.parameters.mark(vr);
            Ok(())
        } else {
            Err(format!("no settable String with value reference {vr}"))
        }
    }

    fn get_real(&self, vr: ValueRef) -> f64 {
        let runtime = self.runtime.as_ref();
        let rub = runtime.map(|r| r.dynamics.rub).unwrap_or_default();
        match vr {
            LPR_SPEED | HPR_SPEED => self.inputs[vr as usize],
            SPEED_RATIO => runtime.map_or(self.parameters.real(vr), |r| r.config.speed_ratio),
            FRICTION => runtime.map_or(self.parameters.real(vr), |r| r.config.rub.friction_coefficient),
            COATING_MODULUS => {
                runtime.map_or(self.parameters.real(vr), |r| r.config.rub.coating_youngs_modulus_pa)
            }
            CLEARANCE => runtime.map_or(self.parameters.real(vr), |r| r.config.rub.clearance_m),
            SHAFT_DAMPING => {
                runtime.map_or(self.parameters.real(vr), |r| r.config.damping.stiffness_proportional_s)
            }
            NEWMARK_GAMMA => runtime.map_or(self.parameters.real(vr), |r| r.config.integrator.newmark_gamma),
            NEWMARK_BETA => runtime.map_or(self.parameters.real(vr), |r| r.config.integrator.newmark_beta),
            REDUCTION_CUTOFF => {
                runtime.map_or(self.parameters.real(vr), |r| r.config.integrator.reduction_cutoff_hz)
            }
            HYSTERESIS_RESTITUTION => runtime
                .map_or(self.parameters.real(vr), |r| r.config.rub.hysteresis_restitution.unwrap_or(0.0)),
            v if (UNBALANCE..UNBALANCE + 4).contains(&v) => runtime
                .and_then(|r| r.model.disks.iter().find(|d| d.name == WATCHED[(v - UNBALANCE) as usize]))
                .map_or(self.parameters.real(vr), |d| d.unbalance_kg_m),
            TIME_STEP | RUB_WINDOW => self.parameters.real(vr),
            v if (NODE_OUTPUTS..NODE_OUTPUTS + 18).contains(&v) => self.node_output(v),
            RUB_NORMAL_FORCE => rub.normal_force_n,
            RUB_FRICTION_FORCE => rub.friction_force_n,
            RUB_LPR_TORQUE => rub.lpr_torque_n_m,
            RUB_HPR_TORQUE => rub.hpr_torque_n_m,
            RUB_PENETRATION => rub.penetration_m,
            RUB_RADIAL_DISPLACEMENT => rub.radial_displacement_m,
            LPR_ANGLE => runtime.map_or(0.0, |r| r.dynamics.state.rotors.angle_rad[RotorId::Lpr.index()]),
            HPR_ANGLE => runtime.map_or(0.0, |r| r.dynamics.state.rotors.angle_rad[RotorId::Hpr.index()]),
            _ => f64::NAN,
        }
    }

    fn get_integer(&self, vr: ValueRef) -> i32 {
        match vr {
            RUB_STATE => self.rub_state(),
            NEWTON_ITERATIONS => self.runtime.as_ref().map_or(0, |r| r.dynamics.newton_iterations),
            _ => 0,
        }
    }

    fn get_boolean(&self, vr: ValueRef) -> bool {
        match vr {
            HPR_SPEED_FROM_RATIO => self.parameters.hpr_speed_from_ratio,
            REDUCED_ORDER_MODEL => self.runtime.as_ref().map_or(self.parameters.reduced_order_model, |r| {
                r.config.integrator.reduction == ReductionMethod::CraigBampton
            }),
            RUB_CONTACT => self.runtime.as_ref().is_some_and(|r| r.dynamics.rub.in_contact),
            _ => false,
        }
    }

    fn get_string(&self, vr: ValueRef) -> String {
        if vr == ROTOR_FILE { self.parameters.rotor_file.clone() } else { String::new() }
    }

    fn initialize(&mut self, start_time: f64, log: &mut dyn Log) -> Result<(), String> {
        let time_step = self.parameters.real(TIME_STEP);
        if time_step.is_nan() || time_step <= 0.0 {
            return Err(format!("time_step must be positive, got {time_step}"));
        }
        let runtime = self.build(&self.parameters, start_time)?;
        log.log(
            LogCategory::Events,
            &format!(
                "built the model of \"{}\": {} free DOFs ({}), speed ratio {}, internal step {time_step} s",
                self.parameters.rotor_file,
                runtime.model.dof_count(),
                runtime.newmark.coordinates().describe(),
                runtime.config.speed_ratio
            ),
        );
        self.runtime = Some(runtime);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, _log: &mut dyn Log) -> Result<(), StepFailure> {
        let parameters = self.parameters.clone();
        let runtime = self.runtime.as_mut().ok_or_else(|| StepFailure("the model is not built".into()))?;
        let lpr = self.inputs[0];
        let hpr =
            if parameters.hpr_speed_from_ratio { runtime.config.speed_ratio * lpr } else { self.inputs[1] };
        let speeds = [lpr, hpr];
        if [lpr, hpr].iter().any(|s| !s.is_finite()) {
            return Err(StepFailure(format!("the speed inputs are not finite: {speeds:?}")));
        }
        // Work on a copy: a failed step leaves the instance's state as it was.
        let mut dynamics = runtime.dynamics.clone();
        dynamics.state.time_s = time;
        if dynamics.state.rotors.speed_rad_s != speeds {
            // A new input applies from the start of the step; make the accelerations consistent.
            dynamics.state.rotors.speed_rad_s = speeds;
            dynamics.state.rotors.acceleration_rad_s2 = [0.0; 2];
            runtime.newmark.initialize(&mut dynamics.state).map_err(|e| StepFailure(e.to_string()))?;
        }
        let substeps = (step / parameters.real(TIME_STEP) - 1e-9).ceil().max(1.0) as usize;
        let h = step / substeps as f64;
        let clearance = runtime.config.rub.clearance_m;
        for k in 1..=substeps {
            let report = runtime
                .newmark
                .step(&mut dynamics.state, h, speeds)
                .map_err(|e| StepFailure(e.to_string()))?;
            dynamics.newton_iterations = report.iterations as i32;
            // The substep times are t + k h, not a running sum.
            dynamics.state.time_s = time + step * k as f64 / substeps as f64;
            if let Some(rub) = &runtime.newmark.forces().rub {
                dynamics.rub = RubOutputs {
                    normal_force_n: rub.normal_force_n,
                    friction_force_n: rub.friction_force_n,
                    lpr_torque_n_m: rub.torque_on_lpr_n_m,
                    hpr_torque_n_m: rub.torque_on_hpr_n_m,
                    penetration_m: rub.penetration_m,
                    radial_displacement_m: rub.radial_displacement_m,
                    in_contact: rub.in_contact,
                };
                if rub.in_contact {
                    dynamics.last_contact_s = dynamics.state.time_s;
                } else {
                    dynamics.last_gap_s = dynamics.state.time_s;
                }
                // Orbits a thousand clearances wide are a diverged integration, not a rotor.
                if rub.radial_displacement_m > 1e3 * clearance {
                    return Err(StepFailure(format!(
                        "the response diverged: relative radial displacement {:.3e} m at t = {}",
                        rub.radial_displacement_m, dynamics.state.time_s
                    )));
                }
            }
        }
        runtime.dynamics = dynamics;
        Ok(())
    }

    fn save(&self) -> SlaveState {
        SlaveState {
            parameters: self.parameters.clone(),
            inputs: self.inputs,
            dynamics: self.runtime.as_ref().map(|r| r.dynamics.clone()),
        }
    }

    /// All or nothing: on an error the instance keeps its parameters, inputs and model.
    fn restore(&mut self, saved: &SlaveState) -> Result<(), String> {
        let runtime = match &saved.dynamics {
            None => None,
            Some(dynamics) => {
                // Rebuild only if the model came from other parameters.
                let current = self.runtime.take_if(|r| r.parameters == saved.parameters);
                let reused = current.is_some();
                let mut runtime = match current {
                    Some(runtime) => runtime,
                    None => self.build(&saved.parameters, dynamics.state.time_s)?,
                };
                if let Err(reason) = runtime.newmark.check_state(&dynamics.state) {
                    if reused {
                        self.runtime = Some(runtime);
                    }
                    return Err(format!("the saved state belongs to a different model: {reason}"));
                }
                runtime.dynamics = dynamics.clone();
                Some(runtime)
            }
        };
        self.parameters = saved.parameters.clone();
        self.inputs = saved.inputs;
        self.runtime = runtime;
        Ok(())
    }

    fn serialize(state: &SlaveState) -> Vec<u8> {
        serial::write(state)
    }

    fn deserialize(bytes: &[u8]) -> Result<SlaveState, String> {
        serial::read(bytes)
    }
}

/// The byte layout of a [`SlaveState`] (little-endian, lengths before sequences).
mod serial {
    use super::{Dynamics, Parameters, RubOutputs, SlaveState};
    use crate::model::forces::RotorMotion;
    use crate::solve::newmark::State;

    struct Writer(Vec<u8>);

    impl Writer {
        fn f64(&mut self, v: f64) {
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        fn u32(&mut self, v: u32) {
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        fn bool(&mut self, v: bool) {
            self.0.push(u8::from(v));
        }
        fn f64s(&mut self, v: &[f64]) {
            self.u32(v.len() as u32);
            for x in v {
                self.f64(*x);
            }
        }
        fn text(&mut self, s: &str) {
            self.u32(s.len() as u32);
            self.0.extend_from_slice(s.as_bytes());
        }
    }

    struct Reader<'a> {
        bytes: &'a [u8],
        at: usize,
    }

    impl Reader<'_> {
        fn take(&mut self, n: usize) -> Result<&[u8], String> {
            let end = self
                .at
                .checked_add(n)
                .filter(|e| *e <= self.bytes.len())
                .ok_or("serialized state is truncated")?;
            let slice = &self.bytes[self.at..end];
            self.at = end;
            Ok(slice)
        }
        fn f64(&mut self) -> Result<f64, String> {
            Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
        }
        fn u32(&mut self) -> Result<u32, String> {
            Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
        }
        fn bool(&mut self) -> Result<bool, String> {
            Ok(self.take(1)?[0] != 0)
        }
        fn f64s(&mut self) -> Result<Vec<f64>, String> {
            let n = self.u32()? as usize;
            (0..n).map(|_| self.f64()).collect()
        }
        fn text(&mut self) -> Result<String, String> {
            let n = self.u32()? as usize;
            String::from_utf8(self.take(n)?.to_vec()).map_err(|_| "serialized state has invalid text".into())
        }
    }

    pub fn write(state: &SlaveState) -> Vec<u8> {
        let mut w = Writer(Vec::new());
        let p = &state.parameters;
        w.text(&p.rotor_file);
        w.u32(p.reals.len() as u32);
        for (vr, v) in &p.reals {
            w.u32(*vr);
            w.f64(*v);
        }
        w.bool(p.hpr_speed_from_ratio);
        w.bool(p.reduced_order_model);
        w.u32(p.set_by_master.len() as u32);
        for vr in &p.set_by_master {
            w.u32(*vr);
        }
        w.f64(state.inputs[0]);
        w.f64(state.inputs[1]);
        w.bool(state.dynamics.is_some());
        if let Some(d) = &state.dynamics {
            let s = &d.state;
            w.f64(s.time_s);
            w.f64s(&s.q);
            w.f64s(&s.v);
            w.f64s(&s.a);
            for r in 0..2 {
                w.f64(s.rotors.angle_rad[r]);
                w.f64(s.rotors.speed_rad_s[r]);
                w.f64(s.rotors.acceleration_rad_s2[r]);
            }
            w.bool(s.rub_approach_speed_m_s.is_some());
            w.f64(s.rub_approach_speed_m_s.unwrap_or(0.0));
            w.f64s(&s.nonlinear_forces);
            w.f64s(&s.newton_jacobian);
            w.u32(s.newton_fresh_steps);
            for (time, forces) in &s.force_history {
                w.f64(*time);
                w.f64s(forces);
            }
            let r = &d.rub;
            for v in [
                r.normal_force_n,
                r.friction_force_n,
                r.lpr_torque_n_m,
                r.hpr_torque_n_m,
                r.penetration_m,
                r.radial_displacement_m,
            ] {
                w.f64(v);
            }
            w.bool(r.in_contact);
            w.f64(d.last_contact_s);
            w.f64(d.last_gap_s);
            w.u32(d.newton_iterations as u32);
        }
        w.0
    }

    pub fn read(bytes: &[u8]) -> Result<SlaveState, String> {
        let mut r = Reader { bytes, at: 0 };
        let rotor_file = r.text()?;
        let count = r.u32()? as usize;
        let reals = (0..count).map(|_| Ok((r.u32()?, r.f64()?))).collect::<Result<Vec<_>, String>>()?;
        let hpr_speed_from_ratio = r.bool()?;
        let reduced_order_model = r.bool()?;
        let count = r.u32()? as usize;
        let set_by_master = (0..count).map(|_| r.u32()).collect::<Result<Vec<_>, String>>()?;
        let inputs = [r.f64()?, r.f64()?];
        let dynamics = if r.bool()? {
            let time_s = r.f64()?;
            let (q, v, a) = (r.f64s()?, r.f64s()?, r.f64s()?);
            let mut rotors = RotorMotion::default();
            for k in 0..2 {
                rotors.angle_rad[k] = r.f64()?;
                rotors.speed_rad_s[k] = r.f64()?;
                rotors.acceleration_rad_s2[k] = r.f64()?;
            }
            let has_approach = r.bool()?;
            let approach = r.f64()?;
            let nonlinear_forces = r.f64s()?;
            let newton_jacobian = r.f64s()?;
            let newton_fresh_steps = r.u32()?;
            let mut history = || -> Result<(f64, Vec<f64>), String> { Ok((r.f64()?, r.f64s()?)) };
            let force_history = [history()?, history()?];
            let mut rub = RubOutputs::default();
            for field in [
                &mut rub.normal_force_n,
                &mut rub.friction_force_n,
                &mut rub.lpr_torque_n_m,
                &mut rub.hpr_torque_n_m,
                &mut rub.penetration_m,
                &mut rub.radial_displacement_m,
            ] {
                *field = r.f64()?;
            }
            rub.in_contact = r.bool()?;
            let last_contact_s = r.f64()?;
            let last_gap_s = r.f64()?;
            let newton_iterations = r.u32()? as i32;
            if q.len() != v.len() || q.len() != a.len() {
                return Err("serialized state has inconsistent vector lengths".into());
            }
            Some(Dynamics {
                state: State {
                    time_s,
                    q,
                    v,
                    a,
                    rotors,
                    rub_approach_speed_m_s: has_approach.then_some(approach),
                    nonlinear_forces,
                    newton_jacobian,
                    newton_fresh_steps,
                    force_history,
                },
                rub,
                last_contact_s,
                last_gap_s,
                newton_iterations,
            })
        } else {
            None
        };
        if r.at != bytes.len() {
            return Err("serialized state has trailing bytes".into());
        }
        Ok(SlaveState {
            parameters: Parameters {
                rotor_file,
                reals,
                hpr_speed_from_ratio,
                reduced_order_model,
                set_by_master,
            },
            inputs,
            dynamics,
        })
    }
}

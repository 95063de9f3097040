//! The values the master set, parameters and inputs alike, checked against the variable table.
//!
//! [`Values::check`] is the one rule a value must pass: on fmi2Set* and again when a saved state
//! brings values back, so a restored state can hold nothing a setter would have refused;
//! [`Values::check_derivative`] is the rule for an input's time derivative
//! (fmi2SetRealInputDerivatives): with one, the input is a [`Ramp`] from the time it was last set.

use super::variables::{Causality, Kind, Table, ValueRef, Variability, Variable};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;

/// A value of one of the four FMI 2.0 types.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Real(_) => "Real",
            Value::Integer(_) => "Integer",
            Value::Boolean(_) => "Boolean",
            Value::String(_) => "String",
        }
    }

    pub fn as_real(&self) -> Option<f64> {
        if let Value::Real(v) = self { Some(*v) } else { None }
    }

    pub fn as_integer(&self) -> Option<i32> {
        if let Value::Integer(v) = self { Some(*v) } else { None }
    }

    pub fn as_boolean(&self) -> Option<bool> {
        if let Value::Boolean(v) = self { Some(*v) } else { None }
    }

    pub fn as_str(&self) -> Option<&str> {
        if let Value::String(v) = self { Some(v) } else { None }
    }
}

/// The values the master set (parameters and inputs), over the start values of the table, and the
/// ramps its input derivatives make of continuous Real inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    table: Arc<Table>,
    set: BTreeMap<ValueRef, Value>,
    ramps: BTreeMap<ValueRef, Ramp>,
}

/// An input with a first time derivative: `u(t) = u + rate (t − from_s)`, u its value, from the
/// time its value or its derivative was last set (so a master that sets both at every
/// communication point, or only once, or in either order, describes the same line).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ramp {
    /// du/dt, the input's unit per second.
    pub rate: f64,
    /// When the value or the rate was last set, s.
    pub from_s: f64,
}

impl Values {
    /// No value set: every variable at its start value.
    pub fn new(table: Arc<Table>) -> Values {
        Values { table, set: BTreeMap::new(), ramps: BTreeMap::new() }
    }

    /// The values in `set` over the start values, each checked as a setter would check it (and by
    /// `model_check`, the model's own rule).
    pub fn restored(
        table: Arc<Table>,
        set: BTreeMap<ValueRef, Value>,
        ramps: BTreeMap<ValueRef, Ramp>,
        model_check: impl Fn(ValueRef, &Value) -> Result<(), String>,
    ) -> Result<Values, String> {
        for (vr, ramp) in &ramps {
            let variable = table.find(*vr).ok_or_else(|| {
                format!("a derivative for value reference {vr}, which this FMU does not have")
            })?;
            Self::check_derivative(variable, ramp.rate)?;
            if !ramp.from_s.is_finite() {
                return Err(format!("the ramp of {} starts at a time that is not finite", variable.name));
            }
        }
        for (vr, value) in &set {
            let variable = table
                .find(*vr)
                .ok_or_else(|| format!("a value for value reference {vr}, which this FMU does not have"))?;
            if variable.causality == Causality::Output {
                return Err(format!("a value for the output {}", variable.name));
            }
            Self::check(variable, value, &model_check)?;
        }
        Ok(Values { table, set, ramps })
    }

    /// Whether `derivative` may be the first time derivative of `variable`: a continuous Real input,
    /// and a finite rate; the reason names the variable.
    pub fn check_derivative(variable: &Variable, derivative: f64) -> Result<(), String> {
        let continuous_real = matches!(variable.kind, Kind::Real { .. })
            && variable.causality == Causality::Input
            && variable.variability == Variability::Continuous;
        if !continuous_real {
            return Err(format!(
                "{} is not a continuous Real input: it has no input derivative",
                variable.name
            ));
        }
        if !derivative.is_finite() {
            return Err(format!("the derivative of {} must be finite, got {derivative}", variable.name));
        }
        Ok(())
    }

    /// Whether `value` fits `variable`: its type, a finite real within [min, max], an integer within
    /// its range, and the model's own rule; the reason names the variable.
    pub fn check(
        variable: &Variable,
        value: &Value,
        model_check: impl Fn(ValueRef, &Value) -> Result<(), String>,
    ) -> Result<(), String> {
        Self::fits(variable, value)
            .and_then(|()| model_check(variable.value_reference, value).map_err(|m| format!(": {m}")))
            .map_err(|m| format!("{}{m}", variable.name))
    }

    /// The table's rule; the reason follows the variable's name.
    fn fits(variable: &Variable, value: &Value) -> Result<(), String> {
        if variable.kind.type_name() != value.type_name() {
            return Err(format!(" is a {}, not a {}", variable.kind.type_name(), value.type_name()));
        }
        let outside = |v: f64, min: Option<f64>, max: Option<f64>| {
            min.is_some_and(|m| v < m) || max.is_some_and(|m| v > m)
        };
        let bound = |b: Option<f64>, none: &str| b.map_or(none.to_string(), |b| b.to_string());
        match (&variable.kind, value) {
            (Kind::Real { .. }, Value::Real(v)) if !v.is_finite() => Err(format!(" must be finite, got {v}")),
            (Kind::Real { min, max, .. }, Value::Real(v)) if outside(*v, *min, *max) => {
                Err(format!(" = {v} is out of its range [{}, {}]", bound(*min, "-inf"), bound(*max, "inf")))
            }
            (Kind::Integer { min, max, .. }, Value::Integer(v)) => {
                let (min, max) = (min.map(f64::from), max.map(f64::from));
                if outside(f64::from(*v), min, max) {
                    Err(format!(" = {v} is out of its range [{}, {}]", bound(min, "-inf"), bound(max, "inf")))
                } else {
                    Ok(())
                }
            }
            _ => Ok(()),
        }
    }

    /// The table the values are of.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// Records a value at time `time_s` (the caller checked it with [`Values::check`]); an input's
    /// ramp then starts from it.
    pub fn set(&mut self, vr: ValueRef, value: Value, time_s: f64) {
        self.set.insert(vr, value);
        if let Some(ramp) = self.ramps.get_mut(&vr) {
            ramp.from_s = time_s;
        }
    }

    /// Records the first time derivative of an input at time `time_s` (the caller checked it with
    /// [`Values::check_derivative`]): the input ramps from its value at that time, until a new rate
    /// (0 holds it again).
    pub fn set_derivative(&mut self, vr: ValueRef, rate: f64, time_s: f64) {
        self.ramps.insert(vr, Ramp { rate, from_s: time_s });
    }

    /// A Real input at time `time_s` and its rate: its value (held, rate 0), or its ramp's.
    pub fn input_at(&self, vr: ValueRef, time_s: f64) -> (f64, f64) {
        let value = self.real(vr);
        match self.ramps.get(&vr) {
            Some(ramp) => (value + ramp.rate * (time_s - ramp.from_s), ramp.rate),
            None => (value, 0.0),
        }
    }

    /// The ramps the master's derivatives made.
    pub fn ramps(&self) -> &BTreeMap<ValueRef, Ramp> {
        &self.ramps
    }

    /// Whether the master set `vr`.
    pub fn is_set(&self, vr: ValueRef) -> bool {
        self.set.contains_key(&vr)
    }

    /// The values the master set.
    pub fn set_values(&self) -> &BTreeMap<ValueRef, Value> {
        &self.set
    }

    /// The value set, or the start value; `None` for an output or an unknown reference.
    pub fn value(&self, vr: ValueRef) -> Option<Value> {
        if let Some(value) = self.set.get(&vr) {
            return Some(value.clone());
        }
        let variable = self.table.find(vr)?;
        match &variable.kind {
            Kind::Real { start, .. } => start.map(Value::Real),
            Kind::Integer { start, .. } => start.map(Value::Integer),
            Kind::Boolean { start } => start.map(Value::Boolean),
            Kind::String { start } => start.clone().map(Value::String),
        }
    }

    /// A Real's value (NaN when there is none: an output, or not a Real).
    pub fn real(&self, vr: ValueRef) -> f64 {
        self.value(vr).and_then(|v| v.as_real()).unwrap_or(f64::NAN)
    }

    /// A Boolean's value (false when there is none).
    pub fn boolean(&self, vr: ValueRef) -> bool {
        self.value(vr).and_then(|v| v.as_boolean()).unwrap_or(false)
    }

    /// A String's value (empty when there is none).
    pub fn string(&self, vr: ValueRef) -> String {
        self.value(vr).and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
    }
}

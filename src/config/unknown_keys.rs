//! Refusing keys the rotor file does not know.
//!
//! Most tables deny unknown keys through serde, but a table whose keys are partly flattened from
//! another struct (a bearing's coefficients) cannot: serde hands every key it does not recognise to
//! the flattened part, which ignores it. So the keys read are compared with the keys the parsed
//! configuration writes back: one written back for every key it took, defaults included, and a
//! key read but never written was not taken.

use super::{ConfigError, FieldError, RotorConfig};
use toml::Value;

/// Every key of `input` that `parsed` did not take, with its dotted path.
pub(super) fn check(input: &Value, parsed: &RotorConfig) -> Result<(), ConfigError> {
    let written = Value::try_from(parsed).expect("a configuration serializes");
    let mut errors = Vec::new();
    compare(input, &written, "", &mut errors);
    if errors.is_empty() { Ok(()) } else { Err(ConfigError::Invalid(errors)) }
}

fn compare(input: &Value, written: &Value, path: &str, errors: &mut Vec<FieldError>) {
    match (input, written) {
        (Value::Table(read), Value::Table(taken)) => {
            for (key, value) in read {
                let child = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
                match taken.get(key) {
                    Some(written) => compare(value, written, &child, errors),
                    None => {
                        let known: Vec<&str> = taken.keys().map(String::as_str).collect();
                        errors.push(FieldError {
                            field: child,
                            reason: format!("unknown key; the keys here are: {}", known.join(", ")),
                        });
                    }
                }
            }
        }
        (Value::Array(read), Value::Array(taken)) => {
            for (i, (value, written)) in read.iter().zip(taken).enumerate() {
                compare(value, written, &format!("{path}[{i}]"), errors);
            }
        }
        // A single `[rub]` table read as a list of one section.
        (Value::Table(_), Value::Array(taken)) if taken.len() == 1 => {
            compare(input, &taken[0], &format!("{path}[0]"), errors);
        }
        _ => {}
    }
}

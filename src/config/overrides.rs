//! Changing single values of a rotor configuration by their dotted path, as `--set key=value` on the
//! command line does: `rub.friction_coefficient=0.2`, `lpr.disks[1].unbalance_kg_m=2e-4`,
//! `rub.hysteresis_restitution=0.8`. The value is read as TOML (a number, a boolean, a quoted string)
//! and the result is validated like a file.
//!
//! ```
//! use rubsim::config::RotorConfig;
//! let rotor = RotorConfig::default_rotor().with_overrides(&["rub.friction_coefficient=0.2", "lpr.disks[1].unbalance_kg_m=2e-4"]).unwrap();
//! assert_eq!(rotor.rub.friction_coefficient, 0.2);
//! assert_eq!(rotor.lpr.disks[1].unbalance_kg_m, 2e-4);
//! assert!(RotorConfig::default_rotor().with_overrides(&["rub.clearance_m=-1"]).unwrap_err().to_string().contains("rub.clearance_m"));
//! ```

use super::{ConfigError, RotorConfig};
use toml::Value;

fn invalid(text: &str, reason: impl Into<String>) -> ConfigError {
    ConfigError::Invalid(vec![super::FieldError { field: text.to_string(), reason: reason.into() }])
}

/// One path segment: a key, optionally indexed (`disks[1]`).
fn segments(path: &str) -> Result<Vec<(String, Option<usize>)>, String> {
    path.split('.')
        .map(|part| match part.split_once('[') {
            None if !part.is_empty() => Ok((part.to_string(), None)),
            Some((key, rest)) if !key.is_empty() => {
                let index = rest.strip_suffix(']').and_then(|i| i.parse().ok());
                index.map(|i| (key.to_string(), Some(i))).ok_or_else(|| format!("bad index in `{part}`"))
            }
            _ => Err(format!("empty key in `{path}`")),
        })
        .collect()
}

impl RotorConfig {
    /// A copy with `key=value` overrides applied, then validated.
    pub fn with_overrides(&self, overrides: &[&str]) -> Result<RotorConfig, ConfigError> {
        let mut root = Value::try_from(self).expect("a configuration serializes");
        for text in overrides {
            let (path, raw) = text.split_once('=').ok_or_else(|| {
                invalid(text, "an override is key=value, e.g. rub.friction_coefficient=0.2")
            })?;
            let (path, raw) = (path.trim(), raw.trim());
            let value: Value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
                .ok()
                .and_then(|mut t| t.remove("v"))
                .or_else(|| Some(Value::String(raw.to_string())).filter(|_| !raw.is_empty()))
                .ok_or_else(|| invalid(path, "missing value"))?;
            let parts = segments(path).map_err(|reason| invalid(path, reason))?;
            let mut node = &mut root;
            for (i, (key, index)) in parts.iter().enumerate() {
                let last = i + 1 == parts.len();
                let table = node
                    .as_table_mut()
                    .ok_or_else(|| invalid(path, format!("`{key}` is not inside a table")))?;
                if last && index.is_none() {
                    table.insert(key.clone(), value.clone());
                    break;
                }
                let child =
                    table.get_mut(key).ok_or_else(|| invalid(path, format!("no key `{key}` here")))?;
                node = match index {
                    None => child,
                    Some(k) => {
                        let array = child
                            .as_array_mut()
                            .ok_or_else(|| invalid(path, format!("`{key}` is not a list")))?;
                        let length = array.len();
                        let item = array.get_mut(*k).ok_or_else(|| {
                            invalid(path, format!("`{key}` has {length} entries, no [{k}]"))
                        })?;
                        if last {
                            *item = value.clone();
                            break;
                        }
                        item
                    }
                };
            }
        }
        let config: RotorConfig =
            root.try_into().map_err(|e: toml::de::Error| ConfigError::Parse(e.to_string()))?;
        config.validate()?;
        Ok(config)
    }
}

//! Changing single values of a rotor configuration by their dotted path: `--set key=value` on the
//! command line and the FMU's parameters both come here, so both are applied and validated alike.
//!
//! A path is a chain of keys, each optionally indexed: `rub[0].friction_coefficient`,
//! `lpr.disks[1].unbalance_kg_m` (by position, 0-based), `lpr.disks[D1].unbalance_kg_m` (the entry
//! whose `name` is D1) or `disks[D1].unbalance_kg_m` (the disk named D1, on whichever rotor). A list
//! of one entry may go without its index: `rub.friction_coefficient` when there is one rub section.
//! An entry the file leaves unnamed goes by its default name (`rub[rub2]`, `disks[lpr-disk1]`), and
//! the result names it so. On the command line the value is read as TOML (a number, a boolean, a
//! quoted string; a bare word is taken as a string). The result is validated like a file.
//!
//! ```
//! use rubsim::config::RotorConfig;
//! let rotor = RotorConfig::default_rotor()
//!     .with_overrides(&["rub.friction_coefficient=0.2", "lpr.disks[D4].unbalance_kg_m=2e-4"])
//!     .unwrap();
//! assert_eq!(rotor.rub[0].friction_coefficient, 0.2);
//! assert_eq!(rotor.lpr.disks[1].unbalance_kg_m, 2e-4);
//! assert_eq!(rotor.value_at("lpr.disks[D4].unbalance_kg_m").unwrap().as_float(), Some(2e-4));
//! assert_eq!(rotor.value_at("disks[D4].unbalance_kg_m").unwrap().as_float(), Some(2e-4));
//! let error = RotorConfig::default_rotor().with_overrides(&["rub.clearance_m=-1"]).unwrap_err();
//! assert!(error.to_string().contains("rub[0].clearance_m"));
//! ```

use super::{ConfigError, FieldError, RotorConfig};
use toml::Value;

fn invalid(field: &str, reason: impl Into<String>) -> ConfigError {
    ConfigError::Invalid(vec![FieldError { field: field.to_string(), reason: reason.into() }])
}

/// How a path segment picks an entry of a list.
enum Index {
    Position(usize),
    Name(String),
}

/// The segments of a dotted path: a key, optionally indexed (`disks[1]`, `disks[D1]`).
fn segments(path: &str) -> Result<Vec<(String, Option<Index>)>, String> {
    path.split('.')
        .map(|part| match part.split_once('[') {
            None if !part.is_empty() => Ok((part.to_string(), None)),
            Some((key, rest)) if !key.is_empty() => {
                let inner = rest.strip_suffix(']').filter(|i| !i.is_empty() && !i.contains(['[', ']']));
                let index =
                    inner.map(|i| i.parse().map_or_else(|_| Index::Name(i.to_string()), Index::Position));
                index.map(|i| (key.to_string(), Some(i))).ok_or_else(|| format!("bad index in `{part}`"))
            }
            _ => Err(format!("empty key in `{path}`")),
        })
        .collect()
}

/// The entry of `list` that `index` picks.
fn entry<'a>(list: &'a mut [Value], key: &str, index: &Index) -> Result<&'a mut Value, String> {
    let length = list.len();
    match index {
        Index::Position(k) => {
            list.get_mut(*k).ok_or_else(|| format!("`{key}` has {length} entries, no [{k}]"))
        }
        Index::Name(name) => list
            .iter_mut()
            .find(|item| item.get("name").and_then(Value::as_str) == Some(name.as_str()))
            .ok_or_else(|| format!("`{key}` has no entry named \"{name}\"")),
    }
}

/// A path that starts `disks[<name>]` names the disk by its name on whichever rotor carries it:
/// the path from that rotor (`lpr.disks[<name>]…`).
fn on_its_rotor(root: &Value, path: &str) -> Result<String, ConfigError> {
    let Some(rest) = path.strip_prefix("disks[") else { return Ok(path.to_string()) };
    let name = rest.split(']').next().unwrap_or_default();
    let carries = |rotor: &str| {
        root.get(rotor)
            .and_then(|r| r.get("disks"))
            .and_then(Value::as_array)
            .is_some_and(|disks| disks.iter().any(|d| d.get("name").and_then(Value::as_str) == Some(name)))
    };
    match ["lpr", "hpr"].into_iter().find(|rotor| carries(rotor)) {
        Some(rotor) => Ok(format!("{rotor}.{path}")),
        None => Err(invalid(path, format!("neither rotor has a disk named \"{name}\""))),
    }
}

/// The value at `path` in a configuration tree, created (with `value`) when `value` is given and the
/// last key is absent.
fn walk<'a>(root: &'a mut Value, path: &str, value: Option<&Value>) -> Result<&'a mut Value, ConfigError> {
    let path = &on_its_rotor(root, path)?;
    let parts = segments(path).map_err(|reason| invalid(path, reason))?;
    let mut node = root;
    for (i, (key, index)) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        let table =
            node.as_table_mut().ok_or_else(|| invalid(path, format!("`{key}` is not inside a table")))?;
        if last
            && index.is_none()
            && let Some(value) = value
        {
            table.insert(key.clone(), value.clone());
        }
        let child = table.get_mut(key).ok_or_else(|| invalid(path, format!("no key `{key}` here")))?;
        node = match index {
            // A list of one entry (the default rotor's one rub section) may be named without an index.
            None if !last && child.as_array().is_some_and(|list| list.len() == 1) => {
                &mut child.as_array_mut().expect("a list")[0]
            }
            None if !last && child.is_array() => {
                let count = child.as_array().map_or(0, Vec::len);
                return Err(invalid(
                    path,
                    format!("`{key}` has {count} entries: pick one, {key}[0] or {key}[<name>]"),
                ));
            }
            None => child,
            Some(index) => {
                let list =
                    child.as_array_mut().ok_or_else(|| invalid(path, format!("`{key}` is not a list")))?;
                let item = entry(list, key, index).map_err(|reason| invalid(path, reason))?;
                if last && let Some(value) = value {
                    *item = value.clone();
                }
                item
            }
        };
    }
    Ok(node)
}

/// `key=value` read as a path and a TOML value.
fn parse_override(text: &str) -> Result<(String, Value), ConfigError> {
    let (path, raw) = text
        .split_once('=')
        .ok_or_else(|| invalid(text, "an override is key=value, e.g. rub.friction_coefficient=0.2"))?;
    let (path, raw) = (path.trim(), raw.trim());
    let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .or_else(|| Some(Value::String(raw.to_string())).filter(|_| !raw.is_empty()))
        .ok_or_else(|| invalid(path, "missing value"))?;
    Ok((path.to_string(), value))
}

impl RotorConfig {
    /// A copy with `key=value` overrides applied, then validated.
    pub fn with_overrides(&self, overrides: &[&str]) -> Result<RotorConfig, ConfigError> {
        let values = overrides.iter().map(|text| parse_override(text)).collect::<Result<Vec<_>, _>>()?;
        self.with_values(values.iter().map(|(path, value)| (path.as_str(), value.clone())))
    }

    /// A copy with the value at each dotted path replaced, then validated.
    pub fn with_values<'a>(
        &self,
        values: impl IntoIterator<Item = (&'a str, Value)>,
    ) -> Result<RotorConfig, ConfigError> {
        let mut root = Value::try_from(self.with_default_names()).expect("a configuration serializes");
        for (path, value) in values {
            walk(&mut root, path, Some(&value))?;
        }
        let config: RotorConfig =
            root.clone().try_into().map_err(|e: toml::de::Error| ConfigError::Parse(e.to_string()))?;
        super::unknown_keys::check(&root, &config)?;
        config.validate()?;
        Ok(config)
    }

    /// The value at a dotted path, as the rotor file would hold it.
    pub fn value_at(&self, path: &str) -> Result<Value, ConfigError> {
        let mut root = Value::try_from(self.with_default_names()).expect("a configuration serializes");
        walk(&mut root, path, None).cloned()
    }
}

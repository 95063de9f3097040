//! Which rotor file an instance reads: `rotor_file` is either an absolute path or a plain file name in
//! the FMU's `resources/`, never a path in the master's working directory (where a stray
//! `default.toml` would silently replace the FMU's rotor). The log says which file was read.

use crate::config::RotorConfig;
use std::path::{Component, Path, PathBuf};

/// The name the FMU ships its rotor under, and the rotor built in for when the master gives no
/// resource location.
pub const DEFAULT_NAME: &str = "default.toml";

/// Whether `name` can name a rotor file: an absolute path, or a relative one that stays inside
/// `resources/` (no `..`).
pub fn check_name(name: &str) -> Result<(), String> {
    if name.trim().is_empty() {
        return Err("is empty: give a file name in the FMU's resources/ or an absolute path".into());
    }
    let path = Path::new(name);
    if !path.is_absolute()
        && !path.components().all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
    {
        return Err(format!(
            "\"{name}\" is relative and leaves the FMU's resources/: give a file name in resources/ or an absolute path"
        ));
    }
    Ok(())
}

/// Reads the rotor file `name`; returns it with where it came from, for the log.
pub fn load(resources: Option<&Path>, name: &str) -> Result<(RotorConfig, String), String> {
    check_name(name).map_err(|m| format!("rotor_file {m}"))?;
    let path = PathBuf::from(name);
    let read = |path: &Path| {
        RotorConfig::from_file(path)
            .map(|config| (config, path.display().to_string()))
            .map_err(|e| e.to_string())
    };
    if path.is_absolute() {
        return read(&path);
    }
    match resources {
        Some(dir) if dir.join(&path).exists() => read(&dir.join(&path)),
        Some(dir) if name == DEFAULT_NAME => Ok((
            RotorConfig::default_rotor(),
            format!("the built-in default rotor ({} has no {DEFAULT_NAME})", dir.display()),
        )),
        Some(dir) => Err(format!(
            "rotor file \"{name}\" is not in the FMU's resources directory {}; give an absolute path for a file \
             elsewhere",
            dir.display()
        )),
        None if name == DEFAULT_NAME => Ok((
            RotorConfig::default_rotor(),
            "the built-in default rotor (the master gave no resource location)".into(),
        )),
        None => Err(format!(
            "rotor file \"{name}\" is relative, but the master gave no resource location to look for it in; give an \
             absolute path"
        )),
    }
}

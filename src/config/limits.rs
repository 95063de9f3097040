//! The accepted range of every bounded value of a rotor file: the one rule that the rotor-file
//! validation, the `--set` overrides and the FMU's parameters all apply (the FMU's variable table
//! takes its `min` and `max` from here).
//!
//! The bounds are wide: they admit any rotor an engineer could build and refuse what no rotor has
//! (a 1e308 kg disk, a coating stiffer than diamond), whose arithmetic would overflow or mislead
//! further down (a "mass matrix not positive definite" message instead of the culprit).
//!
//! ```
//! use rubsim::config::limits;
//! let friction = limits::range_of("rub.friction_coefficient").unwrap();
//! assert!(friction.contains(0.1) && !friction.contains(-0.1));
//! // List indices and the rotor, material or section name do not matter:
//! assert_eq!(limits::range_of("hpr.disks[1].unbalance_kg_m"), limits::range_of("lpr.disks[0].unbalance_kg_m"));
//! assert!(limits::range_of("materials.steel.density_kg_m3").is_some());
//! ```

use std::fmt;

/// A closed interval of accepted values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    const fn new(min: f64, max: f64) -> Range {
        Range { min, max }
    }

    /// Whether `value` lies in [min, max] (NaN never does).
    pub fn contains(&self, value: f64) -> bool {
        value >= self.min && value <= self.max
    }
}

impl fmt::Display for Range {
    /// `[0, 1e5]`, `[0.5, 1]`, `[1e-7, 0.01]`: plain where that is short, else in exponent form.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let short = |v: f64| {
            if v == 0.0 || v.is_infinite() || (1e-3..1e4).contains(&v.abs()) {
                format!("{v}")
            } else {
                format!("{v:e}")
            }
        };
        write!(f, "[{}, {}]", short(self.min), short(self.max))
    }
}

/// The largest rotor speed the model accepts, rpm: far above any aero-engine spool (large turbofans'
/// HP spools turn at 10 000–20 000 rpm, small turboshafts' at up to about 50 000 rpm), so a larger
/// value is a typing error; the command line and the FMU's speed inputs both hold to it.
pub const MAX_SPEED_RPM: f64 = 100_000.0;

/// [`MAX_SPEED_RPM`] in rad/s.
pub const MAX_SPEED_RAD_S: f64 = MAX_SPEED_RPM * std::f64::consts::PI / 30.0;

/// Elastic moduli, Pa: from soft polymers to diamond.
const MODULUS_PA: Range = Range::new(1.0e6, 1.2e12);
/// Lengths along or across the shaft, m.
const LENGTH_M: Range = Range::new(1.0e-6, 100.0);
const DIAMETER_M: Range = Range::new(0.0, 10.0);
/// A shaft at least 0.1 mm thick.
const OUTER_DIAMETER_M: Range = Range::new(1.0e-4, 10.0);
/// Disk mass, kg, and inertias, kg·m².
const MASS_KG: Range = Range::new(0.0, 1.0e5);
const INERTIA_KG_M2: Range = Range::new(0.0, 1.0e5);
/// Support stiffness, N/m (up to what stands in for a rigid pin), and damping, N·s/m.
const STIFFNESS_N_M: Range = Range::new(0.0, 1.0e15);
const DAMPING_N_S_M: Range = Range::new(0.0, 1.0e8);
const CROSS_STIFFNESS_N_M: Range = Range::new(-1.0e15, 1.0e15);
const CROSS_DAMPING_N_S_M: Range = Range::new(-1.0e8, 1.0e8);

/// Every bounded key, with list indices and the rotor, material or section names dropped (see
/// [`range_of`]).
const RANGES: &[(&str, Range)] = &[
    ("speed_ratio", Range::new(-10.0, 10.0)),
    ("materials.youngs_modulus_pa", MODULUS_PA),
    // Lithium to osmium, kg/m³.
    ("materials.density_kg_m3", Range::new(100.0, 2.5e4)),
    ("damping.mass_proportional_1_s", Range::new(0.0, 1.0e4)),
    // β ω / 2 is the damping ratio at ω: 1e-2 s overdamps every mode above 32 Hz.
    ("damping.stiffness_proportional_s", Range::new(0.0, 1.0e-2)),
    ("damping.modal.up_to_hz", Range::new(1.0e-3, 1.0e6)),
    // ζ = 1 is critical damping: beyond it a mode does not vibrate.
    ("damping.modal.damping_ratio", Range::new(0.0, 1.0)),
    ("start_z_m", Range::new(-100.0, 100.0)),
    ("sections.length_m", LENGTH_M),
    ("sections.outer_diameter_m", OUTER_DIAMETER_M),
    ("sections.inner_diameter_m", DIAMETER_M),
    ("disks.mass_kg", MASS_KG),
    ("disks.polar_inertia_kg_m2", INERTIA_KG_M2),
    ("disks.diametral_inertia_kg_m2", INERTIA_KG_M2),
    ("disks.unbalance_kg_m", Range::new(0.0, 1.0)),
    // The coefficients of every linear support (bearings, pedestals, inter-shaft bearings: see
    // `normalized`); cross-coupled ones take either sign.
    ("bearings.stiffness_xx_n_m", STIFFNESS_N_M),
    ("bearings.stiffness_yy_n_m", STIFFNESS_N_M),
    ("bearings.stiffness_xy_n_m", CROSS_STIFFNESS_N_M),
    ("bearings.stiffness_yx_n_m", CROSS_STIFFNESS_N_M),
    ("bearings.damping_xx_n_s_m", DAMPING_N_S_M),
    ("bearings.damping_yy_n_s_m", DAMPING_N_S_M),
    ("bearings.damping_xy_n_s_m", CROSS_DAMPING_N_S_M),
    ("bearings.damping_yx_n_s_m", CROSS_DAMPING_N_S_M),
    ("bearings.speeds_rpm", Range::new(0.0, MAX_SPEED_RPM)),
    ("bearings.pedestal.mass_kg", MASS_KG),
    ("inter_shaft_bearings.radial_clearance_m", Range::new(0.0, 1.0e-2)),
    ("bearings.squeeze_film_damper.radius_m", LENGTH_M),
    ("bearings.squeeze_film_damper.land_length_m", LENGTH_M),
    ("bearings.squeeze_film_damper.clearance_m", Range::new(1.0e-6, 1.0e-2)),
    // From a light oil at high temperature to a heavy one cold, Pa·s.
    ("bearings.squeeze_film_damper.viscosity_pa_s", Range::new(1.0e-4, 10.0)),
    // Below 1: on the housing the film model does not hold.
    ("bearings.squeeze_film_damper.modal_eccentricity_ratio", Range::new(0.0, 0.95)),
    ("drive.stiffness_n_m_rad", Range::new(1.0e-3, 1.0e12)),
    ("drive.damping_n_m_s_rad", Range::new(0.0, 1.0e8)),
    ("rub.clearance_m", Range::new(1.0e-7, 1.0e-2)),
    ("rub.seal_radius_m", Range::new(1.0e-3, 10.0)),
    ("rub.seal_length_m", LENGTH_M),
    ("rub.seal_youngs_modulus_pa", MODULUS_PA),
    ("rub.coating_youngs_modulus_pa", MODULUS_PA),
    ("rub.friction_coefficient", Range::new(0.0, 2.0)),
    ("rub.modal_penetration_m", Range::new(0.0, 1.0e-2)),
    ("rub.friction_regularisation_m_s", Range::new(1.0e-9, 10.0)),
    // 1 is elastic (no hysteresis), 0 perfectly plastic.
    ("rub.hysteresis_restitution", Range::new(0.0, 1.0)),
    ("rub.penetration_limit_m", Range::new(1.0e-6, 1.0e-2)),
    // Linear N/m or Hertzian N/m^n: from a soft elastomer ring to a rigid stop.
    ("rub.contact_stiffness", Range::new(1.0, 1.0e18)),
    ("rub.contact_exponent", Range::new(1.0, 3.0)),
    ("rub.casing.mass_kg", MASS_KG),
    ("rub.casing.stiffness_n_m", STIFFNESS_N_M),
    ("rub.casing.damping_n_s_m", DAMPING_N_S_M),
    // Below 1/2 the scheme is unstable.
    ("integrator.newmark_gamma", Range::new(0.5, 1.0)),
    // Unconditionally stable needs 2β ≥ γ ≥ 1/2 (checked as a pair): β ≥ 1/4.
    ("integrator.newmark_beta", Range::new(0.25, 0.5)),
    ("integrator.newton_tolerance", Range::new(1.0e-15, 0.1)),
    ("integrator.newton_max_iterations", Range::new(1.0, 1000.0)),
    // inf keeps every mode.
    ("integrator.reduction_cutoff_hz", Range::new(1.0, f64::INFINITY)),
];

/// The accepted range of the value at a dotted rotor-file path (`rub.friction_coefficient`,
/// `lpr.disks[1].mass_kg`, `materials.steel.youngs_modulus_pa`), or `None` for an unbounded or
/// non-numeric key.
pub fn range_of(path: &str) -> Option<Range> {
    let key = normalized(path);
    RANGES.iter().find(|(k, _)| *k == key).map(|(_, range)| *range)
}

/// The path with list indices and the rotor (`lpr.`, `hpr.`) and material names removed; a
/// pedestal's or an inter-shaft bearing's coefficient has the range of a bearing's.
fn normalized(path: &str) -> String {
    let mut parts: Vec<&str> = path.split('.').map(|part| part.split('[').next().unwrap_or(part)).collect();
    match parts.first() {
        Some(&"lpr") | Some(&"hpr") => {
            parts.remove(0);
        }
        Some(&"materials") if parts.len() == 3 => {
            parts.remove(1);
        }
        _ => {}
    }
    let coefficient = |key: &str| key.starts_with("stiffness_") || key.starts_with("damping_");
    match parts.as_slice() {
        ["bearings", "pedestal", key] | ["inter_shaft_bearings", key] if coefficient(key) => {
            format!("bearings.{key}")
        }
        _ => parts.join("."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_a_key_of_a_rotor_file_of_the_repository_or_an_optional_one() {
        // The keys no rotor file of the repository sets.
        let optional = ["drive.stiffness_n_m_rad", "drive.damping_n_m_s_rad"];
        let mut present = Vec::new();
        let repository = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for dir in ["rotors", "tests/data/topology"] {
            for entry in std::fs::read_dir(repository.join(dir)).unwrap() {
                let path = entry.unwrap().path();
                if path.extension().is_some_and(|e| e == "toml") {
                    let rotor = crate::config::RotorConfig::from_file(&path).unwrap();
                    collect(&toml::Value::try_from(rotor).unwrap(), "", &mut present);
                }
            }
        }
        for (key, range) in RANGES {
            assert!(range.min <= range.max, "{key}");
            assert!(
                optional.contains(key) || present.iter().any(|p| normalized(p) == *key),
                "{key} is not a key of the default rotor file"
            );
        }
    }

    fn collect(value: &toml::Value, prefix: &str, out: &mut Vec<String>) {
        match value {
            toml::Value::Table(table) => {
                for (key, child) in table {
                    let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
                    collect(child, &path, out);
                }
            }
            toml::Value::Array(items) => {
                for (i, child) in items.iter().enumerate() {
                    collect(child, &format!("{prefix}[{i}]"), out);
                }
            }
            _ => out.push(prefix.to_string()),
        }
    }
}

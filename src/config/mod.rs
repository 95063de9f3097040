//! The rotor configuration: one TOML file describes the whole dual rotor.
//!
//! The types here mirror the file one to one (serde, unknown keys rejected). Nothing is trusted until
//! [`RotorConfig::validate`] has run: it checks every value and every position against the mesh and
//! reports each problem with the path of the field and the reason. [`RotorConfig::from_toml_str`] and
//! [`RotorConfig::from_file`] parse *and* validate, so a `RotorConfig` obtained through them is sound.
//!
//! The default rotor (`rotors/default.toml`, the project's PROPOSAL parameter set) is embedded:
//! [`RotorConfig::default_rotor`].
//!
//! ```
//! let rotor = rubsim::config::RotorConfig::default_rotor();
//! assert_eq!(rotor.speed_ratio, Some(-1.2));
//! assert_eq!(rotor.lpr.node_positions_m().len(), 21);
//!
//! let err = rubsim::config::RotorConfig::from_toml_str(
//!     &rubsim::config::DEFAULT_ROTOR_TOML.replace("clearance_m = 1.2e-4", "clearance_m = -1.0"),
//! )
//! .unwrap_err();
//! assert!(err.to_string().contains("rub[0].clearance_m"));
//! ```

pub mod limits;
mod mesh;
mod overrides;
mod rub;
mod supports;
mod unknown_keys;
mod validate;

pub use rub::{CasingConfig, NormalLaw, RubConfig, RubKind};
pub use supports::{
    BearingConfig, Coefficient, Coefficients, FilmKind, InterShaftBearingConfig, PedestalConfig,
    SqueezeFilmConfig,
};

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;

/// The default rotor file, shipped in the repository as `rotors/default.toml`.
pub const DEFAULT_ROTOR_TOML: &str = include_str!("../../rotors/default.toml");

/// The whole rotor: one shaft (the LPR) or two.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorConfig {
    /// Free text shown in reports.
    #[serde(default)]
    pub title: String,
    /// Signed ratio Ω_H / Ω_L; negative for counter-rotation (docs/physics.md section 1). Required
    /// with an HPR, absent without.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_ratio: Option<f64>,
    /// Materials by name, referred to by the shaft sections.
    pub materials: BTreeMap<String, MaterialConfig>,
    /// Rayleigh damping of the shaft structure.
    #[serde(default)]
    pub damping: DampingConfig,
    /// Low-pressure rotor (inner shaft), or the single rotor.
    pub lpr: ShaftConfig,
    /// High-pressure rotor (outer, hollow shaft); absent for a single rotor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hpr: Option<ShaftConfig>,
    /// Bearings between an LPR node and an HPR node.
    #[serde(default)]
    pub inter_shaft_bearings: Vec<InterShaftBearingConfig>,
    /// Rub sections, rotor–rotor or rotor–stator, any number (`[[rub]]`; a single `[rub]` table is
    /// one section).
    #[serde(default, deserialize_with = "rub::one_or_many")]
    pub rub: Vec<RubConfig>,
    /// Couplings of the time response.
    #[serde(default)]
    pub dynamics: DynamicsConfig,
    /// Settings of the Newmark-β time integration.
    #[serde(default)]
    pub integrator: IntegratorConfig,
}

/// Isotropic linear elastic material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialConfig {
    pub youngs_modulus_pa: f64,
    pub density_kg_m3: f64,
    pub poisson_ratio: f64,
}

/// Rayleigh damping: C = α M + β K, with K the shaft elements' (bearings and disks excluded; the
/// default) or the whole structure's; disks included in M.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingConfig {
    /// α in C = α M + β K, 1/s.
    #[serde(default)]
    pub mass_proportional_1_s: f64,
    /// β in C = α M + β K, s.
    #[serde(default)]
    pub stiffness_proportional_s: f64,
    /// The K that β multiplies: the shaft elements' alone (the default), or the whole assembled K,
    /// supports included (bearings, pedestals, inter-shaft bearings, casing rings, drive springs).
    #[serde(default)]
    pub stiffness_proportional_on: RayleighStiffness,
    /// Modal damping ratios (`[[damping.modal]]`), in ascending frequency bands: each mode of the
    /// undamped, non-rotating structure takes the ratio of the first band its natural frequency lies
    /// in, and modes above the last band none. They add to the Rayleigh and support damping
    /// (docs/physics.md section 3).
    #[serde(default)]
    pub modal: Vec<ModalDampingBand>,
}

/// The damping ratio of the modes up to a natural frequency (and above the band before).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModalDampingBand {
    /// The band's top natural frequency, Hz (the structure's undamped modes at rest).
    pub up_to_hz: f64,
    /// ζ of every mode in the band.
    pub damping_ratio: f64,
}

/// What the stiffness-proportional Rayleigh damping β K acts on: both readings of "C = β K" are in use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RayleighStiffness {
    /// K of the shaft elements alone.
    #[default]
    Shafts,
    /// The whole assembled K; a speed-dependent bearing adds β K(Ω) at each speed.
    Structure,
}

/// One rotor: its mesh (sections), disks, bearings and torsional drive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftConfig {
    /// Axial position of the rotor's first node, m.
    #[serde(default)]
    pub start_z_m: f64,
    /// Uniform shaft sections from front to rear; each is cut into `elements` equal elements.
    pub sections: Vec<SectionConfig>,
    #[serde(default)]
    pub disks: Vec<DiskConfig>,
    #[serde(default)]
    pub bearings: Vec<BearingConfig>,
    /// Torsional boundary condition (docs/physics.md sections 2.4 and 3).
    pub drive: DriveConfig,
}

/// A uniform (cylindrical or tubular) shaft section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionConfig {
    pub length_m: f64,
    pub outer_diameter_m: f64,
    #[serde(default)]
    pub inner_diameter_m: f64,
    /// Number of equal Timoshenko elements in this section.
    pub elements: usize,
    /// Name of an entry of `[materials]`.
    pub material: String,
}

/// A rigid disk lumped at a node, with its unbalance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskConfig {
    /// Name used in reports and outputs; defaults to "<rotor>-disk<i>".
    #[serde(default)]
    pub name: String,
    /// 1-based node number within the rotor (give this or `z_m`).
    #[serde(default)]
    pub node: Option<usize>,
    /// Axial position, m; must fall on a node (give this or `node`).
    #[serde(default)]
    pub z_m: Option<f64>,
    pub mass_kg: f64,
    pub polar_inertia_kg_m2: f64,
    pub diametral_inertia_kg_m2: f64,
    /// Unbalance magnitude m·e, kg·m.
    #[serde(default)]
    pub unbalance_kg_m: f64,
    /// Angular position of the unbalance at t = 0, degrees, measured from +x about +z (for both rotors,
    /// whatever their sense of spin).
    #[serde(default)]
    pub unbalance_phase_deg: f64,
}

/// How the torsion angle of one node is tied to the drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DriveKind {
    /// θz = 0 at the node: ideal constant-speed drive (the DOF is removed).
    Fixed,
    /// A torsional spring–damper between the node and the ideal drive.
    Spring,
    /// No torsional restraint: the rotor has a torsional rigid-body mode.
    Free,
}

/// Torsional drive condition of a rotor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveConfig {
    #[serde(default)]
    pub node: Option<usize>,
    #[serde(default)]
    pub z_m: Option<f64>,
    pub kind: DriveKind,
    /// Only for `kind = "spring"`, N·m/rad.
    #[serde(default)]
    pub stiffness_n_m_rad: Option<f64>,
    /// Only for `kind = "spring"`, N·m·s/rad.
    #[serde(default)]
    pub damping_n_m_s_rad: Option<f64>,
}

/// Couplings of the time response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsConfig {
    /// Include the torque T_z = m e (ẍ sin ψ − ÿ cos ψ) of each unbalance on its disk's twist
    /// (docs/physics.md section 4): lateral vibration then drives torsion even without rub.
    #[serde(default = "default_true")]
    pub unbalance_torque: bool,
}

fn default_true() -> bool {
    true
}

impl Default for DynamicsConfig {
    fn default() -> Self {
        DynamicsConfig { unbalance_torque: true }
    }
}

/// Newmark-β with Newton iterations (docs/physics.md section 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorConfig {
    /// γ; 1/2 gives second order without numerical damping.
    #[serde(default = "default_gamma")]
    pub newmark_gamma: f64,
    /// β; 1/4 (average acceleration) is unconditionally stable.
    #[serde(default = "default_beta")]
    pub newmark_beta: f64,
    /// Newton stops when ‖Δa‖ ≤ tolerance · (1 + ‖a_n‖), a_n the acceleration at the step's start.
    #[serde(default = "default_newton_tolerance")]
    pub newton_tolerance: f64,
    /// A step that needs more Newton iterations fails with an error.
    #[serde(default = "default_newton_iterations")]
    pub newton_max_iterations: usize,
    /// The model the time response runs on: the full finite-element model, or its Craig–Bampton
    /// reduction (x, y, θz of the disk and rub nodes kept physical).
    #[serde(default)]
    pub reduction: ReductionMethod,
    /// Highest fixed-interface mode the reduction keeps, Hz (unused by the full model).
    #[serde(default = "default_reduction_cutoff")]
    pub reduction_cutoff_hz: f64,
}

/// The model a time response runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReductionMethod {
    /// Every free DOF.
    #[default]
    Full,
    /// Craig–Bampton: boundary DOFs physical plus fixed-interface modes up to the cutoff.
    CraigBampton,
}

fn default_gamma() -> f64 {
    0.5
}
fn default_beta() -> f64 {
    0.25
}
fn default_newton_tolerance() -> f64 {
    1e-9
}
fn default_newton_iterations() -> usize {
    50
}
/// PROPOSAL: 2 kHz, about 15 times the highest running frequency of the default rotor (6500 rpm
/// of the HPR is 130 Hz); measured by `rubsim bench`.
fn default_reduction_cutoff() -> f64 {
    2000.0
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        IntegratorConfig {
            newmark_gamma: default_gamma(),
            newmark_beta: default_beta(),
            newton_tolerance: default_newton_tolerance(),
            newton_max_iterations: default_newton_iterations(),
            reduction: ReductionMethod::Full,
            reduction_cutoff_hz: default_reduction_cutoff(),
        }
    }
}

/// Which of the two rotors (`"lpr"` or `"hpr"` in a rotor file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotorId {
    Lpr,
    Hpr,
}

impl RotorId {
    pub const BOTH: [RotorId; 2] = [RotorId::Lpr, RotorId::Hpr];

    /// Index in per-rotor arrays: 0 for the LPR, 1 for the HPR.
    pub fn index(self) -> usize {
        match self {
            RotorId::Lpr => 0,
            RotorId::Hpr => 1,
        }
    }

    /// Short name used in tables: "LPR" or "HPR".
    pub fn name(self) -> &'static str {
        match self {
            RotorId::Lpr => "LPR",
            RotorId::Hpr => "HPR",
        }
    }

    /// Prefix of node labels: L1, L2, … and H1, H2, ….
    pub fn node_prefix(self) -> char {
        match self {
            RotorId::Lpr => 'L',
            RotorId::Hpr => 'H',
        }
    }

    /// Key of the rotor in the configuration file.
    pub fn key(self) -> &'static str {
        match self {
            RotorId::Lpr => "lpr",
            RotorId::Hpr => "hpr",
        }
    }
}

impl fmt::Display for RotorId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One problem in a configuration: the dotted path of the field and why it is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    pub field: String,
    pub reason: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.reason)
    }
}

/// Why a configuration could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum ConfigError {
    /// The file could not be read.
    Io { path: String, reason: String },
    /// Not valid TOML, a wrong type, a missing or an unknown key (the message names the key and line).
    Parse(String),
    /// Well-formed but physically or geometrically invalid values, all of them.
    Invalid(Vec<FieldError>),
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::Io { path, reason } => write!(f, "cannot read rotor file {path}: {reason}"),
            ConfigError::Parse(message) => write!(f, "invalid rotor file: {}", message.trim_end()),
            ConfigError::Invalid(errors) => {
                write!(f, "invalid rotor configuration:")?;
                for error in errors {
                    write!(f, "\n  {error}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for ConfigError {}

/// The largest rotor file read, bytes: far more than any mesh needs (a rotor file lists sections,
/// not elements).
pub const MAX_ROTOR_FILE_BYTES: u64 = 4 << 20;

/// The text of a rotor file, refusing what is not a regular file or is too large.
fn read_rotor_file(path: &Path) -> Result<String, ConfigError> {
    use std::io::Read;
    let fail = |reason: String| ConfigError::Io { path: path.display().to_string(), reason };
    // Ask before opening: opening a FIFO blocks until a writer comes.
    let metadata = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if !metadata.is_file() {
        return Err(fail("not a regular file".into()));
    }
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    // What was opened (a path can change between the two looks).
    if !file.metadata().is_ok_and(|m| m.is_file()) {
        return Err(fail("not a regular file".into()));
    }
    let mut bytes = Vec::new();
    file.take(MAX_ROTOR_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(|e| fail(e.to_string()))?;
    if bytes.len() as u64 > MAX_ROTOR_FILE_BYTES {
        return Err(fail(format!("larger than {MAX_ROTOR_FILE_BYTES} bytes: not a rotor file")));
    }
    String::from_utf8(bytes).map_err(|_| fail("not UTF-8 text".into()))
}

impl RotorConfig {
    /// The embedded default rotor (`rotors/default.toml`).
    pub fn default_rotor() -> RotorConfig {
        Self::from_toml_str(DEFAULT_ROTOR_TOML).expect("the embedded default rotor is valid")
    }

    /// Parses and validates a rotor file's text.
    pub fn from_toml_str(text: &str) -> Result<RotorConfig, ConfigError> {
        let config: RotorConfig = toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        // Parsed again as a tree for the keys (the typed parse above is the one whose errors give lines).
        let keys: toml::Value = toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        unknown_keys::check(&keys, &config)?;
        config.validate()?;
        Ok(config)
    }

    /// Reads, parses and validates a rotor file: a regular file (not a FIFO or a device, which
    /// could block or never end) of at most [`MAX_ROTOR_FILE_BYTES`].
    pub fn from_file(path: &Path) -> Result<RotorConfig, ConfigError> {
        Self::from_toml_str(&read_rotor_file(path)?)
    }

    /// The configuration as TOML text (round-trips through [`RotorConfig::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a rotor configuration always serializes")
    }

    /// Checks every value; returns all problems at once.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let errors = validate::check(self);
        if errors.is_empty() { Ok(()) } else { Err(ConfigError::Invalid(errors)) }
    }

    /// What is legal but likely a mistake (a rotor without bearings), each naming its field: the
    /// command line prints them, the FMU logs them as warnings.
    pub fn warnings(&self) -> Vec<FieldError> {
        validate::warnings(self)
    }

    /// The rotors present: the LPR, and the HPR when there is one.
    pub fn rotors(&self) -> Vec<RotorId> {
        RotorId::BOTH.into_iter().filter(|&rotor| self.shaft(rotor).is_some()).collect()
    }

    /// The configuration of one rotor (`None` for an absent HPR).
    pub fn shaft(&self, rotor: RotorId) -> Option<&ShaftConfig> {
        match rotor {
            RotorId::Lpr => Some(&self.lpr),
            RotorId::Hpr => self.hpr.as_ref(),
        }
    }

    /// Ω_H / Ω_L (0 for a single rotor: no HPR turns).
    pub fn speed_ratio(&self) -> f64 {
        self.speed_ratio.unwrap_or(0.0)
    }

    /// The name of disk `index` of `rotor`: as given, or "<rotor>-disk<i>" (1-based).
    pub fn disk_name(&self, rotor: RotorId, index: usize) -> String {
        let shaft = self.shaft(rotor).expect("a disk of a present rotor");
        named(&shaft.disks[index].name, || format!("{}-disk{}", rotor.key(), index + 1))
    }

    /// The name of bearing `index` of `rotor`: as given, or "<rotor>-bearing<i>" (1-based).
    pub fn bearing_name(&self, rotor: RotorId, index: usize) -> String {
        let shaft = self.shaft(rotor).expect("a bearing of a present rotor");
        named(&shaft.bearings[index].name, || format!("{}-bearing{}", rotor.key(), index + 1))
    }

    /// The name of inter-shaft bearing `index`: as given, or "inter-shaft<i>" (1-based).
    pub fn inter_shaft_bearing_name(&self, index: usize) -> String {
        named(&self.inter_shaft_bearings[index].name, || format!("inter-shaft{}", index + 1))
    }

    /// The name of rub section `index`: as given, or "rub" when it is the only one, "rub<i>" (1-based)
    /// among several.
    pub fn rub_name(&self, index: usize) -> String {
        let count = self.rub.len();
        named(&self.rub[index].name, || if count == 1 { "rub".into() } else { format!("rub{}", index + 1) })
    }

    /// A copy in which every disk, bearing, inter-shaft bearing and rub section has its name: an
    /// unnamed one its default name, so that a dotted path can pick it by name (`rub[rub2]`).
    pub fn with_default_names(&self) -> RotorConfig {
        let mut named = self.clone();
        for rotor in self.rotors() {
            let shaft = match rotor {
                RotorId::Lpr => &mut named.lpr,
                RotorId::Hpr => named.hpr.as_mut().expect("present"),
            };
            for (i, disk) in shaft.disks.iter_mut().enumerate() {
                disk.name = self.disk_name(rotor, i);
            }
            for (i, bearing) in shaft.bearings.iter_mut().enumerate() {
                bearing.name = self.bearing_name(rotor, i);
            }
        }
        for (i, bearing) in named.inter_shaft_bearings.iter_mut().enumerate() {
            bearing.name = self.inter_shaft_bearing_name(i);
        }
        for (i, rub) in named.rub.iter_mut().enumerate() {
            rub.name = self.rub_name(i);
        }
        named
    }
}

/// A name as given, or the default when none is.
fn named(given: &str, default: impl FnOnce() -> String) -> String {
    if given.is_empty() { default() } else { given.to_string() }
}

//! Bearings, pedestals and inter-shaft bearings in the rotor file (docs/physics.md section 2.3).
//!
//! Every linear support carries the same eight coefficients, written once here ([`Coefficients`])
//! and flattened into each table: the 2×2 stiffness and damping on (x, y), with the force on the
//! node `f = −K u − C u̇`, `K = [[kxx, kxy], [kyx, kyy]]`. A bearing to ground may list `speeds_rpm`,
//! and then any of its coefficients may be a list of values at those speeds instead of a number.

use serde::{Deserialize, Serialize};

/// One coefficient of a bearing: a number, or one value for each of the bearing's `speeds_rpm`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Coefficient {
    Constant(f64),
    Table(Vec<f64>),
}

impl Default for Coefficient {
    fn default() -> Self {
        Coefficient::Constant(0.0)
    }
}

impl Coefficient {
    /// The values it holds: one for a constant, one per tabulated speed otherwise.
    pub fn values(&self) -> &[f64] {
        match self {
            Coefficient::Constant(value) => std::slice::from_ref(value),
            Coefficient::Table(values) => values,
        }
    }

    /// The constant, or `None` for a table.
    pub fn constant(&self) -> Option<f64> {
        match self {
            Coefficient::Constant(value) => Some(*value),
            Coefficient::Table(_) => None,
        }
    }

    fn is_zero(&self) -> bool {
        *self == Coefficient::Constant(0.0)
    }
}

/// The eight coefficients of a linear support, and the speeds they may be tabulated at.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Coefficients {
    /// Direct stiffnesses, N/m.
    pub stiffness_xx_n_m: Coefficient,
    pub stiffness_yy_n_m: Coefficient,
    /// Cross-coupled stiffnesses, N/m (a fluid-film bearing's kxy = −kyx destabilises forward whirl).
    #[serde(default, skip_serializing_if = "Coefficient::is_zero")]
    pub stiffness_xy_n_m: Coefficient,
    #[serde(default, skip_serializing_if = "Coefficient::is_zero")]
    pub stiffness_yx_n_m: Coefficient,
    /// Direct dampings, N·s/m.
    #[serde(default)]
    pub damping_xx_n_s_m: Coefficient,
    #[serde(default)]
    pub damping_yy_n_s_m: Coefficient,
    /// Cross-coupled dampings, N·s/m.
    #[serde(default, skip_serializing_if = "Coefficient::is_zero")]
    pub damping_xy_n_s_m: Coefficient,
    #[serde(default, skip_serializing_if = "Coefficient::is_zero")]
    pub damping_yx_n_s_m: Coefficient,
    /// Speeds of the bearing's own rotor at which tabulated coefficients are given, rpm, ascending.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speeds_rpm: Option<Vec<f64>>,
}

impl Coefficients {
    /// The keys of the eight coefficients with their values, in a fixed order: kxx, kxy, kyx, kyy,
    /// cxx, cxy, cyx, cyy.
    pub fn named(&self) -> [(&'static str, &Coefficient); 8] {
        [
            ("stiffness_xx_n_m", &self.stiffness_xx_n_m),
            ("stiffness_xy_n_m", &self.stiffness_xy_n_m),
            ("stiffness_yx_n_m", &self.stiffness_yx_n_m),
            ("stiffness_yy_n_m", &self.stiffness_yy_n_m),
            ("damping_xx_n_s_m", &self.damping_xx_n_s_m),
            ("damping_xy_n_s_m", &self.damping_xy_n_s_m),
            ("damping_yx_n_s_m", &self.damping_yx_n_s_m),
            ("damping_yy_n_s_m", &self.damping_yy_n_s_m),
        ]
    }

    /// Whether any coefficient is tabulated against speed.
    pub fn depends_on_speed(&self) -> bool {
        self.named().iter().any(|(_, c)| matches!(c, Coefficient::Table(_)))
    }
}

/// A bearing of one rotor: to ground, or to a pedestal mass that is itself supported on ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingConfig {
    /// Name used in reports and outputs; defaults to "<rotor>-bearing<i>".
    #[serde(default)]
    pub name: String,
    /// 1-based node number within the rotor (give this or `z_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position, m; must fall on a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_m: Option<f64>,
    /// Between the shaft node and ground, or between the shaft node and the pedestal.
    #[serde(flatten)]
    pub coefficients: Coefficients,
    /// The pedestal (or casing mass) the bearing sits on; absent: the bearing is grounded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pedestal: Option<PedestalConfig>,
    /// A squeeze-film damper around the bearing, in parallel with its coefficients (which are then
    /// the damper's centring spring and any other damping).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub squeeze_film_damper: Option<SqueezeFilmConfig>,
}

/// Whether the damper's oil film cavitates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilmKind {
    /// Gümbel's π film: the open, vented damper (the usual one).
    #[default]
    Cavitated,
    /// The uncavitated 2π film of a sealed, pressurised damper.
    Full,
}

/// A short, open-ended squeeze-film damper land (docs/physics.md section 2.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SqueezeFilmConfig {
    /// Journal radius R, m.
    pub radius_m: f64,
    /// Land length L between the open ends, m.
    pub land_length_m: f64,
    /// Radial clearance c, m.
    pub clearance_m: f64,
    /// Oil dynamic viscosity μ, Pa·s.
    pub viscosity_pa_s: f64,
    #[serde(default)]
    pub film: FilmKind,
    /// Modal analysis: the film's coefficients on a circular centred orbit of this eccentricity
    /// ratio, whirling at the rotor speed (0, the default: the centred damper, C = πμRL³/(2c³)).
    #[serde(default)]
    pub modal_eccentricity_ratio: f64,
}

/// A pedestal: a point mass in x and y between a bearing and ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PedestalConfig {
    /// Moving mass of the pedestal, kg (the same in x and y).
    pub mass_kg: f64,
    /// Between the pedestal and ground (constant: no `speeds_rpm`).
    #[serde(flatten)]
    pub coefficients: Coefficients,
}

/// A bearing between a node of the LPR and a node of the HPR: `f_lpr = −K (u_lpr − u_hpr) − C (u̇_lpr −
/// u̇_hpr)`, `f_hpr = −f_lpr`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InterShaftBearingConfig {
    /// Name used in reports and outputs; defaults to "inter-shaft<i>".
    #[serde(default)]
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lpr_node: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lpr_z_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hpr_node: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hpr_z_m: Option<f64>,
    /// Constant coefficients (no `speeds_rpm`).
    #[serde(flatten)]
    pub coefficients: Coefficients,
}

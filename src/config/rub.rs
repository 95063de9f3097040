//! Rub sections in the rotor file (docs/physics.md section 5): any number of them, each between the
//! two rotors (a seal on the LPR inside the coated HPR bore) or between a rotor and the stationary
//! casing (a seal or a blade tip inside a casing ring, rigid or on its own mass and spring).

use super::RotorId;
use serde::{Deserialize, Deserializer, Serialize};

/// What rubs on what.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RubKind {
    /// A seal on the LPR against the coated bore of the HPR: friction torques on both shafts.
    #[default]
    RotorRotor,
    /// A rotor node against a stationary casing ring: friction torque on the rotor.
    RotorStator,
}

/// The normal contact force against the penetration δ = r − ΔR.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalLaw {
    /// Liu's cylindrical law from the moduli and the seal length (docs/physics.md section 5.2).
    #[default]
    Liu,
    /// A linear penalty spring, F = k δ.
    Linear,
    /// Hertzian, F = K δ^n (Lankarani–Nikravesh: with `hysteresis_restitution` < 1 it dissipates).
    LankaraniNikravesh,
}

/// A flexible casing ring: a point mass in x and y on a spring and damper to ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CasingConfig {
    pub mass_kg: f64,
    pub stiffness_n_m: f64,
    #[serde(default)]
    pub damping_n_s_m: f64,
}

/// One rub section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RubConfig {
    /// Name used in reports and outputs; defaults to "rub<i>" (1-based).
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub kind: RubKind,
    /// Rotor–rotor: the seal's node on the LPR and the bore's node on the HPR (node or z_m each).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lpr_node: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lpr_z_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hpr_node: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hpr_z_m: Option<f64>,
    /// Rotor–stator: the rotor ("lpr" or "hpr") and its node (node or z_m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor: Option<RotorId>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_m: Option<f64>,
    /// Radial clearance ΔR, m.
    pub clearance_m: f64,
    /// Radius of the rotor's contact surface, m. Rotor–rotor: the LPR seal R_L, by default the HPR
    /// bore radius less the clearance (a change of clearance keeps the bore and moves the seal).
    /// Rotor–stator: by default the shaft's outer radius at the node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seal_radius_m: Option<f64>,
    #[serde(default)]
    pub normal_law: NormalLaw,
    /// Liu: axial length L of the seal land, m, and the two materials (seal 1, coating 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seal_length_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seal_youngs_modulus_pa: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seal_poisson_ratio: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coating_youngs_modulus_pa: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coating_poisson_ratio: Option<f64>,
    /// Linear: k, N/m. Lankarani–Nikravesh: K, N/m^n.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_stiffness: Option<f64>,
    /// Lankarani–Nikravesh: the exponent n (1.5 for Hertzian contact).
    #[serde(default = "hertz_exponent")]
    pub contact_exponent: f64,
    /// Coulomb friction coefficient μ.
    pub friction_coefficient: f64,
    /// Penetration at which the tangent stiffness is taken when the modal analysis treats the rub as
    /// a linear spring, m.
    pub modal_penetration_m: f64,
    /// v_ε of the regularised friction sign tanh(v_slip/v_ε), m/s. Only matters near zero slip.
    #[serde(default = "default_slip_regularisation")]
    pub friction_regularisation_m_s: f64,
    /// Coefficient of restitution c_e of the Lankarani–Nikravesh hysteresis damping of the normal
    /// force, in [0, 1]: 1 (the default) is purely elastic contact, as in the paper.
    #[serde(default = "elastic")]
    pub hysteresis_restitution: f64,
    /// Largest penetration the contact law is trusted at, m. A step that penetrates deeper has left
    /// the model (the seal would have cut through the coating) and fails with a message instead of
    /// reporting the forces of an imagined contact. PROPOSAL: 1 mm, a typical abradable coating's
    /// thickness (0.5 to 2 mm).
    #[serde(default = "default_penetration_limit")]
    pub penetration_limit_m: f64,
    /// Rotor–stator: the casing ring on its own mass and spring; absent, the casing is rigid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub casing: Option<CasingConfig>,
}

fn hertz_exponent() -> f64 {
    1.5
}

fn default_slip_regularisation() -> f64 {
    1e-3
}

fn elastic() -> f64 {
    1.0
}

fn default_penetration_limit() -> f64 {
    1e-3
}

/// `rub` as a list of sections (`[[rub]]`) or a single one (`[rub]`).
pub(super) fn one_or_many<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<RubConfig>, D::Error> {
    // Decided on the shape first (not by an untagged enum), so that a bad key inside a section keeps
    // serde's message naming it.
    let value = toml::Value::deserialize(deserializer)?;
    let parsed = match value {
        toml::Value::Array(_) => Vec::<RubConfig>::deserialize(value).map_err(serde::de::Error::custom)?,
        toml::Value::Table(_) => vec![RubConfig::deserialize(value).map_err(serde::de::Error::custom)?],
        other => {
            return Err(serde::de::Error::custom(format!(
                "rub must be a table of rub sections ([[rub]]), got a {}",
                other.type_str()
            )));
        }
    };
    Ok(parsed)
}

impl RubConfig {
    /// The rotor(s) it touches: both for a rotor–rotor section, its rotor for a rotor–stator one.
    pub fn rotors(&self) -> Vec<RotorId> {
        match self.kind {
            RubKind::RotorRotor => RotorId::BOTH.to_vec(),
            RubKind::RotorStator => self.rotor.into_iter().collect(),
        }
    }
}

impl super::RotorConfig {
    /// 0-based node of rub section `index` on `rotor` (valid after validation).
    pub fn rub_node(&self, index: usize, rotor: RotorId) -> usize {
        let rub = &self.rub[index];
        let (node, z_m) = match (rub.kind, rotor) {
            (RubKind::RotorRotor, RotorId::Lpr) => (rub.lpr_node, rub.lpr_z_m),
            (RubKind::RotorRotor, RotorId::Hpr) => (rub.hpr_node, rub.hpr_z_m),
            (RubKind::RotorStator, _) => (rub.node, rub.z_m),
        };
        let shaft = self.shaft(rotor).expect("the rub's rotor is present (validated)");
        shaft.locate(node, z_m).expect("rub position checked by validation")
    }

    /// Radius of the rotor's contact surface of rub section `index`, m: the LPR seal R_L of a
    /// rotor–rotor section (as given, or the HPR bore less the clearance), the rotor's R_r of a
    /// rotor–stator one (as given, or the shaft's outer radius at the node).
    pub fn seal_radius_m(&self, index: usize) -> f64 {
        let rub = &self.rub[index];
        rub.seal_radius_m.unwrap_or_else(|| match rub.kind {
            RubKind::RotorRotor => self.hpr_bore_radius_m(index) - rub.clearance_m,
            RubKind::RotorStator => {
                let rotor = rub.rotor.expect("validated");
                let shaft = self.shaft(rotor).expect("validated");
                let node = self.rub_node(index, rotor);
                shaft.sections_at_node(node).iter().map(|s| s.outer_diameter_m / 2.0).fold(0.0, f64::max)
            }
        })
    }

    /// Radius R_H of the HPR bore at rotor–rotor section `index`, m: the smallest inner radius of the
    /// HPR sections at its node (valid after validation).
    pub fn hpr_bore_radius_m(&self, index: usize) -> f64 {
        let hpr = self.hpr.as_ref().expect("a rotor–rotor rub has an HPR (validated)");
        hpr.sections_at_node(self.rub_node(index, RotorId::Hpr))
            .iter()
            .map(|s| s.inner_diameter_m / 2.0)
            .fold(f64::INFINITY, f64::min)
    }
}

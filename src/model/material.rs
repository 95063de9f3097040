//! Isotropic linear elastic material.

use crate::config::MaterialConfig;

/// Isotropic linear elastic material, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    pub youngs_modulus_pa: f64,
    pub density_kg_m3: f64,
    pub poisson_ratio: f64,
}

impl Material {
    /// Shear modulus G = E / (2 (1 + ν)), Pa.
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }
}

impl From<&MaterialConfig> for Material {
    fn from(config: &MaterialConfig) -> Self {
        Material {
            youngs_modulus_pa: config.youngs_modulus_pa,
            density_kg_m3: config.density_kg_m3,
            poisson_ratio: config.poisson_ratio,
        }
    }
}

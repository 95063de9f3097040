//! The FMU's outputs read off the state a built model reached.

use super::runtime::Runtime;
use super::variables::Output;
use super::vr::RubOutput;
use crate::fmi::values::Value;
use crate::model::rub::RubResponse;

impl Runtime {
    /// The value of `output`; a rub section's state judged over `rub_window_s`.
    pub fn output(&self, output: &Output, rub_window_s: f64) -> Value {
        let sites = &self.sites;
        match *output {
            Output::Disk { disk, component } => {
                Value::Real(self.dof_value(sites.disks[disk][component as usize], false))
            }
            Output::SupportForce { support, axis } => {
                Value::Real(self.support_force_n(support)[axis as usize])
            }
            Output::Angle(rotor) => Value::Real(self.angle_rad(rotor)),
            Output::NewtonIterations => Value::Integer(self.dynamics.newton_iterations),
            Output::Rub { section, output } => {
                let site = &sites.rubs[section];
                let rub = self.rub(site.index);
                let real = |f: fn(&RubResponse) -> f64| Value::Real(rub.map_or(0.0, f));
                match output {
                    RubOutput::NormalForce => real(|r| r.normal_force_n),
                    RubOutput::FrictionForce => real(|r| r.friction_force_n),
                    RubOutput::Torque(rotor) if rotor == self.model.rubs[site.index].inner_rotor => {
                        real(|r| r.torque_on_inner_n_m)
                    }
                    RubOutput::Torque(_) => real(|r| r.torque_on_outer_n_m),
                    RubOutput::Penetration => real(|r| r.penetration_m),
                    RubOutput::RadialDisplacement => real(|r| r.radial_displacement_m),
                    RubOutput::State => Value::Integer(self.rub_state(site.index, rub_window_s)),
                    RubOutput::Contact => Value::Boolean(rub.is_some_and(|r| r.in_contact)),
                    RubOutput::Motion(body, component) => {
                        let dof = site
                            .bodies
                            .iter()
                            .find(|(b, _)| *b == body)
                            .and_then(|(_, m)| m[component as usize]);
                        Value::Real(self.dof_value(dof, false))
                    }
                }
            }
        }
    }
}

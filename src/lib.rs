//! rubsim: rotordynamics of a counter-rotating aero-engine dual rotor with inter-shaft rub-impact.
//!
//! Data flows one way: [`config`] (the rotor file) → [`model`] (matrices, DOF map, contact law) →
//! [`solve`] (eigenproblem) → [`analysis`] (Campbell diagram, critical speeds, mode shapes) → [`report`]
//! (CSV and pictures) or the command line.
//!
//! ```
//! use rubsim::{analysis::campbell, config::RotorConfig, model::Model};
//! let rotor = RotorConfig::default_rotor();
//! let model = Model::new(&rotor).unwrap();
//! let settings = campbell::CampbellSettings::new(0.0, 6000.0, 7);
//! let diagram = campbell::campbell(&model, &settings, &Default::default()).unwrap();
//! assert_eq!(diagram.speeds_rpm.len(), 7);
//! ```

pub mod analysis;
pub mod config;
mod error;
pub mod fmi;
pub mod fmu;
pub mod model;
pub mod report;
pub mod solve;

pub use error::Error;

// The FMI 2.0 co-simulation interface of the dual rotor, exported with C linkage by the cdylib.
export_fmi2!(fmu::RotorSlave);

/// Converts rpm to rad/s.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// Converts rad/s to rpm.
pub fn rad_s_to_rpm(rad_s: f64) -> f64 {
    rad_s * 30.0 / std::f64::consts::PI
}

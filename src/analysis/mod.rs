//! Analyses built on the solvers: Campbell diagram, critical speeds, mode shapes, the paper's modal
//! study; time responses, spectra, motion classification and speed sweeps.
pub mod campbell;
pub mod critical;
pub mod mode_shapes;
pub mod motion;
pub mod response;
pub mod spectrum;
pub mod study;
pub mod sweep;

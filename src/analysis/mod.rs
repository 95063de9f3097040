//! Analyses built on the solvers: Campbell diagram, critical speeds, mode shapes, the paper's modal
//! study; time responses, spectra, motion classification and speed sweeps; the steady unbalance
//! response with its peaks and API 684 margins; stability (log decrements, onset); the static
//! deflection under gravity.
pub mod api684;
pub mod campbell;
pub mod critical;
pub mod harmonic_orbit;
pub mod mode_shapes;
pub mod motion;
pub mod order_tracking;
pub mod response;
pub mod run_up;
pub mod spectrum;
pub mod stability;
pub mod static_deflection;
pub mod study;
pub mod sweep;
pub mod unbalance;

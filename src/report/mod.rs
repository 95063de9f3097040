//! Reports: CSV tables and pictures (SVG, and PNG from it) of the analyses' results.
pub mod csv;
pub mod modal;
pub mod plot;
pub mod png;
pub mod response;
pub mod run_up;
pub mod static_deflection;
pub mod sweep;
pub mod unbalance;

//! Analyses built on the solvers: Campbell diagram, critical speeds, mode shapes, and the paper's study.
pub mod campbell;
pub mod critical;
pub mod mode_shapes;
pub mod study;

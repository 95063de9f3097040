//! Solvers over an assembled [`crate::model::Model`]: the complex eigenproblem ([`modal`]).
pub mod eigen;
pub mod modal;

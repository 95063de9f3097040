//! Solvers over an assembled [`crate::model::Model`]: the complex eigenproblem ([`modal`], with the
//! robust dense decomposition of [`eigen`]) and the Newmark-β time integration ([`newmark`], on the
//! band matrices of [`banded`]), on the full model or its Craig–Bampton reduction ([`reduction`]).
pub mod banded;
pub mod eigen;
pub mod modal;
pub mod newmark;
pub mod reduction;
pub mod small;
pub mod vector;

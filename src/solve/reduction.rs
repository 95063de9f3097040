//! Craig–Bampton reduction of the linear model, the nonlinear DOFs kept physical.
//!
//! The free DOFs split into the boundary set b, kept as physical coordinates, and the interior i.
//! The interior moves as the static response to the boundary (the constraint modes Ψ) plus the
//! fixed-interface normal modes Φ (boundary held at zero) up to a cutoff frequency:
//!
//! ```text
//! q = T p,   T = [ I   0 ]   p = [ q_b ]   Ψ = −K_ii⁻¹ K_ib,   (K_ii − ω² M_ii) φ = 0,  φᵀ M_ii φ = 1
//!                [ Ψ   Φ ]       [ η   ]
//! ```
//! and every matrix is projected, M_r = Tᵀ M T and likewise K, C, G_L, G_H (G stays skew). The
//! boundary is where the rub and the unbalances act (so their forces and Jacobians need no change)
//! plus x, y, θz of every disk and rub node (what the FMU and the recordings report). Statics are
//! exact (Ψ is the interior's exact static response to the boundary: with no modes the reduction is
//! Guyan's), and the error of the dynamics falls with the cutoff: keeping every mode is an exact
//! change of basis. As a Rayleigh–Ritz reduction it can only raise the natural frequencies of the
//! undamped, non-rotating system (with gyroscopic terms or damping there is no such bound; the
//! Campbell and critical-speed analyses use the full model).
//!
//! The DOFs fall apart into groups that never meet in M, K, C, G (each rotor's bending and torsion);
//! each group is reduced on its own and keeps its coordinates together, boundary first, so the reduced
//! matrices are block diagonal and the band solver sees the same independent blocks.
//!
//! ```
//! use rubsim::{config::RotorConfig, model::Model, solve::reduction::CraigBampton};
//! let model = Model::new(&RotorConfig::default_rotor()).unwrap();
//! let cb = CraigBampton::new(&model, &CraigBampton::physical_dofs(&model), 2000.0).unwrap();
//! assert!(cb.coordinate_count() < model.dof_count() / 2);
//! assert!(cb.kept_modes_hz().iter().all(|&f| f <= 2000.0));
//! ```

use super::banded::connected_components;
use super::modal::{DenseSizeError, check_dense_size, undamped_modes};
use super::vector::dot;
use crate::model::{Dof, Model, SparseMatrix};
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use std::f64::consts::PI;
use std::fmt;

/// Why a reduction could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum ReductionError {
    /// The cutoff frequency is not a positive number.
    InvalidCutoff(f64),
    /// The interior with the boundary held is not positive definite in stiffness (a part of a rotor
    /// free to move as a rigid body once the boundary DOFs are held).
    InteriorSingular { group: usize },
    /// The fixed-interface eigenproblem failed.
    EigenSolverFailed(String),
    /// The model is too large for the dense reduction.
    TooLarge(DenseSizeError),
}

impl fmt::Display for ReductionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReductionError::InvalidCutoff(cutoff) => {
                write!(f, "the reduction's cutoff frequency must be positive, got {cutoff} Hz")
            }
            ReductionError::InteriorSingular { group } => write!(
                f,
                "Craig–Bampton reduction: the interior DOFs of group {group} are not held by the boundary \
                 (their stiffness is singular); use the full model"
            ),
            ReductionError::EigenSolverFailed(reason) => {
                write!(f, "Craig–Bampton reduction: the fixed-interface modes failed: {reason}")
            }
            ReductionError::TooLarge(size) => write!(f, "{size}"),
        }
    }
}

impl std::error::Error for ReductionError {}

/// The most free DOFs the Craig–Bampton reduction takes: it is dense (each group's interior
/// eigenproblem, the n × r basis, a dense copy of each matrix it projects), O(n²) memory and O(n³)
/// time. Measured on refined default rotors: 2.4 s on one core at 2808 DOFs, so at this limit about
/// half a minute and 1.2 GB ([`REDUCTION_DENSE_MATRICES`]); twice the modal analysis's limit, as the
/// reduction is there to make long time responses of fine meshes fast.
pub const REDUCTION_MAX_DOFS: usize = 6000;

/// Peak memory of the reduction and its projections in real n × n matrices (n² · 8 bytes each):
/// measured 3.4–4.0 at 288–2808 DOFs.
pub const REDUCTION_DENSE_MATRICES: f64 = 4.0;

/// A Craig–Bampton basis T over the free DOFs of a model.
#[derive(Debug, Clone)]
pub struct CraigBampton {
    /// T, n × r.
    basis: Mat<f64>,
    /// The coordinate of each free DOF kept physical.
    coordinate_of: Vec<Option<usize>>,
    /// Row of T for each free DOF, restricted to its group's coordinates: (first coordinate, entries).
    rows: Vec<(usize, Vec<f64>)>,
    /// Frequencies of the kept fixed-interface modes, Hz, by group then ascending.
    kept_modes_hz: Vec<f64>,
}

impl CraigBampton {
    /// The DOFs a reduction of `model` should keep physical: x, y, θz of every disk node and every
    /// rub section's nodes (the DOFs the nonlinear forces act on are among them).
    pub fn physical_dofs(model: &Model) -> Vec<usize> {
        let rub_nodes =
            model.rubs.iter().flat_map(|rub| std::iter::once(rub.inner_node).chain(rub.outer_node));
        let nodes = model.disks.iter().map(|disk| disk.node).chain(rub_nodes);
        let mut dofs: Vec<usize> = nodes
            .flat_map(|node| [Dof::X, Dof::Y, Dof::ThetaZ].map(|dof| model.free_dof(node, dof)))
            .flatten()
            .collect();
        dofs.sort_unstable();
        dofs.dedup();
        dofs
    }

    /// The reduction of `model` keeping `boundary` (free DOF indices) physical and the fixed-interface
    /// modes up to `cutoff_hz` (`f64::INFINITY`: all of them, an exact change of basis).
    pub fn new(model: &Model, boundary: &[usize], cutoff_hz: f64) -> Result<CraigBampton, ReductionError> {
        if cutoff_hz.is_nan() || cutoff_hz <= 0.0 {
            return Err(ReductionError::InvalidCutoff(cutoff_hz));
        }
        let n = model.dof_count();
        check_dense_size(
            "Craig–Bampton reduction",
            n,
            (REDUCTION_MAX_DOFS, REDUCTION_DENSE_MATRICES),
            ", or the full model (integrator.reduction = \"full\"), whose time response has no such limit",
        )
        .map_err(ReductionError::TooLarge)?;
        let matrices =
            [&model.mass, &model.stiffness, &model.damping, &model.gyroscopic_lpr, &model.gyroscopic_hpr];
        let edges = matrices.into_iter().flat_map(|m| m.iter()).filter(|&(_, _, value)| value != 0.0);
        let groups = connected_components(n, edges.map(|(i, j, _)| (i, j)));
        let is_boundary = {
            let mut flags = vec![false; n];
            boundary.iter().for_each(|&dof| flags[dof] = true);
            flags
        };

        // Each group's columns of T: its boundary DOFs' unit columns with Ψ below, then its modes.
        let mut columns: Vec<Vec<(usize, f64)>> = Vec::new();
        let mut coordinate_of = vec![None; n];
        let mut group_of_dof = vec![0; n];
        let mut group_start = Vec::with_capacity(groups.len());
        let mut kept_modes_hz = Vec::new();
        for (g, dofs) in groups.iter().enumerate() {
            group_start.push(columns.len());
            dofs.iter().for_each(|&dof| group_of_dof[dof] = g);
            let (outer, inner): (Vec<usize>, Vec<usize>) = dofs.iter().partition(|&&dof| is_boundary[dof]);
            let sub = |m: &SparseMatrix, rows: &[usize], cols: &[usize]| {
                Mat::from_fn(rows.len(), cols.len(), |r, c| m[(rows[r], cols[c])])
            };
            let (k_ii, m_ii) = (sub(&model.stiffness, &inner, &inner), sub(&model.mass, &inner, &inner));
            let constraint = if inner.is_empty() {
                Mat::zeros(0, outer.len())
            } else {
                let llt = k_ii.llt(Side::Lower).map_err(|_| ReductionError::InteriorSingular { group: g })?;
                -llt.solve(sub(&model.stiffness, &inner, &outer))
            };
            for (c, &dof) in outer.iter().enumerate() {
                coordinate_of[dof] = Some(columns.len());
                let interior = inner.iter().enumerate().map(|(r, &i)| (i, constraint[(r, c)]));
                columns.push(std::iter::once((dof, 1.0)).chain(interior).collect());
            }
            if inner.is_empty() {
                continue;
            }
            let (modes, frequencies) = undamped_modes(&m_ii, &k_ii, 0).map_err(|e| match e {
                super::modal::ModalError::StiffnessSingular => ReductionError::InteriorSingular { group: g },
                other => ReductionError::EigenSolverFailed(other.to_string()),
            })?;
            for (k, omega) in frequencies.iter().enumerate() {
                let hz = omega / (2.0 * PI);
                if hz > cutoff_hz {
                    break;
                }
                kept_modes_hz.push(hz);
                columns.push(inner.iter().enumerate().map(|(r, &i)| (i, modes[(r, k)])).collect());
            }
        }
        group_start.push(columns.len());

        let r = columns.len();
        let mut basis = Mat::zeros(n, r);
        for (c, column) in columns.iter().enumerate() {
            for &(i, value) in column {
                basis[(i, c)] = value;
            }
        }
        let rows = (0..n)
            .map(|i| {
                let g = group_of_dof[i];
                let (first, end) = (group_start[g], group_start[g + 1]);
                (first, (first..end).map(|c| basis[(i, c)]).collect())
            })
            .collect();
        Ok(CraigBampton { basis, coordinate_of, rows, kept_modes_hz })
    }

    /// Number of reduced coordinates r (boundary DOFs plus kept modes).
    pub fn coordinate_count(&self) -> usize {
        self.basis.ncols()
    }

    /// The fixed-interface modes kept, Hz (group by group, each ascending).
    pub fn kept_modes_hz(&self) -> &[f64] {
        &self.kept_modes_hz
    }

    /// T (n × r).
    pub fn basis(&self) -> &Mat<f64> {
        &self.basis
    }

    /// Tᵀ A T (through A dense: the reduction is dense, and its size is checked before).
    pub fn project(&self, matrix: &SparseMatrix) -> Mat<f64> {
        self.basis.transpose() * matrix.to_dense() * &self.basis
    }

    /// The coordinate of a free DOF kept physical, `None` for an interior DOF.
    pub fn coordinate(&self, free_dof: usize) -> Option<usize> {
        self.coordinate_of[free_dof]
    }

    /// The physical value of free DOF `free_dof` (q = T p, one row).
    pub fn expand(&self, coordinates: &[f64], free_dof: usize) -> f64 {
        let (first, row) = &self.rows[free_dof];
        dot(row, &coordinates[*first..*first + row.len()])
    }
}

/// The coordinates a time integration runs in.
#[derive(Debug, Clone)]
pub enum Coordinates {
    /// The free DOFs themselves.
    Physical,
    /// Craig–Bampton coordinates.
    Reduced(CraigBampton),
}

impl Coordinates {
    /// The value of free DOF `free_dof` from a vector of these coordinates (q, q̇ or q̈).
    pub fn value(&self, coordinates: &[f64], free_dof: usize) -> f64 {
        match self {
            Coordinates::Physical => coordinates[free_dof],
            Coordinates::Reduced(cb) => match cb.coordinate(free_dof) {
                Some(c) => coordinates[c],
                None => cb.expand(coordinates, free_dof),
            },
        }
    }

    /// One line for logs and reports.
    pub fn describe(&self) -> String {
        match self {
            Coordinates::Physical => "full model".into(),
            Coordinates::Reduced(cb) => format!(
                "Craig–Bampton model of {} coordinates: {} physical, {} fixed-interface modes up to {:.0} Hz",
                cb.coordinate_count(),
                cb.coordinate_count() - cb.kept_modes_hz().len(),
                cb.kept_modes_hz().len(),
                cb.kept_modes_hz().iter().fold(0.0f64, |m, &f| m.max(f))
            ),
        }
    }

    /// The coordinate that is free DOF `free_dof` itself, if there is one.
    pub fn coordinate(&self, free_dof: usize) -> Option<usize> {
        match self {
            Coordinates::Physical => Some(free_dof),
            Coordinates::Reduced(cb) => cb.coordinate(free_dof),
        }
    }
}

//! Modal damping ratios: the damping matrix that gives chosen modes of the structure chosen ratios
//! (docs/physics.md section 3).
//!
//! With φ_j the undamped modes of the non-rotating structure, `K_s φ_j = ω_j² M φ_j`, `φ_jᵀ M φ_k = δ_jk`
//! (K_s the model's modal basis stiffness: the shafts, the drive springs and the supports' direct
//! stiffnesses, rub sections open), and ζ_j the ratio of the band mode j lies in,
//!
//! ```text
//! C_m = Σ_j 2 ζ_j ω_j (M φ_j)(M φ_j)ᵀ = F Fᵀ,   F = M Φ diag(√(2 ζ_j ω_j))
//! ```
//! so that `φ_kᵀ C_m φ_j = 2 ζ_j ω_j δ_kj`: in the modal coordinates C_m is diagonal, each damped
//! mode alone at rest has the roots `s = ω_j (−ζ_j ± i √(1 − ζ_j²))`, and a mode above the last
//! band is not damped by it (`C_m φ_k = 0`). C_m adds to the support and Rayleigh damping. It is
//! dense, of rank r (the damped modes), so it is kept as its factor F, n × r: the time integration
//! adds it to its band matrices by the Woodbury identity ([`super::low_rank`]), at O(n r) a step.
//!
//! The two planes' modes of an axisymmetric rotor share their frequency, hence their band, and their
//! sum `2ζω M (φ_x φ_xᵀ + φ_y φ_yᵀ) M` does not depend on which basis of their eigenspace the
//! eigensolver returns. Rigid-body modes (ω = 0) take no damping from it.
//!
//! ```
//! use rubsim::{config::{ModalDampingBand, RotorConfig}, model::Model};
//! use rubsim::solve::modal_damping::ModalDamping;
//! let mut rotor = RotorConfig::default_rotor();
//! rotor.damping.modal = vec![ModalDampingBand { up_to_hz: 300.0, damping_ratio: 0.02 }];
//! let model = Model::new(&rotor).unwrap();
//! let damping = ModalDamping::of(&model).unwrap().expect("the rotor file asks for it");
//! assert!(damping.modes().iter().all(|m| m.frequency_hz <= 300.0 && m.damping_ratio == 0.02));
//! assert_eq!(damping.factor().rank(), damping.modes().len());
//! ```

use super::low_rank::LowRank;
use super::modal::shift_invert::undamped_modes_below;
use super::modal::{AUTO_COMPLETE_MAX_DOFS, MODAL_MAX_DOFS, ModalError, check_dense_size};
use super::modal::{rigid_body_modes, undamped_modes};
use crate::model::Model;
use std::f64::consts::PI;

/// A mode the modal damping ratios damp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedMode {
    /// Its undamped natural frequency at rest, Hz.
    pub frequency_hz: f64,
    pub damping_ratio: f64,
}

/// C_m = F Fᵀ of the module documentation, and the modes it damps.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalDamping {
    factor: LowRank,
    modes: Vec<DampedMode>,
}

/// The dense matrices the undamped modes take at once (M, K_s, the shifted K and its Cholesky factor,
/// L⁻¹ M L⁻ᵀ, the eigenvectors and the basis), n × n each.
const DENSE_MATRICES: f64 = 8.0;

/// How far above a band's top frequency, relatively, a mode still counts as in the band: the two
/// modes of a degenerate pair come out of the eigensolver a few ulps apart, and must not be split.
const BAND_EDGE_TOLERANCE: f64 = 1e-9;

impl ModalDamping {
    /// The modal damping of `model`'s rotor file, or `None` when it asks for none. It takes the
    /// undamped modes as the modal analysis's [`super::modal::EigenMethod::Auto`] does: all of them
    /// densely up to [`AUTO_COMPLETE_MAX_DOFS`] DOFs, those up to the last band by the shift-invert
    /// method above (densely again, up to [`MODAL_MAX_DOFS`], when the bands cover more modes than
    /// its Krylov space holds).
    pub fn of(model: &Model) -> Result<Option<ModalDamping>, ModalError> {
        let bands = &model.modal_damping_ratios;
        let Some(top) = bands.last() else {
            return Ok(None);
        };
        let n = model.dof_count();
        // The undamped modes up to the last band (shapes M-orthonormal, ω rad/s, ascending).
        let reach = 2.0 * PI * top.up_to_hz * (1.0 + BAND_EDGE_TOLERANCE);
        let (shapes, frequencies_rad_s) = if n <= AUTO_COMPLETE_MAX_DOFS {
            dense_modes_below(model, reach)?
        } else {
            undamped_modes_below(&model.mass, &model.modal_basis_stiffness, reach).or_else(|e| {
                // Bands over more modes than the Krylov space holds: densely, where that fits.
                dense_modes_below(model, reach).map_err(|_| match e {
                    ModalError::EigenSolverFailed(reason) => ModalError::EigenSolverFailed(format!(
                        "the undamped modes up to the last modal damping band ({:.0} Hz): {reason}",
                        top.up_to_hz
                    )),
                    other => other,
                })
            })?
        };
        let mut modes = Vec::new();
        let mut columns = Vec::new();
        for (j, &omega) in frequencies_rad_s.iter().enumerate() {
            let frequency_hz = omega / (2.0 * PI);
            let Some(band) = bands.iter().find(|b| frequency_hz <= b.up_to_hz * (1.0 + BAND_EDGE_TOLERANCE))
            else {
                break; // ascending: every mode from here on lies above the last band
            };
            let rate = 2.0 * band.damping_ratio * omega;
            if rate <= 0.0 {
                continue;
            }
            // √(2ζω) M φ_j
            let shape: &[f64] = &shapes[j];
            let start = columns.len();
            columns.resize(start + n, 0.0);
            model.mass.mul_add(rate.sqrt(), shape, &mut columns[start..]);
            modes.push(DampedMode { frequency_hz, damping_ratio: band.damping_ratio });
        }
        Ok(Some(ModalDamping { factor: LowRank::from_columns(n, columns), modes }))
    }

    /// F: C_m = F Fᵀ over the model's free DOFs.
    pub fn factor(&self) -> &LowRank {
        &self.factor
    }

    /// The modes it damps, ascending in frequency (a mode with ζ = 0 is left out).
    pub fn modes(&self) -> &[DampedMode] {
        &self.modes
    }
}

/// The undamped modes of `model` up to `reach_rad_s` by the dense eigensolution, up to
/// [`MODAL_MAX_DOFS`]: M-orthonormal shapes and their ω, ascending.
fn dense_modes_below(model: &Model, reach_rad_s: f64) -> Result<(Vec<Vec<f64>>, Vec<f64>), ModalError> {
    let n = model.dof_count();
    check_dense_size("modal damping", n, (MODAL_MAX_DOFS, DENSE_MATRICES), ", or Rayleigh damping")
        .map_err(ModalError::TooLarge)?;
    let mass = model.mass.to_dense();
    let stiffness = model.modal_basis_stiffness.to_dense();
    let rigid = rigid_body_modes(&stiffness)?;
    let (basis, mut frequencies) = undamped_modes(&mass, &stiffness, rigid)?;
    frequencies.retain(|&omega| omega <= reach_rad_s);
    let shapes = (0..frequencies.len()).map(|j| (0..n).map(|i| basis[(i, j)]).collect()).collect();
    Ok((shapes, frequencies))
}

//! The complete-basis method: the modal eigenproblem in the modes of the undamped, non-rotating
//! system, solved densely (docs/physics.md section 6.5).
//!
//! The equations `M q̈ + (C + Ω_L G_L + Ω_H G_H) q̇ + K q = 0` are first written in the modes of the
//! undamped, non-rotating system, `q = T η` with `Tᵀ M T = I` and `Tᵀ K T = W² = diag(ω_i²)`
//! (a complete basis, not a truncation: only rigid-body modes are left out), then in first order
//! with the state `y = [W η; η̇]`:
//!
//! ```text
//! ẏ = A y,   A = [  0     W              ]      Ĉ = Tᵀ C T,  Ĝ_r = Tᵀ G_r T
//!                [ −W    −(Ĉ + Ω_L Ĝ_L + Ω_H Ĝ_H) ]
//! ```
//! Without damping A is real skew-symmetric, so `iA` is Hermitian: the undamped problem is solved by a
//! Hermitian eigendecomposition, whose eigenvalues are exactly real (pure whirl frequencies), whose
//! eigenvectors are orthonormal and which always converges. With damping A is only slightly non-normal
//! and a general (real Schur) eigendecomposition is used. Both are far better conditioned than the
//! textbook `[[0, I], [−M⁻¹K, −M⁻¹C_t]]`, whose low modes lose digits to the stiff ones.
//!
//! Every root is computed, at O(n³) time and O(n²) memory for n DOFs: the method for models up to
//! [`MODAL_MAX_DOFS`] DOFs (see [`super::shift_invert`] for larger ones).

use super::{MODAL_DENSE_MATRICES, MODAL_MAX_DOFS, ModalError, ModalOptions, Spectrum, Wanted};
use super::{check_dense_size, is_overdamped, slowest_first, solver_failed};
use crate::model::{Model, SparseMatrix};
use crate::solve::eigen;
use crate::solve::modal_damping::ModalDamping;
use faer::{Mat, Side, c64};

/// The eigenproblem in the complete undamped basis; evaluate it at any speed.
pub(super) struct CompleteBasis {
    /// The basis T (free DOFs × modes): q = T η.
    basis: Mat<f64>,
    /// ω_i of the basis modes, rad/s.
    basis_frequencies_rad_s: Vec<f64>,
    /// Tᵀ C T with the modal damping's Tᵀ F Fᵀ T, or `None` when undamped.
    damping: Option<Mat<f64>>,
    /// Tᵀ (K − K_s) T, where K_s is the symmetric stiffness the basis was built from (so that
    /// Tᵀ K_s T = W²): the supports' cross-coupling; `None` when K is K_s.
    stiffness_correction: Option<Mat<f64>>,
    /// With speed-dependent supports: K_s, and the rub springs, to project K(Ω) and C(Ω) at each speed.
    speed_dependent: Option<SpeedDependence>,
    /// Tᵀ G_L T
    gyroscopic_lpr: Mat<f64>,
    /// Tᵀ G_H T
    gyroscopic_hpr: Mat<f64>,
}

/// What a model with speed-dependent supports needs at each speed.
struct SpeedDependence {
    /// K_s: the symmetric, positive semi-definite stiffness the basis was built from.
    basis_stiffness: SparseMatrix,
    /// The rub springs of the options (zero without).
    rub_springs: SparseMatrix,
}

/// Tᵀ A T for a sparse A with few nonzero rows and columns (a support's blocks): only the rows of T
/// that A touches enter, O(nnz m + r m²) for r such rows instead of O(n m²).
fn project_sparse(basis: &Mat<f64>, matrix: &SparseMatrix) -> Mat<f64> {
    let m = basis.ncols();
    let mut product = Mat::<f64>::zeros(m, m);
    for i in 0..matrix.size() {
        let (columns, values) = matrix.row(i);
        if values.iter().all(|&v| v == 0.0) {
            continue;
        }
        // (A T)_i = Σ_j A_ij T_j; then Tᵀ A T += T_iᵀ (A T)_i.
        let mut row = vec![0.0; m];
        for (&j, &a) in columns.iter().zip(values) {
            for (k, r) in row.iter_mut().enumerate() {
                *r += a * basis[(j, k)];
            }
        }
        for p in 0..m {
            let t = basis[(i, p)];
            if t != 0.0 {
                for (k, &r) in row.iter().enumerate() {
                    product[(p, k)] += t * r;
                }
            }
        }
    }
    product
}

impl CompleteBasis {
    /// The basis of `model`'s undamped modes, and the projections the options need; `rub_springs`
    /// are the options' rub springs as a matrix (zero without).
    pub(super) fn new(
        model: &Model,
        options: &ModalOptions,
        rub_springs: SparseMatrix,
    ) -> Result<CompleteBasis, ModalError> {
        let alternative = ", or the shift-invert eigensolver (`--eigensolver shift-invert`)";
        let limits = (MODAL_MAX_DOFS, MODAL_DENSE_MATRICES);
        check_dense_size("complete-basis modal analysis", model.dof_count(), limits, alternative)
            .map_err(ModalError::TooLarge)?;
        // The basis comes from a symmetric, positive semi-definite K_s (the model's modal basis
        // stiffness and the rub springs); what K has besides, at rest or at each speed, enters the
        // state matrix as a correction (exact: the basis is complete).
        let at_rest = model.stiffness_at([0.0; 2]);
        let stiffness = SparseMatrix::linear_combination(&[(1.0, &at_rest), (1.0, &rub_springs)]);
        let basis_stiffness =
            SparseMatrix::linear_combination(&[(1.0, &model.modal_basis_stiffness), (1.0, &rub_springs)]);
        let skew = SparseMatrix::linear_combination(&[(1.0, &stiffness), (-1.0, &basis_stiffness)]);
        let symmetric = skew.iter().all(|(_, _, v)| v == 0.0);
        let dense_stiffness = basis_stiffness.to_dense();
        let mass = model.mass.to_dense();
        mass.llt(Side::Lower).map_err(|_| ModalError::MassNotPositiveDefinite)?;
        let rigid = rigid_body_modes(&dense_stiffness)?;
        let (basis, basis_frequencies_rad_s) = undamped_modes(&mass, &dense_stiffness, rigid)?;
        drop((mass, dense_stiffness));

        let project = |matrix: &SparseMatrix| -> Mat<f64> { basis.transpose() * matrix.to_dense() * &basis };
        let speed_dependent = model.has_speed_dependent_supports();
        let damping = if options.damped {
            let mut damping = project(&model.damping);
            if let Some(modal) = ModalDamping::of(model)? {
                damping += modal.factor().project(&basis).to_dense();
            }
            Some(damping)
        } else {
            None
        };
        Ok(CompleteBasis {
            stiffness_correction: (!symmetric && !speed_dependent).then(|| project_sparse(&basis, &skew)),
            speed_dependent: speed_dependent.then_some(SpeedDependence { basis_stiffness, rub_springs }),
            damping,
            gyroscopic_lpr: project(&model.gyroscopic_lpr),
            gyroscopic_hpr: project(&model.gyroscopic_hpr),
            basis_frequencies_rad_s,
            basis,
        })
    }

    /// Tᵀ (K − K_s) T and Tᵀ C T at the rotors' speeds: constant, or with every speed-dependent
    /// support at its rotor's speed.
    fn corrections_at(&self, model: &Model, speeds_rad_s: [f64; 2]) -> (Option<Mat<f64>>, Option<Mat<f64>>) {
        let Some(dependence) = &self.speed_dependent else {
            return (self.stiffness_correction.clone(), self.damping.clone());
        };
        let stiffness = model.stiffness_at(speeds_rad_s);
        let delta = SparseMatrix::linear_combination(&[
            (1.0, &stiffness),
            (1.0, &dependence.rub_springs),
            (-1.0, &dependence.basis_stiffness),
        ]);
        let damping = self.damping.as_ref().map(|constant| {
            let delta = SparseMatrix::linear_combination(&[
                (1.0, &model.damping_at(speeds_rad_s)),
                (-1.0, &model.damping),
            ]);
            constant + project_sparse(&self.basis, &delta)
        });
        (Some(project_sparse(&self.basis, &delta)), damping)
    }

    /// The first-order matrix A of the module documentation at the rotors' speeds.
    ///
    /// With z = (W η, η̇), q = T η: ż₁ = W z₂ and ż₂ = −W z₁ − P W⁻¹ z₁ − (D + Ω G) z₂, where
    /// P = Tᵀ (K − K_s) T is zero for a symmetric, speed-independent K.
    pub(super) fn state_matrix(&self, model: &Model, speeds_rad_s: [f64; 2]) -> Mat<f64> {
        let m = self.basis_frequencies_rad_s.len();
        let [lpr_speed_rad_s, hpr_speed_rad_s] = speeds_rad_s;
        let w = &self.basis_frequencies_rad_s;
        let (correction, damping) = self.corrections_at(model, speeds_rad_s);
        Mat::from_fn(2 * m, 2 * m, |i, j| match (i < m, j < m) {
            (true, true) => 0.0,
            (true, false) => {
                if j - m == i {
                    w[i]
                } else {
                    0.0
                }
            }
            (false, true) => {
                let direct = if i - m == j { -w[j] } else { 0.0 };
                direct - correction.as_ref().map_or(0.0, |p| p[(i - m, j)] / w[j])
            }
            (false, false) => {
                let (r, c) = (i - m, j - m);
                let damping = damping.as_ref().map_or(0.0, |d| d[(r, c)]);
                -(damping
                    + lpr_speed_rad_s * self.gyroscopic_lpr[(r, c)]
                    + hpr_speed_rad_s * self.gyroscopic_hpr[(r, c)])
            }
        })
    }

    /// Eigenvalues (all of them) and, when asked, right eigenvectors of A.
    fn eigen(
        &self,
        model: &Model,
        speeds_rad_s: [f64; 2],
        vectors: bool,
    ) -> Result<(Vec<c64>, Option<Mat<c64>>), ModalError> {
        let a = self.state_matrix(model, speeds_rad_s);
        // Without damping and with a symmetric K, A is skew (iA Hermitian).
        if self.damping.is_some() || self.stiffness_correction.is_some() || self.speed_dependent.is_some() {
            return eigen::eigen(a.as_ref(), vectors).map_err(solver_failed);
        }
        // iA is Hermitian; iA v = μ v means A v = −iμ v.
        let hermitian = Mat::from_fn(a.nrows(), a.ncols(), |i, j| c64::new(0.0, a[(i, j)]));
        let to_eigenvalue = |mu: f64| c64::new(0.0, -mu);
        if vectors {
            let decomposition = hermitian.self_adjoint_eigen(Side::Lower).map_err(solver_failed)?;
            let values = decomposition.S().column_vector().iter().map(|mu| to_eigenvalue(mu.re)).collect();
            Ok((values, Some(decomposition.U().to_owned())))
        } else {
            let values = hermitian.self_adjoint_eigenvalues(Side::Lower).map_err(solver_failed)?;
            Ok((values.into_iter().map(to_eigenvalue).collect(), None))
        }
    }

    /// The roots at the rotors' speeds: every overdamped one, and the vibrating ones `wanted` picks,
    /// with their shapes on the free DOFs when `shapes` is given (called as `shapes(done, total)`
    /// after each; a shape costs O(n m), all of them together about as much as the eigensolution).
    pub(super) fn spectrum(
        &self,
        model: &Model,
        speeds_rad_s: [f64; 2],
        wanted: Wanted,
        shapes: Option<&(dyn Fn(usize, usize) + Sync)>,
    ) -> Result<Spectrum, ModalError> {
        let (eigenvalues, vectors) = self.eigen(model, speeds_rad_s, shapes.is_some())?;
        let roots = Roots::split(&eigenvalues);
        let frequencies: Vec<f64> = roots.vibrating.iter().map(|&k| eigenvalues[k].im).collect();
        let count = wanted.count(&frequencies);
        let chosen = &roots.vibrating[..count];
        let mut shape_list = Vec::new();
        if let (Some(progress), Some(vectors)) = (shapes, &vectors) {
            let m = self.basis_frequencies_rad_s.len();
            progress(0, count);
            for (done, &k) in chosen.iter().enumerate() {
                // The lower half of y is η̇ = s η; q = T η.
                let eta: Vec<c64> = (0..m).map(|i| vectors[(m + i, k)] / eigenvalues[k]).collect();
                let shape = (0..model.dof_count())
                    .map(|i| eta.iter().enumerate().map(|(j, &e)| e * self.basis[(i, j)]).sum())
                    .collect();
                shape_list.push(shape);
                progress(done + 1, count);
            }
        }
        Ok(Spectrum {
            vibrating: chosen.iter().map(|&k| eigenvalues[k]).collect(),
            shapes: shape_list,
            overdamped: roots.overdamped.into_iter().map(|k| eigenvalues[k]).collect(),
        })
    }
}

/// The eigenvalues of A sorted into vibration modes and overdamped roots (module documentation).
struct Roots {
    /// Indices of one root of each vibrating conjugate pair (Im s > 0), ascending in frequency.
    vibrating: Vec<usize>,
    /// Indices of the overdamped roots, slowest decay first.
    overdamped: Vec<usize>,
}

impl Roots {
    fn split(eigenvalues: &[c64]) -> Roots {
        let (mut overdamped, oscillating): (Vec<usize>, Vec<usize>) =
            (0..eigenvalues.len()).partition(|&k| is_overdamped(eigenvalues[k]));
        // Conjugate pairs come out exactly conjugate (real Schur form): Im s > 0 keeps one of each.
        let mut vibrating: Vec<usize> =
            oscillating.into_iter().filter(|&k| eigenvalues[k].im > 0.0).collect();
        vibrating.sort_by(|&a, &b| eigenvalues[a].im.total_cmp(&eigenvalues[b].im));
        overdamped.sort_by(|&a, &b| slowest_first(eigenvalues[a], eigenvalues[b]));
        Roots { vibrating, overdamped }
    }
}

/// The modes of the undamped, non-rotating system without its `rigid` rigid-body modes: the basis T
/// (columns M-orthonormal, ascending in frequency) and the frequencies ω_i, rad/s.
///
/// Solved in flexibility form: with K_σ = K + σM = L Lᵀ, the eigenvalues of L⁻¹ M L⁻ᵀ are
/// μ_i = 1/(ω_i² + σ). The low modes, which matter, are then the largest eigenvalues and come out to
/// full relative precision; the stiffness form L_M⁻¹ K L_M⁻ᵀ would lose (ω_max/ω_min)² · ε on them.
/// The shift σ = 1 rad²/s² is used only when rigid-body modes make K singular (the eigenvectors do
/// not depend on it).
pub(crate) fn undamped_modes(
    mass: &Mat<f64>,
    stiffness: &Mat<f64>,
    rigid: usize,
) -> Result<(Mat<f64>, Vec<f64>), ModalError> {
    use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
    let shift = if rigid > 0 { 1.0 } else { 0.0 };
    let shifted = stiffness + shift * mass;
    let llt = shifted.llt(Side::Lower).map_err(|_| ModalError::StiffnessSingular)?;
    let l = llt.L();
    let mut half = mass.clone(); // → L⁻¹ M
    solve_lower_triangular_in_place(l, half.as_mut(), faer::Par::Seq);
    let mut flexibility = half.transpose().to_owned(); // M L⁻ᵀ, then L⁻¹ M L⁻ᵀ
    solve_lower_triangular_in_place(l, flexibility.as_mut(), faer::Par::Seq);
    let eigen = flexibility.self_adjoint_eigen(Side::Lower).map_err(solver_failed)?;
    let n = mass.nrows();
    // μ ascending; the largest belong to the rigid-body modes (μ = 1/σ), then the lowest ω.
    let kept: Vec<usize> = (0..n - rigid).rev().collect();
    let mu: Vec<f64> = kept.iter().map(|&k| eigen.S()[k]).collect();
    if mu.iter().any(|&m| m <= 0.0) {
        return Err(ModalError::StiffnessSingular);
    }
    // φ = L⁻ᵀ v has φᵀ M φ = μ; T = φ / sqrt(μ) is M-orthonormal.
    let mut basis = Mat::from_fn(n, kept.len(), |i, j| eigen.U()[(i, kept[j])]);
    solve_upper_triangular_in_place(l.transpose(), basis.as_mut(), faer::Par::Seq);
    for (j, m) in mu.iter().enumerate() {
        let scale = 1.0 / m.sqrt();
        for i in 0..n {
            basis[(i, j)] *= scale;
        }
    }
    let frequencies = mu.iter().map(|m| (1.0 / m - shift).max(0.0).sqrt()).collect();
    Ok((basis, frequencies))
}

/// Number of rigid-body modes: the dimension of the null space of K, counted as the eigenvalues of the
/// Jacobi-scaled stiffness D^(−1/2) K D^(−1/2) (D = diag K, unit diagonal) below 1e-11. The scaling
/// makes the count independent of units and of how light or heavy the model is; rigid-body motions
/// (a free torsional drive) are exact null vectors of K, so their eigenvalues sit at round-off. They
/// are the lowest modes of the mass-normalised stiffness too, and are left out of the modal basis.
pub(crate) fn rigid_body_modes(stiffness: &Mat<f64>) -> Result<usize, ModalError> {
    let n = stiffness.nrows();
    let scale: Vec<f64> = (0..n).map(|i| 1.0 / stiffness[(i, i)].abs().sqrt()).collect();
    if scale.iter().any(|s| !s.is_finite()) {
        // A DOF without any stiffness is a rigid-body mode of its own.
        return Ok(scale.iter().filter(|s| !s.is_finite()).count());
    }
    let scaled = Mat::from_fn(n, n, |i, j| stiffness[(i, j)] * scale[i] * scale[j]);
    let eigenvalues = scaled.self_adjoint_eigenvalues(Side::Lower).map_err(solver_failed)?;
    Ok(eigenvalues.iter().filter(|w| w.abs() <= 1e-11).count())
}

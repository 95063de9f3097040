//! Complex modal analysis of the first-order form (docs/physics.md section 6.5).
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
//! Eigenvalues s = −σ ± iω_d come in conjugate pairs; each mode is reported once, with ω_d > 0, its
//! damping ratio ζ = σ/|s|, its logarithmic decrement δ = 2πσ/ω_d = 2πζ/√(1 − ζ²) (the log of the
//! ratio of successive peaks) and its shape q̂ = T η̂ on all DOFs.
//!
//! Overdamped roots are not modes. A modal coordinate damped beyond critical (ζ ≥ 1, e.g. the high
//! modes under stiffness-proportional damping, ζ = βω/2) has two real roots and decays without
//! vibrating. A root counts as overdamped when ω_d < [`OVERDAMPED_FREQUENCY_FRACTION`] · |s|, i.e.
//! ζ > √(1 − 0.1²) = 0.995, δ > 62.5: such a motion loses all but e⁻⁶ of its amplitude within a tenth
//! of its "period", so there is nothing to call a vibration. The threshold is well clear of both sides
//! on the shipped rotor. In exact arithmetic the overdamped roots at rest are real; the spin gives them
//! an imaginary part (the gyroscopic moment turns a decaying deflection at a rate ∝ Ω), measured
//! ω_d/|s| ≈ 3.5e-7 per LPR rpm: 1.8e-3 at 5000 rpm, 3.3e-2 at 100 000 rpm (the command line's speed
//! limit); round-off splits clusters of equal real roots by ~1e-14 |s|. Its vibration modes have
//! ω_d ≥ 0.46 |s| (ζ ≤ 0.89) at every speed. Overdamped roots are listed apart in
//! [`ModalResult::overdamped_roots`], with their decay rates σ.
//!
//! Whirl: a node moving as `Re[(x̂, ŷ) e^{iω t}]` whirls about +z when `Im(conj(x̂) ŷ) < 0` (y lags x).
//! A mode's whirl index over one rotor's nodes is
//! `w = −2 Σ Im(conj(x̂) ŷ) / Σ (|x̂|² + |ŷ|²)` ∈ [−1, 1], +1 for circular whirl about +z. The mode is
//! forward for that rotor when the sign of w matches the rotor's spin sense (the HPR spins about −z in
//! counter-rotation, so its forward modes whirl about −z).
//!
//! ```
//! use rubsim::{config::RotorConfig, model::Model, solve::modal::{ModalOptions, ModalProblem}};
//! let model = Model::single_rotor(&RotorConfig::default_rotor(), rubsim::config::RotorId::Lpr).unwrap();
//! let problem = ModalProblem::new(&model, &ModalOptions::default()).unwrap();
//! let first = problem.frequencies_hz(0.0).unwrap()[0];
//! assert!((first - 53.0).abs() < 0.5); // the independent reference: LPR alone, 53.0 Hz at rest
//! ```

use super::eigen;
use super::modal_damping::ModalDamping;
use crate::config::RotorId;
use crate::model::{Dof, Model, SparseMatrix};
use faer::{Mat, Side, c64};
use std::f64::consts::PI;
use std::fmt;

/// How to set up the eigenproblem.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModalOptions {
    /// Include the damping (bearings, Rayleigh, modal damping ratios); `false` gives the undamped
    /// Campbell diagram.
    pub damped: bool,
    /// Linear rub springs, N/m, one per rub section of the model (empty: none).
    pub rub_springs_n_m: Vec<f64>,
}

impl ModalOptions {
    /// No rub springs.
    pub fn without_rub(damped: bool) -> ModalOptions {
        ModalOptions { damped, rub_springs_n_m: Vec::new() }
    }

    /// Every rub section of `model` as a linear spring: `stiffness_n_m` for all, or each section's
    /// own ([`crate::model::RubSite::modal_spring_n_m`]) when `None`.
    pub fn with_rub_springs(model: &Model, damped: bool, stiffness_n_m: Option<f64>) -> ModalOptions {
        let rub_springs_n_m = match stiffness_n_m {
            Some(k) => vec![k; model.rubs.len()],
            None => model.modal_rub_springs_n_m(),
        };
        ModalOptions { damped, rub_springs_n_m }
    }
}

/// Why a modal analysis failed.
#[derive(Debug, Clone, PartialEq)]
pub enum ModalError {
    /// The mass matrix is not positive definite (a node without mass or inertia).
    MassNotPositiveDefinite,
    /// K is singular beyond its rigid-body modes, or not positive semi-definite.
    StiffnessSingular,
    /// A rub spring was asked of a model without a rub section.
    NoRubSection,
    /// The eigenvalue iteration did not converge.
    EigenSolverFailed(String),
    /// A speed that is not a finite number.
    InvalidSpeed(f64),
    /// The model is too large for the dense eigenproblem.
    TooLarge(DenseSizeError),
}

impl fmt::Display for ModalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModalError::MassNotPositiveDefinite => {
                write!(f, "the mass matrix is not positive definite: every DOF needs mass or inertia")
            }
            ModalError::StiffnessSingular => write!(
                f,
                "the stiffness matrix is singular or indefinite beyond its rigid-body modes \
                 (a rotor without enough bearings?)"
            ),
            ModalError::NoRubSection => {
                write!(f, "rub springs need one stiffness per rub section of the model")
            }
            ModalError::EigenSolverFailed(reason) => write!(f, "the eigenvalue solver failed: {reason}"),
            ModalError::InvalidSpeed(speed) => write!(f, "the speed must be finite, got {speed} rad/s"),
            ModalError::TooLarge(size) => write!(f, "{size}"),
        }
    }
}

impl std::error::Error for ModalError {}

/// The most free DOFs the modal analysis takes: it is dense, O(n²) memory and O(n³) time.
///
/// Measured on refined default rotors, the undamped analysis at one speed peaks at
/// [`MODAL_DENSE_MATRICES`] real n × n matrices' worth of memory (the 2n × 2n state matrix, its
/// complex Hermitian form, the complex eigenvectors and the eigensolver's work, on top of the n × n
/// basis and projections) and takes 36 s on one core at 1688 DOFs: at this limit about 3.5 GB and
/// 3–4 minutes a speed. The default rotor has 148 DOFs; 3000 DOFs is a rotor of about 600 elements,
/// finer than a modal analysis of a shaft needs (its frequencies converge with a few tens of
/// elements a span). The time response of the full model is sparse and has no such limit.
pub const MODAL_MAX_DOFS: usize = 3000;

/// Peak memory of the modal analysis in real n × n matrices (n² · 8 bytes each): measured 47.5–49
/// undamped, 39–40 damped, at 568–1688 DOFs.
pub const MODAL_DENSE_MATRICES: f64 = 48.0;

/// A dense analysis refused because of the size of its model.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseSizeError {
    /// "modal analysis", "Craig–Bampton reduction".
    pub analysis: &'static str,
    pub dofs: usize,
    /// The most DOFs the analysis takes.
    pub limit_dofs: usize,
    /// Memory the analysis would need, bytes.
    pub bytes: f64,
    /// What else to do, appended to "use fewer elements" (empty, or starting with ", ").
    pub alternative: &'static str,
}

impl fmt::Display for DenseSizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the model's {} DOFs need dense matrices of {:.1} GB; the {} is limited to {} DOFs (about {} \
             elements); use fewer elements{}",
            self.dofs,
            self.bytes / 1e9,
            self.analysis,
            self.limit_dofs,
            self.limit_dofs / crate::model::dofs::DOF_PER_NODE,
            self.alternative
        )
    }
}

impl std::error::Error for DenseSizeError {}

/// Refuses, before anything is allocated, a dense analysis of more than `limit_dofs` DOFs; its
/// memory is `matrices` real n × n matrices.
pub(crate) fn check_dense_size(
    analysis: &'static str,
    dofs: usize,
    (limit_dofs, matrices): (usize, f64),
    alternative: &'static str,
) -> Result<(), DenseSizeError> {
    if dofs <= limit_dofs {
        return Ok(());
    }
    let bytes = matrices * (dofs as f64).powi(2) * std::mem::size_of::<f64>() as f64;
    Err(DenseSizeError { analysis, dofs, limit_dofs, bytes, alternative })
}

/// Whirl of a mode over one rotor, relative to that rotor's spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Whirl {
    /// Whirls in the rotor's spin sense.
    Forward,
    /// Whirls against the rotor's spin.
    Backward,
    /// No definite sense: straight-line orbits, or any lateral mode at standstill (degenerate pairs).
    Planar,
    /// The rotor has no lateral motion in this mode.
    None,
}

impl Whirl {
    /// "FW", "BW", "planar" or "-".
    pub fn short(self) -> &'static str {
        match self {
            Whirl::Forward => "FW",
            Whirl::Backward => "BW",
            Whirl::Planar => "planar",
            Whirl::None => "-",
        }
    }
}

/// Lateral (bending) or torsional, by kinetic energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModeKind {
    Lateral,
    Torsional,
}

impl ModeKind {
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Lateral => "lateral",
            ModeKind::Torsional => "torsional",
        }
    }
}

/// One mode at one speed.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Eigenvalue s = −σ + iω_d, 1/s.
    pub eigenvalue: c64,
    /// Damped frequency ω_d/2π, Hz.
    pub frequency_hz: f64,
    /// ζ = −Re(s)/|s|.
    pub damping_ratio: f64,
    /// Logarithmic decrement δ = 2πσ/ω_d = 2πζ/√(1 − ζ²): ln of the ratio of successive peaks.
    pub log_decrement: f64,
    /// q̂ on every DOF of the full numbering (constrained DOFs are 0), scaled to max |q̂_i| = 1 on the
    /// translations (or on the twists for a torsional mode) with that entry real and positive.
    pub shape: Vec<c64>,
    /// Share of the modal kinetic energy q̂ᴴ M q̂ in each rotor, indexed by [`RotorId::index`].
    pub rotor_energy_fraction: [f64; 2],
    /// Share of the kinetic energy in the lateral DOFs (the rest is torsion).
    pub lateral_fraction: f64,
    /// Whirl index about +z over each rotor's nodes, in [−1, 1] (NaN when the rotor does not move).
    pub whirl_index: [f64; 2],
    /// Whirl relative to each rotor's own spin.
    pub whirl: [Whirl; 2],
}

impl Mode {
    pub fn kind(&self) -> ModeKind {
        if self.lateral_fraction >= 0.5 { ModeKind::Lateral } else { ModeKind::Torsional }
    }

    /// The rotor holding most of the modal kinetic energy.
    pub fn dominant_rotor(&self) -> RotorId {
        if self.rotor_energy_fraction[1] > self.rotor_energy_fraction[0] {
            RotorId::Hpr
        } else {
            RotorId::Lpr
        }
    }

    /// Whirl relative to `rotor`'s spin.
    pub fn whirl_for(&self, rotor: RotorId) -> Whirl {
        self.whirl[rotor.index()]
    }

    /// Whirl relative to the dominant rotor's spin.
    pub fn whirl_of_dominant(&self) -> Whirl {
        self.whirl_for(self.dominant_rotor())
    }

    /// Mode shape entry of a DOF of a global node.
    pub fn at(&self, node: usize, dof: Dof) -> c64 {
        self.shape[dof.of_node(node)]
    }
}

/// All modes at one speed, sorted by frequency, and the overdamped roots apart.
#[derive(Debug, Clone)]
pub struct ModalResult {
    pub lpr_speed_rad_s: f64,
    pub hpr_speed_rad_s: f64,
    pub modes: Vec<Mode>,
    /// The overdamped roots (see the module documentation), slowest decay first, both roots of a
    /// near-real conjugate pair listed: a coordinate damped beyond critical has two real roots at rest,
    /// which the spin may turn into such a pair, so their number does not change with speed. Empty
    /// without damping.
    pub overdamped_roots: Vec<c64>,
}

impl ModalResult {
    /// Decay rates σ = −Re s of the overdamped roots, 1/s, slowest first.
    pub fn overdamped_decay_rates_1_s(&self) -> Vec<f64> {
        self.overdamped_roots.iter().map(|s| -s.re).collect()
    }
}

/// A root s = −σ + iω_d with ω_d below this fraction of |s| is overdamped, not a mode (module
/// documentation: ζ > 0.995, log decrement > 62.5).
pub const OVERDAMPED_FREQUENCY_FRACTION: f64 = 0.1;

/// The eigenproblem of one model with fixed options; evaluate it at any speed.
pub struct ModalProblem<'a> {
    model: &'a Model,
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

/// Whirl indices closer to zero than this count as planar.
const PLANAR_WHIRL_INDEX: f64 = 0.05;
/// A rotor whose share of a mode's energy is below this has no whirl in it.
const NEGLIGIBLE_ENERGY: f64 = 1e-9;

impl<'a> ModalProblem<'a> {
    pub fn new(model: &'a Model, options: &ModalOptions) -> Result<Self, ModalError> {
        check_dense_size("modal analysis", model.dof_count(), (MODAL_MAX_DOFS, MODAL_DENSE_MATRICES), "")
            .map_err(ModalError::TooLarge)?;
        let rub_springs = if !options.rub_springs_n_m.is_empty() {
            if options.rub_springs_n_m.len() != model.rubs.len() {
                return Err(ModalError::NoRubSection);
            }
            model.rub_springs(&options.rub_springs_n_m)
        } else {
            SparseMatrix::zeros(model.dof_count())
        };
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
        Ok(ModalProblem {
            model,
            stiffness_correction: (!symmetric && !speed_dependent).then(|| project_sparse(&basis, &skew)),
            speed_dependent: speed_dependent.then_some(SpeedDependence { basis_stiffness, rub_springs }),
            damping,
            gyroscopic_lpr: project(&model.gyroscopic_lpr),
            gyroscopic_hpr: project(&model.gyroscopic_hpr),
            basis_frequencies_rad_s,
            basis,
        })
    }

    pub fn model(&self) -> &Model {
        self.model
    }

    /// Tᵀ (K − K_s) T and Tᵀ C T at an LPR speed: constant, or with every speed-dependent support
    /// at its rotor's speed.
    fn corrections_at(&self, lpr_speed_rad_s: f64) -> (Option<Mat<f64>>, Option<Mat<f64>>) {
        let Some(dependence) = &self.speed_dependent else {
            return (self.stiffness_correction.clone(), self.damping.clone());
        };
        let speeds = [lpr_speed_rad_s, self.model.speed_ratio * lpr_speed_rad_s];
        let stiffness = self.model.stiffness_at(speeds);
        let delta = SparseMatrix::linear_combination(&[
            (1.0, &stiffness),
            (1.0, &dependence.rub_springs),
            (-1.0, &dependence.basis_stiffness),
        ]);
        let damping = self.damping.as_ref().map(|constant| {
            let delta = SparseMatrix::linear_combination(&[
                (1.0, &self.model.damping_at(speeds)),
                (-1.0, &self.model.damping),
            ]);
            constant + project_sparse(&self.basis, &delta)
        });
        (Some(project_sparse(&self.basis, &delta)), damping)
    }

    /// The first-order matrix A of the module documentation at an LPR speed (the HPR turns at the
    /// model's speed ratio times it).
    ///
    /// With z = (W η, η̇), q = T η: ż₁ = W z₂ and ż₂ = −W z₁ − P W⁻¹ z₁ − (D + Ω G) z₂, where
    /// P = Tᵀ (K − K_s) T is zero for a symmetric, speed-independent K.
    pub fn state_matrix(&self, lpr_speed_rad_s: f64) -> Mat<f64> {
        let m = self.basis_frequencies_rad_s.len();
        let hpr_speed_rad_s = self.model.speed_ratio * lpr_speed_rad_s;
        let w = &self.basis_frequencies_rad_s;
        let (correction, damping) = self.corrections_at(lpr_speed_rad_s);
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
    fn eigen(&self, lpr_speed_rad_s: f64, vectors: bool) -> Result<(Vec<c64>, Option<Mat<c64>>), ModalError> {
        check_speed(lpr_speed_rad_s)?;
        let a = self.state_matrix(lpr_speed_rad_s);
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

    /// Damped frequencies at an LPR speed, Hz, ascending (eigenvalues only: cheaper than [`Self::modes`],
    /// and the same list).
    pub fn frequencies_hz(&self, lpr_speed_rad_s: f64) -> Result<Vec<f64>, ModalError> {
        let (eigenvalues, _) = self.eigen(lpr_speed_rad_s, false)?;
        let roots = Roots::split(&eigenvalues);
        Ok(roots.vibrating.into_iter().map(|k| eigenvalues[k].im / (2.0 * PI)).collect())
    }

    /// Every mode at an LPR speed, ascending in frequency, and the overdamped roots.
    pub fn modes(&self, lpr_speed_rad_s: f64) -> Result<ModalResult, ModalError> {
        self.lowest_modes(lpr_speed_rad_s, usize::MAX, &|_, _| {})
    }

    /// The `count` lowest modes at an LPR speed (all of them for `usize::MAX`) and every overdamped
    /// root. Each shape costs O(n²) for n DOFs, all of them together about as much as the
    /// eigensolution; `progress(done, total)` is called after the eigensolution (done = 0) and after
    /// each shape.
    pub fn lowest_modes(
        &self,
        lpr_speed_rad_s: f64,
        count: usize,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<ModalResult, ModalError> {
        let (eigenvalues, vectors) = self.eigen(lpr_speed_rad_s, true)?;
        let vectors = vectors.expect("eigenvectors requested");
        let m = self.basis_frequencies_rad_s.len();
        let standstill = lpr_speed_rad_s == 0.0;
        let roots = Roots::split(&eigenvalues);
        let total = roots.vibrating.len().min(count);
        progress(0, total);
        let modes = roots.vibrating[..total]
            .iter()
            .enumerate()
            .map(|(done, &k)| {
                // The lower half of y is η̇ = s η.
                let eta = Mat::from_fn(m, 1, |i, _| vectors[(m + i, k)] / eigenvalues[k]);
                let free: Vec<c64> = (0..self.model.dof_count())
                    .map(|i| (0..m).map(|j| eta[(j, 0)] * self.basis[(i, j)]).sum())
                    .collect();
                let mode = self.describe(eigenvalues[k], &free, standstill);
                progress(done + 1, total);
                mode
            })
            .collect();
        Ok(ModalResult {
            lpr_speed_rad_s,
            hpr_speed_rad_s: self.model.speed_ratio * lpr_speed_rad_s,
            modes,
            overdamped_roots: roots.overdamped.into_iter().map(|k| eigenvalues[k]).collect(),
        })
    }

    /// Energies, whirl and normalised shape of one eigenpair.
    fn describe(&self, eigenvalue: c64, free_shape: &[c64], standstill: bool) -> Mode {
        let model = self.model;
        let n = model.dof_count();

        // Kinetic-energy split: e_i = Re(conj(q̂_i) (M q̂)_i); M couples neither rotors nor lateral/torsion.
        let mut rotor_energy = [0.0; 2];
        let mut support_energy = 0.0;
        let mut lateral_energy = 0.0;
        for i in 0..n {
            let (columns, values) = model.mass.row(i);
            let m_q: c64 = columns.iter().zip(values).map(|(&j, &mass)| free_shape[j] * mass).sum();
            let e = (free_shape[i].conj() * m_q).re;
            // A pedestal's or a casing's energy counts towards the total only.
            match model.rotor_of_dof(i) {
                Some(rotor) => rotor_energy[rotor.index()] += e,
                None => support_energy += e,
            }
            if model.dofs.node_dof(i).1.is_lateral() {
                lateral_energy += e;
            }
        }
        let total = rotor_energy[0] + rotor_energy[1] + support_energy;
        let rotor_energy_fraction = rotor_energy.map(|e| e / total);
        let lateral_fraction = lateral_energy / total;

        let mut shape = vec![c64::new(0.0, 0.0); model.dofs.full_count()];
        for (i, value) in free_shape.iter().enumerate() {
            shape[model.dofs.full(i)] = *value;
        }
        normalise(&mut shape, lateral_fraction >= 0.5);

        let mut whirl_index = [f64::NAN; 2];
        let mut whirl = [Whirl::None; 2];
        for info in &model.rotors {
            let slot = info.id.index();
            let (mut turning, mut size) = (0.0, 0.0);
            for node in info.nodes() {
                let (x, y) = (shape[Dof::X.of_node(*node)], shape[Dof::Y.of_node(*node)]);
                turning += -2.0 * (x.conj() * y).im;
                size += x.norm_sqr() + y.norm_sqr();
            }
            let lateral_share = rotor_energy_fraction[slot] * lateral_fraction;
            if size > 0.0 && lateral_share > NEGLIGIBLE_ENERGY {
                let index = turning / size;
                whirl_index[slot] = index;
                whirl[slot] = if standstill || index.abs() < PLANAR_WHIRL_INDEX {
                    Whirl::Planar
                } else if index * model.spin_sense(info.id) > 0.0 {
                    Whirl::Forward
                } else {
                    Whirl::Backward
                };
            }
        }

        Mode {
            eigenvalue,
            frequency_hz: eigenvalue.im / (2.0 * PI),
            // + 0.0 turns the −0.0 of an undamped root into 0.0.
            damping_ratio: -eigenvalue.re / eigenvalue.norm() + 0.0,
            log_decrement: -2.0 * PI * eigenvalue.re / eigenvalue.im + 0.0,
            shape,
            rotor_energy_fraction,
            lateral_fraction,
            whirl_index,
            whirl,
        }
    }
}

fn check_speed(speed: f64) -> Result<(), ModalError> {
    if speed.is_finite() { Ok(()) } else { Err(ModalError::InvalidSpeed(speed)) }
}

fn solver_failed(e: faer::linalg::evd::EvdError) -> ModalError {
    ModalError::EigenSolverFailed(format!("{e:?}"))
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

/// A real root, or one whose frequency is below [`OVERDAMPED_FREQUENCY_FRACTION`] of its modulus.
fn is_overdamped(s: c64) -> bool {
    s.im == 0.0 || s.im.abs() < OVERDAMPED_FREQUENCY_FRACTION * s.norm()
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
        overdamped.sort_by(|&a, &b| {
            eigenvalues[b]
                .re
                .total_cmp(&eigenvalues[a].re)
                .then(eigenvalues[a].im.total_cmp(&eigenvalues[b].im))
        });
        Roots { vibrating, overdamped }
    }
}

/// Scales a shape so that its largest translation (lateral mode) or twist (torsional mode) is 1.
fn normalise(shape: &mut [c64], lateral: bool) {
    let pick = |i: usize| {
        let dof = i % crate::model::dofs::DOF_PER_NODE;
        if lateral { dof == Dof::X as usize || dof == Dof::Y as usize } else { dof == Dof::ThetaZ as usize }
    };
    let reference = (0..shape.len())
        .filter(|&i| pick(i))
        .max_by(|&a, &b| shape[a].norm().total_cmp(&shape[b].norm()))
        .map(|i| shape[i]);
    if let Some(reference) = reference.filter(|r| r.norm() > 0.0) {
        let scale = reference.inv();
        for value in shape.iter_mut() {
            *value *= scale;
        }
    }
}

//! Complex modal analysis: the roots s of det(s² M + s C_t + K) = 0 with
//! `C_t = C + Ω_L G_L + Ω_H G_H`, and their shapes (docs/physics.md section 6.5), by one of two
//! methods:
//!
//! - [`complete_basis`]: every root, from the first-order problem written in the complete basis of
//!   undamped modes and solved densely. Exact to round-off, O(n³) time and O(n²) memory: for models
//!   up to a few thousand DOFs.
//! - [`shift_invert`]: the roots nearest the origin, by block Arnoldi on the shift-and-invert
//!   operator of the first-order problem, with one sparse LU of s² M + s C_t + K per speed. Time and
//!   memory linear in the mesh: for fine meshes, where only the lowest modes matter.
//!
//! [`EigenMethod::Auto`] (the default) takes the complete basis up to [`AUTO_COMPLETE_MAX_DOFS`]
//! DOFs and the shift-invert method above.
//!
//! Eigenvalues s = −σ ± iω_d come in conjugate pairs; each mode is reported once, with ω_d > 0, its
//! damping ratio ζ = σ/|s|, its logarithmic decrement δ = 2πσ/ω_d = 2πζ/√(1 − ζ²) (the log of the
//! ratio of successive peaks) and its shape q̂ on all DOFs.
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

pub mod complete_basis;
pub mod shift_invert;

pub(crate) use complete_basis::{rigid_body_modes, undamped_modes};

use crate::config::RotorId;
use crate::model::{Dof, Model, SparseMatrix};
use complete_basis::CompleteBasis;
use faer::{Mat, c64};
use shift_invert::ShiftInvert;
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
    /// How the roots are computed.
    pub method: EigenMethod,
}

/// The eigensolver (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EigenMethod {
    /// The complete basis up to [`AUTO_COMPLETE_MAX_DOFS`] DOFs, the shift-invert method above.
    #[default]
    Auto,
    /// Every root, densely ([`complete_basis`]).
    Complete,
    /// The lowest roots, sparse ([`shift_invert`]).
    ShiftInvert,
}

/// The most DOFs [`EigenMethod::Auto`] solves by the complete basis, which gives every root (all
/// the overdamped ones too) at O(n³): at this size a fraction of a second a speed, and eight times
/// that at twice the size. PROPOSAL: the default rotor (148 DOFs) stays on it.
pub const AUTO_COMPLETE_MAX_DOFS: usize = 250;

impl EigenMethod {
    /// The method for a model of `dofs` DOFs: [`EigenMethod::Complete`] or
    /// [`EigenMethod::ShiftInvert`].
    pub fn resolve(self, dofs: usize) -> EigenMethod {
        match self {
            EigenMethod::Auto if dofs <= AUTO_COMPLETE_MAX_DOFS => EigenMethod::Complete,
            EigenMethod::Auto => EigenMethod::ShiftInvert,
            method => method,
        }
    }
}

impl ModalOptions {
    /// No rub springs.
    pub fn without_rub(damped: bool) -> ModalOptions {
        ModalOptions { damped, rub_springs_n_m: Vec::new(), method: EigenMethod::Auto }
    }

    /// Every rub section of `model` as a linear spring: `stiffness_n_m` for all, or each section's
    /// own ([`crate::model::RubSite::modal_spring_n_m`]) when `None`.
    pub fn with_rub_springs(model: &Model, damped: bool, stiffness_n_m: Option<f64>) -> ModalOptions {
        let rub_springs_n_m = match stiffness_n_m {
            Some(k) => vec![k; model.rubs.len()],
            None => model.modal_rub_springs_n_m(),
        };
        ModalOptions { damped, rub_springs_n_m, method: EigenMethod::Auto }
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
    /// Every root was asked of the shift-invert method, which computes the lowest ones only.
    NeedsLimit,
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
            ModalError::NeedsLimit => write!(
                f,
                "the shift-invert eigensolver computes the lowest modes only: ask for a number of modes \
                 or a frequency limit"
            ),
        }
    }
}

impl std::error::Error for ModalError {}

/// The most free DOFs the complete-basis method takes: it is dense, O(n²) memory and O(n³) time.
///
/// Measured on refined default rotors, the undamped analysis at one speed peaks at
/// [`MODAL_DENSE_MATRICES`] real n × n matrices' worth of memory (the 2n × 2n state matrix, its
/// complex Hermitian form, the complex eigenvectors and the eigensolver's work, on top of the n × n
/// basis and projections) and takes 36 s on one core at 1688 DOFs: at this limit about 3.5 GB and
/// 3–4 minutes a speed. The default rotor has 148 DOFs; 3000 DOFs is a rotor of about 600 elements,
/// finer than a modal analysis of a shaft needs (its frequencies converge with a few tens of
/// elements a span). The shift-invert method and the time response of the full model are sparse and
/// have no such limit.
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

/// Whirl indices closer to zero than this count as planar.
const PLANAR_WHIRL_INDEX: f64 = 0.05;
/// A rotor whose share of a mode's energy is below this has no whirl in it.
const NEGLIGIBLE_ENERGY: f64 = 1e-9;

/// The eigenproblem of one model with fixed options; evaluate it at any speed.
pub struct ModalProblem<'a> {
    model: &'a Model,
    method: Method,
}

/// The method a problem is solved by.
enum Method {
    /// Boxed: its projected matrices' headers make it four times the other's size.
    Complete(Box<CompleteBasis>),
    ShiftInvert(ShiftInvert),
}

/// Which vibrating modes a method is asked for (the overdamped roots come with them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Wanted {
    /// The `count` lowest in frequency.
    Lowest(usize),
    /// Those up to a frequency, rad/s, and `extra` more above it.
    Below { max_frequency_rad_s: f64, extra: usize },
}

impl Wanted {
    /// How many of the vibrating roots with these ascending frequencies (rad/s) are wanted.
    fn count(self, frequencies_rad_s: &[f64]) -> usize {
        let available = frequencies_rad_s.len();
        match self {
            Wanted::Lowest(count) => count.min(available),
            Wanted::Below { max_frequency_rad_s, extra } => {
                let below = frequencies_rad_s.iter().filter(|&&f| f <= max_frequency_rad_s).count();
                below.saturating_add(extra).min(available)
            }
        }
    }
}

/// The roots a method found at one speed.
pub(crate) struct Spectrum {
    /// The vibrating roots wanted (Im s > 0, one of each conjugate pair), ascending in frequency.
    vibrating: Vec<c64>,
    /// Their shapes on the free DOFs, when asked for.
    shapes: Vec<Vec<c64>>,
    /// The overdamped roots found, slowest decay first.
    overdamped: Vec<c64>,
}

impl<'a> ModalProblem<'a> {
    pub fn new(model: &'a Model, options: &ModalOptions) -> Result<Self, ModalError> {
        let rub_springs = if !options.rub_springs_n_m.is_empty() {
            if options.rub_springs_n_m.len() != model.rubs.len() {
                return Err(ModalError::NoRubSection);
            }
            model.rub_springs(&options.rub_springs_n_m)
        } else {
            SparseMatrix::zeros(model.dof_count())
        };
        let method = match options.method.resolve(model.dof_count()) {
            EigenMethod::ShiftInvert => Method::ShiftInvert(ShiftInvert::new(model, options, rub_springs)?),
            _ => Method::Complete(Box::new(CompleteBasis::new(model, options, rub_springs)?)),
        };
        Ok(ModalProblem { model, method })
    }

    pub fn model(&self) -> &Model {
        self.model
    }

    /// The method this problem is solved by ([`EigenMethod::Complete`] or
    /// [`EigenMethod::ShiftInvert`]).
    pub fn method(&self) -> EigenMethod {
        match self.method {
            Method::Complete(_) => EigenMethod::Complete,
            Method::ShiftInvert(_) => EigenMethod::ShiftInvert,
        }
    }

    /// Both rotors' speeds at an LPR speed.
    fn speeds(&self, lpr_speed_rad_s: f64) -> [f64; 2] {
        [lpr_speed_rad_s, self.model.speed_ratio * lpr_speed_rad_s]
    }

    fn spectrum(
        &self,
        lpr_speed_rad_s: f64,
        wanted: Wanted,
        shapes: Option<&(dyn Fn(usize, usize) + Sync)>,
    ) -> Result<Spectrum, ModalError> {
        check_speed(lpr_speed_rad_s)?;
        let speeds = self.speeds(lpr_speed_rad_s);
        match &self.method {
            Method::Complete(method) => method.spectrum(self.model, speeds, wanted, shapes),
            Method::ShiftInvert(method) => method.spectrum(self.model, speeds, wanted, shapes),
        }
    }

    /// The first-order state matrix of the complete-basis method at an LPR speed (`None` for the
    /// shift-invert method, which never forms one).
    pub fn state_matrix(&self, lpr_speed_rad_s: f64) -> Option<Mat<f64>> {
        match &self.method {
            Method::Complete(method) => Some(method.state_matrix(self.model, self.speeds(lpr_speed_rad_s))),
            Method::ShiftInvert(_) => None,
        }
    }

    /// Every damped frequency at an LPR speed, Hz, ascending (eigenvalues only: cheaper than
    /// [`Self::modes`], and the same list). The shift-invert method computes the lowest modes only
    /// and answers [`ModalError::NeedsLimit`]: see [`Self::lowest_frequencies_hz`].
    pub fn frequencies_hz(&self, lpr_speed_rad_s: f64) -> Result<Vec<f64>, ModalError> {
        self.lowest_frequencies_hz(lpr_speed_rad_s, usize::MAX)
    }

    /// The `count` lowest damped frequencies at an LPR speed, Hz, ascending (fewer when the model
    /// has fewer modes).
    pub fn lowest_frequencies_hz(&self, lpr_speed_rad_s: f64, count: usize) -> Result<Vec<f64>, ModalError> {
        let spectrum = self.spectrum(lpr_speed_rad_s, Wanted::Lowest(count), None)?;
        Ok(spectrum.vibrating.iter().map(|s| s.im / (2.0 * PI)).collect())
    }

    /// Every mode at an LPR speed, ascending in frequency, and the overdamped roots. The shift-invert
    /// method answers [`ModalError::NeedsLimit`]: see [`Self::lowest_modes`] and [`Self::modes_below`].
    pub fn modes(&self, lpr_speed_rad_s: f64) -> Result<ModalResult, ModalError> {
        self.lowest_modes(lpr_speed_rad_s, usize::MAX, &|_, _| {})
    }

    /// The modes up to `max_frequency_hz` at an LPR speed, and the `extra` next ones above it, with
    /// the overdamped roots (all of them with the complete-basis method; those with |s| up to the
    /// highest mode's with the shift-invert method).
    pub fn modes_below(
        &self,
        lpr_speed_rad_s: f64,
        max_frequency_hz: f64,
        extra: usize,
    ) -> Result<ModalResult, ModalError> {
        let wanted = Wanted::Below { max_frequency_rad_s: 2.0 * PI * max_frequency_hz, extra };
        self.result(lpr_speed_rad_s, wanted, &|_, _| {})
    }

    /// The `count` lowest modes at an LPR speed (all of them for `usize::MAX`, with the
    /// complete-basis method) and the overdamped roots (as [`Self::modes_below`] says);
    /// `progress(done, total)` is called after the eigensolution (done = 0) and after each shape.
    pub fn lowest_modes(
        &self,
        lpr_speed_rad_s: f64,
        count: usize,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<ModalResult, ModalError> {
        self.result(lpr_speed_rad_s, Wanted::Lowest(count), progress)
    }

    fn result(
        &self,
        lpr_speed_rad_s: f64,
        wanted: Wanted,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<ModalResult, ModalError> {
        let spectrum = self.spectrum(lpr_speed_rad_s, wanted, Some(progress))?;
        let standstill = lpr_speed_rad_s == 0.0;
        assert_eq!(spectrum.vibrating.len(), spectrum.shapes.len(), "a shape for every mode");
        let modes = spectrum
            .vibrating
            .iter()
            .zip(&spectrum.shapes)
            .map(|(&s, shape)| describe(self.model, s, shape, standstill))
            .collect();
        Ok(ModalResult {
            lpr_speed_rad_s,
            hpr_speed_rad_s: self.model.speed_ratio * lpr_speed_rad_s,
            modes,
            overdamped_roots: spectrum.overdamped,
        })
    }
}

/// Energies, whirl and normalised shape of one eigenpair (`free_shape` on the free DOFs).
fn describe(model: &Model, eigenvalue: c64, free_shape: &[c64], standstill: bool) -> Mode {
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

/// Modal assurance criterion of two complex shapes, |aᴴ b|² / (|a|² |b|²) (NaN when one is zero).
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let dot: c64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let norm = |v: &[c64]| v.iter().map(|x| x.norm_sqr()).sum::<f64>();
    dot.norm_sqr() / (norm(a) * norm(b))
}

/// The order of the overdamped roots: slowest decay first, then by frequency.
pub(crate) fn slowest_first(a: c64, b: c64) -> std::cmp::Ordering {
    b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im))
}

fn check_speed(speed: f64) -> Result<(), ModalError> {
    if speed.is_finite() { Ok(()) } else { Err(ModalError::InvalidSpeed(speed)) }
}

fn solver_failed(e: faer::linalg::evd::EvdError) -> ModalError {
    ModalError::EigenSolverFailed(format!("{e:?}"))
}

/// A real root, or one whose frequency is below [`OVERDAMPED_FREQUENCY_FRACTION`] of its modulus.
pub(crate) fn is_overdamped(s: c64) -> bool {
    s.im == 0.0 || s.im.abs() < OVERDAMPED_FREQUENCY_FRACTION * s.norm()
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

//! The shift-invert method: the lowest roots of a large model by block Arnoldi, at a cost linear
//! in the mesh.
//!
//! With the state y = (q, q̇/τ) the free vibration `M q̈ + C_t q̇ + K q = 0` reads ẏ = A y. For a
//! real shift σ the operator S = (A − σI)⁻¹ has the eigenvalues θ = 1/(s − σ), with A's eigenvectors:
//! the roots nearest σ become the largest in modulus, the first a Krylov method finds. Applying S
//! takes one solve with the n × n matrix Q(σ) = K + σ C_t + σ² M:
//!
//! ```text
//! (A − σI) (y₁, y₂) = (x₁, x₂)   ⇔   Q(σ) y₁ = −(M (τ x₂ + σ x₁) + C_t x₁),   y₂ = (x₁ + σ y₁)/τ
//! ```
//! Q(σ) is as sparse as the model's matrices; one sparse LU of it (faer's, with its fill-reducing
//! ordering and partial pivoting, so any topology: inter-shaft bearings and rub springs couple the
//! rotors far apart in the DOF numbering) serves every solve at one speed. Modal damping ratios add
//! the dense σ F Fᵀ to Q, taken by the Woodbury identity at r more solves.
//!
//! Block Arnoldi (blocks of [`BLOCK`] vectors, so that the double roots of an axisymmetric rotor at
//! rest, one per lateral plane, are found both) builds an orthonormal basis V of the Krylov space of
//! S and the block Hessenberg H = Vᵀ S V; the eigenpairs (θ, u) of H give the Ritz pairs
//! (σ + 1/θ, V u), whose Arnoldi residual ‖S V u − θ V u‖ is read off H. The space grows until the
//! roots asked for are converged; which roots that is comes from their order in |s − σ|: with σ well
//! below the lowest frequency that is their order in |s|, so the roots up to a modulus R are all
//! found before any beyond it. A mode of frequency f and damping ratio ζ has |s| = 2πf/√(1 − ζ²):
//! lightly damped modes come in order of frequency; the lowest `count` modes reported are the lowest
//! in frequency among the roots found, and a heavily damped mode whose |s| exceeds theirs (ζ near 1)
//! may be missing from them. The overdamped roots reported are those with |s| within the modes
//! found.
//!
//! Each root reported is checked in the original quadratic problem: its backward error
//! `‖(s² M + s C_t + K) q‖ / ((|s|² ‖M‖ + |s| ‖C_t‖ + ‖K‖) ‖q‖)` (∞-norms) is at most
//! [`BACKWARD_ERROR_TOLERANCE`], or the space grows further.
//!
//! Rigid-body motions are left out, as the complete-basis method leaves them out of its basis: the
//! roots s = 0 (|s| below [`RIGID_FRACTION`] σ), and any root whose shape is such a motion (the decay
//! of a free rigid spin under mass-proportional damping).
//!
//! Cost per speed: one sparse LU and m solves of O(nnz) for a space of m vectors, O(n m²) for the
//! orthogonalisation and O(m³) for H's eigenproblems, and O(m³) more for each cluster of equal
//! roots (at rest, every lateral mode of an axisymmetric rotor); memory O(n m).

use super::{ModalError, ModalOptions, Spectrum, Wanted, is_overdamped, mac, slowest_first, solver_failed};
use crate::model::{Model, SparseMatrix};
use crate::solve::eigen;
use crate::solve::low_rank::LowRank;
use crate::solve::modal_damping::ModalDamping;
use crate::solve::vector::dot;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, MatMut, MatRef, Par, c64};

/// The shift σ, rad/s (1 Hz): well below a rotor's lowest mode, so that the roots come in order of
/// |s|, and away from zero, so that Q(σ) is regular with a rigid-body mode. PROPOSAL.
pub const SHIFT_RAD_S: f64 = 2.0 * std::f64::consts::PI;

/// The velocity scale τ of the state (q, q̇/τ), 1/s: of the order of the modes' |s|, so that both
/// halves of a shape weigh alike in the orthogonalisation.
const VELOCITY_SCALE_1_S: f64 = 2.0 * std::f64::consts::PI * 100.0;

/// Arnoldi block size: the multiplicity of a root it always finds.
pub const BLOCK: usize = 2;

/// The most vectors the Krylov space holds (memory 2n · 8 bytes each).
pub const MAX_KRYLOV_VECTORS: usize = 400;

/// A Ritz pair counts as converged when its Arnoldi residual is below this fraction of |θ|.
const ARNOLDI_TOLERANCE: f64 = 1e-11;

/// The largest backward error a reported root may have in the quadratic problem.
pub const BACKWARD_ERROR_TOLERANCE: f64 = 1e-10;

/// Without damping (C_t skew, K symmetric) a root's real part below this fraction of |s| is round-off
/// and is set to 0: the roots of a conservative gyroscopic system are imaginary.
const CONSERVATIVE_REAL_PART: f64 = 1e-8;

/// A root with |s| below this fraction of σ (1 mHz) is a rigid-body motion, s = 0 to round-off.
/// Undamped, s = 0 is a defective double root (the motion r and the drift t r), which round-off
/// moves by O(√ε) |θ|⁻¹: measured 7e-5 rad/s, 1e-5 σ.
pub const RIGID_FRACTION: f64 = 1e-3;

/// The problem of one model with fixed options.
pub(crate) struct ShiftInvert {
    /// Include C(Ω) and the modal damping.
    damped: bool,
    /// The options' rub springs (zero without).
    rub_springs: SparseMatrix,
    /// F of the modal damping C_m = F Fᵀ, when damped and the model has modal damping ratios.
    modal_damping: Option<LowRank>,
}

impl ShiftInvert {
    pub(super) fn new(
        model: &Model,
        options: &ModalOptions,
        rub_springs: SparseMatrix,
    ) -> Result<ShiftInvert, ModalError> {
        // M is block diagonal by node with SPD blocks when every DOF has mass or inertia; a DOF
        // without any makes the problem degenerate.
        if (0..model.dof_count()).any(|i| model.mass.get(i, i) <= 0.0) {
            return Err(ModalError::MassNotPositiveDefinite);
        }
        let modal_damping =
            if options.damped { ModalDamping::of(model)?.map(|m| m.factor().clone()) } else { None };
        Ok(ShiftInvert { damped: options.damped, rub_springs, modal_damping })
    }

    /// The roots `wanted` asks for at the rotors' speeds, the overdamped ones found with them, and
    /// the shapes when `shapes` is given (called as `shapes(done, total)`).
    pub(super) fn spectrum(
        &self,
        model: &Model,
        speeds_rad_s: [f64; 2],
        wanted: Wanted,
        shapes: Option<&(dyn Fn(usize, usize) + Sync)>,
    ) -> Result<Spectrum, ModalError> {
        match wanted {
            Wanted::Lowest(usize::MAX) => return Err(ModalError::NeedsLimit),
            Wanted::Below { max_frequency_rad_s, .. } if !max_frequency_rad_s.is_finite() => {
                return Err(ModalError::NeedsLimit);
            }
            _ => {}
        }
        let operator = Operator::new(self, model, speeds_rad_s)?;
        Ok(find(&operator, wanted)?.into_spectrum(shapes))
    }
}

/// The roots `wanted` asks for, growing the Krylov space by a third until they have converged.
fn find<'o>(operator: &'o Operator<'o>, wanted: Wanted) -> Result<Found<'o>, ModalError> {
    let mut arnoldi = Arnoldi::new(2 * operator.n);
    let mut size = arnoldi.round(match wanted {
        Wanted::Lowest(count) => count.saturating_mul(4).saturating_add(20),
        Wanted::Below { .. } => 40,
    });
    loop {
        arnoldi.extend_to(size, operator)?;
        if let Some(found) = arnoldi.converged(operator, wanted)? {
            return Ok(found);
        }
        if size == arnoldi.limit() {
            return Err(ModalError::EigenSolverFailed(format!(
                "the shift-invert Arnoldi method did not converge within {size} vectors: ask for fewer \
                 modes or a lower frequency limit"
            )));
        }
        size = arnoldi.round(size + size / 3 + BLOCK);
    }
}

/// The undamped modes of a non-rotating structure, K φ = ω² M φ with K symmetric positive
/// semi-definite, up to `max_frequency_rad_s`: ascending, M-orthonormal real shapes with their ω,
/// rigid-body modes left out (the sparse counterpart of [`super::undamped_modes`]).
///
/// Each mode is a root pair ±iω whose shape is a complex multiple of φ, or, for a double root (the
/// two planes of an axisymmetric rotor), any complex combination of the pair's φ. The real and
/// imaginary parts of a cluster's shapes span its real eigenspace; M-orthonormalised, they give as
/// many shapes as the cluster has roots.
pub(crate) fn undamped_modes_below(
    mass: &SparseMatrix,
    stiffness: &SparseMatrix,
    max_frequency_rad_s: f64,
) -> Result<(Vec<Vec<f64>>, Vec<f64>), ModalError> {
    let n = mass.size();
    let operator = Operator::from_matrices(mass, stiffness.clone(), SparseMatrix::zeros(n), None)?;
    // A little beyond the limit, so that a cluster at the limit comes whole; cut below at whole
    // clusters.
    let reach = max_frequency_rad_s * (1.0 + 2.0 * CLUSTER_TOLERANCE);
    let found = find(&operator, Wanted::Below { max_frequency_rad_s: reach, extra: 0 })?;
    let (mut shapes, mut frequencies): (Vec<Vec<f64>>, Vec<f64>) = (Vec::new(), Vec::new());
    // M φ of each shape kept, for the M-inner products with the next ones.
    let mut mass_shapes: Vec<Vec<f64>> = Vec::new();
    let roots = &found.vibrating;
    let mut k = 0;
    while k < roots.len() && roots[k].0.im <= max_frequency_rad_s {
        let omega = roots[k].0.im;
        let size = roots[k..].iter().take_while(|(s, _)| s.im - omega <= CLUSTER_TOLERANCE * omega).count();
        // The parts largest first, each kept when more than 1e-6 of the largest is left of it: a
        // shape's part that is round-off (its phase made it nearly real or imaginary) never enters.
        let mut parts: Vec<(f64, Vec<f64>)> = roots[k..k + size]
            .iter()
            .flat_map(|(_, q)| {
                [q.iter().map(|v| v.re).collect::<Vec<f64>>(), q.iter().map(|v| v.im).collect()]
            })
            .map(|part| (m_norm(mass, &part), part))
            .collect();
        parts.sort_by(|a, b| b.0.total_cmp(&a.0));
        // Made M-orthogonal to the shapes before too: exactly so for modes of other frequencies, and
        // it removes what a close neighbour's shape left in these.
        let largest = parts.first().map_or(0.0, |p| p.0);
        let before = shapes.len();
        for (_, part) in parts {
            if shapes.len() - before == size {
                break;
            }
            if let Some((shape, mass_shape)) =
                m_orthonormal(mass, &shapes, &mass_shapes, part, 1e-6 * largest)
            {
                shapes.push(shape);
                mass_shapes.push(mass_shape);
            }
        }
        if shapes.len() - before < size {
            return Err(ModalError::EigenSolverFailed(format!(
                "the {size} undamped modes at {:.6} Hz gave {} independent real shapes",
                omega / (2.0 * std::f64::consts::PI),
                shapes.len() - before
            )));
        }
        frequencies.extend(roots[k..k + size].iter().map(|(s, _)| s.im));
        k += size;
    }
    Ok((shapes, frequencies))
}

/// M v.
fn mass_times(mass: &SparseMatrix, v: &[f64]) -> Vec<f64> {
    let mut product = vec![0.0; v.len()];
    mass.mul_add(1.0, v, &mut product);
    product
}

/// √(vᵀ M v).
fn m_norm(mass: &SparseMatrix, v: &[f64]) -> f64 {
    dot(v, &mass_times(mass, v)).sqrt()
}

/// `v` made M-orthogonal to the M-orthonormal `basis` (whose M b are `mass_basis`: the inner products
/// (M b)ᵀ v need no product with M) and M-normalised (modified Gram–Schmidt, twice), with its M v; or
/// `None` when no more than `threshold` of its M-norm is left (it lies in their span).
fn m_orthonormal(
    mass: &SparseMatrix,
    basis: &[Vec<f64>],
    mass_basis: &[Vec<f64>],
    mut v: Vec<f64>,
    threshold: f64,
) -> Option<(Vec<f64>, Vec<f64>)> {
    assert_eq!(basis.len(), mass_basis.len(), "M b for every b");
    for _ in 0..2 {
        for (b, mass_b) in basis.iter().zip(mass_basis) {
            let r = dot(mass_b, &v);
            for (x, y) in v.iter_mut().zip(b) {
                *x -= r * y;
            }
        }
    }
    let mut mass_v = mass_times(mass, &v);
    let norm = dot(&v, &mass_v).sqrt();
    if norm <= threshold || norm.is_nan() {
        return None;
    }
    v.iter_mut().for_each(|x| *x /= norm);
    mass_v.iter_mut().for_each(|x| *x /= norm);
    Some((v, mass_v))
}

/// S = (A − σI)⁻¹ at one speed.
struct Operator<'a> {
    n: usize,
    mass: &'a SparseMatrix,
    /// K(Ω) with the rub springs.
    stiffness: SparseMatrix,
    /// C(Ω) (when damped) + Ω_L G_L + Ω_H G_H.
    damping: SparseMatrix,
    modal_damping: Option<&'a LowRank>,
    /// The LU of Q(σ) without the modal damping.
    lu: faer::sparse::linalg::solvers::Lu<usize, f64>,
    /// With modal damping: Y = Q₀⁻¹ F and the LU of I + σ Fᵀ Y.
    woodbury: Option<(Mat<f64>, faer::linalg::solvers::PartialPivLu<f64>)>,
    /// ∞-norms of M, C_t (with the modal damping) and K, for the backward error.
    norms: [f64; 3],
    /// C_t is skew and K symmetric: the roots are exactly imaginary.
    conservative: bool,
}

/// ‖A‖_∞, the largest row sum of |a_ij|.
fn infinity_norm(matrix: &SparseMatrix) -> f64 {
    (0..matrix.size()).map(|i| matrix.row(i).1.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

impl<'a> Operator<'a> {
    fn new(problem: &'a ShiftInvert, model: &'a Model, speeds_rad_s: [f64; 2]) -> Result<Self, ModalError> {
        let [lpr, hpr] = speeds_rad_s;
        let stiffness = SparseMatrix::linear_combination(&[
            (1.0, &model.stiffness_at(speeds_rad_s)),
            (1.0, &problem.rub_springs),
        ]);
        let mut terms = vec![(lpr, &model.gyroscopic_lpr), (hpr, &model.gyroscopic_hpr)];
        let support_damping = model.damping_at(speeds_rad_s);
        if problem.damped {
            terms.push((1.0, &support_damping));
        }
        let damping = SparseMatrix::linear_combination(&terms);
        Operator::from_matrices(&model.mass, stiffness, damping, problem.modal_damping.as_ref())
    }

    /// S of the problem (M, C_t + F Fᵀ, K), `modal_damping` F.
    fn from_matrices(
        mass: &'a SparseMatrix,
        stiffness: SparseMatrix,
        damping: SparseMatrix,
        modal_damping: Option<&'a LowRank>,
    ) -> Result<Self, ModalError> {
        let n = mass.size();
        let sigma = SHIFT_RAD_S;
        let q =
            SparseMatrix::linear_combination(&[(1.0, &stiffness), (sigma, &damping), (sigma * sigma, mass)]);
        let triplets: Vec<Triplet<usize, usize, f64>> =
            q.iter().map(|(i, j, v)| Triplet { row: i, col: j, val: v }).collect();
        let singular =
            || ModalError::EigenSolverFailed(format!("K + σ C_t + σ² M is singular at σ = {sigma} rad/s"));
        let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
            .map_err(|e| ModalError::EigenSolverFailed(format!("{e:?}")))?;
        let lu = matrix.sp_lu().map_err(|_| singular())?;
        let woodbury = modal_damping.map(|f| {
            let r = f.rank();
            let mut y = Mat::from_fn(n, r, |i, j| f.column(j)[i]);
            lu.solve_in_place(y.as_mut());
            let capacitance = Mat::from_fn(r, r, |i, j| {
                let identity = if i == j { 1.0 } else { 0.0 };
                identity + sigma * (0..n).map(|k| f.column(i)[k] * y[(k, j)]).sum::<f64>()
            });
            (y, capacitance.partial_piv_lu())
        });
        let modal_norm = modal_damping.map_or(0.0, |f| {
            // ‖F Fᵀ‖_∞ ≤ max_i Σ_k |F_ik| ‖F_k‖_1.
            let column_sums: Vec<f64> =
                (0..f.rank()).map(|k| f.column(k).iter().map(|v| v.abs()).sum()).collect();
            (0..n)
                .map(|i| (0..f.rank()).map(|k| f.column(k)[i].abs() * column_sums[k]).sum::<f64>())
                .fold(0.0, f64::max)
        });
        let symmetric_stiffness = stiffness.iter().all(|(i, j, v)| v == stiffness.get(j, i));
        let skew_damping = damping.iter().all(|(i, j, v)| v == -damping.get(j, i));
        Ok(Operator {
            n,
            mass,
            norms: [infinity_norm(mass), infinity_norm(&damping) + modal_norm, infinity_norm(&stiffness)],
            conservative: symmetric_stiffness && skew_damping && modal_damping.is_none(),
            stiffness,
            damping,
            modal_damping,
            lu,
            woodbury,
        })
    }

    /// y += scale · C_t x, modal damping included.
    fn damping_mul_add(&self, scale: f64, x: &[f64], y: &mut [f64]) {
        self.damping.mul_add(scale, x, y);
        if let Some(f) = self.modal_damping {
            f.mul_add(scale, x, y);
        }
    }

    /// Y = S X for a block of state vectors (2n × b).
    fn apply(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let (n, sigma, tau) = (self.n, SHIFT_RAD_S, VELOCITY_SCALE_1_S);
        let b = x.ncols();
        let mut lower = Mat::<f64>::zeros(n, b);
        let mut combined = vec![0.0; n];
        for j in 0..b {
            let column = x.col(j).try_as_col_major().expect("contiguous columns").as_slice();
            let (x1, x2) = column.split_at(n);
            for ((c, a), v) in combined.iter_mut().zip(x1).zip(x2) {
                *c = tau * v + sigma * a;
            }
            let rhs = lower.col_mut(j).try_as_col_major_mut().expect("contiguous columns").as_slice_mut();
            self.mass.mul_add(-1.0, &combined, rhs);
            self.damping_mul_add(-1.0, x1, rhs);
        }
        self.solve_in_place(lower.as_mut());
        for j in 0..b {
            let column = x.col(j).try_as_col_major().expect("contiguous columns").as_slice();
            for i in 0..n {
                let y1 = lower[(i, j)];
                y[(i, j)] = y1;
                y[(n + i, j)] = (column[i] + sigma * y1) / tau;
            }
        }
    }

    /// Solves Q(σ) Z = R in place, the modal damping by the Woodbury identity:
    /// (Q₀ + σ F Fᵀ)⁻¹ R = Z₀ − Y (I + σ Fᵀ Y)⁻¹ σ Fᵀ Z₀, Z₀ = Q₀⁻¹ R.
    fn solve_in_place(&self, mut z: MatMut<'_, f64>) {
        self.lu.solve_in_place(z.as_mut());
        if let (Some((y, capacitance)), Some(f)) = (&self.woodbury, self.modal_damping) {
            let (n, r, b) = (self.n, f.rank(), z.ncols());
            let mut projected = Mat::from_fn(r, b, |k, j| {
                SHIFT_RAD_S * (0..n).map(|i| f.column(k)[i] * z[(i, j)]).sum::<f64>()
            });
            capacitance.solve_in_place(projected.as_mut());
            faer::linalg::matmul::matmul(z, Accum::Add, y, &projected, -1.0, Par::Seq);
        }
    }

    /// The backward error of (s, q) in the quadratic problem (module documentation).
    fn backward_error(&self, s: c64, q: &[c64]) -> f64 {
        let n = self.n;
        let (re, im): (Vec<f64>, Vec<f64>) = q.iter().map(|v| (v.re, v.im)).unzip();
        let product = |apply: &dyn Fn(&[f64], &mut [f64])| -> Vec<c64> {
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            apply(&re, &mut a);
            apply(&im, &mut b);
            a.into_iter().zip(b).map(|(x, y)| c64::new(x, y)).collect()
        };
        let mq = product(&|x, y| self.mass.mul_add(1.0, x, y));
        let cq = product(&|x, y| self.damping_mul_add(1.0, x, y));
        let kq = product(&|x, y| self.stiffness.mul_add(1.0, x, y));
        let residual = (0..n).map(|i| (s * s * mq[i] + s * cq[i] + kq[i]).norm()).fold(0.0, f64::max);
        let size = q.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let [m, c, k] = self.norms;
        residual / ((s.norm_sqr() * m + s.norm() * c + k) * size)
    }
}

/// The Krylov space: V (2n × m, orthonormal) and H (m + b × m), S V_m = V_{m+b} H.
struct Arnoldi {
    dimension: usize,
    basis: Mat<f64>,
    hessenberg: Mat<f64>,
    /// Columns of V built.
    size: usize,
    /// State of the deterministic start and restart vectors.
    seed: u64,
}

impl Arnoldi {
    fn new(dimension: usize) -> Arnoldi {
        let limit = dimension.min(MAX_KRYLOV_VECTORS);
        let mut arnoldi = Arnoldi {
            dimension,
            basis: Mat::zeros(dimension, limit + BLOCK),
            hessenberg: Mat::zeros(limit + BLOCK, limit),
            size: 0,
            seed: 0x9E37_79B9_7F4A_7C15,
        };
        for j in 0..BLOCK.min(dimension) {
            arnoldi.fresh_column(j);
        }
        arnoldi
    }

    /// The largest space: the state's dimension, or [`MAX_KRYLOV_VECTORS`].
    fn limit(&self) -> usize {
        self.hessenberg.ncols()
    }

    /// `size` rounded up to whole blocks, within the limit.
    fn round(&self, size: usize) -> usize {
        size.div_ceil(BLOCK).saturating_mul(BLOCK).min(self.limit())
    }

    /// Column j of V: a pseudo-random vector orthonormal to the columns before it.
    fn fresh_column(&mut self, j: usize) {
        for i in 0..self.dimension {
            // xorshift64*: reproducible, and unrelated to the matrices' structure.
            self.seed ^= self.seed >> 12;
            self.seed ^= self.seed << 25;
            self.seed ^= self.seed >> 27;
            let value = self.seed.wrapping_mul(0x2545_F491_4F6C_DD1D);
            self.basis[(i, j)] = (value >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        }
        for _ in 0..2 {
            let coefficients = self.basis.subcols(0, j).transpose() * self.basis.col(j);
            let correction = self.basis.subcols(0, j) * &coefficients;
            let mut column = self.basis.col_mut(j);
            column -= &correction;
        }
        let norm = self.basis.col(j).norm_l2();
        let mut column = self.basis.col_mut(j);
        column /= norm;
    }

    /// Grows V to `size` columns (whole blocks).
    fn extend_to(&mut self, size: usize, operator: &Operator<'_>) -> Result<(), ModalError> {
        while self.size < size {
            let j = self.size;
            let b = BLOCK.min(self.dimension - j);
            let mut block = Mat::<f64>::zeros(self.dimension, b);
            operator.apply(self.basis.subcols(j, b), block.as_mut());
            if block.norm_l2().is_nan() {
                return Err(ModalError::EigenSolverFailed("the shift-invert solve gave NaN".into()));
            }
            // Block classical Gram–Schmidt, twice (enough for orthogonality to round-off).
            let known = j + b;
            for _ in 0..2 {
                let coefficients = self.basis.subcols(0, known).transpose() * &block;
                faer::linalg::matmul::matmul(
                    block.as_mut(),
                    Accum::Add,
                    self.basis.subcols(0, known),
                    &coefficients,
                    -1.0,
                    Par::Seq,
                );
                let mut h = self.hessenberg.as_mut().submatrix_mut(0, j, known, b);
                h += &coefficients;
            }
            // The next block: the new directions, orthonormalised one after the other. A direction
            // that is (nearly) in the space already ends the Krylov sequence there (H's entry 0) and
            // is replaced by a fresh one, so that the space keeps growing.
            let next = known.min(self.dimension);
            let columns = b.min(self.dimension - next);
            for c in 0..columns {
                let before = block.col(c).norm_l2();
                let mut direction = block.col(c).to_owned();
                for p in 0..c {
                    let previous = self.basis.col(next + p);
                    let r = previous.transpose() * &direction;
                    direction -= r * previous;
                    self.hessenberg[(next + p, j + c)] += r;
                }
                let norm = direction.norm_l2();
                if norm > 1e-10 * before.max(f64::MIN_POSITIVE) && norm > 0.0 {
                    self.basis.col_mut(next + c).copy_from(&direction / norm);
                    self.hessenberg[(next + c, j + c)] = norm;
                } else {
                    self.fresh_column(next + c);
                }
            }
            self.size = known;
        }
        Ok(())
    }

    /// The roots `wanted` asks for when they have all converged in the space built so far.
    fn converged<'o>(
        &self,
        operator: &'o Operator<'o>,
        wanted: Wanted,
    ) -> Result<Option<Found<'o>>, ModalError> {
        let m = self.size;
        let h = self.hessenberg.submatrix(0, 0, m, m);
        let (thetas, vectors) = eigen::eigen(h, true).map_err(solver_failed)?;
        let mut vectors = vectors.expect("eigenvectors requested");
        // The Ritz pairs nearest σ first.
        let mut order: Vec<usize> = (0..m).filter(|&k| thetas[k].norm() > 0.0).collect();
        order.sort_by(|&a, &b| thetas[b].norm().total_cmp(&thetas[a].norm()));
        separate_clusters(h, &thetas, &mut vectors);
        let tail = m.saturating_sub(BLOCK);
        let exhausted = m == self.dimension;
        let mut roots = Vec::new();
        for &k in &order {
            let norm = (0..m).map(|i| vectors[(i, k)].norm_sqr()).sum::<f64>().sqrt();
            // ‖S V u − θ V u‖ = ‖H(m.., m−b..m) u(m−b..m)‖ for ‖u‖ = 1.
            let residual = (0..BLOCK.min(self.hessenberg.nrows() - m))
                .map(|r| {
                    (tail..m).map(|c| vectors[(c, k)] * self.hessenberg[(m + r, c)]).sum::<c64>().norm_sqr()
                })
                .sum::<f64>()
                .sqrt()
                / norm;
            if !exhausted && residual > ARNOLDI_TOLERANCE * thetas[k].norm() {
                break;
            }
            let mut s = c64::new(SHIFT_RAD_S, 0.0) + thetas[k].inv();
            // Round-off only: a real part that is not small (a divergent root of an indefinite K) stays.
            if operator.conservative && s.re.abs() <= CONSERVATIVE_REAL_PART * s.norm() {
                s.re = 0.0;
            }
            roots.push(Ritz { s, coefficients: (0..m).map(|i| vectors[(i, k)] / norm).collect() });
        }
        let Some(found) = Found::select(self, operator, roots, wanted, exhausted) else {
            return Ok(None);
        };
        Ok(found.checked())
    }
}

/// Eigenvalues of H closer than this, relative to their modulus, form a cluster.
const CLUSTER_TOLERANCE: f64 = 1e-8;

/// New eigenvectors of H for its clusters of (nearly) equal eigenvalues: the double roots of an
/// axisymmetric rotor at rest, one per lateral plane.
///
/// The eigenvectors a Schur decomposition gives for such a cluster are computed by back-substitution
/// through the tiny differences of its eigenvalues and come out mixed with the other eigenvectors
/// (measured: backward errors of 1e-5 where a simple root's are 1e-14). The cluster's eigenspace
/// itself is well determined: two steps of inverse iteration with H − θ̄I (θ̄ the cluster's mean,
/// moved off it by 1e-12 so that the matrix stays regular) from the vectors found remove what lies
/// outside it, and Gram–Schmidt within the cluster keeps them independent.
fn separate_clusters(h: MatRef<'_, f64>, thetas: &[c64], vectors: &mut Mat<c64>) {
    let m = thetas.len();
    let mut done = vec![false; m];
    for k in 0..m {
        if done[k] || thetas[k].norm() == 0.0 {
            continue;
        }
        let tolerance = CLUSTER_TOLERANCE * thetas[k].norm();
        let cluster: Vec<usize> =
            (k..m).filter(|&j| !done[j] && (thetas[j] - thetas[k]).norm() <= tolerance).collect();
        for &j in &cluster {
            done[j] = true;
        }
        if cluster.len() < 2 {
            continue;
        }
        let mean = cluster.iter().map(|&j| thetas[j]).sum::<c64>() / cluster.len() as f64;
        let shift = mean * (1.0 + 1e-12);
        let shifted = Mat::from_fn(m, m, |i, j| {
            c64::new(h[(i, j)], 0.0) - if i == j { shift } else { c64::new(0.0, 0.0) }
        });
        let lu = shifted.partial_piv_lu();
        let mut block = Mat::from_fn(m, cluster.len(), |i, c| vectors[(i, cluster[c])]);
        for _ in 0..2 {
            lu.solve_in_place(block.as_mut());
            for c in 0..cluster.len() {
                for p in 0..c {
                    let r: c64 = (0..m).map(|i| block[(i, p)].conj() * block[(i, c)]).sum();
                    for i in 0..m {
                        let v = block[(i, p)];
                        block[(i, c)] -= r * v;
                    }
                }
                let norm = (0..m).map(|i| block[(i, c)].norm_sqr()).sum::<f64>().sqrt();
                for i in 0..m {
                    block[(i, c)] /= norm;
                }
            }
        }
        for (c, &j) in cluster.iter().enumerate() {
            for i in 0..m {
                vectors[(i, j)] = block[(i, c)];
            }
        }
    }
}

/// One converged Ritz pair: the root s and the coefficients u of its state vector V u.
struct Ritz {
    s: c64,
    coefficients: Vec<c64>,
}

/// The roots chosen from the converged ones, with their shapes.
struct Found<'o> {
    operator: &'o Operator<'o>,
    /// (s, q) of the vibrating roots, ascending in frequency.
    vibrating: Vec<(c64, Vec<c64>)>,
    /// (s, q) of the overdamped roots, slowest first.
    overdamped: Vec<(c64, Vec<c64>)>,
}

impl<'o> Found<'o> {
    /// The roots `wanted` asks for from the converged prefix `roots` (nearest σ first), or `None`
    /// when the prefix does not reach far enough yet.
    fn select(
        arnoldi: &Arnoldi,
        operator: &'o Operator<'o>,
        roots: Vec<Ritz>,
        wanted: Wanted,
        exhausted: bool,
    ) -> Option<Found<'o>> {
        let n = operator.n;
        let shape = |ritz: &Ritz| -> Vec<c64> {
            (0..n)
                .map(|i| {
                    ritz.coefficients.iter().enumerate().map(|(c, &u)| u * arnoldi.basis[(i, c)]).sum::<c64>()
                })
                .collect()
        };
        let rigid: Vec<Vec<c64>> =
            roots.iter().filter(|r| r.s.norm() < RIGID_FRACTION * SHIFT_RAD_S).map(shape).collect();
        let flexible: Vec<&Ritz> =
            roots.iter().filter(|r| r.s.norm() >= RIGID_FRACTION * SHIFT_RAD_S).collect();
        let mut vibrating: Vec<&Ritz> =
            flexible.iter().copied().filter(|r| !is_overdamped(r.s) && r.s.im > 0.0).collect();
        vibrating.sort_by(|a, b| a.s.im.total_cmp(&b.s.im));
        let frequencies: Vec<f64> = vibrating.iter().map(|r| r.s.im).collect();
        let reach = roots.last().map_or(0.0, |r| (r.s - SHIFT_RAD_S).norm());
        let enough = exhausted
            || match wanted {
                Wanted::Lowest(count) => vibrating.len() >= count,
                Wanted::Below { max_frequency_rad_s, extra } => {
                    reach >= max_frequency_rad_s + SHIFT_RAD_S
                        && frequencies.iter().filter(|&&f| f > max_frequency_rad_s).count() >= extra
                }
            };
        if !enough {
            return None;
        }
        let count = wanted.count(&frequencies);
        let is_rigid = |q: &[c64]| rigid.iter().any(|r| spans(r, q));
        let vibrating = vibrating[..count].iter().map(|r| (r.s, shape(r))).collect();
        let mut overdamped: Vec<(c64, Vec<c64>)> = flexible
            .iter()
            .filter(|r| is_overdamped(r.s))
            .map(|r| (r.s, shape(r)))
            .filter(|(_, q)| !is_rigid(q))
            .collect();
        overdamped.sort_by(|a, b| slowest_first(a.0, b.0));
        Some(Found { operator, vibrating, overdamped })
    }

    /// Itself when every root's backward error is within [`BACKWARD_ERROR_TOLERANCE`].
    fn checked(self) -> Option<Found<'o>> {
        let all = self.vibrating.iter().chain(&self.overdamped);
        all.clone()
            .all(|(s, q)| self.operator.backward_error(*s, q) <= BACKWARD_ERROR_TOLERANCE)
            .then_some(self)
    }

    fn into_spectrum(self, shapes: Option<&(dyn Fn(usize, usize) + Sync)>) -> Spectrum {
        let total = self.vibrating.len();
        if let Some(progress) = shapes {
            progress(0, total);
            progress(total, total);
        }
        let (vibrating, vectors): (Vec<c64>, Vec<Vec<c64>>) = self.vibrating.into_iter().unzip();
        Spectrum {
            vibrating,
            shapes: if shapes.is_some() { vectors } else { Vec::new() },
            overdamped: self.overdamped.into_iter().map(|(s, _)| s).collect(),
        }
    }
}

/// True when `q` is a multiple of the rigid-body shape `r` (to 1e-6 of its size; a zero shape is
/// none: its MAC is NaN).
fn spans(r: &[c64], q: &[c64]) -> bool {
    1.0 - mac(r, q) < 1e-12
}

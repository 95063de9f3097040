//! Banded matrices and their LU factorisation without pivoting.
//!
//! The finite-element matrices couple only neighbouring nodes: with 5 DOFs a node every entry lies
//! within 8 of the diagonal, and the two rotors share no node. A band LU costs O(n b²) to factor and
//! O(n b) to solve instead of O(n³) and O(n²). The Newmark iteration matrix
//! J = M + γΔt(C + Ω_L G_L + Ω_H G_H) + βΔt² K has a positive definite symmetric part (M, K SPD, C PSD;
//! the gyroscopic part is skew), for which elimination without pivoting is stable; it also keeps the
//! fill-in inside the band.
//!
//! A [`BandMatrix`] is stored by diagonals, so that a product is 2b + 1 elementwise sweeps over
//! contiguous memory (they vectorise); the [`BandLu`] factors are stored by rows, the order in which
//! the triangular solves use them.
//!
//! ```
//! use rubsim::solve::banded::{BandMatrix, BandLu};
//! let mut a = BandMatrix::zeros(3, 1, 1);
//! for i in 0..3 { a.add(i, i, 4.0); }
//! for i in 0..2 { a.add(i, i + 1, 1.0); a.add(i + 1, i, -1.0); }
//! let mut lu = BandLu::factor(a.clone()).unwrap();
//! let mut x = vec![1.0, 2.0, 3.0];
//! lu.solve_in_place(&mut x);
//! let mut back = vec![0.0; 3];
//! a.mul_add(1.0, &x, &mut back);
//! assert!(back.iter().zip([1.0, 2.0, 3.0]).all(|(b, r)| (b - r).abs() < 1e-14));
//! ```

use super::vector::dot;
use crate::model::SparseMatrix;
use faer::Mat;

/// A square matrix stored by diagonals within its bands: diagonal d (0 ..= lower + upper) holds the
/// entries (i, i + d − lower), at d n + i. Each diagonal also knows the rows its nonzeros lie
/// within, and products sweep only those: a block-diagonal matrix (a reduced model's) has its far
/// diagonals nonzero only inside its largest block.
#[derive(Debug, PartialEq)]
pub struct BandMatrix {
    n: usize,
    lower: usize,
    upper: usize,
    data: Vec<f64>,
    /// Per diagonal, the rows first..last that may hold nonzeros (empty when first ≥ last).
    spans: Vec<(usize, usize)>,
}

impl Clone for BandMatrix {
    fn clone(&self) -> Self {
        BandMatrix {
            n: self.n,
            lower: self.lower,
            upper: self.upper,
            data: self.data.clone(),
            spans: self.spans.clone(),
        }
    }

    /// In place, reusing the storage (the derived one would allocate anew): the integrator copies C
    /// into its work matrix at every step of a run-up.
    fn clone_from(&mut self, source: &Self) {
        (self.n, self.lower, self.upper) = (source.n, source.lower, source.upper);
        self.data.clone_from(&source.data);
        self.spans.clone_from(&source.spans);
    }
}

/// The smallest row range holding both (empty ranges count for nothing).
fn hull(a: (usize, usize), b: (usize, usize)) -> (usize, usize) {
    match (a.0 < a.1, b.0 < b.1) {
        (true, true) => (a.0.min(b.0), a.1.max(b.1)),
        (true, false) => a,
        (false, _) => b,
    }
}

impl BandMatrix {
    pub fn zeros(n: usize, lower: usize, upper: usize) -> BandMatrix {
        let width = lower + upper + 1;
        BandMatrix { n, lower, upper, data: vec![0.0; n * width], spans: vec![(0, 0); width] }
    }

    /// The half bandwidths (lower, upper) of a dense matrix: the farthest nonzero from the diagonal.
    pub fn bandwidths(dense: &Mat<f64>) -> (usize, usize) {
        let (mut lower, mut upper) = (0, 0);
        for j in 0..dense.ncols() {
            for i in 0..dense.nrows() {
                if dense[(i, j)] != 0.0 {
                    if i > j {
                        lower = lower.max(i - j);
                    } else {
                        upper = upper.max(j - i);
                    }
                }
            }
        }
        (lower, upper)
    }

    /// A dense matrix in band storage with the given half bandwidths (entries outside are dropped, so
    /// give bandwidths that cover them).
    pub fn from_dense(dense: &Mat<f64>, lower: usize, upper: usize) -> BandMatrix {
        let mut band = BandMatrix::zeros(dense.nrows(), lower, upper);
        for i in 0..band.n {
            for j in band.columns(i) {
                band.add(i, j, dense[(i, j)]);
            }
        }
        band
    }

    /// A sparse matrix in band storage with the given half bandwidths, without a dense intermediate:
    /// O(n (lower + upper + 1)) memory. Every nonzero must lie inside the bands
    /// ([`SparseMatrix::bandwidths`] gives ones that cover them); stored zeros outside are ignored.
    pub fn from_sparse(sparse: &SparseMatrix, lower: usize, upper: usize) -> BandMatrix {
        let mut band = BandMatrix::zeros(sparse.size(), lower, upper);
        for (i, j, value) in sparse.iter() {
            if value != 0.0 {
                band.add(i, j, value);
            }
        }
        band
    }

    /// Bytes held by the storage.
    pub fn memory_bytes(&self) -> usize {
        self.data.capacity() * std::mem::size_of::<f64>()
            + self.spans.capacity() * std::mem::size_of::<(usize, usize)>()
    }

    pub fn size(&self) -> usize {
        self.n
    }

    fn slot(&self, i: usize, j: usize) -> usize {
        (j + self.lower - i) * self.n + i
    }

    /// The columns of row i inside the band.
    fn columns(&self, i: usize) -> std::ops::Range<usize> {
        i.saturating_sub(self.lower)..(i + self.upper + 1).min(self.n)
    }

    /// Entry (i, j); zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if j + self.lower < i || j > i + self.upper { 0.0 } else { self.data[self.slot(i, j)] }
    }

    /// Column j into `out` (n long): the band's rows of it, zeros elsewhere.
    pub fn column_into(&self, j: usize, out: &mut [f64]) {
        assert!(j < self.n && out.len() == self.n, "sizes");
        out.fill(0.0);
        let rows = j.saturating_sub(self.upper)..(j + self.lower + 1).min(self.n);
        for i in rows {
            out[i] = self.data[self.slot(i, j)];
        }
    }

    /// Adds to entry (i, j), which must lie inside the band.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        assert!(j + self.lower >= i && j <= i + self.upper, "({i}, {j}) is outside the band");
        let slot = self.slot(i, j);
        self.data[slot] += value;
        if value != 0.0 {
            let d = j + self.lower - i;
            self.spans[d] = hull(self.spans[d], (i, i + 1));
        }
    }

    /// self + scale · other, for matrices with the same bands.
    pub fn add_scaled(&mut self, scale: f64, other: &BandMatrix) {
        assert_eq!((self.n, self.lower, self.upper), (other.n, other.lower, other.upper));
        for (a, b) in self.data.iter_mut().zip(&other.data) {
            *a += scale * b;
        }
        for (mine, theirs) in self.spans.iter_mut().zip(&other.spans) {
            *mine = hull(*mine, *theirs);
        }
    }

    /// y += scale · A x, one diagonal at a time: y_i += scale · A(i, i + d − lower) · x_(i + d − lower).
    pub fn mul_add(&self, scale: f64, x: &[f64], y: &mut [f64]) {
        let n = self.n;
        assert!(x.len() == n && y.len() == n, "sizes");
        for (d, &(first, last)) in self.spans.iter().enumerate() {
            if first >= last {
                continue;
            }
            let diagonal = &self.data[d * n + first..d * n + last];
            let columns = &x[first + d - self.lower..last + d - self.lower];
            for ((yi, a), xj) in y[first..last].iter_mut().zip(diagonal).zip(columns) {
                *yi += scale * (a * xj);
            }
        }
    }
}

/// y −= Σ_k A_k x_k for matrices with the same bands, in one pass over each diagonal of all of them
/// (the Newmark right-hand side C_t ṽ + K q̃, with the gyroscopic terms of a speed offset a third:
/// one sweep over y instead of one a product). The terms are summed in order, then subtracted.
pub fn subtract_products<const N: usize>(y: &mut [f64], terms: [(&BandMatrix, &[f64]); N]) {
    let Some(&(first, _)) = terms.first() else {
        return;
    };
    let (n, lower) = (first.n, first.lower);
    for (a, x) in &terms {
        assert_eq!((n, lower, first.upper), (a.n, a.lower, a.upper), "bands");
        assert!(x.len() == n, "sizes");
    }
    assert_eq!(y.len(), n, "sizes");
    for d in 0..first.spans.len() {
        let (start, end) = terms.iter().fold((0, 0), |span, (a, _)| hull(span, a.spans[d]));
        if start >= end {
            continue;
        }
        let diagonals =
            terms.map(|(a, x)| (&a.data[d * n + start..d * n + end], &x[start + d - lower..end + d - lower]));
        let y = &mut y[start..end];
        // Zipped for the sizes the integrator uses (no bounds checks in the loop).
        match diagonals.as_slice() {
            [(a, x), (b, z)] => {
                for ((yi, (ai, xi)), (bi, zi)) in y.iter_mut().zip(a.iter().zip(*x)).zip(b.iter().zip(*z)) {
                    *yi -= ai * xi + bi * zi;
                }
            }
            [(a, x), (b, z), (c, w)] => {
                let products = a.iter().zip(*x).zip(b.iter().zip(*z)).zip(c.iter().zip(*w));
                for (yi, (((ai, xi), (bi, zi)), (ci, wi))) in y.iter_mut().zip(products) {
                    *yi -= (ai * xi + bi * zi) + ci * wi;
                }
            }
            _ => {
                for (k, yi) in y.iter_mut().enumerate() {
                    let sum = diagonals.iter().fold(0.0, |sum, (a_d, x_d)| sum + a_d[k] * x_d[k]);
                    *yi -= sum;
                }
            }
        }
    }
}

/// b − Σ_k l_k x_k with the last two terms subtracted last. In a triangular solve those multiply the
/// two unknowns found just before, so the dependency from one unknown to the next is a multiply and a
/// subtract instead of a whole dot product (the solve is a chain of 2n such steps, bound by latency).
#[inline(always)]
fn eliminate_newest_last(b: f64, l: &[f64], x: &[f64]) -> f64 {
    match l.len() {
        0 => b,
        1 => b - l[0] * x[0],
        m => ((b - dot(&l[..m - 2], &x[..m - 2])) - l[m - 2] * x[m - 2]) - l[m - 1] * x[m - 1],
    }
}

/// b − Σ_k u_k x_k with the first two terms subtracted last (the newest unknowns of a backward solve).
#[inline(always)]
fn eliminate_newest_first(b: f64, u: &[f64], x: &[f64]) -> f64 {
    match u.len() {
        0 => b,
        1 => b - u[0] * x[0],
        _ => ((b - dot(&u[2..], &x[2..])) - u[1] * x[1]) - u[0] * x[0],
    }
}

/// A zero pivot was met: the matrix is singular (or needs pivoting).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroPivot {
    pub row: usize,
}

/// LU factors of a band matrix, split into its independent blocks.
///
/// The rows and columns of a finite-element matrix fall apart into groups that never meet: here the
/// two rotors (no inter-shaft bearing) and, within each, bending and torsion (coupled only by the
/// nonlinear forces). Each group, in its original order, is a band of its own, narrower than the whole
/// (bending DOFs of neighbouring nodes lie within 7 of each other, torsion DOFs within 1), so each
/// block's triangular sweeps are shorter and narrower than the whole matrix's: the default rotor's
/// 148 DOFs fall into blocks of 84, 36, 20 and 8 (at rest, without the gyroscopic coupling of the two
/// lateral planes, into more).
///
/// Each block is stored by rows (row i holds columns i − lower ..= i + upper at offsets 0 .. width):
/// unit lower L below the diagonal; above it U divided by its diagonal, whose inverse is kept apart,
/// so the backward solve multiplies where it would divide. A small block that is dense (as a reduced
/// model's are) keeps its inverse as well and is solved by one product with it.
#[derive(Debug, Clone)]
pub struct BandLu {
    n: usize,
    blocks: Vec<Block>,
    /// The right-hand side gathered block by block.
    work: Vec<f64>,
    /// Room for one block's product with its inverse.
    block_work: Vec<f64>,
}

/// One independent block: its DOFs (ascending) and factors.
#[derive(Debug, Clone)]
struct Block {
    dofs: Vec<usize>,
    /// Offset of the block in [`BandLu::work`].
    offset: usize,
    factors: RowBand,
    /// 1 / U_ii.
    inverse_pivots: Vec<f64>,
    /// A⁻¹ (row-major) of a small dense block (a reduced model's): its solve is then one product,
    /// m independent sums, where the triangular sweeps would be a chain of 2m dependent rows for the
    /// same work.
    dense_inverse: Option<Vec<f64>>,
}

/// Dense blocks up to this size are solved through their inverse.
const DENSE_INVERSE_MAX_SIZE: usize = 32;

/// Row-major band storage.
#[derive(Debug, Clone)]
struct RowBand {
    n: usize,
    lower: usize,
    upper: usize,
    data: Vec<f64>,
}

impl RowBand {
    fn width(&self) -> usize {
        self.lower + self.upper + 1
    }

    fn slot(&self, i: usize, j: usize) -> usize {
        i * self.width() + (j + self.lower - i)
    }

    /// LU without pivoting in place, then U scaled to unit diagonal; returns 1 / U_ii.
    fn factor(&mut self) -> Result<Vec<f64>, usize> {
        let n = self.n;
        for k in 0..n {
            let pivot = self.data[self.slot(k, k)];
            if pivot == 0.0 || !pivot.is_finite() {
                return Err(k);
            }
            for i in k + 1..(k + self.lower + 1).min(n) {
                let ik = self.slot(i, k);
                let l = self.data[ik] / pivot;
                self.data[ik] = l;
                if l == 0.0 {
                    continue;
                }
                for j in k + 1..(k + self.upper + 1).min(n) {
                    let kj = self.data[self.slot(k, j)];
                    let ij = self.slot(i, j);
                    self.data[ij] -= l * kj;
                }
            }
        }
        // U = D Ũ with Ũ unit upper: x_i = b_i / U_ii − Σ_j Ũ_ij x_j.
        let mut inverse_pivots = vec![0.0; n];
        for (i, inverse) in inverse_pivots.iter_mut().enumerate() {
            *inverse = 1.0 / self.data[self.slot(i, i)];
            for j in i + 1..(i + self.upper + 1).min(n) {
                let ij = self.slot(i, j);
                self.data[ij] *= *inverse;
            }
        }
        Ok(inverse_pivots)
    }

    /// Forward row i of L y = b (unit L), on x = the block's gathered vector.
    #[inline(always)]
    fn forward_row(&self, i: usize, x: &mut [f64]) {
        // Torsion rows (half bandwidth 1) where the band is whole, with a fixed-size row: the generic
        // row's slicing costs more than its arithmetic. Long bending blocks take `solve_windowed`.
        match self.lower {
            1 if i >= 1 => self.forward_row_fixed::<1>(i, x),
            _ => {
                let width = self.width();
                let row = &self.data[i * width..(i + 1) * width];
                let first = i.saturating_sub(self.lower);
                let (done, rest) = x.split_at_mut(i);
                rest[0] =
                    eliminate_newest_last(rest[0], &row[first + self.lower - i..self.lower], &done[first..]);
            }
        }
    }

    #[inline(always)]
    fn forward_row_fixed<const H: usize>(&self, i: usize, x: &mut [f64]) {
        let start = i * self.width();
        let row: &[f64; H] = self.data[start..start + H].try_into().expect("band row");
        let window: &[f64; H] = x[i - H..i].try_into().expect("band window");
        x[i] = eliminate_newest_last(x[i], row, window);
    }

    /// Backward row i of Ũ x = D⁻¹ y.
    #[inline(always)]
    fn backward_row(&self, i: usize, inverse_pivot: f64, x: &mut [f64]) {
        match self.upper {
            1 if i + 1 < self.n => self.backward_row_fixed::<1>(i, inverse_pivot, x),
            _ => {
                let width = self.width();
                let row = &self.data[i * width..(i + 1) * width];
                let last = (i + self.upper + 1).min(self.n);
                let (head, tail) = x.split_at_mut(i + 1);
                head[i] = eliminate_newest_first(
                    head[i] * inverse_pivot,
                    &row[self.lower + 1..self.lower + (last - i)],
                    &tail[..last - i - 1],
                );
            }
        }
    }

    #[inline(always)]
    fn backward_row_fixed<const H: usize>(&self, i: usize, inverse_pivot: f64, x: &mut [f64]) {
        let start = i * self.width() + self.lower + 1;
        let row: &[f64; H] = self.data[start..start + H].try_into().expect("band row");
        let window: &[f64; H] = x[i + 1..i + 1 + H].try_into().expect("band window");
        x[i] = eliminate_newest_first(x[i] * inverse_pivot, row, window);
    }
}

impl RowBand {
    /// Both sweeps for half bandwidths lower = upper = H ≥ 2 and more than 2H rows ([`Block::sweeps`]
    /// takes it for H = 7 to 16, the bands of the rotors' bending blocks). The H unknowns a row
    /// needs are carried in a local window (registers, as far as they go) instead of reloaded: a
    /// vector reload of an unknown stored a moment before misses the store-to-load forwarding and
    /// stalls the chain at every row. (Two blocks side by side would overlap their chains, but two
    /// windows do not fit in the registers.)
    fn solve_windowed<const H: usize>(&self, inverse_pivots: &[f64], x: &mut [f64]) {
        let n = self.n;
        let width = self.width();
        for i in 0..H {
            self.forward_row(i, x);
        }
        let mut window: [f64; H] = x[..H].try_into().expect("window");
        for (i, xi) in x.iter_mut().enumerate().skip(H) {
            let row: &[f64; H] = self.data[i * width..i * width + H].try_into().expect("band row");
            *xi = subtract_window(*xi, row, &window);
            window = shift_in_last(window, *xi);
        }
        for i in (n - H..n).rev() {
            self.backward_row(i, inverse_pivots[i], x);
        }
        let mut window: [f64; H] = x[n - H..].try_into().expect("window");
        for i in (0..n - H).rev() {
            let start = i * width + self.lower + 1;
            let row: &[f64; H] = self.data[start..start + H].try_into().expect("band row");
            // The window holds x_(i+1) .. x_(i+H), newest first.
            let value = subtract_window_reversed(x[i] * inverse_pivots[i], row, &window);
            x[i] = value;
            window = shift_in_first(window, value);
        }
    }
}

/// b − Σ_k l_k w_k, the last two (newest) terms subtracted last.
#[inline(always)]
fn subtract_window<const H: usize>(b: f64, l: &[f64; H], w: &[f64; H]) -> f64 {
    let mut sums = [0.0; 2];
    for k in 0..H - 2 {
        sums[k % 2] += l[k] * w[k];
    }
    ((b - (sums[0] + sums[1])) - l[H - 2] * w[H - 2]) - l[H - 1] * w[H - 1]
}

/// b − Σ_k u_k w_k, the first two (newest) terms subtracted last.
#[inline(always)]
fn subtract_window_reversed<const H: usize>(b: f64, u: &[f64; H], w: &[f64; H]) -> f64 {
    let mut sums = [0.0; 2];
    for k in 2..H {
        sums[k % 2] += u[k] * w[k];
    }
    ((b - (sums[0] + sums[1])) - u[1] * w[1]) - u[0] * w[0]
}

/// The window moved one row on: oldest out, `value` in at the end.
#[inline(always)]
fn shift_in_last<const H: usize>(w: [f64; H], value: f64) -> [f64; H] {
    std::array::from_fn(|k| if k + 1 < H { w[k + 1] } else { value })
}

/// The window moved one row back: `value` in at the front.
#[inline(always)]
fn shift_in_first<const H: usize>(w: [f64; H], value: f64) -> [f64; H] {
    std::array::from_fn(|k| if k == 0 { value } else { w[k - 1] })
}

impl Block {
    /// Solves on the block's gathered right-hand side (`work`: at least as long).
    fn solve(&self, x: &mut [f64], work: &mut [f64]) {
        if let Some(inverse) = &self.dense_inverse {
            let m = x.len();
            for (w, row) in work.iter_mut().zip(inverse.chunks_exact(m)) {
                *w = dot(row, x);
            }
            x.copy_from_slice(&work[..m]);
            return;
        }
        self.sweeps(x);
    }

    /// Both sweeps on the block's gathered right-hand side.
    fn sweeps(&self, x: &mut [f64]) {
        let f = &self.factors;
        let m = self.dofs.len();
        match (f.lower, f.upper) {
            (7, 7) if m > 14 => f.solve_windowed::<7>(&self.inverse_pivots, x),
            (8, 8) if m > 16 => f.solve_windowed::<8>(&self.inverse_pivots, x),
            (9, 9) if m > 18 => f.solve_windowed::<9>(&self.inverse_pivots, x),
            (10, 10) if m > 20 => f.solve_windowed::<10>(&self.inverse_pivots, x),
            (11, 11) if m > 22 => f.solve_windowed::<11>(&self.inverse_pivots, x),
            (12, 12) if m > 24 => f.solve_windowed::<12>(&self.inverse_pivots, x),
            (13, 13) if m > 26 => f.solve_windowed::<13>(&self.inverse_pivots, x),
            (14, 14) if m > 28 => f.solve_windowed::<14>(&self.inverse_pivots, x),
            (15, 15) if m > 30 => f.solve_windowed::<15>(&self.inverse_pivots, x),
            (16, 16) if m > 32 => f.solve_windowed::<16>(&self.inverse_pivots, x),
            _ => {
                for i in 0..m {
                    f.forward_row(i, x);
                }
                for i in (0..m).rev() {
                    f.backward_row(i, self.inverse_pivots[i], x);
                }
            }
        }
    }
}

/// The connected components of the graph on `0..n` with the given edges (a matrix's nonzero
/// entries): the groups of DOFs that never meet, each ascending, in the order of their first DOF.
pub fn connected_components(n: usize, edges: impl Iterator<Item = (usize, usize)>) -> Vec<Vec<usize>> {
    // Union–find with path halving; the smaller index is the root.
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for (i, j) in edges {
        let (a, b) = (root(&mut parent, i), root(&mut parent, j));
        parent[a.max(b)] = a.min(b);
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of_root = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if group_of_root[r] == usize::MAX {
            group_of_root[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[group_of_root[r]].push(i);
    }
    groups
}

impl BandLu {
    pub fn factor(matrix: BandMatrix) -> Result<BandLu, ZeroPivot> {
        let n = matrix.n;
        let coupled = (0..n).flat_map(|i| matrix.columns(i).map(move |j| (i, j)));
        let groups = connected_components(n, coupled.filter(|&(i, j)| matrix.get(i, j) != 0.0));
        let mut blocks = Vec::with_capacity(groups.len());
        let mut offset = 0;
        // Each DOF's index within its block (set block by block): O(1) lookups, O(n) memory.
        let mut index_in_block = vec![0; n];
        for dofs in groups {
            let m = dofs.len();
            for (local, &dof) in dofs.iter().enumerate() {
                index_in_block[dof] = local;
            }
            // Local band: how far apart (in the block's own numbering) coupled DOFs lie.
            let local = |dof: usize| Some(index_in_block[dof]).filter(|&local| dofs.get(local) == Some(&dof));
            let (mut lower, mut upper) = (0, 0);
            for (li, &i) in dofs.iter().enumerate() {
                for j in matrix.columns(i) {
                    if let Some(lj) = local(j).filter(|_| matrix.get(i, j) != 0.0) {
                        lower = lower.max(li.saturating_sub(lj));
                        upper = upper.max(lj.saturating_sub(li));
                    }
                }
            }
            let mut factors = RowBand { n: m, lower, upper, data: vec![0.0; m * (lower + upper + 1)] };
            for (li, &i) in dofs.iter().enumerate() {
                for j in matrix.columns(i) {
                    if let Some(lj) = local(j).filter(|_| matrix.get(i, j) != 0.0) {
                        let slot = factors.slot(li, lj);
                        factors.data[slot] = matrix.get(i, j);
                    }
                }
            }
            let inverse_pivots = factors.factor().map_err(|k| ZeroPivot { row: dofs[k] })?;
            let dense = lower + 1 >= m && upper + 1 >= m && m > 2;
            let mut block = Block { dofs, offset, factors, inverse_pivots, dense_inverse: None };
            if dense && m <= DENSE_INVERSE_MAX_SIZE {
                // Column j of A⁻¹ solved in row j, then transposed.
                let mut inverse = vec![0.0; m * m];
                for (j, row) in inverse.chunks_exact_mut(m).enumerate() {
                    row[j] = 1.0;
                    block.sweeps(row);
                }
                for i in 0..m {
                    for j in i + 1..m {
                        inverse.swap(i * m + j, j * m + i);
                    }
                }
                block.dense_inverse = Some(inverse);
            }
            blocks.push(block);
            offset += m;
        }
        // Longest blocks first: they set the pace of the interleaved sweeps.
        blocks.sort_by_key(|b| std::cmp::Reverse(b.dofs.len()));
        let longest = blocks.first().map_or(0, |b| b.dofs.len());
        Ok(BandLu { n, blocks, work: vec![0.0; n], block_work: vec![0.0; longest] })
    }

    pub fn size(&self) -> usize {
        self.n
    }

    /// The independent blocks' sizes, longest first.
    pub fn block_sizes(&self) -> Vec<usize> {
        self.blocks.iter().map(|b| b.dofs.len()).collect()
    }

    /// Solves A x = b, overwriting b with x.
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        assert_eq!(b.len(), self.n, "right-hand side size");
        let work = &mut self.work;
        for block in &self.blocks {
            for (w, &dof) in work[block.offset..].iter_mut().zip(&block.dofs) {
                *w = b[dof];
            }
        }
        for block in &self.blocks {
            block.solve(&mut work[block.offset..block.offset + block.dofs.len()], &mut self.block_work);
        }
        for block in &self.blocks {
            for (w, &dof) in work[block.offset..].iter().zip(&block.dofs) {
                b[dof] = *w;
            }
        }
    }
}

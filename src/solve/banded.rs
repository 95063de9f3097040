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
//! let lu = BandLu::factor(a.clone()).unwrap();
//! let mut x = vec![1.0, 2.0, 3.0];
//! lu.solve_in_place(&mut x);
//! let mut back = vec![0.0; 3];
//! a.mul_add(1.0, &x, &mut back);
//! assert!(back.iter().zip([1.0, 2.0, 3.0]).all(|(b, r)| (b - r).abs() < 1e-14));
//! ```

use super::vector::dot;
use faer::Mat;

/// A square matrix stored by diagonals within its bands: diagonal d (0 ..= lower + upper) holds the
/// entries (i, i + d − lower), at d n + i.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix {
    n: usize,
    lower: usize,
    upper: usize,
    data: Vec<f64>,
}

impl BandMatrix {
    pub fn zeros(n: usize, lower: usize, upper: usize) -> BandMatrix {
        BandMatrix { n, lower, upper, data: vec![0.0; n * (lower + upper + 1)] }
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
                let slot = band.slot(i, j);
                band.data[slot] = dense[(i, j)];
            }
        }
        band
    }

    pub fn size(&self) -> usize {
        self.n
    }

    fn width(&self) -> usize {
        self.lower + self.upper + 1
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

    /// Adds to entry (i, j), which must lie inside the band.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        assert!(j + self.lower >= i && j <= i + self.upper, "({i}, {j}) is outside the band");
        let slot = self.slot(i, j);
        self.data[slot] += value;
    }

    /// self + scale · other, for matrices with the same bands.
    pub fn add_scaled(&mut self, scale: f64, other: &BandMatrix) {
        assert_eq!((self.n, self.lower, self.upper), (other.n, other.lower, other.upper));
        for (a, b) in self.data.iter_mut().zip(&other.data) {
            *a += scale * b;
        }
    }

    /// y += scale · A x, one diagonal at a time: y_i += scale · A(i, i + d − lower) · x_(i + d − lower).
    pub fn mul_add(&self, scale: f64, x: &[f64], y: &mut [f64]) {
        let n = self.n;
        assert!(x.len() == n && y.len() == n, "sizes");
        for d in 0..self.width() {
            // Rows whose column i + d − lower exists.
            let (first, last) = if d < self.lower { (self.lower - d, n) } else { (0, n - (d - self.lower)) };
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

/// y −= A x + B z for two matrices with the same bands, in one pass over each diagonal of both (the
/// Newmark right-hand side C_t ṽ + K q̃: half the sweeps over y of two separate products).
pub fn subtract_products(y: &mut [f64], a: &BandMatrix, x: &[f64], b: &BandMatrix, z: &[f64]) {
    let (n, lower) = (a.n, a.lower);
    assert_eq!((n, lower, a.upper), (b.n, b.lower, b.upper), "bands");
    assert!(x.len() == n && z.len() == n && y.len() == n, "sizes");
    for d in 0..a.width() {
        let (first, last) = if d < lower { (lower - d, n) } else { (0, n - (d - lower)) };
        if first >= last {
            continue;
        }
        let (a_d, b_d) = (&a.data[d * n + first..d * n + last], &b.data[d * n + first..d * n + last]);
        let (x_d, z_d) = (&x[first + d - lower..last + d - lower], &z[first + d - lower..last + d - lower]);
        for (((yi, (ai, bi)), xj), zj) in y[first..last].iter_mut().zip(a_d.iter().zip(b_d)).zip(x_d).zip(z_d)
        {
            *yi -= ai * xj + bi * zj;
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

/// LU factors of a band matrix, stored by rows (row i holds columns i − lower ..= i + upper at offsets
/// 0 .. width): unit lower L below the diagonal; above it U divided by its diagonal, whose inverse is
/// kept apart, so the backward solve multiplies where it would divide.
#[derive(Debug, Clone)]
pub struct BandLu {
    factors: RowBand,
    /// 1 / U_ii.
    inverse_pivots: Vec<f64>,
}

/// Row-major band storage of the factors.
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
}

impl BandLu {
    pub fn factor(matrix: BandMatrix) -> Result<BandLu, ZeroPivot> {
        let (n, lower, upper) = (matrix.n, matrix.lower, matrix.upper);
        let mut a = RowBand { n, lower, upper, data: vec![0.0; n * matrix.width()] };
        for i in 0..n {
            for j in matrix.columns(i) {
                let slot = a.slot(i, j);
                a.data[slot] = matrix.get(i, j);
            }
        }
        for k in 0..n {
            let pivot = a.data[a.slot(k, k)];
            if pivot == 0.0 || !pivot.is_finite() {
                return Err(ZeroPivot { row: k });
            }
            for i in k + 1..(k + a.lower + 1).min(n) {
                let ik = a.slot(i, k);
                let l = a.data[ik] / pivot;
                a.data[ik] = l;
                if l == 0.0 {
                    continue;
                }
                for j in k + 1..(k + a.upper + 1).min(n) {
                    let kj = a.data[a.slot(k, j)];
                    let ij = a.slot(i, j);
                    a.data[ij] -= l * kj;
                }
            }
        }
        // U = D Ũ with Ũ unit upper: x_i = b_i / U_ii − Σ_j Ũ_ij x_j.
        let mut inverse_pivots = vec![0.0; n];
        for (i, inverse) in inverse_pivots.iter_mut().enumerate() {
            *inverse = 1.0 / a.data[a.slot(i, i)];
            for j in i + 1..(i + a.upper + 1).min(n) {
                let ij = a.slot(i, j);
                a.data[ij] *= *inverse;
            }
        }
        Ok(BandLu { factors: a, inverse_pivots })
    }

    pub fn size(&self) -> usize {
        self.factors.n
    }

    /// Solves A x = b, overwriting b with x.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        // The finite-element bands (half bandwidth 8): fixed-size rows inside, where the band is whole.
        if self.factors.lower == 8 && self.factors.upper == 8 && self.factors.n > 16 {
            self.solve_fixed::<8, 17>(b);
        } else {
            self.solve_rows(b, 0..self.factors.n, 0..self.factors.n);
        }
    }

    /// The forward sweep over `forward` rows and the backward sweep over `backward` rows, any band.
    fn solve_rows(&self, b: &mut [f64], forward: std::ops::Range<usize>, backward: std::ops::Range<usize>) {
        let f = &self.factors;
        let (n, lower, upper, width) = (f.n, f.lower, f.upper, f.width());
        // Row i of the band holds column j at offset j + lower − i.
        for i in forward {
            let row = &f.data[i * width..(i + 1) * width];
            let first = i.saturating_sub(lower);
            let (done, rest) = b.split_at_mut(i);
            rest[0] = eliminate_newest_last(rest[0], &row[first + lower - i..lower], &done[first..]);
        }
        for i in backward.rev() {
            let row = &f.data[i * width..(i + 1) * width];
            let last = (i + upper + 1).min(n);
            let (head, tail) = b.split_at_mut(i + 1);
            head[i] = eliminate_newest_first(
                head[i] * self.inverse_pivots[i],
                &row[lower + 1..lower + (last - i)],
                &tail[..last - i - 1],
            );
        }
    }

    /// Both sweeps with half bandwidth H (row width W = 2H + 1): the rows cut by the matrix edge
    /// generically, the others with fixed-size slices.
    fn solve_fixed<const H: usize, const W: usize>(&self, b: &mut [f64]) {
        let f = &self.factors;
        let n = f.n;
        // Forward: rows 0..H are cut on the left.
        self.solve_rows(b, 0..H, 0..0);
        for i in H..n {
            let row: &[f64; W] = f.data[i * W..(i + 1) * W].try_into().expect("band row");
            let window: &[f64; H] = b[i - H..i].try_into().expect("band window");
            b[i] = eliminate_newest_last(b[i], &row[..H], window);
        }
        // Backward: rows n − H..n are cut on the right.
        self.solve_rows(b, 0..0, n - H..n);
        for i in (0..n - H).rev() {
            let row: &[f64; W] = f.data[i * W..(i + 1) * W].try_into().expect("band row");
            let window: &[f64; H] = b[i + 1..i + 1 + H].try_into().expect("band window");
            b[i] = eliminate_newest_first(b[i] * self.inverse_pivots[i], &row[H + 1..], window);
        }
    }
}

//! Banded matrices and their LU factorisation without pivoting.
//!
//! The finite-element matrices couple only neighbouring nodes: with 5 DOFs a node every entry lies
//! within 9 of the diagonal, and the two rotors share no node. A band LU costs O(n b²) to factor and
//! O(n b) to solve instead of O(n³) and O(n²). The Newmark iteration matrix
//! J = M + γΔt(C + Ω_L G_L + Ω_H G_H) + βΔt² K has a positive definite symmetric part (M, K SPD, C PSD;
//! the gyroscopic part is skew), for which elimination without pivoting is stable; it also keeps the
//! fill-in inside the band.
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

use faer::Mat;

/// A square matrix stored by rows within its bands: row i holds columns i − lower ..= i + upper.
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
        i * self.width() + (j + self.lower - i)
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

    /// y += scale · A x.
    pub fn mul_add(&self, scale: f64, x: &[f64], y: &mut [f64]) {
        // The finite-element bands are 17 wide (half bandwidth 8): a fixed-width kernel for them.
        if self.lower == 8 && self.upper == 8 {
            self.mul_add_fixed::<17>(scale, x, y);
        } else {
            self.mul_add_rows(scale, x, y, 0..self.n);
        }
    }

    /// Rows `rows` of y += scale · A x, any bandwidth.
    fn mul_add_rows(&self, scale: f64, x: &[f64], y: &mut [f64], rows: std::ops::Range<usize>) {
        let (n, lower, width) = (self.n, self.lower, self.width());
        for i in rows {
            // Row i holds columns i − lower ..= i + upper at offsets 0 .. width.
            let first = i.saturating_sub(lower);
            let last = (i + self.upper + 1).min(n);
            let row = &self.data[i * width..(i + 1) * width];
            let offset = first + lower - i;
            y[i] += scale * dot(&row[offset..offset + (last - first)], &x[first..last]);
        }
    }

    /// y += scale · A x for a band of width W: full rows with a fixed-size dot product, the first and
    /// last few rows (cut by the matrix edge) generically.
    fn mul_add_fixed<const W: usize>(&self, scale: f64, x: &[f64], y: &mut [f64]) {
        let (n, lower) = (self.n, self.lower);
        if n < W {
            return self.mul_add_rows(scale, x, y, 0..n);
        }
        let interior = lower..n - self.upper;
        self.mul_add_rows(scale, x, y, 0..lower);
        for i in interior {
            let row: &[f64; W] = self.data[i * W..(i + 1) * W].try_into().expect("band row");
            let window: &[f64; W] = x[i - lower..i - lower + W].try_into().expect("band window");
            y[i] += scale * dot(row, window);
        }
        self.mul_add_rows(scale, x, y, n - self.upper..n);
    }
}

/// Σ a_k b_k with four partial sums (vectorisable; the band rows are short).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (mut s0, mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0, 0.0);
    let (a4, b4) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (a4.remainder(), b4.remainder());
    for (p, q) in a4.zip(b4) {
        s0 += p[0] * q[0];
        s1 += p[1] * q[1];
        s2 += p[2] * q[2];
        s3 += p[3] * q[3];
    }
    let tail: f64 = ra.iter().zip(rb).map(|(p, q)| p * q).sum();
    (s0 + s1) + (s2 + s3) + tail
}

/// Σ a_k b_k for eight entries, four partial sums.
fn fixed_dot(a: &[f64; 8], b: &[f64; 8]) -> f64 {
    let s0 = a[0] * b[0] + a[4] * b[4];
    let s1 = a[1] * b[1] + a[5] * b[5];
    let s2 = a[2] * b[2] + a[6] * b[6];
    let s3 = a[3] * b[3] + a[7] * b[7];
    (s0 + s1) + (s2 + s3)
}

/// A zero pivot was met: the matrix is singular (or needs pivoting).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroPivot {
    pub row: usize,
}

/// LU factors of a band matrix (unit lower L below the diagonal, U on and above it, in place).
#[derive(Debug, Clone)]
pub struct BandLu {
    factors: BandMatrix,
}

impl BandLu {
    pub fn factor(mut a: BandMatrix) -> Result<BandLu, ZeroPivot> {
        let n = a.n;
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
        Ok(BandLu { factors: a })
    }

    pub fn size(&self) -> usize {
        self.factors.n
    }

    /// Solves A x = b, overwriting b with x.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let f = &self.factors;
        let (n, lower, width) = (f.n, f.lower, f.width());
        let full = |i: usize| f.lower == 8 && f.upper == 8 && i >= 8 && i + 8 < n;
        // Row i of the band holds column j at offset j + lower − i.
        for i in 0..n {
            let row = &f.data[i * width..(i + 1) * width];
            let (done, rest) = b.split_at_mut(i);
            if full(i) {
                let l: &[f64; 8] = row[..8].try_into().expect("L row");
                let x: &[f64; 8] = done[i - 8..].try_into().expect("window");
                rest[0] -= fixed_dot(l, x);
            } else {
                let first = i.saturating_sub(lower);
                rest[0] -= dot(&row[first + lower - i..lower], &done[first..]);
            }
        }
        for i in (0..n).rev() {
            let row = &f.data[i * width..(i + 1) * width];
            let (head, tail) = b.split_at_mut(i + 1);
            let sum = if full(i) {
                let u: &[f64; 8] = row[9..].try_into().expect("U row");
                let x: &[f64; 8] = tail[..8].try_into().expect("window");
                fixed_dot(u, x)
            } else {
                let last = (i + f.upper + 1).min(n);
                dot(&row[lower + 1..lower + (last - i)], &tail[..last - i - 1])
            };
            head[i] = (head[i] - sum) / row[lower];
        }
    }
}

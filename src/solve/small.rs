//! Small dense linear systems (the |S| × |S| Newton matrix of the nonlinear forces), factored in place
//! with partial pivoting and no allocation after construction.
//!
//! ```
//! use rubsim::solve::small::SmallLu;
//! let mut lu = SmallLu::new(2);
//! lu.matrix_mut().copy_from_slice(&[0.0, 2.0, 1.0, 1.0]); // row-major [[0, 2], [1, 1]]
//! lu.factor().unwrap();
//! let mut x = [4.0, 3.0];
//! lu.solve_in_place(&mut x);
//! assert_eq!(x, [1.0, 2.0]);
//! let mut inverse = [0.0; 4];
//! lu.inverse_into(&mut inverse);
//! assert_eq!(inverse, [-0.5, 1.0, 0.5, 0.0]); // [[0, 2], [1, 1]]⁻¹
//! ```

/// An n × n matrix (row-major) and, once factored, its LU factors with the row permutation.
#[derive(Debug, Clone)]
pub struct SmallLu {
    n: usize,
    a: Vec<f64>,
    pivots: Vec<usize>,
}

/// The matrix is singular (a zero pivot in column `column`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Singular {
    pub column: usize,
}

impl SmallLu {
    pub fn new(n: usize) -> SmallLu {
        SmallLu { n, a: vec![0.0; n * n], pivots: vec![0; n] }
    }

    /// The matrix to factor, row-major.
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// LU with partial pivoting, in place.
    pub fn factor(&mut self) -> Result<(), Singular> {
        let n = self.n;
        for k in 0..n {
            let (mut best, mut size) = (k, self.a[k * n + k].abs());
            for i in k + 1..n {
                let v = self.a[i * n + k].abs();
                if v > size {
                    (best, size) = (i, v);
                }
            }
            if size == 0.0 || !size.is_finite() {
                return Err(Singular { column: k });
            }
            self.pivots[k] = best;
            if best != k {
                let (upper, lower) = self.a.split_at_mut(best * n);
                upper[k * n..(k + 1) * n].swap_with_slice(&mut lower[..n]);
            }
            let (top, bottom) = self.a.split_at_mut((k + 1) * n);
            let pivot_row = &top[k * n..];
            let pivot = pivot_row[k];
            for row in bottom.chunks_exact_mut(n) {
                let l = row[k] / pivot;
                row[k] = l;
                if l != 0.0 {
                    for (x, p) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                        *x -= l * p;
                    }
                }
            }
        }
        Ok(())
    }

    /// The inverse from the factors, row-major, into `inverse` (n × n): the triangular solves on all
    /// n unit columns at once, row by row, so that each operation is a sweep along a row (they
    /// vectorise) instead of a chain of dependent scalar updates.
    pub fn inverse_into(&self, inverse: &mut [f64]) {
        let n = self.n;
        // P I (the pivots' row swaps applied to the identity, as `solve_in_place` applies them to
        // b), then L Y = P I, then U X = Y, each row an axpy of earlier (later) rows.
        inverse.fill(0.0);
        for i in 0..n {
            inverse[i * n + i] = 1.0;
        }
        for (k, &p) in self.pivots.iter().enumerate() {
            if p != k {
                let (upper, lower) = inverse.split_at_mut(p * n);
                upper[k * n..(k + 1) * n].swap_with_slice(&mut lower[..n]);
            }
        }
        for i in 1..n {
            let (done, rest) = inverse.split_at_mut(i * n);
            let row = &mut rest[..n];
            for (k, l) in self.a[i * n..i * n + i].iter().enumerate() {
                if *l != 0.0 {
                    for (x, y) in row.iter_mut().zip(&done[k * n..(k + 1) * n]) {
                        *x -= l * y;
                    }
                }
            }
        }
        for i in (0..n).rev() {
            let (head, later) = inverse.split_at_mut((i + 1) * n);
            let row = &mut head[i * n..];
            for (k, u) in self.a[i * n + i + 1..(i + 1) * n].iter().enumerate() {
                if *u != 0.0 {
                    let source = &later[k * n..(k + 1) * n];
                    for (x, y) in row.iter_mut().zip(source) {
                        *x -= u * y;
                    }
                }
            }
            let scale = 1.0 / self.a[i * n + i];
            for x in row.iter_mut() {
                *x *= scale;
            }
        }
    }

    /// Solves with the factors, overwriting `b` with x.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.pivots[k]);
        }
        for (i, row) in self.a.chunks_exact(n).enumerate() {
            let (done, rest) = b.split_at_mut(i);
            rest[0] -= row[..i].iter().zip(done.iter()).map(|(l, x)| l * x).sum::<f64>();
        }
        for (i, row) in self.a.chunks_exact(n).enumerate().rev() {
            let (head, tail) = b.split_at_mut(i + 1);
            let sum: f64 = row[i + 1..].iter().zip(tail.iter()).map(|(u, x)| u * x).sum();
            head[i] = (head[i] - sum) / row[i];
        }
    }
}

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
        let a = &mut self.a;
        for k in 0..n {
            let (mut best, mut size) = (k, a[k * n + k].abs());
            for i in k + 1..n {
                if a[i * n + k].abs() > size {
                    (best, size) = (i, a[i * n + k].abs());
                }
            }
            if size == 0.0 || !size.is_finite() {
                return Err(Singular { column: k });
            }
            self.pivots[k] = best;
            if best != k {
                for j in 0..n {
                    a.swap(k * n + j, best * n + j);
                }
            }
            let pivot = a[k * n + k];
            for i in k + 1..n {
                let l = a[i * n + k] / pivot;
                a[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= l * a[k * n + j];
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves with the factors, overwriting `b` with x.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            b.swap(k, self.pivots[k]);
        }
        for i in 0..n {
            let mut sum = b[i];
            for j in 0..i {
                sum -= a[i * n + j] * b[j];
            }
            b[i] = sum;
        }
        for i in (0..n).rev() {
            let mut sum = b[i];
            for j in i + 1..n {
                sum -= a[i * n + j] * b[j];
            }
            b[i] = sum / a[i * n + i];
        }
    }
}

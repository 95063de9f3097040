//! Sparse square matrices for the global model: compressed rows (CSR) built from element triplets.
//!
//! A finite-element matrix couples only neighbouring nodes: each row of the model's matrices has at
//! most about 15 nonzeros whatever the mesh, so storing them by nonzeros keeps memory and assembly
//! time linear in the number of DOFs where a dense n × n matrix grows with its square (a
//! 20 000-element rotor, 10⁵ DOFs: 80 GB dense, a few MB here).
//!
//! Entries added more than once (the node shared by two elements) are summed in the order they were
//! added, left to right from the first, which is exactly what `dense[(i, j)] += value` in the same
//! order gives: a matrix built here holds the same bits as one scattered into a dense matrix.
//!
//! ```
//! use rubsim::model::sparse::SparseBuilder;
//! let mut builder = SparseBuilder::new(3);
//! builder.add(0, 0, 2.0);
//! builder.add(0, 0, 1.0); // summed with the first
//! builder.add(2, 1, -1.0);
//! builder.add(1, 2, 0.0); // zeros are not stored
//! let a = builder.build();
//! assert_eq!((a.get(0, 0), a.get(2, 1), a.get(1, 2)), (3.0, -1.0, 0.0));
//! assert_eq!(a.nonzero_count(), 2);
//! let mut y = vec![1.0; 3];
//! a.mul_add(2.0, &[1.0, 1.0, 1.0], &mut y); // y += 2 A x
//! assert_eq!(y, [7.0, 1.0, -1.0]);
//! ```

use faer::Mat;

/// A square sparse matrix in compressed rows, columns ascending within each row.
#[derive(Debug, Clone, PartialEq)]
pub struct SparseMatrix {
    size: usize,
    /// Row i's entries are at `row_start[i] .. row_start[i + 1]` (n + 1 offsets).
    row_start: Vec<usize>,
    columns: Vec<usize>,
    values: Vec<f64>,
}

/// The value of every entry that is not stored (for [`std::ops::Index`]).
static ZERO: f64 = 0.0;

impl SparseMatrix {
    /// The n × n zero matrix.
    pub fn zeros(size: usize) -> SparseMatrix {
        SparseMatrix { size, row_start: vec![0; size + 1], columns: Vec::new(), values: Vec::new() }
    }

    /// The nonzero entries of a dense square matrix.
    pub fn from_dense(dense: &Mat<f64>) -> SparseMatrix {
        assert_eq!(dense.nrows(), dense.ncols(), "a square matrix");
        let mut builder = SparseBuilder::new(dense.nrows());
        for i in 0..dense.nrows() {
            for j in 0..dense.ncols() {
                builder.add(i, j, dense[(i, j)]);
            }
        }
        builder.build()
    }

    /// Number of rows (and columns).
    pub fn size(&self) -> usize {
        self.size
    }

    /// Number of stored entries (an entry whose contributions cancelled to zero stays stored).
    pub fn nonzero_count(&self) -> usize {
        self.values.len()
    }

    /// Bytes held by the storage: what the matrix costs in memory.
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.row_start.capacity() * size_of::<usize>()
            + self.columns.capacity() * size_of::<usize>()
            + self.values.capacity() * size_of::<f64>()
    }

    /// The stored columns of row i (ascending) and their values.
    pub fn row(&self, i: usize) -> (&[usize], &[f64]) {
        let range = self.row_start[i]..self.row_start[i + 1];
        (&self.columns[range.clone()], &self.values[range])
    }

    /// Every stored entry (i, j, value), row by row, columns ascending.
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.size).flat_map(move |i| {
            let (columns, values) = self.row(i);
            columns.iter().zip(values).map(move |(&j, &value)| (i, j, value))
        })
    }

    /// Where entry (i, j) is stored, if it is.
    fn position(&self, i: usize, j: usize) -> Option<usize> {
        assert!(i < self.size && j < self.size, "({i}, {j}) is outside a {0} × {0} matrix", self.size);
        let (columns, _) = self.row(i);
        columns.binary_search(&j).ok().map(|k| self.row_start[i] + k)
    }

    /// Entry (i, j): zero where nothing is stored.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.position(i, j).map_or(0.0, |k| self.values[k])
    }

    /// y += scale · A x.
    pub fn mul_add(&self, scale: f64, x: &[f64], y: &mut [f64]) {
        assert!(x.len() == self.size && y.len() == self.size, "sizes");
        for (i, yi) in y.iter_mut().enumerate() {
            let (columns, values) = self.row(i);
            let sum: f64 = columns.iter().zip(values).map(|(&j, a)| a * x[j]).sum();
            *yi += scale * sum;
        }
    }

    /// The half bandwidths (lower, upper): how far below and above the diagonal the farthest nonzero
    /// lies (stored zeros do not count).
    pub fn bandwidths(&self) -> (usize, usize) {
        self.iter().filter(|&(_, _, value)| value != 0.0).fold((0, 0), |(lower, upper), (i, j, _)| {
            if i > j { (lower.max(i - j), upper) } else { (lower, upper.max(j - i)) }
        })
    }

    /// The same matrix, dense (n² memory: for the dense analyses of small models and for tests).
    pub fn to_dense(&self) -> Mat<f64> {
        let mut dense = Mat::zeros(self.size, self.size);
        for (i, j, value) in self.iter() {
            dense[(i, j)] = value;
        }
        dense
    }

    /// Σ_k scale_k · A_k over matrices of one size, on the union of their entries. Each entry is
    /// summed left to right, an entry missing from A_k counting as 0 · scale_k: the bits of the same
    /// sum of dense matrices, `s₀ A₀ + s₁ A₁ + …`.
    pub fn linear_combination(terms: &[(f64, &SparseMatrix)]) -> SparseMatrix {
        let Some(&(_, first)) = terms.first() else {
            panic!("a linear combination needs at least one term");
        };
        let size = first.size;
        assert!(terms.iter().all(|(_, m)| m.size == size), "matrices of one size");
        let capacity = terms.iter().map(|(_, m)| m.nonzero_count()).max().unwrap_or(0);
        let mut result = SparseMatrix {
            size,
            row_start: Vec::with_capacity(size + 1),
            columns: Vec::with_capacity(capacity),
            values: Vec::with_capacity(capacity),
        };
        result.row_start.push(0);
        // Per term, the next unread entry of the current row.
        let mut cursors = vec![0; terms.len()];
        for i in 0..size {
            for (cursor, (_, m)) in cursors.iter_mut().zip(terms) {
                *cursor = m.row_start[i];
            }
            loop {
                // The smallest column not yet merged in this row.
                let next = terms
                    .iter()
                    .zip(&cursors)
                    .filter(|&((_, m), &k)| k < m.row_start[i + 1])
                    .map(|((_, m), &k)| m.columns[k])
                    .min();
                let Some(j) = next else { break };
                let mut sum = 0.0;
                for (index, (cursor, &(scale, m))) in cursors.iter_mut().zip(terms).enumerate() {
                    let value = if *cursor < m.row_start[i + 1] && m.columns[*cursor] == j {
                        *cursor += 1;
                        m.values[*cursor - 1]
                    } else {
                        0.0
                    };
                    // The first term is taken as it is: 0 + s₀a would turn −0 into +0.
                    sum = if index == 0 { scale * value } else { sum + scale * value };
                }
                result.columns.push(j);
                result.values.push(sum);
            }
            result.row_start.push(result.columns.len());
        }
        result
    }
}

impl std::ops::Index<(usize, usize)> for SparseMatrix {
    type Output = f64;

    /// Entry (i, j), zero where nothing is stored (a lookup in row i: O(log of its entries)).
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        self.position(i, j).map_or(&ZERO, |k| &self.values[k])
    }
}

/// Collects the entries (i, j, value) of a matrix in any order; [`Self::build`] sums the repeated
/// ones in the order they came.
#[derive(Debug, Clone)]
pub struct SparseBuilder {
    size: usize,
    entries: Vec<(usize, usize, f64)>,
}

impl SparseBuilder {
    pub fn new(size: usize) -> SparseBuilder {
        SparseBuilder { size, entries: Vec::new() }
    }

    /// Adds `value` to entry (i, j); zeros are skipped (they would change no sum).
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        assert!(i < self.size && j < self.size, "({i}, {j}) is outside a {0} × {0} matrix", self.size);
        if value != 0.0 {
            self.entries.push((i, j, value));
        }
    }

    /// The matrix: entries placed by rows (a counting sort, stable), then by columns within each row
    /// (a stable sort of a few entries), and the repeated entries summed in the order they came.
    /// Time and memory O(entries + n).
    pub fn build(self) -> SparseMatrix {
        let n = self.size;
        let mut row_start = vec![0; n + 1];
        for &(i, _, _) in &self.entries {
            row_start[i + 1] += 1;
        }
        for i in 0..n {
            row_start[i + 1] += row_start[i];
        }
        let mut next = row_start.clone();
        let mut by_row = vec![(0, 0.0); self.entries.len()];
        for (i, j, value) in self.entries {
            by_row[next[i]] = (j, value);
            next[i] += 1;
        }
        drop(next);
        let mut columns = Vec::with_capacity(by_row.len());
        let mut values = Vec::with_capacity(by_row.len());
        let mut merged_start = Vec::with_capacity(n + 1);
        merged_start.push(0);
        for i in 0..n {
            let row = &mut by_row[row_start[i]..row_start[i + 1]];
            row.sort_by_key(|&(j, _)| j);
            for &(j, value) in row.iter() {
                if columns.len() > *merged_start.last().expect("started") && columns.last() == Some(&j) {
                    *values.last_mut().expect("a value per column") += value;
                } else {
                    columns.push(j);
                    values.push(value);
                }
            }
            merged_start.push(columns.len());
        }
        columns.shrink_to_fit();
        values.shrink_to_fit();
        SparseMatrix { size: n, row_start: merged_start, columns, values }
    }
}

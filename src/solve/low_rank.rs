//! A dense symmetric term of low rank beside the band matrices: V Vᵀ held as its factor V, and the
//! factorisation of a band matrix plus such a term by the Woodbury identity.
//!
//! Modal damping ([`super::modal_damping`]) is dense, but of the rank r of the modes it damps, so it
//! is kept as V (n × r) and never formed: a product V Vᵀ x costs 4nr, and a system (A + V Vᵀ) x = b
//! with A banded is solved from A's band LU,
//!
//! ```text
//! (A + V Vᵀ)⁻¹ b = y − Y (I + Vᵀ Y)⁻¹ Vᵀ y,   y = A⁻¹ b,   Y = A⁻¹ V (n × r, with the factorisation)
//! ```
//! at one band solve and 4nr + O(r²) more a solve; the factorisation costs r band solves and an
//! r × r LU more. A + V Vᵀ is singular exactly when I + Vᵀ Y is (A regular).
//!
//! ```
//! use rubsim::solve::banded::BandMatrix;
//! use rubsim::solve::low_rank::{BandLowRankLu, LowRank};
//! // A = diag(2, 4), V = (1, 1)ᵀ: A + V Vᵀ = [[3, 1], [1, 5]].
//! let mut a = BandMatrix::zeros(2, 0, 0);
//! a.add(0, 0, 2.0);
//! a.add(1, 1, 4.0);
//! let v = LowRank::from_columns(2, vec![1.0, 1.0]);
//! let mut lu = BandLowRankLu::factor(a, Some(v)).unwrap();
//! let mut x = [4.0, 6.0];
//! lu.solve_in_place(&mut x);
//! assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15);
//! ```

use super::banded::{BandLu, BandMatrix};
use super::small::SmallLu;
use super::vector::dot;
use faer::Mat;

/// V Vᵀ, a symmetric positive semi-definite n × n matrix of rank at most r, held as V (n × r).
#[derive(Debug, Clone, PartialEq)]
pub struct LowRank {
    rows: usize,
    /// V by columns: column j at j n .. (j + 1) n.
    columns: Vec<f64>,
}

impl LowRank {
    /// V from its columns, one after the other, each `rows` long.
    pub fn from_columns(rows: usize, columns: Vec<f64>) -> LowRank {
        assert!(rows > 0 && columns.len().is_multiple_of(rows), "whole columns of {rows} rows");
        LowRank { rows, columns }
    }

    /// n.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// r, the number of columns of V.
    pub fn rank(&self) -> usize {
        self.columns.len() / self.rows
    }

    /// Column j of V.
    pub fn column(&self, j: usize) -> &[f64] {
        &self.columns[j * self.rows..(j + 1) * self.rows]
    }

    fn columns(&self) -> std::slice::ChunksExact<'_, f64> {
        self.columns.chunks_exact(self.rows)
    }

    /// The factor of `weight` · V Vᵀ (√weight V), weight ≥ 0.
    pub fn weighted(&self, weight: f64) -> LowRank {
        assert!(weight >= 0.0, "a positive semi-definite term stays one");
        let scale = weight.sqrt();
        LowRank { rows: self.rows, columns: self.columns.iter().map(|v| scale * v).collect() }
    }

    /// out += scale · V Vᵀ x.
    pub fn mul_add(&self, scale: f64, x: &[f64], out: &mut [f64]) {
        assert!(x.len() == self.rows && out.len() == self.rows, "vectors of the matrix's size");
        for column in self.columns() {
            let weight = scale * dot(column, x);
            for (o, v) in out.iter_mut().zip(column) {
                *o += weight * v;
            }
        }
    }

    /// Tᵀ V: the factor of Tᵀ (V Vᵀ) T, the term in the coordinates p of q = T p.
    pub fn project(&self, basis: &Mat<f64>) -> LowRank {
        assert_eq!(basis.nrows(), self.rows, "a basis over the matrix's rows");
        let m = basis.ncols();
        let mut columns = Vec::with_capacity(m * self.rank());
        for column in self.columns() {
            columns.extend((0..m).map(|k| (0..self.rows).map(|i| basis[(i, k)] * column[i]).sum::<f64>()));
        }
        LowRank { rows: m, columns }
    }

    /// V Vᵀ as a dense matrix.
    pub fn to_dense(&self) -> Mat<f64> {
        let mut dense = Mat::<f64>::zeros(self.rows, self.rows);
        for column in self.columns() {
            for j in 0..self.rows {
                if column[j] != 0.0 {
                    for i in 0..self.rows {
                        dense[(i, j)] += column[i] * column[j];
                    }
                }
            }
        }
        dense
    }
}

/// A + V Vᵀ factorised (A banded), for solves by the Woodbury identity (module documentation); with
/// no low-rank term, A's band LU alone.
pub struct BandLowRankLu {
    band: BandLu,
    update: Option<Update>,
}

/// What the low-rank term adds to the band LU.
struct Update {
    v: LowRank,
    /// Y = A⁻¹ V, by columns.
    y: LowRank,
    /// I + Vᵀ Y, factorised.
    capacitance: SmallLu,
    /// Vᵀ y, then (I + Vᵀ Y)⁻¹ Vᵀ y (r).
    work: Vec<f64>,
}

/// A + V Vᵀ is singular.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SingularMatrix;

impl BandLowRankLu {
    /// Factorises `band` + V Vᵀ (`low_rank` V, or none).
    pub fn factor(band: BandMatrix, low_rank: Option<LowRank>) -> Result<BandLowRankLu, SingularMatrix> {
        let mut band = BandLu::factor(band).map_err(|_| SingularMatrix)?;
        let update = match low_rank {
            Some(v) if v.rank() > 0 => {
                assert_eq!(v.rows(), band.size(), "a low-rank term of the band matrix's size");
                let mut y = v.clone();
                for column in y.columns.chunks_exact_mut(v.rows) {
                    band.solve_in_place(column);
                }
                let r = v.rank();
                let mut capacitance = SmallLu::new(r);
                for (i, row) in capacitance.matrix_mut().chunks_exact_mut(r).enumerate() {
                    for (j, entry) in row.iter_mut().enumerate() {
                        let identity = if i == j { 1.0 } else { 0.0 };
                        *entry = identity + dot(v.column(i), y.column(j));
                    }
                }
                capacitance.factor().map_err(|_| SingularMatrix)?;
                Some(Update { v, y, capacitance, work: vec![0.0; r] })
            }
            _ => None,
        };
        Ok(BandLowRankLu { band, update })
    }

    pub fn size(&self) -> usize {
        self.band.size()
    }

    /// Solves (A + V Vᵀ) x = b, overwriting b with x.
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        self.band.solve_in_place(b);
        if let Some(update) = &mut self.update {
            for (w, column) in update.work.iter_mut().zip(update.v.columns()) {
                *w = dot(column, b);
            }
            update.capacitance.solve_in_place(&mut update.work);
            for (w, column) in update.work.iter().zip(update.y.columns()) {
                for (x, y) in b.iter_mut().zip(column) {
                    *x -= w * y;
                }
            }
        }
    }
}

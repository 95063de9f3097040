//! Dense nonsymmetric eigendecomposition that always returns.
//!
//! faer 0.24.4's default real Schur reduction (multishift QR with aggressive early deflation) can loop
//! forever while re-sorting the deflation window when a 2×2 block swap is rejected: it happens on the
//! state matrices of stiffly supported shafts (reproduced with a 40-element shaft on 1e9 N/m bearings).
//! Raising the blocking threshold above the matrix size makes faer use its double-shift QR (`lahqr`,
//! LAPACK's dlahqr with exceptional shifts), which has an iteration limit and reports non-convergence.
//! For the few hundred states of a rotor model it costs about the same.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors, EvdError, EvdParams};
use faer::{Auto, Mat, MatRef, Par, Spec, c64};

fn params() -> Spec<EvdParams, f64> {
    let mut params: EvdParams = Auto::<f64>::auto();
    params.schur.blocking_threshold = usize::MAX;
    Spec::new(params)
}

/// Eigenvalues of a real square matrix, and its right eigenvectors as complex columns when asked.
pub fn eigen(a: MatRef<'_, f64>, vectors: bool) -> Result<(Vec<c64>, Option<Mat<c64>>), EvdError> {
    let n = a.nrows();
    let params = params();
    let want = if vectors { ComputeEigenvectors::Yes } else { ComputeEigenvectors::No };
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut u_real = if vectors { Some(Mat::<f64>::zeros(n, n)) } else { None };
    let mut buffer =
        MemBuffer::new(evd::evd_scratch::<f64>(n, ComputeEigenvectors::No, want, Par::Seq, params));
    evd::evd_real(
        a,
        s_re.as_mut(),
        s_im.as_mut(),
        None,
        u_real.as_mut().map(|u| u.as_mut()),
        Par::Seq,
        MemStack::new(&mut buffer),
        params,
    )?;
    let eigenvalues: Vec<c64> = (0..n).map(|i| c64::new(s_re[i], s_im[i])).collect();
    // A complex pair (re ± i·im) is stored as two real columns u, v: the vectors are u ± i v.
    let complex_vectors = u_real.map(|u| {
        let mut out = Mat::<c64>::zeros(n, n);
        let mut j = 0;
        while j < n {
            if s_im[j] == 0.0 || j + 1 == n {
                for i in 0..n {
                    out[(i, j)] = c64::new(u[(i, j)], 0.0);
                }
                j += 1;
            } else {
                for i in 0..n {
                    out[(i, j)] = c64::new(u[(i, j)], u[(i, j + 1)]);
                    out[(i, j + 1)] = c64::new(u[(i, j)], -u[(i, j + 1)]);
                }
                j += 2;
            }
        }
        out
    });
    Ok((eigenvalues, complex_vectors))
}

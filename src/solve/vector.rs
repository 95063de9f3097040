//! Vector kernels shared by the solvers.

/// Σ a_k b_k over the common length, with four partial sums so that the compiler can keep them in
/// vector registers (a plain left-to-right sum is a chain of dependent additions).
///
/// ```
/// use rubsim::solve::vector::dot;
/// assert_eq!(dot(&[1.0, 2.0, 3.0, 4.0, 5.0], &[1.0, 1.0, 1.0, 1.0, 2.0]), 20.0);
/// ```
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (a4, b4) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = a4.remainder().iter().zip(b4.remainder()).map(|(x, y)| x * y).sum();
    let mut sums = [0.0; 4];
    for (p, q) in a4.zip(b4) {
        for k in 0..4 {
            sums[k] += p[k] * q[k];
        }
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

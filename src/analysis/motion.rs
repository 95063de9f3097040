//! Classification of a steady response from its Poincaré samples: period-n, quasi-periodic or chaotic.
//!
//! How it is decided:
//! 1. **Period-n**: the smallest n ≤ `max_period` for which every sample repeats n samples later,
//!    `max_k ‖P_{k+n} − P_k‖_∞ ≤ tolerance · max_k ‖P_k‖_∞` (the tolerance is a fraction of the
//!    orbit's size; the coordinates share one scale, so pass quantities of one kind, such as x and y
//!    of a node: scaling y alone by its own small Poincaré value would magnify noise). With |λ| = 6/5 the
//!    unbalance response without rub is period-5 (5 LPR revolutions are 6 HPR revolutions).
//! 2. Otherwise the **0–1 test for chaos** (Gottwald & Melbourne, SIAM J. Appl. Dyn. Syst. 8 (2009),
//!    the correlation method) on the first coordinate: K ≈ 0 for regular (quasi-periodic) motion,
//!    K ≈ 1 for chaos; K > 0.5 is called chaotic. It is computed for 100 fixed frequencies c in
//!    (π/5, 4π/5) and the median taken. With the ~100–200 samples of a sweep point the estimate is
//!    rough near the threshold; more revolutions sharpen it. Below 50 samples the motion is only
//!    called aperiodic.
//!
//! ```
//! use rubsim::analysis::motion::{classify, Motion};
//! let period_three: Vec<Vec<f64>> = (0..60).map(|k| vec![[0.0, 1.0, 0.3][k % 3]]).collect();
//! assert_eq!(classify(&period_three, 20, 1e-3).motion, Motion::Periodic { period: 3 });
//! let golden = (5f64.sqrt() - 1.0) / 2.0;
//! let torus: Vec<Vec<f64>> = (0..400).map(|k| vec![(2.0 * std::f64::consts::PI * golden * k as f64).cos()]).collect();
//! assert_eq!(classify(&torus, 20, 1e-3).motion, Motion::QuasiPeriodic);
//! ```

use std::f64::consts::PI;
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Motion {
    /// Repeats every `period` samples (LPR revolutions).
    Periodic {
        period: usize,
    },
    QuasiPeriodic,
    Chaotic,
    /// Not periodic, but too few samples (under 50) to tell quasi-periodic from chaotic.
    Aperiodic,
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Motion::Periodic { period } => write!(f, "period-{period}"),
            Motion::QuasiPeriodic => write!(f, "quasi-periodic"),
            Motion::Chaotic => write!(f, "chaotic"),
            Motion::Aperiodic => write!(f, "aperiodic"),
        }
    }
}

/// The verdict and the evidence behind it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MotionClass {
    pub motion: Motion,
    /// Number of distinct Poincaré points (clusters within the tolerance).
    pub distinct_points: usize,
    /// K of the 0–1 test (NaN when the motion is periodic or the series too short).
    pub zero_one_k: f64,
}

/// Classifies Poincaré samples (each a vector of coordinates).
pub fn classify(samples: &[Vec<f64>], max_period: usize, tolerance: f64) -> MotionClass {
    let scaled = scale_by_size(samples);
    let distance = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let distinct_points = {
        let mut centres: Vec<&Vec<f64>> = Vec::new();
        for p in &scaled {
            if !centres.iter().any(|c| distance(c, p) <= tolerance) {
                centres.push(p);
            }
        }
        centres.len()
    };
    for period in 1..=max_period.min(scaled.len() / 2) {
        let repeats =
            (0..scaled.len() - period).all(|k| distance(&scaled[k], &scaled[k + period]) <= tolerance);
        if repeats {
            return MotionClass {
                motion: Motion::Periodic { period },
                distinct_points,
                zero_one_k: f64::NAN,
            };
        }
    }
    let series: Vec<f64> = samples.iter().map(|p| p[0]).collect();
    let k = zero_one_test(&series);
    let motion = if k.is_nan() {
        Motion::Aperiodic
    } else if k > 0.5 {
        Motion::Chaotic
    } else {
        Motion::QuasiPeriodic
    };
    MotionClass { motion, distinct_points, zero_one_k: k }
}

/// All coordinates divided by the largest magnitude over the samples (zero samples stay zero).
fn scale_by_size(samples: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let size = samples.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let scale = if size > 0.0 { 1.0 / size } else { 0.0 };
    samples.iter().map(|p| p.iter().map(|x| x * scale).collect()).collect()
}

/// K of the 0–1 test (correlation method) for a scalar series; NaN below 50 samples (the correlation
/// over n/10 lags means nothing with fewer).
pub fn zero_one_test(series: &[f64]) -> f64 {
    let n = series.len();
    if n < 50 {
        return f64::NAN;
    }
    let mean = series.iter().sum::<f64>() / n as f64;
    let lags = n / 10;
    let mut ks: Vec<f64> = (0..100)
        .map(|i| {
            let c = PI / 5.0 + (3.0 * PI / 5.0) * (i as f64 + 0.5) / 100.0;
            // Translation variables p(j), q(j).
            let (mut p, mut q) = (Vec::with_capacity(n), Vec::with_capacity(n));
            let (mut sp, mut sq) = (0.0, 0.0);
            for (j, phi) in series.iter().enumerate() {
                sp += phi * ((j + 1) as f64 * c).cos();
                sq += phi * ((j + 1) as f64 * c).sin();
                p.push(sp);
                q.push(sq);
            }
            // Modified mean-square displacement D(m) = M(m) − mean² (1 − cos mc)/(1 − cos c).
            let d: Vec<f64> = (1..=lags)
                .map(|m| {
                    let count = n - m;
                    let msd = (0..count)
                        .map(|j| (p[j + m] - p[j]).powi(2) + (q[j + m] - q[j]).powi(2))
                        .sum::<f64>()
                        / count as f64;
                    msd - mean * mean * (1.0 - (m as f64 * c).cos()) / (1.0 - c.cos())
                })
                .collect();
            let xi: Vec<f64> = (1..=lags).map(|m| m as f64).collect();
            correlation(&xi, &d)
        })
        .filter(|k| k.is_finite())
        .collect();
    if ks.is_empty() {
        return f64::NAN;
    }
    ks.sort_by(f64::total_cmp);
    ks[ks.len() / 2]
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

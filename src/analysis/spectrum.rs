//! Amplitude spectra (FFT through rustfft) and their peaks.
//!
//! A Hann window tames leakage; the single-sided amplitude is scaled so that a sinusoid of amplitude A
//! on a bin shows as A (the window's coherent gain Σw/N is divided out).
//!
//! ```
//! use rubsim::analysis::spectrum::amplitude_spectrum;
//! let rate = 1000.0;
//! let samples: Vec<f64> = (0..1000).map(|k| 2.5 * (2.0 * std::f64::consts::PI * 50.0 * k as f64 / rate).sin()).collect();
//! let spectrum = amplitude_spectrum(&samples, rate);
//! let peak = spectrum.peaks(0.1)[0];
//! assert!((peak.0 - 50.0).abs() < 1e-9 && (peak.1 - 2.5).abs() < 1e-9);
//! ```

use rustfft::{FftPlanner, num_complex::Complex};
use std::f64::consts::PI;

/// Single-sided amplitude spectrum.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spectrum {
    pub frequency_hz: Vec<f64>,
    pub amplitude: Vec<f64>,
}

/// The FFT of `samples` with their mean removed and a Hann window applied, and the window's coherent
/// gain Σw.
fn windowed_fft(mut samples: Vec<Complex<f64>>) -> (Vec<Complex<f64>>, f64) {
    let n = samples.len();
    let mean = samples.iter().sum::<Complex<f64>>() / n as f64;
    let mut gain = 0.0;
    for (k, sample) in samples.iter_mut().enumerate() {
        let weight = 0.5 - 0.5 * (2.0 * PI * k as f64 / n as f64).cos();
        gain += weight;
        *sample = (*sample - mean) * weight;
    }
    FftPlanner::new().plan_fft_forward(n).process(&mut samples);
    (samples, gain)
}

/// The amplitude spectrum of uniformly sampled data (mean removed), from 0 to the Nyquist frequency.
pub fn amplitude_spectrum(samples: &[f64], sample_rate_hz: f64) -> Spectrum {
    let n = samples.len();
    if n < 2 {
        return Spectrum::default();
    }
    let (buffer, gain) = windowed_fft(samples.iter().map(|&x| Complex::new(x, 0.0)).collect());
    let bins = n / 2 + 1;
    Spectrum {
        frequency_hz: (0..bins).map(|k| k as f64 * sample_rate_hz / n as f64).collect(),
        amplitude: (0..bins).map(|k| buffer[k].norm() * if k == 0 { 1.0 } else { 2.0 } / gain).collect(),
    }
}

/// The full (directional) spectrum of an orbit, x + iy sampled uniformly (means removed): frequencies
/// from −Nyquist to +Nyquist, increasing, a circle of radius r turning at f about +z (counter-clockwise
/// seen from +z) showing as r at +f, one turning the other way as r at −f. Forward and backward whirl
/// part by sign, which the spectrum of x alone cannot tell. Hann-windowed, the coherent gain divided
/// out, as [`amplitude_spectrum`].
///
/// ```
/// use rubsim::analysis::spectrum::full_spectrum;
/// let (rate, f) = (1000.0, 50.0);
/// let phase = |k: usize| 2.0 * std::f64::consts::PI * f * k as f64 / rate;
/// // A circle of 3 forward and one of 1 backward: an ellipse.
/// let x: Vec<f64> = (0..1000).map(|k| 3.0 * phase(k).cos() + phase(k).cos()).collect();
/// let y: Vec<f64> = (0..1000).map(|k| 3.0 * phase(k).sin() - phase(k).sin()).collect();
/// let spectrum = full_spectrum(&x, &y, rate);
/// let at = |hz: f64| spectrum.amplitude[spectrum.frequency_hz.iter().position(|&v| (v - hz).abs() < 1e-9).unwrap()];
/// assert!((at(50.0) - 3.0).abs() < 1e-9 && (at(-50.0) - 1.0).abs() < 1e-9);
/// ```
pub fn full_spectrum(x: &[f64], y: &[f64], sample_rate_hz: f64) -> Spectrum {
    let n = x.len().min(y.len());
    if n < 2 {
        return Spectrum::default();
    }
    let (buffer, gain) = windowed_fft((0..n).map(|k| Complex::new(x[k], y[k])).collect());
    // Bin k is frequency k·rate/n for k < n/2 and (k − n)·rate/n above: reordered from the most
    // negative.
    let negative = n / 2;
    let order = (n - negative..n).chain(0..n - negative);
    let (frequency_hz, amplitude) = order
        .map(|k| {
            let signed = if k >= n - negative { k as f64 - n as f64 } else { k as f64 };
            (signed * sample_rate_hz / n as f64, buffer[k].norm() / gain)
        })
        .unzip();
    Spectrum { frequency_hz, amplitude }
}

impl Spectrum {
    /// Local maxima above `relative` × the largest amplitude, as (frequency Hz, amplitude), largest first.
    pub fn peaks(&self, relative: f64) -> Vec<(f64, f64)> {
        let a = &self.amplitude;
        let largest = a.iter().copied().fold(0.0, f64::max);
        let mut peaks: Vec<(f64, f64)> = (1..a.len().saturating_sub(1))
            .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= relative * largest && a[k] > 0.0)
            .map(|k| (self.frequency_hz[k], a[k]))
            .collect();
        peaks.sort_by(|x, y| y.1.total_cmp(&x.1));
        peaks
    }
}

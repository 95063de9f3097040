//! Order tracking of a run-up (docs/physics.md section 6.11): the 1×LPR and 1×HPR components of a
//! recorded motion against speed, the curve a rig test's tracking filter shows.
//!
//! Over a window of N LPR revolutions, each channel s(t) (a probe's x or y) is fitted in the
//! Hann-weighted least-squares sense by
//!
//! ```text
//! s(t) ≈ c₀ + c₁ τ + Σ_r (a_r cos Θ_r(t) + b_r sin Θ_r(t)),   τ = (t − t_c) / (half the window)
//! ```
//! with Θ_r each exciting rotor's signed angle (recorded, so a varying speed and the counter-rotation
//! are followed exactly) and the offset and drift c₀, c₁ absorbing slow motion. The steady unbalance
//! response is q = Re(X e^{iΘ}) (the harmonic solve's convention, [`crate::solve::harmonic`]), so the
//! line's complex amplitude is X_r = a_r − i b_r, and x and y together make a [`HarmonicOrbit`] read
//! by the same probes, axes and phase lags as the unbalance response. The lines are fitted together:
//! the window must hold at least one beat between them, |N_H − N_L| ≥ 1 revolution.
//!
//! The speed of a window is its mean, ΔΘ/Δt between its first and last samples: for a linear ramp,
//! the speed at its centre.
//!
//! ```
//! use rubsim::analysis::order_tracking::{TrackingInput, TrackingSettings, track};
//! use rubsim::config::RotorId;
//! // The LPR ramps from 50 to 100 rad/s; x carries its 1× line of amplitude 3 at a lag of 0.5 rad.
//! let time: Vec<f64> = (0..20_000).map(|k| k as f64 * 1e-4).collect();
//! let angle: Vec<f64> = time.iter().map(|t| 50.0 * t + 12.5 * t * t).collect();
//! let x: Vec<f64> = angle.iter().map(|a| 3.0 * (a - 0.5).cos()).collect();
//! let y = vec![0.0; x.len()];
//! let input = TrackingInput {
//!     time_s: &time,
//!     angles_rad: vec![(RotorId::Lpr, &angle)],
//!     channels: vec![("probe".into(), &x, &y)],
//! };
//! let tracked = track(&input, &TrackingSettings::default()).unwrap();
//! assert_eq!(tracked.points.len(), 7); // 23.9 revolutions: windows of 10, every 2
//! let reading = tracked.points[3].orbits[0][0].probe(0.0);
//! assert!((reading.amplitude - 3.0).abs() < 1e-9 && (reading.phase_lag_rad - 0.5).abs() < 1e-9);
//! ```

use super::harmonic_orbit::HarmonicOrbit;
use crate::config::RotorId;
use faer::c64;
use nalgebra::DMatrix;
use std::f64::consts::{PI, TAU};
use std::fmt;

/// The tracking filter's window and spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingSettings {
    /// Window length, LPR revolutions.
    pub window_revolutions: f64,
    /// Spacing of successive windows' centres, LPR revolutions.
    pub step_revolutions: f64,
}

impl Default for TrackingSettings {
    /// 10 revolutions a window (two beats of the default rotor's lines, at the speed ratio −1.2), a
    /// point every 2 revolutions.
    fn default() -> TrackingSettings {
        TrackingSettings { window_revolutions: 10.0, step_revolutions: 2.0 }
    }
}

/// A recorded motion to track: sample times, the exciting rotors' signed angles, and the channels'
/// x and y, all of one length.
#[derive(Debug, Clone)]
pub struct TrackingInput<'a> {
    pub time_s: &'a [f64],
    /// One per line to track; the LPR's (first) sets the windows.
    pub angles_rad: Vec<(RotorId, &'a [f64])>,
    /// (label, x, y).
    pub channels: Vec<(String, &'a [f64], &'a [f64])>,
}

/// One window's result.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedPoint {
    /// The window's centre, s.
    pub time_s: f64,
    /// The mean signed speed of each tracked rotor over the window, rad/s (the input's order).
    pub speeds_rad_s: Vec<f64>,
    /// orbits[line][channel]: each line's orbit of each channel.
    pub orbits: Vec<Vec<HarmonicOrbit>>,
}

impl TrackedPoint {
    /// The LPR's speed, rpm.
    pub fn lpr_speed_rpm(&self) -> f64 {
        crate::rad_s_to_rpm(self.speeds_rad_s[0])
    }
}

/// The tracked lines.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    /// The lines' rotors, LPR first.
    pub rotors: Vec<RotorId>,
    pub labels: Vec<String>,
    pub points: Vec<TrackedPoint>,
}

/// Why a motion could not be tracked.
#[derive(Debug, Clone, PartialEq)]
pub enum TrackingError {
    /// The input is malformed: lengths, order, values.
    Input(String),
    /// The LPR turns fewer revolutions than one window.
    TooShort { revolutions: f64, window: f64 },
    /// The two lines do not beat apart within a window (speed ratio near ±1).
    Inseparable { time_s: f64, beat_revolutions: f64 },
}

impl fmt::Display for TrackingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrackingError::Input(m) => write!(f, "{m}"),
            TrackingError::TooShort { revolutions, window } => write!(
                f,
                "the LPR turns {revolutions:.1} revolutions over the record, fewer than one tracking window \
                 ({window} revolutions): record a longer run or shorten the window"
            ),
            TrackingError::Inseparable { time_s, beat_revolutions } => write!(
                f,
                "the 1×LPR and 1×HPR lines beat apart by only {beat_revolutions:.2} revolutions in the \
                 window at {time_s:.3} s (the speeds are nearly equal in size), so a fit cannot tell them \
                 apart: lengthen the window to a beat at least"
            ),
        }
    }
}

impl std::error::Error for TrackingError {}

/// The most points a tracking makes.
pub const MAX_POINTS: usize = 1_000_000;

/// The smallest |R_jj| / max |R_ii| of the fit's QR factor accepted: below it the columns (offset,
/// drift, the lines' cosines and sines) are dependent to working precision.
const CONDITION_LIMIT: f64 = 1e-10;

/// The Hann weight at fraction u ∈ [0, 1] of a window, kept above zero at the ends so every sample
/// counts a little.
fn hann(u: f64) -> f64 {
    (PI * u).sin().powi(2) + 1e-3
}

/// Tracks every line of `input` over windows of `settings`.
pub fn track(input: &TrackingInput<'_>, settings: &TrackingSettings) -> Result<Tracking, TrackingError> {
    let n = input.time_s.len();
    let bad = |m: String| Err(TrackingError::Input(m));
    if !(settings.window_revolutions > 0.0 && settings.step_revolutions > 0.0) {
        return bad("the tracking window and step must be positive revolutions".into());
    }
    let Some(&(first, lpr_angle)) = input.angles_rad.first() else {
        return bad("no rotor angle to track against".into());
    };
    if first != RotorId::Lpr {
        return bad("the LPR's angle must come first".into());
    }
    for (rotor, angle) in &input.angles_rad {
        if angle.len() != n {
            return bad(format!("{rotor} angle: {} samples for {n} times", angle.len()));
        }
    }
    for (label, x, y) in &input.channels {
        if x.len() != n || y.len() != n {
            return bad(format!("{label}: {} x and {} y samples for {n} times", x.len(), y.len()));
        }
    }
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !finite(input.time_s)
        || input.angles_rad.iter().any(|(_, a)| !finite(a))
        || input.channels.iter().any(|(_, x, y)| !finite(x) || !finite(y))
    {
        return bad("the record holds a value that is not finite".into());
    }
    // Non-decreasing: a master may record a communication point twice.
    if input.time_s.windows(2).any(|w| w[1] < w[0]) {
        return bad("the sample times must not decrease".into());
    }
    // The windows are laid along the LPR's revolutions from the first sample, counted in its sense of
    // turning, which must not go back.
    let sense = if lpr_angle.last() >= lpr_angle.first() { 1.0 } else { -1.0 };
    let progress: Vec<f64> = lpr_angle.iter().map(|a| sense * (a - lpr_angle[0]) / TAU).collect();
    if progress.windows(2).any(|w| w[1] < w[0]) {
        return bad("the LPR's angle goes back and forth: track a run whose LPR turns one way".into());
    }
    let total = progress.last().copied().unwrap_or(0.0);
    let window = settings.window_revolutions;
    if total < window {
        return Err(TrackingError::TooShort { revolutions: total, window });
    }

    let lines = input.angles_rad.len();
    let unknowns = 2 + 2 * lines;
    let windows = ((total - window) / settings.step_revolutions + 1e-9).floor() + 1.0;
    if windows > MAX_POINTS as f64 {
        return bad(format!(
            "a step of {} revolutions over {total:.0} gives {windows:.0} tracked points, more than {MAX_POINTS}: \
             lengthen the step",
            settings.step_revolutions
        ));
    }
    let mut points = Vec::new();
    for k in 0..windows as usize {
        let centre = 0.5 * window + k as f64 * settings.step_revolutions;
        let start = progress.partition_point(|&p| p < centre - 0.5 * window);
        let end = progress.partition_point(|&p| p <= centre + 0.5 * window);
        if end - start < unknowns + 1 {
            continue;
        }
        let (t0, t1) = (input.time_s[start], input.time_s[end - 1]);
        if t1 <= t0 {
            return bad(format!(
                "the window at {t0:.3} s holds one time only: the sample times must advance"
            ));
        }
        let t_c = 0.5 * (t0 + t1);
        let half = 0.5 * (t1 - t0);
        let speeds: Vec<f64> =
            input.angles_rad.iter().map(|(_, a)| (a[end - 1] - a[start]) / (t1 - t0)).collect();
        let revolutions: Vec<f64> = speeds.iter().map(|w| w.abs() * (t1 - t0) / TAU).collect();
        if let Some((r, turned)) = revolutions.iter().enumerate().find(|(_, n)| **n < 1.0) {
            return bad(format!(
                "the {} turns {turned:.2} revolutions in the window at {t_c:.3} s: its 1× line cannot be \
                 told from the offset",
                input.angles_rad[r].0
            ));
        }
        // Four samples a period of the fastest line: well clear of aliasing (two is Nyquist's limit).
        let fastest = revolutions.iter().copied().fold(0.0, f64::max);
        if ((end - start) as f64) < 4.0 * fastest {
            return bad(format!(
                "{} samples for {fastest:.1} revolutions in the window at {t_c:.3} s: record at least 4 \
                 samples a revolution of the fastest rotor",
                end - start
            ));
        }
        if lines == 2 {
            let beat = (revolutions[1] - revolutions[0]).abs();
            if beat < 1.0 {
                return Err(TrackingError::Inseparable { time_s: t_c, beat_revolutions: beat });
            }
        }
        // The weighted least-squares problem √w A c ≈ √w s, one right-hand side per channel coordinate,
        // solved by QR (the normal equations would square its condition number).
        let rows = end - start;
        let mut design = DMatrix::<f64>::zeros(rows, unknowns);
        let mut values = DMatrix::<f64>::zeros(rows, 2 * input.channels.len());
        for (row, k) in (start..end).enumerate() {
            let tau = (input.time_s[k] - t_c) / half;
            let root_weight = hann(0.5 * (tau + 1.0)).sqrt();
            design[(row, 0)] = root_weight;
            design[(row, 1)] = root_weight * tau;
            for (r, (_, angle)) in input.angles_rad.iter().enumerate() {
                let (sin, cos) = angle[k].sin_cos();
                design[(row, 2 + 2 * r)] = root_weight * cos;
                design[(row, 3 + 2 * r)] = root_weight * sin;
            }
            for (c, (_, x, y)) in input.channels.iter().enumerate() {
                values[(row, 2 * c)] = root_weight * x[k];
                values[(row, 2 * c + 1)] = root_weight * y[k];
            }
        }
        let qr = design.qr();
        let r = qr.r();
        let diagonal: Vec<f64> = r.diagonal().iter().map(|d| d.abs()).collect();
        let largest = diagonal.iter().copied().fold(0.0, f64::max);
        if diagonal.iter().any(|&d| d <= CONDITION_LIMIT * largest) {
            return bad(format!(
                "the tracking fit at {t_c:.3} s is singular to working precision: the lines and the offset \
                 cannot be told apart over the window (lengthen it)"
            ));
        }
        let Some(solution) = r.solve_upper_triangular(&(qr.q().transpose() * values)) else {
            return bad(format!("the tracking fit at {t_c:.3} s is singular"));
        };
        let amplitude =
            |r: usize, column: usize| c64::new(solution[(2 + 2 * r, column)], -solution[(3 + 2 * r, column)]);
        let orbits = (0..lines)
            .map(|r| {
                (0..input.channels.len())
                    .map(|c| HarmonicOrbit {
                        x: amplitude(r, 2 * c),
                        y: amplitude(r, 2 * c + 1),
                        omega_rad_s: speeds[r],
                    })
                    .collect()
            })
            .collect();
        points.push(TrackedPoint { time_s: t_c, speeds_rad_s: speeds, orbits });
    }
    if points.is_empty() {
        return bad(format!(
            "no window of {window} revolutions holds {} samples or more: record more densely",
            unknowns + 1
        ));
    }
    Ok(Tracking {
        rotors: input.angles_rad.iter().map(|(r, _)| *r).collect(),
        labels: input.channels.iter().map(|(l, _, _)| l.clone()).collect(),
        points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two lines at counter-rotating, ramping speeds, with an offset, a drift and a free vibration at
    /// another frequency, recovered to the leakage the Hann window leaves.
    #[test]
    fn separates_two_ramping_lines() {
        let dt = 2e-5;
        let time: Vec<f64> = (0..150_000).map(|k| k as f64 * dt).collect();
        let lpr: Vec<f64> = time.iter().map(|t| 300.0 * t + 40.0 * t * t).collect();
        let hpr: Vec<f64> = lpr.iter().map(|a| -1.2 * a + 0.3).collect();
        let (xl, xh) = (c64::new(2.0, -1.0), c64::new(-0.5, 0.7));
        let (yl, yh) = (c64::new(0.3, 1.5), c64::new(0.8, 0.1));
        let line = |z: c64, a: f64| z.re * a.cos() - z.im * a.sin();
        let x: Vec<f64> =
            (0..time.len()).map(|k| line(xl, lpr[k]) + line(xh, hpr[k]) + 0.1 + 0.05 * time[k]).collect();
        let y: Vec<f64> = (0..time.len())
            .map(|k| line(yl, lpr[k]) + line(yh, hpr[k]) + 1e-3 * (2000.0 * time[k]).sin())
            .collect();
        let input = TrackingInput {
            time_s: &time,
            angles_rad: vec![(RotorId::Lpr, &lpr), (RotorId::Hpr, &hpr)],
            channels: vec![("p".into(), &x, &y)],
        };
        let tracked = track(&input, &TrackingSettings::default()).unwrap();
        assert!(tracked.points.len() > 50);
        for point in &tracked.points {
            let (l, h) = (point.orbits[0][0], point.orbits[1][0]);
            for (got, want) in [(l.x, xl), (l.y, yl), (h.x, xh), (h.y, yh)] {
                assert!((got - want).norm() < 2e-4, "{got} against {want} at {} s", point.time_s);
            }
            // The mean speed of a window of a linear ramp is the speed at its centre.
            let lpr_speed = 300.0 + 80.0 * point.time_s;
            assert!((point.speeds_rad_s[0] - lpr_speed).abs() < 1e-6 * lpr_speed);
            assert!((point.speeds_rad_s[1] + 1.2 * lpr_speed).abs() < 1e-6 * lpr_speed);
        }
    }

    #[test]
    fn refuses_what_it_cannot_track() {
        let time: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-3).collect();
        let lpr: Vec<f64> = time.iter().map(|t| 100.0 * t).collect();
        let reversed: Vec<f64> = lpr.iter().map(|a| -a).collect();
        let x = vec![0.0; time.len()];
        let input =
            |angles_rad| TrackingInput { time_s: &time, angles_rad, channels: vec![("p".into(), &x, &x)] };
        let settings = TrackingSettings::default();
        // 100 rad in 1 s is 15.9 revolutions: enough for one window, not for one of 20.
        assert!(track(&input(vec![(RotorId::Lpr, &lpr)]), &settings).is_ok());
        let long = TrackingSettings { window_revolutions: 20.0, ..settings };
        let too_short = track(&input(vec![(RotorId::Lpr, &lpr)]), &long);
        assert!(matches!(too_short, Err(TrackingError::TooShort { .. })), "{too_short:?}");
        // Speeds equal in size do not beat apart.
        let same = track(&input(vec![(RotorId::Lpr, &lpr), (RotorId::Hpr, &reversed)]), &settings);
        assert!(matches!(same, Err(TrackingError::Inseparable { .. })), "{same:?}");
        let tiny = TrackingSettings { step_revolutions: 1e-20, ..settings };
        let tiny = track(&input(vec![(RotorId::Lpr, &lpr)]), &tiny);
        assert!(matches!(&tiny, Err(TrackingError::Input(m)) if m.contains("lengthen the step")), "{tiny:?}");
        let hpr_first = track(&input(vec![(RotorId::Hpr, &lpr)]), &settings);
        assert!(matches!(hpr_first, Err(TrackingError::Input(_))), "{hpr_first:?}");
        let at_rest = vec![0.5; time.len()];
        let still = track(&input(vec![(RotorId::Lpr, &lpr), (RotorId::Hpr, &at_rest)]), &settings);
        assert!(matches!(&still, Err(TrackingError::Input(m)) if m.contains("cannot be told")), "{still:?}");
        // 3.2 samples a revolution.
        let every = |v: &[f64]| v.iter().step_by(20).copied().collect::<Vec<f64>>();
        let (time, lpr, x) = (every(&time), every(&lpr), every(&x));
        let coarse = TrackingInput {
            time_s: &time,
            angles_rad: vec![(RotorId::Lpr, &lpr)],
            channels: vec![("p".into(), &x, &x)],
        };
        let coarse = track(&coarse, &settings);
        assert!(matches!(&coarse, Err(TrackingError::Input(m)) if m.contains("at least 4")), "{coarse:?}");
    }
}

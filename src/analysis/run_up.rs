//! Run-up tracking against the linear system (docs/physics.md section 6.11): the 1× lines tracked
//! from a recorded run ([`order_tracking`](super::order_tracking)) beside the steady unbalance
//! response ([`unbalance`](super::unbalance)) at the same speeds, and how far apart they are.
//!
//! A run slow enough to be quasi-steady, without rub, follows the linear response: the deviation
//! |X_tracked − X_linear| / |X_linear| (complex, amplitude and phase together) stays small away from
//! the critical speeds. Near them the run lags behind the steady response (the peak is passed before
//! it builds up) and the free vibration it leaves decays at the mode's damping. Each point records its
//! distance from the nearest peak (of any line) in half-power bandwidths, so that "away" is measured.

use super::order_tracking::{Tracking, TrackingError, TrackingInput, TrackingSettings, track};
use super::response::{TimeHistory, Watch};
use super::unbalance::{Probe, ProbeSite, UnbalanceResponse, UnbalanceSettings, unbalance_response};
use crate::config::RotorId;
use crate::model::Model;
use crate::solve::harmonic::{HarmonicError, HarmonicSystem};
use std::fmt;

/// A recorded run: sample times, the rotors' signed angles (LPR first) and the watched nodes' motion.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedRun {
    pub time_s: Vec<f64>,
    pub angles_rad: Vec<(RotorId, Vec<f64>)>,
    pub nodes: Vec<RecordedNode>,
}

impl RecordedRun {
    /// The run `simulate` recorded of `watches` (its recording's, in order) on `model`.
    pub fn from_history(model: &Model, history: &TimeHistory, watches: &[Watch]) -> RecordedRun {
        assert_eq!(watches.len(), history.nodes.len(), "one history per watched node");
        let mut angles_rad = vec![(RotorId::Lpr, history.lpr_angle_rad.clone())];
        if model.rotors.iter().any(|r| r.id == RotorId::Hpr) {
            angles_rad.push((RotorId::Hpr, history.hpr_angle_rad.clone()));
        }
        let nodes = watches
            .iter()
            .zip(&history.nodes)
            .map(|(w, n)| RecordedNode { watch: w.clone(), x_m: n.x_m.clone(), y_m: n.y_m.clone() })
            .collect();
        RecordedRun { time_s: history.time_s.clone(), angles_rad, nodes }
    }
}

/// One recorded node's x and y, m.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedNode {
    pub watch: Watch,
    pub x_m: Vec<f64>,
    pub y_m: Vec<f64>,
}

/// The tracked lines and the linear response at their speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct RunUp {
    /// The probes tracked: every recorded node, then each rub section whose nodes were recorded (its
    /// relative motion).
    pub probes: Vec<Probe>,
    pub tracking: Tracking,
    /// The unbalance response with the rub sections open over the tracked speeds, 20 more beyond each
    /// end (a fifth of the range) and the speeds it adds across each resonance.
    pub linear: UnbalanceResponse,
    /// For each tracked point, its speed's index in `linear.speeds_rpm`.
    pub linear_index: Vec<usize>,
}

/// The recorded HPR/LPR speed ratio may part from the rotor file's by this fraction of it.
pub const SPEED_RATIO_TOLERANCE: f64 = 1e-3;

/// Speeds the linear response adds beyond each end of the tracked range, to find the peaks there.
const EXTENSION_SPEEDS: usize = 20;

/// Why a run could not be compared.
#[derive(Debug, Clone, PartialEq)]
pub enum RunUpError {
    Tracking(TrackingError),
    Harmonic(HarmonicError),
    /// The run's HPR did not turn at the rotor file's speed ratio.
    SpeedRatio {
        time_s: f64,
        recorded: f64,
        model: f64,
    },
}

impl fmt::Display for RunUpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunUpError::Tracking(e) => write!(f, "run-up tracking: {e}"),
            RunUpError::Harmonic(e) => write!(f, "the linear response at the tracked speeds: {e}"),
            RunUpError::SpeedRatio { time_s, recorded, model } => write!(
                f,
                "at {time_s:.3} s the HPR turns at {recorded:.6} times the LPR, but the rotor file's speed_ratio \
                 is {model}: the linear response is for that ratio (give the run's with --set speed_ratio=...)"
            ),
        }
    }
}

impl std::error::Error for RunUpError {}

/// One tracked point of one line at one probe, beside the linear response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// |X_tracked − X_linear| / |X_linear| over x and y (NaN where the linear response is zero).
    pub relative: f64,
    /// The distance from the nearest peak of any line, in half-power bandwidths (infinite when no line
    /// has a peak with a bandwidth).
    pub bandwidths_from_peak: f64,
}

/// Tracks `run` over the windows of `settings` and solves the linear response of `model` (rub sections
/// open) at the tracked speeds.
pub fn compare(model: &Model, run: &RecordedRun, settings: &TrackingSettings) -> Result<RunUp, RunUpError> {
    let mut probes: Vec<Probe> = run
        .nodes
        .iter()
        .map(|n| Probe { label: n.watch.label.clone(), site: ProbeSite::Node(n.watch.node) })
        .collect();
    let mut channels: Vec<(Vec<f64>, Vec<f64>)> =
        run.nodes.iter().map(|n| (n.x_m.clone(), n.y_m.clone())).collect();
    let recorded = |node: usize| run.nodes.iter().position(|n| n.watch.node == node);
    for (k, rub) in model.rubs.iter().enumerate() {
        let Some(inner) = recorded(rub.inner_node) else { continue };
        let outer = match rub.outer_node {
            Some(node) => match recorded(node) {
                Some(outer) => Some(outer),
                None => continue,
            },
            None => None,
        };
        // The inner node's motion less the outer one's (the casing's 0), x then y.
        let relative = |of: fn(&RecordedNode) -> &[f64]| -> Vec<f64> {
            let a = of(&run.nodes[inner]);
            match outer {
                Some(o) => a.iter().zip(of(&run.nodes[o])).map(|(a, b)| a - b).collect(),
                None => a.to_vec(),
            }
        };
        channels.push((relative(|n| &n.x_m), relative(|n| &n.y_m)));
        probes.push(Probe { label: rub.name.clone(), site: ProbeSite::RubSection(k) });
    }
    // The HPR's line where it turns (a speed ratio of 0 holds it at rest).
    let angles_rad: Vec<(RotorId, &[f64])> = run
        .angles_rad
        .iter()
        .filter(|(rotor, _)| *rotor == RotorId::Lpr || model.speed_ratio != 0.0)
        .map(|(r, a)| (*r, a.as_slice()))
        .collect();
    let input = TrackingInput {
        time_s: &run.time_s,
        angles_rad,
        channels: probes
            .iter()
            .zip(&channels)
            .map(|(p, (x, y))| (p.label.clone(), x.as_slice(), y.as_slice()))
            .collect(),
    };
    let tracking = track(&input, settings).map_err(RunUpError::Tracking)?;
    // The linear response turns the HPR at the rotor file's speed ratio: the run must have too.
    for point in &tracking.points {
        if let [lpr, hpr] = point.speeds_rad_s[..] {
            let ratio = hpr / lpr;
            if (ratio - model.speed_ratio).abs() > SPEED_RATIO_TOLERANCE * model.speed_ratio.abs() {
                return Err(RunUpError::SpeedRatio {
                    time_s: point.time_s,
                    recorded: ratio,
                    model: model.speed_ratio,
                });
            }
        }
    }

    let mut speeds: Vec<f64> = tracking.points.iter().map(|p| p.lpr_speed_rpm()).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    // Peaks within a fifth of the range beyond either end count too (the grid finds peaks inside it).
    if let (Some(&low), Some(&high)) = (speeds.first(), speeds.last()) {
        let reach = 0.2 * (high - low).max(0.01 * high.abs());
        let step = reach / EXTENSION_SPEEDS as f64;
        let below =
            (1..=EXTENSION_SPEEDS).rev().map(|k| low - step * k as f64).filter(|&s| s >= 0.0 || low < 0.0);
        let above = (1..=EXTENSION_SPEEDS).map(|k| high + step * k as f64);
        speeds = below.chain(speeds.iter().copied()).chain(above).collect();
    }
    let system = HarmonicSystem::new(model, None).map_err(RunUpError::Harmonic)?;
    let linear = unbalance_response(&system, &UnbalanceSettings::new(speeds), &probes, &|_, _| {})
        .map_err(RunUpError::Harmonic)?;
    let linear_index = tracking
        .points
        .iter()
        .map(|p| {
            let rpm = p.lpr_speed_rpm();
            linear
                .speeds_rpm
                .iter()
                .position(|&s| s == rpm)
                .expect("the tracked speeds are on the response's grid")
        })
        .collect();
    Ok(RunUp { probes, tracking, linear, linear_index })
}

impl RunUp {
    /// The probes at disks and rub sections (what the summary and the picture show).
    pub fn shown_probes(&self, model: &Model) -> Vec<usize> {
        (0..self.probes.len()).filter(|&p| self.probes[p].is_shown(model)).collect()
    }

    /// The linear response line of `rotor`, if its unbalance excites one.
    pub fn linear_line(&self, rotor: RotorId) -> Option<&super::unbalance::ResponseLine> {
        self.linear.lines.iter().find(|l| l.rotor == rotor)
    }

    /// The deviation of tracked point `point` of the tracking's line `line` at `probe` from the linear
    /// response; `None` when the rotor's unbalance excites no linear line.
    pub fn deviation(&self, point: usize, line: usize, probe: usize) -> Option<Deviation> {
        let rotor = self.tracking.rotors[line];
        let linear = self.linear_line(rotor)?;
        let tracked = self.tracking.points[point].orbits[line][probe];
        let reference = linear.orbits[probe][self.linear_index[point]];
        let scale = (reference.x.norm_sqr() + reference.y.norm_sqr()).sqrt();
        let difference = ((tracked.x - reference.x).norm_sqr() + (tracked.y - reference.y).norm_sqr()).sqrt();
        let relative = if scale > 0.0 { difference / scale } else { f64::NAN };
        let rpm = self.tracking.points[point].lpr_speed_rpm();
        // Every line's peaks: the free vibration a critical speed leaves behind reaches every line's
        // fit.
        let bandwidths_from_peak = self
            .linear
            .lines
            .iter()
            .flat_map(|line| line.peaks.iter().flatten())
            .filter_map(|rated| {
                let peak = rated.peak;
                let bandwidth = match peak.half_power_rpm {
                    (Some(n1), Some(n2)) => n2 - n1,
                    (Some(side), None) | (None, Some(side)) => 2.0 * (peak.speed_rpm - side).abs(),
                    (None, None) => return None,
                };
                Some((rpm - peak.speed_rpm).abs() / bandwidth)
            })
            .fold(f64::INFINITY, f64::min);
        Some(Deviation { relative, bandwidths_from_peak })
    }

    /// The largest deviation of the tracking's line `line` over `probes`, among the points at least
    /// `bandwidths` half-power bandwidths from every peak: (deviation, LPR rpm).
    pub fn largest_deviation(&self, line: usize, probes: &[usize], bandwidths: f64) -> Option<(f64, f64)> {
        let mut worst: Option<(f64, f64)> = None;
        for (k, point) in self.tracking.points.iter().enumerate() {
            for &p in probes {
                let Some(d) = self.deviation(k, line, p) else { continue };
                if d.relative.is_finite()
                    && d.bandwidths_from_peak >= bandwidths
                    && worst.is_none_or(|w| d.relative > w.0)
                {
                    worst = Some((d.relative, point.lpr_speed_rpm()));
                }
            }
        }
        worst
    }
}

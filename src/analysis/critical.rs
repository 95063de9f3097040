//! Critical speeds: where a modal frequency meets an unbalance excitation line (docs/physics.md section 6.5).
//!
//! An unbalance on rotor r turns with it, so it excites at f = |Ω_r|/2π, in r's spin sense. In terms of
//! the LPR speed the LPR line is f = Ω_L/2π and the HPR line f = |λ| Ω_L/2π. Crossings are bracketed on
//! the Campbell grid with the k-th smallest frequency f_k(Ω), which is continuous in Ω even where
//! branches cross, and refined by the Illinois false-position method to 1e-3 rpm. A crossing is a
//! *critical speed* (excited by that rotor's unbalance) when the mode is lateral and whirls forward in
//! the exciting rotor's sense on that rotor's nodes.

use super::campbell::{BranchPoint, CampbellDiagram};
use crate::config::RotorId;
use crate::solve::modal::{ModalError, ModalProblem, ModeKind, Whirl};
use crate::{rad_s_to_rpm, rpm_to_rad_s};

/// One crossing of an excitation line with a frequency curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Rotor whose unbalance gives the line.
    pub excitation: RotorId,
    pub lpr_speed_rpm: f64,
    /// |speed| of the exciting rotor there, rpm.
    pub exciting_rotor_speed_rpm: f64,
    pub frequency_hz: f64,
    /// Position of the mode in ascending frequency at that speed (0-based).
    pub sorted_index: usize,
    pub mode: BranchPoint,
}

impl Crossing {
    /// Whirl of the mode relative to the exciting rotor's spin.
    pub fn whirl(&self) -> Whirl {
        self.mode.whirl[self.excitation.index()]
    }

    /// True when the exciting rotor's unbalance drives this mode: lateral, forward in its sense.
    pub fn is_critical(&self) -> bool {
        self.mode.kind == ModeKind::Lateral && self.whirl() == Whirl::Forward
    }
}

/// Crossings are sought up to this multiple of a diagram's frequency limit.
pub const CROSSING_REACH: f64 = 1.5;

/// Frequency (Hz) of the excitation line of `rotor` at an LPR speed (rpm).
pub fn excitation_frequency_hz(speed_ratio: f64, rotor: RotorId, lpr_speed_rpm: f64) -> f64 {
    let factor = match rotor {
        RotorId::Lpr => 1.0,
        RotorId::Hpr => speed_ratio.abs(),
    };
    factor * lpr_speed_rpm / 60.0
}

/// A grid interval where the k-th smallest frequency crosses an excitation line: (speed rpm, gap
/// f_k − line Hz) at both ends, of opposite signs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    pub excitation: RotorId,
    /// Position of the frequency in ascending order (0-based).
    pub sorted_index: usize,
    pub low: (f64, f64),
    pub high: (f64, f64),
}

/// Every crossing of `excitation`'s line with the frequencies of `diagram` inside its speed range,
/// ascending in speed. `problem` must be the one the diagram was computed with.
pub fn crossings(
    problem: &ModalProblem<'_>,
    diagram: &CampbellDiagram,
    excitation: RotorId,
) -> Result<Vec<Crossing>, ModalError> {
    let mut found = brackets(diagram, excitation)
        .iter()
        .map(|bracket| crossing_in(problem, diagram.speed_ratio, bracket))
        .collect::<Result<Vec<_>, _>>()?;
    found.sort_by(|a, b| a.lpr_speed_rpm.total_cmp(&b.lpr_speed_rpm));
    Ok(found)
}

/// The grid intervals of `diagram` where a frequency crosses `excitation`'s line, up to
/// [`CROSSING_REACH`] times the diagram's frequency limit (each refined by [`crossing_in`]).
pub fn brackets(diagram: &CampbellDiagram, excitation: RotorId) -> Vec<Bracket> {
    let line = |rpm: f64| excitation_frequency_hz(diagram.speed_ratio, excitation, rpm);
    // A speed lists its modes up to the reach and a few more: the k-th frequency it does not list
    // lies above the reach.
    let frequency =
        |i: usize, k: usize| diagram.sorted_frequencies_hz[i].get(k).copied().unwrap_or(f64::INFINITY);
    let count = diagram.sorted_frequencies_hz.iter().map(Vec::len).max().unwrap_or(0);
    let mut found = Vec::new();
    for k in 0..count {
        // Stop early: above the tracked band no crossing is wanted.
        let speeds = 0..diagram.sorted_frequencies_hz.len();
        if speeds.clone().all(|i| frequency(i, k) > diagram.max_frequency_hz * CROSSING_REACH) {
            break;
        }
        let gap = |i: usize| frequency(i, k) - line(diagram.speeds_rpm[i]);
        for i in 0..diagram.speeds_rpm.len().saturating_sub(1) {
            let (g0, g1) = (gap(i), gap(i + 1));
            if g0 == 0.0 || g0.signum() == g1.signum() {
                continue;
            }
            found.push(Bracket {
                excitation,
                sorted_index: k,
                low: (diagram.speeds_rpm[i], g0),
                high: (diagram.speeds_rpm[i + 1], g1),
            });
        }
    }
    found
}

/// The crossing inside a bracket, refined to 1e-3 rpm, with its mode there.
pub fn crossing_in(
    problem: &ModalProblem<'_>,
    speed_ratio: f64,
    bracket: &Bracket,
) -> Result<Crossing, ModalError> {
    let (excitation, k) = (bracket.excitation, bracket.sorted_index);
    let line = |rpm: f64| excitation_frequency_hz(speed_ratio, excitation, rpm);
    // An end where the grid did not list the k-th frequency (above its reach): computed here.
    let gap_at = |(rpm, gap): (f64, f64)| -> Result<(f64, f64), ModalError> {
        if gap.is_finite() {
            return Ok((rpm, gap));
        }
        let frequencies = problem.lowest_frequencies_hz(rpm_to_rad_s(rpm), k + 1)?;
        let fk = frequencies
            .get(k)
            .ok_or_else(|| ModalError::EigenSolverFailed(format!("no mode {} at {rpm} rpm", k + 1)))?;
        Ok((rpm, fk - line(rpm)))
    };
    let rpm = refine(problem, k, &line, gap_at(bracket.low)?, gap_at(bracket.high)?)?;
    let result = problem.lowest_modes(rpm_to_rad_s(rpm), k + 1, &|_, _| {})?;
    let mode = &result.modes[k];
    Ok(Crossing {
        excitation,
        lpr_speed_rpm: rpm,
        exciting_rotor_speed_rpm: rad_s_to_rpm(
            problem.model().rotor_speed_rad_s(excitation, rpm_to_rad_s(rpm)).abs(),
        ),
        frequency_hz: mode.frequency_hz,
        sorted_index: k,
        mode: BranchPoint::from_mode(mode),
    })
}

/// Root of g(Ω) = f_k(Ω) − line(Ω) in a bracket, by the Illinois variant of false position: stops when
/// successive estimates agree to 1e-3 rpm.
fn refine(
    problem: &ModalProblem<'_>,
    k: usize,
    line: &dyn Fn(f64) -> f64,
    (mut a, mut ga): (f64, f64),
    (mut b, mut gb): (f64, f64),
) -> Result<f64, ModalError> {
    const TOLERANCE_RPM: f64 = 1e-3;
    let mut estimate = a;
    let mut retained = 0i8; // which end was kept last: −1 a, +1 b
    for _ in 0..100 {
        let c = (a * gb - b * ga) / (gb - ga);
        let converged = (c - estimate).abs() < TOLERANCE_RPM;
        estimate = c;
        let frequencies = problem.lowest_frequencies_hz(rpm_to_rad_s(c), k + 1)?;
        let Some(&fk) = frequencies.get(k) else {
            return Err(ModalError::EigenSolverFailed(format!("no mode {} at {c} rpm", k + 1)));
        };
        let gc = fk - line(c);
        if gc == 0.0 || converged {
            break;
        }
        if gc.signum() == gb.signum() {
            (b, gb) = (c, gc);
            if retained == -1 {
                ga /= 2.0; // a kept twice in a row: halve its weight (Illinois)
            }
            retained = -1;
        } else {
            (a, ga) = (c, gc);
            if retained == 1 {
                gb /= 2.0;
            }
            retained = 1;
        }
    }
    Ok(estimate)
}

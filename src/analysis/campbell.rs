//! Campbell diagram: modal frequencies against LPR speed, with branches tracked across speeds.
//!
//! At every grid speed the modes are computed (in parallel over speeds); each branch then follows the mode
//! whose shape is most alike (modal assurance criterion, `MAC = |a^H b|² / (|a|²|b|²)`) to its shape at
//! the previous speed. Forward and backward whirl of an axisymmetric rotor have MAC = 0 with each other,
//! so crossing FW/BW branches stay apart. At standstill the FW/BW pairs are degenerate; their labels come
//! from the next speed.
//!
//! ```
//! use rubsim::{analysis::campbell::*, config::{RotorConfig, RotorId}, model::Model};
//! let lpr = Model::single_rotor(&RotorConfig::default_rotor(), RotorId::Lpr).unwrap();
//! let diagram = campbell(&lpr, &CampbellSettings::new(0.0, 10_000.0, 11), &Default::default()).unwrap();
//! // The first forward branch of the LPR stiffens with speed (gyroscopic effect).
//! let forward = diagram.branches.iter().find(|b| b.label().ends_with("1 FW")).unwrap();
//! assert!(forward.points[10].frequency_hz > forward.points[0].frequency_hz);
//! ```

use super::critical::CROSSING_REACH;
use crate::config::RotorId;
use crate::model::Model;
use crate::rpm_to_rad_s;
pub use crate::solve::modal::mac;
use crate::solve::modal::{ModalError, ModalOptions, ModalProblem, ModalResult, Mode, ModeKind, Whirl};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Speed grid and extent of a Campbell diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellSettings {
    /// LPR speeds, rpm, ascending.
    pub speeds_rpm: Vec<f64>,
    /// Branches are tracked up to (a little above) this frequency, Hz.
    pub max_frequency_hz: f64,
    /// Worker threads for the speed grid (0: all cores).
    pub threads: usize,
}

impl CampbellSettings {
    /// `points` equally spaced LPR speeds from `min_rpm` to `max_rpm`, branches up to 400 Hz.
    pub fn new(min_rpm: f64, max_rpm: f64, points: usize) -> CampbellSettings {
        let points = points.max(2);
        let step = (max_rpm - min_rpm) / (points - 1) as f64;
        CampbellSettings {
            speeds_rpm: (0..points).map(|i| min_rpm + step * i as f64).collect(),
            max_frequency_hz: 400.0,
            threads: 0,
        }
    }
}

/// What one branch looks like at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    /// Logarithmic decrement δ = 2πζ/√(1 − ζ²).
    pub log_decrement: f64,
    pub kind: ModeKind,
    pub dominant_rotor: RotorId,
    /// Share of the modal kinetic energy in the LPR.
    pub lpr_energy_fraction: f64,
    /// Whirl relative to the LPR's spin and to the HPR's spin.
    pub whirl: [Whirl; 2],
}

impl BranchPoint {
    pub fn from_mode(mode: &Mode) -> BranchPoint {
        BranchPoint {
            frequency_hz: mode.frequency_hz,
            damping_ratio: mode.damping_ratio,
            log_decrement: mode.log_decrement,
            kind: mode.kind(),
            dominant_rotor: mode.dominant_rotor(),
            lpr_energy_fraction: mode.rotor_energy_fraction[0],
            whirl: mode.whirl,
        }
    }

    /// Whirl relative to the spin of the rotor that dominates the mode.
    pub fn whirl_of_dominant(&self) -> Whirl {
        self.whirl[self.dominant_rotor.index()]
    }
}

/// One tracked mode across the speed grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// One point per grid speed.
    pub points: Vec<BranchPoint>,
    /// 1-based order among the branches of the same rotor, kind and whirl (filled by [`campbell`]).
    pub order: usize,
}

impl Branch {
    /// The point that names the branch: the top speed, where whirl is definite.
    pub fn reference_point(&self) -> &BranchPoint {
        self.points.last().expect("a branch has points")
    }

    /// E.g. "LPR 1 FW", "HPR 2 BW", "LPR T1" (torsion).
    pub fn label(&self) -> String {
        let p = self.reference_point();
        match p.kind {
            ModeKind::Torsional => format!("{} T{}", p.dominant_rotor, self.order),
            ModeKind::Lateral => {
                format!("{} {} {}", p.dominant_rotor, self.order, p.whirl_of_dominant().short())
            }
        }
    }
}

/// Frequencies of a model over a speed range, tracked into branches.
#[derive(Debug, Clone)]
pub struct CampbellDiagram {
    pub speed_ratio: f64,
    pub options: ModalOptions,
    /// The rotors of the model (one alone, or both).
    pub rotors: Vec<RotorId>,
    pub speeds_rpm: Vec<f64>,
    /// Tracked branches, in order of frequency at the first speed.
    pub branches: Vec<Branch>,
    /// Every computed frequency at every speed, ascending (for excitation-line crossings).
    pub sorted_frequencies_hz: Vec<Vec<f64>>,
    pub max_frequency_hz: f64,
    /// Decay rates σ of the overdamped roots at every speed, 1/s, slowest first (empty undamped):
    /// they are no modes, so no branch and no crossing (see [`crate::solve::modal`]).
    pub overdamped_decay_rates_1_s: Vec<Vec<f64>>,
}

/// Computes the Campbell diagram of `model`.
pub fn campbell(
    model: &Model,
    settings: &CampbellSettings,
    options: &ModalOptions,
) -> Result<CampbellDiagram, ModalError> {
    campbell_with_progress(model, settings, options, &|_, _| {})
}

/// [`campbell`], calling `progress(done, total)` (from worker threads) after each grid speed.
pub fn campbell_with_progress(
    model: &Model,
    settings: &CampbellSettings,
    options: &ModalOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<CampbellDiagram, ModalError> {
    let problem = ModalProblem::new(model, options)?;
    // Crossings are sought up to CROSSING_REACH times the band.
    let reach_hz = CROSSING_REACH * settings.max_frequency_hz;
    let mut results =
        modes_over_speeds(&problem, &settings.speeds_rpm, reach_hz, settings.threads, progress)?;

    // Track every mode below the frequency limit at some speed, plus two for the ones that enter.
    let below_limit = results
        .iter()
        .map(|r| r.modes.iter().filter(|m| m.frequency_hz <= settings.max_frequency_hz).count())
        .max()
        .unwrap_or(0);
    // A speed whose modes left the reach before that many (a branch that rises fast) is asked for
    // them by number.
    let wanted = below_limit + TRACKED_ABOVE;
    for result in results.iter_mut().filter(|r| r.modes.len() < wanted) {
        let more = problem.lowest_modes(result.lpr_speed_rad_s, wanted, &|_, _| {})?;
        if more.modes.len() > result.modes.len() {
            *result = more;
        }
    }
    let available = results.iter().map(|r| r.modes.len()).min().unwrap_or(0);
    let tracked = (below_limit + TRACKED_ABOVE).min(available);

    let mut branches: Vec<Branch> = Vec::with_capacity(tracked);
    if let Some(first) = results.first() {
        for mode in &first.modes[..tracked] {
            branches.push(Branch { points: vec![BranchPoint::from_mode(mode)], order: 0 });
        }
    }
    let mut previous: Vec<&Mode> =
        results.first().map(|r| r.modes[..tracked].iter().collect()).unwrap_or_default();
    for result in results.iter().skip(1) {
        let candidates: Vec<&Mode> = result.modes[..tracked].iter().collect();
        let assignment = match_by_shape(&previous, &candidates);
        for (branch, &candidate) in branches.iter_mut().zip(&assignment) {
            branch.points.push(BranchPoint::from_mode(candidates[candidate]));
        }
        previous = assignment.iter().map(|&c| candidates[c]).collect();
    }
    number_branches(&mut branches);

    Ok(CampbellDiagram {
        speed_ratio: model.speed_ratio,
        options: options.clone(),
        rotors: model.rotors.iter().map(|r| r.id).collect(),
        speeds_rpm: settings.speeds_rpm.clone(),
        branches,
        sorted_frequencies_hz: results
            .iter()
            .map(|r| r.modes.iter().map(|m| m.frequency_hz).collect())
            .collect(),
        max_frequency_hz: settings.max_frequency_hz,
        overdamped_decay_rates_1_s: results.iter().map(ModalResult::overdamped_decay_rates_1_s).collect(),
    })
}

/// Modes computed above the frequencies a diagram needs: the branches that enter its band from
/// above.
pub const TRACKED_ABOVE: usize = 2;

/// Modal results at each LPR speed (rpm): the modes up to `reach_hz` and [`TRACKED_ABOVE`] more,
/// computed on `threads` threads (0: all cores); `progress(done, total)` after each speed.
pub fn modes_over_speeds(
    problem: &ModalProblem<'_>,
    speeds_rpm: &[f64],
    reach_hz: f64,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<ModalResult>, ModalError> {
    let threads =
        if threads == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { threads }
            .min(speeds_rpm.len().max(1));
    let mut slots: Vec<Option<Result<ModalResult, ModalError>>> = vec![None; speeds_rpm.len()];
    let done = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        let chunk = speeds_rpm.len().div_ceil(threads).max(1);
        for (speeds, out) in speeds_rpm.chunks(chunk).zip(slots.chunks_mut(chunk)) {
            let done = &done;
            scope.spawn(move || {
                for (speed, slot) in speeds.iter().zip(out.iter_mut()) {
                    *slot = Some(problem.modes_below(rpm_to_rad_s(*speed), reach_hz, TRACKED_ABOVE));
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, speeds_rpm.len());
                }
            });
        }
    });
    slots.into_iter().map(|slot| slot.expect("every speed computed")).collect()
}

/// For each previous mode, the index of the candidate it continues into: greedy on descending MAC, ties
/// broken by closeness in frequency.
fn match_by_shape(previous: &[&Mode], candidates: &[&Mode]) -> Vec<usize> {
    let mut pairs: Vec<(f64, f64, usize, usize)> = Vec::with_capacity(previous.len() * candidates.len());
    for (p, prev) in previous.iter().enumerate() {
        for (c, cand) in candidates.iter().enumerate() {
            let closeness = -(prev.frequency_hz - cand.frequency_hz).abs();
            pairs.push((mac(&prev.shape, &cand.shape), closeness, p, c));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0).then(b.1.total_cmp(&a.1)));
    let mut assignment = vec![usize::MAX; previous.len()];
    let mut taken = vec![false; candidates.len()];
    for (_, _, p, c) in pairs {
        if assignment[p] == usize::MAX && !taken[c] {
            assignment[p] = c;
            taken[c] = true;
        }
    }
    assignment
}

/// Numbers the branches 1, 2, … within each (dominant rotor, kind, whirl) group, by frequency at the
/// reference (top) speed.
fn number_branches(branches: &mut [Branch]) {
    let key = |b: &Branch| {
        let p = b.reference_point();
        (
            p.dominant_rotor,
            p.kind,
            if p.kind == ModeKind::Lateral { p.whirl_of_dominant() } else { Whirl::None },
        )
    };
    let mut by_frequency: Vec<usize> = (0..branches.len()).collect();
    by_frequency.sort_by(|&a, &b| {
        branches[a].reference_point().frequency_hz.total_cmp(&branches[b].reference_point().frequency_hz)
    });
    let mut counts: Vec<((RotorId, ModeKind, Whirl), usize)> = Vec::new();
    for index in by_frequency {
        let k = key(&branches[index]);
        let order = match counts.iter_mut().find(|(key, _)| *key == k) {
            Some((_, count)) => {
                *count += 1;
                *count
            }
            None => {
                counts.push((k, 1));
                1
            }
        };
        branches[index].order = order;
    }
}

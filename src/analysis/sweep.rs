//! Speed sweeps: at each LPR speed of a grid, integrate past the transient, then record a steady
//! window — the bifurcation diagram (Poincaré samples once per LPR revolution), the rub type from the
//! relative radial displacement at the rub section, the spectrum for the waterfall and the motion
//! class.
//!
//! Each speed starts either from rest, or from the previous speed's final state (continuation, up and
//! down, which is how coexisting attractors and jumps show). Speeds started from rest are independent
//! and run in parallel; an up and a down continuation run side by side.

use super::motion::{MotionClass, classify};
use super::response::{SpeedProfile, node_state, revolution_crossing, run};
use super::spectrum::{Spectrum, amplitude_spectrum};
use crate::model::{Dof, Model};
use crate::rpm_to_rad_s;
use crate::solve::newmark::{Newmark, NewmarkSettings, State, StepError};
use std::f64::consts::TAU;
use std::fmt;

/// How each speed of a sweep starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepStart {
    /// From rest: speeds are independent (and run in parallel).
    Rest,
    /// From the previous speed's final state: up the grid, then back down from the run-up's end.
    Continuation,
}

/// Direction of a continuation (a sweep from rest is reported as `Up`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Direction {
    Up,
    Down,
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Direction::Up => "up",
            Direction::Down => "down",
        })
    }
}

/// The rub type of a steady window (docs/physics.md section 9, the paper's Fig. 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum RubType {
    /// r_max < ΔR.
    None,
    /// r_min < ΔR < r_max.
    Intermittent,
    /// r_min > ΔR: full annular rub.
    Continuous,
}

impl RubType {
    pub fn from_range(r_min_m: f64, r_max_m: f64, clearance_m: f64) -> RubType {
        if r_max_m < clearance_m {
            RubType::None
        } else if r_min_m > clearance_m {
            RubType::Continuous
        } else {
            RubType::Intermittent
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            RubType::None => "no rub",
            RubType::Intermittent => "intermittent",
            RubType::Continuous => "continuous",
        }
    }

    /// Integer code as the FMU reports it: 0 none, 1 intermittent, 2 continuous.
    pub fn code(self) -> i32 {
        match self {
            RubType::None => 0,
            RubType::Intermittent => 1,
            RubType::Continuous => 2,
        }
    }
}

/// Sweep settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSettings {
    /// LPR speeds, rpm, ascending.
    pub speeds_rpm: Vec<f64>,
    pub start: SweepStart,
    /// Time step as a fraction of an LPR revolution: Δt = (2π/Ω_L)/N, so Poincaré strobing is exact.
    pub steps_per_revolution: usize,
    /// Revolutions integrated and discarded at each speed.
    pub transient_revolutions: usize,
    /// Revolutions recorded at each speed.
    pub record_revolutions: usize,
    /// Samples per revolution kept for the spectrum (a divisor of `steps_per_revolution`).
    pub spectrum_samples_per_revolution: usize,
    /// Label of the disk whose motion makes the bifurcation diagram and the waterfall (its lateral
    /// displacement and its twist, the LPR torsion angle for an LPR disk).
    /// `None`: the LPR's rear-most disk ([`Model::rear_lpr_disk`]; D4 on the default rotor).
    pub observed_disk: Option<String>,
    pub max_period: usize,
    /// Periodicity tolerance of the motion classification, a fraction of the orbit size (see
    /// [`classify`]): 5e-3 so that the last 0.1 % of a decaying transient does not read as quasi-periodic.
    pub periodicity_tolerance: f64,
    /// Worker threads (0: all cores).
    pub threads: usize,
}

impl SweepSettings {
    /// `points` speeds from `min_rpm` to `max_rpm`, 512 steps a revolution, 150 + 100 revolutions,
    /// observing the LPR's rear-most disk.
    pub fn new(min_rpm: f64, max_rpm: f64, points: usize, start: SweepStart) -> SweepSettings {
        let points = points.max(1);
        let step = if points > 1 { (max_rpm - min_rpm) / (points - 1) as f64 } else { 0.0 };
        SweepSettings {
            speeds_rpm: (0..points).map(|i| min_rpm + step * i as f64).collect(),
            start,
            steps_per_revolution: 512,
            transient_revolutions: 150,
            record_revolutions: 100,
            spectrum_samples_per_revolution: 32,
            observed_disk: None,
            max_period: 24,
            periodicity_tolerance: 5e-3,
            threads: 0,
        }
    }
}

/// One rub section over the steady window at one speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RubSectionPoint {
    /// Relative radial displacement at the rub section over the window, m.
    pub r_min_m: f64,
    pub r_max_m: f64,
    pub rub: RubType,
    /// Share of the window's steps in contact.
    pub contact_fraction: f64,
    pub max_normal_force_n: f64,
    /// Motion class of the relative lateral displacement at the rub section (inner node minus
    /// outer), which carries both rotors of a rotor–rotor section: period-5 without rub at
    /// |λ| = 6/5, where an LPR disk is period-1 because the rotors only couple through the contact.
    pub motion: MotionClass,
}

/// The steady window at one speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepPoint {
    pub lpr_speed_rpm: f64,
    pub direction: Direction,
    /// Poincaré samples of the observed disk: [x, y, θz, ẋ, ẏ, θ̇z].
    pub poincare: Vec<[f64; 6]>,
    pub motion: MotionClass,
    /// Each rub section of the model, in its order.
    pub sections: Vec<RubSectionPoint>,
    /// Spectrum of the observed disk's x.
    pub spectrum: Spectrum,
    /// Newton iterations per step over the whole point.
    pub mean_iterations: f64,
}

/// A rub section of a sweep: its name and clearance, m.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepSection {
    pub name: String,
    pub clearance_m: f64,
}

/// A whole sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepResult {
    /// The rub sections, in the order of each point's `sections`.
    pub sections: Vec<SweepSection>,
    pub observed_disk: String,
    /// Ω_H / Ω_L, `None` for a single rotor (the orders of the HPR's lines in a spectrum).
    pub speed_ratio: Option<f64>,
    /// Ascending in speed within each direction; up first.
    pub points: Vec<SweepPoint>,
}

/// Why a sweep could not run.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepError {
    Setup(String),
    Step { lpr_speed_rpm: f64, error: StepError },
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Setup(reason) => write!(f, "sweep: {reason}"),
            SweepError::Step { lpr_speed_rpm, error } => write!(f, "sweep at {lpr_speed_rpm} rpm: {error}"),
        }
    }
}

impl std::error::Error for SweepError {}

/// Runs a sweep. `progress(done, total)` is called (from worker threads) after each speed.
pub fn sweep(
    model: &Model,
    integrator: NewmarkSettings,
    settings: &SweepSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepResult, SweepError> {
    let disk = match &settings.observed_disk {
        Some(name) => model
            .disks
            .iter()
            .find(|d| d.name == *name)
            .ok_or_else(|| SweepError::Setup(format!("no disk named \"{name}\"")))?,
        None => model
            .rear_lpr_disk()
            .ok_or_else(|| SweepError::Setup("the LPR has no disk to observe: name one".into()))?,
    };
    if settings.speeds_rpm.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(SweepError::Setup("sweep speeds must be positive".into()));
    }
    if settings.steps_per_revolution == 0
        || settings.record_revolutions == 0
        || settings.spectrum_samples_per_revolution == 0
        || !settings.steps_per_revolution.is_multiple_of(settings.spectrum_samples_per_revolution)
    {
        return Err(SweepError::Setup(
            "steps per revolution, recorded revolutions and spectrum samples must be positive, the \
             spectrum samples a divisor of the steps"
                .into(),
        ));
    }
    let observer = Observer {
        disk_node: disk.node,
        sections: model
            .rubs
            .iter()
            .map(|rub| ObservedSection {
                nodes: (rub.inner_node, rub.outer_node),
                clearance_m: rub.law.contact.clearance_m(),
            })
            .collect(),
    };

    let total = match settings.start {
        SweepStart::Rest => settings.speeds_rpm.len(),
        SweepStart::Continuation => 2 * settings.speeds_rpm.len(),
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = || progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, total);

    let points: Vec<SweepPoint> = match settings.start {
        SweepStart::Rest => {
            let threads = worker_count(settings.threads, settings.speeds_rpm.len());
            let chunk = settings.speeds_rpm.len().div_ceil(threads);
            let results: Vec<Result<Vec<SweepPoint>, SweepError>> = std::thread::scope(|scope| {
                let handles: Vec<_> = settings
                    .speeds_rpm
                    .chunks(chunk)
                    .map(|speeds| {
                        let tick = &tick;
                        let observer = &observer;
                        scope.spawn(move || {
                            let mut newmark = Newmark::new(model, integrator)
                                .map_err(|e| SweepError::Setup(e.to_string()))?;
                            speeds
                                .iter()
                                .map(|&rpm| {
                                    let point = observer.point(
                                        model,
                                        &mut newmark,
                                        None,
                                        rpm,
                                        Direction::Up,
                                        settings,
                                    );
                                    tick();
                                    point.map(|(p, _)| p)
                                })
                                .collect()
                        })
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().expect("sweep worker panicked")).collect()
            });
            let mut all = Vec::new();
            for r in results {
                all.extend(r?);
            }
            all
        }
        SweepStart::Continuation => {
            // One run, as on a test rig: up the grid, then back down from where the run-up ended, so
            // the down branch shows the hysteresis of the rub (a rub that started on the way up can
            // persist below its onset speed). Sequential by nature; a parameter study runs its cases
            // in parallel instead.
            let mut newmark =
                Newmark::new(model, integrator).map_err(|e| SweepError::Setup(e.to_string()))?;
            let mut state: Option<State> = None;
            let mut down = Vec::with_capacity(settings.speeds_rpm.len());
            let mut all = Vec::with_capacity(2 * settings.speeds_rpm.len());
            let legs = [
                (Direction::Up, settings.speeds_rpm.clone()),
                (Direction::Down, settings.speeds_rpm.iter().rev().copied().collect()),
            ];
            for (direction, speeds) in legs {
                for rpm in speeds {
                    let (point, last) =
                        observer.point(model, &mut newmark, state.take(), rpm, direction, settings)?;
                    tick();
                    match direction {
                        Direction::Up => all.push(point),
                        Direction::Down => down.push(point),
                    }
                    state = Some(last);
                }
            }
            down.reverse();
            all.extend(down);
            all
        }
    };
    Ok(SweepResult {
        sections: model
            .rubs
            .iter()
            .map(|rub| SweepSection { name: rub.name.clone(), clearance_m: rub.law.contact.clearance_m() })
            .collect(),
        observed_disk: disk.name.clone(),
        speed_ratio: model
            .rotors
            .iter()
            .any(|r| r.id == crate::config::RotorId::Hpr)
            .then_some(model.speed_ratio),
        points,
    })
}

fn worker_count(requested: usize, jobs: usize) -> usize {
    let available = std::thread::available_parallelism().map_or(1, |n| n.get());
    (if requested == 0 { available } else { requested }).clamp(1, jobs.max(1))
}

struct ObservedSection {
    /// Inner and outer node (`None`: the rigid casing).
    nodes: (usize, Option<usize>),
    clearance_m: f64,
}

/// What one rub section gathers over a window.
struct SectionWindow {
    r_min_m: f64,
    r_max_m: f64,
    contact_steps: usize,
    max_force_n: f64,
    poincare: Vec<Vec<f64>>,
}

struct Observer {
    disk_node: usize,
    sections: Vec<ObservedSection>,
}

impl Observer {
    /// One speed: from `state` (or rest), transient, then the recorded window. Returns the point and
    /// the final state.
    #[allow(clippy::too_many_arguments)]
    fn point(
        &self,
        model: &Model,
        newmark: &mut Newmark,
        state: Option<State>,
        rpm: f64,
        direction: Direction,
        settings: &SweepSettings,
    ) -> Result<(SweepPoint, State), SweepError> {
        let fail = |error| SweepError::Step { lpr_speed_rpm: rpm, error };
        let lpr = rpm_to_rad_s(rpm);
        let speeds = [lpr, model.speed_ratio * lpr];
        let profile = SpeedProfile::constant(speeds);
        let mut state = match state {
            None => newmark.state_at_rest(0.0, speeds).map_err(fail)?,
            Some(mut previous) => {
                // Continuation: the new speed applies at once; the acceleration is made consistent.
                previous.rotors.speed_rad_s = speeds;
                previous.rotors.acceleration_rad_s2 = [0.0; 2];
                newmark.initialize(&mut previous).map_err(fail)?;
                previous
            }
        };
        let revolution = TAU / lpr;
        let dt = revolution / settings.steps_per_revolution as f64;
        let start = state.time_s;
        let transient_end = start + settings.transient_revolutions as f64 * revolution;
        let mut iterations = 0usize;
        let mut steps = 0usize;
        let stats = run(newmark, &mut state, &profile, dt, transient_end, |_, _, _| {}).map_err(fail)?;
        iterations += stats.newton_iterations;
        steps += stats.steps;

        let mut window_steps = 0usize;
        let mut windows: Vec<SectionWindow> = (0..self.sections.len())
            .map(|_| SectionWindow {
                r_min_m: f64::INFINITY,
                r_max_m: 0.0,
                contact_steps: 0,
                max_force_n: 0.0,
                poincare: Vec::new(),
            })
            .collect();
        let mut poincare = Vec::new();
        let decimation = settings.steps_per_revolution / settings.spectrum_samples_per_revolution;
        let mut spectrum_samples = Vec::new();
        let x_dof = model.free_dof(self.disk_node, Dof::X);
        let end = transient_end + settings.record_revolutions as f64 * revolution;
        let stats = run(newmark, &mut state, &profile, dt, end, |newmark, before, after| {
            window_steps += 1;
            let rubs = &newmark.forces().rubs;
            assert_eq!(rubs.len(), windows.len(), "one response per rub section");
            for (window, rub) in windows.iter_mut().zip(rubs) {
                window.r_min_m = window.r_min_m.min(rub.radial_displacement_m);
                window.r_max_m = window.r_max_m.max(rub.radial_displacement_m);
                window.contact_steps += usize::from(rub.in_contact);
                window.max_force_n = window.max_force_n.max(rub.normal_force_n);
            }
            if let Some(f) = revolution_crossing(before, after) {
                let coordinates = newmark.coordinates();
                poincare.push(node_state(model, coordinates, self.disk_node, before, after, f));
                for (window, section) in windows.iter_mut().zip(&self.sections) {
                    let at = |node| node_state(model, coordinates, node, before, after, f);
                    let inner = at(section.nodes.0);
                    let outer = section.nodes.1.map_or([0.0; 6], at);
                    window.poincare.push(vec![inner[0] - outer[0], inner[1] - outer[1]]);
                }
            }
            if window_steps.is_multiple_of(decimation) {
                spectrum_samples.push(x_dof.map_or(0.0, |i| newmark.coordinates().value(&after.q, i)));
            }
        })
        .map_err(fail)?;
        iterations += stats.newton_iterations;
        steps += stats.steps;

        // Classify on the observed disk's lateral displacement, as the paper reads its Poincaré maps.
        let coordinates: Vec<Vec<f64>> = poincare.iter().map(|p| vec![p[0], p[1]]).collect();
        let motion = classify(&coordinates, settings.max_period, settings.periodicity_tolerance);
        let sections = windows
            .into_iter()
            .zip(&self.sections)
            .map(|(window, section)| RubSectionPoint {
                r_min_m: window.r_min_m,
                r_max_m: window.r_max_m,
                rub: RubType::from_range(window.r_min_m, window.r_max_m, section.clearance_m),
                contact_fraction: window.contact_steps as f64 / window_steps.max(1) as f64,
                max_normal_force_n: window.max_force_n,
                motion: classify(&window.poincare, settings.max_period, settings.periodicity_tolerance),
            })
            .collect();
        let sample_rate = settings.spectrum_samples_per_revolution as f64 / revolution;
        let point = SweepPoint {
            lpr_speed_rpm: rpm,
            direction,
            poincare,
            motion,
            sections,
            spectrum: amplitude_spectrum(&spectrum_samples, sample_rate),
            mean_iterations: iterations as f64 / steps.max(1) as f64,
        };
        Ok((point, state))
    }
}

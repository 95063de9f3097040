//! The steady unbalance response over a speed range (docs/physics.md section 6.6): each rotor's
//! unbalances at its own speed, the orbit of every probe and the force of every support, the peaks
//! with their amplification factors and separation margins.
//!
//! The speed axis is the LPR's; the HPR turns at the speed ratio times it. Each rotor with an
//! unbalance gives one response line (1×LPR, 1×HPR) from [`HarmonicSystem::solve`]; the motion is
//! their sum, at two frequencies, which [`combined_peak`] bounds from above and reaches over time.
//!
//! ```
//! use rubsim::analysis::unbalance::{UnbalanceSettings, default_probes, unbalance_response};
//! use rubsim::solve::harmonic::HarmonicSystem;
//! use rubsim::{config::RotorConfig, model::Model};
//! let model = Model::new(&RotorConfig::default_rotor()).unwrap();
//! let system = HarmonicSystem::new(&model, None).unwrap();
//! let settings = UnbalanceSettings::grid(2000.0, 5000.0, 31);
//! let probes = default_probes(&model);
//! let response = unbalance_response(&system, &settings, &probes, &|_, _| {}).unwrap();
//! // The LPR's unbalance excites its first critical speed, 3374 rpm on the default rotor.
//! let d1 = probes.iter().position(|p| p.label == "D1").unwrap();
//! let peak = response.lines[0].peaks[d1][0].peak;
//! assert!((peak.speed_rpm - 3374.0).abs() < 20.0);
//! ```

use super::api684::{self, OperatingRange, Peak, SeparationMargin};
use super::harmonic_orbit::{HarmonicOrbit, combined_peak};
use crate::config::RotorId;
use crate::model::Model;
use crate::rpm_to_rad_s;
use crate::solve::harmonic::{HarmonicError, HarmonicSystem, unbalance_force};
use faer::c64;

/// Where a probe reads the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbeSite {
    /// A node's x and y.
    Node(usize),
    /// A rub section's relative motion: its inner node's less its outer node's (the casing's 0).
    RubSection(usize),
}

/// A response output: a label and its site.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub label: String,
    pub site: ProbeSite,
}

impl Probe {
    /// Whether the probe is at a disk or a rub section: what summaries and pictures show (the supports'
    /// nodes are in the tables).
    pub fn is_shown(&self, model: &Model) -> bool {
        match self.site {
            ProbeSite::RubSection(_) => true,
            ProbeSite::Node(node) => model.disks.iter().any(|d| d.node == node),
        }
    }
}

/// A force output: a support or a squeeze-film damper between its two nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceSite {
    pub label: String,
    kind: ForceKind,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ForceKind {
    Support(usize),
    Damper(usize),
}

/// The default probes: every disk, every rub section's relative motion, every support's shaft node
/// (labelled by the support's name), then `extra` nodes.
pub fn default_probes(model: &Model) -> Vec<Probe> {
    let mut probes: Vec<Probe> =
        model.disks.iter().map(|d| Probe { label: d.name.clone(), site: ProbeSite::Node(d.node) }).collect();
    probes.extend(
        model
            .rubs
            .iter()
            .enumerate()
            .map(|(k, r)| Probe { label: r.name.clone(), site: ProbeSite::RubSection(k) }),
    );
    for support in &model.supports {
        let node = support.nodes.0;
        if !probes.iter().any(|p| p.site == ProbeSite::Node(node)) {
            probes.push(Probe {
                label: format!("{}_{}", support.name, model.nodes[node].label()),
                site: ProbeSite::Node(node),
            });
        }
    }
    probes
}

/// The supports' and dampers' force sites.
pub fn force_sites(model: &Model) -> Vec<ForceSite> {
    let supports = model
        .supports
        .iter()
        .enumerate()
        .map(|(k, s)| ForceSite { label: s.name.clone(), kind: ForceKind::Support(k) });
    let dampers = model
        .dampers
        .iter()
        .enumerate()
        .map(|(k, d)| ForceSite { label: d.name.clone(), kind: ForceKind::Damper(k) });
    supports.chain(dampers).collect()
}

/// The speeds of an unbalance response and the operating range its margins are measured from.
#[derive(Debug, Clone, PartialEq)]
pub struct UnbalanceSettings {
    /// LPR speeds, rpm, increasing, at least 0. The response adds speeds across each resonance
    /// finer than them.
    pub speeds_rpm: Vec<f64>,
    pub operating_range: Option<OperatingRange>,
}

impl UnbalanceSettings {
    pub fn new(speeds_rpm: Vec<f64>) -> UnbalanceSettings {
        UnbalanceSettings { speeds_rpm, operating_range: None }
    }

    /// `points` speeds evenly from `min_rpm` to `max_rpm`.
    pub fn grid(min_rpm: f64, max_rpm: f64, points: usize) -> UnbalanceSettings {
        let step = if points > 1 { (max_rpm - min_rpm) / (points - 1) as f64 } else { 0.0 };
        UnbalanceSettings::new((0..points).map(|k| min_rpm + step * k as f64).collect())
    }
}

/// One rotor's unbalances' response: an orbit per probe and a force per site, at every speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseLine {
    /// The exciting rotor: the response is at its speed.
    pub rotor: RotorId,
    /// orbits[probe][speed], m.
    pub orbits: Vec<Vec<HarmonicOrbit>>,
    /// forces[site][speed]: the force on the support's first node, N.
    pub forces: Vec<Vec<HarmonicOrbit>>,
    /// The peaks of each probe's semi-major axis, refined: peaks[probe].
    pub peaks: Vec<Vec<RatedPeak>>,
}

/// A peak with its separation margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatedPeak {
    pub peak: Peak,
    pub margin: Option<SeparationMargin>,
}

/// The unbalance response of one model (the rub sections open, or as springs).
#[derive(Debug, Clone, PartialEq)]
pub struct UnbalanceResponse {
    pub speeds_rpm: Vec<f64>,
    pub speed_ratio: f64,
    pub probes: Vec<Probe>,
    pub force_sites: Vec<ForceSite>,
    /// One per rotor with an unbalance, LPR first.
    pub lines: Vec<ResponseLine>,
    pub operating_range: Option<OperatingRange>,
}

/// Peaks within this fraction of speed of each other (from the lowest) are one resonance.
pub const RESONANCE_SPEED_FRACTION: f64 = 0.01;

/// One resonance of a line: the peak of the probe that moves most there, and the other probes that
/// peak with it.
#[derive(Debug, Clone, PartialEq)]
pub struct Resonance {
    pub probe: usize,
    pub peak: RatedPeak,
    pub also: Vec<usize>,
}

impl UnbalanceResponse {
    /// The largest displacement of `probe` at speed index `k` with every line together
    /// ([`combined_peak`]: exact for rotors at the same |speed|, an upper bound for a rational speed
    /// ratio), m.
    pub fn combined_peak_m(&self, probe: usize, k: usize) -> f64 {
        let orbits: Vec<HarmonicOrbit> = self.lines.iter().map(|l| l.orbits[probe][k]).collect();
        combined_peak(&orbits)
    }

    /// Whether `probe` is a disk or a rub section: the probes a summary and a picture show.
    pub fn is_shown(&self, model: &Model, probe: usize) -> bool {
        self.probes[probe].is_shown(model)
    }

    /// The resonances of `line` over the shown probes, by speed: the peaks grouped within
    /// [`RESONANCE_SPEED_FRACTION`] of the group's lowest speed.
    pub fn resonances(&self, model: &Model, line: &ResponseLine) -> Vec<Resonance> {
        let mut found: Vec<(usize, RatedPeak)> = (0..self.probes.len())
            .filter(|&p| self.is_shown(model, p))
            .flat_map(|p| line.peaks[p].iter().map(move |rated| (p, *rated)))
            .collect();
        found.sort_by(|a, b| a.1.peak.speed_rpm.total_cmp(&b.1.peak.speed_rpm));
        let mut groups: Vec<Vec<(usize, RatedPeak)>> = Vec::new();
        for entry in found {
            match groups.last_mut() {
                Some(group)
                    if entry.1.peak.speed_rpm
                        <= (1.0 + RESONANCE_SPEED_FRACTION) * group[0].1.peak.speed_rpm =>
                {
                    group.push(entry)
                }
                _ => groups.push(vec![entry]),
            }
        }
        groups
            .into_iter()
            .map(|group| {
                let &(probe, peak) = group
                    .iter()
                    .max_by(|a, b| a.1.peak.amplitude.total_cmp(&b.1.peak.amplitude))
                    .expect("a peak");
                let also = group.iter().map(|(q, _)| *q).filter(|&q| q != probe).collect();
                Resonance { probe, peak, also }
            })
            .collect()
    }
}

/// Computes the response of `system` at every speed of `settings` for `probes`; `progress(done,
/// total)` after each speed.
pub fn unbalance_response(
    system: &HarmonicSystem<'_>,
    settings: &UnbalanceSettings,
    probes: &[Probe],
    progress: &dyn Fn(usize, usize),
) -> Result<UnbalanceResponse, HarmonicError> {
    let model = system.model();
    let sites = force_sites(model);
    let rotors: Vec<RotorId> = model
        .rotors
        .iter()
        .map(|r| r.id)
        .filter(|&id| model.disks.iter().any(|d| d.rotor == id && d.unbalance_kg_m != 0.0))
        .collect();
    let grid = &settings.speeds_rpm;
    let range = settings.operating_range;
    let mut lines = lines_over(system, &rotors, grid, probes, &sites, &|k| progress(k, grid.len()))?;
    for line in &mut lines {
        line.peaks = rated_peaks(system, line, grid, range, probes)?;
    }
    // The grid made fine enough across each resonance to draw it smooth (Bode and polar).
    let added = added_speeds(grid, &lines);
    let mut speeds_rpm = grid.clone();
    if !added.is_empty() {
        let total = grid.len() + added.len();
        let finer =
            lines_over(system, &rotors, &added, probes, &sites, &|k| progress(grid.len() + k, total))?;
        // Grid and added speeds in increasing order; the peaks, refined on the response itself, stay.
        let mut order: Vec<(f64, bool, usize)> =
            grid.iter().enumerate().map(|(k, &s)| (s, false, k)).collect();
        order.extend(added.iter().enumerate().map(|(k, &s)| (s, true, k)));
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let merge = |coarse: &[HarmonicOrbit], fine: &[HarmonicOrbit]| -> Vec<HarmonicOrbit> {
            order.iter().map(|&(_, is_added, k)| if is_added { fine[k] } else { coarse[k] }).collect()
        };
        for (line, finer) in lines.iter_mut().zip(&finer) {
            assert_eq!((line.orbits.len(), line.forces.len()), (finer.orbits.len(), finer.forces.len()));
            for (coarse, fine) in line.orbits.iter_mut().zip(&finer.orbits) {
                *coarse = merge(coarse, fine);
            }
            for (coarse, fine) in line.forces.iter_mut().zip(&finer.forces) {
                *coarse = merge(coarse, fine);
            }
        }
        speeds_rpm = order.iter().map(|&(s, _, _)| s).collect();
    }
    Ok(UnbalanceResponse {
        speeds_rpm,
        speed_ratio: model.speed_ratio,
        probes: probes.to_vec(),
        force_sites: sites,
        lines,
        operating_range: settings.operating_range,
    })
}

/// Speeds per half-power bandwidth, and bandwidths on each side of a peak, that [`added_speeds`]
/// adds.
const SPEEDS_PER_BANDWIDTH: usize = 20;
const BANDWIDTHS_AROUND_A_PEAK: usize = 2;

/// The speeds to add to `grid` across every peak whose half-power bandwidth B is known and finer
/// than the grid: every B/20 within 2 B of it, inside the grid's range, increasing, none on a grid
/// speed.
fn added_speeds(grid: &[f64], lines: &[ResponseLine]) -> Vec<f64> {
    let (Some(&low), Some(&high)) = (grid.first(), grid.last()) else {
        return Vec::new();
    };
    let spacing = (high - low) / (grid.len().max(2) - 1) as f64;
    let mut added = Vec::new();
    let mut finest = f64::INFINITY;
    for rated in lines.iter().flat_map(|l| l.peaks.iter().flatten()) {
        let (Some(n1), Some(n2)) = rated.peak.half_power_rpm else { continue };
        let step = (n2 - n1) / SPEEDS_PER_BANDWIDTH as f64;
        if step >= spacing {
            continue;
        }
        finest = finest.min(step);
        let reach = (SPEEDS_PER_BANDWIDTH * BANDWIDTHS_AROUND_A_PEAK) as isize;
        added.extend(
            (-reach..=reach).map(|j| rated.peak.speed_rpm + step * j as f64).filter(|&s| s > low && s < high),
        );
    }
    // The probes of one resonance peak a little apart: their added speeds are thinned to half the
    // finest step; a speed on the grid is the grid's.
    added.sort_by(f64::total_cmp);
    let on_grid = |s: f64| grid.iter().any(|&g| (g - s).abs() <= 1e-9 * spacing.max(1.0));
    let mut thinned: Vec<f64> = Vec::with_capacity(added.len());
    let mut last = f64::NEG_INFINITY;
    for speed in added {
        if speed - last >= 0.5 * finest {
            last = speed;
            if !on_grid(speed) {
                thinned.push(speed);
            }
        }
    }
    thinned
}

/// The response lines of `rotors` at `speeds_rpm` (peaks not yet found); `progress(done)` after
/// each speed.
fn lines_over(
    system: &HarmonicSystem<'_>,
    rotors: &[RotorId],
    speeds_rpm: &[f64],
    probes: &[Probe],
    sites: &[ForceSite],
    progress: &dyn Fn(usize),
) -> Result<Vec<ResponseLine>, HarmonicError> {
    let total = speeds_rpm.len();
    let mut lines: Vec<ResponseLine> = rotors
        .iter()
        .map(|&rotor| ResponseLine {
            rotor,
            orbits: vec![Vec::with_capacity(total); probes.len()],
            forces: vec![Vec::with_capacity(total); sites.len()],
            peaks: Vec::new(),
        })
        .collect();
    for (k, &rpm) in speeds_rpm.iter().enumerate() {
        for line in &mut lines {
            let (orbits, forces) = line_at(system, line.rotor, rpm, probes, sites)?;
            for (series, orbit) in line.orbits.iter_mut().zip(orbits) {
                series.push(orbit);
            }
            for (series, force) in line.forces.iter_mut().zip(forces) {
                series.push(force);
            }
        }
        progress(k + 1);
    }
    Ok(lines)
}

/// The peaks of each probe's semi-major axis on `line` over `speeds_rpm`, refined on the response
/// itself, with their margins from `range`.
fn rated_peaks(
    system: &HarmonicSystem<'_>,
    line: &ResponseLine,
    speeds_rpm: &[f64],
    range: Option<OperatingRange>,
    probes: &[Probe],
) -> Result<Vec<Vec<RatedPeak>>, HarmonicError> {
    let mut rated = Vec::with_capacity(probes.len());
    for (p, probe) in probes.iter().enumerate() {
        let values: Vec<f64> = line.orbits[p].iter().map(HarmonicOrbit::semi_major).collect();
        let one = std::slice::from_ref(probe);
        let mut curve = |rpm: f64| -> Result<f64, HarmonicError> {
            let (orbits, _) = line_at(system, line.rotor, rpm, one, &[])?;
            Ok(orbits[0].semi_major())
        };
        let found = api684::peaks(speeds_rpm, &values, &mut curve)?;
        rated.push(
            found
                .into_iter()
                .map(|peak| RatedPeak {
                    peak,
                    margin: range.map(|range| range.margin(peak.speed_rpm, peak.amplification_factor())),
                })
                .collect(),
        );
    }
    Ok(rated)
}

/// The orbits at `probes` and the forces at `sites` of `rotor`'s unbalance response at LPR speed
/// `lpr_rpm`.
fn line_at(
    system: &HarmonicSystem<'_>,
    rotor: RotorId,
    lpr_rpm: f64,
    probes: &[Probe],
    sites: &[ForceSite],
) -> Result<(Vec<HarmonicOrbit>, Vec<HarmonicOrbit>), HarmonicError> {
    let model = system.model();
    let lpr = rpm_to_rad_s(lpr_rpm);
    let speeds = [lpr, model.speed_ratio * lpr];
    let omega = speeds[rotor.index()];
    let zero = HarmonicOrbit { x: c64::ZERO, y: c64::ZERO, omega_rad_s: omega };
    if omega == 0.0 {
        // No unbalance force at rest.
        return Ok((vec![zero; probes.len()], vec![zero; sites.len()]));
    }
    let response = system.solve(speeds, omega, &unbalance_force(model, rotor, omega))?;
    let relative = |a: usize, b: Option<usize>| model.relative_xy(&response, a, b);
    let orbit = |[x, y]: [c64; 2]| HarmonicOrbit { x, y, omega_rad_s: omega };
    let orbits = probes
        .iter()
        .map(|probe| match probe.site {
            ProbeSite::Node(node) => orbit(relative(node, None)),
            ProbeSite::RubSection(k) => {
                let rub = &model.rubs[k];
                orbit(relative(rub.inner_node, rub.outer_node))
            }
        })
        .collect();
    let forces = sites
        .iter()
        .map(|site| {
            let (nodes, bearing) = match site.kind {
                ForceKind::Support(k) => (model.supports[k].nodes, model.supports[k].bearing_at(speeds)),
                ForceKind::Damper(k) => (model.dampers[k].nodes, model.dampers[k].modal_coefficients(speeds)),
            };
            // f = −(K + iω C) d on the first node.
            let d = relative(nodes.0, nodes.1);
            let (k, c) = (bearing.stiffness_n_m, bearing.damping_n_s_m);
            let component = |row: usize| -> c64 {
                -(0..2).map(|col| c64::new(k[(row, col)], omega * c[(row, col)]) * d[col]).sum::<c64>()
            };
            orbit([component(0), component(1)])
        })
        .collect();
    Ok((orbits, forces))
}

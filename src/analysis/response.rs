//! Time response: drive the Newmark integrator through a speed profile and record what an engineer
//! looks at — the watched nodes' x, y, θz, the rub's forces and state, the rotor angles and speeds —
//! and the Poincaré section (the state once per LPR revolution).

use crate::config::RotorId;
use crate::model::{Dof, Model};
use crate::rad_s_to_rpm;
use crate::solve::newmark::{Newmark, State, StepError};
use crate::solve::reduction::Coordinates;
use std::f64::consts::TAU;

/// Rotor speeds against time: piecewise linear through the points, held before the first and after
/// the last. Speeds are signed rad/s, LPR then HPR.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    points: Vec<(f64, [f64; 2])>,
}

impl SpeedProfile {
    pub fn constant(speeds_rad_s: [f64; 2]) -> SpeedProfile {
        SpeedProfile { points: vec![(0.0, speeds_rad_s)] }
    }

    /// Points (time s, [LPR, HPR] rad/s) with strictly increasing times.
    pub fn piecewise_linear(points: Vec<(f64, [f64; 2])>) -> Result<SpeedProfile, String> {
        if points.is_empty() {
            return Err("a speed profile needs at least one point".into());
        }
        if points.iter().any(|(t, s)| !t.is_finite() || s.iter().any(|v| !v.is_finite())) {
            return Err("speed profile times and speeds must be finite".into());
        }
        if points.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err("speed profile times must increase".into());
        }
        Ok(SpeedProfile { points })
    }

    pub fn at(&self, time_s: f64) -> [f64; 2] {
        let p = &self.points;
        if time_s <= p[0].0 {
            return p[0].1;
        }
        for w in p.windows(2) {
            let ((t0, s0), (t1, s1)) = (w[0], w[1]);
            if time_s <= t1 {
                let f = (time_s - t0) / (t1 - t0);
                return [0, 1].map(|r| s0[r] + f * (s1[r] - s0[r]));
            }
        }
        p[p.len() - 1].1
    }

    /// The largest |LPR speed| anywhere on the profile, rad/s.
    pub fn max_lpr_speed_rad_s(&self) -> f64 {
        self.points.iter().map(|(_, s)| s[0].abs()).fold(0.0, f64::max)
    }
}

/// A node whose motion is recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Watch {
    pub label: String,
    /// Global node index.
    pub node: usize,
}

/// The default watch list: every disk, then each rub section's nodes, labelled by the section's
/// name and the body (`rub_lpr_L15`, `rub_hpr_H8`; `seal_lpr_L5`, `seal_casing_L5c`).
pub fn default_watches(model: &Model) -> Vec<Watch> {
    let mut watches: Vec<Watch> =
        model.disks.iter().map(|d| Watch { label: d.name.clone(), node: d.node }).collect();
    for rub in &model.rubs {
        let mut watch = |body: &str, node: usize| {
            watches.push(Watch { label: format!("{}_{body}_{}", rub.name, model.nodes[node].label()), node });
        };
        watch(rub.inner_rotor.key(), rub.inner_node);
        if let Some(outer) = rub.outer_node {
            watch(rub.outer_rotor.map_or("casing", RotorId::key), outer);
        }
    }
    watches
}

/// Watches by name: a disk's name (D4), a node label (L10, H5), or a rub node by its section and body
/// (rub_lpr, rub_hpr).
pub fn watches_by_name(model: &Model, names: &[&str]) -> Result<Vec<Watch>, String> {
    let defaults = default_watches(model);
    names
        .iter()
        .map(|name| {
            let name = name.trim();
            // An exact label first (a disk `hp` beside a disk `hp_turbine`), then a rub node by its
            // section and body (`rub_lpr` for `rub_lpr_L15`).
            let exact = defaults.iter().find(|w| w.label == name);
            if let Some(w) =
                exact.or_else(|| defaults.iter().find(|w| w.label.starts_with(&format!("{name}_"))))
            {
                return Ok(w.clone());
            }
            model
                .nodes
                .iter()
                .position(|n| n.label() == name)
                .map(|node| Watch { label: name.to_string(), node })
                .ok_or_else(|| {
                    format!(
                        "no node or disk named \"{name}\" (disks: {}; nodes: L1.., H1..)",
                        model.disks.iter().map(|d| d.name.as_str()).collect::<Vec<_>>().join(", ")
                    )
                })
        })
        .collect()
}

/// Motion of one watched node over time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NodeHistory {
    pub label: String,
    pub x_m: Vec<f64>,
    pub y_m: Vec<f64>,
    pub theta_z_rad: Vec<f64>,
}

/// One rub section over time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RubHistory {
    /// The section's name, and the keys of the rotors its torques act on (inner, outer: `None` for
    /// a stator).
    pub name: String,
    pub rotors: (String, Option<String>),
    pub normal_force_n: Vec<f64>,
    pub friction_force_n: Vec<f64>,
    /// Friction torque on the inner body's rotor and on the outer one's, about +z.
    pub inner_torque_n_m: Vec<f64>,
    pub outer_torque_n_m: Vec<f64>,
    pub penetration_m: Vec<f64>,
    pub radial_displacement_m: Vec<f64>,
    pub in_contact: Vec<bool>,
}

/// The force of one support (a bearing, pedestal, inter-shaft bearing, casing ring or squeeze-film
/// damper) on its first node over time, N.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SupportHistory {
    pub name: String,
    pub force_x_n: Vec<f64>,
    pub force_y_n: Vec<f64>,
}

/// The force every support of `model` exerts on its first node at `state`, N: the linear supports in
/// model order, then the squeeze-film dampers (their film force on the journal).
pub fn support_forces(model: &Model, coordinates: &Coordinates, state: &State) -> Vec<[f64; 2]> {
    let relative = |(a, b): (usize, Option<usize>), values: &[f64]| {
        let at = |node: usize| [Dof::X, Dof::Y].map(|dof| dof_value(model, coordinates, values, node, dof));
        let (a, b) = (at(a), b.map_or([0.0; 2], at));
        [a[0] - b[0], a[1] - b[1]]
    };
    let speeds = state.rotors.speed_rad_s;
    let linear = model
        .supports
        .iter()
        .map(|s| s.force_n(relative(s.nodes, &state.q), relative(s.nodes, &state.v), speeds));
    let films = model
        .dampers
        .iter()
        .map(|damper| damper.force_n(relative(damper.nodes, &state.q), relative(damper.nodes, &state.v)));
    linear.chain(films).collect()
}

/// One Poincaré sample: every watched node's (x, y, θz) and rates when Θ_L crossed a multiple of 2π.
#[derive(Debug, Clone, PartialEq)]
pub struct PoincareSample {
    pub time_s: f64,
    /// Per watched node: [x, y, θz, ẋ, ẏ, θ̇z].
    pub nodes: Vec<[f64; 6]>,
}

/// A recorded time history.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeHistory {
    pub time_s: Vec<f64>,
    pub lpr_speed_rpm: Vec<f64>,
    pub hpr_speed_rpm: Vec<f64>,
    pub lpr_angle_rad: Vec<f64>,
    pub hpr_angle_rad: Vec<f64>,
    pub nodes: Vec<NodeHistory>,
    /// Per rub section of the model, in its order.
    pub rubs: Vec<RubHistory>,
    /// Per support of the model ([`support_forces`]' order).
    pub supports: Vec<SupportHistory>,
    pub poincare: Vec<PoincareSample>,
    pub stats: RunStats,
}

/// Work done by a run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunStats {
    pub steps: usize,
    pub newton_iterations: usize,
    pub max_newton_iterations: usize,
    pub factorizations: usize,
}

/// What to record.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub watches: Vec<Watch>,
    /// Nothing is recorded before this time, s.
    pub from_s: f64,
    /// Keep every n-th step (Poincaré samples are always kept).
    pub every: usize,
}

/// A DOF of a node from a vector in the integrator's coordinates (zero where the DOF is constrained).
fn dof_value(model: &Model, coordinates: &Coordinates, values: &[f64], node: usize, dof: Dof) -> f64 {
    model.free_dof(node, dof).map_or(0.0, |i| coordinates.value(values, i))
}

/// Steps `state` until `until_s` with the speeds of `profile`, in steps of exactly `dt` (one factorised
/// iteration matrix serves them all) and a last, shorter step that lands on `until_s`, calling
/// `observe` after every accepted step with the state before and after it. Returns the work done.
pub fn run(
    newmark: &mut Newmark,
    state: &mut State,
    profile: &SpeedProfile,
    dt: f64,
    until_s: f64,
    mut observe: impl FnMut(&Newmark, &State, &State),
) -> Result<RunStats, StepError> {
    let mut stats = RunStats::default();
    let mut previous = state.clone();
    loop {
        let remaining = until_s - state.time_s;
        // A remainder below a millionth of a step is round-off in the accumulated time, not a step.
        if remaining <= 1e-6 * dt {
            break;
        }
        let h = if remaining < dt * (1.0 + 1e-6) { remaining } else { dt };
        let report = newmark.step(state, h, profile.at(state.time_s + h))?;
        stats.steps += 1;
        stats.newton_iterations += report.iterations;
        stats.max_newton_iterations = stats.max_newton_iterations.max(report.iterations);
        stats.factorizations += usize::from(report.refactored);
        observe(newmark, &previous, state);
        previous.clone_from(state);
    }
    Ok(stats)
}

/// The fraction f in (0, 1] of the step from `before` to `after` at which Θ_L crosses a multiple of
/// 2π, if it does: a step that ends on one counts, one that starts on it does not. Angles within
/// 1e-9 revolution of a multiple count as on it, so that exact strobing (an integer number of steps a
/// revolution) is not thrown off by round-off in the accumulated angle.
pub fn revolution_crossing(before: &State, after: &State) -> Option<f64> {
    let snap = |angle: f64| {
        let revolutions = angle / TAU;
        if (revolutions - revolutions.round()).abs() < 1e-9 { revolutions.round() } else { revolutions }
    };
    let (r0, r1) = (snap(before.rotors.angle_rad[0]), snap(after.rotors.angle_rad[0]));
    let crossing = if r1 > r0 {
        Some(r1.floor()).filter(|k| *k > r0.floor())
    } else if r1 < r0 {
        Some(r1.ceil()).filter(|k| *k < r0.ceil())
    } else {
        None
    };
    crossing.map(|k| ((k - r0) / (r1 - r0)).clamp(0.0, 1.0))
}

/// [x, y, θz, ẋ, ẏ, θ̇z] of a node, interpolated linearly at fraction f between two states (in the
/// integrator's `coordinates`).
pub fn node_state(
    model: &Model,
    coordinates: &Coordinates,
    node: usize,
    before: &State,
    after: &State,
    f: f64,
) -> [f64; 6] {
    let value = |state, dof| dof_value(model, coordinates, state, node, dof);
    let lerp = |values: fn(&State) -> &Vec<f64>, dof| {
        let (x0, x1) = (value(values(before), dof), value(values(after), dof));
        x0 + f * (x1 - x0)
    };
    [
        lerp(|s| &s.q, Dof::X),
        lerp(|s| &s.q, Dof::Y),
        lerp(|s| &s.q, Dof::ThetaZ),
        lerp(|s| &s.v, Dof::X),
        lerp(|s| &s.v, Dof::Y),
        lerp(|s| &s.v, Dof::ThetaZ),
    ]
}

/// Runs from `state` to `until_s` and records a [`TimeHistory`] (`newmark` must integrate `model`).
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    model: &Model,
    newmark: &mut Newmark,
    state: &mut State,
    profile: &SpeedProfile,
    dt: f64,
    until_s: f64,
    recording: &Recording,
    mut progress: impl FnMut(f64),
) -> Result<TimeHistory, StepError> {
    let mut history = TimeHistory {
        nodes: recording
            .watches
            .iter()
            .map(|w| NodeHistory { label: w.label.clone(), ..Default::default() })
            .collect(),
        rubs: model
            .rubs
            .iter()
            .map(|rub| RubHistory {
                name: rub.name.clone(),
                rotors: (rub.inner_rotor.key().into(), rub.outer_rotor.map(|r| r.key().into())),
                ..Default::default()
            })
            .collect(),
        supports: model
            .supports
            .iter()
            .map(|s| s.name.clone())
            .chain(model.dampers.iter().map(|d| d.name.clone()))
            .map(|name| SupportHistory { name, ..Default::default() })
            .collect(),
        ..Default::default()
    };
    let mut step = 0usize;
    let every = recording.every.max(1);
    let stats = run(newmark, state, profile, dt, until_s, |newmark, before, after| {
        step += 1;
        progress(after.time_s);
        if after.time_s < recording.from_s {
            return;
        }
        if let Some(f) = revolution_crossing(before, after) {
            history.poincare.push(PoincareSample {
                time_s: before.time_s + f * (after.time_s - before.time_s),
                nodes: recording
                    .watches
                    .iter()
                    .map(|w| node_state(model, newmark.coordinates(), w.node, before, after, f))
                    .collect(),
            });
        }
        if !step.is_multiple_of(every) {
            return;
        }
        history.time_s.push(after.time_s);
        history.lpr_speed_rpm.push(rad_s_to_rpm(after.rotors.speed(RotorId::Lpr)));
        history.hpr_speed_rpm.push(rad_s_to_rpm(after.rotors.speed(RotorId::Hpr)));
        history.lpr_angle_rad.push(after.rotors.angle_rad[0]);
        history.hpr_angle_rad.push(after.rotors.angle_rad[1]);
        for (watch, node) in recording.watches.iter().zip(history.nodes.iter_mut()) {
            let value = |dof| dof_value(model, newmark.coordinates(), &after.q, watch.node, dof);
            node.x_m.push(value(Dof::X));
            node.y_m.push(value(Dof::Y));
            node.theta_z_rad.push(value(Dof::ThetaZ));
        }
        let forces = support_forces(model, newmark.coordinates(), after);
        assert_eq!(forces.len(), history.supports.len(), "one force per support");
        for (h, [fx, fy]) in history.supports.iter_mut().zip(forces) {
            h.force_x_n.push(fx);
            h.force_y_n.push(fy);
        }
        let rubs = &newmark.forces().rubs;
        assert_eq!(rubs.len(), history.rubs.len(), "one response per rub section");
        for (h, rub) in history.rubs.iter_mut().zip(rubs) {
            h.normal_force_n.push(rub.normal_force_n);
            h.friction_force_n.push(rub.friction_force_n);
            h.inner_torque_n_m.push(rub.torque_on_inner_n_m);
            h.outer_torque_n_m.push(rub.torque_on_outer_n_m);
            h.penetration_m.push(rub.penetration_m);
            h.radial_displacement_m.push(rub.radial_displacement_m);
            h.in_contact.push(rub.in_contact);
        }
    })?;
    history.stats = stats;
    Ok(history)
}

/// The relative lateral motion of a rub section over a recorded run: its inner node's less its outer
/// node's (the casing's 0), m, and its clearance ΔR, m.
#[derive(Debug, Clone, PartialEq)]
pub struct RelativeOrbit {
    pub name: String,
    pub x_m: Vec<f64>,
    pub y_m: Vec<f64>,
    pub clearance_m: f64,
}

/// The relative orbit of every rub section of `model` whose nodes `history` recorded (`watches` are
/// the recording's, in order).
pub fn rub_relative_orbits(model: &Model, watches: &[Watch], history: &TimeHistory) -> Vec<RelativeOrbit> {
    assert_eq!(watches.len(), history.nodes.len(), "one history per watched node");
    let recorded = |node: usize| watches.iter().position(|w| w.node == node).map(|k| &history.nodes[k]);
    model
        .rubs
        .iter()
        .filter_map(|rub| {
            let inner = recorded(rub.inner_node)?;
            let outer = match rub.outer_node {
                Some(node) => Some(recorded(node)?),
                None => None,
            };
            let less = |a: &[f64], b: Option<&Vec<f64>>| -> Vec<f64> {
                match b {
                    Some(b) => a.iter().zip(b).map(|(a, b)| a - b).collect(),
                    None => a.to_vec(),
                }
            };
            Some(RelativeOrbit {
                name: rub.name.clone(),
                x_m: less(&inner.x_m, outer.map(|o| &o.x_m)),
                y_m: less(&inner.y_m, outer.map(|o| &o.y_m)),
                clearance_m: rub.law.contact.clearance_m(),
            })
        })
        .collect()
}

impl TimeHistory {
    /// Every recorded channel as (name with unit, values), in CSV column order.
    pub fn channels(&self) -> Vec<(String, Vec<f64>)> {
        let mut columns: Vec<(String, Vec<f64>)> = vec![
            ("time_s".into(), self.time_s.clone()),
            ("lpr_speed_rpm".into(), self.lpr_speed_rpm.clone()),
            ("hpr_speed_rpm".into(), self.hpr_speed_rpm.clone()),
            ("lpr_angle_rad".into(), self.lpr_angle_rad.clone()),
            ("hpr_angle_rad".into(), self.hpr_angle_rad.clone()),
        ];
        for node in &self.nodes {
            columns.push((format!("{}_x_m", node.label), node.x_m.clone()));
            columns.push((format!("{}_y_m", node.label), node.y_m.clone()));
            columns.push((format!("{}_theta_z_rad", node.label), node.theta_z_rad.clone()));
        }
        for r in &self.rubs {
            let name = &r.name;
            columns.push((format!("{name}_normal_force_n"), r.normal_force_n.clone()));
            columns.push((format!("{name}_friction_force_n"), r.friction_force_n.clone()));
            columns.push((format!("{name}_{}_torque_n_m", r.rotors.0), r.inner_torque_n_m.clone()));
            if let Some(outer) = &r.rotors.1 {
                columns.push((format!("{name}_{outer}_torque_n_m"), r.outer_torque_n_m.clone()));
            }
            columns.push((format!("{name}_penetration_m"), r.penetration_m.clone()));
            columns.push((format!("{name}_radial_displacement_m"), r.radial_displacement_m.clone()));
            let contact = r.in_contact.iter().map(|&c| f64::from(u8::from(c))).collect();
            columns.push((format!("{name}_contact"), contact));
        }
        for s in &self.supports {
            columns.push((format!("{}_force_x_n", s.name), s.force_x_n.clone()));
            columns.push((format!("{}_force_y_n", s.name), s.force_y_n.clone()));
        }
        columns
    }

    /// The history of a watched node by label.
    pub fn node(&self, label: &str) -> Option<&NodeHistory> {
        self.nodes.iter().find(|n| n.label == label)
    }
}

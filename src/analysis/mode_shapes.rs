//! Mode shapes at one speed, node by node: orbit of each node and the deflected line of each rotor.
//!
//! A node moving as `Re[(x̂, ŷ) e^{iωt}]` traces an ellipse with semi-axes a ≥ b where
//! `a² + b² = |x̂|² + |ŷ|²` and `a b = |Im(conj(x̂) ŷ)|`; b is reported signed, positive for whirl about +z.
//! The deflected line is the displacement at the instant the reference node (largest translation, made
//! real by the normalisation of [`crate::solve::modal::Mode::shape`]) is at its extreme, projected on
//! that node's direction of motion.

use crate::config::RotorId;
use crate::model::{Dof, Model, NodeKind};
use crate::solve::modal::{ModalResult, Mode, ModeKind, Whirl};
use faer::c64;

/// One node of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeDeflection {
    pub label: String,
    pub rotor: RotorId,
    /// A shaft node, or a pedestal or casing beside one (not part of the rotor's deflection line).
    pub kind: NodeKind,
    pub z_m: f64,
    pub x: c64,
    pub y: c64,
    pub theta_z: c64,
    /// Semi-major axis of the orbit (shape units: largest translation = 1).
    pub orbit_major: f64,
    /// Semi-minor axis, signed: positive when the node whirls about +z.
    pub orbit_minor: f64,
    /// Deflected line (see the module documentation).
    pub deflection: f64,
}

/// One mode, described node by node.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    /// 1-based position in ascending frequency.
    pub number: usize,
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    /// Logarithmic decrement δ = 2πζ/√(1 − ζ²).
    pub log_decrement: f64,
    pub kind: ModeKind,
    pub dominant_rotor: RotorId,
    pub lpr_energy_fraction: f64,
    /// Whirl relative to the dominant rotor's spin.
    pub whirl: Whirl,
    pub nodes: Vec<NodeDeflection>,
}

impl ModeShape {
    /// E.g. "3: 57.80 Hz, LPR lateral FW".
    pub fn title(&self) -> String {
        let whirl = match self.kind {
            ModeKind::Lateral => format!(" {}", self.whirl.short()),
            ModeKind::Torsional => String::new(),
        };
        format!(
            "{}: {:.2} Hz, {} {}{}",
            self.number,
            self.frequency_hz,
            self.dominant_rotor,
            self.kind.name(),
            whirl
        )
    }
}

/// A disk or a support along a rotor, for a mode-shape picture to mark.
#[derive(Debug, Clone, PartialEq)]
pub struct Landmark {
    pub name: String,
    pub rotor: RotorId,
    pub z_m: f64,
    pub kind: LandmarkKind,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LandmarkKind {
    Disk,
    /// A bearing, pedestal, inter-shaft bearing, casing ring or squeeze-film damper, at its first
    /// (shaft) node.
    Support,
}

/// The disks and supports of `model`, where they sit along their rotors.
pub fn landmarks(model: &Model) -> Vec<Landmark> {
    let at = |node: usize| (model.nodes[node].rotor, model.nodes[node].z_m);
    let disks = model.disks.iter().map(|d| (d.name.clone(), d.node, LandmarkKind::Disk));
    let supports = model.supports.iter().map(|s| (s.name.clone(), s.nodes.0, LandmarkKind::Support));
    let dampers = model.dampers.iter().map(|d| (d.name.clone(), d.nodes.0, LandmarkKind::Support));
    disks
        .chain(supports)
        .chain(dampers)
        .map(|(name, node, kind)| {
            let (rotor, z_m) = at(node);
            Landmark { name, rotor, z_m, kind }
        })
        .collect()
}

/// The first `count` modes of a modal result, node by node.
pub fn mode_shapes(model: &Model, result: &ModalResult, count: usize) -> Vec<ModeShape> {
    result.modes.iter().take(count).enumerate().map(|(i, mode)| describe(model, i + 1, mode)).collect()
}

fn describe(model: &Model, number: usize, mode: &Mode) -> ModeShape {
    // Direction of motion of the reference node: the normalisation made its largest entry real.
    let reference = (0..model.nodes.len())
        .max_by(|&a, &b| translation(mode, a).total_cmp(&translation(mode, b)))
        .expect("a model has nodes");
    let (rx, ry) = (mode.at(reference, Dof::X).re, mode.at(reference, Dof::Y).re);
    let length = rx.hypot(ry);
    let direction = if length > 0.0 { (rx / length, ry / length) } else { (1.0, 0.0) };

    let nodes = model
        .nodes
        .iter()
        .enumerate()
        .map(|(index, node)| {
            let (x, y, theta_z) =
                (mode.at(index, Dof::X), mode.at(index, Dof::Y), mode.at(index, Dof::ThetaZ));
            let sum = x.norm_sqr() + y.norm_sqr();
            let turning = -(x.conj() * y).im; // a·b, signed positive about +z
            let root = (sum * sum - 4.0 * turning * turning).max(0.0).sqrt();
            let deflection = match mode.kind() {
                ModeKind::Lateral => x.re * direction.0 + y.re * direction.1,
                ModeKind::Torsional => theta_z.re,
            };
            NodeDeflection {
                label: node.label(),
                rotor: node.rotor,
                kind: node.kind,
                z_m: node.z_m,
                x,
                y,
                theta_z,
                orbit_major: ((sum + root) / 2.0).sqrt(),
                orbit_minor: ((sum - root) / 2.0).max(0.0).sqrt() * turning.signum(),
                deflection,
            }
        })
        .collect();

    ModeShape {
        number,
        frequency_hz: mode.frequency_hz,
        damping_ratio: mode.damping_ratio,
        log_decrement: mode.log_decrement,
        kind: mode.kind(),
        dominant_rotor: mode.dominant_rotor(),
        lpr_energy_fraction: mode.rotor_energy_fraction[0],
        whirl: mode.whirl_of_dominant(),
        nodes,
    }
}

fn translation(mode: &Mode, node: usize) -> f64 {
    mode.at(node, Dof::X).norm_sqr() + mode.at(node, Dof::Y).norm_sqr()
}

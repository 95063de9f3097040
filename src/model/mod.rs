//! The physics of the dual rotor, with no I/O: element matrices, their assembly, and the contact law.
//!
//! One element kind per module, each giving its matrices; [`assembly`] only places them. The result is a
//! [`Model`]: global matrices over the free DOFs (sparse, [`SparseMatrix`]: memory linear in the
//! mesh), the DOF map and where the disks and the rub section are.
//!
//! ```
//! use rubsim::{config::RotorConfig, model::Model};
//! let model = Model::new(&RotorConfig::default_rotor()).unwrap();
//! // 21 LPR + 9 HPR nodes, 5 DOF each, minus the two fixed drive twists.
//! assert_eq!(model.dofs.free_count(), 30 * 5 - 2);
//! ```

mod assembly;
pub mod beam;
pub mod bearing;
pub mod contact;
pub mod disk;
pub mod dofs;
pub mod drive;
pub mod forces;
mod material;
pub mod rub;
pub mod sparse;
pub mod squeeze_film;
pub mod unbalance;

pub use dofs::{Dof, DofMap};
pub use material::Material;
pub use sparse::SparseMatrix;

use crate::config::{ConfigError, RotorConfig, RotorId, SectionConfig};
use disk::RigidDisk;
use drive::TorsionalDrive;
use rub::RubLaw;

/// The Timoshenko element of length `length_m` cut from `section` of a rotor file.
pub fn beam_element(config: &RotorConfig, length_m: f64, section: &SectionConfig) -> beam::BeamElement {
    beam::BeamElement {
        length_m,
        outer_diameter_m: section.outer_diameter_m,
        inner_diameter_m: section.inner_diameter_m,
        material: Material::from(&config.materials[&section.material]),
    }
}

/// A mesh node.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub rotor: RotorId,
    /// 0-based index within its rotor.
    pub index_in_rotor: usize,
    pub z_m: f64,
}

impl Node {
    /// Label as in docs/physics.md: L1 … L21, H1 … H9.
    pub fn label(&self) -> String {
        format!("{}{}", self.rotor.node_prefix(), self.index_in_rotor + 1)
    }
}

/// Where one rotor sits in the global numbering.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorInfo {
    pub id: RotorId,
    /// Global index of the rotor's first node; its nodes are consecutive.
    pub first_node: usize,
    pub node_count: usize,
    /// Global index of the node tied to the torsional drive.
    pub drive_node: usize,
    pub drive: TorsionalDrive,
}

impl RotorInfo {
    /// Global indices of the rotor's nodes.
    pub fn nodes(&self) -> std::ops::Range<usize> {
        self.first_node..self.first_node + self.node_count
    }
}

/// A disk at a node, with its unbalance.
#[derive(Debug, Clone, PartialEq)]
pub struct DiskSite {
    pub name: String,
    pub rotor: RotorId,
    /// Global node index.
    pub node: usize,
    pub disk: RigidDisk,
    /// Unbalance m·e, kg·m.
    pub unbalance_kg_m: f64,
    /// Unbalance angle at t = 0, rad.
    pub unbalance_phase_rad: f64,
}

impl DiskSite {
    pub fn unbalance(&self) -> unbalance::Unbalance {
        unbalance::Unbalance {
            mass_eccentricity_kg_m: self.unbalance_kg_m,
            phase_rad: self.unbalance_phase_rad,
        }
    }
}

/// The inter-shaft rub section.
#[derive(Debug, Clone, PartialEq)]
pub struct RubSite {
    /// Global node index of the seal on the LPR.
    pub lpr_node: usize,
    /// Global node index of the coated ring on the HPR.
    pub hpr_node: usize,
    /// Normal force, friction and torques.
    pub law: RubLaw,
    /// Penetration for the linearised rub spring of the modal analysis, m.
    pub modal_penetration_m: f64,
}

impl RubSite {
    /// The rub treated as a linear spring (docs/physics.md section 5.5): Liu's tangent stiffness at the
    /// configured penetration, N/m.
    pub fn modal_spring_n_m(&self) -> f64 {
        self.law.contact.tangent_stiffness_n_m(self.modal_penetration_m)
    }
}

/// The assembled linear model `M q̈ + (C + Ω_L G_L + Ω_H G_H) q̇ + K q = F` over the free DOFs.
#[derive(Debug, Clone)]
pub struct Model {
    pub title: String,
    /// Ω_H / Ω_L, signed.
    pub speed_ratio: f64,
    pub nodes: Vec<Node>,
    /// The rotors present, LPR first.
    pub rotors: Vec<RotorInfo>,
    pub dofs: DofMap,
    pub mass: SparseMatrix,
    pub stiffness: SparseMatrix,
    /// Bearings, drive dampers and Rayleigh damping.
    pub damping: SparseMatrix,
    /// Gyroscopic matrix of the LPR, multiplied by Ω_L.
    pub gyroscopic_lpr: SparseMatrix,
    /// Gyroscopic matrix of the HPR, multiplied by Ω_H (signed).
    pub gyroscopic_hpr: SparseMatrix,
    pub disks: Vec<DiskSite>,
    /// Present only when both rotors are.
    pub rub: Option<RubSite>,
    /// Whether each unbalance also applies its torque to the disk's twist.
    pub unbalance_torque: bool,
}

impl Model {
    /// The coupled dual rotor.
    pub fn new(config: &RotorConfig) -> Result<Model, ConfigError> {
        assembly::assemble(config, &RotorId::BOTH)
    }

    /// One rotor alone, on its own bearings (the paper's per-shaft Campbell analysis).
    pub fn single_rotor(config: &RotorConfig, rotor: RotorId) -> Result<Model, ConfigError> {
        assembly::assemble(config, &[rotor])
    }

    /// Number of free DOFs.
    pub fn dof_count(&self) -> usize {
        self.dofs.free_count()
    }

    /// Free index of a DOF of a global node, `None` when constrained.
    pub fn free_dof(&self, node: usize, dof: Dof) -> Option<usize> {
        self.dofs.free(dof.of_node(node))
    }

    /// The rotor a free DOF belongs to.
    pub fn rotor_of_dof(&self, free: usize) -> RotorId {
        self.nodes[self.dofs.node_dof(free).0].rotor
    }

    pub fn has_rotor(&self, rotor: RotorId) -> bool {
        self.rotors.iter().any(|r| r.id == rotor)
    }

    /// Signed spin of `rotor` when the LPR turns at `lpr_speed_rad_s`, rad/s.
    pub fn rotor_speed_rad_s(&self, rotor: RotorId, lpr_speed_rad_s: f64) -> f64 {
        match rotor {
            RotorId::Lpr => lpr_speed_rad_s,
            RotorId::Hpr => self.speed_ratio * lpr_speed_rad_s,
        }
    }

    /// The sense of `rotor`'s spin about +z (+1 or −1) for a positive LPR speed; an HPR with a zero
    /// ratio counts as +1.
    pub fn spin_sense(&self, rotor: RotorId) -> f64 {
        match rotor {
            RotorId::Lpr => 1.0,
            RotorId::Hpr if self.speed_ratio < 0.0 => -1.0,
            RotorId::Hpr => 1.0,
        }
    }

    /// K plus a linear rub spring of `stiffness_n_m` between the rub nodes in x and y.
    ///
    /// Panics when the model has no rub section (a single-rotor model).
    pub fn stiffness_with_rub_spring(&self, stiffness_n_m: f64) -> SparseMatrix {
        let rub = self.rub.as_ref().expect("a rub spring needs both rotors");
        let spring = contact::rub_spring_matrix(stiffness_n_m);
        let mut spring_entries = sparse::SparseBuilder::new(self.dof_count());
        let nodes = [rub.lpr_node, rub.hpr_node];
        for r in 0..10 {
            for c in 0..10 {
                let (Some(i), Some(j)) = (
                    self.free_dof(nodes[r / 5], Dof::ALL[r % 5]),
                    self.free_dof(nodes[c / 5], Dof::ALL[c % 5]),
                ) else {
                    continue;
                };
                spring_entries.add(i, j, spring[(r, c)]);
            }
        }
        SparseMatrix::linear_combination(&[(1.0, &self.stiffness), (1.0, &spring_entries.build())])
    }
}

//! Assembly: places the element matrices into the global M, K, C, G_L and G_H (docs/physics.md section 3).
//!
//! ```text
//! M = blkdiag(M_LPR, M_HPR)      K = blkdiag(K_LPR, K_HPR) + bearings + torsional drive springs
//! C = bearings + drive dampers + α M + β K_shaft      G_L = blkdiag(G_LPR, 0)    G_H = blkdiag(0, G_HPR)
//! M q̈ + (C + Ω_L G_L + Ω_H G_H) q̇ + K q = F
//! ```
//! The rotors share no node: they are coupled only through the rub. Fixed torsional drives remove their
//! θz DOF; every matrix of the [`Model`] is over the free DOFs, and sparse: the element matrices are
//! placed at their free indices as entries ([`SparseBuilder`]), so assembly costs time and memory
//! linear in the mesh.

use super::bearing::LinearBearing;
use super::contact::LiuContact;
use super::disk::RigidDisk;
use super::dofs::{DOF_PER_NODE, Dof, DofMap};
use super::drive::TorsionalDrive;
use super::rub::{Hysteresis, RubLaw};
use super::sparse::{SparseBuilder, SparseMatrix};
use super::{DiskSite, Model, Node, RotorInfo, RubSite};
use crate::config::{ConfigError, DriveKind, RotorConfig, RotorId};
use nalgebra::SMatrix;

/// The free-DOF matrices being assembled, as entries not yet summed.
struct Global {
    mass: SparseBuilder,
    /// Bearings and torsional drive springs.
    support_stiffness: SparseBuilder,
    shaft_stiffness: SparseBuilder,
    /// Bearings and drive dampers.
    support_damping: SparseBuilder,
    gyroscopic: [SparseBuilder; 2],
}

/// Adds an element matrix whose rows and columns belong to the consecutive DOFs of `nodes`, placed
/// by their free index (rows and columns of constrained DOFs are dropped).
fn scatter<const N: usize>(
    dofs: &DofMap,
    target: &mut SparseBuilder,
    nodes: &[usize],
    block: &SMatrix<f64, N, N>,
) {
    debug_assert_eq!(nodes.len() * DOF_PER_NODE, N);
    let free = |local: usize| dofs.free(nodes[local / DOF_PER_NODE] * DOF_PER_NODE + local % DOF_PER_NODE);
    for r in 0..N {
        let Some(i) = free(r) else { continue };
        for c in 0..N {
            if let Some(j) = free(c) {
                target.add(i, j, block[(r, c)]);
            }
        }
    }
}

fn gyro_slot(rotor: RotorId) -> usize {
    match rotor {
        RotorId::Lpr => 0,
        RotorId::Hpr => 1,
    }
}

/// Builds the model of the listed rotors (both, or one alone); the rub exists only when both are present.
pub(super) fn assemble(config: &RotorConfig, rotors: &[RotorId]) -> Result<Model, ConfigError> {
    config.validate()?;

    let mut nodes = Vec::new();
    let mut infos = Vec::new();
    for &rotor in rotors {
        let shaft = config.shaft(rotor);
        let first_node = nodes.len();
        for (index_in_rotor, z_m) in shaft.node_positions_m().into_iter().enumerate() {
            nodes.push(Node { rotor, index_in_rotor, z_m });
        }
        let drive = &shaft.drive;
        let drive_model = match drive.kind {
            DriveKind::Fixed => TorsionalDrive::Fixed,
            DriveKind::Free => TorsionalDrive::Free,
            DriveKind::Spring => TorsionalDrive::Spring {
                stiffness_n_m_rad: drive.stiffness_n_m_rad.unwrap_or_default(),
                damping_n_m_s_rad: drive.damping_n_m_s_rad.unwrap_or_default(),
            },
        };
        infos.push(RotorInfo {
            id: rotor,
            first_node,
            node_count: nodes.len() - first_node,
            drive_node: first_node + shaft.locate(drive.node, drive.z_m).expect("validated"),
            drive: drive_model,
        });
    }

    let constrained: Vec<usize> = infos
        .iter()
        .filter(|info| info.drive.constrains_twist())
        .map(|info| Dof::ThetaZ.of_node(info.drive_node))
        .collect();
    let dofs = DofMap::new(nodes.len() * DOF_PER_NODE, &constrained);
    let free_count = dofs.free_count();
    let mut global = Global {
        mass: SparseBuilder::new(free_count),
        support_stiffness: SparseBuilder::new(free_count),
        shaft_stiffness: SparseBuilder::new(free_count),
        support_damping: SparseBuilder::new(free_count),
        gyroscopic: [SparseBuilder::new(free_count), SparseBuilder::new(free_count)],
    };
    let mut disks = Vec::new();

    for info in &infos {
        let shaft = config.shaft(info.id);
        let gyro = gyro_slot(info.id);
        let node_of = |local: usize| info.first_node + local;

        for element in shaft.mesh_elements() {
            let beam = super::beam_element(config, element.length_m, element.section);
            let pair = [node_of(element.first_node), node_of(element.first_node + 1)];
            scatter(&dofs, &mut global.mass, &pair, &beam.mass_matrix());
            scatter(&dofs, &mut global.shaft_stiffness, &pair, &beam.stiffness_matrix());
            scatter(&dofs, &mut global.gyroscopic[gyro], &pair, &beam.gyroscopic_matrix());
        }

        for (i, disk_config) in shaft.disks.iter().enumerate() {
            let node = node_of(shaft.locate(disk_config.node, disk_config.z_m).expect("validated"));
            let disk = RigidDisk {
                mass_kg: disk_config.mass_kg,
                diametral_inertia_kg_m2: disk_config.diametral_inertia_kg_m2,
                polar_inertia_kg_m2: disk_config.polar_inertia_kg_m2,
            };
            scatter(&dofs, &mut global.mass, &[node], &disk.mass_matrix());
            scatter(&dofs, &mut global.gyroscopic[gyro], &[node], &disk.gyroscopic_matrix());
            let name = config.disk_name(info.id, i);
            disks.push(DiskSite {
                name,
                rotor: info.id,
                node,
                disk,
                unbalance_kg_m: disk_config.unbalance_kg_m,
                unbalance_phase_rad: disk_config.unbalance_phase_deg.to_radians(),
            });
        }

        for bearing_config in &shaft.bearings {
            let node = node_of(shaft.locate(bearing_config.node, bearing_config.z_m).expect("validated"));
            let bearing = LinearBearing {
                stiffness_xx_n_m: bearing_config.stiffness_xx_n_m,
                stiffness_yy_n_m: bearing_config.stiffness_yy_n_m,
                damping_xx_n_s_m: bearing_config.damping_xx_n_s_m,
                damping_yy_n_s_m: bearing_config.damping_yy_n_s_m,
            };
            scatter(&dofs, &mut global.support_stiffness, &[node], &bearing.stiffness_matrix());
            scatter(&dofs, &mut global.support_damping, &[node], &bearing.damping_matrix());
        }

        scatter(&dofs, &mut global.support_stiffness, &[info.drive_node], &info.drive.stiffness_matrix());
        scatter(&dofs, &mut global.support_damping, &[info.drive_node], &info.drive.damping_matrix());
    }

    // Rayleigh damping of the shaft structure, C = C_support + α M + β K_shaft.
    let alpha = config.damping.mass_proportional_1_s;
    let beta = config.damping.stiffness_proportional_s;
    let mass = global.mass.build();
    let shaft_stiffness = global.shaft_stiffness.build();
    let support_damping = global.support_damping.build();
    let damping = SparseMatrix::linear_combination(&[
        (1.0, &support_damping),
        (alpha, &mass),
        (beta, &shaft_stiffness),
    ]);
    let support_stiffness = global.support_stiffness.build();
    let stiffness = SparseMatrix::linear_combination(&[(1.0, &support_stiffness), (1.0, &shaft_stiffness)]);

    let rub = if rotors.contains(&RotorId::Lpr) && rotors.contains(&RotorId::Hpr) {
        let first = |rotor| infos.iter().find(|i| i.id == rotor).expect("present").first_node;
        let r = &config.rub;
        Some(RubSite {
            lpr_node: first(RotorId::Lpr) + config.rub_node(RotorId::Lpr),
            hpr_node: first(RotorId::Hpr) + config.rub_node(RotorId::Hpr),
            law: RubLaw {
                contact: LiuContact::new(
                    r.seal_youngs_modulus_pa,
                    r.seal_poisson_ratio,
                    r.coating_youngs_modulus_pa,
                    r.coating_poisson_ratio,
                    r.seal_length_m,
                    r.clearance_m,
                ),
                seal_radius_m: config.seal_radius_m(),
                friction_coefficient: r.friction_coefficient,
                slip_regularisation_m_s: r.friction_regularisation_m_s,
                // c_e = 1 dissipates nothing: the elastic law, without the contact memory.
                hysteresis: (r.hysteresis_restitution < 1.0)
                    .then_some(Hysteresis { restitution: r.hysteresis_restitution }),
                penetration_limit_m: r.penetration_limit_m,
            },
            modal_penetration_m: r.modal_penetration_m,
        })
    } else {
        None
    };

    let [gyroscopic_lpr, gyroscopic_hpr] = global.gyroscopic.map(SparseBuilder::build);
    Ok(Model {
        title: config.title.clone(),
        speed_ratio: config.speed_ratio,
        mass,
        stiffness,
        damping,
        gyroscopic_lpr,
        gyroscopic_hpr,
        dofs,
        nodes,
        rotors: infos,
        disks,
        rub,
        unbalance_torque: config.dynamics.unbalance_torque,
    })
}

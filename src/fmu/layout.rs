//! What the FMU's variables are of: the rotors, the disks, the rub sections and the supports of a
//! rotor, by name. The variable table is built from the layout of the rotor the FMU was packaged
//! with; a rotor file loaded at initialization must have the same layout (the same things by name,
//! in any order), else its outputs would not be the ones the master reads.

use crate::config::{NormalLaw, RotorConfig, RotorId, RubKind};
use crate::model::Model;

/// A disk of the layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Disk {
    pub name: String,
    /// The rotor it is on in the rotor the layout was taken from (for descriptions: a disk may move to
    /// the other rotor and still be the same disk).
    pub rotor: RotorId,
}

/// A rub section of the layout.
#[derive(Debug, Clone, PartialEq)]
pub struct RubSection {
    pub name: String,
    pub kind: RubKind,
    /// The rotors it acts on, LPR first: both for a rotor–rotor section, its rotor for a
    /// rotor–stator one.
    pub rotors: Vec<RotorId>,
    /// A rotor–stator section's flexible casing ring.
    pub casing: bool,
    /// Liu's law (which has a coating modulus).
    pub liu: bool,
}

impl RubSection {
    /// How the section reads in a message.
    fn describe(&self) -> String {
        let rotors: Vec<&str> = self.rotors.iter().map(|r| r.name()).collect();
        format!(
            "{} ({}, {}{}, {})",
            self.name,
            match self.kind {
                RubKind::RotorRotor => "rotor–rotor",
                RubKind::RotorStator => "rotor–stator",
            },
            rotors.join(" and "),
            if self.casing { ", flexible casing" } else { "" },
            if self.liu { "Liu's law" } else { "a law without a coating modulus" }
        )
    }
}

/// What a support is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SupportKind {
    /// A linear support: a bearing (to ground or its pedestal), a pedestal, an inter-shaft bearing,
    /// a casing ring.
    Linear,
    /// A bearing's squeeze-film damper (`<bearing>-damper`), in parallel with the bearing.
    Damper,
}

/// A support of the layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    pub name: String,
    pub kind: SupportKind,
}

/// The layout of a rotor.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub rotors: Vec<RotorId>,
    /// Front to rear (by axial position, the LPR's first where two share one).
    pub disks: Vec<Disk>,
    /// In the rotor file's order.
    pub rubs: Vec<RubSection>,
    /// The linear supports in the model's order (bearings and their pedestals, inter-shaft bearings,
    /// casing rings), then the squeeze-film dampers.
    pub supports: Vec<Support>,
}

impl Layout {
    /// The layout of `model`, built from `config`.
    pub fn of(config: &RotorConfig, model: &Model) -> Layout {
        let mut disks: Vec<(f64, Disk)> = model
            .disks
            .iter()
            .map(|d| (model.nodes[d.node].z_m, Disk { name: d.name.clone(), rotor: d.rotor }))
            .collect();
        disks.sort_by(|(za, a), (zb, b)| za.total_cmp(zb).then(a.rotor.cmp(&b.rotor)));
        let rubs = model
            .rubs
            .iter()
            .map(|site| {
                let rub = (0..config.rub.len())
                    .find(|&i| config.rub_name(i) == site.name)
                    .map(|i| &config.rub[i])
                    .expect("every rub site comes from a section of its rotor file");
                let mut rotors: Vec<RotorId> =
                    [Some(site.inner_rotor), site.outer_rotor].into_iter().flatten().collect();
                rotors.sort();
                RubSection {
                    name: site.name.clone(),
                    kind: site.kind,
                    rotors,
                    casing: site.kind == RubKind::RotorStator && site.outer_node.is_some(),
                    liu: rub.normal_law == NormalLaw::Liu,
                }
            })
            .collect();
        Layout {
            rotors: model.rotors.iter().map(|r| r.id).collect(),
            disks: disks.into_iter().map(|(_, d)| d).collect(),
            rubs,
            supports: model
                .supports
                .iter()
                .map(|s| Support { name: s.name.clone(), kind: SupportKind::Linear })
                .chain(
                    model.dampers.iter().map(|d| Support { name: d.name.clone(), kind: SupportKind::Damper }),
                )
                .collect(),
        }
    }

    /// What `other` (a rotor file's layout) lacks of this one and has besides; `None` when they are
    /// the same.
    pub fn difference(&self, other: &Layout) -> Option<String> {
        let mut differences = Vec::new();
        if self.rotors != other.rotors {
            let count = |rotors: &[RotorId]| match rotors.len() {
                1 => "one (LPR)",
                _ => "two (LPR and HPR)",
            };
            differences.push(format!(
                "rotors: the rotor file has {}, the FMU's variables are of {}",
                count(&other.rotors),
                count(&self.rotors)
            ));
        }
        let names = |disks: &[Disk]| disks.iter().map(|d| d.name.clone()).collect::<Vec<_>>();
        compare("disks", &names(&self.disks), &names(&other.disks), &mut differences);
        let sections = |rubs: &[RubSection]| rubs.iter().map(RubSection::describe).collect::<Vec<_>>();
        compare("rub sections", &sections(&self.rubs), &sections(&other.rubs), &mut differences);
        let supports = |supports: &[Support]| supports.iter().map(|s| s.name.clone()).collect::<Vec<_>>();
        compare("supports", &supports(&self.supports), &supports(&other.supports), &mut differences);
        (!differences.is_empty()).then(|| differences.join("; "))
    }
}

/// Notes the entries of one kind that only one side has.
fn compare(what: &str, fmu: &[String], file: &[String], differences: &mut Vec<String>) {
    let only = |a: &[String], b: &[String]| a.iter().filter(|x| !b.contains(x)).cloned().collect::<Vec<_>>();
    let (missing, extra) = (only(fmu, file), only(file, fmu));
    let mut parts = Vec::new();
    if !missing.is_empty() {
        parts.push(format!("lacks {}", missing.join(", ")));
    }
    if !extra.is_empty() {
        parts.push(format!("has {}, which the FMU has no variables for", extra.join(", ")));
    }
    if !parts.is_empty() {
        differences.push(format!("{what}: the rotor file {}", parts.join(" and ")));
    }
}

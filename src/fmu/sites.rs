//! Where each output of the FMU's table is read in a built model: the table names disks, rub
//! sections and supports by their index in its [`Layout`]; the model of the rotor file loaded may
//! list them in another order, so each is found by name once, when the model is built.

use super::layout::{Layout, SupportKind};
use super::vr::Body;
use crate::model::{Dof, Model};

/// The free DOFs of x, y, θz of a node (`None`: constrained, or not a DOF of that node kind).
pub type Motion = [Option<usize>; 3];

/// A rub section of the table in the model.
#[derive(Debug, Clone)]
pub struct RubSite {
    /// Its index in `model.rubs`.
    pub index: usize,
    /// Its node on each body, as the table's rub outputs name them.
    pub bodies: Vec<(Body, Motion)>,
}

/// A support of the table in the model.
#[derive(Debug, Clone)]
pub struct SupportSite {
    pub kind: SupportKind,
    /// Its index in `model.supports` (a linear support) or `model.dampers` (a damper).
    pub index: usize,
    /// x and y of its first node, and of its second (`None`: ground).
    pub first: [Option<usize>; 2],
    pub second: Option<[Option<usize>; 2]>,
}

/// The table's disks, rub sections and supports in one model.
#[derive(Debug, Clone)]
pub struct Sites {
    pub disks: Vec<Motion>,
    pub rubs: Vec<RubSite>,
    pub supports: Vec<SupportSite>,
}

fn motion(model: &Model, node: usize) -> Motion {
    [Dof::X, Dof::Y, Dof::ThetaZ].map(|dof| model.free_dof(node, dof))
}

fn lateral(model: &Model, node: usize) -> [Option<usize>; 2] {
    [Dof::X, Dof::Y].map(|dof| model.free_dof(node, dof))
}

fn find<T>(items: &[T], name: &str, name_of: impl Fn(&T) -> &str, what: &str) -> Result<usize, String> {
    items
        .iter()
        .position(|item| name_of(item) == name)
        .ok_or_else(|| format!("the model has no {what} {name}"))
}

impl Sites {
    /// The sites of `layout`'s entries in `model` (whose layout was checked to be the same).
    pub fn resolve(layout: &Layout, model: &Model) -> Result<Sites, String> {
        let disks = layout
            .disks
            .iter()
            .map(|d| {
                let k = find(&model.disks, &d.name, |s| &s.name, "disk")?;
                Ok(motion(model, model.disks[k].node))
            })
            .collect::<Result<_, String>>()?;
        let rubs = layout
            .rubs
            .iter()
            .map(|section| {
                let index = find(&model.rubs, &section.name, |s| &s.name, "rub section")?;
                let site = &model.rubs[index];
                let mut bodies = vec![(Body::Rotor(site.inner_rotor), motion(model, site.inner_node))];
                match (site.outer_rotor, site.outer_node) {
                    (Some(rotor), Some(node)) => bodies.push((Body::Rotor(rotor), motion(model, node))),
                    (None, Some(node)) => bodies.push((Body::Casing, motion(model, node))),
                    _ => {}
                }
                Ok(RubSite { index, bodies })
            })
            .collect::<Result<_, String>>()?;
        let supports = layout
            .supports
            .iter()
            .map(|support| {
                let (index, (a, b)) = match support.kind {
                    SupportKind::Linear => {
                        let index = find(&model.supports, &support.name, |s| &s.name, "support")?;
                        (index, model.supports[index].nodes)
                    }
                    SupportKind::Damper => {
                        let index = find(&model.dampers, &support.name, |d| &d.name, "squeeze-film damper")?;
                        (index, model.dampers[index].nodes)
                    }
                };
                let (first, second) = (lateral(model, a), b.map(|b| lateral(model, b)));
                Ok(SupportSite { kind: support.kind, index, first, second })
            })
            .collect::<Result<_, String>>()?;
        Ok(Sites { disks, rubs, supports })
    }
}

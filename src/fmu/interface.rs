//! The FMU's interface for one rotor: its layout, its variable table and its model description,
//! made by [`RotorInterface::new`] both when the FMU is packaged (the model description it ships) and
//! at fmi2Instantiate (the table it serves), from the same rotor file, so the two cannot drift.
//!
//! At fmi2Instantiate the library makes the interface of every rotor file in the FMU's `resources/`
//! (and of the built-in default rotor, when `resources/` has no `default.toml`) and serves the one
//! whose model description has the GUID the master gives: the description names that file as the
//! rotor_file parameter's start value.

use super::layout::Layout;
use super::rotor_file;
use super::variables::{Entry, Meaning, UNITS, entries};
use crate::config::{RotorConfig, RotorId};
use crate::fmi::model_description::Description;
use crate::fmi::variables::{Table, ValueRef};
use crate::fmi::{Candidate, ModelInfo};
use crate::model::Model;
use std::path::Path;

/// The interface of an FMU packaged with one rotor file.
#[derive(Debug, Clone)]
pub struct RotorInterface {
    description: Description,
    layout: Layout,
    /// What each variable stands for, in the order of the description's variables.
    meanings: Vec<Meaning>,
}

/// The model's facts; the description names the rotor's title.
fn info(rotor: &RotorConfig) -> ModelInfo {
    let what = "Timoshenko FE, coupled bending-torsion, rub contact with Coulomb friction, Newmark-beta";
    ModelInfo {
        model_name: "rubsim".into(),
        model_identifier: "rubsim".into(),
        description: if rotor.title.is_empty() {
            format!("Aero-engine rotor with rub-impact: {what}")
        } else {
            format!("{}: {what}", rotor.title)
        },
        author: "rubsim".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        generation_tool: concat!("rubsim ", env!("CARGO_PKG_VERSION")).into(),
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 1e-4,
    }
}

impl RotorInterface {
    /// The interface of `rotor`, shipped in `resources/` as `rotor_file`.
    pub fn new(rotor: &RotorConfig, rotor_file: &str) -> Result<RotorInterface, String> {
        rotor_file::check_name(rotor_file).map_err(|m| format!("the rotor file's name {m}"))?;
        let model = Model::new(rotor).map_err(|e| e.to_string())?;
        let layout = Layout::of(rotor, &model);
        let entries = entries(rotor, &layout, rotor_file)?;
        let meanings = entries.iter().map(|e| e.meaning.clone()).collect();
        let table = Table::new(entries.into_iter().map(|e: Entry| e.variable).collect()).map_err(|m| {
            format!("the rotor's variables clash: {m} (rename a disk, rub section or support)")
        })?;
        Ok(RotorInterface { description: Description::new(info(rotor), &UNITS, table), layout, meanings })
    }

    /// The interface of the default rotor, as `scripts/build-fmu` packages it.
    pub fn default_rotor() -> RotorInterface {
        RotorInterface::new(&RotorConfig::default_rotor(), rotor_file::DEFAULT_NAME)
            .expect("the default rotor has an interface")
    }

    pub fn description(&self) -> &Description {
        &self.description
    }

    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// What the variable `vr` stands for.
    pub fn meaning(&self, vr: ValueRef) -> Option<&Meaning> {
        self.description.table.index_of(vr).map(|index| &self.meanings[index])
    }

    /// Whether the rotor has an HPR (and the FMU its speed input and ratio).
    pub fn has_hpr(&self) -> bool {
        self.layout.rotors.contains(&RotorId::Hpr)
    }

    /// The interfaces of the rotor files an FMU's `resources` hold, as fmi2Instantiate tries them.
    pub fn candidates(resources: Option<&Path>) -> Vec<Candidate<RotorInterface>> {
        let mut names: Vec<String> = resources
            .and_then(|dir| std::fs::read_dir(dir).ok())
            .into_iter()
            .flatten()
            .filter_map(|entry| entry.ok()?.file_name().into_string().ok())
            .filter(|name| name.ends_with(".toml"))
            .collect();
        names.sort();
        if !names.iter().any(|n| n == rotor_file::DEFAULT_NAME) {
            names.push(rotor_file::DEFAULT_NAME.into());
        }
        names
            .into_iter()
            .map(|name| match rotor_file::load(resources, &name) {
                Ok((rotor, source)) => Candidate { source, interface: RotorInterface::new(&rotor, &name) },
                Err(reason) => Candidate { source: name, interface: Err(reason) },
            })
            .collect()
    }
}

//! The paper's modal study in one call: each rotor alone without rub (Campbell per shaft), and the coupled
//! dual rotor with the rub treated as a linear spring; the unbalance excitation crossings of each.

use super::campbell::{CampbellDiagram, CampbellSettings, campbell};
use super::critical::{Crossing, crossings};
use crate::config::{RotorConfig, RotorId};
use crate::model::Model;
use crate::solve::modal::{ModalOptions, ModalProblem};

/// One Campbell case of the study.
#[derive(Debug, Clone)]
pub struct CampbellCase {
    /// File-name friendly key: "lpr_alone", "hpr_alone", "coupled_rub".
    pub key: &'static str,
    /// Human-readable description.
    pub name: String,
    /// Rub spring used, N/m (0 for the single rotors).
    pub rub_spring_n_m: f64,
    pub diagram: CampbellDiagram,
    /// Crossings with the excitation lines that apply (the rotor's own; both when coupled).
    pub crossings: Vec<Crossing>,
}

/// Runs the three cases. `rub_spring_n_m = None` takes the Liu tangent stiffness at the configured
/// modal penetration.
pub fn campbell_study(
    config: &RotorConfig,
    settings: &CampbellSettings,
    damped: bool,
    rub_spring_n_m: Option<f64>,
) -> Result<Vec<CampbellCase>, crate::Error> {
    let coupled = Model::new(config)?;
    let rub_spring = match rub_spring_n_m {
        Some(k) => k,
        None => coupled.rub.as_ref().expect("both rotors").modal_spring_n_m(),
    };
    let cases = [
        ("lpr_alone", "LPR alone, no rub".to_string(), Model::single_rotor(config, RotorId::Lpr)?, 0.0),
        ("hpr_alone", "HPR alone, no rub".to_string(), Model::single_rotor(config, RotorId::Hpr)?, 0.0),
        ("coupled_rub", format!("coupled, rub spring {rub_spring:.3e} N/m"), coupled, rub_spring),
    ];
    let mut study = Vec::new();
    for (key, name, model, spring) in cases {
        let options = ModalOptions { damped, rub_spring_n_m: spring };
        let diagram = campbell(&model, settings, &options)?;
        let problem = ModalProblem::new(&model, &options)?;
        let mut found = Vec::new();
        for rotor in RotorId::BOTH.into_iter().filter(|&r| model.has_rotor(r)) {
            found.extend(crossings(&problem, &diagram, rotor)?);
        }
        study.push(CampbellCase { key, name, rub_spring_n_m: spring, diagram, crossings: found });
    }
    Ok(study)
}

//! The paper's modal study in one call: each rotor alone without rub (Campbell per shaft), and the coupled
//! dual rotor with the rub treated as a linear spring; the unbalance excitation crossings of each.

use super::campbell::{CampbellDiagram, CampbellSettings, campbell_with_progress};
use super::critical::{Bracket, Crossing, brackets, crossing_in};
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
    campbell_study_with_progress(config, settings, damped, rub_spring_n_m, &|_, _| {})
}

/// [`campbell_study`], calling `progress(done, total)` after each grid speed and each refined
/// crossing. The total grows as each case's grid shows how many crossings it has to refine.
pub fn campbell_study_with_progress(
    config: &RotorConfig,
    settings: &CampbellSettings,
    damped: bool,
    rub_spring_n_m: Option<f64>,
    progress: &(dyn Fn(usize, usize) + Sync),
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
    let grid = settings.speeds_rpm.len();
    let mut total = cases.len() * grid;
    let mut done = 0;
    let mut study = Vec::new();
    for (key, name, model, spring) in cases {
        let options = ModalOptions { damped, rub_spring_n_m: spring };
        let diagram =
            campbell_with_progress(&model, settings, &options, &|speeds, _| progress(done + speeds, total))?;
        done += grid;
        let problem = ModalProblem::new(&model, &options)?;
        let found: Vec<Bracket> = RotorId::BOTH
            .into_iter()
            .filter(|&r| model.has_rotor(r))
            .flat_map(|rotor| brackets(&diagram, rotor))
            .collect();
        total += found.len();
        let mut refined = Vec::with_capacity(found.len());
        for bracket in &found {
            refined.push(crossing_in(&problem, diagram.speed_ratio, bracket)?);
            done += 1;
            progress(done, total);
        }
        // Per exciting rotor, ascending in speed (the order `crossings` gives).
        refined.sort_by(|a, b| {
            (a.excitation.index().cmp(&b.excitation.index()))
                .then(a.lpr_speed_rpm.total_cmp(&b.lpr_speed_rpm))
        });
        study.push(CampbellCase { key, name, rub_spring_n_m: spring, diagram, crossings: refined });
    }
    Ok(study)
}

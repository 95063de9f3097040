//! The paper's modal study in one call: each rotor alone without rub (Campbell per shaft), and the coupled
//! rotor with every rub section treated as a linear spring; the unbalance excitation crossings of each.

use super::campbell::{CampbellDiagram, CampbellSettings, campbell_with_progress};
use super::critical::{Bracket, Crossing, brackets, crossing_in};
use crate::config::{RotorConfig, RotorId};
use crate::model::Model;
use crate::solve::modal::{EigenMethod, ModalOptions, ModalProblem};

/// One Campbell case of the study.
#[derive(Debug, Clone)]
pub struct CampbellCase {
    /// File-name friendly key: "lpr_alone", "hpr_alone", "coupled" or "coupled_rub" (a single rotor:
    /// "lpr_alone" and "lpr_rub").
    pub key: &'static str,
    /// Human-readable description.
    pub name: String,
    /// The rub springs used, N/m, one per rub section (empty without).
    pub rub_springs_n_m: Vec<f64>,
    pub diagram: CampbellDiagram,
    /// Crossings with the excitation lines that apply (the rotor's own; both when coupled).
    pub crossings: Vec<Crossing>,
}

/// Runs the cases: each rotor alone without rub, and the whole rotor with every rub section as a
/// linear spring (the inter-shaft bearings always coupling the rotors). `rub_spring_n_m = None`
/// takes each section's tangent stiffness at its modal penetration.
pub fn campbell_study(
    config: &RotorConfig,
    settings: &CampbellSettings,
    damped: bool,
    rub_spring_n_m: Option<f64>,
) -> Result<Vec<CampbellCase>, crate::Error> {
    campbell_study_with_progress(config, settings, damped, rub_spring_n_m, EigenMethod::Auto, &|_, _| {})
}

/// The springs of the rub sections for a case description.
pub fn springs_text(springs_n_m: &[f64]) -> String {
    let mut distinct: Vec<String> = springs_n_m.iter().map(|k| format!("{k:.3e}")).collect();
    distinct.dedup();
    match distinct.as_slice() {
        [one] if springs_n_m.len() == 1 => format!("rub spring {one} N/m"),
        [one] => format!("rub springs {one} N/m"),
        _ => format!("rub springs {} N/m", distinct.join(", ")),
    }
}

/// [`campbell_study`] by the eigensolver `method`, calling `progress(done, total)` after each grid
/// speed and each refined crossing. The total grows as each case's grid shows how many crossings it
/// has to refine.
pub fn campbell_study_with_progress(
    config: &RotorConfig,
    settings: &CampbellSettings,
    damped: bool,
    rub_spring_n_m: Option<f64>,
    method: EigenMethod,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<CampbellCase>, crate::Error> {
    let whole = Model::new(config)?;
    let with_rub = ModalOptions { method, ..ModalOptions::with_rub_springs(&whole, damped, rub_spring_n_m) };
    let without_rub = ModalOptions { method, ..ModalOptions::without_rub(damped) };
    let mut cases: Vec<(&'static str, String, Model, ModalOptions)> = Vec::new();
    if config.hpr.is_some() {
        cases.push((
            "lpr_alone",
            "LPR alone, no rub".into(),
            Model::single_rotor(config, RotorId::Lpr)?,
            without_rub.clone(),
        ));
        cases.push((
            "hpr_alone",
            "HPR alone, no rub".into(),
            Model::single_rotor(config, RotorId::Hpr)?,
            without_rub.clone(),
        ));
        let linked = if config.inter_shaft_bearings.is_empty() { "" } else { " with inter-shaft bearings" };
        // Inter-shaft bearings couple the rotors with or without rub: that case too, without.
        if whole.rubs.is_empty() || !linked.is_empty() {
            let without = without_rub.clone();
            cases.push(("coupled", format!("coupled{linked}, no rub"), whole.clone(), without));
        }
        if !whole.rubs.is_empty() {
            let name = format!("coupled{linked}, {}", springs_text(&with_rub.rub_springs_n_m));
            cases.push(("coupled_rub", name, whole, with_rub));
        }
    } else {
        let without = without_rub;
        if !whole.rubs.is_empty() {
            let name = format!("LPR, {}", springs_text(&with_rub.rub_springs_n_m));
            cases.push(("lpr_alone", "LPR, no rub".into(), whole.clone(), without));
            cases.push(("lpr_rub", name, whole, with_rub));
        } else {
            cases.push(("lpr_alone", "LPR, no rub".into(), whole, without));
        }
    }
    let grid = settings.speeds_rpm.len();
    let mut total = cases.len() * grid;
    let mut done = 0;
    let mut study = Vec::new();
    for (key, name, model, options) in cases {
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
        let rub_springs_n_m = options.rub_springs_n_m.clone();
        study.push(CampbellCase { key, name, rub_springs_n_m, diagram, crossings: refined });
    }
    Ok(study)
}

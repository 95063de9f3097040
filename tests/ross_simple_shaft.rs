//! The ROSS simple-shaft case of tests/data/ross_simple_shaft.json (ross-rotordynamics 3.1.0): a 1 m,
//! 50 mm steel shaft in 20 Timoshenko elements with a mid-span disk on two 1e9 N/m bearings, torsion
//! free. Natural frequencies at 0 and 6000 rpm within 0.1 %, whirl directions, forward branches rising
//! with speed, and the 1× critical speeds.

mod common;

use common::Shaft;
use rubsim::analysis::campbell::{CampbellSettings, campbell};
use rubsim::analysis::critical::crossings;
use rubsim::config::RotorId;
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::modal::{ModalOptions, ModalProblem, ModeKind, Whirl};
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("data/ross_simple_shaft.json")).expect("reference JSON")
}

fn model(data: &Value) -> Model {
    let case = &data["simple_shaft"];
    let material = &case["material"];
    let disk = &case["disk"];
    let shaft = Shaft {
        length_m: 1.0,
        diameter_m: 0.05,
        elements: 20,
        youngs_modulus_pa: material["E"].as_f64().unwrap(),
        density_kg_m3: material["rho"].as_f64().unwrap(),
        poisson_ratio: material["nu"].as_f64().unwrap(),
    };
    let extra = format!(
        "[[lpr.disks]]\nnode = {}\nmass_kg = {}\ndiametral_inertia_kg_m2 = {}\npolar_inertia_kg_m2 = {}\n\
         [[lpr.bearings]]\nnode = 1\nstiffness_xx_n_m = 1e9\nstiffness_yy_n_m = 1e9\n\
         [[lpr.bearings]]\nnode = 21\nstiffness_xx_n_m = 1e9\nstiffness_yy_n_m = 1e9\n\
         [lpr.drive]\nnode = 1\nkind = \"free\"\n",
        disk["node"].as_u64().unwrap() + 1,
        disk["m"].as_f64().unwrap(),
        disk["Id"].as_f64().unwrap(),
        disk["Ip"].as_f64().unwrap(),
    );
    Model::single_rotor(&shaft.config(&extra), RotorId::Lpr).unwrap()
}

/// ROSS modes of one type: (frequency Hz, whirl label).
fn ross_modes(data: &Value, key: &str, kind: &str) -> Vec<(f64, String)> {
    data["simple_shaft"][key]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["type"] == kind)
        .map(|m| (m["f_hz"].as_f64().unwrap(), m["whirl"].as_str().unwrap().to_string()))
        .collect()
}

#[test]
fn natural_frequencies_at_0_and_6000_rpm_agree_with_ross() {
    let data = reference();
    let model = model(&data);
    assert_eq!(model.dof_count(), 21 * 5, "torsion free: no DOF removed");
    let problem = ModalProblem::new(&model, &ModalOptions::default()).unwrap();

    for (rpm, key) in [(0.0, "modes_0rpm"), (6000.0, "modes_6000rpm")] {
        let ours = problem.modes(rpm_to_rad_s(rpm)).unwrap().modes;
        for (kind, ours_kind) in [("lateral", ModeKind::Lateral), ("torsional", ModeKind::Torsional)] {
            let theirs = ross_modes(&data, key, kind);
            let mine: Vec<_> = ours.iter().filter(|m| m.kind() == ours_kind).take(theirs.len()).collect();
            assert_eq!(mine.len(), theirs.len(), "{rpm} rpm {kind}: mode count");
            for (m, (f, whirl)) in mine.iter().zip(&theirs) {
                let error = m.frequency_hz / f - 1.0;
                assert!(error.abs() < 1e-3, "{rpm} rpm {kind}: {} Hz vs ROSS {f} Hz", m.frequency_hz);
                // ROSS's forward is +x → +y, the LPR's spin sense.
                let expected = match whirl.as_str() {
                    "forward" => Some(Whirl::Forward),
                    "backward" => Some(Whirl::Backward),
                    _ => None,
                };
                if let Some(expected) = expected {
                    assert_eq!(m.whirl_for(RotorId::Lpr), expected, "{rpm} rpm: whirl of the {f} Hz mode");
                }
            }
        }
    }
}

#[test]
fn forward_branches_rise_and_backward_branches_fall_with_speed() {
    let data = reference();
    let model = model(&data);
    let problem = ModalProblem::new(&model, &ModalOptions::default()).unwrap();
    let at_rest = problem.modes(0.0).unwrap().modes;
    let spinning = problem.modes(rpm_to_rad_s(6000.0)).unwrap().modes;
    let lateral = |modes: &[rubsim::solve::modal::Mode]| -> Vec<_> {
        modes
            .iter()
            .filter(|m| m.kind() == ModeKind::Lateral)
            .map(|m| (m.frequency_hz, m.whirl_for(RotorId::Lpr)))
            .collect()
    };
    let (rest, spin) = (lateral(&at_rest), lateral(&spinning));
    // Lateral modes come in degenerate pairs at rest; at speed each pair splits into BW below, FW above.
    for pair in 0..4 {
        let f0 = rest[2 * pair].0;
        let (low, high) = (spin[2 * pair], spin[2 * pair + 1]);
        assert_eq!((low.1, high.1), (Whirl::Backward, Whirl::Forward), "pair {pair} at 6000 rpm");
        assert!(high.0 > f0 && low.0 < f0, "pair {pair}: FW {} and BW {} around {f0} Hz", high.0, low.0);
    }
}

#[test]
fn critical_speeds_agree_with_ross() {
    let data = reference();
    let model = model(&data);
    let options = ModalOptions::default();
    let problem = ModalProblem::new(&model, &options).unwrap();
    let mut settings = CampbellSettings::new(0.0, 42_000.0, 43);
    settings.max_frequency_hz = 800.0;
    let diagram = campbell(&model, &settings, &options).unwrap();
    let found: Vec<_> = crossings(&problem, &diagram, RotorId::Lpr)
        .unwrap()
        .into_iter()
        .filter(|c| c.mode.kind == ModeKind::Lateral)
        .collect();

    let reference = &data["simple_shaft"]["ross_run_critical_speed_rpm"];
    let speeds = reference["wd"].as_array().unwrap();
    let whirls = reference["whirl"].as_array().unwrap();
    assert_eq!(found.len(), speeds.len(), "lateral 1× crossings up to 42000 rpm: {found:#?}");
    for ((c, rpm), whirl) in found.iter().zip(speeds).zip(whirls) {
        let rpm = rpm.as_f64().unwrap();
        assert!((c.lpr_speed_rpm / rpm - 1.0).abs() < 1e-3, "{} rpm vs ROSS {rpm} rpm", c.lpr_speed_rpm);
        let forward = whirl.as_str().unwrap() == "Forward";
        assert_eq!(c.is_critical(), forward, "{rpm} rpm: forward crossings are the critical speeds");
    }
}

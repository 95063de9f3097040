//! Cross-coupled, speed-dependent and pedestal bearings and inter-shaft bearings against ROSS 3.1.0:
//! the damped lateral eigenvalues at several speeds and the critical speeds, within 1e-6.
//!
//! Peer-software reference data: tests/data/ross_topology.json, written by scripts/ross/topology.py
//! (ROSS 3.1.0 from the rotor files in tests/data/topology/; how each ROSS model is built, and the
//! checks it passed, are in scripts/ross/README.md).

use rubsim::analysis::campbell::CampbellSettings;
use rubsim::analysis::study::campbell_study;
use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::modal::{ModalOptions, ModalProblem, ModeKind};
use serde_json::Value;

const TOLERANCE: f64 = 1e-6;

fn reference() -> Value {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ross_topology.json"))
        .expect("the ROSS reference data");
    serde_json::from_str(&text).unwrap()
}

fn rotor(case: &Value) -> RotorConfig {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(case["rotor_file"].as_str().unwrap());
    RotorConfig::from_file(&path).unwrap()
}

/// Every case's damped lateral eigenvalues at every listed speed, up to the reference's cutoff.
#[test]
fn eigenvalues_agree_with_ross() {
    let data = reference();
    let max_hz = data["max_frequency_hz"].as_f64().unwrap();
    let cases = data["cases"].as_object().unwrap();
    assert_eq!(cases.len(), 5);
    for (name, case) in cases {
        let config = rotor(case);
        let model = Model::new(&config).unwrap();
        let problem = ModalProblem::new(&model, &ModalOptions::without_rub(true)).unwrap();
        let speeds = case["speeds"].as_array().unwrap();
        assert!(speeds.len() >= 2, "{name}");
        for at in speeds {
            let rpm = at["lpr_speed_rpm"].as_f64().unwrap();
            let expected: Vec<(f64, f64)> = at["eigenvalues_rad_s"]
                .as_array()
                .unwrap()
                .iter()
                .map(|e| (e[0].as_f64().unwrap(), e[1].as_f64().unwrap()))
                .collect();
            let ours: Vec<(f64, f64)> = problem
                .modes(rpm_to_rad_s(rpm))
                .unwrap()
                .modes
                .iter()
                .filter(|m| m.kind() == ModeKind::Lateral && m.frequency_hz <= max_hz)
                .map(|m| (m.eigenvalue.re, m.eigenvalue.im))
                .collect();
            assert_eq!(ours.len(), expected.len(), "{name} at {rpm} rpm: {ours:?}\nROSS {expected:?}");
            for (k, (a, b)) in ours.iter().zip(&expected).enumerate() {
                let modulus = b.0.hypot(b.1);
                let error = (a.0 - b.0).hypot(a.1 - b.1) / modulus;
                assert!(error < TOLERANCE, "{name} at {rpm} rpm, mode {k}: {a:?} vs ROSS {b:?} ({error:e})");
            }
        }
    }
}

/// The forward critical speeds of each rotor's unbalance, the bearing tables following the speed.
#[test]
fn critical_speeds_agree_with_ross() {
    let data = reference();
    let settings = CampbellSettings::new(0.0, data["critical_speed_max_rpm"].as_f64().unwrap(), 121);
    for (name, case) in data["cases"].as_object().unwrap() {
        let config = rotor(case);
        let study = campbell_study(&config, &settings, true, None).unwrap();
        // The whole rotor without rub: the single rotor, or the two coupled by their bearing.
        let key = if config.hpr.is_some() { "coupled" } else { "lpr_alone" };
        let whole = study.iter().find(|c| c.key == key).unwrap_or_else(|| panic!("{name}: no case {key}"));
        let expected = case["critical_speeds"].as_array().unwrap();
        assert!(!expected.is_empty(), "{name}");
        for critical in expected {
            let excitation = match critical["excitation"].as_str().unwrap() {
                "lpr" => RotorId::Lpr,
                _ => RotorId::Hpr,
            };
            let rpm = critical["lpr_speed_rpm"].as_f64().unwrap();
            let ours = whole
                .crossings
                .iter()
                .filter(|c| c.excitation == excitation && c.is_critical())
                .map(|c| c.lpr_speed_rpm)
                .min_by(|a, b| (a - rpm).abs().total_cmp(&(b - rpm).abs()))
                .unwrap_or_else(|| panic!("{name}: no {excitation} critical speed"));
            assert!(
                (ours / rpm - 1.0).abs() < TOLERANCE,
                "{name}, {excitation} unbalance: {ours} rpm vs ROSS {rpm} rpm"
            );
        }
        // And no critical speed of ours that ROSS does not have. At a speed ratio of 1 both rotors'
        // unbalance lines are one line, which ROSS (one speed for the whole rotor) calls the LPR's.
        let one_line = config.hpr.is_some() && config.speed_ratio() == 1.0;
        for critical in whole.crossings.iter().filter(|c| c.is_critical()) {
            let found = expected.iter().any(|e| {
                let excitation = if e["excitation"] == "lpr" { RotorId::Lpr } else { RotorId::Hpr };
                let rpm = e["lpr_speed_rpm"].as_f64().unwrap();
                (one_line || excitation == critical.excitation)
                    && (critical.lpr_speed_rpm / rpm - 1.0).abs() < TOLERANCE
            });
            assert!(
                found,
                "{name}: our {} critical speed at {} rpm is not among ROSS's",
                critical.excitation, critical.lpr_speed_rpm
            );
        }
    }
}

//! The default dual rotor (rotors/default.toml) against an independent reference (a numpy
//! implementation written for the project's specification, its values quoted below): per-rotor and coupled frequencies, whirl
//! senses in counter-rotation, and the critical speeds without and with the rub spring. The reference
//! values are printed to 0.1 Hz and 1 rpm; the tolerances allow that rounding (0.2 %), inside the 1 %
//! the issue asks for.

use rubsim::analysis::campbell::CampbellSettings;
use rubsim::analysis::critical::Crossing;
use rubsim::analysis::study::{CampbellCase, campbell_study};
use rubsim::config::{RotorConfig, RotorId};
use rubsim::model::Model;
use rubsim::rpm_to_rad_s;
use rubsim::solve::modal::{ModalOptions, ModalProblem, Mode, ModeKind, Whirl};

const TOLERANCE: f64 = 2e-3;

fn assert_near(what: &str, ours: f64, reference: f64) {
    assert!((ours / reference - 1.0).abs() < TOLERANCE, "{what}: {ours:.2} vs reference {reference}");
}

fn modes(model: &Model, rub_spring_n_m: f64, lpr_rpm: f64) -> Vec<Mode> {
    let rub_springs_n_m =
        if rub_spring_n_m == 0.0 { Vec::new() } else { vec![rub_spring_n_m; model.rubs.len()] };
    let problem =
        ModalProblem::new(model, &ModalOptions { damped: false, rub_springs_n_m, ..Default::default() })
            .unwrap();
    problem.modes(rpm_to_rad_s(lpr_rpm)).unwrap().modes
}

/// Frequencies of one kind, with each degenerate lateral pair at rest listed once.
fn distinct(modes: &[Mode], kind: ModeKind) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for m in modes.iter().filter(|m| m.kind() == kind) {
        if out.last().is_none_or(|last| (m.frequency_hz / last - 1.0).abs() > 1e-6) {
            out.push(m.frequency_hz);
        }
    }
    out
}

#[test]
fn each_rotor_alone_at_rest() {
    let rotor = RotorConfig::default_rotor();
    let lpr = modes(&Model::single_rotor(&rotor, RotorId::Lpr).unwrap(), 0.0, 0.0);
    for (ours, reference) in distinct(&lpr, ModeKind::Lateral).iter().zip([53.0, 127.4, 260.4, 385.3]) {
        assert_near("LPR bending at rest", *ours, reference);
    }
    for (ours, reference) in distinct(&lpr, ModeKind::Torsional).iter().zip([76.1, 207.2]) {
        assert_near("LPR torsion", *ours, reference);
    }
    let hpr = modes(&Model::single_rotor(&rotor, RotorId::Hpr).unwrap(), 0.0, 0.0);
    for (ours, reference) in distinct(&hpr, ModeKind::Lateral).iter().zip([98.7, 183.4, 822.0]) {
        assert_near("HPR bending at rest", *ours, reference);
    }
    assert_near("HPR torsion", distinct(&hpr, ModeKind::Torsional)[0], 411.8);
}

/// (frequency, whirl relative to `rotor`'s spin) of the first lateral modes.
fn lateral_with_whirl(modes: &[Mode], rotor: RotorId, count: usize) -> Vec<(f64, Whirl)> {
    modes
        .iter()
        .filter(|m| m.kind() == ModeKind::Lateral)
        .take(count)
        .map(|m| (m.frequency_hz, m.whirl_for(rotor)))
        .collect()
}

#[test]
fn gyroscopic_splitting_of_each_rotor() {
    use Whirl::{Backward as BW, Forward as FW};
    let rotor = RotorConfig::default_rotor();
    let lpr_model = Model::single_rotor(&rotor, RotorId::Lpr).unwrap();
    // The reference: LPR at 5000 rpm 48.1 BW / 57.8 FW, 126.8 / 127.9, 238.2 / 282.5;
    // at 10000 rpm 43.4 BW / 62.3 FW.
    let at_5000 = lateral_with_whirl(&modes(&lpr_model, 0.0, 5000.0), RotorId::Lpr, 6);
    let expected = [(48.1, BW), (57.8, FW), (126.8, BW), (127.9, FW), (238.2, BW), (282.5, FW)];
    for ((f, whirl), (reference, sense)) in at_5000.iter().zip(expected) {
        assert_near("LPR at 5000 rpm", *f, reference);
        assert_eq!(*whirl, sense, "LPR at 5000 rpm, {f:.1} Hz");
    }
    let at_10000 = lateral_with_whirl(&modes(&lpr_model, 0.0, 10000.0), RotorId::Lpr, 2);
    assert_near("LPR 1 BW at 10000 rpm", at_10000[0].0, 43.4);
    assert_near("LPR 1 FW at 10000 rpm", at_10000[1].0, 62.3);

    // HPR at 5000 rpm of its own spin: 90.2 BW / 107.9 FW, 183.3 / 183.5. It spins about −z, so its
    // forward modes whirl about −z.
    let hpr_model = Model::single_rotor(&rotor, RotorId::Hpr).unwrap();
    let hpr_modes = modes(&hpr_model, 0.0, 5000.0 / rotor.speed_ratio().abs());
    let at_5000 = lateral_with_whirl(&hpr_modes, RotorId::Hpr, 4);
    for ((f, whirl), (reference, sense)) in
        at_5000.iter().zip([(90.2, BW), (107.9, FW), (183.3, BW), (183.5, FW)])
    {
        assert_near("HPR at 5000 rpm", *f, reference);
        assert_eq!(*whirl, sense, "HPR at 5000 rpm, {f:.1} Hz");
    }
    let forward = hpr_modes.iter().find(|m| m.whirl_for(RotorId::Hpr) == FW).unwrap();
    assert!(
        forward.whirl_index[1] < -0.99,
        "HPR forward whirl is about −z: index {}",
        forward.whirl_index[1]
    );
}

#[test]
fn coupled_without_rub_spring_is_the_two_rotors_side_by_side() {
    // Below 2 kHz (the modes a 50 mm mesh resolves; the solver favours the low modes' precision).
    let rotor = RotorConfig::default_rotor();
    let below = |modes: Vec<Mode>| -> Vec<f64> {
        modes.iter().map(|m| m.frequency_hz).filter(|&f| f < 2000.0).collect()
    };
    for rpm in [0.0, 6000.0] {
        let coupled = below(modes(&Model::new(&rotor).unwrap(), 0.0, rpm));
        let mut separate: Vec<f64> = RotorId::BOTH
            .iter()
            .flat_map(|&r| below(modes(&Model::single_rotor(&rotor, r).unwrap(), 0.0, rpm)))
            .collect();
        separate.sort_by(f64::total_cmp);
        assert_eq!(coupled.len(), separate.len());
        for (a, b) in coupled.iter().zip(&separate) {
            assert!((a / b - 1.0).abs() < 1e-9, "{rpm} rpm: coupled {a} Hz vs separate {b} Hz");
        }
    }
}

#[test]
fn coupled_with_rub_spring_at_rest() {
    // k_r = 5e7 N/m between L15 and H8: 82.4, 115.4, 160.9, 243.9, 335.8 Hz; torsion unchanged.
    let rotor = RotorConfig::default_rotor();
    let coupled = modes(&Model::new(&rotor).unwrap(), 5e7, 0.0);
    for (ours, reference) in
        distinct(&coupled, ModeKind::Lateral).iter().zip([82.4, 115.4, 160.9, 243.9, 335.8])
    {
        assert_near("coupled bending with rub spring", *ours, reference);
    }
    for (ours, reference) in distinct(&coupled, ModeKind::Torsional).iter().zip([76.1, 207.2, 411.8]) {
        assert_near("torsion with rub spring", *ours, reference);
    }
}

fn critical(case: &CampbellCase, excitation: RotorId) -> Vec<&Crossing> {
    case.crossings.iter().filter(|c| c.excitation == excitation && c.is_critical()).collect()
}

#[test]
fn critical_speeds_without_and_with_rub_spring() {
    let rotor = RotorConfig::default_rotor();
    let settings = CampbellSettings::new(0.0, 12_000.0, 61);
    let study = campbell_study(&rotor, &settings, false, Some(5e7)).unwrap();
    let case = |key: &str| study.iter().find(|c| c.key == key).unwrap();
    let speeds =
        |crossings: Vec<&Crossing>| -> Vec<f64> { crossings.iter().map(|c| c.lpr_speed_rpm).collect() };

    let lpr_alone = speeds(critical(case("lpr_alone"), RotorId::Lpr));
    let hpr_alone = speeds(critical(case("hpr_alone"), RotorId::Hpr));
    let coupled = case("coupled_rub");
    let lpr_excited = speeds(critical(coupled, RotorId::Lpr));
    let hpr_excited = speeds(critical(coupled, RotorId::Hpr));
    for (name, ours, reference) in [
        ("LPR alone, LPR unbalance", &lpr_alone, vec![3374.0, 7686.0]),
        ("HPR alone, HPR unbalance", &hpr_alone, vec![5557.0, 9183.0]),
        ("rub spring, LPR unbalance", &lpr_excited, vec![4774.0, 6756.0, 9571.0]),
        ("rub spring, HPR unbalance", &hpr_excited, vec![4181.0, 6005.0, 8143.0, 10661.0]),
    ] {
        assert_eq!(ours.len(), reference.len(), "{name}: {ours:?} vs {reference:?}");
        for (o, r) in ours.iter().zip(&reference) {
            assert_near(name, *o, *r);
        }
    }

    // The paper's finding: rubbing raises the critical speeds. The first LPR critical rises from 3374
    // to 4774 rpm; the HPR-dominated one (the only HPR-excited crossing with most energy in the HPR)
    // from 5557 to 8143 rpm.
    assert!(lpr_excited[0] > lpr_alone[0] * 1.3);
    let hpr_dominated: Vec<_> = critical(coupled, RotorId::Hpr)
        .into_iter()
        .filter(|c| c.mode.dominant_rotor == RotorId::Hpr)
        .collect();
    assert_eq!(hpr_dominated.len(), 1);
    assert_near("HPR-dominated critical with rub", hpr_dominated[0].lpr_speed_rpm, 8143.0);
    assert!(hpr_dominated[0].lpr_speed_rpm > hpr_alone[0] * 1.4);
}

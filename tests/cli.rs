//! The `rubsim` program end to end: it writes the tables and pictures it promises, and bad input gives
//! a non-zero exit with a message naming the field.

use std::path::PathBuf;
use std::process::Command;

fn rubsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rubsim-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn campbell_writes_tables_and_pictures() {
    let out = scratch_dir("campbell");
    let run = rubsim()
        .args(["campbell", "--max-rpm", "10000", "--points", "21", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(stdout.contains("3373.8"), "LPR first critical speed in the summary:\n{stdout}");

    let table = std::fs::read_to_string(out.join("campbell.csv")).unwrap();
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "case");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    for case in ["lpr_alone", "hpr_alone", "coupled_rub"] {
        assert!(rows.iter().any(|r| r[0] == case), "{case} rows");
        let svg = std::fs::read_to_string(out.join(format!("campbell_{case}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("LPR speed (rpm)") && svg.contains("critical speed"));
    }
    let critical = std::fs::read_to_string(out.join("critical_speeds.csv")).unwrap();
    assert!(critical.lines().filter(|l| l.contains(",true,")).count() >= 6);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn modes_writes_shapes() {
    let out = scratch_dir("modes");
    let run =
        rubsim().args(["modes", "--speed-rpm", "3000", "--count", "4", "--out"]).arg(&out).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let table = std::fs::read_to_string(out.join("modes_3000rpm.csv")).unwrap();
    // 4 modes × 30 nodes, plus the header.
    assert_eq!(table.lines().count(), 1 + 4 * 30);
    assert!(
        std::fs::read_to_string(out.join("modes_3000rpm.svg")).unwrap().contains("Mode shapes at 3000 rpm")
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_rotor_file_is_reported_with_the_field() {
    let dir = scratch_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    let text = rubsim::config::DEFAULT_ROTOR_TOML.replacen(
        "outer_diameter_m = 0.040",
        "outer_diameter_m = -0.040",
        1,
    );
    std::fs::write(&file, text).unwrap();
    let run = rubsim().args(["campbell", "--config"]).arg(&file).arg("--out").arg(&dir).output().unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("lpr.sections[0].outer_diameter_m: must lie in [1e-4, 10], got -0.04"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn config_prints_a_file_that_reads_back() {
    let run = rubsim().arg("config").output().unwrap();
    assert!(run.status.success());
    let printed = String::from_utf8(run.stdout).unwrap();
    assert_eq!(
        rubsim::config::RotorConfig::from_toml_str(&printed).unwrap(),
        rubsim::config::RotorConfig::default_rotor()
    );
}

#[test]
fn help_explains_every_command() {
    let run = rubsim().arg("--help").output().unwrap();
    let help = String::from_utf8(run.stdout).unwrap();
    for command in ["campbell", "modes", "simulate", "sweep", "study", "bench", "config"] {
        assert!(help.contains(command), "{help}");
    }
}

#[test]
fn simulate_writes_the_time_history_and_picture() {
    let out = scratch_dir("simulate");
    let run = rubsim()
        .args([
            "simulate",
            "--speed-rpm",
            "5600",
            "--duration-s",
            "0.1",
            "--set",
            "rub.friction_coefficient=0.15",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(stdout.contains("µs/step") && stdout.contains("rub section"), "{stdout}");
    let table = std::fs::read_to_string(out.join("response.csv")).unwrap();
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    for column in
        ["time_s", "D4_x_m", "D4_theta_z_rad", "rub_normal_force_n", "rub_lpr_torque_n_m", "rub_contact"]
    {
        assert!(header.contains(&column), "{column} in {header:?}");
    }
    // 0.1 s at 512 steps per revolution, every 8th step kept.
    let rows = table.lines().count() - 1;
    let steps = (0.1f64 / (60.0 / 5600.0 / 512.0)).ceil() as usize;
    assert_eq!(rows, steps / 8);
    let poincare = std::fs::read_to_string(out.join("poincare.csv")).unwrap();
    assert_eq!(poincare.lines().count() - 1, (0.1 * 5600.0 / 60.0) as usize, "one sample per revolution");
    assert!(std::fs::read_to_string(out.join("response.svg")).unwrap().contains("Poincaré map"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn simulate_records_the_nodes_asked_for() {
    let out = scratch_dir("watch");
    let run = rubsim()
        .args(["simulate", "--duration-s", "0.01", "--watch", "D4,L10,H5,rub_hpr", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let table = std::fs::read_to_string(out.join("response.csv")).unwrap();
    let header = table.lines().next().unwrap();
    for column in ["D4_x_m", "L10_theta_z_rad", "H5_y_m", "rub_hpr_H8_x_m"] {
        assert!(header.contains(column), "{column} in {header}");
    }
    assert!(!header.contains("D1_x_m"));
    let bad = rubsim().args(["simulate", "--watch", "L99"]).output().unwrap();
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no node or disk named \"L99\""));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn simulate_on_the_reduced_model_reads_interior_nodes_back_through_the_basis() {
    // --set integrator.reduction=craig_bampton: L10 is interior to the reduction (not a disk or rub
    // node), so its response comes from T p; it follows the full model's through 40 ms at 5600 rpm.
    let column = |set: Option<&str>, name: &str| -> Vec<f64> {
        let out = scratch_dir(&format!("reduced-{}", set.is_some()));
        let mut command = rubsim();
        command.args(["simulate", "--speed-rpm", "5600", "--duration-s", "0.04", "--watch", "L10,D4"]);
        command.args(["--node", "L10"]);
        if let Some(set) = set {
            command.args(["--set", set]);
        }
        let run = command.arg("--out").arg(&out).output().unwrap();
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let table = std::fs::read_to_string(out.join("response.csv")).unwrap();
        let mut lines = table.lines();
        let index = lines.next().unwrap().split(',').position(|c| c == name).unwrap();
        let values = lines.map(|l| l.split(',').nth(index).unwrap().parse().unwrap()).collect();
        let _ = std::fs::remove_dir_all(&out);
        values
    };
    for name in ["L10_x_m", "L10_y_m"] {
        let full = column(None, name);
        let reduced = column(Some("integrator.reduction=craig_bampton"), name);
        assert_eq!(full.len(), reduced.len());
        let size = full.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let deviation = full.iter().zip(&reduced).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        // Measured: 4.4e-4 (x) and 5.8e-4 (y) of the 40 µm orbit.
        assert!(size > 1e-5 && deviation < 3e-3 * size, "{name}: {deviation:e} of {size:e}");
    }
}

#[test]
fn simulate_rejects_bad_options() {
    for args in [
        vec!["simulate", "--dt", "-1e-5"],
        vec!["simulate", "--run-up", "0:3000,oops"],
        vec!["simulate", "--node", "D9"],
        vec!["simulate", "--set", "rub.clearance_m=-1"],
    ] {
        let run = rubsim().args(&args).output().unwrap();
        assert!(!run.status.success(), "{args:?} must fail");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
    }
}

#[test]
fn sweep_writes_summary_and_pictures() {
    let out = scratch_dir("sweep");
    let run = rubsim()
        .args([
            "sweep",
            "--min-rpm",
            "5000",
            "--max-rpm",
            "5600",
            "--points",
            "2",
            "--transient-revs",
            "10",
            "--record-revs",
            "10",
        ])
        .args(["--steps-per-rev", "256", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary = std::fs::read_to_string(out.join("sweep_summary.csv")).unwrap();
    // Two speeds, up and down.
    assert_eq!(summary.lines().count(), 1 + 4);
    for name in ["bifurcation.svg", "rub_map.svg", "waterfall.svg", "sweep_poincare.csv", "waterfall.csv"] {
        assert!(out.join(name).exists(), "{name}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn study_runs_every_case_and_writes_one_summary() {
    let out = scratch_dir("study");
    let run = rubsim()
        .args(["study", "--friction", "0.1,0.2", "--coating-modulus-pa", "1e10", "--min-rpm", "5000"])
        .args(["--max-rpm", "5600", "--points", "2", "--transient-revs", "10", "--record-revs", "10"])
        .args(["--steps-per-rev", "256", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary = std::fs::read_to_string(out.join("study_summary.csv")).unwrap();
    // Two cases (run in parallel), two speeds each, up and down, in the order of the arguments.
    let rows: Vec<&str> = summary.lines().skip(1).collect();
    assert_eq!(rows.len(), 2 * 4, "{summary}");
    assert!(rows[..4].iter().all(|r| r.starts_with("\"μ = 0.1,")), "{summary}");
    assert!(rows[4..].iter().all(|r| r.starts_with("\"μ = 0.2,")), "{summary}");
    for case in ["mu0.1_E1e10", "mu0.2_E1e10"] {
        assert!(out.join(case).join("rub_map.svg").exists(), "{case}");
    }
    assert!(out.join("study_rub_map.svg").exists());
    let _ = std::fs::remove_dir_all(&out);
}

//! The `rubsim` program end to end: it writes the tables and pictures it promises, and bad input gives
//! a non-zero exit with a message naming the field.

use std::path::{Path, PathBuf};
use std::process::Command;

fn rubsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rubsim-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The width and height of a PNG, from its header (IHDR, the first chunk).
fn png_size(png: &[u8]) -> Option<(u32, u32)> {
    let be = |at: usize| Some(u32::from_be_bytes(png.get(at..at + 4)?.try_into().ok()?));
    let header = png.starts_with(b"\x89PNG\r\n\x1a\n") && png.get(12..16) == Some(b"IHDR");
    header.then_some((be(16)?, be(20)?))
}

/// The displayed width and height of an SVG: its root's `width` and `height`.
fn svg_size(svg: &str) -> Option<(u32, u32)> {
    let attribute = |name: &str| svg.split(&format!(" {name}=\"")).nth(1)?.split('"').next()?.parse().ok();
    Some((attribute("width")?, attribute("height")?))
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
        // Beside it, the PNG at twice the SVG's displayed size.
        let png = std::fs::read(out.join(format!("campbell_{case}.png"))).unwrap();
        assert_eq!(png_size(&png), svg_size(&svg).map(|(w, h)| (2 * w, 2 * h)), "campbell_{case}.png");
    }
    let critical = std::fs::read_to_string(out.join("critical_speeds.csv")).unwrap();
    assert!(critical.lines().filter(|l| l.contains(",true,")).count() >= 6);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn unbalance_writes_tables_and_pictures() {
    let out = scratch_dir("unbalance");
    let run = rubsim()
        .args([
            "unbalance",
            "--max-rpm",
            "7000",
            "--points",
            "141",
            "--operating-rpm",
            "4500:6500",
            "--probe",
            "L10",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    // The LPR's first critical speed with its factor and margin, in the summary.
    assert!(
        stdout.contains("1×LPR   3374.8 rpm") && stdout.contains("below the operating range"),
        "{stdout}"
    );
    for case in ["no_rub", "rub_springs"] {
        let table = std::fs::read_to_string(out.join(format!("unbalance_{case}.csv"))).unwrap();
        let mut lines = table.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert!(rows.iter().all(|r| r.len() == header.len()), "{case}");
        // Per speed, 2 lines × 10 probes (4 disks, the rub section, 4 bearings, L10): the 141 grid
        // speeds (every 50 rpm) and the ones added across the resonances, increasing.
        let mut speeds: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
        speeds.dedup();
        assert_eq!(rows.len(), speeds.len() * 2 * 10, "{case}");
        assert!(speeds.windows(2).all(|w| w[0] < w[1]), "{case}: speeds increase");
        assert!((0..141).all(|k| speeds.contains(&(50.0 * k as f64))), "{case}: every grid speed");
        assert!(speeds.len() > 141 + 40, "{case}: speeds added across the resonances ({})", speeds.len());
        assert!(rows.iter().any(|r| r[3] == "L10"));
        // Numeric columns parse as numbers (empty only for the phase of a zero amplitude).
        let amplitude = header.iter().position(|h| *h == "semi_major_m").unwrap();
        assert!(rows.iter().all(|r| r[amplitude].parse::<f64>().is_ok()));
        for name in [format!("bode_{case}.svg"), format!("polar_{case}.svg")] {
            let svg = std::fs::read_to_string(out.join(&name)).unwrap();
            assert!(svg.starts_with("<svg") && svg.contains("D1"), "{name}");
        }
        assert!(out.join(format!("unbalance_forces_{case}.csv")).exists());
        assert!(out.join(format!("unbalance_combined_{case}.csv")).exists());
    }
    let peaks = std::fs::read_to_string(out.join("unbalance_peaks.csv")).unwrap();
    let first = peaks
        .lines()
        .find(|l| l.starts_with("no_rub,lpr,D1,"))
        .unwrap_or_else(|| panic!("the D1 peak of the LPR line:\n{peaks}"));
    let fields: Vec<&str> = first.split(',').collect();
    assert_eq!(fields.len(), peaks.lines().next().unwrap().split(',').count());
    let speed: f64 = fields[3].parse().unwrap();
    assert!((speed - 3374.0).abs() < 5.0, "{first}");
    assert_eq!(fields[9], "below");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn unbalance_refuses_bad_options() {
    let out = scratch_dir("unbalance-bad");
    for (args, message) in [
        (vec!["--operating-rpm", "6500:4500"], "--operating-rpm 6500:4500"),
        (vec!["--operating-rpm", "4500"], "expected MIN:MAX"),
        (vec!["--points", "2"], "--points"),
        (vec!["--probe", "Q7"], "--probe"),
        (
            vec![
                "--set",
                "lpr.disks[0].unbalance_kg_m=0",
                "--set",
                "lpr.disks[1].unbalance_kg_m=0",
                "--set",
                "hpr.disks[0].unbalance_kg_m=0",
                "--set",
                "hpr.disks[1].unbalance_kg_m=0",
            ],
            "no disk has an unbalance",
        ),
    ] {
        let run = rubsim().arg("unbalance").args(&args).arg("--out").arg(&out).output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && stderr.contains(message), "{args:?}: {stderr}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn static_writes_tables_and_picture() {
    let out = scratch_dir("static");
    let run = rubsim().args(["static", "--load", "D4:0,-100", "--out"]).arg(&out).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(stdout.contains("largest sag") && stdout.contains("rub section rub"), "{stdout}");
    let reactions = std::fs::read_to_string(out.join("static_reactions.csv")).unwrap();
    // The four bearings carry the weight and the 100 N load.
    let carried: f64 =
        reactions.lines().skip(1).map(|l| l.split(',').nth(4).unwrap().parse::<f64>().unwrap()).sum();
    let weight: f64 = stdout.split("weight ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!((carried - weight - 100.0).abs() < 0.1, "{carried} vs {weight} + 100");
    for (name, columns) in [("static_nodes.csv", 8), ("static_elements.csv", 9), ("static_rubs.csv", 7)] {
        let table = std::fs::read_to_string(out.join(name)).unwrap();
        assert!(table.lines().all(|l| l.split(',').count() == columns), "{name}");
        assert!(table.lines().count() > 1, "{name}");
    }
    assert!(std::fs::read_to_string(out.join("static.svg")).unwrap().contains("bending moment"));
    for (args, message) in [
        (vec!["--gravity-direction", "0,0"], "must not be 0,0"),
        (vec!["--gravity-direction", "down"], "expected two numbers"),
        (vec!["--load", "Q9:0,1"], "--load Q9:0,1"),
        (vec!["--load", "D4"], "expected NODE:FX,FY"),
        (vec!["--gravity-m-s2", "-1"], "--gravity-m-s2"),
    ] {
        let run = rubsim().arg("static").args(&args).arg("--out").arg(&out).output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && stderr.contains(message), "{args:?}: {stderr}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn stability_finds_the_onset_and_writes_the_map() {
    let out = scratch_dir("stability");
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/topology/cross_coupled.toml");
    let run = rubsim()
        .args(["stability", "--config", file, "--max-rpm", "6000", "--points", "13", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(stdout.contains("onset of instability at 2476.5 rpm"), "{stdout}");
    let onset = std::fs::read_to_string(out.join("stability_onset.csv")).unwrap();
    let lines: Vec<&str> = onset.lines().collect();
    assert_eq!(lines.len(), 2, "{onset}");
    assert_eq!(lines[0].split(',').count(), lines[1].split(',').count());
    let table = std::fs::read_to_string(out.join("stability.csv")).unwrap();
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let column = header.iter().position(|h| *h == "log_decrement").unwrap();
    assert!(table.lines().skip(1).any(|l| l.split(',').nth(column).unwrap().parse::<f64>().unwrap() < 0.0));
    assert!(
        std::fs::read_to_string(out.join("stability_no_rub.svg")).unwrap().contains("onset of instability")
    );
    let run = rubsim().args(["stability", "--max-frequency-hz", "0", "--out"]).arg(&out).output().unwrap();
    assert!(!run.status.success() && String::from_utf8_lossy(&run.stderr).contains("--max-frequency-hz"));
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
    // The lateral modes' whirl in 3-D: every one with a panel, the torsional first mode without.
    let orbits = std::fs::read_to_string(out.join("modes_3000rpm_orbits.svg")).unwrap();
    let lateral = table.lines().skip(1).filter(|l| l.contains(",lateral,")).count() / 30;
    assert!(lateral >= 2 && orbits.matches("Hz, ").count() == lateral, "{lateral} lateral modes");
    assert!(!orbits.contains("torsional"));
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
    for command in
        ["campbell", "modes", "unbalance", "static", "simulate", "sweep", "study", "bench", "config"]
    {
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
    // 0.1 s at 512 steps per revolution, every 8th step kept from 0.05 s on: the first half of a run
    // from rest at a constant speed is its transient, left out by default.
    let rows = csv_rows(&table);
    let dt = 60.0 / 5600.0 / 512.0;
    let (steps, first) = ((0.1f64 / dt).ceil() as usize, (0.05f64 / dt).ceil() as usize);
    assert_eq!(rows.len(), steps / 8 - (first - 1) / 8);
    assert!(number(&rows[0], "time_s") >= 0.05, "{:?}", rows[0]);
    let poincare = std::fs::read_to_string(out.join("poincare.csv")).unwrap();
    let revolution = 60.0 / 5600.0;
    let samples = (0.1f64 / revolution).floor() - (0.05f64 / revolution).ceil() + 1.0;
    assert_eq!(poincare.lines().count() - 1, samples as usize, "one sample per revolution");
    assert!(std::fs::read_to_string(out.join("response.svg")).unwrap().contains("Poincaré map"));
    let _ = std::fs::remove_dir_all(&out);
}

/// A run-up is tracked by simulate itself and by `track` from its response.csv alike.
#[test]
fn simulate_tracks_a_run_up_and_track_reads_the_history_back() {
    let out = scratch_dir("run-up");
    let opened = "rub.clearance_m=0.01";
    let args = [
        "simulate",
        "--run-up",
        "0:3000,0.6:3600",
        "--duration-s",
        "0.6",
        "--steps-per-rev",
        "128",
        "--set",
        opened,
    ];
    let (stdout, _) = succeed_into(&out, &args);
    assert!(stdout.contains("1×LPR: ") && stdout.contains("1×HPR: "), "{stdout}");
    let again = scratch_dir("track");
    let history = out.join("response.csv");
    let (stdout, _) = succeed_into(&again, &["track", history.to_str().unwrap(), "--set", opened]);
    assert!(stdout.contains("tracked ") && stdout.contains("1×LPR: "), "{stdout}");
    let [simulated, tracked] =
        [&out, &again].map(|dir| csv_rows(&std::fs::read_to_string(dir.join("tracking.csv")).unwrap()));
    // 0.6 s from 3000 rpm is 32.9 LPR revolutions: windows of 10 every 2, and a row per line and probe
    // (4 disks, 2 rub nodes, the rub section).
    assert_eq!(simulated.len(), 12 * 2 * 7);
    assert_eq!(tracked.len(), simulated.len());
    for (a, b) in simulated.iter().zip(&tracked) {
        assert_eq!((&a["line"], &a["probe"]), (&b["line"], &b["probe"]));
        if number(a, "linear_semi_major_m") == 0.0 {
            continue; // a line the linear system does not carry to the probe: fit noise either way
        }
        for column in ["lpr_speed_rpm", "semi_major_m", "linear_semi_major_m"] {
            let (x, y) = (number(a, column), number(b, column));
            assert!((x - y).abs() <= 1e-6 * x.abs().max(1e-12), "{column}: {x} against {y}");
        }
        // The phase too: the angles read back from the CSV keep the tracked lines' sense.
        let lag = (number(a, "x_phase_lag_deg") - number(b, "x_phase_lag_deg")).rem_euclid(360.0);
        assert!(lag.min(360.0 - lag) < 1e-3, "{a:?} against {b:?}");
    }
    for dir in ["tracking.svg"].map(|f| again.join(f)) {
        assert!(std::fs::read_to_string(dir).unwrap().contains("1×HPR: tracked"));
    }
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&again);
}

/// `track` refuses a file it cannot track, naming what is wrong, before writing anything.
#[test]
fn track_refuses_what_it_cannot_read() {
    let dir = scratch_dir("track-input");
    std::fs::create_dir_all(&dir).unwrap();
    let file = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let no_angle = file("no_angle.csv", "\"time\",\"D1_x\",\"D1_y\"\n0,0,0\n");
    assert!(refused(&["track", &no_angle]).contains("no LPR angle column"));
    let no_hpr = file("no_hpr.csv", "time,lpr_angle,D1_x,D1_y\n0,0,0,0\n");
    assert!(refused(&["track", &no_hpr]).contains("no HPR angle column"));
    let no_node = file("no_node.csv", "time,lpr_angle,hpr_angle,B1_force_x,B1_force_y\n0,0,0,0,0\n");
    assert!(refused(&["track", &no_node]).contains("no node's x and y columns"));
    let text = file("text.csv", "time,lpr_angle,hpr_angle,D1_x,D1_y\n0,0,0,0,0\n1e-3,0.1,-0.12,abc,0\n");
    let message = refused(&["track", &text]);
    assert!(message.contains("line 3, column D1_x: `abc` is not a finite number"), "{message}");
    let short = file("short.csv", "time,lpr_angle,hpr_angle,D1_x,D1_y\n0,0,0,0,0\n1e-3,0.1,-0.12,0,0\n");
    assert!(refused(&["track", &short]).contains("fewer than one tracking window"));
    assert!(refused(&["track", &short, "--track-window-revs", "0"]).contains("--track-window-revs"));
    assert!(refused(&["track", dir.join("absent.csv").to_str().unwrap()]).contains("cannot read it"));
    let _ = std::fs::remove_dir_all(&dir);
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
        command.args(["simulate", "--speed-rpm", "5600", "--duration-s", "0.04", "--record-from-s", "0"]);
        command.args(["--watch", "L10,D4"]);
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
    // Two cases (run in parallel), two speeds each, up and down, in the order of the arguments; the
    // parameters as numbers, every row as long as the header.
    let rows = csv_rows(&summary);
    assert_eq!(rows.len(), 2 * 4, "{summary}");
    let width = summary.lines().next().unwrap().split(',').count();
    assert!(summary.lines().all(|l| l.split(',').count() == width), "{summary}");
    for (k, row) in rows.iter().enumerate() {
        let (folder, friction) = if k < 4 { ("mu0.1_E1e10", 0.1) } else { ("mu0.2_E1e10", 0.2) };
        assert_eq!(row["case"], folder);
        assert_eq!(number(row, "friction_coefficient"), friction);
        assert_eq!(number(row, "coating_modulus_pa"), 1e10);
        assert!([5000.0, 5600.0].contains(&number(row, "lpr_speed_rpm")), "{row:?}");
    }
    for case in ["mu0.1_E1e10", "mu0.2_E1e10"] {
        assert!(out.join(case).join("rub_map.svg").exists(), "{case}");
    }
    assert!(out.join("study_rub_map.svg").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// A study split for a cluster: its cases listed, a case out of range and a gather without results
/// refused, naming what is missing (scripts/study_dask.py runs the split on dask.distributed workers,
/// tests/cluster).
#[test]
fn a_study_lists_its_cases_and_refuses_what_it_cannot_run_or_gather() {
    let listed = rubsim()
        .args(["study", "--friction", "0.1,0.2", "--coating-modulus-pa", "1e10,5e10", "--list-cases"])
        .output()
        .unwrap();
    assert!(listed.status.success());
    let stdout = String::from_utf8_lossy(&listed.stdout);
    assert_eq!(
        stdout.lines().collect::<Vec<_>>(),
        ["0 mu0.1_E1e10", "1 mu0.1_E5e10", "2 mu0.2_E1e10", "3 mu0.2_E5e10"]
    );
    assert!(refused(&["study", "--case", "4"]).contains("--case 4: the study has 4 cases"));
    let empty = scratch_dir("gather");
    std::fs::create_dir_all(&empty).unwrap();
    let message = refused_into(&empty, &["study", "--gather"]);
    assert!(message.contains("sweep_result.postcard") && message.contains("--case"), "{message}");
    let _ = std::fs::remove_dir_all(&empty);
}

/// Runs `rubsim args --out out`, fails the test with both outputs unless it succeeds; returns
/// (stdout, stderr).
fn succeed_into(out: &Path, args: &[&str]) -> (String, String) {
    let run = rubsim().args(args).arg("--out").arg(out).output().unwrap();
    let [stdout, stderr] = [&run.stdout, &run.stderr].map(|o| String::from_utf8_lossy(o).into_owned());
    assert!(run.status.success(), "{args:?}: {stdout}{stderr}");
    (stdout, stderr)
}

/// The rows of a CSV table as (header → value) lookups.
fn csv_rows(table: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| header.iter().map(|h| h.to_string()).zip(l.split(',').map(String::from)).collect())
        .collect()
}

fn number(row: &std::collections::HashMap<String, String>, column: &str) -> f64 {
    row[column].parse().unwrap_or_else(|_| panic!("{column}: {:?}", row[column]))
}

#[test]
fn damped_modes_list_vibration_modes_and_the_overdamped_roots_apart() {
    // The coupled rotor with the 5e7 N/m rub spring at rest: first mode the LPR torsion at 76.1 Hz, first
    // bending 82.4 Hz (tests/default_rotor.rs); damping moves them by ~1e-4.
    let out = scratch_dir("damped-modes");
    let (stdout, _) = succeed_into(
        &out,
        &["modes", "--damped", "--speed-rpm", "0", "--rub-stiffness-n-m", "5e7", "--count", "20"],
    );
    let rows = csv_rows(&std::fs::read_to_string(out.join("modes_0rpm.csv")).unwrap());
    for row in &rows {
        assert!(number(row, "frequency_hz") > 10.0 && number(row, "damping_ratio") < 0.995, "{row:?}");
        let zeta = number(row, "damping_ratio");
        let delta = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
        // Both columns to 7 significant digits.
        assert!((number(row, "log_decrement") - delta).abs() <= 2e-6 * delta, "{row:?}");
    }
    assert!((number(&rows[0], "frequency_hz") / 76.1 - 1.0).abs() < 2e-3, "{:?}", rows[0]);
    let bending = rows.iter().find(|r| r["kind"] == "lateral").unwrap();
    assert!((number(bending, "frequency_hz") / 82.4 - 1.0).abs() < 2e-3, "{bending:?}");
    assert!(stdout.contains("log decrement"), "{stdout}");
    assert!(stdout.contains("overdamped roots (decay without vibrating, not modes): 228"), "{stdout}");
    let overdamped = csv_rows(&std::fs::read_to_string(out.join("modes_0rpm_overdamped.csv")).unwrap());
    assert_eq!(overdamped.len(), 228);
    assert!(overdamped.iter().all(|r| number(r, "decay_rate_1_s") > 1e4), "slower than 1/β = 11 111 1/s");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn damped_campbell_has_no_crossing_of_an_overdamped_root() {
    // Damping (1.5 % at the first LPR mode) moves the critical speeds by well under 1 %: the LPR alone's
    // first is 3373.8 rpm undamped (campbell_writes_tables_and_pictures).
    let out = scratch_dir("damped-campbell");
    let (stdout, _) = succeed_into(&out, &["campbell", "--damped", "--max-rpm", "10000", "--points", "21"]);
    let crossings = csv_rows(&std::fs::read_to_string(out.join("critical_speeds.csv")).unwrap());
    assert!(crossings.len() >= 6, "{crossings:?}");
    for c in &crossings {
        assert!(number(c, "lpr_speed_rpm") > 1000.0, "a crossing near 0 rpm: {c:?}");
        assert!(number(c, "frequency_hz") > 10.0 && number(c, "damping_ratio") < 0.995, "{c:?}");
    }
    let first = crossings.iter().find(|c| c["case"] == "lpr_alone" && c["critical"] == "true").unwrap();
    assert!((number(first, "lpr_speed_rpm") / 3373.8 - 1.0).abs() < 5e-3, "{first:?}");
    let branches = csv_rows(&std::fs::read_to_string(out.join("campbell.csv")).unwrap());
    assert!(branches.iter().all(|b| number(b, "damping_ratio") < 0.995 && number(b, "frequency_hz") > 10.0));
    assert!(stdout.contains("coupled, rub spring 4.723e7 N/m: overdamped roots (decay without vibrating, not modes): 228 at every speed"), "{stdout}");
    let overdamped = csv_rows(&std::fs::read_to_string(out.join("overdamped_roots.csv")).unwrap());
    assert_eq!(overdamped.len(), 3 * 21);
    let _ = std::fs::remove_dir_all(&out);
}

/// Runs `rubsim args` expecting a refusal before any computation and before --out is made: see
/// [`refused_into`].
fn refused(args: &[&str]) -> String {
    let out = scratch_dir(&format!("refused-{}", args.join("_").replace(['/', ' '], "")));
    let stderr = refused_into(&out, args);
    assert!(!out.exists(), "{args:?}: refused after creating --out");
    stderr
}

/// Runs `rubsim args --out out` expecting a refusal before any computation: fails the test if the
/// command succeeds or is still running after 30 s (accepted and computing); returns stderr.
fn refused_into(out: &Path, args: &[&str]) -> String {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let mut child = rubsim()
        .args(args)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{args:?} was accepted: still computing after 30 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
    assert!(!status.success(), "{args:?} must fail: {stderr}");
    assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
    stderr
}

#[test]
fn nonsense_options_are_refused_naming_the_option_and_the_reason() {
    for (args, message) in [
        (vec!["sweep", "--points", "0"], "--points 0: must be at least 1"),
        (vec!["campbell", "--points", "10001"], "--points 10001: at most 10000 speeds"),
        (vec!["unbalance", "--points", "1000000"], "--points 1000000: at most 10000 speeds"),
        (vec!["sweep", "--max-order", "17"], "--max-order 17: the spectra are sampled 32 times a revolution"),
        (
            vec!["sweep", "--points", "1", "--min-rpm", "5000", "--max-rpm", "6000"],
            "--points 1 runs one speed",
        ),
        (
            vec!["sweep", "--min-rpm", "5000", "--max-rpm", "5000"],
            "--min-rpm 5000 must be below --max-rpm 5000",
        ),
        (
            vec!["sweep", "--steps-per-rev", "1"],
            "--steps-per-rev 1: 1.0 time steps per LPR revolution; at least 32",
        ),
        (vec!["sweep", "--record-revs", "0"], "--record-revs 0: must be at least 1"),
        (vec!["simulate", "--steps-per-rev", "16", "--duration-s", "0.01"], "--steps-per-rev 16"),
        (
            vec!["simulate", "--dt", "1e-3", "--duration-s", "0.01"],
            "--dt 0.001: 10.7 time steps per LPR revolution",
        ),
        (vec!["simulate", "--record-every", "0"], "--record-every 0: must be at least 1"),
        (vec!["simulate", "--record-from-s", "2"], "--record-from-s 2: not before the end of the run"),
        (vec!["simulate", "--speed-rpm", "1e9"], "--speed-rpm 1000000000: above the 100000 rpm limit"),
        (
            vec!["simulate", "--run-up", "-1:3000,2:5000"],
            "--run-up `-1:3000`: times must be finite and not negative",
        ),
        (
            vec!["simulate", "--run-up", "0:3000,2:5000,1:6000"],
            "--run-up: times must increase, but 1 s follows 2 s",
        ),
        (
            vec!["simulate", "--run-up", "0:3000,1:nan"],
            "--run-up `1:nan`: the speed NaN: must be a finite number",
        ),
        // 90 000 rpm for 2000 s at 512 steps a revolution: 1.5e9 steps.
        (
            vec!["simulate", "--speed-rpm", "90000", "--duration-s", "2000"],
            "simulate would take about 1.536e9 time steps",
        ),
        (vec!["study", "--friction", "0.1,0.2,0.1"], "--friction 0.1: given twice"),
        (vec!["study", "--coating-modulus-pa", "1e10,1e10"], "--coating-modulus-pa 10000000000: given twice"),
        (
            vec!["study", "--points", "201", "--steps-per-rev", "1024"],
            "the study would take about 7.410e8 time steps",
        ),
        (vec!["campbell", "--points", "1"], "--points 1: must be at least 2"),
        (vec!["campbell", "--max-rpm", "2e5"], "--max-rpm 200000: above the 100000 rpm limit"),
        (vec!["campbell", "--max-frequency-hz", "nan"], "--max-frequency-hz NaN: must be a finite number"),
        (vec!["campbell", "--rub-stiffness-n-m", "inf"], "--rub-stiffness-n-m inf: must be a finite number"),
        (vec!["modes", "--count", "0"], "--count 0: must be at least 1"),
        (vec!["modes", "--rub-stiffness-n-m", "-1"], "--rub-stiffness-n-m -1: must not be negative"),
    ] {
        let stderr = refused(&args);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(stderr.contains("--max-steps") == message.contains("would take"), "{args:?}: {stderr}");
    }
}

#[test]
fn bench_refuses_nonsense_before_running() {
    // bench has no --out; refused() passes one, which clap refuses, so run it directly.
    for (args, message) in [
        (vec!["bench", "--sweep-points", "1"], "--sweep-points 1: must be at least 2"),
        (vec!["bench", "--dt", "1e-3"], "--dt 0.001: 10.7 time steps per LPR revolution"),
        (vec!["bench", "--speed-rpm", "inf"], "--speed-rpm inf: must be a finite number"),
        (vec!["bench", "--sweep-steps-per-rev", "8"], "--sweep-steps-per-rev 8"),
        (vec!["bench", "--steps", "1000000000"], "bench would take about 8.010e9 time steps"),
    ] {
        let run = rubsim().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}

#[test]
fn coarse_time_steps_are_warned_but_run() {
    let out = scratch_dir("coarse");
    let (_, stderr) = succeed_into(&out, &["simulate", "--steps-per-rev", "64", "--duration-s", "0.01"]);
    assert!(
        stderr.contains("warning: --steps-per-rev 64: 64 time steps per LPR revolution is coarse"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn messages_name_the_option_at_fault() {
    // Each used to blame something else: "give --dt when the LPR does not turn", "--run-up: speed
    // profile times and speeds must be finite", or clap's "unexpected argument '-5000'".
    let stderr = refused(&["simulate", "--steps-per-rev", "0"]);
    assert!(stderr.contains("--steps-per-rev 0:") && !stderr.contains("does not turn"), "{stderr}");
    let stderr = refused(&["simulate", "--speed-rpm", "inf"]);
    assert!(
        stderr.contains("--speed-rpm inf: must be a finite number") && !stderr.contains("--run-up"),
        "{stderr}"
    );
    let stderr = refused(&["simulate", "--dt", "-1e-5"]);
    assert!(stderr.contains("--dt -0.00001: must be positive"), "{stderr}");
    let stderr = refused(&["campbell", "--min-rpm", "-100"]);
    assert!(stderr.contains("--min-rpm -100: must not be negative"), "{stderr}");
    let stderr = refused(&["simulate", "--speed-rpm", "0"]);
    assert!(stderr.contains("the LPR does not turn (speed 0)") && stderr.contains("--dt"), "{stderr}");

    // A negative speed is a speed: the LPR spins about −z.
    let out = scratch_dir("negative-speed");
    succeed_into(&out, &["simulate", "--speed-rpm", "-5000", "--duration-s", "0.05", "--record-from-s", "0"]);
    let poincare = std::fs::read_to_string(out.join("poincare.csv")).unwrap();
    assert_eq!(poincare.lines().count() - 1, 4, "one sample per revolution turning backwards");
    let (stdout, _) = succeed_into(&out, &["modes", "--speed-rpm", "-5000", "--count", "2"]);
    assert!(stdout.contains("Mode shapes at -5000 rpm"), "{stdout}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_bad_out_is_refused_before_any_computation() {
    // The default sweep computes for minutes: a refusal within refused()'s 30 s comes before it.
    let dir = scratch_dir("bad-out");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    for command in ["sweep", "study", "campbell", "modes", "simulate"] {
        let stderr = refused_into(&file, &[command]);
        assert!(
            stderr.contains(&format!("--out {}: is a file, not a directory", file.display())),
            "{stderr}"
        );
    }
    let below_a_file = file.join("results");
    let stderr = refused_into(&below_a_file, &["sweep"]);
    assert!(
        stderr.contains(&format!("--out {}: cannot create the directory", below_a_file.display())),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn progress_in_a_log_is_plain_lines_and_a_summary() {
    // stderr is a pipe here, as in CI: no carriage-return line, at most a line a tenth and the summary,
    // for every command that computes for long (bench, campbell, modes had none).
    let out = scratch_dir("progress");
    let runs: [(&str, Vec<&str>); 5] = [
        (
            "sweep",
            vec![
                "sweep",
                "--points",
                "3",
                "--min-rpm",
                "5000",
                "--max-rpm",
                "5400",
                "--transient-revs",
                "5",
                "--record-revs",
                "5",
                "--steps-per-rev",
                "256",
            ],
        ),
        ("simulate", vec!["simulate", "--duration-s", "0.02"]),
        ("campbell", vec!["campbell", "--damped", "--max-rpm", "6000", "--points", "7"]),
        ("modes", vec!["modes", "--damped"]),
        ("bench", vec!["bench", "--steps", "2000", "--sweep-points", "2", "--sweep-revs", "5"]),
    ];
    for (label, args) in runs {
        let mut command = rubsim();
        command.args(&args);
        if label != "bench" {
            command.arg("--out").arg(&out);
        }
        let run = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(run.status.success(), "{args:?}: {stderr}");
        assert!(!stderr.contains('\r'), "{label}: a carriage return in a log: {stderr:?}");
        let lines: Vec<&str> = stderr.lines().collect();
        assert!(lines.len() <= 11, "{label}: {stderr}");
        assert!(
            lines.last().is_some_and(|l| l.starts_with(&format!("{label}: done in "))),
            "{label}: {stderr}"
        );
        for line in &lines[..lines.len() - 1] {
            assert!(line.starts_with(&format!("{label}: ")) && line.ends_with(" s left"), "{label}: {line}");
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_rotor_without_bearings_is_warned_about() {
    let dir = scratch_dir("no-bearings");
    std::fs::create_dir_all(&dir).unwrap();
    let mut rotor = rubsim::config::RotorConfig::default_rotor();
    rotor.hpr.as_mut().unwrap().bearings.clear();
    let file = dir.join("free.toml");
    std::fs::write(&file, rotor.to_toml_string()).unwrap();
    let run = rubsim().args(["config", "--config"]).arg(&file).output().unwrap();
    assert!(run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("warning: rotor file: hpr.bearings: none"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_friction_that_drives_the_rub_out_of_the_model_says_so() {
    // μ = 2 drives the default rotor into a backward whirl that rolls the seal millimetres deep in the
    // bore: the message says the response left the contact law and what to look at, not "reduce the
    // time step" (no time step helps).
    let dir = scratch_dir("friction");
    let run = rubsim()
        .args(["simulate", "--set", "rub.friction_coefficient=2", "--duration-s", "0.06", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("deeper than the 1.000e-3 m up to which the contact law holds"), "{stderr}");
    assert!(stderr.contains("friction coefficient"), "{stderr}");
    assert!(!stderr.contains("reduce the time step"), "{stderr}");
    // μ = 50 is refused before any computation.
    let run = rubsim()
        .args(["simulate", "--set", "rub.friction_coefficient=50", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("rub[0].friction_coefficient: must lie in [0, 2], got 50"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `rotors/<name>`.
fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors").join(name)
}

#[test]
fn the_example_rotors_run_every_analysis() {
    // (file, expected rub sections with their output names, the Campbell cases)
    let examples: [(&str, &[&str], &[&str]); 2] = [
        ("engine.toml", &["seal", "tip"], &["lpr_alone", "hpr_alone", "coupled", "coupled_rub"]),
        ("single_seal.toml", &["seal"], &["lpr_alone", "lpr_rub"]),
    ];
    for (file, sections, cases) in examples {
        let config = example(file);
        let out = scratch_dir(&format!("example-{file}"));
        let ok = |args: &[&str]| {
            let run =
                rubsim().args(args).arg("--config").arg(&config).arg("--out").arg(&out).output().unwrap();
            let (stdout, stderr) =
                (String::from_utf8_lossy(&run.stdout), String::from_utf8_lossy(&run.stderr));
            assert!(run.status.success(), "{file} {args:?}: {stdout}{stderr}");
            stdout.to_string()
        };
        ok(&["campbell", "--max-rpm", "8000", "--points", "17"]);
        for case in cases {
            assert!(out.join(format!("campbell_{case}.svg")).exists(), "{file}: campbell_{case}.svg");
        }
        let simulated = ok(&["simulate", "--speed-rpm", "5500", "--duration-s", "0.2"]);
        let header = std::fs::read_to_string(out.join("response.csv")).unwrap();
        let header = header.lines().next().unwrap();
        for section in sections {
            assert!(simulated.contains(&format!("rub section {section}:")), "{file}: {simulated}");
            assert!(header.contains(&format!("{section}_normal_force_n")), "{file}: {header}");
        }
        ok(&[
            "sweep",
            "--min-rpm",
            "5000",
            "--max-rpm",
            "5500",
            "--points",
            "2",
            "--transient-revs",
            "5",
            "--record-revs",
            "5",
        ]);
        let summary = std::fs::read_to_string(out.join("sweep_summary.csv")).unwrap();
        let rows: Vec<&str> = summary.lines().collect();
        assert_eq!(rows.len(), 1 + 2 * 2, "{file}: up and down at two speeds");
        let columns = rows[0].split(',').count();
        assert!(rows.iter().all(|r| r.split(',').count() == columns));
        for section in sections {
            assert!(rows[0].contains(&format!("{section}_rub_type")), "{file}: {}", rows[0]);
            let map = if sections.len() == 1 {
                "rub_map.svg".to_string()
            } else {
                format!("rub_map_{section}.svg")
            };
            assert!(out.join(&map).exists(), "{file}: {map}");
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[test]
fn speeds_beyond_a_bearing_table_are_warned_about() {
    // tests/data/topology/speed_dependent.toml tabulates both bearings from 0 to 10000 rpm.
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/topology/speed_dependent.toml");
    let out = scratch_dir("extrapolation");
    let stderr = |args: &[&str]| {
        let run = rubsim().args(args).arg("--config").arg(&config).arg("--out").arg(&out).output().unwrap();
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        String::from_utf8_lossy(&run.stderr).to_string()
    };
    let beyond = stderr(&["modes", "--speed-rpm", "11500"]);
    assert!(beyond.contains("bearing B1: the speeds run outside its table (0 to 10000 rpm)"), "{beyond}");
    let inside = stderr(&["campbell", "--max-rpm", "10000", "--points", "5"]);
    assert!(!inside.contains("outside its table"), "{inside}");
    let _ = std::fs::remove_dir_all(&out);
}

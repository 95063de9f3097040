//! Run-up tracking: the `track` command (a recorded CSV: simulate's response.csv or an FMU run's),
//! and the tracking `simulate --run-up` writes of its own history.

use super::output::{prepare, write, write_picture};
use super::{TrackArgs, TrackingOptions, checks, load};
use rubsim::Error;
use rubsim::analysis::order_tracking::TrackingSettings;
use rubsim::analysis::response::{Watch, watches_by_name};
use rubsim::analysis::run_up::{RecordedNode, RecordedRun, RunUp, RunUpError, compare};
use rubsim::config::RotorId;
use rubsim::model::Model;
use rubsim::report::run_up::{tracking_svg, tracking_table};
use std::path::{Path, PathBuf};

/// Points at least this many half-power bandwidths from every peak (of either line) are "away from
/// the critical speeds" in the printed summary.
pub const AWAY_BANDWIDTHS: f64 = 3.0;

pub fn settings(options: &TrackingOptions) -> Result<TrackingSettings, Error> {
    checks::positive("--track-window-revs", options.track_window_revs)?;
    checks::positive("--track-step-revs", options.track_step_revs)?;
    Ok(TrackingSettings {
        window_revolutions: options.track_window_revs,
        step_revolutions: options.track_step_revs,
    })
}

/// Whether any disk of `model` carries an unbalance (else there is no 1× line to track).
pub fn has_unbalance(model: &Model) -> bool {
    model.disks.iter().any(|d| d.unbalance_kg_m != 0.0)
}

/// Tracks `run` against the linear response of `model`.
pub fn tracked(model: &Model, run: &RecordedRun, settings: &TrackingSettings) -> Result<RunUp, Error> {
    compare(model, run, settings).map_err(|e| match e {
        RunUpError::Harmonic(e) => Error::Harmonic(e),
        e => Error::Usage(e.to_string()),
    })
}

/// Writes tracking.csv and tracking.svg into `out`, prints how far the tracked lines are from the
/// linear response away from its peaks, and returns the files written.
pub fn write_tracking(
    model: &Model,
    run_up: &RunUp,
    settings: &TrackingSettings,
    out: &Path,
    title: &str,
) -> Result<Vec<PathBuf>, Error> {
    // The disks and the rub sections, as the unbalance response's pictures show them.
    let shown = run_up.shown_probes(model);
    let mut written = vec![write(out, "tracking.csv", &tracking_table(run_up))?];
    written.extend(write_picture(out, "tracking.svg", tracking_svg(run_up, &shown, title))?);
    let points = &run_up.tracking.points;
    if let (Some(first), Some(last)) = (points.first(), points.last()) {
        println!(
            "tracked {} points from {:.0} to {:.0} rpm (windows of {} LPR revolutions)",
            points.len(),
            first.lpr_speed_rpm(),
            last.lpr_speed_rpm(),
            settings.window_revolutions
        );
    }
    for (l, rotor) in run_up.tracking.rotors.iter().enumerate() {
        match run_up.largest_deviation(l, &shown, AWAY_BANDWIDTHS) {
            Some((deviation, rpm)) => println!(
                "1×{rotor}: {:.2} % from the linear unbalance response (rub sections open) at most, at \
                 {rpm:.0} rpm, over the points {AWAY_BANDWIDTHS} half-power bandwidths or more from every peak",
                100.0 * deviation
            ),
            None if run_up.linear_line(*rotor).is_none() => {
                println!("1×{rotor}: the rotor has no unbalance, so the linear response has no such line")
            }
            None => println!("1×{rotor}: no tracked point lies {AWAY_BANDWIDTHS} bandwidths from the peaks"),
        }
    }
    Ok(written)
}

pub fn run_track(args: &TrackArgs) -> Result<(), Error> {
    let settings = settings(&args.tracking)?;
    let rotor = load(&args.common)?;
    let model = Model::new(&rotor)?;
    if !has_unbalance(&model) {
        return Err(Error::Usage(
            "no disk has an unbalance (unbalance_kg_m): there is no 1× line to track".into(),
        ));
    }
    let text = std::fs::read_to_string(&args.history)
        .map_err(|e| Error::Usage(format!("{}: cannot read it ({e})", args.history.display())))?;
    let run =
        read_history(&text, &model).map_err(|e| Error::Usage(format!("{}: {e}", args.history.display())))?;
    let run_up = tracked(&model, &run, &settings)?;
    prepare(&args.common.out)?;
    let title = format!("Run-up tracking of {}", args.history.display());
    let written = write_tracking(&model, &run_up, &settings, &args.common.out, &title)?;
    println!("wrote:");
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

/// The fields of one CSV line: split at commas outside double quotes, the quotes removed (`""` inside
/// quotes is one quote), so that a quoted name may hold a comma (an FMI structured name, `a[1,2]`).
fn fields(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                chars.next();
                fields.last_mut().expect("a field").push('"');
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(String::new()),
            c => fields.last_mut().expect("a field").push(c),
        }
    }
    fields
}

/// The recorded run in a CSV with a header, in either naming: rubsim's response.csv (`time_s`,
/// `lpr_angle_rad`, `D1_x_m`, `rub_lpr_L15_x_m`) or the FMU's outputs as fmpy writes them (`"time"`,
/// `"lpr_angle"`, `"D1_x"`, `"rub_lpr_x"`). Every column pair `<node>_x[_m]`, `<node>_y[_m]` whose
/// node is a disk, a node label or a rub node is read.
fn read_history(text: &str, model: &Model) -> Result<RecordedRun, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("the file is empty")?;
    let names: Vec<String> = fields(header).into_iter().map(|n| n.trim().to_string()).collect();
    let column = |candidates: &[&str]| candidates.iter().find_map(|c| names.iter().position(|n| n == c));
    let time = column(&["time_s", "time"]).ok_or("no time column (time_s or time)")?;
    let mut angle_columns = vec![(
        RotorId::Lpr,
        column(&["lpr_angle_rad", "lpr_angle"]).ok_or("no LPR angle column (lpr_angle_rad or lpr_angle)")?,
    )];
    if model.rotors.iter().any(|r| r.id == RotorId::Hpr) {
        let hpr = column(&["hpr_angle_rad", "hpr_angle"]).ok_or(
            "the rotor has an HPR, but the file has no HPR angle column (hpr_angle_rad or hpr_angle)",
        )?;
        angle_columns.push((RotorId::Hpr, hpr));
    }
    let mut node_columns: Vec<(Watch, usize, usize)> = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let (prefix, unit) = if let Some(p) = name.strip_suffix("_x_m") {
            (p, "_m")
        } else if let Some(p) = name.strip_suffix("_x") {
            (p, "")
        } else {
            continue;
        };
        let Some(y) = names.iter().position(|n| *n == format!("{prefix}_y{unit}")) else { continue };
        // Columns that name no node (a support's force_x) are not motions.
        let Ok(mut found) = watches_by_name(model, &[prefix]) else { continue };
        let watch = found.remove(0);
        if !node_columns.iter().any(|(w, _, _)| w.node == watch.node) {
            node_columns.push((watch, k, y));
        }
    }
    if node_columns.is_empty() {
        return Err("no node's x and y columns (D1_x_m and D1_y_m, or D1_x and D1_y, for a disk D1)".into());
    }
    let mut time_s = Vec::new();
    let mut angles: Vec<Vec<f64>> = vec![Vec::new(); angle_columns.len()];
    let mut motion: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); node_columns.len()];
    for (number, line) in lines {
        let fields = fields(line);
        if fields.len() != names.len() {
            return Err(format!(
                "line {}: {} fields, the header has {}",
                number + 1,
                fields.len(),
                names.len()
            ));
        }
        let value = |k: usize| -> Result<f64, String> {
            let field = fields[k].trim();
            match field.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => {
                    Err(format!("line {}, column {}: `{field}` is not a finite number", number + 1, names[k]))
                }
            }
        };
        time_s.push(value(time)?);
        for (series, (_, k)) in angles.iter_mut().zip(&angle_columns) {
            series.push(value(*k)?);
        }
        for ((x, y), (_, kx, ky)) in motion.iter_mut().zip(&node_columns) {
            x.push(value(*kx)?);
            y.push(value(*ky)?);
        }
    }
    Ok(RecordedRun {
        time_s,
        angles_rad: angle_columns.iter().map(|(r, _)| *r).zip(angles).collect(),
        nodes: node_columns
            .into_iter()
            .zip(motion)
            .map(|((watch, _, _), (x_m, y_m))| RecordedNode { watch, x_m, y_m })
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rubsim::config::RotorConfig;

    #[test]
    fn fields_keep_quoted_commas_and_quotes() {
        assert_eq!(fields(r#""time","a[1,2]",3"#), ["time", "a[1,2]", "3"]);
        assert_eq!(fields(r#""say ""hi""",,x"#), [r#"say "hi""#, "", "x"]);
    }

    #[test]
    fn a_history_is_read_in_either_naming_and_refused_naming_line_and_column() {
        let model = Model::new(&RotorConfig::default_rotor()).unwrap();
        let fmu = "\u{feff}\"time\",\"lpr_angle\",\"hpr_angle\",\"D1_x\",\"D1_y\",\"B1_force_x\",\"B1_force_y\",\"rub_contact\"\r\n\
                   0,0,0,1e-6,2e-6,0,0,False\r\n1e-3,0.5,-0.6,3e-6,4e-6,1,1,True\r\n";
        let run = read_history(fmu, &model).unwrap();
        assert_eq!(run.time_s, [0.0, 1e-3]);
        assert_eq!(run.angles_rad[1].1, [0.0, -0.6]);
        assert_eq!(run.nodes.len(), 1, "the forces are no motion");
        let d1 = &run.nodes[0];
        assert_eq!((d1.watch.label.as_str(), d1.x_m[1], d1.y_m[1]), ("D1", 3e-6, 4e-6));
        let simulate =
            "time_s,lpr_angle_rad,hpr_angle_rad,rub_lpr_L15_x_m,rub_lpr_L15_y_m\n0,0,0,5e-6,6e-6\n";
        let run = read_history(simulate, &model).unwrap();
        assert_eq!(run.nodes[0].watch.label, "rub_lpr_L15");
        let short = "time,lpr_angle,hpr_angle,D1_x,D1_y\n0,0,0,0\n";
        assert_eq!(read_history(short, &model).unwrap_err(), "line 2: 4 fields, the header has 5");
        let infinite = "time,lpr_angle,hpr_angle,D1_x,D1_y\n0,0,0,inf,0\n";
        assert_eq!(
            read_history(infinite, &model).unwrap_err(),
            "line 2, column D1_x: `inf` is not a finite number"
        );
    }
}

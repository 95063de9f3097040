//! Run-up tracking: the `track` command (a recorded CSV: simulate's response.csv or an FMU run's),
//! and the tracking `simulate --run-up` writes of its own history.

use super::output::{picture, prepare, write};
use super::{TrackArgs, TrackingOptions, checks, load};
use rubsim::Error;
use rubsim::analysis::order_tracking::TrackingSettings;
use rubsim::analysis::response::{Watch, watches_by_name};
use rubsim::analysis::run_up::{RecordedNode, RecordedRun, RunUp, compare};
use rubsim::analysis::unbalance::ProbeSite;
use rubsim::config::RotorId;
use rubsim::model::Model;
use rubsim::report::run_up::{tracking_svg, tracking_table};
use std::path::{Path, PathBuf};

/// Points at least this many half-power bandwidths from every peak of their line are "away from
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
    compare(model, run, settings).map_err(|e| Error::Usage(e.to_string()))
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
    let shown: Vec<usize> = (0..run_up.probes.len())
        .filter(|&p| match run_up.probes[p].site {
            ProbeSite::RubSection(_) => true,
            ProbeSite::Node(node) => model.disks.iter().any(|d| d.node == node),
        })
        .collect();
    let svg = picture(tracking_svg(run_up, &shown, title), "tracking.svg")?;
    let written =
        vec![write(out, "tracking.csv", &tracking_table(run_up))?, write(out, "tracking.svg", &svg)?];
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

/// The recorded run in a CSV with a header, in either naming: rubsim's response.csv (`time_s`,
/// `lpr_angle_rad`, `D1_x_m`, `rub_lpr_L15_x_m`) or the FMU's outputs as fmpy writes them (`"time"`,
/// `"lpr_angle"`, `"D1_x"`, `"rub_lpr_x"`). Every column pair `<node>_x[_m]`, `<node>_y[_m]` whose
/// node is a disk, a node label or a rub node is read.
fn read_history(text: &str, model: &Model) -> Result<RecordedRun, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("the file is empty")?;
    let names: Vec<String> = header.split(',').map(|n| n.trim().trim_matches('"').to_string()).collect();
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
        let fields: Vec<&str> = line.split(',').collect();
        let value = |k: usize| -> Result<f64, String> {
            let field =
                fields.get(k).ok_or_else(|| format!("line {}: fewer fields than the header", number + 1))?;
            field.trim().parse::<f64>().map_err(|_| {
                format!("line {}, column {}: `{}` is not a number", number + 1, names[k], field.trim())
            })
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
    assert_eq!(angles.len(), angle_columns.len(), "one series per angle column");
    assert_eq!(motion.len(), node_columns.len(), "one series per node");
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

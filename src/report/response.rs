//! Tables and the picture of a time history: waveform, orbit, spectrum, Poincaré maps, rub force.

use super::csv::{precise, rpm, significant};
use super::plot::{FONT, HPR_COLOR, LPR_COLOR, error, range_of};
use crate::analysis::response::TimeHistory;
use crate::analysis::spectrum::amplitude_spectrum;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt::Write;

/// How a channel of [`TimeHistory::channels`] is written, by its name: time and the rotor angles to 12
/// significant digits (they grow over the run, and a tracking filter reads the motion against them),
/// speeds in rpm to 1e-3, the contact flag as 0 or 1, the rest to 7 significant digits.
fn channel_format(name: &str) -> fn(f64) -> String {
    if name == "time_s" || name.ends_with("_angle_rad") {
        precise
    } else if name.ends_with("_speed_rpm") {
        rpm
    } else if name.ends_with("_contact") {
        |flag| format!("{flag}")
    } else {
        significant
    }
}

/// Every recorded channel, one row per recorded step.
pub fn time_history_table(history: &TimeHistory) -> String {
    let channels = history.channels();
    let formats: Vec<fn(f64) -> String> = channels.iter().map(|(name, _)| channel_format(name)).collect();
    let mut out = channels.iter().map(|(name, _)| name.as_str()).collect::<Vec<_>>().join(",");
    out.push('\n');
    for row in 0..history.time_s.len() {
        let line: Vec<String> =
            channels.iter().zip(&formats).map(|((_, values), format)| format(values[row])).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}

/// The Poincaré samples: one row per LPR revolution, x, y, θz and their rates for every watched node.
pub fn poincare_table(history: &TimeHistory) -> String {
    let mut out = String::from("revolution,time_s");
    for node in &history.nodes {
        for q in ["x_m", "y_m", "theta_z_rad", "vx_m_s", "vy_m_s", "theta_z_rate_rad_s"] {
            let _ = write!(out, ",{}_{q}", node.label);
        }
    }
    out.push('\n');
    for (k, sample) in history.poincare.iter().enumerate() {
        let _ = write!(out, "{},{}", k + 1, precise(sample.time_s));
        for values in &sample.nodes {
            for v in values {
                let _ = write!(out, ",{}", significant(*v));
            }
        }
        out.push('\n');
    }
    out
}

/// Six panels for the watched node `label`: waveform, orbit, spectrum of x, lateral Poincaré map,
/// torsional Poincaré map (θz against θ̇z) and the rub's normal force.
pub fn response_svg(history: &TimeHistory, label: &str, title: &str) -> Result<String, String> {
    let index = history
        .nodes
        .iter()
        .position(|n| n.label == label)
        .ok_or_else(|| format!("no watched node {label}"))?;
    let node = &history.nodes[index];
    let um = |v: &[f64]| v.iter().map(|x| x * 1e6).collect::<Vec<f64>>();
    let (t, x, y) = (&history.time_s, um(&node.x_m), um(&node.y_m));
    if t.len() < 4 {
        return Err("too few recorded samples for a picture".into());
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1300, 1150)).into_drawing_area();
        root.fill(&WHITE).map_err(error)?;
        let root = root.titled(title, (FONT, 22)).map_err(error)?;
        let panels = root.split_evenly((3, 2));

        line_panel(
            &panels[0],
            &format!("{label}: waveform"),
            "time (s)",
            "x (µm)",
            &[(t.as_slice(), x.as_slice(), LPR_COLOR)],
        )?;

        scatter_or_line(&panels[1], &format!("{label}: orbit"), "x (µm)", "y (µm)", &x, &y, true, true)?;

        let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        let spectrum = amplitude_spectrum(&x, 1.0 / dt);
        let speeds = (
            history.lpr_speed_rpm.last().copied().unwrap_or(0.0),
            history.hpr_speed_rpm.last().copied().unwrap_or(0.0),
        );
        let f_max = (4.0 * speeds.0.abs().max(speeds.1.abs()) / 60.0)
            .max(50.0)
            .min(spectrum.frequency_hz.last().copied().unwrap_or(1.0));
        let keep: Vec<usize> =
            (1..spectrum.frequency_hz.len()).filter(|&k| spectrum.frequency_hz[k] <= f_max).collect();
        let f: Vec<f64> = keep.iter().map(|&k| spectrum.frequency_hz[k]).collect();
        let a: Vec<f64> = keep.iter().map(|&k| spectrum.amplitude[k]).collect();
        let caption = format!(
            "{label}: spectrum of x (f_L = {:.1} Hz, f_H = {:.1} Hz)",
            speeds.0.abs() / 60.0,
            speeds.1.abs() / 60.0
        );
        line_panel(
            &panels[2],
            &caption,
            "frequency (Hz)",
            "amplitude (µm)",
            &[(f.as_slice(), a.as_slice(), LPR_COLOR)],
        )?;

        let px: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][0] * 1e6).collect();
        let py: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][1] * 1e6).collect();
        scatter_or_line(
            &panels[3],
            &format!("{label}: Poincaré map, lateral ({} points)", px.len()),
            "x (µm)",
            "y (µm)",
            &px,
            &py,
            false,
            true,
        )?;

        let pt: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][2] * 1e6).collect();
        let pw: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][5] * 1e3).collect();
        scatter_or_line(
            &panels[4],
            &format!("{label}: Poincaré map, torsion"),
            "θz (µrad)",
            "θ̇z (mrad/s)",
            &pt,
            &pw,
            false,
            false,
        )?;

        // The normal force of every rub section, in the section colours.
        let palette = [HPR_COLOR, LPR_COLOR, RGBColor(44, 160, 44), RGBColor(148, 103, 189)];
        let forces: Vec<(&[f64], &[f64], RGBColor)> = history
            .rubs
            .iter()
            .zip(palette.iter().cycle())
            .filter(|(rub, _)| rub.normal_force_n.len() == t.len())
            .map(|(rub, &color)| (t.as_slice(), rub.normal_force_n.as_slice(), color))
            .collect();
        if !forces.is_empty() {
            let names: Vec<&str> = history.rubs.iter().map(|r| r.name.as_str()).collect();
            line_panel(
                &panels[5],
                &format!("rub normal force ({})", names.join(", ")),
                "time (s)",
                "F_n (N)",
                &forces,
            )?;
        }
        root.present().map_err(error)?;
    }
    Ok(svg)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Lines of (x, y, colour) in one panel.
pub(super) fn line_panel(
    area: &Area<'_>,
    caption: &str,
    x_desc: &str,
    y_desc: &str,
    lines: &[(&[f64], &[f64], RGBColor)],
) -> Result<(), String> {
    let xs: Vec<f64> = lines.iter().flat_map(|l| l.0.iter().copied()).collect();
    let ys: Vec<f64> = lines.iter().flat_map(|l| l.1.iter().copied()).collect();
    let (x0, x1) = range_of(&xs, false);
    let (y0, y1) = range_of(&ys, true);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 15))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(error)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(error)?;
    for (x, y, color) in lines {
        chart
            .draw_series(LineSeries::new(x.iter().copied().zip(y.iter().copied()), color.stroke_width(1)))
            .map_err(error)?;
    }
    Ok(())
}

/// Points (or a line) of (x, y); `square` gives both axes the same range, as an orbit needs.
#[allow(clippy::too_many_arguments)]
fn scatter_or_line(
    area: &Area<'_>,
    caption: &str,
    x_desc: &str,
    y_desc: &str,
    x: &[f64],
    y: &[f64],
    line: bool,
    square: bool,
) -> Result<(), String> {
    let (mut x0, mut x1) = range_of(x, true);
    let (mut y0, mut y1) = range_of(y, true);
    if square {
        let half = (x1 - x0).max(y1 - y0) / 2.0;
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1, y0, y1) = (cx - half, cx + half, cy - half, cy + half);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 15))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(error)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(error)?;
    if line {
        chart
            .draw_series(LineSeries::new(x.iter().copied().zip(y.iter().copied()), LPR_COLOR.stroke_width(1)))
            .map_err(error)?;
    } else {
        chart
            .draw_series(x.iter().zip(y).map(|(&a, &b)| Circle::new((a, b), 2, LPR_COLOR.filled())))
            .map_err(error)?;
    }
    Ok(())
}

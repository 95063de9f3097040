//! Tables and the picture of a time history: waveform, orbit, spectrum, Poincaré maps, rub force.

use super::csv::{precise, rpm, significant};
use super::plot::{
    Area, HPR_COLOR, LPR_COLOR, PLANAR_COLOR, error, font, mesh, picture, px, range_of, titled,
};
use crate::analysis::response::{RelativeOrbit, TimeHistory};
use crate::analysis::spectrum::full_spectrum;
use plotters::coord::types::RangedCoordf64;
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
pub fn response_svg(
    history: &TimeHistory,
    label: &str,
    rub_orbits: &[RelativeOrbit],
    title: &str,
) -> Result<String, String> {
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
    picture((1300, 1150), |root| {
        let root = titled(root, title, 22)?;
        let panels = root.split_evenly((3, 2));

        line_panel(
            &panels[0],
            &format!("{label}: waveform"),
            "time (s)",
            "x (µm)",
            &[(t.as_slice(), x.as_slice(), LPR_COLOR)],
        )?;

        orbit_panel(&panels[1], label, &x, &y, rub_orbits)?;

        let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        let speeds_rpm =
            [&history.lpr_speed_rpm, &history.hpr_speed_rpm].map(|s| s.last().copied().unwrap_or(0.0));
        full_spectrum_panel(&panels[2], label, &x, &y, dt, speeds_rpm)?;

        let lateral_x: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][0] * 1e6).collect();
        let lateral_y: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][1] * 1e6).collect();
        scatter(
            &panels[3],
            &format!("{label}: Poincaré map, lateral ({} points)", lateral_x.len()),
            "x (µm)",
            "y (µm)",
            &lateral_x,
            &lateral_y,
            true,
        )?;

        let pt: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][2] * 1e6).collect();
        let pw: Vec<f64> = history.poincare.iter().map(|p| p.nodes[index][5] * 1e3).collect();
        scatter(
            &panels[4],
            &format!("{label}: Poincaré map, torsion"),
            "θz (µrad)",
            "θ̇z (mrad/s)",
            &pt,
            &pw,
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
        Ok(())
    })
}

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
    let mut chart = panel_chart(area, Some(caption), (x0, x1), (y0, y1), (x_desc, y_desc))?;
    for (x, y, color) in lines {
        chart
            .draw_series(LineSeries::new(x.iter().copied().zip(y.iter().copied()), color.stroke_width(px(1))))
            .map_err(error)?;
    }
    Ok(())
}

/// The full spectrum of the node's x + iy (µm) over ±4 × the faster rotor's frequency (at least
/// ±50 Hz): forward whirl about +z at positive frequencies, about −z at negative ones; the rotors' 1×
/// lines marked at their signed frequencies (the HPR's where it turns).
fn full_spectrum_panel(
    area: &Area<'_>,
    label: &str,
    x: &[f64],
    y: &[f64],
    dt: f64,
    speeds_rpm: [f64; 2],
) -> Result<(), String> {
    let spectrum = full_spectrum(x, y, 1.0 / dt);
    let nyquist = spectrum.frequency_hz.last().copied().unwrap_or(1.0);
    let f_max = (4.0 * speeds_rpm[0].abs().max(speeds_rpm[1].abs()) / 60.0).max(50.0).min(nyquist);
    let kept: Vec<(f64, f64)> = spectrum
        .frequency_hz
        .iter()
        .zip(&spectrum.amplitude)
        .filter(|(f, _)| f.abs() <= f_max)
        .map(|(&f, &a)| (f, a))
        .collect();
    let top = kept.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-9) * 1.1;
    let lines: Vec<(&str, f64)> = std::iter::once(("1×L", speeds_rpm[0] / 60.0))
        .chain((speeds_rpm[1] != 0.0).then_some(("1×H", speeds_rpm[1] / 60.0)))
        .collect();
    let marks: Vec<String> = lines.iter().map(|(name, f)| format!("{name} {f:+.1} Hz")).collect();
    let caption = format!(
        "{label}: full spectrum of x + iy (f > 0 whirls about +z, f < 0 about −z; {})",
        marks.join(", ")
    );
    let mut chart =
        panel_chart(area, Some(&caption), (-f_max, f_max), (0.0, top), ("frequency (Hz)", "amplitude (µm)"))?;
    for (name, f) in lines {
        chart
            .draw_series(DashedLineSeries::new(
                [(f, 0.0), (f, top)],
                px(4),
                px(4),
                PLANAR_COLOR.stroke_width(px(1)),
            ))
            .map_err(error)?;
        chart
            .draw_series([Text::new(format!(" {name}"), (f, top * 0.97), font(11).color(&PLANAR_COLOR))])
            .map_err(error)?;
    }
    chart.draw_series(LineSeries::new(kept, LPR_COLOR.stroke_width(px(1)))).map_err(error)?;
    Ok(())
}

type PanelChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel chart's margin and its label areas below and left, displayed px.
const PANEL_MARGIN: u32 = 8;
const PANEL_X_LABELS: u32 = 35;
const PANEL_Y_LABELS: u32 = 55;

/// A panel's chart over `x` × `y` with its axes described by `desc` (x, y), and an optional caption.
fn panel_chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: Option<&str>,
    x: (f64, f64),
    y: (f64, f64),
    desc: (&str, &str),
) -> Result<PanelChart<'a, 'b>, String> {
    let below = match caption {
        Some(caption) => titled(area, caption, 15)?,
        None => area.clone(),
    };
    let mut chart = ChartBuilder::on(&below)
        .margin(px(PANEL_MARGIN))
        .x_label_area_size(px(PANEL_X_LABELS))
        .y_label_area_size(px(PANEL_Y_LABELS))
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(error)?;
    mesh(&mut chart, 12, 13).x_desc(desc.0).y_desc(desc.1).draw().map_err(error)?;
    Ok(chart)
}

/// The part of `area`, below `caption`, whose plotting area is square (for a chart with
/// [`panel_chart`]'s margin and label areas): one µm is as long in x as in y.
fn square_area<'a>(area: &Area<'a>, caption: &str) -> Result<Area<'a>, String> {
    let below = titled(area, caption, 15)?;
    let (width, height) = below.dim_in_pixel();
    let (margins, left, bottom) =
        (2 * px(PANEL_MARGIN) as i32, px(PANEL_Y_LABELS) as i32, px(PANEL_X_LABELS) as i32);
    let (plot_w, plot_h) = (width as i32 - margins - left, height as i32 - margins - bottom);
    let side = plot_w.min(plot_h).max(1);
    let (dx, dy) = ((plot_w - side) / 2, (plot_h - side) / 2);
    Ok(below.margin(dy, dy, dx, dx))
}

/// The watched node's orbit and each rub section's relative orbit with its clearance circle, drawn
/// 1:1 and centred on the origin (µm).
fn orbit_panel(
    area: &Area<'_>,
    label: &str,
    x: &[f64],
    y: &[f64],
    rubs: &[RelativeOrbit],
) -> Result<(), String> {
    let um = |v: &[f64]| v.iter().map(|a| a * 1e6).collect::<Vec<f64>>();
    let relative: Vec<(String, Vec<f64>, Vec<f64>, f64)> =
        rubs.iter().map(|r| (r.name.clone(), um(&r.x_m), um(&r.y_m), r.clearance_m * 1e6)).collect();
    let extent = x
        .iter()
        .chain(y)
        .chain(relative.iter().flat_map(|(_, rx, ry, _)| rx.iter().chain(ry)))
        .map(|v| v.abs())
        .chain(relative.iter().map(|r| r.3))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        .max(1e-6)
        * 1.08;
    // The key in the caption: a legend box would cover the orbits of so small a panel.
    let caption = if relative.is_empty() {
        format!("{label}: orbit (1:1)")
    } else {
        let names: Vec<String> = relative
            .iter()
            .zip(["red", "purple", "green"].iter().cycle())
            .map(|(r, color)| format!("{} ({color})", r.0))
            .collect();
        format!("{label} (blue); relative at {}; clearance dashed (1:1)", names.join(", "))
    };
    let square = square_area(area, &caption)?;
    let mut chart = panel_chart(&square, None, (-extent, extent), (-extent, extent), ("x (µm)", "y (µm)"))?;
    chart
        .draw_series(LineSeries::new(x.iter().copied().zip(y.iter().copied()), LPR_COLOR.stroke_width(px(1))))
        .map_err(error)?;
    let colors = [HPR_COLOR, RGBColor(148, 103, 189), RGBColor(44, 160, 44)];
    for ((_, rx, ry, clearance), &color) in relative.iter().zip(colors.iter().cycle()) {
        chart
            .draw_series(LineSeries::new(
                rx.iter().copied().zip(ry.iter().copied()),
                color.stroke_width(px(1)),
            ))
            .map_err(error)?;
        let circle: Vec<(f64, f64)> = (0..=360)
            .map(|k| {
                let a = (k as f64).to_radians();
                (clearance * a.cos(), clearance * a.sin())
            })
            .collect();
        chart
            .draw_series(DashedLineSeries::new(circle, px(6), px(4), BLACK.stroke_width(px(1))))
            .map_err(error)?;
    }
    Ok(())
}

/// Points of (x, y); `square` draws them 1:1 over the same range on both axes (a lateral Poincaré map).
fn scatter(
    area: &Area<'_>,
    caption: &str,
    x_desc: &str,
    y_desc: &str,
    x: &[f64],
    y: &[f64],
    square: bool,
) -> Result<(), String> {
    let (mut x0, mut x1) = range_of(x, true);
    let (mut y0, mut y1) = range_of(y, true);
    let square_area = if square {
        let half = (x1 - x0).max(y1 - y0) / 2.0;
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1, y0, y1) = (cx - half, cx + half, cy - half, cy + half);
        Some(square_area(area, caption)?)
    } else {
        None
    };
    let mut chart = match &square_area {
        Some(square) => panel_chart(square, None, (x0, x1), (y0, y1), (x_desc, y_desc))?,
        None => panel_chart(area, Some(caption), (x0, x1), (y0, y1), (x_desc, y_desc))?,
    };
    chart
        .draw_series(x.iter().zip(y).map(|(&a, &b)| Circle::new((a, b), px(2), LPR_COLOR.filled())))
        .map_err(error)?;
    Ok(())
}

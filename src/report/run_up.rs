//! Run-up tracking's table and picture: the tracked 1× lines beside the linear unbalance response.

use super::csv::{precise, rpm, significant as g};
use super::plot::{
    BodeSize, PALETTE, bode_axes, draw_legend, error, offset, phase_runs, picture, px, titled,
};
use super::unbalance::orbit_columns;
use crate::analysis::harmonic_orbit::HarmonicOrbit;
use crate::analysis::run_up::RunUp;
use plotters::prelude::*;
use std::fmt::Write;

/// One row per (tracked point, line, probe): the tracked orbit, the linear one at the same speed, and
/// their deviation.
pub fn tracking_table(run_up: &RunUp) -> String {
    let orbit = "x_amplitude_m,x_phase_lag_deg,y_amplitude_m,y_phase_lag_deg,semi_major_m,semi_minor_m,\
                 major_axis_deg,whirl";
    let linear: Vec<String> = orbit.split(',').map(|c| format!("linear_{c}")).collect();
    let mut out = format!(
        "time_s,lpr_speed_rpm,hpr_speed_rpm,line,probe,{orbit},{},deviation,bandwidths_from_peak\n",
        linear.join(",")
    );
    let tracking = &run_up.tracking;
    for (k, point) in tracking.points.iter().enumerate() {
        let hpr_rpm = point.speeds_rad_s.get(1).map_or(String::new(), |&w| rpm(crate::rad_s_to_rpm(w)));
        for (l, rotor) in tracking.rotors.iter().enumerate() {
            let linear = run_up.linear_line(*rotor);
            for (p, probe) in run_up.probes.iter().enumerate() {
                let reference = linear.map_or(String::from(",,,,,,,"), |line| {
                    orbit_columns(&line.orbits[p][run_up.linear_index[k]])
                });
                let (deviation, distance) =
                    run_up.deviation(k, l, p).map_or((String::new(), String::new()), |d| {
                        let finite = |v: f64| if v.is_finite() { g(v) } else { String::new() };
                        (finite(d.relative), finite(d.bandwidths_from_peak))
                    });
                let _ = writeln!(
                    out,
                    "{},{},{hpr_rpm},{},{},{},{reference},{deviation},{distance}",
                    precise(point.time_s),
                    rpm(point.lpr_speed_rpm()),
                    rotor.key(),
                    probe.label,
                    orbit_columns(&point.orbits[l][p])
                );
            }
        }
    }
    out
}

/// The tracked semi-major axis (µm, logarithmic) and x phase lag of every probe against the LPR speed,
/// one column of panels per line: tracked solid, linear dashed, one colour per probe.
pub fn tracking_svg(run_up: &RunUp, shown: &[usize], title: &str) -> Result<String, String> {
    let tracking = &run_up.tracking;
    let speeds: Vec<f64> = tracking.points.iter().map(|p| p.lpr_speed_rpm()).collect();
    let (x_min, x_max) =
        speeds.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &s| (lo.min(s), hi.max(s)));
    let (x_min, x_max) = if x_max > x_min { (x_min, x_max) } else { (x_min - 1.0, x_max + 1.0) };
    let linear_speeds = &run_up.linear.speeds_rpm;
    let columns = tracking.rotors.len().max(1);
    picture((620 * columns as u32, 860), |root| {
        let root = titled(root, title, 20)?;
        for (l, (rotor, panel)) in tracking.rotors.iter().zip(root.split_evenly((1, columns))).enumerate() {
            let linear = run_up.linear_line(*rotor);
            let tracked = |p: usize| -> Vec<HarmonicOrbit> {
                tracking.points.iter().map(|pt| pt.orbits[l][p]).collect()
            };
            // The probes the line reaches in the linear system (all of them without a linear line).
            let drawn: Vec<(usize, usize)> = shown
                .iter()
                .copied()
                .enumerate()
                .filter(|&(_, p)| {
                    !linear.is_some_and(|line| line.orbits[p].iter().all(|o| o.semi_major() == 0.0))
                })
                .collect();
            let amplitudes: Vec<f64> = drawn
                .iter()
                .flat_map(|&(_, p)| {
                    // The linear response over the tracked range only (it reaches beyond, for its peaks).
                    let lin = linear
                        .map(|line| {
                            linear_speeds
                                .iter()
                                .zip(&line.orbits[p])
                                .filter(|(s, _)| **s >= x_min && **s <= x_max)
                                .map(|(_, o)| o.semi_major())
                        })
                        .into_iter()
                        .flatten();
                    tracked(p).into_iter().map(|o| o.semi_major()).chain(lin).collect::<Vec<_>>()
                })
                .map(|v| v * 1e6)
                .filter(|v| *v > 0.0 && v.is_finite())
                .collect();
            let top = amplitudes.iter().copied().fold(f64::MIN_POSITIVE, f64::max) * 2.0;
            let bottom = (top * 1e-4).max(amplitudes.iter().copied().fold(f64::INFINITY, f64::min));
            let caption = format!("1×{rotor}: tracked (solid), linear unbalance response (dashed)");
            let (upper, lower) = panel.split_vertically(px(520));
            let upper = titled(&upper, &caption, 15)?;
            let (mut amplitude, mut phase) =
                bode_axes(&upper, &lower, (x_min, x_max), (bottom, top), BodeSize::Panel)?;
            for &(c, p) in &drawn {
                let color = PALETTE[c % PALETTE.len()];
                let style = color.stroke_width(px(2));
                let curves: Vec<(bool, Vec<(f64, HarmonicOrbit)>)> =
                    std::iter::once((false, speeds.iter().copied().zip(tracked(p)).collect()))
                        .chain(linear.map(|line| {
                            let within = |&(s, _): &(f64, HarmonicOrbit)| s >= x_min && s <= x_max;
                            let curve = linear_speeds.iter().copied().zip(line.orbits[p].iter().copied());
                            (true, curve.filter(within).collect())
                        }))
                        .collect();
                for (dashed, curve) in curves {
                    let points: Vec<(f64, f64)> =
                        curve.iter().map(|&(s, o)| (s, (o.semi_major() * 1e6).max(bottom))).collect();
                    let series = if dashed {
                        amplitude.draw_series(DashedLineSeries::new(
                            points,
                            px(6),
                            px(4),
                            color.stroke_width(px(1)),
                        ))
                    } else {
                        amplitude.draw_series(LineSeries::new(points, style))
                    }
                    .map_err(error)?;
                    if !dashed {
                        series.label(run_up.probes[p].label.clone()).legend(move |(x, y)| {
                            Rectangle::new(
                                [(x, y - offset(4)), (x + offset(20), y + offset(4))],
                                color.filled(),
                            )
                        });
                    }
                    // The tracked lag where the amplitude stands above the fit's noise.
                    for run in phase_runs(&curve, if dashed { 0.0 } else { 1e-3 }) {
                        if dashed {
                            phase
                                .draw_series(DashedLineSeries::new(
                                    run,
                                    px(6),
                                    px(4),
                                    color.stroke_width(px(1)),
                                ))
                                .map_err(error)?;
                        } else {
                            phase.draw_series(LineSeries::new(run, style)).map_err(error)?;
                        }
                    }
                }
            }
            draw_legend(&mut amplitude, SeriesLabelPosition::UpperLeft, 12)?;
        }
        Ok(())
    })
}

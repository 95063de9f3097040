//! The unbalance response's tables and pictures: amplitude and phase against speed at every probe
//! (long format), the supports' forces, the lines' combined peak and the clearance it uses, the
//! peaks with their amplification factors and margins; Bode and polar plots.

use super::csv::{degrees, rpm, significant as g};
use super::plot::{
    BodeSize, Mark, PALETTE, bode_axes, draw_legend, error, font, mesh, offset, phase_runs, picture,
    picture_with_legend, px, range_of, titled,
};
use crate::analysis::api684::Side;
use crate::analysis::harmonic_orbit::HarmonicOrbit;
use crate::analysis::unbalance::{ProbeSite, ResponseLine, UnbalanceResponse};
use crate::model::Model;
use plotters::prelude::*;
use std::f64::consts::FRAC_PI_2;
use std::fmt::Write;

/// A phase lag, left empty where the amplitude is zero (no phase).
fn lag(amplitude: f64, lag_rad: f64) -> String {
    if amplitude == 0.0 { String::new() } else { degrees(lag_rad) }
}

/// x and y probes (amplitude, phase lag) and the orbit's axes of one orbit: 8 columns.
pub(crate) fn orbit_columns(orbit: &HarmonicOrbit) -> String {
    let (x, y) = (orbit.probe(0.0), orbit.probe(FRAC_PI_2));
    format!(
        "{},{},{},{},{},{},{},{}",
        g(x.amplitude),
        lag(x.amplitude, x.phase_lag_rad),
        g(y.amplitude),
        lag(y.amplitude, y.phase_lag_rad),
        g(orbit.semi_major()),
        g(orbit.semi_minor()),
        // A circular orbit has no major axis.
        lag(orbit.semi_major() - orbit.semi_minor(), orbit.major_axis_angle_rad()),
        if orbit.semi_major() == 0.0 {
            "-"
        } else if orbit.is_forward() {
            "FW"
        } else {
            "BW"
        }
    )
}

/// Every probe's response to every line at every speed: one row per (speed, line, probe).
pub fn response_table(response: &UnbalanceResponse) -> String {
    let labels: Vec<&str> = response.probes.iter().map(|p| p.label.as_str()).collect();
    let header =
        "probe,x_amplitude_m,x_phase_lag_deg,y_amplitude_m,y_phase_lag_deg,semi_major_m,semi_minor_m";
    orbit_table(response, header, &labels, |line, p| &line.orbits[p])
}

/// Every support's force on its shaft node, per line: one row per (speed, line, support).
pub fn forces_table(response: &UnbalanceResponse) -> String {
    let labels: Vec<&str> = response.force_sites.iter().map(|s| s.label.as_str()).collect();
    let header =
        "support,fx_amplitude_n,fx_phase_lag_deg,fy_amplitude_n,fy_phase_lag_deg,semi_major_n,semi_minor_n";
    orbit_table(response, header, &labels, |line, s| &line.forces[s])
}

/// One row per (speed, line, labelled site) of the orbits `series(line, site)` gives.
fn orbit_table<'r>(
    response: &'r UnbalanceResponse,
    header: &str,
    labels: &[&str],
    series: impl Fn(&'r ResponseLine, usize) -> &'r Vec<HarmonicOrbit>,
) -> String {
    let mut out = format!("lpr_speed_rpm,hpr_speed_rpm,excitation,{header},major_axis_angle_deg,whirl\n");
    for (k, &speed) in response.speeds_rpm.iter().enumerate() {
        for line in &response.lines {
            for (site, label) in labels.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "{},{},{},{label},{}",
                    rpm(speed),
                    rpm(response.speed_ratio * speed),
                    line.rotor.key(),
                    orbit_columns(&series(line, site)[k])
                );
            }
        }
    }
    out
}

/// Both lines together: each probe's largest displacement (the lines' orbits aligned), and at a rub
/// section the share of its clearance that takes. One row per (speed, probe).
pub fn combined_table(response: &UnbalanceResponse, model: &Model) -> String {
    let mut out = String::from("lpr_speed_rpm,hpr_speed_rpm,probe,combined_peak_m,clearance_fraction\n");
    for (k, &speed) in response.speeds_rpm.iter().enumerate() {
        for (p, probe) in response.probes.iter().enumerate() {
            let peak = response.combined_peak_m(p, k);
            let fraction = match probe.site {
                ProbeSite::RubSection(r) => g(peak / model.rubs[r].law.contact.clearance_m()),
                ProbeSite::Node(_) => String::new(),
            };
            let _ = writeln!(
                out,
                "{},{},{},{},{fraction}",
                rpm(speed),
                rpm(response.speed_ratio * speed),
                probe.label,
                g(peak)
            );
        }
    }
    out
}

fn side_name(side: Side) -> &'static str {
    match side {
        Side::Below => "below",
        Side::Inside => "inside",
        Side::Above => "above",
    }
}

/// The peaks of every probe's semi-major axis per line, with their amplification factors and, given
/// an operating range, their separation margins (API RP 684).
pub fn peaks_table(cases: &[(&str, &UnbalanceResponse)]) -> String {
    let mut out = String::from(
        "case,excitation,probe,lpr_speed_rpm,hpr_speed_rpm,semi_major_m,half_power_low_rpm,half_power_high_rpm,\
         amplification_factor,side,separation_margin_percent,required_margin_percent,meets_api684\n",
    );
    let optional = |v: Option<f64>| v.map_or(String::new(), rpm);
    for (case, response) in cases {
        for line in &response.lines {
            for (p, probe) in response.probes.iter().enumerate() {
                for rated in &line.peaks[p] {
                    let peak = &rated.peak;
                    let margin = rated.margin.map_or(",,,".to_string(), |m| {
                        let required = match (m.assessed, m.required_percent) {
                            (false, _) => String::new(),
                            (true, None) => "0".to_string(),
                            (true, Some(r)) if r.is_infinite() => "inf".to_string(),
                            (true, Some(r)) => format!("{r:.2}"),
                        };
                        let meets =
                            if m.assessed { m.meets_requirement().to_string() } else { String::new() };
                        format!("{},{:.2},{required},{meets}", side_name(m.side), m.actual_percent)
                    });
                    let _ = writeln!(
                        out,
                        "{case},{},{},{},{},{},{},{},{},{margin}",
                        line.rotor.key(),
                        probe.label,
                        rpm(peak.speed_rpm),
                        rpm(response.speed_ratio * peak.speed_rpm),
                        g(peak.amplitude),
                        optional(peak.half_power_rpm.0),
                        optional(peak.half_power_rpm.1),
                        peak.amplification_factor().map_or(String::new(), |af| format!("{af:.3}"))
                    );
                }
            }
        }
    }
    out
}

/// The probes a picture shows: the disks and rub sections (the supports' nodes are in the tables).
fn shown(response: &UnbalanceResponse, model: &Model) -> Vec<usize> {
    (0..response.probes.len()).filter(|&p| response.is_shown(model, p)).collect()
}

/// Bode plot: each shown probe's semi-major axis (µm, logarithmic) and x-probe phase lag against the
/// LPR speed, one colour per probe, solid for the LPR's unbalance and dashed for the HPR's; the
/// peaks marked with their amplification factors; the operating range shaded; the legend beside the
/// plot, where it covers no curve.
pub fn bode_svg(response: &UnbalanceResponse, model: &Model, title: &str) -> Result<String, String> {
    let speeds = &response.speeds_rpm;
    let (x_min, x_max) = (speeds[0], *speeds.last().expect("speeds"));
    let probes = shown(response, model);
    let micro = |v: f64| v * 1e6;
    let amplitudes: Vec<f64> = response
        .lines
        .iter()
        .flat_map(|l| probes.iter().flat_map(move |&p| l.orbits[p].iter().map(|o| o.semi_major() * 1e6)))
        .filter(|&v| v > 0.0)
        .collect();
    let top = amplitudes.iter().copied().fold(f64::MIN_POSITIVE, f64::max) * 2.0;
    let bottom = (top * 1e-4).max(amplitudes.iter().copied().fold(f64::INFINITY, f64::min));
    picture_with_legend(900, title, 22, 13, |plot| {
        let (upper, lower) = plot.split_vertically(px(560));
        let (mut amplitude, mut phase) =
            bode_axes(&upper, &lower, (x_min, x_max), (bottom, top), BodeSize::Full)?;
        let mut legend: Vec<(String, Mark)> = Vec::new();
        if let Some(range) = response.operating_range {
            let band = RGBColor(255, 215, 0).mix(0.18);
            amplitude
                .draw_series([Rectangle::new(
                    [(range.min_rpm, bottom), (range.max_continuous_rpm, top)],
                    band.filled(),
                )])
                .map_err(error)?;
            legend.push(("operating range".into(), Mark::Swatch(band)));
        }
        // One legend entry per probe (its colour) and one per line (its dash).
        let mut labelled = vec![false; probes.len()];
        for line in &response.lines {
            let dashed = line.rotor == crate::config::RotorId::Hpr;
            for (c, &p) in probes.iter().enumerate() {
                if line.orbits[p].iter().all(|o| o.semi_major() == 0.0) {
                    continue; // this line does not reach the probe (rotors not coupled)
                }
                let color = PALETTE[c % PALETTE.len()];
                let points: Vec<(f64, f64)> = speeds
                    .iter()
                    .zip(&line.orbits[p])
                    .map(|(&s, o)| (s, micro(o.semi_major()).max(bottom)))
                    .collect();
                let style = color.stroke_width(px(2));
                if dashed {
                    amplitude.draw_series(DashedLineSeries::new(points, px(7), px(4), style))
                } else {
                    amplitude.draw_series(LineSeries::new(points, style))
                }
                .map_err(error)?;
                if !labelled[c] {
                    labelled[c] = true;
                    legend.push((response.probes[p].label.clone(), Mark::Swatch(color.to_rgba())));
                }
                for rated in &line.peaks[p] {
                    let at = (rated.peak.speed_rpm, micro(rated.peak.amplitude));
                    amplitude.draw_series([Circle::new(at, px(4), color.filled())]).map_err(error)?;
                }
            }
            // Each resonance labelled once, at the probe that moves most.
            for resonance in response.resonances(model, line) {
                let peak = resonance.peak.peak;
                let color =
                    PALETTE[probes.iter().position(|&p| p == resonance.probe).unwrap_or(0) % PALETTE.len()];
                let af = peak.amplification_factor().map_or(String::new(), |af| format!(", AF {af:.1}"));
                amplitude
                    .draw_series([Text::new(
                        format!(" {:.0} rpm{af}", peak.speed_rpm),
                        (peak.speed_rpm, micro(peak.amplitude)),
                        font(12).color(&color),
                    )])
                    .map_err(error)?;
            }
        }
        for line in &response.lines {
            let dashed = line.rotor == crate::config::RotorId::Hpr;
            let label = format!("{} unbalance ({})", line.rotor, if dashed { "dashed" } else { "solid" });
            legend.push((label, Mark::Line { color: BLACK, dashed, width: 2 }));
        }
        for line in &response.lines {
            let dashed = line.rotor == crate::config::RotorId::Hpr;
            for (c, &p) in probes.iter().enumerate() {
                let style = PALETTE[c % PALETTE.len()].stroke_width(px(2));
                let curve: Vec<(f64, HarmonicOrbit)> =
                    speeds.iter().copied().zip(line.orbits[p].iter().copied()).collect();
                for run in phase_runs(&curve, 0.0) {
                    if dashed {
                        phase.draw_series(DashedLineSeries::new(run, px(7), px(4), style)).map_err(error)?;
                    } else {
                        phase.draw_series(LineSeries::new(run, style)).map_err(error)?;
                    }
                }
            }
        }
        Ok(legend)
    })
}

/// Polar plot of each shown probe's x reading: the amplitude at the angle of its phase lag, traced
/// over the speed range, one panel per line; the speeds of the peaks labelled.
pub fn polar_svg(response: &UnbalanceResponse, model: &Model, title: &str) -> Result<String, String> {
    let probes = shown(response, model);
    let lines = response.lines.len().max(1);
    picture((560 * lines as u32, 640), |root| {
        let root = titled(root, title, 20)?;
        let panels = root.split_evenly((1, lines));
        for (line, panel) in response.lines.iter().zip(&panels) {
            let point = |o: &HarmonicOrbit| {
                let reading = o.probe(0.0);
                // Lag measured clockwise from the top (the convention of a rig's polar plot).
                let r = reading.amplitude * 1e6;
                (r * reading.phase_lag_rad.sin(), r * reading.phase_lag_rad.cos())
            };
            let extent: Vec<f64> = probes
                .iter()
                .flat_map(|&p| line.orbits[p].iter().map(|o| o.probe(0.0).amplitude * 1e6))
                .collect();
            let radius = range_of(&extent, true).1.max(f64::MIN_POSITIVE);
            let caption = format!("{} unbalance (x probe, µm; lag clockwise from top)", line.rotor);
            let below = titled(panel, &caption, 15)?;
            let mut chart = ChartBuilder::on(&below)
                .margin(px(15))
                .x_label_area_size(px(30))
                .y_label_area_size(px(55))
                .build_cartesian_2d(-radius..radius, -radius..radius)
                .map_err(error)?;
            mesh(&mut chart, 12, 12).draw().map_err(error)?;
            for (c, &p) in probes.iter().enumerate() {
                let color = PALETTE[c % PALETTE.len()];
                let points: Vec<(f64, f64)> = line.orbits[p].iter().map(point).collect();
                chart
                    .draw_series(LineSeries::new(points, color.stroke_width(px(2))))
                    .map_err(error)?
                    .label(response.probes[p].label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + offset(20), y)], color.stroke_width(px(2)))
                    });
                for rated in &line.peaks[p] {
                    let k = response
                        .speeds_rpm
                        .iter()
                        .position(|&s| s >= rated.peak.speed_rpm)
                        .unwrap_or(response.speeds_rpm.len() - 1);
                    let at = point(&line.orbits[p][k]);
                    chart.draw_series([Circle::new(at, px(3), color.filled())]).map_err(error)?;
                    chart
                        .draw_series([Text::new(
                            format!("{:.0}", rated.peak.speed_rpm),
                            at,
                            font(12).color(&color),
                        )])
                        .map_err(error)?;
                }
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 12)?;
        }
        Ok(())
    })
}

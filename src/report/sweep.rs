//! Tables and pictures of a speed sweep: the bifurcation diagram, the rub-type map and the waterfall.

use super::csv::{rpm, significant};
use super::plot::{
    HPR_COLOR, LPR_COLOR, PALETTE, View3d, draw_axes_3d, draw_legend, error, font, mesh, offset, picture, px,
    range_of, titled,
};
use crate::analysis::motion::Motion;
use crate::analysis::sweep::{Direction, RubType, SweepPoint, SweepResult};
use plotters::prelude::*;
use std::fmt::Write;

/// One row per speed and direction: the observed disk's motion class and its evidence, each rub
/// section's range, type and motion class (columns prefixed by the section's name), main peaks.
pub fn summary_table(result: &SweepResult) -> String {
    let mut out =
        String::from("lpr_speed_rpm,direction,motion,distinct_poincare_points,zero_one_k,poincare_samples");
    for section in &result.sections {
        let name = &section.name;
        let _ = write!(
            out,
            ",{name}_r_min_m,{name}_r_max_m,{name}_clearance_m,{name}_rub_type,{name}_rub_code,\
             {name}_contact_fraction,{name}_max_normal_force_n,{name}_motion,{name}_distinct_points,\
             {name}_zero_one_k"
        );
    }
    out.push_str(
        ",peak1_hz,peak1_amplitude_m,peak2_hz,peak2_amplitude_m,peak3_hz,peak3_amplitude_m,mean_newton_iterations\n",
    );
    for p in &result.points {
        let _ = write!(
            out,
            "{},{},{},{},{},{}",
            rpm(p.lpr_speed_rpm),
            p.direction,
            p.motion.motion,
            p.motion.distinct_points,
            significant(p.motion.zero_one_k),
            p.poincare.len()
        );
        assert_eq!(p.sections.len(), result.sections.len(), "one entry per rub section");
        for (point, section) in p.sections.iter().zip(&result.sections) {
            let _ = write!(
                out,
                ",{},{},{},{},{},{},{},{},{},{}",
                significant(point.r_min_m),
                significant(point.r_max_m),
                significant(section.clearance_m),
                point.rub.name(),
                point.rub.code(),
                significant(point.contact_fraction),
                significant(point.max_normal_force_n),
                point.motion.motion,
                point.motion.distinct_points,
                significant(point.motion.zero_one_k)
            );
        }
        let peaks = p.spectrum.peaks(0.01);
        for k in 0..3 {
            match peaks.get(k) {
                Some((f, a)) => {
                    let _ = write!(out, ",{},{}", significant(*f), significant(*a));
                }
                None => out.push_str(",,"),
            }
        }
        let _ = writeln!(out, ",{}", significant(p.mean_iterations));
    }
    out
}

/// One case of a friction and coating study.
#[derive(Debug, Clone, Copy)]
pub struct StudyCase<'a> {
    /// The case's folder (its sweep's tables and pictures).
    pub folder: &'a str,
    pub friction_coefficient: f64,
    pub coating_modulus_pa: f64,
    pub result: &'a SweepResult,
}

/// Every case's [`summary_table`] in one table, each row led by its case's folder and parameters as
/// numbers. The cases' sweeps must have the same rub sections (one header).
pub fn study_summary_table(cases: &[StudyCase<'_>]) -> String {
    let mut out = String::from("case,friction_coefficient,coating_modulus_pa,");
    let Some(first) = cases.first() else { return out };
    out.push_str(summary_table(first.result).lines().next().unwrap_or_default());
    out.push('\n');
    for case in cases {
        let leading = format!(
            "{},{},{}",
            case.folder,
            significant(case.friction_coefficient),
            significant(case.coating_modulus_pa)
        );
        for line in summary_table(case.result).lines().skip(1) {
            let _ = writeln!(out, "{leading},{line}");
        }
    }
    out
}

/// Every Poincaré sample of the observed disk.
pub fn poincare_table(result: &SweepResult) -> String {
    let mut out = String::from(
        "lpr_speed_rpm,direction,revolution,x_m,y_m,theta_z_rad,vx_m_s,vy_m_s,theta_z_rate_rad_s\n",
    );
    for p in &result.points {
        for (k, s) in p.poincare.iter().enumerate() {
            let _ = writeln!(
                out,
                "{},{},{},{}",
                rpm(p.lpr_speed_rpm),
                p.direction,
                k + 1,
                s.iter().map(|v| significant(*v)).collect::<Vec<_>>().join(",")
            );
        }
    }
    out
}

/// The spectra behind the waterfall, up to `max_order` × the LPR frequency.
pub fn waterfall_table(result: &SweepResult, max_order: f64) -> String {
    let mut out = String::from("lpr_speed_rpm,direction,frequency_hz,order,amplitude_m\n");
    for p in &result.points {
        let f_l = p.lpr_speed_rpm / 60.0;
        for (f, a) in p.spectrum.frequency_hz.iter().zip(&p.spectrum.amplitude).skip(1) {
            if *f > max_order * f_l {
                break;
            }
            let _ = writeln!(
                out,
                "{},{},{},{},{}",
                rpm(p.lpr_speed_rpm),
                p.direction,
                significant(*f),
                significant(f / f_l),
                significant(*a)
            );
        }
    }
    out
}

fn direction_color(direction: Direction) -> RGBColor {
    match direction {
        Direction::Up => LPR_COLOR,
        Direction::Down => HPR_COLOR,
    }
}

fn speed_range(result: &SweepResult) -> (f64, f64) {
    let speeds: Vec<f64> = result.points.iter().map(|p| p.lpr_speed_rpm).collect();
    let (lo, hi) = range_of(&speeds, false);
    let margin = 0.02 * (hi - lo);
    (lo - margin, hi + margin)
}

/// Bifurcation diagram: Poincaré samples of the observed disk's x (top) and twist (bottom) against
/// speed, the up sweep's (blue) a little left of each speed and the down sweep's (red) a little right,
/// so that both show where they agree.
pub fn bifurcation_svg(result: &SweepResult, title: &str) -> Result<String, String> {
    let (s0, s1) = speed_range(result);
    // A fifth of the smallest spacing between the swept speeds (of the range for a single speed).
    let mut speeds: Vec<f64> = result.points.iter().map(|p| p.lpr_speed_rpm).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let spacing = speeds.windows(2).map(|w| w[1] - w[0]).fold(s1 - s0, f64::min);
    let side_rpm = 0.2 * spacing;
    picture((1100, 900), |root| {
        let root = titled(root, title, 22)?;
        let panels = root.split_evenly((2, 1));
        for (panel, (coordinate, scale, name)) in
            panels.iter().zip([(0usize, 1e6, "x (µm)"), (2usize, 1e6, "θz (µrad)")])
        {
            let values: Vec<f64> =
                result.points.iter().flat_map(|p| p.poincare.iter().map(|s| s[coordinate] * scale)).collect();
            let (v0, v1) = range_of(&values, true);
            let caption = format!("{}: Poincaré samples of {name}", result.observed_disk);
            let below = titled(panel, &caption, 16)?;
            let mut chart = ChartBuilder::on(&below)
                .margin(px(10))
                .x_label_area_size(px(40))
                .y_label_area_size(px(65))
                .build_cartesian_2d(s0..s1, v0..v1)
                .map_err(error)?;
            mesh(&mut chart, 13, 14)
                .x_desc("LPR speed (rpm)")
                .y_desc(name)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .draw()
                .map_err(error)?;
            for direction in [Direction::Up, Direction::Down] {
                let color = direction_color(direction);
                let shift = match direction {
                    Direction::Up => -side_rpm,
                    Direction::Down => side_rpm,
                };
                let dots: Vec<(f64, f64)> = result
                    .points
                    .iter()
                    .filter(|p| p.direction == direction)
                    .flat_map(|p| {
                        p.poincare.iter().map(move |s| (p.lpr_speed_rpm + shift, s[coordinate] * scale))
                    })
                    .collect();
                if dots.is_empty() {
                    continue;
                }
                chart
                    .draw_series(dots.iter().map(|&d| Circle::new(d, px(1), color.filled())))
                    .map_err(error)?
                    .label(match direction {
                        Direction::Up => "sweep up (left of each speed)",
                        Direction::Down => "sweep down (right of each speed)",
                    })
                    .legend(move |(x, y)| Circle::new((x + offset(10), y), px(3), color.filled()));
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 13)?;
        }
        Ok(())
    })
}

fn short_motion(motion: Motion) -> String {
    match motion {
        Motion::Periodic { period } => format!("P{period}"),
        Motion::QuasiPeriodic => "QP".to_string(),
        Motion::Chaotic => "C".to_string(),
        Motion::Aperiodic => "A".to_string(),
    }
}

fn rub_color(rub: RubType) -> RGBColor {
    match rub {
        RubType::None => RGBColor(230, 245, 230),
        RubType::Intermittent => RGBColor(255, 240, 200),
        RubType::Continuous => RGBColor(250, 215, 215),
    }
}

/// Rub-type map of rub section `section`: r_max and r_min there against speed with the clearance,
/// the background coloured by rub type and the motion classes written along the top (P5 period-5,
/// QP quasi-periodic, C chaotic, A aperiodic): the observed disk's in the first row, the rub
/// section's relative displacement in the second; one panel per sweep direction.
pub fn rub_map_svg(result: &SweepResult, section: usize, title: &str) -> Result<String, String> {
    let (s0, s1) = speed_range(result);
    let um = 1e6;
    let clearance_m = result.sections[section].clearance_m;
    let values: Vec<f64> = result
        .points
        .iter()
        .flat_map(|p| [p.sections[section].r_min_m * um, p.sections[section].r_max_m * um])
        .chain([clearance_m * um])
        .collect();
    let (_, top) = range_of(&values, true);
    let (v0, v1) = (0.0, top * 1.12);
    let directions: Vec<Direction> = [Direction::Up, Direction::Down]
        .into_iter()
        .filter(|d| result.points.iter().any(|p| p.direction == *d))
        .collect();
    picture((1100, 60 + 420 * directions.len() as u32), |root| {
        let root = titled(root, title, 20)?;
        let panels = root.split_evenly((directions.len(), 1));
        for (panel, &direction) in panels.iter().zip(&directions) {
            let points: Vec<_> = result.points.iter().filter(|p| p.direction == direction).collect();
            let caption = format!(
                "sweep {direction} — motion of {} (top row) and of the rub section (second row): Pn period-n, \
                 QP quasi-periodic, C chaotic, A aperiodic (too few samples to tell)",
                result.observed_disk
            );
            let below = titled(panel, &caption, 14)?;
            let mut chart = ChartBuilder::on(&below)
                .margin(px(12))
                .x_label_area_size(px(42))
                .y_label_area_size(px(70))
                .build_cartesian_2d(s0..s1, v0..v1)
                .map_err(error)?;
            mesh(&mut chart, 13, 14)
                .x_desc("LPR speed (rpm)")
                .y_desc("r at the rub section (µm)")
                .x_label_formatter(&|v| format!("{v:.0}"))
                .draw()
                .map_err(error)?;
            // Each point's rub type over half the distance to its neighbours.
            for (i, p) in points.iter().enumerate() {
                let left = if i == 0 { s0 } else { 0.5 * (points[i - 1].lpr_speed_rpm + p.lpr_speed_rpm) };
                let right = if i + 1 == points.len() {
                    s1
                } else {
                    0.5 * (points[i + 1].lpr_speed_rpm + p.lpr_speed_rpm)
                };
                chart
                    .draw_series([Rectangle::new(
                        [(left, v0), (right, v1)],
                        rub_color(p.sections[section].rub).filled(),
                    )])
                    .map_err(error)?;
            }
            for rub in [RubType::None, RubType::Intermittent, RubType::Continuous] {
                chart
                    .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
                    .map_err(error)?
                    .label(rub.name())
                    .legend(move |(x, y)| {
                        Rectangle::new(
                            [(x, y - offset(5)), (x + offset(18), y + offset(5))],
                            rub_color(rub).filled(),
                        )
                    });
            }
            let clearance = clearance_m * um;
            chart
                .draw_series(LineSeries::new([(s0, clearance), (s1, clearance)], BLACK.stroke_width(px(2))))
                .map_err(error)?
                .label("clearance ΔR")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + offset(18), y)], BLACK.stroke_width(px(2)))
                });
            let color = direction_color(direction);
            for dashed in [false, true] {
                let line: Vec<(f64, f64)> = points
                    .iter()
                    .map(|p| {
                        let at = &p.sections[section];
                        (p.lpr_speed_rpm, if dashed { at.r_min_m } else { at.r_max_m } * um)
                    })
                    .collect();
                let series = if dashed {
                    chart.draw_series(DashedLineSeries::new(
                        line.clone(),
                        px(6),
                        px(4),
                        color.stroke_width(px(2)),
                    ))
                } else {
                    chart.draw_series(LineSeries::new(line.clone(), color.stroke_width(px(2))))
                }
                .map_err(error)?;
                let end = if dashed { 8 } else { 18 };
                series.label(if dashed { "r_min" } else { "r_max" }).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + offset(end), y)], color.stroke_width(px(2)))
                });
                chart
                    .draw_series(line.iter().map(|&d| Circle::new(d, px(3), color.filled())))
                    .map_err(error)?;
            }
            // Two rows of motion classes: the observed disk on top, the rub section below it.
            for (row, motion_of) in [
                (0.03, (|p: &SweepPoint, _| p.motion.motion) as fn(&SweepPoint, usize) -> Motion),
                (0.08, |p: &SweepPoint, section| p.sections[section].motion.motion),
            ] {
                let labels = points.iter().map(|p| {
                    Text::new(
                        short_motion(motion_of(p, section)),
                        (p.lpr_speed_rpm, v1 - row * (v1 - v0)),
                        font(11).color(&BLACK),
                    )
                });
                chart.draw_series(labels).map_err(error)?;
            }
            draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 12)?;
        }
        Ok(())
    })
}

/// Waterfall: the amplitude spectrum of the observed disk's x at each speed (up sweep, or the only
/// one), frequency against speed, up to `max_order` × the LPR frequency.
pub fn waterfall_svg(result: &SweepResult, max_order: f64, title: &str) -> Result<String, String> {
    let points: Vec<_> = result.points.iter().filter(|p| p.direction == Direction::Up).collect();
    let (s0, s1) = speed_range(result);
    let f_max = points.iter().map(|p| max_order * p.lpr_speed_rpm / 60.0).fold(0.0, f64::max);
    let a_max = points
        .iter()
        .flat_map(|p| {
            p.spectrum
                .frequency_hz
                .iter()
                .zip(&p.spectrum.amplitude)
                .skip(1)
                .filter(|(f, _)| **f <= f_max)
                .map(|(_, a)| a * 1e6)
        })
        .fold(0.0, f64::max)
        .max(1e-9);
    picture((1100, 850), |root| {
        let below = titled(root, title, 20)?;
        let mut chart = ChartBuilder::on(&below)
            .margin(px(20))
            .build_cartesian_3d(0.0..f_max, 0.0..a_max, s0..s1)
            .map_err(error)?;
        draw_axes_3d(
            &mut chart,
            View3d { pitch: 0.45, yaw: 0.55, scale: 0.85 },
            12,
            3,
            [|v| format!("{v:.0} Hz"), |v| format!("{v:.1} µm"), |v| format!("{v:.0} rpm")],
        )?;
        // The order lines on the floor: each at f = order × Ω_L/2π over the swept speeds (up to the
        // plotted f_max), labelled at the lowest speed (the back of the floor), neighbours at staggered
        // heights.
        let swept = points.iter().map(|p| p.lpr_speed_rpm);
        let (low, high) =
            swept.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| (lo.min(s), hi.max(s)));
        for (k, (label, order)) in order_lines(result.speed_ratio, max_order).into_iter().enumerate() {
            if !low.is_finite() {
                break;
            }
            let top = high.min(f_max * 60.0 / order);
            let ends = [(order * low / 60.0, 0.0, low), (order * top / 60.0, 0.0, top)];
            chart
                .draw_series(DashedLineSeries::new(ends, px(5), px(4), ORDER_COLOR.stroke_width(px(1))))
                .map_err(error)?;
            let at = (ends[0].0, a_max * 0.04 * (k % 3) as f64, low);
            chart.draw_series([Text::new(label, at, font(12).color(&ORDER_COLOR))]).map_err(error)?;
        }
        for p in &points {
            let line: Vec<(f64, f64, f64)> = p
                .spectrum
                .frequency_hz
                .iter()
                .zip(&p.spectrum.amplitude)
                .skip(1)
                .filter(|(f, _)| **f <= f_max)
                .map(|(f, a)| (*f, a * 1e6, p.lpr_speed_rpm))
                .collect();
            chart.draw_series(LineSeries::new(line, LPR_COLOR.stroke_width(px(1)))).map_err(error)?;
        }
        Ok(())
    })
}

const ORDER_COLOR: RGBColor = RGBColor(110, 110, 110);

/// The orders a waterfall marks, up to `max_order` of the LPR frequency: the LPR's harmonics 1×L,
/// 2×L, …, the HPR's 1×H and 2×H at |λ| and 2|λ| (λ = Ω_H/Ω_L), and their combination tones H − L and
/// H + L, the frequencies rub between counter-rotating shafts brings out.
pub fn order_lines(speed_ratio: Option<f64>, max_order: f64) -> Vec<(String, f64)> {
    let mut lines: Vec<(String, f64)> =
        (1..=max_order.floor() as usize).map(|k| (format!("{k}×L"), k as f64)).collect();
    if let Some(ratio) = speed_ratio.map(f64::abs).filter(|r| *r > 0.0) {
        lines.push(("1×H".into(), ratio));
        lines.push(("2×H".into(), 2.0 * ratio));
        if (ratio - 1.0).abs() > 1e-9 {
            lines.push((if ratio > 1.0 { "H−L" } else { "L−H" }.into(), (ratio - 1.0).abs()));
        }
        lines.push(("H+L".into(), ratio + 1.0));
    }
    // Orders that coincide with one listed before keep the first label.
    let mut kept: Vec<(String, f64)> = Vec::new();
    for (label, order) in lines {
        if order <= max_order + 1e-9 && !kept.iter().any(|(_, o)| (o - order).abs() < 1e-9) {
            kept.push((label, order));
        }
    }
    kept.sort_by(|a, b| a.1.total_cmp(&b.1));
    kept
}

/// r_max at the first rub section against speed (up sweeps) for every case of a study, with the
/// clearance.
pub fn study_svg(results: &[(String, SweepResult)]) -> Result<String, String> {
    if results.iter().any(|(_, r)| r.sections.is_empty()) {
        return Err("a parameter study needs a rub section".into());
    }
    let speeds: Vec<f64> =
        results.iter().flat_map(|(_, r)| r.points.iter().map(|p| p.lpr_speed_rpm)).collect();
    let values: Vec<f64> =
        results.iter().flat_map(|(_, r)| r.points.iter().map(|p| p.sections[0].r_max_m * 1e6)).collect();
    let (s0, s1) = range_of(&speeds, true);
    let (_, v1) = range_of(&values, true);
    let palette = [PALETTE[0], PALETTE[3], PALETTE[2], PALETTE[4], PALETTE[1], PALETTE[9]];
    picture((1100, 650), |root| {
        let title = "Parameter study: largest relative radial displacement at the rub section (up solid, down dashed)";
        let below = titled(root, title, 18)?;
        let mut chart = ChartBuilder::on(&below)
            .margin(px(15))
            .x_label_area_size(px(45))
            .y_label_area_size(px(70))
            .build_cartesian_2d(s0..s1, 0.0..v1 * 1.05)
            .map_err(error)?;
        mesh(&mut chart, 12, 12)
            .x_desc("LPR speed (rpm)")
            .y_desc("r_max (µm)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(error)?;
        let clearance = results[0].1.sections[0].clearance_m * 1e6;
        chart
            .draw_series(LineSeries::new([(s0, clearance), (s1, clearance)], BLACK.stroke_width(px(2))))
            .map_err(error)?
            .label("clearance")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + offset(18), y)], BLACK.stroke_width(px(2))));
        for (k, (title, result)) in results.iter().enumerate() {
            let color = palette[k % palette.len()];
            let line = |direction: Direction| -> Vec<(f64, f64)> {
                result
                    .points
                    .iter()
                    .filter(|p| p.direction == direction)
                    .map(|p| (p.lpr_speed_rpm, p.sections[0].r_max_m * 1e6))
                    .collect()
            };
            let (up, down) = (line(Direction::Up), line(Direction::Down));
            chart
                .draw_series(LineSeries::new(up.clone(), color.stroke_width(px(2))))
                .map_err(error)?
                .label(title.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + offset(18), y)], color.stroke_width(px(2)))
                });
            chart.draw_series(up.iter().map(|&d| Circle::new(d, px(3), color.filled()))).map_err(error)?;
            // The down sweep (a continuation's way back), where its rub types part from the up sweep's.
            if !down.is_empty() {
                chart
                    .draw_series(DashedLineSeries::new(down.clone(), px(6), px(4), color.stroke_width(px(2))))
                    .map_err(error)?;
                chart
                    .draw_series(down.iter().map(|&d| Circle::new(d, px(3), color.stroke_width(px(1)))))
                    .map_err(error)?;
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 12)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::order_lines;

    #[test]
    fn the_waterfall_marks_each_rotors_orders_and_their_combination_tones() {
        let orders = |ratio, max| -> Vec<(String, f64)> { order_lines(ratio, max) };
        let labels = |lines: Vec<(String, f64)>| lines.into_iter().map(|(l, _)| l).collect::<Vec<_>>();
        assert_eq!(labels(orders(Some(-1.2), 4.0)), ["H−L", "1×L", "1×H", "2×L", "H+L", "2×H", "3×L", "4×L"]);
        let counter = orders(Some(-1.2), 4.0);
        assert!((counter[0].1 - 0.2).abs() < 1e-12 && (counter[4].1 - 2.2).abs() < 1e-12);
        // A single rotor has its harmonics alone; at |λ| = 1 the HPR's lines are the LPR's.
        assert_eq!(labels(orders(None, 2.5)), ["1×L", "2×L"]);
        assert_eq!(labels(orders(Some(1.0), 3.0)), ["1×L", "2×L", "3×L"]);
    }
}

//! Pictures of the modal analyses: the Campbell diagram, the stability map, the mode shapes and the
//! modes' whirl in 3-D.

use super::plot::{
    Area, HPR_COLOR, LPR_COLOR, Mark, PLANAR_COLOR, TORSION_COLOR, View3d, draw_axes_3d, error, font, mesh,
    picture_with_legend, px, range_of, titled,
};
use crate::analysis::campbell::BranchPoint;
use crate::analysis::critical::excitation_frequency_hz;
use crate::analysis::mode_shapes::{Landmark, LandmarkKind, ModeShape, NodeDeflection};
use crate::analysis::stability::Onset;
use crate::analysis::study::CampbellCase;
use crate::config::RotorId;
use crate::model::NodeKind;
use crate::solve::modal::{ModeKind, Whirl};
use faer::c64;
use plotters::prelude::*;

/// How a branch segment is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Trace {
    Whirl(RotorId, Whirl),
    Torsion(RotorId),
}

impl Trace {
    fn of(point: &BranchPoint) -> Trace {
        match point.kind {
            ModeKind::Torsional => Trace::Torsion(point.dominant_rotor),
            ModeKind::Lateral => Trace::Whirl(point.dominant_rotor, point.whirl_of_dominant()),
        }
    }

    fn color(self) -> RGBColor {
        match self {
            Trace::Torsion(_) => TORSION_COLOR,
            Trace::Whirl(_, Whirl::Planar | Whirl::None) => PLANAR_COLOR,
            Trace::Whirl(RotorId::Lpr, _) => LPR_COLOR,
            Trace::Whirl(RotorId::Hpr, _) => HPR_COLOR,
        }
    }

    fn dashed(self) -> bool {
        matches!(self, Trace::Whirl(_, Whirl::Backward) | Trace::Torsion(_))
    }

    /// The legend entry of a branch drawn in this look.
    fn legend_entry(self) -> (String, Mark) {
        (self.legend(), Mark::Line { color: self.color(), dashed: self.dashed(), width: 2 })
    }

    fn legend(self) -> String {
        match self {
            Trace::Torsion(rotor) => format!("{rotor} torsion"),
            Trace::Whirl(rotor, whirl) => match whirl {
                Whirl::Forward => format!("{rotor}-dominated, forward whirl"),
                Whirl::Backward => format!("{rotor}-dominated, backward whirl"),
                _ => format!("{rotor}-dominated, planar"),
            },
        }
    }
}

/// Clips the segment (x0, y0)–(x1, y1) to y in [0, y_max]; `None` when it lies outside.
fn clip(mut a: (f64, f64), mut b: (f64, f64), y_max: f64) -> Option<[(f64, f64); 2]> {
    for limit in [0.0, y_max] {
        let inside = |p: (f64, f64)| if limit == 0.0 { p.1 >= 0.0 } else { p.1 <= y_max };
        match (inside(a), inside(b)) {
            (true, true) => {}
            (false, false) => return None,
            (ia, _) => {
                let t = (limit - a.1) / (b.1 - a.1);
                let cut = (a.0 + t * (b.0 - a.0), limit);
                if ia { b = cut } else { a = cut }
            }
        }
    }
    Some([a, b])
}

/// The Campbell diagram of one case: each branch coloured by its dominant rotor, solid for forward and
/// dashed for backward whirl (as its label, at the highest speed), the excitation lines, and the
/// critical speeds marked; the legend beside the plot, where it covers no curve.
pub fn campbell_svg(case: &CampbellCase, title: &str) -> Result<String, String> {
    let diagram = &case.diagram;
    let speeds = &diagram.speeds_rpm;
    let (x_min, x_max) = (speeds[0], *speeds.last().expect("speeds"));
    let y_max = diagram.max_frequency_hz;
    picture_with_legend(700, title, 22, 14, |plot| {
        let mut legend: Vec<(String, Mark)> = Vec::new();
        let mut chart = ChartBuilder::on(plot)
            .margin(px(15))
            .x_label_area_size(px(50))
            .y_label_area_size(px(65))
            .build_cartesian_2d(x_min..x_max, 0.0..y_max)
            .map_err(error)?;
        mesh(&mut chart, 15, 17)
            .x_desc("LPR speed (rpm)")
            .y_desc("Frequency (Hz)")
            .x_labels(13)
            .y_labels(11)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(error)?;

        // Each branch in one look, that of its label (dominant rotor and whirl at the highest speed):
        // a mode that is planar at rest, or whose dominant rotor changes as it veers, keeps the colour
        // and dash its name gives (campbell.csv has the whirl and energy share at every speed). Runs
        // break where the branch leaves the plotted frequencies.
        let mut runs: Vec<(Trace, Vec<(f64, f64)>)> = Vec::new();
        for branch in &diagram.branches {
            let trace = Trace::of(branch.reference_point());
            let mut current: Option<(Trace, Vec<(f64, f64)>)> = None;
            for i in 0..speeds.len() - 1 {
                let a = (speeds[i], branch.points[i].frequency_hz);
                let b = (speeds[i + 1], branch.points[i + 1].frequency_hz);
                let segment = clip(a, b, y_max);
                match (&mut current, segment) {
                    (Some((t, points)), Some([start, end]))
                        if *t == trace && points.last() == Some(&start) =>
                    {
                        points.push(end);
                    }
                    (_, segment) => {
                        runs.extend(current.take());
                        current = segment.map(|[start, end]| (trace, vec![start, end]));
                    }
                }
            }
            runs.extend(current);
        }
        let mut traces: Vec<Trace> = runs.iter().map(|(t, _)| *t).collect();
        traces.sort_by_key(|t| t.legend());
        traces.dedup();
        for trace in traces {
            let style = trace.color().stroke_width(px(2));
            for (index, (_, points)) in runs.iter().filter(|(t, _)| *t == trace).enumerate() {
                if trace.dashed() {
                    chart.draw_series(DashedLineSeries::new(points.iter().copied(), px(6), px(4), style))
                } else {
                    chart.draw_series(LineSeries::new(points.iter().copied(), style))
                }
                .map_err(error)?;
                if index == 0 {
                    legend.push(trace.legend_entry());
                }
            }
        }

        for rotor in RotorId::BOTH.into_iter().filter(|r| diagram.rotors.contains(r)) {
            let line = |rpm: f64| excitation_frequency_hz(diagram.speed_ratio, rotor, rpm);
            let end = if line(x_max) > y_max { x_max * y_max / line(x_max) } else { x_max };
            let points = [(x_min, line(x_min)), (end, line(end))];
            let style = BLACK.stroke_width(px(1));
            let label = match rotor {
                RotorId::Lpr => "LPR unbalance, f = Ω_L/2π".to_string(),
                RotorId::Hpr => format!("HPR unbalance, f = {:.3}·Ω_L/2π", diagram.speed_ratio.abs()),
            };
            match rotor {
                RotorId::Lpr => chart.draw_series(LineSeries::new(points, style)),
                RotorId::Hpr => chart.draw_series(DashedLineSeries::new(points, px(10), px(5), style)),
            }
            .map_err(error)?;
            legend.push((label, Mark::Line { color: BLACK, dashed: rotor == RotorId::Hpr, width: 1 }));
        }

        let critical: Vec<_> = case.crossings.iter().filter(|c| c.is_critical()).collect();
        chart
            .draw_series(
                critical
                    .iter()
                    .map(|c| Circle::new((c.lpr_speed_rpm, c.frequency_hz), px(5), BLACK.filled())),
            )
            .map_err(error)?;
        legend.push(("critical speed".into(), Mark::Dot(BLACK)));
        chart
            .draw_series(critical.iter().map(|c| {
                Text::new(
                    format!("{:.0}", c.lpr_speed_rpm),
                    (c.lpr_speed_rpm, c.frequency_hz + 0.015 * y_max),
                    font(13),
                )
            }))
            .map_err(error)?;

        Ok(legend)
    })
}

/// The highest log decrement a stability map shows: above it a mode is far from unstable, and its
/// branch would flatten the ones near zero.
const STABILITY_MAP_TOP: f64 = 1.5;

/// The stability map of one case: every branch's log decrement against speed (coloured and dashed
/// as in the Campbell diagram, one look a branch), the zero line, and the onset of instability marked;
/// the legend beside the plot.
pub fn stability_svg(case: &CampbellCase, onset: Option<&Onset>, title: &str) -> Result<String, String> {
    let diagram = &case.diagram;
    let speeds = &diagram.speeds_rpm;
    let (x_min, x_max) = (speeds[0], *speeds.last().expect("speeds"));
    let shown = |p: &BranchPoint| p.frequency_hz <= diagram.max_frequency_hz;
    let values: Vec<f64> = diagram
        .branches
        .iter()
        .flat_map(|b| b.points.iter().filter(|p| shown(p)).map(|p| p.log_decrement))
        .collect();
    let lowest = values.iter().copied().fold(0.0, f64::min);
    let highest = values.iter().copied().fold(0.0, f64::max).min(STABILITY_MAP_TOP);
    let (y_min, y_max) = range_of(&[lowest, highest], true);
    picture_with_legend(650, title, 20, 13, |plot| {
        let mut legend: Vec<(String, Mark)> = Vec::new();
        let mut chart = ChartBuilder::on(plot)
            .margin(px(15))
            .x_label_area_size(px(50))
            .y_label_area_size(px(65))
            .build_cartesian_2d(x_min.min(x_max - 1.0)..x_max, y_min..y_max)
            .map_err(error)?;
        mesh(&mut chart, 15, 17)
            .x_desc("LPR speed (rpm)")
            .y_desc(format!("log decrement (shown up to {STABILITY_MAP_TOP})"))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(error)?;
        chart
            .draw_series(LineSeries::new([(x_min, 0.0), (x_max, 0.0)], BLACK.stroke_width(px(1))))
            .map_err(error)?;
        let mut labelled: Vec<Trace> = Vec::new();
        for branch in &diagram.branches {
            let trace = Trace::of(branch.reference_point());
            for k in 0..speeds.len().saturating_sub(1) {
                let (a, b) = (&branch.points[k], &branch.points[k + 1]);
                if !(shown(a) && shown(b)) || a.log_decrement > y_max && b.log_decrement > y_max {
                    continue;
                }
                let points =
                    [(speeds[k], a.log_decrement.min(y_max)), (speeds[k + 1], b.log_decrement.min(y_max))];
                let style = trace.color().stroke_width(px(2));
                if trace.dashed() {
                    chart.draw_series(DashedLineSeries::new(points, px(6), px(4), style))
                } else {
                    chart.draw_series(LineSeries::new(points, style))
                }
                .map_err(error)?;
                if !labelled.contains(&trace) {
                    labelled.push(trace);
                    legend.push(trace.legend_entry());
                }
            }
        }
        if let Some(onset) = onset {
            let x = onset.lpr_speed_rpm;
            chart
                .draw_series(DashedLineSeries::new(
                    [(x, y_min), (x, y_max)],
                    px(4),
                    px(4),
                    BLACK.stroke_width(px(1)),
                ))
                .map_err(error)?;
            legend.push((
                format!("onset of instability, {x:.0} rpm ({:.1} Hz)", onset.mode.frequency_hz),
                Mark::Line { color: BLACK, dashed: true, width: 1 },
            ));
        }
        Ok(legend)
    })
}

/// Mode shapes in a grid of panels: the deflected line of each rotor along z (torsion for torsional
/// modes), its supports marked by triangles below it and its disks by bars on it.
pub fn mode_shapes_svg(shapes: &[ModeShape], landmarks: &[Landmark], title: &str) -> Result<String, String> {
    let columns = 2usize;
    let rows = shapes.len().div_ceil(columns).max(1);
    // One legend for every panel, beside them.
    picture_with_legend(60 + 260 * rows as u32, title, 22, 13, |plot| {
        let mut legend = rotor_entries(&shapes.iter().collect::<Vec<_>>(), 2);
        if landmarks.iter().any(|m| m.kind == LandmarkKind::Support) {
            legend.push(("support".into(), Mark::Triangle(PLANAR_COLOR)));
        }
        if landmarks.iter().any(|m| m.kind == LandmarkKind::Disk) {
            legend.push(("disk".into(), Mark::Bar(PLANAR_COLOR)));
        }
        let panels = plot.split_evenly((rows, columns));
        let z_all: Vec<f64> = shapes.iter().flat_map(|s| s.nodes.iter().map(|n| n.z_m)).collect();
        let z_min = z_all.iter().copied().fold(f64::INFINITY, f64::min);
        let z_max = z_all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        for (shape, panel) in shapes.iter().zip(panels.iter()) {
            draw_mode_panel(panel, shape, landmarks, z_min, z_max)?;
        }
        Ok(legend)
    })
}

/// The modes' whirl in 3-D, one panel a mode: at every shaft node the orbit it traces over a period
/// (x = Re(X e^{iθ}), y = Re(Y e^{iθ}), θ over a turn) set along z, and the deflected line at θ = 0,
/// each rotor in its colour (torsional modes, which do not whirl, are left out).
pub fn mode_orbits_svg(shapes: &[ModeShape], title: &str) -> Result<String, String> {
    let lateral: Vec<&ModeShape> = shapes.iter().filter(|s| s.kind == ModeKind::Lateral).collect();
    let columns = 2usize;
    let rows = lateral.len().div_ceil(columns).max(1);
    let z_all: Vec<f64> = lateral.iter().flat_map(|s| s.nodes.iter().map(|n| n.z_m)).collect();
    let (z_min, z_max) = range_of(&z_all, false);
    picture_with_legend(60 + 380 * rows as u32, title, 22, 13, |plot| {
        let mut legend = rotor_entries(&lateral, 2);
        legend.push((
            "a node's orbit over a period".into(),
            Mark::Line { color: PLANAR_COLOR, dashed: false, width: 1 },
        ));
        legend.push((
            "the deflected line at θ = 0".into(),
            Mark::Line { color: PLANAR_COLOR, dashed: false, width: 2 },
        ));
        for (shape, panel) in lateral.iter().zip(plot.split_evenly((rows, columns)).iter()) {
            let shaft: Vec<_> = shape.nodes.iter().filter(|n| n.kind == NodeKind::Shaft).collect();
            // The shape scaled so that its largest orbit has semi-major axis 1.
            let largest = shaft.iter().map(|n| n.orbit_major).fold(0.0, f64::max);
            let scale = if largest > 0.0 { 1.0 / largest } else { 1.0 };
            let below = titled(panel, &format!("{} (z along the rotor, m; x, y)", shape.title()), 15)?;
            let mut chart = ChartBuilder::on(&below)
                .margin(px(8))
                .build_cartesian_3d(z_min..z_max, -1.1..1.1, -1.1..1.1)
                .map_err(error)?;
            let view = View3d { pitch: 0.35, yaw: 0.6, scale: 0.8 };
            draw_axes_3d(&mut chart, view, 10, 2, [|v| format!("{v:.2}"); 3])?;
            for (rotor, color) in [(RotorId::Lpr, LPR_COLOR), (RotorId::Hpr, HPR_COLOR)] {
                let nodes: Vec<_> = shaft.iter().filter(|n| n.rotor == rotor).collect();
                if nodes.is_empty() {
                    continue;
                }
                let at = |n: &NodeDeflection, theta: f64| {
                    let turn = c64::new(theta.cos(), theta.sin());
                    (n.z_m, (n.x * turn).re * scale, (n.y * turn).re * scale)
                };
                for node in &nodes {
                    let orbit: Vec<(f64, f64, f64)> =
                        (0..=48).map(|k| at(node, k as f64 * std::f64::consts::TAU / 48.0)).collect();
                    chart
                        .draw_series(LineSeries::new(orbit, color.mix(0.7).stroke_width(px(1))))
                        .map_err(error)?;
                }
                let line: Vec<(f64, f64, f64)> = nodes.iter().map(|n| at(n, 0.0)).collect();
                chart.draw_series(LineSeries::new(line, color.stroke_width(px(2)))).map_err(error)?;
            }
        }
        Ok(legend)
    })
}

fn draw_mode_panel(
    panel: &Area<'_>,
    shape: &ModeShape,
    landmarks: &[Landmark],
    z_min: f64,
    z_max: f64,
) -> Result<(), String> {
    let below = titled(panel, &shape.title(), 16)?;
    let mut chart = ChartBuilder::on(&below)
        .margin(px(8))
        .x_label_area_size(px(35))
        .y_label_area_size(px(45))
        .build_cartesian_2d(z_min..z_max, -1.15..1.15)
        .map_err(error)?;
    let y_desc = match shape.kind {
        ModeKind::Lateral => "deflection",
        ModeKind::Torsional => "twist",
    };
    mesh(&mut chart, 12, 13).x_desc("z (m)").y_desc(y_desc).draw().map_err(error)?;
    // Deflections are normalised to the largest translation; rescale so the largest plotted value is 1.
    let largest = shape.nodes.iter().map(|n| n.deflection.abs()).fold(0.0, f64::max);
    let scale = if largest > 0.0 { 1.0 / largest } else { 1.0 };
    for (rotor, color) in [(RotorId::Lpr, LPR_COLOR), (RotorId::Hpr, HPR_COLOR)] {
        let points: Vec<(f64, f64)> =
            // The shaft's line: a pedestal's or a casing's node beside it is not on it.
            shape.nodes.iter().filter(|n| n.rotor == rotor && n.kind == NodeKind::Shaft).map(|n| (n.z_m, n.deflection * scale)).collect();
        if points.is_empty() {
            continue;
        }
        chart.draw_series(LineSeries::new(points.clone(), color.stroke_width(px(2)))).map_err(error)?;
        chart.draw_series(points.iter().map(|&p| Circle::new(p, px(2), color.filled()))).map_err(error)?;
        // The rotor's supports as triangles below its line and its disks as bars on it, at their z.
        let deflection_at = |z: f64| {
            points.iter().min_by(|a, b| (a.0 - z).abs().total_cmp(&(b.0 - z).abs())).map_or(0.0, |p| p.1)
        };
        for mark in landmarks.iter().filter(|m| m.rotor == rotor) {
            match mark.kind {
                LandmarkKind::Support => {
                    chart
                        .draw_series([TriangleMarker::new((mark.z_m, -1.05), px(6), color.filled())])
                        .map_err(error)?;
                }
                LandmarkKind::Disk => {
                    let y = deflection_at(mark.z_m);
                    chart
                        .draw_series([Rectangle::new(
                            [
                                (mark.z_m - 0.004 * (z_max - z_min), y - 0.12),
                                (mark.z_m + 0.004 * (z_max - z_min), y + 0.12),
                            ],
                            color.mix(0.6).filled(),
                        )])
                        .map_err(error)?;
                }
            }
        }
    }
    Ok(())
}

/// The rotors drawn in `shapes`, in their colours: the legend entries of the mode pictures.
fn rotor_entries(shapes: &[&ModeShape], width: u32) -> Vec<(String, Mark)> {
    [(RotorId::Lpr, LPR_COLOR), (RotorId::Hpr, HPR_COLOR)]
        .into_iter()
        .filter(|(rotor, _)| shapes.iter().any(|s| s.nodes.iter().any(|n| n.rotor == *rotor)))
        .map(|(rotor, color)| (rotor.name().to_string(), Mark::Line { color, dashed: false, width }))
        .collect()
}

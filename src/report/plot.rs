//! Pictures as SVG text (plotters' SVG backend): the Campbell diagram, the stability map and the mode
//! shapes.

use crate::analysis::campbell::BranchPoint;
use crate::analysis::critical::excitation_frequency_hz;
use crate::analysis::harmonic_orbit::HarmonicOrbit;
use crate::analysis::mode_shapes::{Landmark, LandmarkKind, ModeShape, NodeDeflection};
use crate::analysis::stability::Onset;
use crate::analysis::study::CampbellCase;
use crate::config::RotorId;
use crate::model::NodeKind;
use crate::solve::modal::{ModeKind, Whirl};
use faer::c64;
use plotters::coord::Shift;
use plotters::coord::combinators::LogCoord;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

pub(crate) const LPR_COLOR: RGBColor = RGBColor(31, 119, 180);
pub(crate) const HPR_COLOR: RGBColor = RGBColor(214, 39, 40);
pub(crate) const TORSION_COLOR: RGBColor = RGBColor(44, 160, 44);
pub(crate) const PLANAR_COLOR: RGBColor = RGBColor(127, 127, 127);
pub(crate) const FONT: &str = "sans-serif";

/// Colours of successive curves of one kind (a qualitative palette).
pub(crate) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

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

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mark {
    Line { color: RGBColor, dashed: bool, width: u32 },
    Dot(RGBColor),
}

/// A legend in an area of its own beside a chart (where it covers no curve): `entries` in a framed
/// box at its top left, in `font_size` points.
pub(crate) fn legend_beside(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[(String, Mark)],
    font_size: u32,
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .margin_top(40)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
        .map_err(error)?;
    for (label, mark) in entries.iter().cloned() {
        // A dashed line's mark is a short stroke (as the other legends draw it), a dot's a square.
        let (from, to, color, width) = match mark {
            Mark::Line { color, dashed, width } => (0, if dashed { 8 } else { 20 }, color, width),
            Mark::Dot(color) => (6, 14, color, 8),
        };
        chart.draw_series(std::iter::empty::<Circle<(f64, f64), u32>>()).map_err(error)?.label(label).legend(
            move |(x, y)| PathElement::new(vec![(x + from, y), (x + to, y)], color.stroke_width(width)),
        );
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, font_size)
}

/// The series labels of `chart` in a framed box at `position`, in `font_size` points.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, font_size))
        .draw()
        .map_err(error)
}

pub(crate) fn error(e: impl std::fmt::Debug) -> String {
    format!("drawing failed: {e:?}")
}

/// A plotting range covering the finite values (with 5 % margins when `pad`), never empty.
pub(crate) fn range_of(values: &[f64], pad: bool) -> (f64, f64) {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE) {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - half, hi + half);
    }
    let margin = if pad { 0.05 * span } else { 0.0 };
    (lo - margin, hi + margin)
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

/// The amplitude (logarithmic) and phase axes of a Bode plot.
pub(crate) type AmplitudeChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, LogCoord<f64>>>;
pub(crate) type PhaseChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The size of a Bode plot's labels: one figure wide, or one of several panels side by side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BodeSize {
    Full,
    Panel,
}

/// A Bode plot's two charts over LPR speeds `x` (rpm): the semi-major axis on a log scale `amplitude`
/// (µm) in `upper`, with an optional caption, and the x phase lag (0–360°) in `lower`.
pub(crate) fn bode_axes<'a, 'b>(
    upper: &'a DrawingArea<SVGBackend<'b>, Shift>,
    lower: &'a DrawingArea<SVGBackend<'b>, Shift>,
    x: (f64, f64),
    amplitude: (f64, f64),
    caption: Option<&str>,
    size: BodeSize,
) -> Result<(AmplitudeChart<'a, 'b>, PhaseChart<'a, 'b>), String> {
    let (margin, labels, label_font, desc_font, y_area) = match size {
        BodeSize::Full => (15, 11, 14, 16, 75),
        BodeSize::Panel => (12, 8, 13, 15, 70),
    };
    let mut builder = ChartBuilder::on(upper);
    if let Some(caption) = caption {
        builder.caption(caption, (FONT, 15));
    }
    let mut amplitude_chart = builder
        .margin(margin)
        .x_label_area_size(35)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x.0..x.1, (amplitude.0..amplitude.1).log_scale())
        .map_err(error)?;
    amplitude_chart
        .configure_mesh()
        .y_desc("Semi-major axis (µm, 0-peak)")
        .x_labels(labels)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v}"))
        .label_style((FONT, label_font))
        .axis_desc_style((FONT, desc_font))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(error)?;
    let mut phase_chart = ChartBuilder::on(lower)
        .margin(margin)
        .x_label_area_size(45)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x.0..x.1, 0.0..360.0)
        .map_err(error)?;
    phase_chart
        .configure_mesh()
        .x_desc("LPR speed (rpm)")
        .y_desc("x phase lag (°)")
        .x_labels(labels)
        .y_labels(9)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT, label_font))
        .axis_desc_style((FONT, desc_font))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(error)?;
    Ok((amplitude_chart, phase_chart))
}

/// The x phase lag (°) of harmonic orbits against speed, as runs to draw: broken where the lag wraps
/// through 0/360° (no vertical jumps) and left out where the semi-major axis is at most
/// `floor_fraction` of the curve's largest (0: where it is zero and has no phase; a measured curve's
/// noise has a phase that means nothing).
pub(crate) fn phase_runs(curve: &[(f64, HarmonicOrbit)], floor_fraction: f64) -> Vec<Vec<(f64, f64)>> {
    let floor = floor_fraction * curve.iter().map(|(_, o)| o.semi_major()).fold(0.0, f64::max);
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for &(speed, orbit) in curve {
        let run = runs.last_mut().expect("a run");
        if orbit.semi_major() <= floor {
            if !run.is_empty() {
                runs.push(Vec::new());
            }
            continue;
        }
        let lag = orbit.probe(0.0).phase_lag_rad.to_degrees();
        if run.last().is_some_and(|&(_, last)| (lag - last).abs() > 180.0) {
            runs.push(Vec::new());
        }
        runs.last_mut().expect("a run").push((speed, lag));
    }
    runs.into_iter().filter(|r| r.len() > 1).collect()
}

type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;

/// `root` filled white and titled, split into a 1000 px wide plot and the legend column beside it.
fn with_legend_column<'b>(
    root: &Area<'b>,
    title: &str,
    font_size: u32,
) -> Result<(Area<'b>, Area<'b>), String> {
    root.fill(&WHITE).map_err(error)?;
    let titled = root.titled(title, (FONT, font_size)).map_err(error)?;
    Ok(titled.split_horizontally(1000))
}

/// The width of the legend column beside a Campbell diagram or a stability map, px.
const LEGEND_WIDTH: u32 = 300;

/// The Campbell diagram of one case: each branch coloured by its dominant rotor, solid for forward and
/// dashed for backward whirl (as its label, at the highest speed), the excitation lines, and the
/// critical speeds marked; the legend beside the plot, where it covers no curve.
pub fn campbell_svg(case: &CampbellCase, title: &str) -> Result<String, String> {
    let diagram = &case.diagram;
    let speeds = &diagram.speeds_rpm;
    let (x_min, x_max) = (speeds[0], *speeds.last().expect("speeds"));
    let y_max = diagram.max_frequency_hz;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000 + LEGEND_WIDTH, 700)).into_drawing_area();
        let (plot, beside) = with_legend_column(&root, title, 22)?;
        let mut legend: Vec<(String, Mark)> = Vec::new();
        let mut chart = ChartBuilder::on(&plot)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(65)
            .build_cartesian_2d(x_min..x_max, 0.0..y_max)
            .map_err(error)?;
        chart
            .configure_mesh()
            .x_desc("LPR speed (rpm)")
            .y_desc("Frequency (Hz)")
            .x_labels(13)
            .y_labels(11)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235))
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
            let style = trace.color().stroke_width(2);
            for (index, (_, points)) in runs.iter().filter(|(t, _)| *t == trace).enumerate() {
                if trace.dashed() {
                    chart.draw_series(DashedLineSeries::new(points.iter().copied(), 6, 4, style))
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
            let style = BLACK.stroke_width(1);
            let label = match rotor {
                RotorId::Lpr => "LPR unbalance, f = Ω_L/2π".to_string(),
                RotorId::Hpr => format!("HPR unbalance, f = {:.3}·Ω_L/2π", diagram.speed_ratio.abs()),
            };
            match rotor {
                RotorId::Lpr => chart.draw_series(LineSeries::new(points, style)),
                RotorId::Hpr => chart.draw_series(DashedLineSeries::new(points, 10, 5, style)),
            }
            .map_err(error)?;
            legend.push((label, Mark::Line { color: BLACK, dashed: rotor == RotorId::Hpr, width: 1 }));
        }

        let critical: Vec<_> = case.crossings.iter().filter(|c| c.is_critical()).collect();
        chart
            .draw_series(
                critical.iter().map(|c| Circle::new((c.lpr_speed_rpm, c.frequency_hz), 5, BLACK.filled())),
            )
            .map_err(error)?;
        legend.push(("critical speed".into(), Mark::Dot(BLACK)));
        chart
            .draw_series(critical.iter().map(|c| {
                Text::new(
                    format!("{:.0}", c.lpr_speed_rpm),
                    (c.lpr_speed_rpm, c.frequency_hz + 0.015 * y_max),
                    (FONT, 13),
                )
            }))
            .map_err(error)?;

        legend_beside(&beside, &legend, 14)?;
        root.present().map_err(error)?;
    }
    Ok(svg)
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
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000 + LEGEND_WIDTH, 650)).into_drawing_area();
        let (plot, beside) = with_legend_column(&root, title, 20)?;
        let mut legend: Vec<(String, Mark)> = Vec::new();
        let mut chart = ChartBuilder::on(&plot)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(65)
            .build_cartesian_2d(x_min.min(x_max - 1.0)..x_max, y_min..y_max)
            .map_err(error)?;
        chart
            .configure_mesh()
            .x_desc("LPR speed (rpm)")
            .y_desc(format!("log decrement (shown up to {STABILITY_MAP_TOP})"))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(error)?;
        chart
            .draw_series(LineSeries::new([(x_min, 0.0), (x_max, 0.0)], BLACK.stroke_width(1)))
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
                let style = trace.color().stroke_width(2);
                if trace.dashed() {
                    chart.draw_series(DashedLineSeries::new(points, 6, 4, style))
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
                .draw_series(DashedLineSeries::new([(x, y_min), (x, y_max)], 4, 4, BLACK.stroke_width(1)))
                .map_err(error)?;
            legend.push((
                format!("onset of instability, {x:.0} rpm ({:.1} Hz)", onset.mode.frequency_hz),
                Mark::Line { color: BLACK, dashed: true, width: 1 },
            ));
        }
        legend_beside(&beside, &legend, 13)?;
        root.present().map_err(error)?;
    }
    Ok(svg)
}

/// Mode shapes in a grid of panels: the deflected line of each rotor along z (torsion for torsional
/// modes), its supports marked by triangles below it and its disks by bars on it.
pub fn mode_shapes_svg(shapes: &[ModeShape], landmarks: &[Landmark], title: &str) -> Result<String, String> {
    let columns = 2usize;
    let rows = shapes.len().div_ceil(columns).max(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 60 + 260 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(error)?;
        let root = root.titled(title, (FONT, 22)).map_err(error)?;
        let panels = root.split_evenly((rows, columns));
        let z_all: Vec<f64> = shapes.iter().flat_map(|s| s.nodes.iter().map(|n| n.z_m)).collect();
        let z_min = z_all.iter().copied().fold(f64::INFINITY, f64::min);
        let z_max = z_all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        for (shape, panel) in shapes.iter().zip(panels.iter()) {
            draw_mode_panel(panel, shape, landmarks, z_min, z_max)?;
        }
        root.present().map_err(error)?;
    }
    Ok(svg)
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
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 60 + 380 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(error)?;
        let root = root.titled(title, (FONT, 22)).map_err(error)?;
        for (shape, panel) in lateral.iter().zip(root.split_evenly((rows, columns)).iter()) {
            let shaft: Vec<_> = shape.nodes.iter().filter(|n| n.kind == NodeKind::Shaft).collect();
            // The shape scaled so that its largest orbit has semi-major axis 1.
            let largest = shaft.iter().map(|n| n.orbit_major).fold(0.0, f64::max);
            let scale = if largest > 0.0 { 1.0 / largest } else { 1.0 };
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{} (z along the rotor, m; x, y)", shape.title()), (FONT, 15))
                .margin(8)
                .build_cartesian_3d(z_min..z_max, -1.1..1.1, -1.1..1.1)
                .map_err(error)?;
            chart.with_projection(|mut p| {
                p.pitch = 0.35;
                p.yaw = 0.6;
                p.scale = 0.8;
                p.into_matrix()
            });
            chart
                .configure_axes()
                .label_style((FONT, 10))
                .light_grid_style(RGBColor(235, 235, 235))
                .max_light_lines(2)
                .draw()
                .map_err(error)?;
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
                        .draw_series(LineSeries::new(orbit, color.mix(0.7).stroke_width(1)))
                        .map_err(error)?;
                }
                let line: Vec<(f64, f64, f64)> = nodes.iter().map(|n| at(n, 0.0)).collect();
                chart.draw_series(LineSeries::new(line, color.stroke_width(2))).map_err(error)?;
            }
        }
        root.present().map_err(error)?;
    }
    Ok(svg)
}

fn draw_mode_panel(
    panel: &DrawingArea<SVGBackend<'_>, Shift>,
    shape: &ModeShape,
    landmarks: &[Landmark],
    z_min: f64,
    z_max: f64,
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(panel)
        .caption(shape.title(), (FONT, 16))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(z_min..z_max, -1.15..1.15)
        .map_err(error)?;
    let y_desc = match shape.kind {
        ModeKind::Lateral => "deflection",
        ModeKind::Torsional => "twist",
    };
    chart
        .configure_mesh()
        .x_desc("z (m)")
        .y_desc(y_desc)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(error)?;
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
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
            .map_err(error)?
            .label(rotor.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 2, color.filled()))).map_err(error)?;
        // The rotor's supports as triangles below its line and its disks as bars on it, at their z.
        let deflection_at = |z: f64| {
            points.iter().min_by(|a, b| (a.0 - z).abs().total_cmp(&(b.0 - z).abs())).map_or(0.0, |p| p.1)
        };
        for mark in landmarks.iter().filter(|m| m.rotor == rotor) {
            match mark.kind {
                LandmarkKind::Support => {
                    chart
                        .draw_series([TriangleMarker::new((mark.z_m, -1.05), 6, color.filled())])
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
    if landmarks.iter().any(|m| m.kind == LandmarkKind::Support) {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())
            .map_err(error)?
            .label("support")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 5, PLANAR_COLOR.filled()));
    }
    if landmarks.iter().any(|m| m.kind == LandmarkKind::Disk) {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())
            .map_err(error)?
            .label("disk")
            .legend(|(x, y)| Rectangle::new([(x + 8, y - 6), (x + 12, y + 6)], PLANAR_COLOR.filled()));
    }
    draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 12)?;
    Ok(())
}

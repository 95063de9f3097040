//! What every picture is drawn with (plotters' SVG backend): the supersampled canvas, lengths in
//! displayed pixels, titles, meshes and axes, legends, colours, and the Bode plot's axes.

use crate::analysis::harmonic_orbit::HarmonicOrbit;
use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::coord::combinators::LogCoord;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::ranged3d::Cartesian3d;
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

/// Canvas pixels per displayed pixel. plotters puts every point of a picture on a whole pixel of its
/// canvas, so a line that rises slowly would draw as a staircase of displayed pixels. The pictures are
/// drawn on a canvas this many times their displayed size and shown at that size (the SVG's width and
/// height over its viewBox), where a step is a quarter of a pixel. Every length in a picture (margins,
/// label areas, fonts, strokes, marks, dashes) is written in displayed pixels through [`px`],
/// [`offset`] and [`font`].
pub(crate) const SUPERSAMPLE: u32 = 4;

/// `displayed` pixels on the canvas.
pub(crate) const fn px(displayed: u32) -> u32 {
    displayed * SUPERSAMPLE
}

/// A signed offset of `displayed` pixels on the canvas (of a legend mark from its anchor).
pub(crate) const fn offset(displayed: i32) -> i32 {
    displayed * SUPERSAMPLE as i32
}

/// The pictures' font at `size` displayed pixels.
pub(crate) fn font(size: u32) -> FontDesc<'static> {
    (FONT, f64::from(px(size))).into_font()
}

/// A part of a picture's canvas.
pub(crate) type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;

/// A picture of `size` displayed pixels (width, height), drawn by `draw` on a white canvas of
/// [`SUPERSAMPLE`] times that size: its SVG text.
pub(crate) fn picture(
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), String>,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (px(size.0), px(size.1))).into_drawing_area();
        root.fill(&WHITE).map_err(error)?;
        draw(&root)?;
        root.present().map_err(error)?;
    }
    // Shown at the displayed size: the viewBox stays the canvas's.
    let canvas = format!("<svg width=\"{}\" height=\"{}\" ", px(size.0), px(size.1));
    let shown = format!("<svg width=\"{}\" height=\"{}\" ", size.0, size.1);
    svg.strip_prefix(&canvas)
        .map(|rest| shown + rest)
        .ok_or_else(|| "drawing failed: the SVG does not begin with its canvas size".to_string())
}

/// `area` with `title` in `size` displayed px centred at its top: the part below it. (plotters' own
/// `titled` pads a title by 5 canvas pixels; this pads it by 5 displayed ones.)
pub(crate) fn titled<'b>(area: &Area<'b>, title: &str, size: u32) -> Result<Area<'b>, String> {
    let pad = (px(5) - 5) as i32;
    let below = area.margin(pad, 0, 0, 0).titled(title, font(size)).map_err(error)?;
    Ok(below.margin(pad, 0, 0, 0))
}

/// The mesh of a 2-D chart with its lengths in displayed pixels: tick labels in `label_font`, axis
/// descriptions in `desc_font`, light grey grid lines (callers add descriptions and formatters).
pub(crate) fn mesh<'a, 'b, X, Y, XT, YT, DB>(
    chart: &'b mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    label_font: u32,
    desc_font: u32,
) -> MeshStyle<'a, 'b, X, Y, DB>
where
    X: Ranged<ValueType = XT> + ValueFormatter<XT>,
    Y: Ranged<ValueType = YT> + ValueFormatter<YT>,
    DB: DrawingBackend,
{
    let mut mesh = chart.configure_mesh();
    mesh.label_style(font(label_font))
        .axis_desc_style(font(desc_font))
        .set_all_tick_mark_size(px(5))
        .axis_style(BLACK.stroke_width(px(1)))
        .bold_line_style(BLACK.mix(0.2).stroke_width(px(1)))
        .light_line_style(RGBColor(235, 235, 235).stroke_width(px(1)));
    mesh
}

/// How a 3-D chart is seen: plotters' projection angles (rad) and its scale.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View3d {
    pub pitch: f64,
    pub yaw: f64,
    pub scale: f64,
}

/// Sets the view of a 3-D chart and draws its axes with their lengths in displayed pixels: tick
/// labels in `label_font`, formatted by `formats` (x, y, z), at most `light_lines` light grid lines
/// between labels. (The axis lines and tick marks themselves are one canvas pixel wide: plotters has
/// no setting for them.)
pub(crate) fn draw_axes_3d<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>>,
    view: View3d,
    label_font: u32,
    light_lines: usize,
    formats: [fn(&f64) -> String; 3],
) -> Result<(), String> {
    chart.with_projection(|mut p| {
        p.pitch = view.pitch;
        p.yaw = view.yaw;
        p.scale = view.scale;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(font(label_font))
        .x_formatter(&formats[0])
        .y_formatter(&formats[1])
        .z_formatter(&formats[2])
        .tick_size(px(5))
        .bold_grid_style(BLACK.mix(0.2).stroke_width(px(1)))
        .light_grid_style(RGBColor(235, 235, 235).stroke_width(px(1)))
        .max_light_lines(light_lines)
        .draw()
        .map_err(error)
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mark {
    /// A stroke `width` displayed px wide: long for a solid line, short for a dashed one.
    Line { color: RGBColor, dashed: bool, width: u32 },
    /// A filled circle (a marked point).
    Dot(RGBColor),
    /// A filled bar: a colour that stands for a probe or a band, whatever the dash.
    Swatch(RGBAColor),
    /// A filled triangle (a support).
    Triangle(RGBColor),
    /// A short upright bar (a disk on a shaft's line).
    Bar(RGBColor),
}

/// A legend in an area of its own beside a chart (where it covers no curve): `entries` in a framed
/// box at its top left, its text `font_size` displayed px high.
fn legend_beside(area: &Area<'_>, entries: &[(String, Mark)], font_size: u32) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .margin(px(15))
        .margin_top(px(40))
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
        .map_err(error)?;
    for (label, mark) in entries.iter().cloned() {
        let entry =
            chart.draw_series(std::iter::empty::<Circle<(f64, f64), u32>>()).map_err(error)?.label(label);
        match mark {
            Mark::Line { color, dashed, width } => {
                // A dashed line's mark is a short stroke, as the other legends draw it.
                let length = if dashed { 8 } else { 20 };
                entry.legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + offset(length), y)], color.stroke_width(px(width)))
                })
            }
            Mark::Dot(color) => {
                entry.legend(move |(x, y)| Circle::new((x + offset(10), y), px(4), color.filled()))
            }
            Mark::Swatch(color) => entry.legend(move |at| legend_rectangle(at, [0, 20, 5], color)),
            Mark::Triangle(color) => {
                entry.legend(move |(x, y)| TriangleMarker::new((x + offset(10), y), px(5), color.filled()))
            }
            Mark::Bar(color) => entry.legend(move |at| legend_rectangle(at, [8, 12, 6], color.to_rgba())),
        };
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, font_size)
}

/// A legend mark: a filled rectangle from `x0` to `x1` right of the entry's anchor, `half_height`
/// above and below it (displayed px).
fn legend_rectangle(
    (x, y): (i32, i32),
    [x0, x1, half_height]: [i32; 3],
    color: RGBAColor,
) -> Rectangle<(i32, i32)> {
    let (top, bottom) = (y - offset(half_height), y + offset(half_height));
    Rectangle::new([(x + offset(x0), top), (x + offset(x1), bottom)], color.filled())
}

/// The series labels of `chart` in a framed box at `position`, its text `font_size` displayed px
/// high. (plotters insets a corner's box by 5 canvas pixels: 1.25 displayed px, not 5.)
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(position)
        .margin(px(10))
        .legend_area_size(px(30))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.stroke_width(px(1)))
        .label_font(font(font_size))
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
/// (µm) in `upper` and the x phase lag (0–360°) in `lower`.
pub(crate) fn bode_axes<'a, 'b>(
    upper: &'a Area<'b>,
    lower: &'a Area<'b>,
    x: (f64, f64),
    amplitude: (f64, f64),
    size: BodeSize,
) -> Result<(AmplitudeChart<'a, 'b>, PhaseChart<'a, 'b>), String> {
    let (margin, labels, label_font, desc_font, y_area) = match size {
        BodeSize::Full => (15, 11, 14, 16, 75),
        BodeSize::Panel => (12, 8, 13, 15, 70),
    };
    let mut amplitude_chart = ChartBuilder::on(upper)
        .margin(px(margin))
        .x_label_area_size(px(35))
        .y_label_area_size(px(y_area))
        .build_cartesian_2d(x.0..x.1, (amplitude.0..amplitude.1).log_scale())
        .map_err(error)?;
    mesh(&mut amplitude_chart, label_font, desc_font)
        .y_desc("Semi-major axis (µm, 0-peak)")
        .x_labels(labels)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v}"))
        .draw()
        .map_err(error)?;
    let mut phase_chart = ChartBuilder::on(lower)
        .margin(px(margin))
        .x_label_area_size(px(45))
        .y_label_area_size(px(y_area))
        .build_cartesian_2d(x.0..x.1, 0.0..360.0)
        .map_err(error)?;
    mesh(&mut phase_chart, label_font, desc_font)
        .x_desc("LPR speed (rpm)")
        .y_desc("x phase lag (°)")
        .x_labels(labels)
        .y_labels(9)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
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

/// A picture `height` displayed px high: `title` (`title_font` px) over a [`PLOT_WIDTH`] wide plot
/// drawn by `draw`, and the legend entries `draw` returns in a column beside it (text `legend_font`
/// px high), where they cover no curve.
pub(crate) fn picture_with_legend(
    height: u32,
    title: &str,
    title_font: u32,
    legend_font: u32,
    draw: impl FnOnce(&Area<'_>) -> Result<Vec<(String, Mark)>, String>,
) -> Result<String, String> {
    picture((PLOT_WIDTH + LEGEND_WIDTH, height), |root| {
        let (plot, beside) = titled(root, title, title_font)?.split_horizontally(px(PLOT_WIDTH));
        let legend = draw(&plot)?;
        legend_beside(&beside, &legend, legend_font)
    })
}

/// The width of a plot with a legend column beside it, displayed px.
const PLOT_WIDTH: u32 = 1000;

/// The width of the legend column beside a plot, displayed px.
const LEGEND_WIDTH: u32 = 300;

#[cfg(test)]
mod tests {
    use super::*;

    /// A picture is shown at its displayed size over a canvas SUPERSAMPLE times larger, and a line
    /// rising by two displayed pixels over its width steps through the canvas's finer pixels.
    #[test]
    fn a_picture_is_drawn_on_a_finer_canvas_than_it_is_shown() {
        let svg = picture((200, 100), |root| {
            let mut chart = ChartBuilder::on(root).build_cartesian_2d(0.0..1.0, 0.0..1.0).map_err(error)?;
            let rise = 2.0 / 100.0; // two displayed pixels of the 100 px high plot
            let line = (0..=100).map(|k| (k as f64 / 100.0, rise * k as f64 / 100.0));
            chart.draw_series(LineSeries::new(line, BLACK.stroke_width(px(1)))).map_err(error)?;
            Ok(())
        })
        .unwrap();
        let header = format!("<svg width=\"200\" height=\"100\" viewBox=\"0 0 {} {}\"", px(200), px(100));
        assert!(svg.starts_with(&header), "{}", &svg[..svg.len().min(120)]);

        let points = svg.split("points=\"").nth(1).expect("a polyline").split('"').next().unwrap();
        let mut heights: Vec<i64> =
            points.split_whitespace().map(|p| p.split(',').nth(1).unwrap().parse().unwrap()).collect();
        assert_eq!(heights.len(), 101);
        heights.sort();
        heights.dedup();
        // Two displayed pixels are 2 × SUPERSAMPLE canvas pixels: as many steps, where a canvas of
        // the displayed size would have two.
        assert!(heights.len() >= 2 * SUPERSAMPLE as usize, "{heights:?}");
    }

    #[test]
    fn lengths_are_displayed_pixels_times_the_supersampling() {
        assert_eq!(px(15), 15 * SUPERSAMPLE);
        assert_eq!(offset(-6), -6 * SUPERSAMPLE as i32);
        assert_eq!(font(12).get_size(), f64::from(12 * SUPERSAMPLE));
    }
}

//! The static deflection's tables and picture: each node's deflection, each element end's shear
//! force and bending moment, the supports' reactions, the clearance left at each rub section; the
//! deflected lines and the bending moment along the shafts.

use super::csv::significant as g;
use super::plot::{HPR_COLOR, LPR_COLOR, draw_legend, error, mesh, offset, picture, px, range_of, titled};
use crate::analysis::static_deflection::StaticDeflection;
use crate::config::RotorId;
use crate::model::{Model, NodeKind};
use plotters::prelude::*;
use std::fmt::Write;

/// Every node: its rotor, kind, position and static displacement and rotation.
pub fn nodes_table(sag: &StaticDeflection, model: &Model) -> String {
    let mut out = String::from("rotor,node,kind,z_m,x_m,y_m,theta_x_rad,theta_y_rad\n");
    for (k, node) in model.nodes.iter().enumerate() {
        let kind = match node.kind {
            NodeKind::Shaft => "shaft",
            NodeKind::Pedestal => "pedestal",
            NodeKind::Casing => "casing",
        };
        let [x, y] = sag.displacement_m[k];
        let [tx, ty] = sag.rotation_rad[k];
        let _ = writeln!(
            out,
            "{},{},{kind},{},{},{},{},{}",
            node.rotor.key(),
            node.label(),
            g(node.z_m),
            g(x),
            g(y),
            g(tx),
            g(ty)
        );
    }
    out
}

/// Every element end: shear force in x and y, bending moment about x and y (EI dθ/dz).
pub fn elements_table(sag: &StaticDeflection, model: &Model) -> String {
    let mut out = String::from(
        "rotor,element,end,node,z_m,shear_x_n,shear_y_n,moment_theta_x_n_m,moment_theta_y_n_m\n",
    );
    for element in &sag.elements {
        let name =
            format!("{}-{}", model.nodes[element.nodes[0]].label(), model.nodes[element.nodes[1]].label());
        for (end, side) in ["front", "rear"].iter().enumerate() {
            let node = &model.nodes[element.nodes[end]];
            let _ = writeln!(
                out,
                "{},{name},{side},{},{},{},{},{},{}",
                element.rotor.key(),
                node.label(),
                g(node.z_m),
                g(element.shear_n[end][0]),
                g(element.shear_n[end][1]),
                g(element.moment_n_m[end][0]),
                g(element.moment_n_m[end][1])
            );
        }
    }
    out
}

/// Every support's force on its first node.
pub fn reactions_table(sag: &StaticDeflection, model: &Model) -> String {
    let mut out = String::from("support,node,bears_on,fx_n,fy_n\n");
    for (reaction, support) in sag.reactions.iter().zip(&model.supports) {
        let on = support.nodes.1.map_or("ground".to_string(), |b| model.nodes[b].label());
        let _ = writeln!(
            out,
            "{},{},{on},{},{}",
            reaction.support,
            model.nodes[reaction.node].label(),
            g(reaction.force_n[0]),
            g(reaction.force_n[1])
        );
    }
    out
}

/// Every rub section: the inner body's static offset from the outer one and the clearance it leaves.
pub fn rubs_table(sag: &StaticDeflection) -> String {
    let mut out =
        String::from("section,offset_x_m,offset_y_m,offset_m,clearance_m,remaining_m,remaining_fraction\n");
    for rub in &sag.rubs {
        let offset = rub.offset_m[0].hypot(rub.offset_m[1]);
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            rub.section,
            g(rub.offset_m[0]),
            g(rub.offset_m[1]),
            g(offset),
            g(rub.clearance_m),
            g(rub.remaining_m()),
            g(rub.remaining_m() / rub.clearance_m)
        );
    }
    out
}

type Panel<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A chart over `x` × `y` on `area` with its grid and axis titles (`x_desc` empty: no title).
fn panel<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    (x_min, x_max): (f64, f64),
    (y_min, y_max): (f64, f64),
    x_desc: &str,
    y_desc: &str,
) -> Result<Panel<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .margin(px(15))
        .x_label_area_size(px(if x_desc.is_empty() { 35 } else { 45 }))
        .y_label_area_size(px(75))
        .build_cartesian_2d(x_min..x_max, y_min..y_max)
        .map_err(error)?;
    mesh(&mut chart, 14, 16).x_desc(x_desc).y_desc(y_desc).draw().map_err(error)?;
    Ok(chart)
}

fn rotor_color(rotor: RotorId) -> RGBColor {
    match rotor {
        RotorId::Lpr => LPR_COLOR,
        RotorId::Hpr => HPR_COLOR,
    }
}

/// Two panels against z: each rotor's deflection along gravity (µm; bearings and disks marked) and
/// its bending moment about the axis across gravity.
pub fn static_svg(
    sag: &StaticDeflection,
    model: &Model,
    direction: [f64; 2],
    title: &str,
) -> Result<String, String> {
    let norm = direction[0].hypot(direction[1]);
    let along = |v: [f64; 2]| (v[0] * direction[0] + v[1] * direction[1]) / norm;
    let z: Vec<f64> = model.nodes.iter().map(|n| n.z_m).collect();
    let (z_min, z_max) = range_of(&z, true);
    let shaft_nodes = |rotor: RotorId| {
        model
            .nodes
            .iter()
            .enumerate()
            .filter(move |(_, n)| n.rotor == rotor && n.kind == NodeKind::Shaft)
            .map(|(k, _)| k)
    };
    let sags: Vec<f64> = (0..model.nodes.len()).map(|k| along(sag.displacement_m[k]) * 1e6).collect();
    let (s_min, s_max) = range_of(&sags, true);
    // The moment about the axis across gravity: for gravity along −y, EI dθx/dz.
    let moment = |m: [f64; 2]| (m[1] * direction[0] - m[0] * direction[1]) / norm;
    let moments: Vec<f64> =
        sag.elements.iter().flat_map(|e| [moment(e.moment_n_m[0]), moment(e.moment_n_m[1])]).collect();
    let (m_min, m_max) = range_of(&moments, true);
    picture((1000, 800), |root| {
        let root = titled(root, title, 20)?;
        let (upper, lower) = root.split_vertically(px(400));
        let mut chart = panel(&upper, (z_min, z_max), (s_min, s_max), "", "deflection along gravity (µm)")?;
        for info in &model.rotors {
            let color = rotor_color(info.id);
            let points: Vec<(f64, f64)> = shaft_nodes(info.id).map(|k| (z[k], sags[k])).collect();
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(px(2))))
                .map_err(error)?
                .label(format!("{}", info.id))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + offset(20), y)], color.stroke_width(px(2)))
                });
        }
        let bearings: Vec<(f64, f64)> =
            model.supports.iter().map(|s| (z[s.nodes.0], sags[s.nodes.0])).collect();
        chart
            .draw_series(bearings.iter().map(|&p| TriangleMarker::new(p, px(7), BLACK.filled())))
            .map_err(error)?
            .label("support")
            .legend(|(x, y)| TriangleMarker::new((x + offset(10), y), px(6), BLACK.filled()));
        let disks: Vec<(f64, f64)> = model.disks.iter().map(|d| (z[d.node], sags[d.node])).collect();
        chart
            .draw_series(disks.iter().map(|&p| Circle::new(p, px(5), BLACK.stroke_width(px(2)))))
            .map_err(error)?
            .label("disk")
            .legend(|(x, y)| Circle::new((x + offset(10), y), px(4), BLACK.stroke_width(px(2))));
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 13)?;

        let mut chart = panel(&lower, (z_min, z_max), (m_min, m_max), "z (m)", "bending moment (N·m)")?;
        for info in &model.rotors {
            let color = rotor_color(info.id);
            let points: Vec<(f64, f64)> = sag
                .elements
                .iter()
                .filter(|e| e.rotor == info.id)
                .flat_map(|e| {
                    [(z[e.nodes[0]], moment(e.moment_n_m[0])), (z[e.nodes[1]], moment(e.moment_n_m[1]))]
                })
                .collect();
            chart.draw_series(LineSeries::new(points, color.stroke_width(px(2)))).map_err(error)?;
        }
        Ok(())
    })
}

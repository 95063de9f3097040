//! The `static` command: the deflection under gravity and static loads, the supports' reactions,
//! the shafts' bending moments and the clearance left at each rub section.

use super::output::{prepare, write, write_picture};
use super::{StaticArgs, checks, load};
use rubsim::analysis::response::watches_by_name;
use rubsim::analysis::static_deflection::{StaticLoad, StaticSettings, static_deflection};
use rubsim::model::{Model, NodeKind};
use rubsim::report::static_deflection as report;
use rubsim::{Error, rpm_to_rad_s};

pub fn run_static(args: &StaticArgs) -> Result<(), Error> {
    checks::non_negative("--gravity-m-s2", args.gravity_m_s2)?;
    checks::speed_rpm("--speed-rpm", args.speed_rpm)?;
    let direction = pair("--gravity-direction", &args.gravity_direction)?;
    if direction[0].hypot(direction[1]) == 0.0 {
        return Err(Error::Usage(format!("--gravity-direction {}: must not be 0,0", args.gravity_direction)));
    }
    let rotor = load(&args.common)?;
    let model = Model::new(&rotor)?;
    let mut loads = Vec::new();
    for text in &args.load {
        let refuse = |reason: &str| Error::Usage(format!("--load {text}: {reason}"));
        let (node, force) =
            text.split_once(':').ok_or_else(|| refuse("expected NODE:FX,FY in N, e.g. D4:0,-500"))?;
        let watch = watches_by_name(&model, &[node]).map_err(|e| refuse(&e))?.remove(0);
        loads.push(StaticLoad { node: watch.node, force_n: pair("--load", force)? });
    }
    checks::warn_extrapolation(&rotor, args.speed_rpm, args.speed_rpm)?;
    prepare(&args.common.out)?;
    let settings = StaticSettings {
        gravity_m_s2: args.gravity_m_s2,
        direction,
        loads,
        lpr_speed_rad_s: rpm_to_rad_s(args.speed_rpm),
    };
    let sag =
        static_deflection(&model, &settings).map_err(|e| Error::Usage(format!("static deflection: {e}")))?;

    let out = &args.common.out;
    let title = format!(
        "Static deflection under {} m/s² along ({}, {})",
        args.gravity_m_s2, direction[0], direction[1]
    );
    let mut written = vec![
        write(out, "static_nodes.csv", &report::nodes_table(&sag, &model))?,
        write(out, "static_elements.csv", &report::elements_table(&sag, &model))?,
        write(out, "static_reactions.csv", &report::reactions_table(&sag, &model))?,
        write(out, "static_rubs.csv", &report::rubs_table(&sag))?,
    ];
    written.extend(write_picture(out, "static.svg", report::static_svg(&sag, &model, direction, &title))?);
    println!("{title}: weight {:.1} N", sag.weight_n);
    let norm = direction[0].hypot(direction[1]);
    for info in &model.rotors {
        let along = |k: usize| {
            (sag.displacement_m[k][0] * direction[0] + sag.displacement_m[k][1] * direction[1]) / norm
        };
        let deepest = (0..model.nodes.len())
            .filter(|&k| model.nodes[k].rotor == info.id && model.nodes[k].kind == NodeKind::Shaft)
            .max_by(|&a, &b| along(a).total_cmp(&along(b)))
            .expect("a rotor has nodes");
        println!(
            "  {}: largest sag {:.2} µm at {}",
            info.id,
            along(deepest) * 1e6,
            model.nodes[deepest].label()
        );
    }
    for reaction in &sag.reactions {
        println!(
            "  support {} at {}: ({:.1}, {:.1}) N",
            reaction.support,
            model.nodes[reaction.node].label(),
            reaction.force_n[0] + 0.0,
            reaction.force_n[1] + 0.0
        );
    }
    for rub in &sag.rubs {
        println!(
            "  rub section {}: static offset {:.2} µm of its {:.2} µm clearance, {:.2} µm left",
            rub.section,
            rub.offset_m[0].hypot(rub.offset_m[1]) * 1e6,
            rub.clearance_m * 1e6,
            rub.remaining_m() * 1e6
        );
        if rub.remaining_m() < 0.0 {
            checks::warn(&format!(
                "rub section {}: the sag alone closes its clearance; the static solution leaves the contact out, \
                 so at rest the bodies touch and the contact carries part of the weight",
                rub.section
            ));
        }
    }
    println!("wrote:");
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

/// "A,B": two finite numbers.
fn pair(option: &str, text: &str) -> Result<[f64; 2], Error> {
    let refuse = || Error::Usage(format!("{option} {text}: expected two numbers A,B"));
    let (a, b) = text.split_once(',').ok_or_else(refuse)?;
    let parse = |v: &str| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(refuse);
    Ok([parse(a)?, parse(b)?])
}

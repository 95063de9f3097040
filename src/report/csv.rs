//! CSV tables of the analyses: one header line, comma separated, one row per observation (long format,
//! so that pandas, a spreadsheet or gnuplot read them without reshaping).

use crate::analysis::campbell::BranchPoint;
use crate::analysis::mode_shapes::ModeShape;
use crate::analysis::stability::Onset;
use crate::analysis::study::CampbellCase;
use crate::config::RotorId;
use crate::solve::modal::{ModalResult, ModeKind};
use std::fmt::Write;

/// `value` rounded to `digits` significant digits and written in the fewest that give that back, in
/// scientific notation (3e3, 1.234568e-5: what numpy and pandas read as numbers); 0 and non-finite
/// values as they are, −0 as 0.
fn rounded(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{}", value + 0.0);
    }
    let rounded: f64 = format!("{value:.*e}", digits - 1).parse().expect("a formatted number reads back");
    format!("{rounded:e}")
}

/// Seven significant digits: what a plot or a comparison needs of a measured quantity, without full
/// decimal expansions.
///
/// ```
/// # use rubsim::report::csv::significant;
/// assert_eq!(significant(0.1 + 0.2), "3e-1");
/// assert_eq!(significant(1.23456789e-5), "1.234568e-5");
/// assert_eq!(significant(-0.0), "0");
/// ```
pub fn significant(value: f64) -> String {
    rounded(value, 7)
}

/// Twelve significant digits, for the columns others are read against: time (1e-11 s at 10 s) and
/// rotor angles (1e-8 rad after 3000 revolutions).
pub fn precise(value: f64) -> String {
    rounded(value, 12)
}

/// A speed in rpm to 1e-3 rpm, in fixed notation (−0 as 0: the HPR's speed at rest).
pub fn rpm(value: f64) -> String {
    format!("{:.3}", value + 0.0)
}

/// An angle in [0, 2π) radians as degrees to 1e-3°, in [0, 360) (an angle that rounds to 360° is 0°).
pub fn degrees(rad: f64) -> String {
    let thousandths = (rad.to_degrees() * 1e3).round();
    let wrapped = if thousandths >= 360e3 { thousandths - 360e3 } else { thousandths };
    format!("{:.3}", wrapped / 1e3 + 0.0)
}

/// Campbell table of every case: one row per (case, speed, branch).
pub fn campbell_table(cases: &[CampbellCase], speed_ratio: f64) -> String {
    let mut out = String::from(
        "case,lpr_speed_rpm,hpr_speed_rpm,branch,label,frequency_hz,damping_ratio,log_decrement,kind,\
         dominant_rotor,lpr_energy_fraction,whirl_lpr,whirl_hpr\n",
    );
    for case in cases {
        let diagram = &case.diagram;
        for (i, speed) in diagram.speeds_rpm.iter().enumerate() {
            for (b, branch) in diagram.branches.iter().enumerate() {
                let p = &branch.points[i];
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{},{}",
                    case.key,
                    self::rpm(*speed),
                    self::rpm(speed_ratio * speed),
                    b + 1,
                    branch.label(),
                    significant(p.frequency_hz),
                    point_columns(p)
                );
            }
        }
    }
    out
}

/// Damping ratio, log decrement, kind, dominant rotor, LPR energy share and whirl per rotor.
fn point_columns(p: &BranchPoint) -> String {
    format!(
        "{},{},{},{},{},{},{}",
        significant(p.damping_ratio),
        significant(p.log_decrement),
        p.kind.name(),
        p.dominant_rotor,
        significant(p.lpr_energy_fraction),
        p.whirl[0].short(),
        p.whirl[1].short()
    )
}

/// The onset of instability of each case: the speed and the mode that goes unstable (no row: stable
/// over the grid).
pub fn onset_table(cases: &[(CampbellCase, Option<Onset>)], speed_ratio: f64) -> String {
    let mut out = String::from(
        "case,lpr_speed_rpm,hpr_speed_rpm,at_first_speed,frequency_hz,damping_ratio,log_decrement,kind,\
         dominant_rotor,lpr_energy_fraction,whirl_lpr,whirl_hpr\n",
    );
    for (case, onset) in cases {
        if let Some(onset) = onset {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{}",
                case.key,
                rpm(onset.lpr_speed_rpm),
                rpm(speed_ratio * onset.lpr_speed_rpm),
                onset.at_first_speed,
                significant(onset.mode.frequency_hz),
                point_columns(&onset.mode)
            );
        }
    }
    out
}

/// Every excitation crossing of every case, with the critical ones flagged.
pub fn crossings_table(cases: &[CampbellCase]) -> String {
    let mut out = String::from(
        "case,excitation,critical,lpr_speed_rpm,exciting_rotor_speed_rpm,frequency_hz,whirl_vs_exciting_rotor,\
         damping_ratio,log_decrement,kind,dominant_rotor,lpr_energy_fraction,whirl_lpr,whirl_hpr\n",
    );
    for case in cases {
        for c in &case.crossings {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{}",
                case.key,
                c.excitation,
                c.is_critical(),
                rpm(c.lpr_speed_rpm),
                rpm(c.exciting_rotor_speed_rpm),
                significant(c.frequency_hz),
                c.whirl().short(),
                point_columns(&c.mode)
            );
        }
    }
    out
}

/// Node-by-node table of mode shapes.
pub fn mode_shapes_table(shapes: &[ModeShape]) -> String {
    let mut out = String::from(
        "mode,frequency_hz,damping_ratio,log_decrement,kind,dominant_rotor,whirl,node,rotor,z_m,x_re,x_im,\
         y_re,y_im,theta_z_re,theta_z_im,orbit_major,orbit_minor_signed,deflection\n",
    );
    for shape in shapes {
        let whirl = if shape.kind == ModeKind::Lateral { shape.whirl.short() } else { "-" };
        for n in &shape.nodes {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                shape.number,
                significant(shape.frequency_hz),
                significant(shape.damping_ratio),
                significant(shape.log_decrement),
                shape.kind.name(),
                shape.dominant_rotor,
                whirl,
                n.label,
                n.rotor,
                significant(n.z_m),
                significant(n.x.re),
                significant(n.x.im),
                significant(n.y.re),
                significant(n.y.im),
                significant(n.theta_z.re),
                significant(n.theta_z.im),
                significant(n.orbit_major),
                significant(n.orbit_minor),
                significant(n.deflection)
            );
        }
    }
    out
}

/// The overdamped roots of a damped modal result (no modes: they decay without vibrating), slowest
/// first: decay rate σ = −Re s, 1/s, time constant 1/σ, s, and the turning rate Im s the spin gives
/// them, rad/s.
pub fn overdamped_roots_table(result: &ModalResult) -> String {
    let mut out = String::from("root,decay_rate_1_s,time_constant_s,turning_rate_rad_s\n");
    for (i, s) in result.overdamped_roots.iter().enumerate() {
        let _ = writeln!(
            out,
            "{},{},{},{}",
            i + 1,
            significant(-s.re),
            significant(-1.0 / s.re),
            significant(s.im)
        );
    }
    out
}

/// The overdamped roots of each Campbell case at each speed: their number and the slowest and fastest
/// decay rates, 1/s.
pub fn overdamped_campbell_table(cases: &[CampbellCase]) -> String {
    let mut out =
        String::from("case,lpr_speed_rpm,overdamped_roots,slowest_decay_rate_1_s,fastest_decay_rate_1_s\n");
    for case in cases {
        let diagram = &case.diagram;
        for (speed, rates) in diagram.speeds_rpm.iter().zip(&diagram.overdamped_decay_rates_1_s) {
            let (slowest, fastest) = decay_range(rates.iter().copied());
            let _ = writeln!(
                out,
                "{},{},{},{},{}",
                case.key,
                rpm(*speed),
                rates.len(),
                significant(slowest),
                significant(fastest)
            );
        }
    }
    out
}

/// "overdamped roots (decay without vibrating, not modes): N, decay rates a–b 1/s", or "" when
/// there are none; `count` may be a range "N–M" over speeds.
pub fn overdamped_summary(count: &str, rates_1_s: impl Iterator<Item = f64>) -> String {
    let (slowest, fastest) = decay_range(rates_1_s);
    if slowest.is_nan() {
        return String::new();
    }
    format!(
        "overdamped roots (decay without vibrating, not modes): {count}, decay rates {slowest:.4e} to \
         {fastest:.4e} 1/s (time constants {:.3e} s and shorter)",
        1.0 / slowest
    )
}

/// The overdamped roots of each case, one summary line each (nothing for an undamped study).
pub fn overdamped_campbell_summary(cases: &[CampbellCase]) -> String {
    let mut out = String::new();
    for case in cases {
        let counts = case.diagram.overdamped_decay_rates_1_s.iter().map(Vec::len);
        let (fewest, most) = (counts.clone().min().unwrap_or(0), counts.max().unwrap_or(0));
        let count =
            if fewest == most { format!("{most} at every speed") } else { format!("{fewest}–{most}") };
        let line =
            overdamped_summary(&count, case.diagram.overdamped_decay_rates_1_s.iter().flatten().copied());
        if !line.is_empty() {
            let _ = writeln!(out, "{}: {line}", case.name);
        }
    }
    out
}

/// (slowest, fastest) decay rate, NaN for none.
fn decay_range(rates: impl Iterator<Item = f64>) -> (f64, f64) {
    rates.fold((f64::NAN, f64::NAN), |(lo, hi), r| (lo.min(r), hi.max(r)))
}

/// A text table of the critical speeds of every case, for the terminal.
pub fn critical_speed_summary(cases: &[CampbellCase]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Critical speeds (unbalance-excited: lateral modes whirling forward in the exciting rotor's sense)"
    );
    let width = cases.iter().map(|c| c.name.chars().count()).max().unwrap_or(0).max(4);
    let _ = writeln!(
        out,
        "{:<width$} {:<11} {:>12} {:>13} {:>9}  {:<8} {:>10}",
        "case", "excitation", "LPR rpm", "exciting rpm", "f Hz", "dominant", "LPR energy"
    );
    for case in cases {
        for c in case.crossings.iter().filter(|c| c.is_critical()) {
            let _ = writeln!(
                out,
                "{:<width$} {:<11} {:>12.1} {:>13.1} {:>9.2}  {:<8} {:>10.3}",
                case.name,
                format!("{} unb.", c.excitation),
                c.lpr_speed_rpm,
                c.exciting_rotor_speed_rpm,
                c.frequency_hz,
                c.mode.dominant_rotor,
                c.mode.lpr_energy_fraction
            );
        }
    }

    // The paper's Table 2 view: per exciting rotor, the critical speeds without rub (the same rotors
    // when inter-shaft bearings couple them, else that rotor alone) and with the rub springs.
    if let Some(with_rub) = cases.iter().find(|c| !c.rub_springs_n_m.is_empty()) {
        let coupled_without = cases
            .iter()
            .find(|c| c.rub_springs_n_m.is_empty() && c.diagram.rotors == with_rub.diagram.rotors);
        let _ = writeln!(out, "\nWith and without rubbing (LPR speed, rpm; H marks an HPR-dominated mode)");
        let title = format!("with rubbing ({})", with_rub.name);
        let without_title = coupled_without
            .map_or("without rub (rotor alone)".to_string(), |c| format!("without rub ({})", c.name));
        let _ = writeln!(out, "{:<16} {without_title:<30} {title}", "excitation");
        let list = |case: &CampbellCase, rotor: RotorId| -> String {
            let coupled = case.diagram.rotors.len() > 1;
            let speeds: Vec<String> = case
                .crossings
                .iter()
                .filter(|c| c.excitation == rotor && c.is_critical())
                .map(|c| {
                    let mark = if coupled && c.mode.dominant_rotor == RotorId::Hpr { "H" } else { "" };
                    format!("{:.0}{mark}", c.lpr_speed_rpm)
                })
                .collect();
            if speeds.is_empty() { "-".into() } else { speeds.join(", ") }
        };
        for rotor in with_rub.diagram.rotors.iter().copied() {
            let alone = coupled_without.or_else(|| {
                cases.iter().find(|c| c.rub_springs_n_m.is_empty() && c.diagram.rotors == [rotor])
            });
            let without = alone.map_or_else(|| "-".to_string(), |case| list(case, rotor));
            let _ =
                writeln!(out, "{:<16} {without:<30} {}", format!("{rotor} unbalance"), list(with_rub, rotor));
        }
    }
    out
}

//! The `unbalance` command: the steady unbalance response over a speed range, with the rub sections
//! open and as linear springs.

use super::output::{prepare, write, write_picture};
use super::progress::Progress;
use super::{UnbalanceArgs, checks, load};
use rubsim::Error;
use rubsim::analysis::api684::{OperatingRange, SeparationMargin, Side};
use rubsim::analysis::response::watches_by_name;
use rubsim::analysis::study::springs_text;
use rubsim::analysis::unbalance::{
    Probe, ProbeSite, UnbalanceResponse, UnbalanceSettings, default_probes, unbalance_response,
};
use rubsim::model::Model;
use rubsim::report::unbalance as report;
use rubsim::solve::harmonic::HarmonicSystem;

pub fn run_unbalance(args: &UnbalanceArgs) -> Result<(), Error> {
    checks::speed_grid(("--min-rpm", args.min_rpm), ("--max-rpm", args.max_rpm), args.points, 3, false)?;
    if let Some(k) = args.rub_stiffness_n_m {
        checks::non_negative("--rub-stiffness-n-m", k)?;
    }
    let operating_range = args.operating_rpm.as_deref().map(operating_range).transpose()?;
    let rotor = load(&args.common)?;
    let model = Model::new(&rotor)?;
    if !model.disks.iter().any(|d| d.unbalance_kg_m != 0.0) {
        return Err(Error::Usage(
            "no disk has an unbalance (unbalance_kg_m): there is no unbalance response to compute".into(),
        ));
    }
    let mut probes = default_probes(&model);
    if !args.probe.is_empty() {
        let names: Vec<&str> = args.probe.iter().map(String::as_str).collect();
        for watch in watches_by_name(&model, &names).map_err(|e| Error::Usage(format!("--probe: {e}")))? {
            if !probes.iter().any(|p| p.site == ProbeSite::Node(watch.node)) {
                probes.push(Probe { label: watch.label, site: ProbeSite::Node(watch.node) });
            }
        }
    }
    checks::warn_extrapolation(&rotor, args.min_rpm, args.max_rpm)?;
    if model.damping.iter().all(|(_, _, v)| v == 0.0)
        && model.modal_damping_ratios.is_empty()
        && model.dampers.is_empty()
    {
        checks::warn("the rotor has no damping: the response grows without bound at its critical speeds");
    }
    prepare(&args.common.out)?;

    let mut settings = UnbalanceSettings::grid(args.min_rpm, args.max_rpm, args.points);
    settings.operating_range = operating_range;
    let springs: Vec<f64> = match args.rub_stiffness_n_m {
        Some(k) => vec![k; model.rubs.len()],
        None => model.modal_rub_springs_n_m(),
    };
    let mut cases: Vec<(&str, String, Option<&[f64]>)> = vec![("no_rub", "rub sections open".into(), None)];
    if !model.rubs.is_empty() {
        cases.push(("rub_springs", springs_text(&springs), Some(&springs)));
    }
    let progress = Progress::new("unbalance", cases.len() * args.points, "speeds");
    let mut results: Vec<(&str, String, UnbalanceResponse)> = Vec::new();
    let count = cases.len();
    let mut done = 0; // the speeds of the cases before
    for (c, (key, name, springs)) in cases.into_iter().enumerate() {
        let system = HarmonicSystem::new(&model, springs)?;
        // A case's count grows by the speeds added across its resonances; each case still to come
        // is counted as this one.
        let speeds = std::cell::Cell::new(args.points);
        let response = unbalance_response(&system, &settings, &probes, &|k, total| {
            speeds.set(total);
            progress.update(done + k, done + total * (count - c))
        })?;
        done += speeds.get();
        results.push((key, name, response));
    }
    progress.finish();

    let out = &args.common.out;
    let mut written = Vec::new();
    for (key, name, response) in &results {
        written.push(write(out, &format!("unbalance_{key}.csv"), &report::response_table(response))?);
        written.push(write(out, &format!("unbalance_forces_{key}.csv"), &report::forces_table(response))?);
        written.push(write(
            out,
            &format!("unbalance_combined_{key}.csv"),
            &report::combined_table(response, &model),
        )?);
        let bode = format!("bode_{key}.svg");
        let title = format!("Unbalance response ({name})");
        written.extend(write_picture(out, &bode, report::bode_svg(response, &model, &title))?);
        let polar = format!("polar_{key}.svg");
        written.extend(write_picture(out, &polar, report::polar_svg(response, &model, &title))?);
    }
    let tables: Vec<(&str, &UnbalanceResponse)> = results.iter().map(|(k, _, r)| (*k, r)).collect();
    written.push(write(out, "unbalance_peaks.csv", &report::peaks_table(&tables))?);

    for (_, name, response) in &results {
        print!("{}", summary(response, &model, name));
    }
    if operating_range.is_none() {
        println!("(no --operating-rpm: separation margins not assessed)");
    }
    println!("computed in {:.1} s; wrote:", progress.elapsed_s());
    for path in written {
        println!("  {}", path.display());
    }
    Ok(())
}

/// `MIN:MAX` in rpm, 0 ≤ MIN < MAX.
fn operating_range(text: &str) -> Result<OperatingRange, Error> {
    let refuse = |reason: &str| Error::Usage(format!("--operating-rpm {text}: {reason}"));
    let (min, max) = text.split_once(':').ok_or_else(|| refuse("expected MIN:MAX in rpm, e.g. 4500:6500"))?;
    let parse = |v: &str| v.trim().parse::<f64>().map_err(|_| refuse(&format!("\"{v}\" is not a number")));
    let (min, max) = (parse(min)?, parse(max)?);
    checks::speed_rpm("--operating-rpm", min)?;
    checks::speed_rpm("--operating-rpm", max)?;
    if !(min > 0.0 && min < max) {
        return Err(refuse("needs 0 < MIN < MAX (the minimum operating speed and the MCOS)"));
    }
    Ok(OperatingRange { min_rpm: min, max_continuous_rpm: max })
}

/// The resonances of each line at the disks and rub sections, with their amplification factors and
/// margins.
fn summary(response: &UnbalanceResponse, model: &Model, name: &str) -> String {
    use std::fmt::Write;
    let mut out = format!("Unbalance response peaks ({name}):\n");
    for line in &response.lines {
        // Resonances below 1 % of the line's largest are left to unbalance_peaks.csv.
        let resonances = response.resonances(model, line);
        let largest = resonances.iter().map(|r| r.peak.peak.amplitude).fold(0.0, f64::max);
        let minor = resonances.iter().filter(|r| r.peak.peak.amplitude < 0.01 * largest).count();
        for resonance in resonances.into_iter().filter(|r| r.peak.peak.amplitude >= 0.01 * largest) {
            let rated = resonance.peak;
            let others: Vec<&str> =
                resonance.also.iter().map(|&q| response.probes[q].label.as_str()).collect();
            let also =
                if others.is_empty() { String::new() } else { format!(" (also {})", others.join(", ")) };
            let _ = writeln!(
                out,
                "  1×{} {:>8.1} rpm: {:.2} µm at {}{also}; {}{}",
                line.rotor,
                rated.peak.speed_rpm,
                rated.peak.amplitude * 1e6,
                response.probes[resonance.probe].label,
                rated
                    .peak
                    .amplification_factor()
                    .map_or("AF not determined".to_string(), |af| format!("AF {af:.1}")),
                rated.margin.map_or(String::new(), margin_text)
            );
        }
        if minor > 0 {
            let _ = writeln!(
                out,
                "  1×{}: {minor} smaller peaks (under 1 % of the largest) in unbalance_peaks.csv",
                line.rotor
            );
        }
    }
    out
}

fn margin_text(m: SeparationMargin) -> String {
    match (m.side, m.required_percent, m.assessed) {
        (_, _, false) => ", margin not assessed".into(),
        (_, None, true) => ", critically damped (no margin required)".into(),
        (Side::Inside, Some(_), true) => ", INSIDE the operating range".into(),
        (side, Some(required), true) => format!(
            ", {:.1} % {} the operating range (API 684 asks {required:.1} %: {})",
            m.actual_percent,
            if side == Side::Below { "below" } else { "above" },
            if m.meets_requirement() { "met" } else { "NOT met" }
        ),
    }
}

//! Bounds of the command-line options, checked before any computation. An error names the option and
//! the reason; a legal but suspicious value gets a warning on stderr and the command goes on.

use rubsim::Error;

/// Highest |LPR speed| a command accepts, rpm: the model's limit. A larger value is a typing error,
/// and would cost time steps in proportion (1e9 rpm is ~21 h of `simulate`).
pub use rubsim::config::limits::MAX_SPEED_RPM;

/// Fewest time steps per LPR revolution that give trustworthy results. Measured on the shipped rotor,
/// a sweep of 21 speeds from rest over 4500–6500 rpm (150 + 150 revolutions) against 512 steps a
/// revolution: at 32, 2 of the 21 rub types differ and r_max is off by 4 % without rub, 35 % with;
/// at 16, 4 differ (47 %); at 8 and fewer the rub is lost, every speed reads "no rub". The contact
/// oscillation of a rub node (~630 Hz, 6.75 periods a revolution at 5600 rpm) then has fewer than
/// 5 steps a period.
pub const MIN_STEPS_PER_REV: usize = 32;

/// Below this many steps per revolution the results are usable but coarse (warned): at 64 and 48 one
/// rub type at a regime's border differed and r_max is off by 1–2 %; at 96 and 128 every rub type
/// agrees and r_max is within 0.5 % without rub (3 % in the chaotic rub band); 256 is within 0.06 %.
pub const COARSE_STEPS_PER_REV: usize = 128;

/// Default limit of the time steps one command may take, about an hour of one core at the full
/// model's ~8 µs a step (`rubsim bench`); `--max-steps` raises it.
pub const DEFAULT_MAX_STEPS: f64 = 5e8;

/// The full model's cost of one time step on one core, µs (`rubsim bench`: 7.7), for estimates.
const MICROSECONDS_PER_STEP: f64 = 8.0;

pub fn warn(message: &str) {
    eprintln!("warning: {message}");
}

/// Warns of every speed-dependent bearing whose table the LPR speeds `min_rpm` ..= `max_rpm` leave.
pub fn warn_extrapolation(
    rotor: &rubsim::config::RotorConfig,
    min_rpm: f64,
    max_rpm: f64,
) -> Result<(), Error> {
    let model = rubsim::model::Model::new(rotor)?;
    let range = (rubsim::rpm_to_rad_s(min_rpm), rubsim::rpm_to_rad_s(max_rpm));
    for (name, low, high) in model.extrapolated_supports(range) {
        warn(&format!(
            "bearing {name}: the speeds run outside its table ({:.0} to {:.0} rpm), where its coefficients are \
             extrapolated linearly with the end slope",
            rubsim::rad_s_to_rpm(low),
            rubsim::rad_s_to_rpm(high)
        ));
    }
    Ok(())
}

fn refuse(option: &str, value: impl std::fmt::Display, reason: &str) -> Error {
    Error::Usage(format!("{option} {value}: {reason}"))
}

pub fn finite(option: &str, value: f64) -> Result<f64, Error> {
    if value.is_finite() { Ok(value) } else { Err(refuse(option, value, "must be a finite number")) }
}

pub fn positive(option: &str, value: f64) -> Result<f64, Error> {
    if finite(option, value)? > 0.0 { Ok(value) } else { Err(refuse(option, value, "must be positive")) }
}

pub fn non_negative(option: &str, value: f64) -> Result<f64, Error> {
    if finite(option, value)? >= 0.0 { Ok(value) } else { Err(refuse(option, value, "must not be negative")) }
}

/// A whole number of at least `min`; `what` says what it counts.
pub fn at_least(option: &str, value: usize, min: usize, what: &str) -> Result<usize, Error> {
    if value >= min {
        Ok(value)
    } else {
        Err(refuse(option, value, &format!("must be at least {min} ({what})")))
    }
}

/// A signed LPR speed, rpm: finite and within ±[`MAX_SPEED_RPM`].
pub fn speed_rpm(option: &str, rpm: f64) -> Result<f64, Error> {
    if finite(option, rpm)?.abs() <= MAX_SPEED_RPM {
        Ok(rpm)
    } else {
        Err(refuse(
            option,
            rpm,
            &format!("above the {MAX_SPEED_RPM} rpm limit, far beyond any aero-engine spool"),
        ))
    }
}

/// Time steps per LPR revolution: refused below [`MIN_STEPS_PER_REV`], warned below
/// [`COARSE_STEPS_PER_REV`]. `option` is what the user gave (a --dt is judged by the steps a
/// revolution it makes at the fastest speed).
pub fn steps_per_revolution(option: &str, value: impl std::fmt::Display, steps: f64) -> Result<(), Error> {
    if steps.is_nan() || steps < MIN_STEPS_PER_REV as f64 {
        return Err(refuse(
            option,
            value,
            &format!(
                "{steps:.1} time steps per LPR revolution; at least {MIN_STEPS_PER_REV} are needed to resolve \
                 the contact oscillation of the rub (with fewer the rub is missed or wrong)"
            ),
        ));
    }
    if steps < COARSE_STEPS_PER_REV as f64 {
        warn(&format!(
            "{option} {value}: {steps:.0} time steps per LPR revolution is coarse (below \
             {COARSE_STEPS_PER_REV} r_max is off by 0.5–4 % and a rub type at a regime's border can change)"
        ));
    }
    Ok(())
}

/// The most speeds a grid takes: ten for every pixel of a picture's width, and a Campbell diagram of
/// that many eigensolutions already takes minutes.
pub const MAX_GRID_POINTS: usize = 10_000;

/// The speed grid of a Campbell diagram or a sweep: `min_option`/`max_option` in rpm, `points` of
/// them. Speeds must be at least `lowest` (0 for a Campbell diagram, above 0 for a sweep, which
/// needs the LPR turning), and `min_points` ≤ `points` ≤ [`MAX_GRID_POINTS`]; several points need
/// min < max, a single one min = max.
pub fn speed_grid(
    (min_option, min): (&str, f64),
    (max_option, max): (&str, f64),
    points: usize,
    min_points: usize,
    lowest_exclusive: bool,
) -> Result<(), Error> {
    speed_rpm(min_option, min)?;
    speed_rpm(max_option, max)?;
    if lowest_exclusive && min <= 0.0 {
        return Err(refuse(min_option, min, "must be positive (the LPR has to turn)"));
    }
    if !lowest_exclusive && min < 0.0 {
        return Err(refuse(min_option, min, "must not be negative"));
    }
    at_least("--points", points, min_points, "speeds in the grid")?;
    if points > MAX_GRID_POINTS {
        return Err(refuse(
            "--points",
            points,
            &format!("at most {MAX_GRID_POINTS} speeds in the grid (ten to a pixel of the pictures)"),
        ));
    }
    if points == 1 && min != max {
        return Err(Error::Usage(format!(
            "--points 1 runs one speed, but {min_option} {min} and {max_option} {max} differ: give the \
             speed as both, or more points"
        )));
    }
    if points > 1 && min >= max {
        return Err(Error::Usage(format!(
            "{min_option} {min} must be below {max_option} {max} for a grid of {points} speeds"
        )));
    }
    Ok(())
}

/// Values that each make their own case must differ (each case writes its own folder).
pub fn distinct(option: &str, values: &[f64]) -> Result<(), Error> {
    for (i, value) in values.iter().enumerate() {
        finite(option, *value)?;
        if values[..i].contains(value) {
            return Err(refuse(option, value, "given twice (each value is a case of its own)"));
        }
    }
    Ok(())
}

/// Refuses a run estimated at more than `max_steps` time steps; `reduce` says which options lower
/// the count.
pub fn time_steps(command: &str, steps: f64, max_steps: f64, reduce: &str) -> Result<(), Error> {
    positive("--max-steps", max_steps)?;
    if steps <= max_steps {
        return Ok(());
    }
    let hours = steps * MICROSECONDS_PER_STEP * 1e-6 / 3600.0;
    Err(Error::Usage(format!(
        "{command} would take about {steps:.3e} time steps (~{hours:.1} h of one core at \
         {MICROSECONDS_PER_STEP} µs a step), more than --max-steps {max_steps:e}: {reduce}, or raise --max-steps"
    )))
}

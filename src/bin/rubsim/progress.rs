//! A progress line on stderr for long runs, redrawn at most twice a second.

use std::io::Write;
use std::sync::Mutex;
use std::time::{Duration, Instant};

pub struct Progress {
    label: String,
    started: Instant,
    last: Mutex<Option<Instant>>,
}

impl Progress {
    pub fn new(label: &str) -> Progress {
        Progress { label: label.to_string(), started: Instant::now(), last: Mutex::new(None) }
    }

    pub fn elapsed_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Shows `done` of `total` (in `unit`), with the rate and the time left.
    pub fn update(&self, done: f64, total: f64, unit: &str) {
        let now = Instant::now();
        {
            let mut last = self.last.lock().expect("progress lock");
            if last.is_some_and(|t| now - t < Duration::from_millis(500)) && done < total {
                return;
            }
            *last = Some(now);
        }
        let elapsed = self.elapsed_s();
        let fraction = if total > 0.0 { (done / total).clamp(0.0, 1.0) } else { 1.0 };
        let left = if fraction > 0.0 { elapsed * (1.0 - fraction) / fraction } else { f64::NAN };
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r{}: {done:.3}/{total:.3} {unit} ({:.0} %), {elapsed:.1} s elapsed, ~{left:.0} s left   ",
            self.label,
            100.0 * fraction
        );
        let _ = err.flush();
    }

    pub fn finish(&self) {
        eprintln!("\r{}: done in {:.1} s{:40}", self.label, self.elapsed_s(), "");
    }
}

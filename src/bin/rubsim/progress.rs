//! Progress of long runs on stderr. On a terminal, an indicatif bar with the rate and the time left,
//! redrawn in place; when stderr is not a terminal (a CI log, a file), no carriage-return line but a
//! plain line at each tenth of the work (at most one a second, so a short run shows only its summary)
//! and a final summary, so a log stays readable.
//!
//! The library reports progress through `(done, total)` callbacks; [`Progress::update`] is one, safe to
//! call from worker threads and from the time-stepping loop (it touches the bar only every
//! 1/[`REDRAWS`] of the work).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// Updates of the bar over a whole run (a finer position would not show on a 40-column bar).
const REDRAWS: u64 = 1000;
/// How often the terminal bar is redrawn while the work does not report (an eigensolution, a long
/// speed), so that the elapsed time keeps running.
const STEADY_TICK: Duration = Duration::from_millis(250);
/// Shortest interval between two plain lines, ms.
const PLAIN_LINE_INTERVAL_MS: u64 = 1000;

pub struct Progress {
    bar: ProgressBar,
    label: String,
    unit: &'static str,
    terminal: bool,
    /// The bar is touched again once `done` reaches this.
    next_update: AtomicU64,
    /// Plain lines: the tenths of the work already reported, and when the last line was written (ms
    /// since the start).
    reported_tenths: AtomicU64,
    last_line_ms: AtomicU64,
}

impl Progress {
    /// Progress of `total` units of work (`unit`, e.g. "speeds"), shown as `label`.
    pub fn new(label: &str, total: usize, unit: &'static str) -> Progress {
        let terminal = std::io::stderr().is_terminal();
        let target = if terminal { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() };
        let bar = ProgressBar::with_draw_target(Some(total as u64), target);
        let template = format!(
            "{{prefix}} [{{bar:25}}] {{human_pos}}/{{human_len}} {unit}, {{elapsed}} elapsed, ~{{eta}} left \
             ({{per_sec}})"
        );
        bar.set_style(ProgressStyle::with_template(&template).expect("valid template").progress_chars("=> "));
        bar.set_prefix(label.to_string());
        if terminal {
            bar.enable_steady_tick(STEADY_TICK);
        }
        Progress {
            bar,
            label: label.to_string(),
            unit,
            terminal,
            next_update: AtomicU64::new(0),
            reported_tenths: AtomicU64::new(0),
            last_line_ms: AtomicU64::new(0),
        }
    }

    pub fn elapsed_s(&self) -> f64 {
        self.bar.elapsed().as_secs_f64()
    }

    /// `done` of `total` units (the total may grow as the work is found).
    pub fn update(&self, done: usize, total: usize) {
        let (done, total) = (done as u64, total as u64);
        if done < self.next_update.load(Ordering::Relaxed) && done < total {
            return;
        }
        self.next_update.store(done + (total / REDRAWS).max(1), Ordering::Relaxed);
        if self.bar.length() != Some(total) {
            self.bar.set_length(total);
        }
        self.bar.set_position(done);
        if !self.terminal && total > 0 {
            let tenths = (10 * done / total).min(9);
            let now_ms = self.bar.elapsed().as_millis() as u64;
            let quiet_since = now_ms.saturating_sub(self.last_line_ms.load(Ordering::Relaxed));
            if tenths > self.reported_tenths.load(Ordering::Relaxed) && quiet_since >= PLAIN_LINE_INTERVAL_MS
            {
                self.reported_tenths.fetch_max(tenths, Ordering::Relaxed);
                self.last_line_ms.store(now_ms, Ordering::Relaxed);
                self.plain_line(done, total);
            }
        }
    }

    fn plain_line(&self, done: u64, total: u64) {
        let elapsed = self.elapsed_s();
        let fraction = done as f64 / total as f64;
        let left = elapsed * (1.0 - fraction) / fraction;
        eprintln!(
            "{}: {:.0} % ({done}/{total} {}), {elapsed:.1} s elapsed, ~{left:.0} s left",
            self.label,
            100.0 * fraction,
            self.unit
        );
    }

    /// Runs `f` (which prints to stdout) with the bar out of the way.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.bar.suspend(f)
    }

    /// Removes the bar and says how long the run took.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
        eprintln!("{}: done in {:.1} s", self.label, self.elapsed_s());
    }
}

//! One progress style for every long command (`run`, `compare`, `bench`, `reproduce`), on
//! stderr only, never on stdout or in an output file:
//! - stderr is a terminal: a bar (`indicatif`), redrawn at most ~20 times a second;
//! - otherwise (a log, a pipe, CI): a plain line every [`LINE_EVERY`] of wall time,
//!   `progress: 1234/5000 steps (24.7 %), 3.2 s elapsed, eta 9.8 s`;
//! - `--quiet`: nothing.
//!
//! The environment variable `DECONFLICT_PROGRESS_EVERY` (seconds) changes the interval of the
//! plain lines (0: at every update), for logs and tests.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Interval of the plain progress lines.
pub const LINE_EVERY: Duration = Duration::from_secs(10);

static QUIET: AtomicBool = AtomicBool::new(false);

/// `--quiet`: no progress at all.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether `--quiet` was given.
pub fn is_quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

enum Style {
    Quiet,
    Bar(indicatif::ProgressBar),
    Lines {
        every: Duration,
        last: Mutex<Instant>,
        message: Mutex<String>,
    },
}

/// Progress of one command over `total` units (steps, runs, measurements).
pub struct Progress {
    unit: &'static str,
    started: Instant,
    done: AtomicU64,
    total: AtomicU64,
    style: Style,
}

impl Progress {
    /// Progress over `total` `unit`s (e.g. "steps"), in the style stderr calls for.
    pub fn new(unit: &'static str, total: u64) -> Self {
        let style = if QUIET.load(Ordering::Relaxed) {
            Style::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(total);
            bar.set_style(
                indicatif::ProgressStyle::with_template(&format!(
                    "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {unit} (eta {{eta}}) {{msg}}"
                ))
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            Style::Bar(bar)
        } else {
            let every = std::env::var("DECONFLICT_PROGRESS_EVERY")
                .ok()
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|s| s.is_finite() && *s >= 0.0)
                .map_or(LINE_EVERY, Duration::from_secs_f64);
            Style::Lines {
                every,
                last: Mutex::new(Instant::now()),
                message: Mutex::new(String::new()),
            }
        };
        Progress {
            unit,
            started: Instant::now(),
            done: AtomicU64::new(0),
            total: AtomicU64::new(total),
            style,
        }
    }

    /// The total is now `total`, of which `done` are done (a resumed campaign).
    pub fn set(&self, done: u64, total: u64) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
        if let Style::Bar(bar) = &self.style {
            bar.set_length(total);
            bar.set_position(done);
        }
    }

    /// What was done last (shown beside the count).
    pub fn message(&self, text: String) {
        match &self.style {
            Style::Bar(bar) => bar.set_message(text),
            Style::Lines { message, .. } => {
                if let Ok(mut m) = message.lock() {
                    *m = text;
                }
            }
            Style::Quiet => {}
        }
    }

    /// `n` more units done.
    pub fn inc(&self, n: u64) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        match &self.style {
            Style::Bar(bar) => bar.inc(n),
            Style::Lines { every, last, .. } => {
                let Ok(mut last) = last.lock() else { return };
                let now = Instant::now();
                if now.duration_since(*last) >= *every {
                    *last = now;
                    drop(last);
                    eprintln!("{}", self.line(done));
                }
            }
            Style::Quiet => {}
        }
    }

    /// Clears the bar (plain lines need no closing).
    pub fn finish(&self) {
        if let Style::Bar(bar) = &self.style {
            bar.finish_and_clear();
        }
    }

    fn line(&self, done: u64) -> String {
        let total = self.total.load(Ordering::Relaxed);
        let elapsed = self.started.elapsed().as_secs_f64();
        let mut line = format!("progress: {done}/{total} {}", self.unit);
        if total > 0 {
            line.push_str(&format!(" ({:.1} %)", 100.0 * done as f64 / total as f64));
        }
        line.push_str(&format!(", {elapsed:.1} s elapsed"));
        if done > 0 && total >= done {
            let eta = elapsed * (total - done) as f64 / done as f64;
            line.push_str(&format!(", eta {eta:.1} s"));
        }
        if let Style::Lines { message, .. } = &self.style {
            if let Ok(m) = message.lock() {
                if !m.is_empty() {
                    line.push_str(&format!(" ({m})"));
                }
            }
        }
        line
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_say_count_share_elapsed_and_eta() {
        let p = Progress {
            unit: "steps",
            started: Instant::now(),
            done: AtomicU64::new(0),
            total: AtomicU64::new(5000),
            style: Style::Quiet,
        };
        let line = p.line(1234);
        assert!(
            line.starts_with("progress: 1234/5000 steps (24.7 %), ")
                && line.contains(" s elapsed, eta "),
            "{line}"
        );
        assert_eq!(p.line(0).matches("eta").count(), 0);
    }
}

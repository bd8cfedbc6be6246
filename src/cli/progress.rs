//! A progress bar on stderr for runs and sweeps that last longer than about a second; none when
//! stderr is not a terminal or with `--quiet`, so scripts and pipes see clean output.

use indicatif::{ProgressBar, ProgressStyle};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Delay before the bar appears: short runs print nothing.
const SHOW_AFTER: Duration = Duration::from_secs(1);

pub(super) struct Bar {
    enabled: bool,
    total: u64,
    start: Instant,
    done: AtomicU64,
    bar: OnceLock<ProgressBar>,
}

impl Bar {
    pub(super) fn new(total_steps: u64, enabled: bool) -> Self {
        Self {
            enabled,
            total: total_steps,
            start: Instant::now(),
            done: AtomicU64::new(0),
            bar: OnceLock::new(),
        }
    }

    /// Records `n` more completed steps (called from worker threads).
    pub(super) fn advance(&self, n: u64) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        if !self.enabled || self.start.elapsed() < SHOW_AFTER {
            return;
        }
        let bar = self.bar.get_or_init(|| {
            let b = ProgressBar::new(self.total);
            b.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {percent:>3}% steps {pos}/{len}, eta {eta}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            b
        });
        bar.set_position(done.min(self.total));
    }

    pub(super) fn finish(&self) {
        if let Some(b) = self.bar.get() {
            b.finish_and_clear();
        }
    }
}

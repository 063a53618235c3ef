//! Progress display: an indicatif bar on a terminal, otherwise a log line at a steady interval
//! with done, failed, runs/s and ETA.

use indicatif::{ProgressBar, ProgressStyle};
use sortie::exec::Progress;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

pub struct CliProgress {
    bar: Option<ProgressBar>,
    log: bool,
    interval: Duration,
    start: Instant,
    planned: AtomicU64,
    base: AtomicU64,
    done: AtomicU64,
    failed: AtomicU64,
    last_log: Mutex<Instant>,
}

impl CliProgress {
    pub fn new(bar: bool, log: bool, log_interval_s: f64) -> Self {
        let bar = bar.then(|| {
            let b = ProgressBar::new(0);
            b.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} runs, {msg} [{elapsed_precise} < {eta_precise}]",
                )
                .expect("valid template"),
            );
            b
        });
        let now = Instant::now();
        Self {
            bar,
            log,
            interval: Duration::from_secs_f64(log_interval_s.max(0.1)),
            start: now,
            planned: AtomicU64::new(0),
            base: AtomicU64::new(0),
            done: AtomicU64::new(0),
            failed: AtomicU64::new(0),
            last_log: Mutex::new(now),
        }
    }

    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }

    fn log_line(&self) {
        let done = self.done.load(Ordering::Relaxed);
        let base = self.base.load(Ordering::Relaxed);
        let planned = self.planned.load(Ordering::Relaxed);
        let el = self.start.elapsed().as_secs_f64();
        let rate = done as f64 / el.max(1e-9);
        let left = planned.saturating_sub(base + done);
        let eta = if rate > 0.0 { format!("{:.0} s", left as f64 / rate) } else { "?".into() };
        note!(
            "progress: {} of {} runs done, {} failed, {:.0} runs/s, ETA {}",
            base + done,
            planned,
            self.failed.load(Ordering::Relaxed),
            rate,
            eta
        );
    }
}

impl Progress for CliProgress {
    fn begin(&self, planned: u64, already_done: u64) {
        self.planned.store(planned, Ordering::Relaxed);
        self.base.store(already_done, Ordering::Relaxed);
        if let Some(b) = &self.bar {
            b.set_length(planned);
            b.set_position(already_done);
        }
    }

    fn run_finished(&self, ok: bool) {
        self.done.fetch_add(1, Ordering::Relaxed);
        if !ok {
            self.failed.fetch_add(1, Ordering::Relaxed);
        }
        if let Some(b) = &self.bar {
            b.inc(1);
            if !ok {
                b.set_message(format!("{} failed", self.failed.load(Ordering::Relaxed)));
            }
            return;
        }
        if !self.log {
            return;
        }
        let mut last = self.last_log.lock().expect("not poisoned");
        if last.elapsed() >= self.interval {
            *last = Instant::now();
            drop(last);
            self.log_line();
        }
    }
}

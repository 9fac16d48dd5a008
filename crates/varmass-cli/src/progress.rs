//! A progress bar on stderr for long runs: shown only when stderr is a
//! terminal, and only once a run has lasted more than a second, so short
//! runs and scripts see nothing. Progress is the fraction of the time span
//! covered.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long a run goes before the bar appears.
pub const DELAY: Duration = Duration::from_secs(1);

/// Positions of the bar (the span is shown in thousandths).
const STEPS: u64 = 1000;

/// The progress of one run.
#[derive(Debug)]
pub struct Progress {
    enabled: bool,
    start: Instant,
    span: (f64, f64),
    bar: Option<ProgressBar>,
    calls: u32,
}

impl Progress {
    /// Progress over `span`, enabled when stderr is a terminal.
    pub fn for_terminal(span: (f64, f64)) -> Self {
        Self::new(span, std::io::stderr().is_terminal())
    }

    /// Progress over `span`, shown only if `enabled`.
    pub fn new(span: (f64, f64), enabled: bool) -> Self {
        Self {
            enabled,
            start: Instant::now(),
            span,
            bar: None,
            calls: 0,
        }
    }

    /// Whether the bar may be shown (then the run must deliver samples).
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// The run has reached time `t`.
    #[inline]
    pub fn update(&mut self, t: f64) {
        if !self.enabled {
            return;
        }
        self.calls = self.calls.wrapping_add(1);
        if self.calls % 64 != 0 {
            return;
        }
        let (t0, t_end) = self.span;
        let fraction = ((t - t0) / (t_end - t0)).clamp(0.0, 1.0);
        let position = (fraction * STEPS as f64) as u64;
        match &self.bar {
            Some(bar) => bar.set_position(position),
            None if self.start.elapsed() >= DELAY => {
                let bar = ProgressBar::with_draw_target(Some(STEPS), ProgressDrawTarget::stderr());
                if let Ok(style) = ProgressStyle::default_bar()
                    .template("{elapsed_precise} [{bar:40}] {percent:>3}% of the time span")
                {
                    bar.set_style(style.progress_chars("=> "));
                }
                bar.set_position(position);
                self.bar = Some(bar);
            }
            None => {}
        }
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}

/// The progress of `varmass mc`: samples done out of those asked, on a
/// terminal only, once the run has lasted more than [`DELAY`].
#[derive(Debug)]
pub struct SampleProgress {
    enabled: bool,
    start: Instant,
    total: u64,
    bar: Option<ProgressBar>,
}

impl SampleProgress {
    /// Progress over `total` samples, shown when stderr is a terminal.
    pub fn for_terminal(total: u64) -> Self {
        Self {
            enabled: std::io::stderr().is_terminal(),
            start: Instant::now(),
            total,
            bar: None,
        }
    }

    /// Progress over `total` samples that is never shown (a run inside
    /// another program).
    pub fn hidden(total: u64) -> Self {
        Self {
            enabled: false,
            start: Instant::now(),
            total,
            bar: None,
        }
    }

    /// `done` samples have finished.
    pub fn update(&mut self, done: u64) {
        if !self.enabled {
            return;
        }
        match &self.bar {
            Some(bar) => bar.set_position(done),
            None if self.start.elapsed() >= DELAY => {
                let bar =
                    ProgressBar::with_draw_target(Some(self.total), ProgressDrawTarget::stderr());
                if let Ok(style) = ProgressStyle::default_bar()
                    .template("{elapsed_precise} [{bar:40}] {pos}/{len} samples, {eta} left")
                {
                    bar.set_style(style.progress_chars("=> "));
                }
                bar.set_position(done);
                self.bar = Some(bar);
            }
            None => {}
        }
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

impl Drop for SampleProgress {
    fn drop(&mut self) {
        self.finish();
    }
}

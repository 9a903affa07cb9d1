//! Progress of a study on stderr: an indicatif bar with rate and ETA when stderr is a terminal,
//! otherwise (batch jobs, CI, Slurm logs) a plain line every 10 % of the runs or every 30 s,
//! whichever comes first.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProgressMode {
    /// Bar on a terminal, plain lines otherwise.
    Auto,
    /// Plain lines only.
    Lines,
    /// Nothing.
    Quiet,
}

/// Progress over the runs a study does now.
pub struct Progress {
    bar: Option<ProgressBar>,
    lines: bool,
    label: String,
    total: usize,
    done: usize,
    start: Instant,
    last_line: Instant,
    next_fraction: f64,
}

const LINE_EVERY: Duration = Duration::from_secs(30);

impl Progress {
    /// `total` runs to do now; `label` prefixes every line (e.g. `study` or `study 1/3`).
    pub fn new(mode: ProgressMode, total: usize, label: &str) -> Self {
        let tty = std::io::stderr().is_terminal();
        let bar = (mode == ProgressMode::Auto && tty && total > 0).then(|| {
            let b = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            b.set_style(
                ProgressStyle::with_template(
                    "{prefix} [{bar:40.cyan/blue}] {pos}/{len} runs  {per_sec}  elapsed {elapsed}  ETA {eta}",
                )
                .expect("template")
                .progress_chars("=> "),
            );
            b.set_prefix(label.to_string());
            b.enable_steady_tick(Duration::from_millis(500));
            b
        });
        let lines = bar.is_none() && mode != ProgressMode::Quiet;
        let now = Instant::now();
        Self { bar, lines, label: label.to_string(), total, done: 0, start: now, last_line: now, next_fraction: 0.1 }
    }

    /// One more run finished.
    pub fn inc(&mut self) {
        self.done += 1;
        if let Some(b) = &self.bar {
            b.inc(1);
            return;
        }
        if !self.lines {
            return;
        }
        let frac = self.done as f64 / self.total.max(1) as f64;
        if frac + 1e-12 >= self.next_fraction || self.last_line.elapsed() >= LINE_EVERY || self.done == self.total {
            while self.next_fraction <= frac + 1e-12 {
                self.next_fraction += 0.1;
            }
            self.last_line = Instant::now();
            let el = self.start.elapsed().as_secs_f64();
            let rate = self.done as f64 / el.max(1e-9);
            let eta = (self.total - self.done) as f64 / rate.max(1e-9);
            eprintln!(
                "{}: {}/{} runs ({:.0} %), {:.1} s elapsed, {:.2} runs/s, ETA {:.0} s",
                self.label,
                self.done,
                self.total,
                100.0 * frac,
                el,
                rate,
                eta
            );
        }
    }

    /// Print a message without breaking the bar.
    pub fn message(&self, msg: &str) {
        match &self.bar {
            Some(b) => b.println(msg),
            None => eprintln!("{msg}"),
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

//! The progress of a bench, on stderr (never on stdout, where the table goes).
//!
//! On a terminal, an indicatif bar; otherwise (a log file, a cluster job) one line every few
//! seconds, `bench: 120/300 runs done, 120 succeeded, 0 failed, 14 s`, and the same line once
//! more at the end. The three counts are updated together under one lock and read together, so
//! every line and every frame of the bar adds up: succeeded + failed = done ≤ runs. A run that
//! stopped with an error counts as failed.
use std::io::Write;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How a bench shows its progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProgressMode {
    /// Nothing (library use, tests).
    Quiet,
    /// An indicatif bar on stderr.
    Bar,
    /// A line on stderr every `every`, and one at the end.
    Lines {
        /// Time between two lines.
        every: Duration,
    },
}

/// The default time between two progress lines when stderr is not a terminal.
pub const LINE_EVERY: Duration = Duration::from_secs(5);

impl ProgressMode {
    /// A bar when stderr is a terminal, else a line every `every`.
    pub fn for_stderr(every: Duration) -> ProgressMode {
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            ProgressMode::Bar
        } else {
            ProgressMode::Lines { every }
        }
    }
}

/// Runs done so far, and how they ended.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Runs of the bench.
    pub runs: usize,
    /// Runs done.
    pub done: usize,
    /// Done and succeeded.
    pub succeeded: usize,
    /// Done and failed (or stopped by an error).
    pub failed: usize,
}

impl Counts {
    /// `120/300 runs done, 120 succeeded, 0 failed`.
    pub fn text(&self) -> String {
        format!(
            "{}/{} runs done, {} succeeded, {} failed",
            self.done, self.runs, self.succeeded, self.failed
        )
    }
}

/// The progress of one bench: call [`Progress::done`] after each run, from any thread.
pub struct Progress {
    counts: Mutex<Counts>,
    bar: Option<indicatif::ProgressBar>,
    began: Instant,
}

impl Progress {
    /// The progress of `runs` runs (a bar only in [`ProgressMode::Bar`]).
    pub fn new(runs: usize, mode: ProgressMode) -> Progress {
        let bar = (mode == ProgressMode::Bar).then(|| {
            let bar = indicatif::ProgressBar::with_draw_target(
                Some(runs as u64),
                indicatif::ProgressDrawTarget::stderr(),
            );
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:30} {msg} · {elapsed} elapsed, ETA {eta}",
            ) {
                bar.set_style(style);
            }
            bar
        });
        let counts = Counts {
            runs,
            ..Counts::default()
        };
        if let Some(bar) = &bar {
            bar.set_message(counts.text());
        }
        Progress {
            counts: Mutex::new(counts),
            bar,
            began: Instant::now(),
        }
    }

    /// One more run done.
    pub fn done(&self, success: bool) {
        let mut counts = self.counts.lock().unwrap_or_else(|p| p.into_inner());
        counts.done += 1;
        if success {
            counts.succeeded += 1;
        } else {
            counts.failed += 1;
        }
        if let Some(bar) = &self.bar {
            // The message carries every count; the position only draws the bar and the ETA.
            bar.set_position(counts.done as u64);
            bar.set_message(counts.text());
        }
    }

    /// The counts so far.
    pub fn counts(&self) -> Counts {
        *self.counts.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// `bench: 120/300 runs done, 120 succeeded, 0 failed, 14 s`.
    pub fn line(&self) -> String {
        format!(
            "bench: {}, {}",
            self.counts().text(),
            duration(self.began.elapsed())
        )
    }

    /// Runs `work` while showing the progress as `mode` says: in [`ProgressMode::Lines`] a line
    /// every `every` while it runs and one when it is over.
    pub fn around<T>(&self, mode: ProgressMode, work: impl FnOnce() -> T) -> T {
        let result = match mode {
            ProgressMode::Lines { every } => std::thread::scope(|scope| {
                let (stop, stopped) = mpsc::channel::<()>();
                scope.spawn(move || {
                    while let Err(RecvTimeoutError::Timeout) = stopped.recv_timeout(every) {
                        stderr_line(&self.line());
                    }
                });
                let result = work();
                drop(stop);
                result
            }),
            ProgressMode::Bar | ProgressMode::Quiet => work(),
        };
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        if let ProgressMode::Lines { .. } = mode {
            stderr_line(&self.line());
        }
        result
    }
}

/// `14 s`, `2 min 05 s`, `1 h 02 min`: whole seconds, for a line a person reads.
pub fn duration(elapsed: Duration) -> String {
    let s = elapsed.as_secs();
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, s / 60 % 60),
    }
}

/// A line on stderr; a closed stderr is ignored (progress is not worth a panic).
fn stderr_line(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_in_whole_units() {
        let d = |s| duration(Duration::from_secs_f64(s));
        assert_eq!(d(0.4), "0 s");
        assert_eq!(d(14.9), "14 s");
        assert_eq!(d(125.0), "2 min 05 s");
        assert_eq!(d(3725.0), "1 h 02 min");
    }

    #[test]
    fn counts_add_up_whatever_the_threads() {
        let progress = Progress::new(400, ProgressMode::Quiet);
        std::thread::scope(|scope| {
            for t in 0..4 {
                let progress = &progress;
                scope.spawn(move || {
                    for i in 0..100 {
                        progress.done((i + t) % 5 != 0);
                        let c = progress.counts();
                        assert_eq!(c.succeeded + c.failed, c.done);
                        assert!(c.done <= c.runs);
                    }
                });
            }
        });
        let c = progress.counts();
        assert_eq!((c.done, c.succeeded, c.failed), (400, 320, 80));
        assert_eq!(c.text(), "400/400 runs done, 320 succeeded, 80 failed");
        assert!(progress
            .line()
            .starts_with("bench: 400/400 runs done, 320 succeeded, 80 failed, "));
    }
}

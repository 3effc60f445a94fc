//! A one-line progress bar on standard error, drawn only when standard error is a terminal
//! (so logs and CI output stay clean). Hand-rolled: a bar, a count and the current target are
//! all a benchmark needs, and that is not worth a dependency tree.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// A progress bar for one phase.
pub(super) struct Progress {
    label: String,
    enabled: bool,
    last: Option<Instant>,
    started: Instant,
}

impl Progress {
    /// A bar for a phase (`apartment`, `scaling ×10`…).
    pub(super) fn new(label: impl Into<String>, enabled: bool) -> Progress {
        Progress {
            label: label.into(),
            enabled: enabled && std::io::stderr().is_terminal(),
            last: None,
            started: Instant::now(),
        }
    }

    /// Shows `done` of `total`, working on `current`.
    pub(super) fn update(&mut self, done: usize, total: usize, current: &str) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        let finished = done >= total;
        if !finished
            && self
                .last
                .is_some_and(|t| now - t < Duration::from_millis(40))
        {
            return;
        }
        self.last = Some(now);
        let width = 30;
        let filled = (done * width).checked_div(total).unwrap_or(width);
        let bar: String = (0..width)
            .map(|i| if i < filled { '#' } else { '.' })
            .collect();
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r{} [{bar}] {done}/{total} {:.1}s {current}\x1b[K",
            self.label,
            self.started.elapsed().as_secs_f64()
        );
        if finished {
            let _ = writeln!(err);
        }
        let _ = err.flush();
    }
}

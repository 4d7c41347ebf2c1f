//! Progress on stderr for long runs (`montecarlo`, `sweep`): a counter
//! rewritten in place, only when stderr is a terminal.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};

/// Counts finished launches out of a total.
pub struct Progress {
    done: AtomicU64,
    total: u64,
    show: bool,
}

impl Progress {
    /// A counter over `total` launches.
    pub fn new(total: u64) -> Self {
        Self {
            done: AtomicU64::new(0),
            total,
            show: std::io::stderr().is_terminal(),
        }
    }

    /// One more launch done (callable from any thread).
    pub fn tick(&self) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.show {
            eprint!("\r{n}/{} launches", self.total);
        }
    }

    /// Ends the counter's line.
    pub fn finish(&self) {
        if self.show {
            eprintln!();
        }
    }
}

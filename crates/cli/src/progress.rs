//! Progress on stderr for long runs (`montecarlo`, `sweep`): a bar with the
//! count, the elapsed time and the time left, rewritten in place, only when
//! stderr is a terminal (never in a log or a pipe).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Width of the bar, characters.
const BAR_WIDTH: usize = 30;

/// Counts finished launches out of a total.
pub struct Progress {
    done: AtomicU64,
    total: u64,
    show: bool,
    started: Instant,
}

impl Progress {
    /// A counter over `total` launches.
    pub fn new(total: u64) -> Self {
        Self {
            done: AtomicU64::new(0),
            total,
            show: std::io::stderr().is_terminal(),
            started: Instant::now(),
        }
    }

    /// One more launch done (callable from any thread).
    pub fn tick(&self) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.show {
            let elapsed_s = self.started.elapsed().as_secs_f64();
            eprint!("\r{}", line(n, self.total, elapsed_s));
        }
    }

    /// Ends the counter's line.
    pub fn finish(&self) {
        if self.show {
            eprintln!();
        }
    }
}

/// `[#####-----]  n/total launches  elapsed  ETA`, the time left from the
/// mean rate so far.
fn line(done: u64, total: u64, elapsed_s: f64) -> String {
    let fraction = if total == 0 {
        1.0
    } else {
        (done as f64 / total as f64).min(1.0)
    };
    let filled = (fraction * BAR_WIDTH as f64).round() as usize;
    let bar = format!("{}{}", "#".repeat(filled), "-".repeat(BAR_WIDTH - filled));
    let left_s = if done == 0 {
        None
    } else {
        Some(elapsed_s / done as f64 * total.saturating_sub(done) as f64)
    };
    let eta = left_s.map_or_else(|| "--:--".to_string(), clock);
    format!(
        "[{bar}] {done}/{total} launches  {} elapsed  ETA {eta} ",
        clock(elapsed_s)
    )
}

/// m:ss, or h:mm:ss from an hour.
fn clock(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    let (h, m, s) = (s / 3600, s / 60 % 60, s % 60);
    if h > 0 {
        format!("{h}:{m:02}:{s:02}")
    } else {
        format!("{m}:{s:02}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_shows_count_elapsed_and_time_left() {
        assert_eq!(
            line(25, 100, 30.0),
            format!(
                "[{}{}] 25/100 launches  0:30 elapsed  ETA 1:30 ",
                "#".repeat(8),
                "-".repeat(22)
            )
        );
        assert!(line(0, 10, 0.0).contains("ETA --:--"));
        assert!(line(10, 10, 3725.0).contains("1:02:05 elapsed  ETA 0:00"));
        assert!(line(0, 0, 0.0).starts_with(&format!("[{}]", "#".repeat(30))));
    }
}

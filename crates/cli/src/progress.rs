//! Progress on stderr for long runs (`montecarlo`, `sweep`): indicatif's
//! bar with the count, the elapsed time and the time left, redrawn at most
//! 20 times a second, only when stderr is a terminal (never in a log or a
//! pipe).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The bar: `[#####-----] n/total launches  m:ss elapsed  ETA m:ss`.
const TEMPLATE: &str = "[{bar:30}] {pos}/{len} launches  {elapsed} elapsed  ETA {eta} ";

/// Counts finished launches out of a total.
pub struct Progress {
    bar: ProgressBar,
}

impl Progress {
    /// A counter over `total` launches.
    pub fn new(total: u64) -> Self {
        // stderr's target draws nothing unless stderr is a terminal.
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(TEMPLATE) {
            bar.set_style(style.progress_chars("#-"));
        }
        Self { bar }
    }

    /// One more launch done (callable from any thread).
    pub fn tick(&self) {
        self.bar.inc(1);
    }

    /// Clears the bar (the summary lines follow).
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_template_is_valid_and_counts_every_tick() {
        assert!(ProgressStyle::with_template(TEMPLATE).is_ok());
        let p = Progress::new(10);
        std::thread::scope(|s| {
            for _ in 0..10 {
                s.spawn(|| p.tick());
            }
        });
        assert_eq!(p.bar.position(), 10);
        p.finish();
    }
}

//! Stage-1 editing (paper section 6): checks that do not depend on the
//! estimate, the same for every sensor: the flight window, then the
//! sensor's own value checks (`ascent_fusion::Sensor::check`, e.g.
//! `ascent_radar::edit`), then time-tag order per channel and against the
//! filter.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

pub use ascent_fusion::Refusal;
use ascent_radar::edit::FlightWindow;
use hifitime::{Duration, Epoch};
use std::collections::VecDeque;

/// Checks a time tag against the flight window.
pub fn check_window(epoch: Epoch, window: &FlightWindow) -> Result<(), Refusal> {
    if epoch < window.start || epoch > window.end {
        return Err(Refusal::new("outside_window", format!("{epoch}")));
    }
    Ok(())
}

/// Time-tag order of one channel: strictly increasing.
pub fn check_order(epoch: Epoch, last: Option<Epoch>) -> Result<(), Refusal> {
    match last {
        Some(prev) if epoch == prev => Err(Refusal::new("duplicate_time", format!("{epoch}"))),
        Some(prev) if epoch < prev => Err(Refusal::new(
            "time_not_increasing",
            format!("{epoch} < {prev}"),
        )),
        _ => Ok(()),
    }
}

/// Most items a reordering window holds (20-Hz triples from 50 stations
/// over the 2-s window are 2000): a flood of lines within one second of
/// tag time releases the oldest instead of growing memory.
pub const MAX_REORDER_ITEMS: usize = 10_000;

/// Time-tag order across sources, before the filter sees anything: puts
/// items that arrive out of tag order by up to `window_s` back in order
/// (equal tags in arrival order), as the stream session does.
///
/// Without it, one wrongly tagged measurement (a station clock 1 s ahead,
/// its measurement arriving among the others' of the right time) moves the
/// filter ahead, and every good measurement tagged between the true and the
/// wrong time is then rejected as `time_reversed`. An item is held until a
/// tag `window_s` newer has arrived; one older than what has already been
/// released is handed back at once (late), for the caller to reject.
///
/// The window's clock is the second-newest tag seen, not the newest: one
/// wild tag (a date typo, a tag of 1e16 s) waits alone at the back instead
/// of releasing everything and making every later item late; a real jump
/// (a station acquiring after a gap) is confirmed by the next item.
#[derive(Debug)]
pub struct Reorder<T> {
    window: Duration,
    /// Waiting items by tag (as a TAI duration: one time-scale conversion
    /// per item, not one per comparison), kept sorted; input is nearly in
    /// order, so an item almost always goes to the back.
    pending: VecDeque<(Duration, T)>,
    /// The newest and second-newest tags seen.
    newest: [Option<Duration>; 2],
    released_until: Option<Duration>,
}

impl<T> Reorder<T> {
    /// A window of `window_s` seconds of tag time.
    pub fn new(window_s: f64) -> Self {
        Self {
            window: Duration::from_seconds(window_s),
            pending: VecDeque::new(),
            newest: [None, None],
            released_until: None,
        }
    }

    /// Takes one item tagged `epoch`; appends to `out` those now due, in
    /// tag order. An item older than one already released is returned
    /// (late) and not held.
    #[must_use = "a late item is handed back, not held"]
    pub fn push(&mut self, epoch: Epoch, item: T, out: &mut Vec<T>) -> Option<T> {
        let tag = epoch.to_tai_duration();
        if self.released_until.is_some_and(|r| tag < r) {
            return Some(item);
        }
        self.note_tag(tag);
        // After every item with a tag ≤ this one: equal tags keep their
        // arrival order.
        let at = self.pending.partition_point(|(t, _)| *t <= tag);
        self.pending.insert(at, (tag, item));
        let clock = self.newest[1].unwrap_or(tag);
        self.release(Some(clock - self.window), out);
        while self.pending.len() > MAX_REORDER_ITEMS {
            self.release_front(out);
        }
        None
    }

    fn note_tag(&mut self, tag: Duration) {
        match self.newest {
            [Some(first), _] if tag <= first => {
                self.newest[1] = Some(self.newest[1].map_or(tag, |s| s.max(tag)));
            }
            [first, _] => self.newest = [Some(tag), first],
        }
    }

    /// Appends every item still waiting, in tag order.
    pub fn finish(&mut self, out: &mut Vec<T>) {
        self.release(None, out);
    }

    fn release(&mut self, until: Option<Duration>, out: &mut Vec<T>) {
        while let Some((tag, _)) = self.pending.front() {
            if until.is_some_and(|u| *tag > u) {
                break;
            }
            self.release_front(out);
        }
    }

    fn release_front(&mut self, out: &mut Vec<T>) {
        if let Some((tag, item)) = self.pending.pop_front() {
            self.released_until = Some(tag);
            out.push(item);
        }
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing)]
mod tests {
    use super::*;

    fn reordered(tags: &[f64], window_s: f64) -> Vec<usize> {
        let t0 = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let mut r = Reorder::new(window_s);
        let mut out = Vec::new();
        for (i, t) in tags.iter().enumerate() {
            if let Some(late) = r.push(t0 + Duration::from_seconds(*t), i, &mut out) {
                out.push(late);
            }
        }
        r.finish(&mut out);
        out
    }

    #[test]
    fn a_tag_one_second_ahead_waits_for_the_others() {
        // Four stations at 0.5 Hz; the first one's tag at 10 s says 11 s.
        let tags = [8.0, 8.0, 8.0, 8.0, 11.0, 10.0, 10.0, 10.0, 12.0, 12.0];
        assert_eq!(reordered(&tags, 2.0), [0, 1, 2, 3, 5, 6, 7, 4, 8, 9]);
    }

    #[test]
    fn in_order_input_is_unchanged_and_late_items_pass_at_once() {
        let tags = [1.0, 2.0, 2.0, 3.0, 7.0];
        assert_eq!(reordered(&tags, 2.0), [0, 1, 2, 3, 4]);
        // 2 s arrives after 7 and 8 s: older than what was released (3 s),
        // so it is handed back at once, for stage 1 to reject.
        let tags = [1.0, 3.0, 7.0, 8.0, 2.0, 9.0];
        assert_eq!(reordered(&tags, 2.0), [0, 1, 4, 2, 3, 5]);
    }

    #[test]
    fn one_wild_tag_waits_alone_and_the_window_keeps_working() {
        // Before, the 1e6-s tag released everything at once: the window
        // stopped reordering, and in the stream every later line was late.
        let tags = [1.0, 2.0, 1e6, 4.0, 3.0, 5.0, 6.0];
        assert_eq!(reordered(&tags, 2.0), [0, 1, 4, 3, 5, 6, 2]);
        // A real jump is confirmed by the next tag.
        let tags = [1.0, 2.0, 100.0, 101.0, 99.5, 102.0];
        assert_eq!(reordered(&tags, 2.0), [0, 1, 4, 2, 3, 5]);
    }

    #[test]
    fn a_flood_within_one_tag_second_is_bounded() {
        let t0 = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let mut r = Reorder::new(2.0);
        let mut out = Vec::new();
        let n = 3 * MAX_REORDER_ITEMS;
        for i in 0..n {
            let tag = t0 + Duration::from_seconds(i as f64 * 1e-6);
            assert!(r.push(tag, i, &mut out).is_none());
            assert!(r.pending.len() <= MAX_REORDER_ITEMS);
        }
        r.finish(&mut out);
        assert_eq!(out, (0..n).collect::<Vec<_>>());
    }

    #[test]
    fn the_window_refuses_tags_outside_the_flight() {
        let t = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let window = FlightWindow {
            start: t,
            end: t + Duration::from_seconds(600.0),
        };
        assert!(check_window(t + Duration::from_seconds(600.0), &window).is_ok());
        let late = check_window(t + Duration::from_seconds(600.001), &window);
        assert_eq!(late.unwrap_err().code, "outside_window");
        let early = check_window(t - Duration::from_seconds(1e-3), &window);
        assert_eq!(early.unwrap_err().code, "outside_window");
    }

    #[test]
    fn order_rejects_duplicates_and_reversals() {
        let t = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let later = t + hifitime::Duration::from_seconds(1.0);
        assert!(check_order(later, Some(t)).is_ok());
        assert_eq!(check_order(t, Some(t)).unwrap_err().code, "duplicate_time");
        assert_eq!(
            check_order(t, Some(later)).unwrap_err().code,
            "time_not_increasing"
        );
    }
}

//! Stage-1 editing (paper section 6): checks that do not depend on the
//! estimate. Radar values are checked by `ascent_radar::edit`; GNSS values
//! here; time-tag order per channel and against the filter for every kind.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::input::{Measurement, Payload};
use ascent_core::earth::WGS84;
use ascent_radar::edit::{check_measurement, Disposition, FlightWindow};
use ascent_radar::station::Station;
use hifitime::{Duration, Epoch};
use std::collections::VecDeque;

/// Shortest pseudorange accepted, m: a GNSS satellite (≥ 19,100 km up)
/// seen from low Earth orbit, less a generous clock bias.
const PR_MIN_M: f64 = 1.5e7;
/// Longest pseudorange accepted, m: to a satellite beyond the limb from
/// 1000 km up (≈ 30,000 km), plus a 10 ms receiver clock bias.
const PR_MAX_M: f64 = 3.0e7 + 3.0e6;
/// Largest pseudorange-rate magnitude accepted, m/s: LEO speed plus
/// GNSS satellite speed plus a drift of a few hundred m/s.
const PRR_MAX_MPS: f64 = 15_000.0;
/// Receiver solutions must lie between 10 km below the ellipsoid's
/// semi-minor axis and 3000 km above its semi-major axis, m.
const PVT_RADIUS_RANGE_M: (f64, f64) = (
    WGS84.a_m * (1.0 - WGS84.flattening) - 1e4,
    WGS84.a_m + 3.0e6,
);
/// Largest receiver-solution speed accepted, m/s (escape speed at LEO).
const PVT_SPEED_MAX_MPS: f64 = 11_500.0;

/// A stage-1 rejection: a stable code and a detail in words.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage1Reject {
    /// Snake-case reason code.
    pub code: &'static str,
    /// The offending value, in words.
    pub detail: String,
}

fn reject(code: &'static str, detail: String) -> Stage1Reject {
    Stage1Reject { code, detail }
}

/// Checks a measurement's values and its time against the flight window.
pub fn check_values(
    m: &Measurement,
    stations: &[Station],
    window: &FlightWindow,
) -> Result<(), Stage1Reject> {
    if m.epoch < window.start || m.epoch > window.end {
        return Err(reject("outside_window", format!("{}", m.epoch)));
    }
    match &m.payload {
        Payload::Radar(r) => {
            if r.epoch != m.epoch {
                return Err(reject(
                    "epoch_mismatch",
                    format!(
                        "radar epoch {} against the measurement's {}",
                        r.epoch, m.epoch
                    ),
                ));
            }
            let station = stations
                .iter()
                .find(|s| s.name == r.station)
                .ok_or_else(|| reject("unknown_station", format!("station {:?}", r.station)))?;
            match check_measurement(r, station, window) {
                Disposition::Accepted { .. } => Ok(()),
                Disposition::Rejected { reason, detail } => Err(reject(reason.code(), detail)),
            }
        }
        Payload::Pseudorange { pr_m, .. } => in_range("pr_m", *pr_m, PR_MIN_M, PR_MAX_M),
        Payload::PseudorangeRate { prr_mps, .. } => {
            in_range("prr_mps", *prr_mps, -PRR_MAX_MPS, PRR_MAX_MPS)
        }
        Payload::Pvt {
            r_ecef_m,
            v_ecef_mps,
            sigma_pos_m,
            sigma_vel_mps,
            covariance,
        } => {
            let all_finite = r_ecef_m
                .iter()
                .chain(v_ecef_mps.iter())
                .all(|v| v.is_finite());
            let sigmas_ok = [sigma_pos_m, sigma_vel_mps]
                .iter()
                .all(|s| s.is_none_or(|s| s.is_finite() && s > 0.0));
            if !all_finite || !sigmas_ok {
                return Err(reject(
                    "not_finite",
                    "a position, velocity or σ is not a finite positive number".into(),
                ));
            }
            if covariance.as_ref().is_some_and(|c| !c.is_valid()) {
                return Err(reject(
                    "bad_covariance",
                    "the fix covariance is not finite, symmetric and positive definite".into(),
                ));
            }
            in_range(
                "radius_m",
                r_ecef_m.norm(),
                PVT_RADIUS_RANGE_M.0,
                PVT_RADIUS_RANGE_M.1,
            )?;
            in_range("speed_mps", v_ecef_mps.norm(), 0.0, PVT_SPEED_MAX_MPS)
        }
    }
}

fn in_range(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), Stage1Reject> {
    if !v.is_finite() {
        return Err(reject("not_finite", format!("{name} = {v}")));
    }
    if !(lo..=hi).contains(&v) {
        return Err(reject(
            "out_of_range",
            format!("{name} = {v} outside [{lo}, {hi}]"),
        ));
    }
    Ok(())
}

/// Time-tag order of one channel: strictly increasing.
pub fn check_order(epoch: Epoch, last: Option<Epoch>) -> Result<(), Stage1Reject> {
    match last {
        Some(prev) if epoch == prev => Err(reject("duplicate_time", format!("{epoch}"))),
        Some(prev) if epoch < prev => {
            Err(reject("time_not_increasing", format!("{epoch} < {prev}")))
        }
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
    fn pvt_limits_admit_a_launch_and_refuse_nonsense() {
        assert!(in_range(
            "r",
            WGS84.a_m + 200e3,
            PVT_RADIUS_RANGE_M.0,
            PVT_RADIUS_RANGE_M.1
        )
        .is_ok());
        assert!(in_range("r", 1.0, PVT_RADIUS_RANGE_M.0, PVT_RADIUS_RANGE_M.1).is_err());
        assert_eq!(
            in_range("r", f64::NAN, 0.0, 1.0).unwrap_err().code,
            "not_finite"
        );
    }

    #[test]
    fn a_fix_covariance_that_is_not_positive_definite_is_refused() {
        use crate::input::FixCovariance;
        use nalgebra::{Matrix3, Vector3};
        let t = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let window = FlightWindow {
            start: t,
            end: t + Duration::from_seconds(600.0),
        };
        let fix = |pos_m2: Matrix3<f64>| Measurement {
            epoch: t + Duration::from_seconds(10.0),
            payload: Payload::Pvt {
                r_ecef_m: Vector3::new(WGS84.a_m + 10e3, 0.0, 0.0),
                v_ecef_mps: Vector3::new(0.0, 500.0, 0.0),
                sigma_pos_m: None,
                sigma_vel_mps: None,
                covariance: Some(Box::new(FixCovariance {
                    pos_m2,
                    vel_m2ps2: Matrix3::identity() * 1e-3,
                })),
            },
            origin: "test".into(),
            fault: None,
        };
        assert!(check_values(&fix(Matrix3::identity()), &[], &window).is_ok());
        // Correlation 2 between x and y; an asymmetric one; a NaN.
        let mut bad = [Matrix3::identity(); 3];
        bad[0][(0, 1)] = 2.0;
        bad[0][(1, 0)] = 2.0;
        bad[1][(0, 1)] = 0.5;
        bad[2][(2, 2)] = f64::NAN;
        for m in bad {
            let e = check_values(&fix(m), &[], &window).unwrap_err();
            assert_eq!(e.code, "bad_covariance", "{m}");
        }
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

//! A satellite source tabulated over a time window, for the many
//! evaluations of a simulation or a tracking run over one flight.
//!
//! Each satellite's state is sampled at a fixed step and interpolated by
//! cubic Hermite on position and velocity, and on clock offset and rate.
//! The interpolation error of a cubic Hermite is h⁴/384 · max|r⁗|; for a
//! GNSS orbit |r⁗| ≈ n⁴ r ≈ 1.2e-8 m/s⁴ (n = 1.46e-4 rad/s, r = 26,560 km), so
//! at the default 10-s step the position error is below 1 µm. Measured
//! against the wrapped sources on 2020-06-25 (tests below): 0.62 µm,
//! 0.19 µm/s and 5e-15 s (1.5 µm) at worst, over every GPS and GLONASS
//! satellite of the broadcast and the precise orbits.
//!
//! The table interpolates only inside one smooth piece of the wrapped
//! source ([`SatelliteSource::segment`]): an interval whose end nodes belong
//! to different broadcast records, or to different SP3 sample intervals,
//! and any instant outside the window, is answered by the wrapped source
//! itself. So the table gives what the source gives, to the interpolation
//! error, everywhere.

use crate::ephemeris::SatelliteSource;
use crate::error::EphemerisError;
use crate::sat::SatId;
use crate::state::SatState;
use ascent_core::time::seconds_between;
use hifitime::{Duration, Epoch};
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Default table step, s (see the module notes for its error).
pub const DEFAULT_STEP_S: f64 = 10.0;

/// Margin of a flight's table around the flight, s: covers the light time
/// (< 0.1 s) and receiver clock offsets (µs) many times over.
pub const FLIGHT_MARGIN_S: f64 = 10.0;

/// One sample of a satellite.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    state: SatState,
    segment: u64,
}

/// A wrapped source sampled at a fixed step over a window.
pub struct SatelliteTable<S: SatelliteSource + ?Sized> {
    source: Arc<S>,
    start: Epoch,
    step_s: f64,
    samples: BTreeMap<SatId, Vec<Option<Sample>>>,
}

impl<S: SatelliteSource + ?Sized> SatelliteTable<S> {
    /// Samples `sats` of `source` every `step_s` over `[start, end]` (the
    /// window widened to a whole number of steps).
    pub fn new(
        source: Arc<S>,
        sats: impl IntoIterator<Item = SatId>,
        start: Epoch,
        end: Epoch,
        step_s: f64,
    ) -> Self {
        let step_s = if step_s.is_finite() && step_s > 0.0 {
            step_s
        } else {
            DEFAULT_STEP_S
        };
        let span_s = (end - start).to_seconds().max(0.0);
        let nodes = (span_s / step_s).ceil() as usize + 1;
        let at = |i: usize| start + Duration::from_seconds(i as f64 * step_s);
        let samples = sats
            .into_iter()
            .map(|sat| {
                let row = (0..nodes)
                    .map(|i| {
                        let t = at(i);
                        let state = source.sat_state(sat, t).ok()?;
                        Some(Sample {
                            state,
                            segment: source.segment(sat, t),
                        })
                    })
                    .collect();
                (sat, row)
            })
            .collect();
        Self {
            source,
            start: ascent_core::time::to_gpst(start),
            step_s,
            samples,
        }
    }

    /// `sats` of `source` at the default step over a flight from `start`
    /// to `end`, widened by [`FLIGHT_MARGIN_S`] on each side: what a
    /// simulation or a tracking run of one flight asks of the source,
    /// several times per satellite and second in tight mode (light time).
    pub fn over_flight(
        source: Arc<S>,
        sats: impl IntoIterator<Item = SatId>,
        start: Epoch,
        end: Epoch,
    ) -> Self {
        let margin = Duration::from_seconds(FLIGHT_MARGIN_S);
        Self::new(source, sats, start - margin, end + margin, DEFAULT_STEP_S)
    }

    /// The wrapped source.
    pub fn source(&self) -> &Arc<S> {
        &self.source
    }

    /// The two samples around `t` and the fraction of the interval, when
    /// both exist and lie in one segment.
    fn bracket(&self, sat: SatId, t: Epoch) -> Option<(&SatState, &SatState, f64)> {
        let x = seconds_between(self.start, t) / self.step_s;
        // Also refuses NaN.
        if x.is_nan() || x < 0.0 {
            return None;
        }
        let row = self.samples.get(&sat)?;
        let i = x.floor() as usize;
        let (a, b) = match (row.get(i)?, row.get(i + 1)) {
            // The last node itself.
            (Some(a), None) if x == i as f64 => (a, a),
            (Some(a), Some(Some(b))) => (a, b),
            _ => return None,
        };
        (a.segment == b.segment).then_some((&a.state, &b.state, x - i as f64))
    }
}

/// Cubic Hermite value and derivative (per second) on an interval of `h_s`
/// at fraction `s`, from end values `p` and derivatives `d`.
fn hermite<T>(p0: T, d0: T, p1: T, d1: T, h_s: f64, s: f64) -> (T, T)
where
    T: Copy + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
{
    let (s2, s3) = (s * s, s * s * s);
    let value = p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + d0 * ((s3 - 2.0 * s2 + s) * h_s)
        + p1 * (3.0 * s2 - 2.0 * s3)
        + d1 * ((s3 - s2) * h_s);
    let rate = p0 * ((6.0 * s2 - 6.0 * s) / h_s)
        + d0 * (3.0 * s2 - 4.0 * s + 1.0)
        + p1 * ((6.0 * s - 6.0 * s2) / h_s)
        + d1 * (3.0 * s2 - 2.0 * s);
    (value, rate)
}

impl<S: SatelliteSource + ?Sized> SatelliteSource for SatelliteTable<S> {
    fn sat_state(&self, sat: SatId, t: Epoch) -> Result<SatState, EphemerisError> {
        let Some((a, b, s)) = self.bracket(sat, t) else {
            return self.source.sat_state(sat, t);
        };
        let h = self.step_s;
        let (pos_m, vel_mps): (Vector3<f64>, Vector3<f64>) =
            hermite(a.pos_m, a.vel_mps, b.pos_m, b.vel_mps, h, s);
        let (clock_s, clock_rate) = hermite(a.clock_s, a.clock_rate, b.clock_s, b.clock_rate, h, s);
        Ok(SatState {
            pos_m,
            vel_mps,
            clock_s,
            clock_rate,
            group_delay_s: a.group_delay_s,
        })
    }

    fn has_state(&self, sat: SatId, t: Epoch) -> bool {
        // A bracket always interpolates; without one the source answers.
        self.bracket(sat, t).is_some() || self.source.has_state(sat, t)
    }

    fn glonass_channel(&self, sat: SatId) -> Option<i8> {
        self.source.glonass_channel(sat)
    }

    fn segment(&self, sat: SatId, t: Epoch) -> u64 {
        self.source.segment(sat, t)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::nav::read_nav;
    use crate::sp3::read_sp3;
    use crate::{Broadcast, Sp3Source};
    use std::path::PathBuf;

    fn data(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../testdata/gnss")
            .join(name)
    }

    fn t(s: &str) -> Epoch {
        ascent_core::time::parse_epoch(s).unwrap()
    }

    /// Worst position (m), velocity (m/s) and clock (s) difference between
    /// the table and its source at instants off the nodes.
    fn worst<S: SatelliteSource + ?Sized>(table: &SatelliteTable<S>, sats: &[SatId]) -> [f64; 3] {
        let mut w = [0.0_f64; 3];
        for &sat in sats {
            for k in 0..700 {
                let at = table.start + Duration::from_seconds(0.77 * k as f64 + 0.013);
                assert_eq!(table.has_state(sat, at), table.sat_state(sat, at).is_ok());
                let (Ok(p), Ok(q)) = (table.sat_state(sat, at), table.source.sat_state(sat, at))
                else {
                    assert!(
                        table.sat_state(sat, at).is_err()
                            && table.source.sat_state(sat, at).is_err()
                    );
                    continue;
                };
                w[0] = w[0].max((p.pos_m - q.pos_m).norm());
                w[1] = w[1].max((p.vel_mps - q.vel_mps).norm());
                w[2] = w[2].max((p.clock_s - q.clock_s).abs());
                assert_eq!(p.group_delay_s, q.group_delay_s);
            }
        }
        w
    }

    /// Tabulates every satellite of `src` over 06:10–06:19, which crosses
    /// GLONASS record changes (every 30 min at hh:15/hh:45; GPS ones at
    /// 06:00/08:00 lie outside), and checks it against `src` off the nodes.
    fn assert_tabulates_to_a_micrometre<S: SatelliteSource>(src: Arc<S>, sats: Vec<SatId>) {
        let table = SatelliteTable::new(
            src,
            sats.clone(),
            t("2020-06-25T06:10:00 GPST"),
            t("2020-06-25T06:19:00 GPST"),
            DEFAULT_STEP_S,
        );
        let [dp, dv, dc] = worst(&table, &sats);
        assert!(
            dp < 1e-6 && dv < 3e-7 && dc < 1e-14,
            "{dp} m, {dv} m/s, {dc} s"
        );
    }

    #[test]
    fn table_of_broadcast_orbits_agrees_with_them_to_a_micrometre() {
        let nav = read_nav(&data("ESBC00DNK_R_20201770000_01D_MN.rnx.gz")).unwrap();
        let b = Broadcast::new(&nav);
        let sats = b.sats().collect();
        assert_tabulates_to_a_micrometre(Arc::new(b), sats);
    }

    #[test]
    fn table_of_precise_orbits_agrees_with_them_to_a_micrometre() {
        let sp3 = read_sp3(&data("GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz")).unwrap();
        let src = Sp3Source::new(&sp3);
        let sats = src.sats().collect();
        assert_tabulates_to_a_micrometre(Arc::new(src), sats);
    }

    #[test]
    fn table_answers_from_its_source_outside_the_window() {
        let nav = read_nav(&data("ESBC00DNK_R_20201770000_01D_MN.rnx.gz")).unwrap();
        let b = Arc::new(Broadcast::new(&nav));
        let g05 = SatId::gps(5);
        let table = SatelliteTable::new(
            b.clone(),
            [g05],
            t("2020-06-25T06:10:00 GPST"),
            t("2020-06-25T06:11:00 GPST"),
            DEFAULT_STEP_S,
        );
        for at in ["2020-06-25T06:09:59.5 GPST", "2020-06-25T06:30:00 GPST"] {
            assert_eq!(table.sat_state(g05, t(at)), b.sat_state(g05, t(at)));
            assert_eq!(table.has_state(g05, t(at)), b.sat_state(g05, t(at)).is_ok());
        }
        // Years away: the source has no record, and the table says so.
        let far = t("2030-01-01T00:00:00 GPST");
        assert!(table.sat_state(g05, far).is_err() && !table.has_state(g05, far));
        // A satellite not tabulated, and one the file lacks.
        let r01 = SatId::glonass(1);
        let at = t("2020-06-25T06:10:30 GPST");
        assert_eq!(table.sat_state(r01, at), b.sat_state(r01, at));
        assert!(table.sat_state(SatId::gps(99), at).is_err());
        assert_eq!(table.has_state(r01, at), b.sat_state(r01, at).is_ok());
        assert!(!table.has_state(SatId::gps(99), at));
    }

    #[test]
    fn hermite_reproduces_a_cubic_and_its_rate() {
        let f = |x: f64| 2.0 - x + 0.5 * x * x - 0.25 * x * x * x;
        let df = |x: f64| -1.0 + x - 0.75 * x * x;
        let (x0, h) = (3.0, 2.0);
        for s in [0.0, 0.3, 0.5, 1.0] {
            let (v, d) = hermite(f(x0), df(x0), f(x0 + h), df(x0 + h), h, s);
            assert!((v - f(x0 + s * h)).abs() < 1e-12);
            assert!((d - df(x0 + s * h)).abs() < 1e-12);
        }
    }
}

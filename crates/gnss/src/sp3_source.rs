//! Satellite states from a precise orbit (SP3): the [`SatelliteSource`] a
//! simulator takes as the truth.
//!
//! - Position: Lagrange interpolation over [`DEFAULT_ORDER`] + 1 consecutive
//!   samples centred on the instant (order 10 over the 15-min samples, the
//!   IGS practice; Schenewerk 2003, "A brief review of basic GPS orbit
//!   interpolation strategies", GPS Solutions 6:265), the window shifted
//!   inwards near the ends of the file; never extrapolated.
//! - Velocity: the derivative of the same interpolant.
//! - Clock: linear between the two samples around the instant; clock rate
//!   its slope. SP3 clocks leave out the periodic relativistic term (IERS
//!   Conventions 2010, eq. 10.9); it is added here as −2 r·v/c² (and its
//!   rate) so that [`SatState::clock_s`] means what the broadcast one means
//!   ("with the relativistic term, without TGD").
//! - Group delay: 0 unless taken from a broadcast file
//!   ([`Sp3Source::with_broadcast_extras`], GPS TGD), and GLONASS frequency
//!   channels likewise.
//!
//! A satellite not in the file, an instant outside the file, a missing
//! position (0.000000 km) or clock (999999) among the samples needed is an
//! [`EphemerisError::NoEphemeris`].

use crate::ephemeris::{Broadcast, Record, SatelliteSource};
use crate::error::EphemerisError;
use crate::sat::SatId;
use crate::sp3::Sp3;
use crate::state::SatState;
use ascent_core::earth::SPEED_OF_LIGHT_MPS as C;
use hifitime::Epoch;
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// Default Lagrange interpolation order (11 samples; IGS practice, see the
/// module notes).
pub const DEFAULT_ORDER: usize = 10;

/// One satellite's samples, one slot per file epoch.
#[derive(Debug, Clone, PartialEq, Default)]
struct Track {
    pos_m: Vec<Option<Vector3<f64>>>,
    clock_s: Vec<Option<f64>>,
}

/// Interpolated precise orbits and clocks of an SP3 file.
#[derive(Debug, Clone, PartialEq)]
pub struct Sp3Source {
    /// File epochs, seconds from `t0`.
    t_s: Vec<f64>,
    t0: Epoch,
    order: usize,
    tracks: BTreeMap<SatId, Track>,
    channels: BTreeMap<SatId, i8>,
    group_delays_s: BTreeMap<SatId, f64>,
}

impl Sp3Source {
    /// Indexes an SP3 file for interpolation of order [`DEFAULT_ORDER`].
    pub fn new(sp3: &Sp3) -> Self {
        let t0 = sp3
            .epochs
            .first()
            .map_or(Epoch::from_gpst_seconds(0.0), |e| e.epoch);
        let n = sp3.epochs.len();
        let mut tracks: BTreeMap<SatId, Track> = BTreeMap::new();
        for (i, ep) in sp3.epochs.iter().enumerate() {
            for p in &ep.positions {
                let tr = tracks.entry(p.sat).or_insert_with(|| Track {
                    pos_m: vec![None; n],
                    clock_s: vec![None; n],
                });
                tr.pos_m[i] = Some(p.pos_m);
                tr.clock_s[i] = p.clock_s;
            }
        }
        Self {
            t_s: sp3
                .epochs
                .iter()
                .map(|e| (e.epoch - t0).to_seconds())
                .collect(),
            t0,
            order: DEFAULT_ORDER,
            tracks,
            channels: BTreeMap::new(),
            group_delays_s: BTreeMap::new(),
        }
    }

    /// The same source with another interpolation order (at least 1).
    pub fn with_order(mut self, order: usize) -> Self {
        self.order = order.max(1);
        self
    }

    /// Takes the GLONASS frequency channels and the group delays from a
    /// broadcast file, which SP3 lacks: GPS TGD and Galileo BGD(E1, E5a) of
    /// each satellite's first record (IGS clocks refer to the L1/L2 and
    /// E1/E5a ionosphere-free combinations; an L1 or E1 user subtracts
    /// these).
    pub fn with_broadcast_extras(mut self, broadcast: &Broadcast) -> Self {
        for sat in broadcast.sats() {
            if let Some(k) = broadcast.glonass_channel(sat) {
                self.channels.insert(sat, k);
            }
            let delay_s = match broadcast.records(sat).first() {
                Some(Record::Gps(e)) => Some(e.tgd_s),
                Some(Record::Galileo(e)) => Some(e.bgd_e5a_e1_s),
                _ => None,
            };
            if let Some(d) = delay_s {
                self.group_delays_s.insert(sat, d);
            }
        }
        self
    }

    /// Satellites with at least one position.
    pub fn sats(&self) -> impl Iterator<Item = SatId> + '_ {
        self.tracks.keys().copied()
    }

    /// Interpolated position and velocity (m, m/s) at `dt_s` from the first
    /// file epoch, or `None` outside the data or over a missing sample.
    fn pos_vel(&self, tr: &Track, dt_s: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let n = self.order + 1;
        if self.t_s.len() < n || !(dt_s >= self.t_s[0] && dt_s <= self.t_s[self.t_s.len() - 1]) {
            return None;
        }
        let after = self.t_s.partition_point(|&t| t <= dt_s);
        let start = after.saturating_sub(n.div_ceil(2)).min(self.t_s.len() - n);
        let window = start..start + n;
        // Normalised abscissae keep the products well scaled.
        let step_s = (self.t_s[start + n - 1] - self.t_s[start]) / (n - 1) as f64;
        let xs: Vec<f64> = self.t_s[window.clone()]
            .iter()
            .map(|t| (t - dt_s) / step_s)
            .collect();
        let (w, dw) = lagrange_weights(&xs);
        let mut pos = Vector3::zeros();
        let mut vel = Vector3::zeros();
        for (j, i) in window.enumerate() {
            let p = tr.pos_m[i]?;
            pos += p * w[j];
            vel += p * (dw[j] / step_s);
        }
        Some((pos, vel))
    }

    /// Linearly interpolated clock and its rate at `dt_s`.
    fn clock(&self, tr: &Track, dt_s: f64) -> Option<(f64, f64)> {
        let last = self.t_s.len().checked_sub(1)?;
        let i = self
            .t_s
            .partition_point(|&t| t <= dt_s)
            .clamp(1, last.max(1));
        let (t0, t1) = (*self.t_s.get(i - 1)?, *self.t_s.get(i)?);
        let (c0, c1) = ((*tr.clock_s.get(i - 1)?)?, (*tr.clock_s.get(i)?)?);
        let rate = (c1 - c0) / (t1 - t0);
        Some((c0 + rate * (dt_s - t0), rate))
    }
}

/// Lagrange basis values lⱼ(0) and derivatives lⱼ'(0) for nodes `xs`
/// (abscissae relative to the evaluation point); exact at a node.
fn lagrange_weights(xs: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = xs.len();
    let mut w = vec![0.0; n];
    let mut dw = vec![0.0; n];
    for j in 0..n {
        let denom: f64 = (0..n).filter(|&k| k != j).map(|k| xs[j] - xs[k]).product();
        // lⱼ(x) = Πₖ (x − xₖ)/(xⱼ − xₖ), evaluated at x = 0: (−xₖ).
        w[j] = (0..n).filter(|&k| k != j).map(|k| -xs[k]).product::<f64>() / denom;
        dw[j] = (0..n)
            .filter(|&m| m != j)
            .map(|m| {
                (0..n)
                    .filter(|&k| k != j && k != m)
                    .map(|k| -xs[k])
                    .product::<f64>()
            })
            .sum::<f64>()
            / denom;
    }
    (w, dw)
}

/// The periodic relativistic clock term −2 r·v/c², s.
fn relativity_s(pos_m: &Vector3<f64>, vel_mps: &Vector3<f64>) -> f64 {
    -2.0 * pos_m.dot(vel_mps) / (C * C)
}

/// Half-width of the central difference that gives the rate of the
/// relativistic term, s (its analytic rate −2(v² + r·a)/c² is a near
/// cancellation that a two-body acceleration gets wrong by 0.5 %).
const REL_RATE_STEP_S: f64 = 1.0;

impl Sp3Source {
    /// Rate of the relativistic term at `dt_s`, by a central difference of
    /// the interpolant (one-sided at the ends of the file).
    fn relativity_rate(&self, tr: &Track, dt_s: f64) -> Option<f64> {
        let (first, last) = (*self.t_s.first()?, *self.t_s.last()?);
        let a = (dt_s - REL_RATE_STEP_S).max(first);
        let b = (dt_s + REL_RATE_STEP_S).min(last);
        let (pa, va) = self.pos_vel(tr, a)?;
        let (pb, vb) = self.pos_vel(tr, b)?;
        Some((relativity_s(&pb, &vb) - relativity_s(&pa, &va)) / (b - a))
    }
}

impl SatelliteSource for Sp3Source {
    fn sat_state(&self, sat: SatId, t: Epoch) -> Result<SatState, EphemerisError> {
        let none = || EphemerisError::NoEphemeris { sat, epoch: t };
        let tr = self.tracks.get(&sat).ok_or_else(none)?;
        let dt_s = (t - self.t0).to_seconds();
        let (pos_m, vel_mps) = self.pos_vel(tr, dt_s).ok_or_else(none)?;
        let (clk, rate) = self.clock(tr, dt_s).ok_or_else(none)?;
        let rel = relativity_s(&pos_m, &vel_mps);
        let rel_rate = self.relativity_rate(tr, dt_s).ok_or_else(none)?;
        Ok(SatState {
            pos_m,
            vel_mps,
            clock_s: clk + rel,
            clock_rate: rate + rel_rate,
            group_delay_s: self.group_delays_s.get(&sat).copied().unwrap_or(0.0),
        })
    }

    fn glonass_channel(&self, sat: SatId) -> Option<i8> {
        self.channels.get(&sat).copied()
    }

    /// The interpolating polynomials change only at the samples: the
    /// segment is the sample interval holding `t`.
    fn segment(&self, _sat: SatId, t: Epoch) -> u64 {
        let dt_s = (t - self.t0).to_seconds();
        self.t_s.partition_point(|&x| x <= dt_s) as u64
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::nav::read_nav;
    use crate::sat::System;
    use crate::sp3::read_sp3;
    use hifitime::Duration;
    use std::path::PathBuf;
    use std::sync::OnceLock;

    fn data(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../testdata/gnss")
            .join(name)
    }

    fn files() -> &'static (Sp3, Broadcast) {
        static F: OnceLock<(Sp3, Broadcast)> = OnceLock::new();
        F.get_or_init(|| {
            let sp3 = read_sp3(&data("GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz")).unwrap();
            let nav = read_nav(&data("ESBC00DNK_R_20201770000_01D_MN.rnx.gz")).unwrap();
            (sp3, Broadcast::new(&nav))
        })
    }

    #[test]
    fn sp3_source_returns_the_samples_at_sample_epochs() {
        let (sp3, _) = files();
        let src = Sp3Source::new(sp3);
        let mut n = 0;
        for ep in sp3.epochs.iter().step_by(7) {
            for p in &ep.positions {
                let s = src.sat_state(p.sat, ep.epoch).unwrap();
                assert!((s.pos_m - p.pos_m).norm() < 1e-6, "{} {}", p.sat, ep.epoch);
                let clk = p.clock_s.unwrap();
                let rel = -2.0 * p.pos_m.dot(&s.vel_mps) / (C * C);
                assert!((s.clock_s - rel - clk).abs() < 1e-15);
                n += 1;
            }
        }
        assert!(n > 500);
    }

    /// Mid-points between samples (where interpolation matters most)
    /// against the broadcast orbits, with the bounds of tests/precise.rs.
    #[test]
    fn sp3_source_mid_points_agree_with_the_broadcast_orbits() {
        let (sp3, b) = files();
        let src = Sp3Source::new(sp3);
        let (mut sq, mut n, mut max_m) = ([0.0; 2], [0usize; 2], 0.0f64);
        for ep in &sp3.epochs[..sp3.epochs.len() - 1] {
            let t = ep.epoch + Duration::from_seconds(450.0);
            for sat in src.sats() {
                let k = match sat.system {
                    System::Gps => 0,
                    System::Glonass => 1,
                    _ => continue,
                };
                let (Ok(p), Ok(q)) = (src.sat_state(sat, t), b.sat_state(sat, t)) else {
                    continue;
                };
                let e = (p.pos_m - q.pos_m).norm();
                sq[k] += e * e;
                n[k] += 1;
                max_m = max_m.max(e);
                assert!((p.vel_mps - q.vel_mps).norm() < 0.01, "{sat} {t}");
            }
        }
        assert!(n[0] >= 2000 && n[1] >= 800, "{n:?}");
        let rms = |k: usize| (sq[k] / n[k] as f64).sqrt();
        eprintln!(
            "SP3 vs broadcast at mid-points: n {n:?}, RMS {:.2} / {:.2} m, max {max_m:.2} m",
            rms(0),
            rms(1)
        );
        assert!(rms(0) <= 2.5 && rms(1) <= 5.0, "{} {}", rms(0), rms(1));
        assert!(max_m <= 10.0, "{max_m}");
    }

    #[test]
    fn sp3_source_velocity_is_the_rate_of_the_positions() {
        let (sp3, _) = files();
        let src = Sp3Source::new(sp3);
        let t = sp3.epochs[40].epoch + Duration::from_seconds(321.0);
        let h = Duration::from_seconds(0.5);
        for sat in src.sats() {
            let (Ok(a), Ok(m), Ok(z)) = (
                src.sat_state(sat, t - h),
                src.sat_state(sat, t),
                src.sat_state(sat, t + h),
            ) else {
                continue;
            };
            let fd = (z.pos_m - a.pos_m) / 1.0;
            assert!(
                (m.vel_mps - fd).norm() < 1e-4,
                "{sat}: {}",
                (m.vel_mps - fd).norm()
            );
            let clock_fd = z.clock_s - a.clock_s;
            assert!(
                (m.clock_rate - clock_fd).abs() < 1e-14,
                "{sat} {} {}",
                m.clock_rate,
                clock_fd
            );
        }
    }

    #[test]
    fn sp3_source_refuses_what_the_file_does_not_hold() {
        let (sp3, b) = files();
        let mut broken = sp3.clone();
        let g05 = SatId::gps(5);
        let slot = broken.epochs[50]
            .positions
            .iter_mut()
            .find(|p| p.sat == g05)
            .unwrap();
        slot.clock_s = None;
        broken.epochs[60].positions.retain(|p| p.sat != g05);
        let src = Sp3Source::new(&broken).with_broadcast_extras(b);
        let first = sp3.epochs[0].epoch;
        let last = sp3.epochs[sp3.epochs.len() - 1].epoch;
        let at = |i: usize, dt: f64| sp3.epochs[i].epoch + Duration::from_seconds(dt);
        assert!(src
            .sat_state(g05, first - Duration::from_seconds(1.0))
            .is_err());
        assert!(src
            .sat_state(g05, last + Duration::from_seconds(1.0))
            .is_err());
        assert!(src.sat_state(g05, last).is_ok() && src.sat_state(g05, first).is_ok());
        // Bad clock: both intervals touching sample 50; missing position:
        // every instant whose window holds sample 60.
        assert!(src.sat_state(g05, at(50, -1.0)).is_err());
        assert!(src.sat_state(g05, at(50, 1.0)).is_err());
        assert!(src.sat_state(g05, at(45, 0.0)).is_ok());
        assert!(src.sat_state(g05, at(58, 0.0)).is_err());
        assert!(src.sat_state(SatId::gps(4), at(10, 0.0)).is_err()); // not in the file
        assert!(src.sat_state(SatId::gps(6), at(60, 0.0)).is_ok());
        // Extras from the broadcast file.
        assert!(src.sat_state(g05, at(45, 0.0)).unwrap().group_delay_s != 0.0);
        let r01 = SatId::parse("R01").unwrap();
        assert_eq!(src.glonass_channel(r01), b.glonass_channel(r01));
    }
}

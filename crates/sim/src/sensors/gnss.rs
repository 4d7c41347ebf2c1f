//! The onboard GPS/GLONASS receiver: pseudoranges, pseudorange-rates and
//! the receiver's own solutions.
//!
//! The true measurements are `ascent_gnss::model::predict` with the TRUE
//! satellites (a precise orbit, e.g. [`ascent_gnss::Sp3Source`]), the true
//! vehicle state and the true receiver clock ([`super::clock`]), plus
//! Gaussian noise; the filter later predicts them with the broadcast
//! ephemeris, so the broadcast − precise orbit and clock differences
//! (≈ 1.4 m GPS, 3.4 m GLONASS RMS on 2020-06-25) show up as the real errors
//! they are. Only satellites with a valid broadcast ephemeris at the epoch
//! (a receiver tracks only what it has an ephemeris for), of the configured
//! systems, above the mask and not blocked ([`super::visibility`]) are
//! measured. For `lock_loss_s` after each event (staging) nothing is
//! measured at all.
//!
//! Ionosphere and troposphere: the truth applies the same Klobuchar (from
//! the broadcast file's header) and troposphere the filter applies, so they
//! cancel except through the state error; `iono_truth_factor` scales the
//! true ionosphere to make the filter's model wrong on purpose.
//!
//! Clock datums: precise (SP3) clocks are referred to their own realisation
//! of GPS time, broadcast GLONASS clocks to GLONASS time; the common part
//! goes into the receiver clock bias and the GLONASS part into the GLONASS −
//! GPS offset the receiver and the filter solve for.

use super::clock::{ClockConfig, ReceiverClock};
use super::radar::{DEFAULT_GROSS_MAX_SIGMA, DEFAULT_GROSS_MIN_SIGMA};
use super::visibility::{satellite_visible, DEFAULT_BLOCKAGE_HEIGHT_M};
use super::{check_positive, gaussian, sort_by_epoch, GrossErrors, SensorConfigError, SIM_ORIGIN};
use ascent_core::nominal::Nominal;
use ascent_gnss::model::{predict_observables_at, wavelength_m, Antenna, Corrections, Receiver};
use ascent_gnss::obs::{ObsEpoch, SatObs};
use ascent_gnss::spp::SppConfig;
use ascent_gnss::{Broadcast, SatId, SatelliteSource, System};
use ascent_track::{GnssMeasurement, Measurement, Payload};
use hifitime::{Duration, Epoch};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Highest rate a simulated receiver outputs, Hz (high-rate receivers:
/// 50–100 Hz; a flight at 1e6 Hz filled gigabytes).
pub const MAX_RECEIVER_RATE_HZ: f64 = 100.0;

/// Default pseudorange receiver noise 1σ, m (C/A code, a few dB above
/// threshold; Ascent choice).
pub const DEFAULT_PR_SIGMA_M: f64 = 1.0;
/// Default pseudorange-rate noise 1σ, m/s (Ascent choice).
pub const DEFAULT_PRR_SIGMA_MPS: f64 = 0.05;
/// Default GLONASS − GPS receiver offset, m (≈ 7 m solved on ESBC00DNK,
/// docs/gnss.md).
pub const DEFAULT_GLONASS_OFFSET_M: f64 = 7.0;
/// Default Galileo − GPS receiver offset, m: the GGTO of the 2020-06-25
/// navigation file (`GAGP` a0 = 2.357 ns). The same receiver on ESBC00DNK
/// solves 0.04 m (its inter-system bias cancels it; docs/gnss.md); the
/// simulator takes the broadcast value, which a filter cannot know.
pub const DEFAULT_GALILEO_OFFSET_M: f64 = 0.707;
/// Default elevation mask from the vehicle's local horizon, degrees (a
/// vehicle antenna sees below the horizon; Ascent choice).
pub const DEFAULT_GNSS_MASK_DEG: f64 = -5.0;
/// Default time without lock after each staging event, s (Ascent choice:
/// shock and plume at separation).
pub const DEFAULT_LOCK_LOSS_S: f64 = 20.0;
/// Default gross-error probability per pseudorange (multipath off the
/// structure, a false lock; Ascent choice).
pub const DEFAULT_GNSS_GROSS_PROBABILITY: f64 = 0.002;

/// How the receiver is simulated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GnssSimConfig {
    /// Systems tracked, by RINEX letter: `"GR"` (GPS + GLONASS), `"G"`,
    /// `"R"`, and with Galileo `"GE"`, `"GRE"`, … (tight mode then carries
    /// a Galileo − GPS offset).
    pub systems: String,
    /// Measurement rate, Hz.
    pub rate_hz: f64,
    /// Pseudorange noise 1σ, m.
    pub pseudorange_sigma_m: f64,
    /// Pseudorange-rate noise 1σ, m/s.
    pub pseudorange_rate_sigma_mps: f64,
    /// Receiver clock.
    pub clock: ClockConfig,
    /// GLONASS − GPS receiver time offset, m.
    pub glonass_offset_m: f64,
    /// Galileo − GPS receiver time offset, m.
    pub galileo_offset_m: f64,
    /// Elevation mask from the vehicle's local horizon, degrees.
    pub elevation_mask_deg: f64,
    /// Height of the layer above the ellipsoid a line of sight must clear, m.
    pub blockage_height_m: f64,
    /// Time without any measurement after each event, s.
    pub lock_loss_s: f64,
    /// Probability of a gross error per pseudorange.
    pub gross_probability: f64,
    /// Smallest gross error, in σ of the pseudorange.
    pub gross_min_sigma: f64,
    /// Largest gross error, in σ of the pseudorange.
    pub gross_max_sigma: f64,
    /// Apply Klobuchar (truth and receiver solution).
    pub ionosphere: bool,
    /// Apply the troposphere (truth and receiver solution).
    pub troposphere: bool,
    /// Factor on the true ionospheric delay (1: what the model predicts).
    pub iono_truth_factor: f64,
    /// Receiver solution rate, Hz (0: no receiver solutions).
    pub pvt_rate_hz: f64,
}

impl Default for GnssSimConfig {
    fn default() -> Self {
        Self {
            systems: "GR".to_string(),
            rate_hz: 1.0,
            pseudorange_sigma_m: DEFAULT_PR_SIGMA_M,
            pseudorange_rate_sigma_mps: DEFAULT_PRR_SIGMA_MPS,
            clock: ClockConfig::default(),
            glonass_offset_m: DEFAULT_GLONASS_OFFSET_M,
            galileo_offset_m: DEFAULT_GALILEO_OFFSET_M,
            elevation_mask_deg: DEFAULT_GNSS_MASK_DEG,
            blockage_height_m: DEFAULT_BLOCKAGE_HEIGHT_M,
            lock_loss_s: DEFAULT_LOCK_LOSS_S,
            gross_probability: DEFAULT_GNSS_GROSS_PROBABILITY,
            gross_min_sigma: DEFAULT_GROSS_MIN_SIGMA,
            gross_max_sigma: DEFAULT_GROSS_MAX_SIGMA,
            ionosphere: true,
            troposphere: true,
            iono_truth_factor: 1.0,
            pvt_rate_hz: 1.0,
        }
    }
}

impl GnssSimConfig {
    fn gross(&self) -> GrossErrors {
        GrossErrors {
            probability: self.gross_probability,
            min_sigma: self.gross_min_sigma,
            max_sigma: self.gross_max_sigma,
        }
    }

    /// The systems tracked (unknown letters ignored; see [`Self::validate`]).
    pub fn system_list(&self) -> Vec<System> {
        let mut out: Vec<System> = (self.systems.chars())
            .filter_map(|c| match c {
                'G' | 'R' | 'E' => System::from_letter(c),
                _ => None,
            })
            .collect();
        out.dedup();
        out
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), SensorConfigError> {
        let ok_letters =
            !self.systems.is_empty() && self.systems.chars().all(|c| "GRE".contains(c));
        if !ok_letters {
            return Err(SensorConfigError::new(
                "gnss.systems",
                format!(
                    "{:?}: use G (GPS), R (GLONASS) and/or E (Galileo)",
                    self.systems
                ),
            ));
        }
        check_positive("gnss.rate_hz", self.rate_hz)?;
        let highest = [
            ("gnss.rate_hz", self.rate_hz),
            ("gnss.pvt_rate_hz", self.pvt_rate_hz),
        ];
        for (field, rate_hz) in highest {
            if rate_hz > MAX_RECEIVER_RATE_HZ {
                return Err(SensorConfigError::new(
                    field,
                    format!(
                        "{rate_hz} Hz is above the {MAX_RECEIVER_RATE_HZ} Hz a receiver outputs"
                    ),
                ));
            }
        }
        check_positive("gnss.pseudorange_sigma_m", self.pseudorange_sigma_m)?;
        check_positive(
            "gnss.pseudorange_rate_sigma_mps",
            self.pseudorange_rate_sigma_mps,
        )?;
        self.clock.validate()?;
        self.gross().validate("gnss")?;
        let finite = [
            ("gnss.glonass_offset_m", self.glonass_offset_m),
            ("gnss.galileo_offset_m", self.galileo_offset_m),
            ("gnss.iono_truth_factor", self.iono_truth_factor),
        ];
        for (name, v) in finite {
            if !v.is_finite() {
                return Err(SensorConfigError::new(name, "must be finite"));
            }
        }
        if !(-90.0..=90.0).contains(&self.elevation_mask_deg) {
            return Err(SensorConfigError::new(
                "gnss.elevation_mask_deg",
                "not in [−90, 90]",
            ));
        }
        let non_negative = [
            ("gnss.blockage_height_m", self.blockage_height_m),
            ("gnss.lock_loss_s", self.lock_loss_s),
            ("gnss.pvt_rate_hz", self.pvt_rate_hz),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SensorConfigError::new(
                    name,
                    format!("{v} is not a number ≥ 0"),
                ));
            }
        }
        Ok(())
    }

    /// The propagation corrections of truth and receiver.
    fn corrections(&self, broadcast: &Broadcast) -> Corrections {
        Corrections {
            klobuchar: if self.ionosphere {
                broadcast.klobuchar()
            } else {
                None
            },
            troposphere: self.troposphere,
        }
    }

    /// The receiver's single-point settings: this mask and corrections,
    /// weights from its own tracking noise, which here is the same for
    /// every satellite. Its fix covariance is then that of the noise alone:
    /// like a real receiver's, it cannot contain the broadcast orbit and
    /// clock errors it does not know (the filter's GNSS bias carries them).
    pub(super) fn spp(&self, broadcast: &Broadcast) -> SppConfig {
        SppConfig {
            elevation_mask_rad: self.elevation_mask_deg.to_radians(),
            corrections: self.corrections(broadcast),
            sigma_pr_m: self.pseudorange_sigma_m,
            sigma_prr_mps: self.pseudorange_rate_sigma_mps,
            glonass_factor: 1.0,
            elevation_weighting: false,
            ..SppConfig::default()
        }
    }

    fn is_pvt_epoch(&self, t_s: f64) -> bool {
        let k = t_s * self.pvt_rate_hz;
        self.pvt_rate_hz > 0.0 && (k - k.round()).abs() < 1e-6
    }
}

/// The satellites a receiver simulation sees.
#[derive(Clone, Copy)]
pub struct Constellation<'a> {
    /// The true satellite states (a precise orbit, or a table of one).
    pub truth: &'a dyn SatelliteSource,
    /// The broadcast file: which satellites the receiver tracks, the
    /// Klobuchar coefficients and the GLONASS channels.
    pub broadcast: &'a Broadcast,
    /// The receiver's ephemeris: `broadcast` itself, or a
    /// [`ascent_gnss::SatelliteTable`] of it for speed.
    pub receiver: &'a dyn SatelliteSource,
}

impl<'a> Constellation<'a> {
    /// Truth from `truth`, the receiver's ephemeris straight from `broadcast`.
    pub fn new(truth: &'a dyn SatelliteSource, broadcast: &'a Broadcast) -> Self {
        Self {
            truth,
            broadcast,
            receiver: broadcast,
        }
    }
}

/// Simulates the receiver over the truth up to `until_s` from lift-off: at
/// `rate_hz` (tags k / rate from lift-off, GPST), every visible satellite's
/// pseudorange and pseudorange-rate, and at `pvt_rate_hz` the receiver's
/// solution from them with the receiver's ephemeris. The satellites are
/// measured from `sky.truth`; `sky.receiver` decides which satellites the
/// receiver tracks (those it has an ephemeris for). No measurement for
/// `lock_loss_s` after each of `events_s`. Time-ordered by tag. Never fails
/// (unusable settings are clamped or ignored; see
/// [`GnssSimConfig::validate`]).
///
/// The same as [`observe_gnss`] followed by [`Observed::with_fixes`].
pub fn simulate_gnss(
    truth: &Nominal,
    sky: &Constellation,
    cfg: &GnssSimConfig,
    events_s: &[f64],
    until_s: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<Measurement> {
    observe_gnss(truth, sky, cfg, events_s, until_s, rng).with_fixes(truth, sky, cfg)
}

/// The receiver's observations of a flight before its own solutions:
/// every pseudorange and pseudorange-rate [`simulate_gnss`] gives, and the
/// observation records its solutions will be computed from. The solutions
/// draw no random numbers, so they can be computed later (or on another
/// thread) with the same result.
pub struct Observed {
    /// Pseudoranges and rates in the order simulated (epoch by epoch).
    pub(super) measurements: Vec<Measurement>,
    /// The epochs with a receiver solution due, in time order.
    pub(super) fix_epochs: Vec<FixEpoch>,
}

/// One epoch's observations kept for the receiver's solution.
pub(super) struct FixEpoch {
    pub(super) obs: ObsEpoch,
    /// Satellites given a gross error at this epoch.
    pub(super) gross_sats: Vec<SatId>,
    /// Where in [`Observed::measurements`] the solution goes: after this
    /// epoch's observations.
    pub(super) at: usize,
}

/// The pseudoranges and rates of [`simulate_gnss`], and what its receiver
/// solutions need (see [`Observed`]).
pub fn observe_gnss(
    truth: &Nominal,
    sky: &Constellation,
    cfg: &GnssSimConfig,
    events_s: &[f64],
    until_s: f64,
    rng: &mut ChaCha8Rng,
) -> Observed {
    let (start_s, end_s) = truth.span_s();
    let end_s = end_s.min(until_s);
    let systems = cfg.system_list();
    let sats: Vec<SatId> = (sky.broadcast.sats())
        .filter(|s| systems.contains(&s.system))
        .collect();
    let mut clock = ReceiverClock::new(&cfg.clock, start_s);
    let mut observed = Observed {
        measurements: Vec::new(),
        fix_epochs: Vec::new(),
    };
    for t_s in super::sample_times_s(start_s, end_s, cfg.rate_hz) {
        clock.advance_to(t_s, rng);
        let locked = !events_s
            .iter()
            .any(|e| t_s >= *e && t_s < e + cfg.lock_loss_s);
        let Ok(state) = truth.state_at_s(t_s) else {
            continue;
        };
        if !locked {
            continue;
        }
        let rx = Receiver {
            pos_m: state.r_ecef_m,
            vel_mps: state.v_ecef_mps,
            clock_bias_m: clock.bias_m(),
            clock_drift_mps: clock.drift_mps(),
            glonass_offset_m: cfg.glonass_offset_m,
            galileo_offset_m: cfg.galileo_offset_m,
        };
        let epoch = truth.liftoff() + Duration::from_seconds(t_s);
        let seen = Sky {
            sky,
            cfg,
            sats: &sats,
        };
        let (obs, gross_sats) = seen.observe(epoch, &rx, rng, &mut observed.measurements);
        if cfg.is_pvt_epoch(t_s) {
            observed.fix_epochs.push(FixEpoch {
                obs,
                gross_sats,
                at: observed.measurements.len(),
            });
        }
    }
    observed
}

impl Observed {
    /// The pseudoranges and rates alone, time-ordered by tag.
    pub fn without_fixes(&self) -> Vec<Measurement> {
        let mut out = self.measurements.clone();
        sort_by_epoch(&mut out);
        out
    }
}

/// What the receiver sees at one epoch.
struct Sky<'a> {
    sky: &'a Constellation<'a>,
    cfg: &'a GnssSimConfig,
    sats: &'a [SatId],
}

impl Sky<'_> {
    /// Measures every visible satellite at the tag `epoch`, appending the
    /// measurements to `out`; returns the epoch as the receiver's
    /// observation record and the satellites given a gross error.
    fn observe(
        &self,
        epoch: Epoch,
        rx: &Receiver,
        rng: &mut ChaCha8Rng,
        out: &mut Vec<Measurement>,
    ) -> (ObsEpoch, Vec<SatId>) {
        let cfg = self.cfg;
        let corr = cfg.corrections(self.sky.broadcast);
        let mask_rad = cfg.elevation_mask_deg.to_radians();
        let mut obs = ObsEpoch {
            epoch,
            flag: 0,
            clock_offset_s: None,
            sats: Vec::new(),
        };
        let mut gross_sats = Vec::new();
        // A true state that is not finite sees no satellite.
        let Ok(antenna) = Antenna::new(epoch, rx) else {
            return (obs, gross_sats);
        };
        for &sat in self.sats {
            if !self.sky.receiver.has_state(sat, epoch) {
                continue;
            }
            let Ok(p) = predict_observables_at(self.sky.truth, sat, &antenna, &corr) else {
                continue;
            };
            if !satellite_visible(
                &rx.pos_m,
                &p.sat.pos_m,
                p.elevation_rad,
                mask_rad,
                cfg.blockage_height_m,
            ) {
                continue;
            }
            let gross = cfg.gross().draw(rng).map(|k| k * cfg.pseudorange_sigma_m);
            let pr_m = p.pr_m
                + (cfg.iono_truth_factor - 1.0) * p.iono_m
                + gaussian(rng, cfg.pseudorange_sigma_m)
                + gross.unwrap_or(0.0);
            let prr_mps = p.prr_mps + gaussian(rng, cfg.pseudorange_rate_sigma_mps);
            if gross.is_some() {
                gross_sats.push(sat);
            }
            let lambda = wavelength_m(sat, self.sky.broadcast.glonass_channel(sat));
            obs.sats.push(SatObs {
                sat,
                c1c_m: Some(pr_m),
                d1c_hz: lambda.map(|l| -prr_mps / l),
                s1c_dbhz: None,
            });
            out.push(gnss_measurement(
                epoch,
                Payload::Gnss(GnssMeasurement::Pseudorange { sat, pr_m }),
                gross.is_some(),
            ));
            out.push(gnss_measurement(
                epoch,
                Payload::Gnss(GnssMeasurement::PseudorangeRate { sat, prr_mps }),
                false,
            ));
        }
        (obs, gross_sats)
    }
}

fn gnss_measurement(epoch: Epoch, payload: Payload, fault: bool) -> Measurement {
    Measurement {
        epoch,
        payload,
        origin: SIM_ORIGIN.to_string(),
        fault: Some(fault),
    }
}

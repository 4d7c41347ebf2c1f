//! What a tracking run needs besides the measurements.

use crate::config::TrackConfig;
use ascent_core::nominal::Nominal;
use ascent_gnss::model::Corrections;
use ascent_gnss::{SatelliteSource, System};
use ascent_radar::model::ModelOptions;
use ascent_radar::station::Station;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

pub use ascent_gnss::GnssSetup;

/// Everything fixed for a run.
#[derive(Clone, Copy)]
pub struct Setup<'a> {
    /// The nominal trajectory the deviation is taken from.
    pub nominal: &'a Nominal,
    /// The tracking stations.
    pub stations: &'a [Station],
    /// The receiver model, if GNSS is to be used.
    pub gnss: Option<&'a GnssSetup>,
    /// Filter tuning and gates.
    pub config: &'a TrackConfig,
    /// Radar light-time and refraction options (`Setup::new` takes the
    /// tuning's `radar_model`).
    pub radar_options: ModelOptions,
    /// The true trajectory, in simulation: true deviations, errors, NEES.
    pub truth: Option<&'a Nominal>,
    /// A reference first orbit without a truth (e.g. from a CCSDS OPM of
    /// the orbit determined later from passive flight).
    pub reference_orbit: Option<ascent_orbit::FirstOrbit>,
    /// Keep a record per measurement (off for large Monte Carlo runs, which
    /// need only the counts).
    pub keep_records: bool,
    /// Smooth the whole run at its end (RTS): the filter stores every
    /// epoch's estimate, ≈ 3N² + 2N numbers a step.
    pub smooth: bool,
    /// The instantaneous impact point at each report (range safety; 13
    /// ballistic propagations a report, off in counts-only batch runs).
    pub impact_points: bool,
    /// Contingency tables to take over in flight ([`crate::swap`]).
    pub swaps: &'a [crate::swap::NominalSwap<'a>],
}

impl<'a> Setup<'a> {
    /// A radar-only set-up: no receiver, the default radar model (light
    /// time, refraction), no truth, a record kept per measurement. The
    /// `with_*` methods add the rest.
    pub fn new(nominal: &'a Nominal, stations: &'a [Station], config: &'a TrackConfig) -> Self {
        Self {
            nominal,
            stations,
            gnss: None,
            config,
            radar_options: config.radar_model,
            truth: None,
            reference_orbit: None,
            keep_records: true,
            smooth: false,
            impact_points: true,
            swaps: &[],
        }
    }

    /// With the receiver model (needed by loose and tight modes).
    pub fn with_gnss(self, gnss: &'a GnssSetup) -> Self {
        Self {
            gnss: Some(gnss),
            ..self
        }
    }

    /// With the true trajectory: errors, per-axis error/σ and NEES.
    pub fn with_truth(self, truth: &'a Nominal) -> Self {
        Self {
            truth: Some(truth),
            ..self
        }
    }

    /// Counts only, no record per measurement and no impact points (large
    /// Monte Carlo runs).
    pub fn without_records(self) -> Self {
        Self {
            keep_records: false,
            impact_points: false,
            ..self
        }
    }

    /// With contingency tables taking over at their times.
    pub fn with_swaps(self, swaps: &'a [crate::swap::NominalSwap<'a>]) -> Self {
        Self { swaps, ..self }
    }

    /// With the RTS smoother over the whole run (post-flight): the output
    /// carries the smoothed deviations beside the filtered ones.
    pub fn with_smoothing(self) -> Self {
        Self {
            smooth: true,
            ..self
        }
    }
}

/// How the filter models the receiver's measurements (its σ include the
/// broadcast orbit and clock error, which the simulator makes real).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReceiverModel {
    /// Pseudorange 1σ the filter assumes, m.
    pub pseudorange_sigma_m: f64,
    /// Pseudorange-rate 1σ the filter assumes, m/s.
    pub pseudorange_rate_sigma_mps: f64,
    /// Receiver-solution position 1σ per axis the filter assumes, m.
    pub pvt_sigma_pos_m: f64,
    /// Receiver-solution velocity 1σ per axis the filter assumes, m/s.
    pub pvt_sigma_vel_mps: f64,
    /// Apply the Klobuchar ionosphere in the filter's model.
    pub ionosphere: bool,
    /// Apply the troposphere in the filter's model.
    pub troposphere: bool,
}

impl Default for ReceiverModel {
    /// Pseudorange 1.2 m (1 m code noise with the per-satellite part of the
    /// broadcast errors the GNSS bias does not carry: at 2 m the tight
    /// filter's pseudorange NIS was 0.34 over 60 launches), pseudorange-rate
    /// 0.05 m/s (the code loop's Doppler noise: the broadcast orbit adds
    /// mm/s), fixes 2.5 m / 0.1 m/s when they come without a σ.
    fn default() -> Self {
        Self {
            pseudorange_sigma_m: 1.2,
            pseudorange_rate_sigma_mps: 0.05,
            pvt_sigma_pos_m: 2.5,
            pvt_sigma_vel_mps: 0.1,
            ionosphere: true,
            troposphere: true,
        }
    }
}

impl ReceiverModel {
    /// The filter's receiver set-up with these σ over a satellite source.
    pub fn setup(
        &self,
        source: Arc<dyn SatelliteSource>,
        klobuchar: Option<ascent_gnss::nav::Klobuchar>,
    ) -> GnssSetup {
        GnssSetup {
            source,
            corrections: Corrections {
                klobuchar: if self.ionosphere { klobuchar } else { None },
                troposphere: self.troposphere,
            },
            pseudorange_sigma_m: self.pseudorange_sigma_m,
            pseudorange_rate_sigma_mps: self.pseudorange_rate_sigma_mps,
            pvt_sigma_pos_m: self.pvt_sigma_pos_m,
            pvt_sigma_vel_mps: self.pvt_sigma_vel_mps,
            systems: vec![System::Gps, System::Glonass],
        }
    }
}

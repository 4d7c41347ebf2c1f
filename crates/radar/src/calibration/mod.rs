//! Post-flight calibration of radar stations: range, azimuth and
//! elevation biases and a time-tag bias per station, estimated by weighted
//! least squares against a reference trajectory (the truth of a simulated
//! flight, or the GNSS-aided post-flight estimate of a real one), over one
//! flight or many at once.
//!
//! Model, per measured component k of station s at tag t:
//! z − h(t) = b_k,s − ḣ(t) · b_t + ε, with h the prediction from the
//! reference (the station file's known biases applied, so what is
//! estimated is what they miss), ḣ its rate along the reference (central
//! difference over ±[`RATE_STEP_S`]) and ε ~ N(0, σ²) the station's noise.
//! The time-tag bias b_t is either one per station or one per station and
//! flight ([`TimeBias`]); the per-pass form has thousands of parameters
//! over a thousand flights, and its normal matrix is an arrow: the station
//! block dense, the per-pass block diagonal. [`Solver::Reduced`]
//! eliminates the diagonal block (Schur complement) and factors the small
//! dense one; [`Solver::Dense`] factors the whole normal matrix, the
//! reference. Both use faer's Cholesky. Gross errors are rejected beyond
//! [`CalibrationOptions::reject_sigma`] post-fit and the fit repeated.

mod solve;

use crate::geometry::wrap_pi;
use crate::measurement::RadarMeasurement;
use crate::model::{ModelOptions, RadarModel};
use crate::station::Station;
use ascent_core::nominal::Nominal;
use ascent_fusion::state::StateLayout;
use nalgebra::SVector;
use thiserror::Error;

pub use solve::calibrate;

/// Half-step of the central difference giving ḣ, s: short against the
/// curvature of a pass, long against the reference's rounding.
pub const RATE_STEP_S: f64 = 0.05;

/// One scalar residual of a measurement against the reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasRow {
    /// Index of the station in the list given to [`rows_for_flight`].
    pub station: usize,
    /// Index of the flight.
    pub flight: usize,
    /// Component: 0 range, 1 azimuth, 2 elevation.
    pub component: usize,
    /// Measured − predicted (azimuth wrapped to ±π), m or rad.
    pub residual: f64,
    /// Rate of the predicted component along the reference, per s.
    pub rate: f64,
    /// The component's noise 1σ, m or rad.
    pub sigma: f64,
}

/// A measurement that gave no row, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedMeasurement {
    /// `file:line` of the measurement.
    pub origin: String,
    /// Why.
    pub reason: String,
}

/// How the time-tag bias is parametrised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeBias {
    /// One per station, shared by every flight (a fixed cable delay).
    #[default]
    PerStation,
    /// One per station and flight (a clock synchronised anew each pass).
    PerPass,
}

/// How the normal equations are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Solver {
    /// Eliminate the per-pass block first (exact; linear in the flights).
    #[default]
    Reduced,
    /// Factor the whole normal matrix (cubic in the parameters).
    Dense,
}

/// Settings of a calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationOptions {
    /// Time-tag bias parametrisation.
    pub time_bias: TimeBias,
    /// Solver of the normal equations.
    pub solver: Solver,
    /// Post-fit |residual| / σ beyond which a row is rejected.
    pub reject_sigma: f64,
    /// Most fits (each after rejecting again).
    pub max_fits: usize,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            time_bias: TimeBias::PerStation,
            solver: Solver::Reduced,
            reject_sigma: DEFAULT_REJECT_SIGMA,
            max_fits: DEFAULT_MAX_FITS,
        }
    }
}

/// Rows beyond 5σ after the fit are gross errors (the simulator's are
/// 20σ; 5σ drops 6e-7 of good Gaussian rows).
pub const DEFAULT_REJECT_SIGMA: f64 = 5.0;
/// The rejected set settles in two or three fits.
pub const DEFAULT_MAX_FITS: usize = 8;

/// An estimated parameter and its formal 1σ.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// Value (m, rad or s).
    pub value: f64,
    /// Formal standard deviation from the weights.
    pub sigma: f64,
}

/// One station's estimated biases; `None` where its data say nothing
/// (a component it does not measure).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StationBiases {
    /// Station name.
    pub station: String,
    /// Range bias, m.
    pub range_bias_m: Option<Estimate>,
    /// Azimuth bias, rad.
    pub az_bias_rad: Option<Estimate>,
    /// Elevation bias, rad.
    pub el_bias_rad: Option<Estimate>,
    /// Time-tag bias, s ([`TimeBias::PerStation`] only).
    pub time_bias_s: Option<Estimate>,
    /// Correlations of (range, azimuth, elevation, time) (NaN where a
    /// parameter is not estimated).
    pub correlation: [[f64; 4]; 4],
    /// Rows used and rejected.
    pub rows: (usize, usize),
}

/// A per-pass time-tag bias ([`TimeBias::PerPass`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PassBias {
    /// Station index.
    pub station: usize,
    /// Flight index.
    pub flight: usize,
    /// Time-tag bias, s.
    pub time_bias_s: Estimate,
}

/// The result of a calibration.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Calibration {
    /// Per station, in the order given.
    pub stations: Vec<StationBiases>,
    /// Per pass ([`TimeBias::PerPass`]), by station then flight.
    pub passes: Vec<PassBias>,
    /// Parameters estimated.
    pub parameters: usize,
    /// Rows used and rejected.
    pub rows_used: usize,
    /// Rows rejected as gross errors.
    pub rows_rejected: usize,
    /// Σ (residual/σ)² of the rows used, and its degrees of freedom.
    pub chi2: (f64, usize),
    /// Fits made.
    pub fits: usize,
}

/// Why a calibration could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CalibrationError {
    /// Fewer rows than parameters, or none at all.
    #[error("{rows} rows for {parameters} parameters: not enough data")]
    TooFewRows {
        /// Rows.
        rows: usize,
        /// Parameters.
        parameters: usize,
    },
    /// The normal matrix is not positive definite: a bias the data cannot
    /// separate from the others (e.g. a time bias of a station that sees
    /// the vehicle at constant range).
    #[error("the normal equations are singular: {0}")]
    Singular(String),
}

/// The rows of one flight's measurements: each measured component against
/// the reference trajectory `reference`, for the stations in `stations`
/// (their known biases applied). Measurements of unknown stations or
/// outside the reference are skipped with their reason.
pub fn rows_for_flight(
    stations: &[Station],
    options: ModelOptions,
    reference: &Nominal,
    measurements: &[RadarMeasurement],
    flight: usize,
) -> (Vec<BiasRow>, Vec<SkippedMeasurement>) {
    let models: Vec<RadarModel> = stations
        .iter()
        .map(|s| RadarModel::new(s, options))
        .collect();
    let mut rows = Vec::with_capacity(3 * measurements.len());
    let mut skipped = Vec::new();
    for m in measurements {
        let skip = |reason: String| SkippedMeasurement {
            origin: format!("{}:{}", m.origin.source_name, m.origin.line),
            reason,
        };
        let Some(s) = stations.iter().position(|st| st.name == m.station) else {
            skipped.push(skip(format!("no station named {:?}", m.station)));
            continue;
        };
        let (Some(model), Some(station)) = (models.get(s), stations.get(s)) else {
            continue;
        };
        match component_rows(model, station, reference, m, s, flight) {
            Ok(r) => rows.extend(r),
            Err(reason) => skipped.push(skip(reason)),
        }
    }
    (rows, skipped)
}

/// The rows of one measurement's measured components.
fn component_rows(
    model: &RadarModel,
    station: &Station,
    reference: &Nominal,
    m: &RadarMeasurement,
    s: usize,
    flight: usize,
) -> Result<Vec<BiasRow>, String> {
    let t_s = reference.t_s(m.epoch);
    let zero = SVector::<f64, 6>::zeros();
    let at = |t: f64| {
        model
            .predict(reference, &StateLayout::PV, t, &zero)
            .map(|p| p.value)
            .map_err(|e| e.to_string())
    };
    let (now, before, after) = (at(t_s)?, at(t_s - RATE_STEP_S)?, at(t_s + RATE_STEP_S)?);
    let predicted = [now.range_m, now.az_rad, now.el_rad];
    let rates = [
        (after.range_m - before.range_m) / (2.0 * RATE_STEP_S),
        wrap_pi(after.az_rad - before.az_rad) / (2.0 * RATE_STEP_S),
        (after.el_rad - before.el_rad) / (2.0 * RATE_STEP_S),
    ];
    let sigmas = [
        station.sigma_range_m,
        station.sigma_az_rad,
        station.sigma_el_rad,
    ];
    let mask = station.measures.mask();
    let mut rows = Vec::with_capacity(3);
    for (k, value) in m.values().iter().enumerate() {
        let (Some(z), true) = (value, mask & (1 << k) != 0) else {
            continue;
        };
        let (Some(h), Some(rate), Some(sigma)) = (predicted.get(k), rates.get(k), sigmas.get(k))
        else {
            continue;
        };
        let residual = if k == 1 { wrap_pi(z - h) } else { z - h };
        rows.push(BiasRow {
            station: s,
            flight,
            component: k,
            residual,
            rate: *rate,
            sigma: *sigma,
        });
    }
    Ok(rows)
}

/// The stations with the estimated biases added to their known ones: the
/// stations file that `process` should use from now on.
pub fn apply(stations: &[Station], calibration: &Calibration) -> Vec<Station> {
    let add = |known: Option<f64>, est: Option<Estimate>| match (known, est) {
        (k, Some(e)) => Some(k.unwrap_or(0.0) + e.value),
        (k, None) => k,
    };
    stations
        .iter()
        .zip(&calibration.stations)
        .map(|(s, c)| Station {
            range_bias_m: add(s.range_bias_m, c.range_bias_m),
            az_bias_rad: add(s.az_bias_rad, c.az_bias_rad),
            el_bias_rad: add(s.el_bias_rad, c.el_bias_rad),
            time_bias_s: add(s.time_bias_s, c.time_bias_s),
            ..s.clone()
        })
        .collect()
}

//! Range safety: the instantaneous impact point (IIP) of the estimate at
//! each report, with its σ ellipse, and the true one where a truth is
//! known ([`ascent_orbit::impact`]: ballistic flight under J2 to the
//! WGS-84 surface, in vacuum or with the drag of
//! `TrackConfig::impact_ballistic_kgpm2`).

use crate::report::ecef_estimate;
use ascent_core::earth::WGS84;
use ascent_core::nominal::Nominal;
use ascent_fusion::Filter;
use ascent_orbit::impact::{impact_point_with, impact_with_sigma_with, Ballistic};
use serde::{Deserialize, Serialize};

/// One row of `impact_<mode>.csv`: the IIP at a report time. The impact
/// columns are empty when the state does not come down within a
/// revolution (in orbit), the truth columns without a truth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpactRow {
    /// Seconds from lift-off.
    pub t_s: f64,
    /// Geodetic latitude of the estimate's IIP, deg.
    pub lat_deg: Option<f64>,
    /// Longitude of the estimate's IIP, deg east.
    pub lon_deg: Option<f64>,
    /// Ballistic flight time to the impact, s.
    pub flight_s: Option<f64>,
    /// Semi-major axis of the IIP's 1σ ellipse, m.
    pub sigma_major_m: Option<f64>,
    /// Semi-minor axis of the 1σ ellipse, m.
    pub sigma_minor_m: Option<f64>,
    /// Azimuth of the major axis from north towards east, deg in [0, 180).
    pub major_azimuth_deg: Option<f64>,
    /// Latitude of the true state's IIP, deg.
    pub true_lat_deg: Option<f64>,
    /// Longitude of the true state's IIP, deg east.
    pub true_lon_deg: Option<f64>,
    /// Distance between the estimated and the true IIP, m.
    pub miss_m: Option<f64>,
}

/// The ballistic flight of a ballistic coefficient `b_kgpm2` (0 or less:
/// vacuum).
pub fn ballistic(b_kgpm2: f64) -> Ballistic {
    Ballistic {
        ballistic_kgpm2: (b_kgpm2 > 0.0).then_some(b_kgpm2),
    }
}

/// The IIP row of the filter's estimate at `t_s` (the filter must be at
/// that epoch) for the flight `flight`; the truth's IIP when `truth`
/// covers `t_s`.
pub fn impact_row<const N: usize>(
    filter: &Filter<N>,
    nominal: &Nominal,
    truth: Option<&Nominal>,
    t_s: f64,
    flight: &Ballistic,
) -> ImpactRow {
    let estimate = ecef_estimate(filter, nominal, t_s)
        .ok()
        .and_then(|(r, v, p)| impact_with_sigma_with(&r, &v, &p, &WGS84, flight));
    let true_point = truth
        .and_then(|t| t.state_at_s(t_s).ok())
        .and_then(|s| impact_point_with(&s.r_ecef_m, &s.v_ecef_mps, &WGS84, flight));
    let ellipse = estimate.map(|e| e.ellipse());
    let deg = |p: Option<f64>| p.map(f64::to_degrees);
    ImpactRow {
        t_s,
        lat_deg: deg(estimate.map(|e| e.point.geodetic.lat_rad)),
        lon_deg: deg(estimate.map(|e| e.point.geodetic.lon_rad)),
        flight_s: estimate.map(|e| e.point.flight_s),
        sigma_major_m: ellipse.map(|e| e.0),
        sigma_minor_m: ellipse.map(|e| e.1),
        major_azimuth_deg: deg(ellipse.map(|e| e.2)),
        true_lat_deg: deg(true_point.map(|p| p.geodetic.lat_rad)),
        true_lon_deg: deg(true_point.map(|p| p.geodetic.lon_rad)),
        miss_m: estimate
            .zip(true_point)
            .map(|(e, t)| (e.point.r_ecef_m - t.r_ecef_m).norm()),
    }
}

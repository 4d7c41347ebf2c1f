//! Radar stations measuring the truth: exact two-way light-time range,
//! azimuth and elevation plus Gaussian noise, with gross errors, dropouts,
//! time-tag faults and an optional true range bias.
//!
//! The exact values are those of `ascent_radar::model::RadarModel` at zero
//! deviation from the truth (two-way light time with Earth rotation, the
//! contract's conventions, no refraction): the same
//! [`solve_two_way`] and [`range_az_el`] it uses.

use super::{check_positive, gaussian, sort_by_epoch, GrossErrors, SensorConfigError, SIM_ORIGIN};
use ascent_core::earth::WGS84;
use ascent_core::nominal::Nominal;
use ascent_radar::geometry::{range_az_el, wrap_two_pi, RangeAzEl};
use ascent_radar::light_time::{solve_two_way, VehicleState};
use ascent_radar::measurement::{Origin, RadarMeasurement, AZIMUTH};
use ascent_radar::station::Station;
use ascent_track::{Measurement, Payload};
use hifitime::Duration;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Default probability that a radar measurement carries a gross error (an
/// Ascent choice: "a few gross errors" per station pass, BRIEF).
pub const DEFAULT_RADAR_GROSS_PROBABILITY: f64 = 0.01;
/// Default smallest gross error, in σ of the component (Ascent choice: well
/// beyond any 3–5σ gate).
pub const DEFAULT_GROSS_MIN_SIGMA: f64 = 30.0;
/// Default largest gross error, in σ of the component (Ascent choice).
pub const DEFAULT_GROSS_MAX_SIGMA: f64 = 100.0;

/// A station that measures nothing over an interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dropout {
    /// Station name.
    pub station: String,
    /// Start, s from lift-off (inclusive).
    pub from_s: f64,
    /// End, s from lift-off (inclusive).
    pub to_s: f64,
}

/// A station whose time tags are wrong for a while.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeTagFault {
    /// Station name.
    pub station: String,
    /// The first measurement at or after this time is affected, s from lift-off.
    pub t_s: f64,
    /// Tag − true reception time, s (e.g. 1.0).
    pub error_s: f64,
    /// Further measurements affected up to this long after the first, s
    /// (0: only the first).
    #[serde(default)]
    pub duration_s: f64,
}

/// How the radar measurements are simulated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RadarSimConfig {
    /// Probability per measurement vector of a gross error on one of its
    /// components (chosen at random among those measured).
    pub gross_probability: f64,
    /// Smallest gross error, in σ of the component.
    pub gross_min_sigma: f64,
    /// Largest gross error, in σ of the component.
    pub gross_max_sigma: f64,
    /// Intervals with no measurements from a station.
    pub dropouts: Vec<Dropout>,
    /// Time-tag faults.
    pub time_tag_faults: Vec<TimeTagFault>,
    /// Add each station's known biases (`range_bias_m`, `az_bias_rad`,
    /// `el_bias_rad`, `time_bias_s`) to its simulated measurements (true
    /// biases; the filter knows them only if its station file says so).
    pub range_bias: bool,
    /// True biases the station files do not carry (the stations file
    /// `simulate` writes leaves them out): what `ascent calibrate` is for.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub biases: Vec<TrueBias>,
}

/// A station's true measurement biases, unknown to the tracker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrueBias {
    /// Station name.
    pub station: String,
    /// Range bias, m.
    #[serde(default)]
    pub range_m: f64,
    /// Azimuth bias, rad.
    #[serde(default)]
    pub az_rad: f64,
    /// Elevation bias, rad.
    #[serde(default)]
    pub el_rad: f64,
    /// Time-tag bias, s: tag − true reception time.
    #[serde(default)]
    pub time_s: f64,
}

impl TrueBias {
    fn values(&self) -> [f64; 4] {
        [self.range_m, self.az_rad, self.el_rad, self.time_s]
    }
}

impl Default for RadarSimConfig {
    fn default() -> Self {
        Self {
            gross_probability: DEFAULT_RADAR_GROSS_PROBABILITY,
            gross_min_sigma: DEFAULT_GROSS_MIN_SIGMA,
            gross_max_sigma: DEFAULT_GROSS_MAX_SIGMA,
            dropouts: Vec::new(),
            time_tag_faults: Vec::new(),
            range_bias: true,
            biases: Vec::new(),
        }
    }
}

impl RadarSimConfig {
    fn gross(&self) -> GrossErrors {
        GrossErrors {
            probability: self.gross_probability,
            min_sigma: self.gross_min_sigma,
            max_sigma: self.gross_max_sigma,
        }
    }

    /// Checks the settings against the stations they name.
    pub fn validate(&self, stations: &[Station]) -> Result<(), SensorConfigError> {
        self.gross().validate("radar")?;
        let known = |name: &str, field: &str| {
            if stations.iter().any(|s| s.name == name) {
                Ok(())
            } else {
                Err(SensorConfigError::new(
                    field,
                    format!("no station named {name:?}"),
                ))
            }
        };
        for d in &self.dropouts {
            known(&d.station, "radar.dropouts.station")?;
            if !(d.from_s.is_finite() && d.to_s.is_finite() && d.from_s <= d.to_s) {
                return Err(SensorConfigError::new(
                    "radar.dropouts",
                    format!("need from_s ≤ to_s, got {} and {}", d.from_s, d.to_s),
                ));
            }
        }
        for f in &self.time_tag_faults {
            known(&f.station, "radar.time_tag_faults.station")?;
            let ok = f.t_s.is_finite() && f.error_s.is_finite() && f.duration_s >= 0.0;
            if !ok || !f.duration_s.is_finite() {
                return Err(SensorConfigError::new(
                    "radar.time_tag_faults",
                    "t_s, error_s must be finite and duration_s ≥ 0",
                ));
            }
        }
        for b in &self.biases {
            known(&b.station, "radar.biases.station")?;
            let limits = [
                ascent_radar::station::MAX_RANGE_BIAS_M,
                ascent_radar::station::MAX_ANGLE_BIAS_RAD,
                ascent_radar::station::MAX_ANGLE_BIAS_RAD,
                ascent_radar::station::MAX_TIME_BIAS_S,
            ];
            if b.values()
                .iter()
                .zip(limits)
                .any(|(v, l)| !v.is_finite() || v.abs() > l)
            {
                return Err(SensorConfigError::new(
                    "radar.biases",
                    format!("{}: a bias beyond 10 km, 0.1 rad or 10 s", b.station),
                ));
            }
        }
        Ok(())
    }

    /// The true range, azimuth, elevation and time-tag biases of a station:
    /// its own known ones (when [`RadarSimConfig::range_bias`]) and those
    /// of [`RadarSimConfig::biases`].
    fn true_biases(&self, st: &Station) -> [f64; 4] {
        let known = [
            st.range_bias_m,
            st.az_bias_rad,
            st.el_bias_rad,
            st.time_bias_s,
        ];
        let mut total = match self.range_bias {
            true => known.map(|b| b.unwrap_or(0.0)),
            false => [0.0; 4],
        };
        for b in self.biases.iter().filter(|b| b.station == st.name) {
            total.iter_mut().zip(b.values()).for_each(|(t, v)| *t += v);
        }
        total
    }
}

/// Exact range (bias-free), azimuth and elevation of the truth for a time
/// tag `t_s` (reception), or `None` where the light time needs the truth
/// outside its table.
pub fn exact_range_az_el(truth: &Nominal, station: &Station, t_s: f64) -> Option<RangeAzEl> {
    exact_observables(truth, station, t_s).map(|(geo, _)| geo)
}

/// As [`exact_range_az_el`], with the truth's two-way range-rate, m/s
/// (`ascent_radar::light_time::TwoWay::range_rate_mps`).
pub fn exact_observables(truth: &Nominal, station: &Station, t_s: f64) -> Option<(RangeAzEl, f64)> {
    let s_ecef = station.ecef_m();
    let vehicle = |tau: f64| {
        truth.state_at_s(t_s - tau).ok().map(|n| VehicleState {
            r_ecef_m: n.r_ecef_m,
            v_ecef_mps: n.v_ecef_mps,
        })
    };
    let sol = solve_two_way(&s_ecef, WGS84.omega_radps, vehicle)?;
    let q = station.frame().local_from_ecef() * sol.los_m;
    let geo = range_az_el(&q)?;
    let rate_mps = sol.range_rate_mps(&s_ecef)?;
    let exact = RangeAzEl {
        range_m: sol.range_m(),
        ..geo
    };
    Some((exact, rate_mps))
}

/// Whether the station sees the truth: above its mask, inside its range.
fn visible(station: &Station, exact: &RangeAzEl) -> bool {
    exact.el_rad >= station.min_el_deg.to_radians()
        && station.max_range_m.is_none_or(|r| exact.range_m <= r)
}

/// Simulates every station's measurements of the truth: at its `rate_hz`
/// (times k / rate from lift-off), while visible (by the truth geometry) and
/// not in a dropout; exact values plus N(0, σ²) per measured component;
/// faults flagged. Time-ordered by tag (stable: station order at ties).
///
/// Never fails: settings [`RadarSimConfig::validate`] would refuse are used
/// as far as they make sense (probabilities clamped, unknown stations in a
/// dropout ignored).
pub fn simulate_radar(
    truth: &Nominal,
    stations: &[Station],
    cfg: &RadarSimConfig,
    rng: &mut ChaCha8Rng,
) -> Vec<Measurement> {
    let (start_s, end_s) = truth.span_s();
    let mut out = Vec::new();
    for st in stations {
        let times = super::sample_times_s(start_s, end_s, st.rate_hz);
        if check_positive("rate_hz", st.rate_hz).is_err() {
            continue;
        }
        let faults = tag_errors(cfg, st, &times);
        for (&t_s, &tag_error_s) in times.iter().zip(&faults) {
            let in_dropout = cfg
                .dropouts
                .iter()
                .any(|d| d.station == st.name && (d.from_s..=d.to_s).contains(&t_s));
            let Some((exact, rate_mps)) = exact_observables(truth, st, t_s) else {
                continue;
            };
            if in_dropout || !visible(st, &exact) {
                continue;
            }
            let exact = Exact {
                geo: exact,
                range_rate_mps: rate_mps,
            };
            out.push(measure(truth, st, cfg, t_s, tag_error_s, &exact, rng));
        }
    }
    sort_by_epoch(&mut out);
    for (i, m) in out.iter_mut().enumerate() {
        if let Payload::Radar(r) = &mut m.payload {
            r.origin.line = i + 1;
        }
    }
    out
}

/// The time-tag error of each sample time of a station (0 when none).
fn tag_errors(cfg: &RadarSimConfig, st: &Station, times: &[f64]) -> Vec<f64> {
    let mut errors = vec![0.0; times.len()];
    for f in cfg.time_tag_faults.iter().filter(|f| f.station == st.name) {
        let first = times.partition_point(|&t| t < f.t_s);
        let Some(&t_first) = times.get(first) else {
            continue;
        };
        for (t, e) in times.iter().zip(errors.iter_mut()).skip(first) {
            if *t > t_first + f.duration_s {
                break;
            }
            *e = f.error_s;
        }
    }
    errors
}

/// The true observables of one sample.
struct Exact {
    geo: RangeAzEl,
    range_rate_mps: f64,
}

/// One measurement vector: noise on each measured component, perhaps a
/// gross error on one of them, perhaps a wrong time tag.
fn measure(
    truth: &Nominal,
    st: &Station,
    cfg: &RadarSimConfig,
    t_s: f64,
    tag_error_s: f64,
    exact: &Exact,
    rng: &mut ChaCha8Rng,
) -> Measurement {
    let [range_bias_m, az_bias_rad, el_bias_rad, time_bias_s] = cfg.true_biases(st);
    let m = st.measures;
    let sigmas = [0, 1, 2, 3].map(|k| st.sigma(k));
    let (geo, rate_mps) = (&exact.geo, exact.range_rate_mps);
    let mut values = [
        m.range
            .then(|| geo.range_m + range_bias_m + gaussian(rng, sigmas[0])),
        m.azimuth
            .then(|| geo.az_rad + az_bias_rad + gaussian(rng, sigmas[1])),
        m.elevation
            .then(|| geo.el_rad + el_bias_rad + gaussian(rng, sigmas[2])),
        m.range_rate.then(|| rate_mps + gaussian(rng, sigmas[3])),
    ];
    let measured: Vec<usize> = (0..values.len()).filter(|&k| values[k].is_some()).collect();
    let gross = if measured.is_empty() {
        None
    } else {
        cfg.gross().draw(rng)
    };
    if let Some(size) = gross {
        let k = measured[rng_index(rng, measured.len())];
        if let Some(v) = values[k].as_mut() {
            *v += size * sigmas[k];
        }
    }
    let epoch = truth.liftoff() + Duration::from_seconds(t_s + tag_error_s + time_bias_s);
    let origin = Origin {
        source_name: Arc::from(SIM_ORIGIN),
        line: 0,
    };
    let mut r = RadarMeasurement::new(epoch, st.name.clone(), origin);
    values[AZIMUTH] = values[AZIMUTH].map(wrap_two_pi);
    for (k, v) in values.into_iter().enumerate() {
        r.set(k, v);
    }
    Measurement {
        epoch,
        payload: Payload::Radar(r),
        origin: SIM_ORIGIN.to_string(),
        fault: Some(gross.is_some() || tag_error_s != 0.0),
    }
}

/// A uniform index below `n` (n ≥ 1).
fn rng_index(rng: &mut ChaCha8Rng, n: usize) -> usize {
    use rand::Rng;
    rng.random_range(0..n)
}

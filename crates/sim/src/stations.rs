//! The default tracking network along the ground track of a Baikonur
//! launch to 51.6°: the Soviet command-measurement complex sites the paper's
//! system used (approximate public positions of the towns, not of the
//! antennas; heights are rough terrain heights).

use ascent_radar::station::{Measures, Station};

/// (name, lat °N, lon °E, height m, measures range, angles).
const SITES: [(&str, f64, f64, f64, bool, bool); 8] = [
    ("Baikonur", 45.97, 63.31, 100.0, true, true),
    ("Dzhezkazgan", 47.78, 67.71, 350.0, true, true),
    ("Sary-Shagan", 46.39, 73.62, 350.0, true, true),
    ("Karaganda", 49.80, 73.10, 550.0, true, false),
    ("Semipalatinsk", 50.41, 80.23, 200.0, true, true),
    ("Novosibirsk", 55.03, 82.92, 150.0, true, true),
    ("Kolpashevo", 58.31, 82.90, 70.0, false, true),
    ("Yeniseysk", 58.45, 92.17, 80.0, true, true),
];

/// Radar accuracy of the default network (1σ), chosen so that radar-only
/// first-orbit errors come out of the order of the paper's table 6
/// (docs/scenario.md): range, m.
pub const SIGMA_RANGE_M: f64 = 60.0;
/// Angle accuracy, rad (≈ 5 arc-minutes, a 1980s tracking radar).
pub const SIGMA_ANGLE_RAD: f64 = 1.5e-3;
/// Measurement rate, Hz.
pub const RATE_HZ: f64 = 0.5;
/// Elevation mask, deg.
pub const MIN_EL_DEG: f64 = 3.0;
/// Maximum slant range, m.
pub const MAX_RANGE_M: f64 = 2.5e6;

/// The default stations.
pub fn default_stations() -> Vec<Station> {
    SITES
        .iter()
        .map(|&(name, lat, lon, alt, range, angles)| {
            let mut s = Station::new(name, lat, lon, alt);
            s.measures = Measures {
                range,
                azimuth: angles,
                elevation: angles,
                range_rate: false,
            };
            s.sigma_range_m = SIGMA_RANGE_M;
            s.sigma_az_rad = SIGMA_ANGLE_RAD;
            s.sigma_el_rad = SIGMA_ANGLE_RAD;
            s.min_el_deg = MIN_EL_DEG;
            s.max_range_m = Some(MAX_RANGE_M);
            s.rate_hz = RATE_HZ;
            s
        })
        .collect()
}

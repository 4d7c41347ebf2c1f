//! Shared test fixtures: a synthetic nominal with a closed form, and
//! stations placed at chosen bearings and distances from the ground track.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::WGS84;
use ascent_core::frames::LaunchSite;
use ascent_core::geodetic::Geodetic;
use ascent_core::hermite::Node;
use ascent_core::nominal::Nominal;
use ascent_core::time::parse_epoch;
use ascent_radar::station::Station;
use hifitime::Epoch;
use nalgebra::Vector3;

/// Lift-off epoch of the synthetic nominal.
pub fn liftoff() -> Epoch {
    parse_epoch("1998-01-29T16:33:42 UTC").unwrap()
}

/// Nominal position in SSK, m: r0 + v0 t + a t²/2 with a in SSK (a
/// quadratic, which cubic Hermite interpolation reproduces exactly).
pub fn nominal_ssk_m(t_s: f64) -> Vector3<f64> {
    let v0 = Vector3::new(300.0, 900.0, 5.0);
    let a = Vector3::new(14.0, 2.0, 0.05);
    v0 * t_s + a * (0.5 * t_s * t_s)
}

/// Its time derivative, m/s.
pub fn nominal_ssk_mps(t_s: f64) -> Vector3<f64> {
    Vector3::new(300.0, 900.0, 5.0) + Vector3::new(14.0, 2.0, 0.05) * t_s
}

/// The launch site of the synthetic nominal (Baikonur, aiming 62°).
pub fn site() -> LaunchSite {
    LaunchSite {
        geodetic: Geodetic::from_degrees(45.920278, 63.342222, 90.0),
        azimuth_rad: 62f64.to_radians(),
        liftoff: liftoff(),
    }
}

/// The synthetic nominal: nodes every 20 s over 0–600 s.
pub fn nominal() -> Nominal {
    let nodes = (0..=30)
        .map(|i| {
            let t = 20.0 * i as f64;
            Node {
                t_s: t,
                r_m: nominal_ssk_m(t),
                v_mps: nominal_ssk_mps(t),
                a_mps2: None,
            }
        })
        .collect();
    Nominal::from_ssk_nodes(site(), nodes).unwrap()
}

/// A station at ground level `dist_m` from the sub-vehicle point of
/// `target_ecef_m`, in the direction `bearing_deg` (from north towards
/// east); it sees the target near azimuth `bearing_deg + 180°`.
pub fn station_near(
    name: &str,
    target_ecef_m: &Vector3<f64>,
    bearing_deg: f64,
    dist_m: f64,
) -> Station {
    let sub = Geodetic::from_ecef(target_ecef_m, &WGS84);
    let b = bearing_deg.to_radians();
    let n = WGS84.prime_vertical_radius_m(sub.lat_rad);
    let lat = sub.lat_rad + dist_m * b.cos() / n;
    let lon = sub.lon_rad + dist_m * b.sin() / (n * sub.lat_rad.cos());
    Station::new(name, lat.to_degrees(), lon.to_degrees(), 150.0)
}

/// The nominal's ECEF position at `t_s`, m.
pub fn nominal_ecef_m(t_s: f64) -> Vector3<f64> {
    nominal().ssk().position_to_ecef(&nominal_ssk_m(t_s))
}

//! Whether the vehicle's antenna sees a satellite: an elevation mask with
//! respect to the vehicle's local horizon (a vehicle antenna sees below the
//! horizon, so the default mask is negative) and Earth blockage: the line of
//! sight must clear the Earth plus an atmosphere layer.
//!
//! Blockage is tested on the WGS-84 ellipsoid grown by the layer height h
//! (semi-axes a + h, b + h), made a sphere by scaling z by (a + h)/(b + h):
//! the ray is blocked when its point nearest the centre lies strictly
//! between the antenna and the satellite and inside that sphere. A ray that
//! rises from the antenna is never blocked, so a vehicle below the layer
//! sees everything above its horizon and nothing below it.

use ascent_core::earth::WGS84;
use nalgebra::Vector3;

/// Default height of the atmosphere layer a line of sight must clear, m
/// (ray paths lower than ~100 km are refracted and attenuated; the Kármán
/// line, an Ascent choice).
pub const DEFAULT_BLOCKAGE_HEIGHT_M: f64 = 100.0e3;

/// Whether the segment from `antenna_m` to `sat_m` (ECEF, m) passes through
/// the ellipsoid grown by `layer_m`.
pub fn earth_blocks(antenna_m: &Vector3<f64>, sat_m: &Vector3<f64>, layer_m: f64) -> bool {
    let a = WGS84.a_m + layer_m;
    let b = WGS84.b_m() + layer_m;
    let scale = Vector3::new(1.0, 1.0, a / b);
    let p0 = antenna_m.component_mul(&scale);
    let d = sat_m.component_mul(&scale) - p0;
    let dd = d.norm_squared();
    if dd <= 0.0 {
        return false;
    }
    let lambda = -p0.dot(&d) / dd;
    if !(lambda > 0.0 && lambda < 1.0) {
        return false;
    }
    (p0 + d * lambda).norm() < a
}

/// Whether a satellite at elevation `elevation_rad` (from the vehicle's
/// local horizon) is above `mask_rad` and not blocked.
pub fn satellite_visible(
    antenna_m: &Vector3<f64>,
    sat_m: &Vector3<f64>,
    elevation_rad: f64,
    mask_rad: f64,
    layer_m: f64,
) -> bool {
    elevation_rad >= mask_rad && !earth_blocks(antenna_m, sat_m, layer_m)
}

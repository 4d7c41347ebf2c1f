//! Tropospheric delay that vanishes as the vehicle climbs.
//!
//! Zenith delay: hydrostatic part by Saastamoinen (1972) for standard
//! sea-level pressure, 0.0022768 m/hPa × 1013.25 hPa = 2.3070 m, decaying
//! with the pressure scale height of the standard atmosphere; a wet part of
//! 0.1 m decaying with the water-vapour scale height. Mapping: the RTCA
//! DO-229D (A.4.2.4) function 1.001 / √(0.002001 + sin²E), with E ≥ 0.

/// Saastamoinen hydrostatic coefficient, m/hPa (Saastamoinen 1972; as in
/// IERS Conventions 2010, eq. 9.11, without the latitude term).
pub const SAASTAMOINEN_M_PER_HPA: f64 = 0.002_276_8;
/// Standard sea-level pressure, hPa (ISO 2533 standard atmosphere).
pub const SEA_LEVEL_HPA: f64 = 1013.25;
/// Pressure scale height R·T0/g = 287.053 × 288.15 / 9.80665, m (ISO 2533
/// sea-level values).
pub const PRESSURE_SCALE_HEIGHT_M: f64 = 8_434.5;
/// Typical zenith wet delay at sea level, m (mid-latitude average).
pub const WET_ZENITH_M: f64 = 0.1;
/// Water-vapour scale height, m (typical, e.g. Bevis et al. 1992: ~2 km).
pub const WET_SCALE_HEIGHT_M: f64 = 2_000.0;

/// Slant tropospheric delay (m) at altitude `h_m` for elevation `el_rad`,
/// and its derivatives with respect to altitude (m/m) and elevation (m/rad).
pub fn slant_delay_m(h_m: f64, el_rad: f64) -> (f64, [f64; 2]) {
    let h = h_m.max(-500.0);
    let dry = SAASTAMOINEN_M_PER_HPA * SEA_LEVEL_HPA * (-h / PRESSURE_SCALE_HEIGHT_M).exp();
    let wet = WET_ZENITH_M * (-h / WET_SCALE_HEIGHT_M).exp();
    let (s, c) = el_rad.max(0.0).sin_cos();
    let q = 0.002_001 + s * s;
    let m = 1.001 / q.sqrt();
    let dm_de = if el_rad > 0.0 {
        -1.001 * s * c / (q * q.sqrt())
    } else {
        0.0
    };
    let d_dh = if h_m > -500.0 {
        -(dry / PRESSURE_SCALE_HEIGHT_M + wet / WET_SCALE_HEIGHT_M) * m
    } else {
        0.0
    };
    ((dry + wet) * m, [d_dh, (dry + wet) * dm_de])
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn zenith_values_by_hand() {
        // 0.0022768 m/hPa × 1013.25 hPa = 2.3069676 m, plus 0.1 m wet.
        let (z0, _) = slant_delay_m(0.0, std::f64::consts::FRAC_PI_2);
        assert!((z0 - 1.001 / 1.002_001f64.sqrt() * (2.306_967_6 + 0.1)).abs() < 1e-6);
        // Above 100 km nothing is left.
        assert!(slant_delay_m(100e3, 0.2).0 < 1e-4);
        let fd = (slant_delay_m(1001.0, 0.3).0 - slant_delay_m(999.0, 0.3).0) / 2.0;
        assert!((slant_delay_m(1000.0, 0.3).1[0] - fd).abs() < 1e-9);
        let fd = (slant_delay_m(1000.0, 0.300_001).0 - slant_delay_m(1000.0, 0.299_999).0) / 2e-6;
        assert!((slant_delay_m(1000.0, 0.3).1[1] - fd).abs() < 1e-6);
    }
}

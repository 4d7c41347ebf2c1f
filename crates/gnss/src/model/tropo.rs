//! Tropospheric delay that vanishes as the vehicle climbs.
//!
//! Zenith delay: the hydrostatic part by Saastamoinen (1972) from the
//! pressure at the antenna, 0.0022768 m/hPa × P(h), with P(h) the U.S.
//! Standard Atmosphere 1976's ([`ascent_core::atmosphere`]: 2.3070 m at sea
//! level, a quarter of it at 10 km); a wet part of 0.1 m decaying with the
//! water-vapour scale height. Mapping: the RTCA DO-229D (A.4.2.4) function
//! 1.001 / √(0.002001 + sin²E), with E ≥ 0.

use ascent_core::atmosphere::air;

/// Saastamoinen hydrostatic coefficient, m/hPa (Saastamoinen 1972; as in
/// IERS Conventions 2010, eq. 9.11, without the latitude term).
pub const SAASTAMOINEN_M_PER_HPA: f64 = 0.002_276_8;
/// Pascals per hectopascal.
const PA_PER_HPA: f64 = 100.0;
/// Standard gravity g₀, m/s² (US 1976), for the hydrostatic dP/dh = −ρg.
const G0_MPS2: f64 = 9.806_65;
/// Effective Earth radius of US 1976 for the fall of g with height, m.
const R0_M: f64 = 6_356_766.0;
/// Typical zenith wet delay at sea level, m (mid-latitude average).
pub const WET_ZENITH_M: f64 = 0.1;
/// Water-vapour scale height, m (typical, e.g. Bevis et al. 1992: ~2 km).
pub const WET_SCALE_HEIGHT_M: f64 = 2_000.0;
/// Lowest antenna height the model takes, m (below, this height's delay).
const LOWEST_M: f64 = -500.0;

/// Slant tropospheric delay (m) at altitude `h_m` for elevation `el_rad`,
/// and its derivatives with respect to altitude (m/m) and elevation (m/rad).
pub fn slant_delay_m(h_m: f64, el_rad: f64) -> (f64, [f64; 2]) {
    let h = h_m.max(LOWEST_M);
    let air = air(h);
    let dry = SAASTAMOINEN_M_PER_HPA * air.pressure_pa / PA_PER_HPA;
    // The atmosphere's floor is sea level: below it, its pressure there.
    let dry_dh = if h > 0.0 {
        let g = G0_MPS2 * (R0_M / (R0_M + h)).powi(2);
        -SAASTAMOINEN_M_PER_HPA * air.density_kgpm3 * g / PA_PER_HPA
    } else {
        0.0
    };
    let wet = WET_ZENITH_M * (-h / WET_SCALE_HEIGHT_M).exp();
    let (s, c) = el_rad.max(0.0).sin_cos();
    let q = 0.002_001 + s * s;
    let m = 1.001 / q.sqrt();
    let dm_de = if el_rad > 0.0 {
        -1.001 * s * c / (q * q.sqrt())
    } else {
        0.0
    };
    let d_dh = if h_m > LOWEST_M {
        (dry_dh - wet / WET_SCALE_HEIGHT_M) * m
    } else {
        0.0
    };
    ((dry + wet) * m, [d_dh, (dry + wet) * dm_de])
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// Saastamoinen's zenith hydrostatic delay from NOAA-S/T 76-1562's
    /// printed pressures (table I): 1013.25 hPa at sea level, 264.999 hPa at
    /// 10 km, 55.293 hPa at 20 km.
    #[test]
    fn zenith_hydrostatic_delay_follows_the_standard_pressure() {
        let zenith = std::f64::consts::FRAC_PI_2;
        let mapping = 1.001 / 1.002_001f64.sqrt();
        for (h_m, p_hpa) in [(0.0, 1013.25), (10e3, 264.999), (20e3, 55.293)] {
            let wet = WET_ZENITH_M * (-h_m / WET_SCALE_HEIGHT_M).exp();
            let (z, _) = slant_delay_m(h_m, zenith);
            let dry = z / mapping - wet;
            let expected = SAASTAMOINEN_M_PER_HPA * p_hpa;
            assert!((dry - expected).abs() < 2e-3 * expected, "{h_m} m: {dry} m");
        }
        // Above 100 km nothing is left.
        assert!(slant_delay_m(100e3, 0.2).0 < 1e-4);
    }

    #[test]
    fn partials_match_central_differences() {
        for h in [-100.0, 1000.0, 12_000.0, 50_000.0] {
            let fd = (slant_delay_m(h + 1.0, 0.3).0 - slant_delay_m(h - 1.0, 0.3).0) / 2.0;
            let d = slant_delay_m(h, 0.3).1[0];
            assert!(
                (d - fd).abs() < 1e-6 * fd.abs().max(1e-6),
                "{h} m: {d} against {fd}"
            );
        }
        let fd = (slant_delay_m(1000.0, 0.300_001).0 - slant_delay_m(1000.0, 0.299_999).0) / 2e-6;
        assert!((slant_delay_m(1000.0, 0.3).1[1] - fd).abs() < 1e-6);
    }
}

//! The U.S. Standard Atmosphere 1976 up to 86 km, with an exponential
//! extension above it (drag there is negligible for a launcher).

/// Standard sea-level pressure, Pa (US 1976).
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;
/// Specific gas constant of dry air, J/(kg·K) (US 1976: R*/M0).
const R_AIR: f64 = 287.053;
/// Heat capacity ratio of air.
const GAMMA_AIR: f64 = 1.4;
/// g0·M0/R* of US 1976, K/km: the hydrostatic constant in km units.
const GMR_K_PER_KM: f64 = 34.163_195;
/// Effective Earth radius of US 1976 for geopotential height, km.
const R0_KM: f64 = 6_356.766;
/// Scale height of the exponential extension above 86 km, km.
const UPPER_SCALE_HEIGHT_KM: f64 = 6.5;

/// Layer bases of US 1976: geopotential height (km), lapse rate (K/km),
/// base temperature (K), base pressure (Pa) — NOAA-S/T 76-1562, table 4.
const LAYERS: [(f64, f64, f64, f64); 7] = [
    (0.0, -6.5, 288.15, 101_325.0),
    (11.0, 0.0, 216.65, 22_632.06),
    (20.0, 1.0, 216.65, 5_474.889),
    (32.0, 2.8, 228.65, 868.018_7),
    (47.0, 0.0, 270.65, 110.906_3),
    (51.0, -2.8, 270.65, 66.938_87),
    (71.0, -2.0, 214.65, 3.956_420),
];
/// Geopotential height of the model's top (86 km geometric), km.
const TOP_KM: f64 = 84.852;

/// Air at one height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m³.
    pub density_kgpm3: f64,
    /// Speed of sound, m/s.
    pub sound_mps: f64,
}

fn layer_state(h_km: f64) -> (f64, f64) {
    let (hb, lapse, tb, pb) = LAYERS
        .iter()
        .rev()
        .find(|l| h_km >= l.0)
        .copied()
        .unwrap_or(LAYERS[0]);
    let t = tb + lapse * (h_km - hb);
    let p = if lapse == 0.0 {
        pb * (-GMR_K_PER_KM * (h_km - hb) / tb).exp()
    } else {
        pb * (tb / t).powf(GMR_K_PER_KM / lapse)
    };
    (t, p)
}

/// Air at a geometric height above the ellipsoid, m (below 0 taken as 0).
pub fn air(alt_m: f64) -> Air {
    let z_km = (alt_m / 1e3).max(0.0);
    let h_km = R0_KM * z_km / (R0_KM + z_km);
    let (t, p) = if h_km <= TOP_KM {
        layer_state(h_km)
    } else {
        let (t_top, p_top) = layer_state(TOP_KM);
        (
            t_top,
            p_top * (-(h_km - TOP_KM) / UPPER_SCALE_HEIGHT_KM).exp(),
        )
    };
    Air {
        pressure_pa: p,
        density_kgpm3: p / (R_AIR * t),
        sound_mps: (GAMMA_AIR * R_AIR * t).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_us1976_values() {
        // NOAA-S/T 76-1562 table I (geometric height): ρ, p, a.
        let cases = [
            (0.0, 1.2250, 101_325.0, 340.29),
            (5_000.0, 0.736_43, 54_048.3, 320.55),
            (11_000.0, 0.364_80, 22_699.9, 295.07),
            (25_000.0, 0.040_084, 2_549.2, 298.39),
            (50_000.0, 1.0269e-3, 79.779, 329.80),
            (80_000.0, 1.8458e-5, 1.052_4, 282.54),
        ];
        for (z, rho, p, a) in cases {
            let air = air(z);
            assert!((air.density_kgpm3 / rho - 1.0).abs() < 2e-3, "{z}: {air:?}");
            assert!((air.pressure_pa / p - 1.0).abs() < 2e-3, "{z}: {air:?}");
            assert!((air.sound_mps - a).abs() < 0.1, "{z}: {air:?}");
        }
    }

    #[test]
    fn density_falls_monotonically_and_stays_positive() {
        let mut last = f64::INFINITY;
        for k in 0..400 {
            let rho = air(k as f64 * 1e3).density_kgpm3;
            assert!(rho > 0.0 && rho < last);
            last = rho;
        }
    }
}

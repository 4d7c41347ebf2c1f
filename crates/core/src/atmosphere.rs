//! The U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562): its layers'
//! formulas up to 86 km; above, its tabulated values to 1000 km (table I),
//! interpolated. A coasting stage at 150–300 km still feels its drag, and a
//! falling one its rise below 120 km.

/// Standard sea-level pressure, Pa (US 1976).
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;
/// Universal gas constant of US 1976, J/(kmol·K).
const R_STAR_J_PER_KMOL_K: f64 = 8_314.32;
/// Specific gas constant of dry air, J/(kg·K) (US 1976: R*/M0).
const R_AIR: f64 = 287.053;
/// Heat capacity ratio of air.
const GAMMA_AIR: f64 = 1.4;
/// g0·M0/R* of US 1976, K/km: the hydrostatic constant in km units.
const GMR_K_PER_KM: f64 = 34.163_195;
/// Effective Earth radius of US 1976 for geopotential height, km.
const R0_KM: f64 = 6_356.766;
/// US 1976 above 86 km, NOAA-S/T 76-1562 table I: geometric height (km),
/// density (kg/m³), pressure (Pa), kinetic temperature (K). Between rows
/// density and pressure are interpolated in their logarithm (exponential
/// over each interval), temperature linearly; above 1000 km the last
/// interval is extended.
const UPPER: [(f64, f64, f64, f64); 25] = [
    (86.0, 6.958e-6, 3.7338e-1, 186.87),
    (90.0, 3.416e-6, 1.8359e-1, 186.87),
    (95.0, 1.393e-6, 7.5966e-2, 188.42),
    (100.0, 5.604e-7, 3.2011e-2, 195.08),
    (110.0, 9.708e-8, 7.1042e-3, 240.0),
    (115.0, 4.289e-8, 4.0096e-3, 300.0),
    (120.0, 2.222e-8, 2.5382e-3, 360.0),
    (130.0, 8.152e-9, 1.2505e-3, 469.27),
    (140.0, 3.831e-9, 7.2028e-4, 559.63),
    (150.0, 2.076e-9, 4.5422e-4, 634.39),
    (160.0, 1.233e-9, 3.0395e-4, 696.29),
    (175.0, 6.339e-10, 1.7936e-4, 769.81),
    (180.0, 5.194e-10, 1.5271e-4, 787.6),
    (200.0, 2.541e-10, 8.4736e-5, 854.56),
    (250.0, 6.073e-11, 2.4767e-5, 941.33),
    (300.0, 1.916e-11, 8.7704e-6, 976.01),
    (350.0, 7.014e-12, 3.4498e-6, 990.06),
    (400.0, 2.803e-12, 1.4518e-6, 995.83),
    (450.0, 1.184e-12, 6.4468e-7, 998.22),
    (500.0, 5.215e-13, 3.0236e-7, 999.24),
    (600.0, 1.137e-13, 8.2130e-8, 999.85),
    (700.0, 3.070e-14, 3.1908e-8, 999.97),
    (800.0, 1.136e-14, 1.7036e-8, 999.99),
    (900.0, 5.759e-15, 1.0873e-8, 1000.0),
    (1000.0, 3.561e-15, 7.5138e-9, 1000.0),
];
/// Mean molecular weight at and below 86 km, kg/kmol (US 1976).
const M0_KG_PER_KMOL: f64 = 28.9644;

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
    if h_km > TOP_KM {
        return upper_air(z_km);
    }
    let (t, p) = layer_state(h_km);
    Air {
        pressure_pa: p,
        density_kgpm3: p / (R_AIR * t),
        sound_mps: (GAMMA_AIR * R_AIR * t).sqrt(),
    }
}

/// Air above 86 km from [`UPPER`]. The speed of sound is that of the
/// mixed air's γ and M₀ at the kinetic temperature: above 86 km the gas
/// dissociates and the standard gives no sound speed; nothing flies there
/// on aerodynamics.
fn upper_air(z_km: f64) -> Air {
    let i = UPPER
        .windows(2)
        .position(|w| z_km < w[1].0)
        .unwrap_or(UPPER.len() - 2);
    let ((z0, rho0, p0, t0), (z1, rho1, p1, t1)) = (UPPER[i], UPPER[i + 1]);
    let s = (z_km - z0) / (z1 - z0);
    let log_mix = |a: f64, b: f64| a * (b / a).powf(s);
    let t = t0 + (t1 - t0) * s;
    Air {
        pressure_pa: log_mix(p0, p1),
        density_kgpm3: log_mix(rho0, rho1),
        sound_mps: (GAMMA_AIR * R_STAR_J_PER_KMOL_K / M0_KG_PER_KMOL * t).sqrt(),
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

    /// Table I between the rows [`UPPER`] keeps (its values at 93–190 km):
    /// the log-linear interpolation is within 3 %.
    #[test]
    fn upper_air_between_the_rows_is_the_standards() {
        let printed = [
            (93e3, 1.9997e-6),
            (107e3, 1.6426e-7),
            (114e3, 4.9752e-8),
            (121e3, 1.9768e-8),
            (128e3, 9.7173e-9),
            (135e3, 5.4652e-9),
            (142e3, 3.3580e-9),
            (170e3, 7.8155e-10),
            (190e3, 3.5808e-10),
        ];
        for (z, rho) in printed {
            let got = air(z).density_kgpm3;
            assert!(
                (got / rho - 1.0).abs() < 0.03,
                "{z} m: {got:e} against {rho:e}"
            );
        }
    }

    /// The layers' formulas and the table are two parts of the standard:
    /// at 86 km they give the same air.
    #[test]
    fn the_formulas_meet_the_table_at_86_km() {
        let (t, p) = layer_state(TOP_KM);
        let (_, rho_top, p_top, t_top) = UPPER[0];
        assert!((p / p_top - 1.0).abs() < 1e-4, "{p} Pa");
        assert!((p / (R_AIR * t) / rho_top - 1.0).abs() < 1e-3);
        // The formulas' temperature is the molecular-scale one, the table's
        // the kinetic one: at 86 km they differ by M₀/M − 1 = 4.2e-4.
        assert!((t / t_top - 1.000_421).abs() < 5e-5, "{t} K");
        let below = air(85_999.0);
        let above = air(86_001.0);
        assert!((above.density_kgpm3 / below.density_kgpm3 - 1.0).abs() < 1e-3);
    }

    #[test]
    fn density_falls_monotonically_and_stays_positive() {
        let mut last = f64::INFINITY;
        for k in 0..1200 {
            let rho = air(k as f64 * 1e3).density_kgpm3;
            assert!(rho > 0.0 && rho < last);
            last = rho;
        }
    }
}

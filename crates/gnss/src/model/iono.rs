//! Ionospheric delay: the GPS broadcast (Klobuchar) model, faded with the
//! receiver's altitude for a vehicle climbing through the ionosphere.
//!
//! Klobuchar: IS-GPS-200N, 20.3.3.5.2.5 (figure 20-4). Its thin shell at
//! 350 km stands for the whole electron column. A receiver at altitude h only
//! sees the electrons above it. We take the vertical profile as a Chapman
//! layer with peak height [`PEAK_HEIGHT_M`] and scale height
//! [`SCALE_HEIGHT_M`]: N(h) ∝ exp(1 − z − e^(−z)), z = (h − h_m)/H, whose
//! integral above h has the closed form 1 − exp(−e^(−z)) of the total. The
//! delay is multiplied by that fraction (normalised to 1 at h = 0), so it is
//! the full Klobuchar value on the ground, 63 % at the peak and fades to
//! nothing a few scale heights above it. The plasmasphere (typically
//! 10–20 % of TEC, above 1000 km) is ignored.

use crate::nav::Klobuchar;

/// Height of the Chapman layer's peak, m (the Klobuchar shell height,
/// IS-GPS-200N 20.3.3.5.2.5).
pub const PEAK_HEIGHT_M: f64 = 350.0e3;
/// Chapman scale height, m (a typical F2-layer value, e.g. Davies,
/// "Ionospheric Radio", 1990, ch. 3: 50–70 km).
pub const SCALE_HEIGHT_M: f64 = 60.0e3;
/// GPS L1 frequency, Hz (IS-GPS-200N, 3.3.1.1).
pub const GPS_L1_HZ: f64 = 1575.42e6;
/// IS-GPS-200's value of π for semicircle conversions (20.3.3.5.2.5).
#[allow(clippy::approx_constant)] // the ICD fixes this truncated value
const GPS_PI: f64 = 3.141_592_653_589_8;

/// Fraction of the vertical electron content above altitude `h_m`, and its
/// derivative with respect to `h_m` (1/m).
pub fn fraction_above(h_m: f64) -> (f64, f64) {
    let g = |h: f64| {
        let e = (-(h - PEAK_HEIGHT_M) / SCALE_HEIGHT_M).exp();
        (1.0 - (-e).exp(), -(-e).exp() * e / SCALE_HEIGHT_M)
    };
    let (f0, _) = g(0.0);
    let (f, df) = g(h_m);
    (f / f0, df / f0)
}

/// Klobuchar L1 group delay for a ground user, s: receiver geodetic
/// latitude and longitude (rad), satellite elevation and azimuth (rad), and
/// GPS seconds of day. Negative elevations are taken as 0.
pub fn klobuchar_delay_s(
    k: &Klobuchar,
    lat_rad: f64,
    lon_rad: f64,
    el_rad: f64,
    az_rad: f64,
    tow_s: f64,
) -> f64 {
    let e = el_rad.max(0.0) / GPS_PI;
    let (phi_u, lam_u) = (lat_rad / GPS_PI, lon_rad / GPS_PI);
    let psi = 0.0137 / (e + 0.11) - 0.022;
    let phi_i = (phi_u + psi * az_rad.cos()).clamp(-0.416, 0.416);
    let lam_i = lam_u + psi * az_rad.sin() / (phi_i * GPS_PI).cos();
    let phi_m = phi_i + 0.064 * ((lam_i - 1.617) * GPS_PI).cos();
    let t = (4.32e4 * lam_i + tow_s).rem_euclid(86_400.0);
    let f = 1.0 + 16.0 * (0.53 - e).powi(3);
    let poly = |c: &[f64; 4]| c[0] + phi_m * (c[1] + phi_m * (c[2] + phi_m * c[3]));
    let amp = poly(&k.alpha).max(0.0);
    let per = poly(&k.beta).max(72_000.0);
    let x = 2.0 * GPS_PI * (t - 50_400.0) / per;
    if x.abs() < 1.57 {
        f * (5.0e-9 + amp * (1.0 - x * x / 2.0 + x.powi(4) / 24.0))
    } else {
        f * 5.0e-9
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn chapman_fraction_closed_form() {
        let (f0, _) = fraction_above(0.0);
        assert!((f0 - 1.0).abs() < 1e-15);
        // At the peak, z = 0: 1 − e^(−1).
        let (fp, _) = fraction_above(PEAK_HEIGHT_M);
        assert!((fp - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
        assert!(fraction_above(1500e3).0 < 1e-6);
        // Derivative against a central difference.
        for h in [100e3, 300e3, 500e3] {
            let fd = (fraction_above(h + 1.0).0 - fraction_above(h - 1.0).0) / 2.0;
            assert!((fraction_above(h).1 - fd).abs() < 1e-12);
        }
    }

    /// Night-time floor: with x outside ±1.57 the delay is F · 5 ns; at
    /// zenith F = 1 + 16 (0.53 − 0.5)³.
    #[test]
    fn night_floor_at_zenith() {
        let k = Klobuchar {
            alpha: [1e-8; 4],
            beta: [72_000.0, 0.0, 0.0, 0.0],
        };
        let d = klobuchar_delay_s(&k, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        let f = 1.0 + 16.0 * 0.03f64.powi(3);
        assert!((d - f * 5e-9).abs() < 1e-18, "{d}");
    }

    /// The published daytime case of Ovstedal's Klobuchar programs in the
    /// NGS GPS Toolbox (https://www.ngs.noaa.gov/gps-toolbox/ovstedal.htm):
    /// user at 40° N, 260° E, satellite at azimuth 210°, elevation 20°,
    /// 593 100 s of the GPS week; L1 delay 23.784 m.
    #[test]
    fn the_gps_toolbox_daytime_case() {
        let k = Klobuchar {
            alpha: [0.382e-7, 0.149e-7, -0.179e-6, 0.0],
            beta: [0.143e6, 0.0, -0.328e6, 0.113e6],
        };
        let (lat, lon, az, el) = (0.698_131_701, 4.537_856_06, 3.665_191_43, 0.349_065_85);
        let d = klobuchar_delay_s(&k, lat, lon, el, az, 593_100.0);
        let delay_m = d * ascent_core::earth::SPEED_OF_LIGHT_MPS;
        assert!((delay_m - 23.784).abs() < 1e-3, "{delay_m} m");
    }
}

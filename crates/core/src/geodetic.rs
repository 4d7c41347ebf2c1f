//! Geodetic latitude, longitude and height ↔ Earth-centred Earth-fixed (ECEF).

use crate::earth::Ellipsoid;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A geodetic position on a reference ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Geodetic {
    /// Geodetic latitude, rad, positive north.
    pub lat_rad: f64,
    /// Longitude, rad, positive east.
    pub lon_rad: f64,
    /// Height above the ellipsoid, m.
    pub alt_m: f64,
}

impl Geodetic {
    /// From degrees and metres, as station files and scenarios give them.
    pub fn from_degrees(lat_deg: f64, lon_deg: f64, alt_m: f64) -> Self {
        Self {
            lat_rad: lat_deg.to_radians(),
            lon_rad: lon_deg.to_radians(),
            alt_m,
        }
    }

    /// ECEF position, m (the closed-form forward transform).
    pub fn to_ecef(&self, ell: &Ellipsoid) -> Vector3<f64> {
        let n = ell.prime_vertical_radius_m(self.lat_rad);
        let (sl, cl) = self.lat_rad.sin_cos();
        let (so, co) = self.lon_rad.sin_cos();
        Vector3::new(
            (n + self.alt_m) * cl * co,
            (n + self.alt_m) * cl * so,
            (n * (1.0 - ell.e2()) + self.alt_m) * sl,
        )
    }

    /// Geodetic coordinates of an ECEF position, by Vermeille's closed form
    /// (J. Geodesy 76, 451–454, 2002), exact outside a few km of the Earth's
    /// centre, which is all that flight and satellite positions need.
    pub fn from_ecef(r_ecef_m: &Vector3<f64>, ell: &Ellipsoid) -> Self {
        let v = Vermeille::of(r_ecef_m, ell);
        Self {
            lat_rad: 2.0 * r_ecef_m.z.atan2(v.d + v.dz),
            lon_rad: r_ecef_m.y.atan2(r_ecef_m.x),
            alt_m: v.alt_m(),
        }
    }

    /// The height alone of [`Geodetic::from_ecef`], to the bit, without its
    /// two arctangents: for the integrators that test the height at every
    /// step (an impact-point flight, the simulated ascent's air).
    pub fn altitude_m(r_ecef_m: &Vector3<f64>, ell: &Ellipsoid) -> f64 {
        Vermeille::of(r_ecef_m, ell).alt_m()
    }
}

/// The quantities of Vermeille's solution that latitude and height share.
struct Vermeille {
    /// k of the paper (dimensionless).
    k: f64,
    /// The first eccentricity squared.
    e2: f64,
    /// Distance of the point from the rotation axis, scaled, m.
    d: f64,
    /// √(d² + z²), m.
    dz: f64,
}

impl Vermeille {
    fn of(r_ecef_m: &Vector3<f64>, ell: &Ellipsoid) -> Self {
        let (x, y, z) = (r_ecef_m.x, r_ecef_m.y, r_ecef_m.z);
        let a2 = ell.a_m * ell.a_m;
        let e2 = ell.e2();
        let e4 = e2 * e2;
        let rho = x.hypot(y);
        let p = rho * rho / a2;
        let q = (1.0 - e2) / a2 * z * z;
        let r = (p + q - e4) / 6.0;
        let s = e4 * p * q / (4.0 * r * r * r);
        let t = (1.0 + s + (s * (2.0 + s)).sqrt()).cbrt();
        let u = r * (1.0 + t + 1.0 / t);
        let v = (u * u + e4 * q).sqrt();
        let w = e2 * (u + v - q) / (2.0 * v);
        let k = (u + v + w * w).sqrt() - w;
        let d = k * rho / (k + e2);
        Self {
            k,
            e2,
            d,
            dz: d.hypot(z),
        }
    }

    fn alt_m(&self) -> f64 {
        (self.k + self.e2 - 1.0) / self.k * self.dz
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth::WGS84;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn equator_and_pole_by_hand() {
        let r = Geodetic::from_degrees(0.0, 0.0, 1000.0).to_ecef(&WGS84);
        assert!((r - Vector3::new(WGS84.a_m + 1000.0, 0.0, 0.0)).norm() < 1e-9);
        let r = Geodetic::from_degrees(0.0, 90.0, 0.0).to_ecef(&WGS84);
        assert!((r - Vector3::new(0.0, WGS84.a_m, 0.0)).norm() < 1e-9);
        let r = Geodetic::from_degrees(90.0, 0.0, -500.0).to_ecef(&WGS84);
        assert!((r - Vector3::new(0.0, 0.0, WGS84.b_m() - 500.0)).norm() < 1e-6);
        let g = Geodetic::from_ecef(&Vector3::new(0.0, 0.0, -(WGS84.b_m() + 25.0)), &WGS84);
        assert!((g.lat_rad + FRAC_PI_2).abs() < 1e-12);
        assert!((g.alt_m - 25.0).abs() < 1e-6);
    }

    /// Classic fixed-point iteration on latitude (Heiskanen & Moritz 5-20),
    /// written here independently of the closed form under test.
    fn latitude_by_iteration(r: &Vector3<f64>) -> (f64, f64) {
        let rho = r.x.hypot(r.y);
        let mut lat = r.z.atan2(rho * (1.0 - WGS84.e2()));
        let mut h = 0.0;
        for _ in 0..50 {
            let n = WGS84.prime_vertical_radius_m(lat);
            h = rho / lat.cos() - n;
            lat = r.z.atan2(rho * (1.0 - WGS84.e2() * n / (n + h)));
        }
        (lat, h)
    }

    #[test]
    fn closed_form_agrees_with_iteration_at_a_real_station() {
        // ESBC00DNK IGb14 marker, dk_bernese54.CRD (testdata/gnss).
        let r = Vector3::new(3_582_104.730_11, 532_590.215_97, 5_232_755.162_61);
        let g = Geodetic::from_ecef(&r, &WGS84);
        let (lat, h) = latitude_by_iteration(&r);
        assert!((g.lat_rad - lat).abs() < 1e-11);
        assert!((g.alt_m - h).abs() < 1e-4);
        // Esbjerg lies near 55.5° N, 8.46° E, some tens of metres up.
        assert!((g.lat_rad.to_degrees() - 55.49).abs() < 0.01);
        assert!((g.lon_rad.to_degrees() - 8.457).abs() < 0.01);
        assert!(g.alt_m > 0.0 && g.alt_m < 100.0);
    }

    #[test]
    fn round_trip_below_a_millimetre_from_ground_to_geo() {
        for lat_deg in [
            -90.0, -89.999, -60.0, -1e-7, 0.0, 33.3, 45.92, 89.9999, 90.0,
        ] {
            for lon_deg in [-180.0, -63.0, 0.0, 63.34, 179.9] {
                for alt_m in [-1000.0, 0.0, 200e3, 20_200e3, 40_000e3] {
                    let g = Geodetic::from_degrees(lat_deg, lon_deg, alt_m);
                    let r = g.to_ecef(&WGS84);
                    let back = Geodetic::from_ecef(&r, &WGS84);
                    assert!(
                        (back.to_ecef(&WGS84) - r).norm() < 1e-3,
                        "{lat_deg} {lon_deg} {alt_m}"
                    );
                    // The height alone is the same number.
                    let alone = Geodetic::altitude_m(&r, &WGS84);
                    assert_eq!(alone.to_bits(), back.alt_m.to_bits());
                    assert!((alone - alt_m).abs() < 1e-3, "{lat_deg} {lon_deg} {alt_m}");
                }
            }
        }
    }
}

//! The small parts of the sensor simulation on their own: the receiver
//! clock against its Allan coefficients, the Earth-blockage geometry, and
//! the GNSS configuration's defaults and refusals.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::WGS84;
use ascent_sim::sensors::clock::{ClockConfig, ReceiverClock};
use ascent_sim::sensors::visibility::earth_blocks;
use ascent_sim::sensors::GnssSimConfig;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Speed of light, m/s (SI definition).
const C: f64 = 299_792_458.0;

fn variance(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
}

#[test]
fn sensors_gnss_config_defaults_and_refusals() {
    let cfg: GnssSimConfig = toml_like_defaults();
    assert_eq!(cfg, GnssSimConfig::default());
    assert!(cfg.validate().is_ok());
    for bad in [
        GnssSimConfig {
            systems: "GC".into(),
            ..GnssSimConfig::default()
        },
        GnssSimConfig {
            rate_hz: 0.0,
            ..GnssSimConfig::default()
        },
        // Rates no receiver outputs (1e6 Hz had filled gigabytes).
        GnssSimConfig {
            rate_hz: 1e6,
            ..GnssSimConfig::default()
        },
        GnssSimConfig {
            pvt_rate_hz: 1e3,
            ..GnssSimConfig::default()
        },
        GnssSimConfig {
            gross_probability: 1.5,
            ..GnssSimConfig::default()
        },
        GnssSimConfig {
            lock_loss_s: f64::NAN,
            ..GnssSimConfig::default()
        },
    ] {
        assert!(bad.validate().is_err(), "{bad:?}");
    }
}

/// A configuration read from an empty serde map: every field defaulted.
fn toml_like_defaults() -> GnssSimConfig {
    use serde::de::value::{Error, MapDeserializer};
    use serde::Deserialize;
    let empty: Vec<(String, String)> = Vec::new();
    GnssSimConfig::deserialize(MapDeserializer::<_, Error>::new(empty.into_iter())).unwrap()
}

#[test]
fn sensors_gnss_clock_wanders_as_its_allan_coefficients_say() {
    // White frequency noise h0 alone: var(bias after T) = c² h0 T / 2;
    // random-walk frequency h−2 alone: var(drift after T) = c² 2π² h−2 T.
    let t_end = 100.0;
    let var = |cfg: ClockConfig, drift: bool| {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let x: Vec<f64> = (0..4000)
            .map(|_| {
                let mut c = ReceiverClock::new(&cfg, 0.0);
                for k in 1..=100 {
                    c.advance_to(k as f64 * t_end / 100.0, &mut rng);
                }
                if drift {
                    c.drift_mps()
                } else {
                    c.bias_m() - cfg.initial_bias_m
                }
            })
            .collect();
        variance(&x)
    };
    let zero = ClockConfig {
        initial_drift_mps: 0.0,
        h0_s: 0.0,
        h_minus2_per_s: 0.0,
        ..ClockConfig::default()
    };
    let white = var(
        ClockConfig {
            h0_s: 2e-19,
            ..zero
        },
        false,
    );
    let expect = C * C * 2e-19 * t_end / 2.0;
    assert!((white / expect - 1.0).abs() < 0.1, "{white} vs {expect}");
    let rw = var(
        ClockConfig {
            h_minus2_per_s: 2e-20,
            ..zero
        },
        true,
    );
    let expect = C * C * 2.0 * std::f64::consts::PI.powi(2) * 2e-20 * t_end;
    assert!((rw / expect - 1.0).abs() < 0.1, "{rw} vs {expect}");
}

#[test]
fn sensors_gnss_blockage_geometry() {
    let r = WGS84.a_m + 200e3;
    let ant = Vector3::new(r, 0.0, 0.0);
    let far = 26.0e6;
    assert!(earth_blocks(&ant, &Vector3::new(-far, 0.0, 0.0), 100e3));
    assert!(!earth_blocks(&ant, &Vector3::new(far, 0.0, 0.0), 100e3));
    // Dipping below the horizon from 200 km: tangent height r cos(dip) − a:
    // 11° → 79 km (blocked), 5° → 175 km (clear).
    let dip = |deg: f64| {
        let (s, c) = deg.to_radians().sin_cos();
        ant + Vector3::new(-s, c, 0.0) * far
    };
    assert!(earth_blocks(&ant, &dip(11.0), 100e3));
    assert!(!earth_blocks(&ant, &dip(5.0), 100e3));
    // Below the layer, anything under the horizon is blocked.
    let low = Vector3::new(WGS84.a_m + 50e3, 0.0, 0.0);
    let (s, c) = 1f64.to_radians().sin_cos();
    assert!(earth_blocks(
        &low,
        &(low + Vector3::new(-s, c, 0.0) * far),
        100e3
    ));
    assert!(!earth_blocks(
        &low,
        &(low + Vector3::new(s, c, 0.0) * far),
        100e3
    ));
}

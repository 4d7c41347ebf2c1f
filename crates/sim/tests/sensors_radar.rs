//! The radar simulation against an independent two-way light-time solution
//! written here in an inertial frame: noise statistics, visibility, dropouts,
//! time-tag faults, gross-error counts, range bias, order and determinism.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::sensors_common as common;
use common::{assert_noise, flight, stats, C};

use ascent_core::earth::WGS84;
use ascent_core::geodetic::Geodetic;
use ascent_radar::measurement::RadarMeasurement;
use ascent_radar::station::{Measures, Station};
use ascent_sim::sensors::{simulate_radar, Dropout, RadarSimConfig, TimeTagFault};
use ascent_track::{Measurement, Payload};
use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

/// Earth rotation rate, rad/s (WGS-84).
const OMEGA: f64 = 7.292_115e-5;

fn station(name: &str, lat: f64, lon: f64, min_el_deg: f64) -> Station {
    Station {
        name: name.into(),
        lat_deg: lat,
        lon_deg: lon,
        alt_m: 300.0,
        measures: Measures::ALL,
        sigma_range_m: 20.0,
        sigma_az_rad: 3e-4,
        sigma_el_rad: 3e-4,
        min_el_deg,
        max_range_m: None,
        rate_hz: 1.0,
        ..Station::new(name, lat, lon, 300.0)
    }
}

/// Three stations along the ground track: one at the pad, one downrange
/// with a range limit and a true range bias, one far downrange measuring
/// angles only at 2 Hz.
fn stations() -> Vec<Station> {
    let krg = Station {
        max_range_m: Some(1_200e3),
        range_bias_m: Some(50.0),
        ..station("KRG", 49.8, 73.1, 5.0)
    };
    let brn = Station {
        measures: Measures::parse("az+el").unwrap(),
        rate_hz: 2.0,
        ..station("BRN", 53.3, 83.7, 2.0)
    };
    vec![station("BKN", 45.96, 63.31, 0.0), krg, brn]
}

fn config() -> RadarSimConfig {
    RadarSimConfig {
        gross_probability: 0.03,
        dropouts: vec![Dropout {
            station: "KRG".into(),
            from_s: 300.0,
            to_s: 360.0,
        }],
        time_tag_faults: vec![TimeTagFault {
            station: "BKN".into(),
            t_s: 199.5,
            error_s: 1.0,
            duration_s: 5.0,
        }],
        ..RadarSimConfig::default()
    }
}

fn run(cfg: &RadarSimConfig, seed: u64) -> Vec<Measurement> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    simulate_radar(&flight().truth, &stations(), cfg, &mut rng)
}

fn main_run() -> &'static Vec<Measurement> {
    static M: OnceLock<Vec<Measurement>> = OnceLock::new();
    M.get_or_init(|| run(&config(), 21))
}

fn rz(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Independent two-way range (unbiased), azimuth and elevation for a
/// reception at `t_s`, in the inertial frame whose axes are the ECEF axes
/// at reception: downlink |P(t_R − τd) − S| = c τd, uplink
/// |P(t_B) − S(t_B − τu)| = c τu, with X(t) = Rz(ω (t − t_R)) X_ecef(t).
fn independent(st: &Station, t_s: f64) -> Option<[f64; 3]> {
    let truth = &flight().truth;
    let g = Geodetic::from_degrees(st.lat_deg, st.lon_deg, st.alt_m);
    let s = g.to_ecef(&WGS84);
    let p = |tau: f64| Some(rz(-OMEGA * tau) * truth.state_at_s(t_s - tau).ok()?.r_ecef_m);
    let mut down = 0.0;
    for _ in 0..30 {
        down = (p(down)? - s).norm() / C;
    }
    let pb = p(down)?;
    let mut up = 0.0;
    for _ in 0..30 {
        up = (pb - rz(-OMEGA * (down + up)) * s).norm() / C;
    }
    let los = pb - s;
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    let east = Vector3::new(-so, co, 0.0);
    let north = Vector3::new(-sl * co, -sl * so, cl);
    let upv = Vector3::new(cl * co, cl * so, sl);
    let az = los.dot(&east).atan2(los.dot(&north)).rem_euclid(TAU);
    let el = (los.dot(&upv) / los.norm()).asin();
    Some([0.5 * C * (down + up), az, el])
}

fn radar(m: &Measurement) -> &RadarMeasurement {
    match &m.payload {
        Payload::Radar(r) => r,
        _ => panic!("not a radar measurement"),
    }
}

fn station_of(name: &str) -> Station {
    stations().into_iter().find(|s| s.name == name).unwrap()
}

/// Residuals measured − independent truth at the true time `t_s`, in σ of
/// the station (range bias removed when the config adds it).
fn normalised_residuals(m: &RadarMeasurement, t_s: f64, cfg: &RadarSimConfig) -> [Option<f64>; 3] {
    let st = station_of(&m.station);
    let exact = independent(&st, t_s).unwrap();
    let bias = if cfg.range_bias {
        st.range_bias_m.unwrap_or(0.0)
    } else {
        0.0
    };
    let wrap = |d: f64| (d + PI).rem_euclid(TAU) - PI;
    [
        m.range_m.map(|r| (r - bias - exact[0]) / st.sigma_range_m),
        m.az_rad.map(|a| wrap(a - exact[1]) / st.sigma_az_rad),
        m.el_rad.map(|e| (e - exact[2]) / st.sigma_el_rad),
    ]
}

fn is_tag_fault(m: &RadarMeasurement, t_tag: f64) -> bool {
    m.station == "BKN" && (200.0..=206.0).contains(&t_tag)
}

#[test]
fn sensors_radar_noise_is_zero_mean_with_the_station_sigma() {
    // Six seeds for enough samples; faults off (they are tested apart).
    let cfg = RadarSimConfig {
        gross_probability: 0.0,
        time_tag_faults: Vec::new(),
        ..config()
    };
    let mut z: [Vec<f64>; 3] = Default::default();
    for seed in 100..106 {
        for m in &run(&cfg, seed) {
            assert_eq!(m.fault, Some(false));
            let t = flight().truth.t_s(m.epoch);
            for (k, r) in normalised_residuals(radar(m), t, &cfg)
                .into_iter()
                .enumerate()
            {
                z[k].extend(r);
            }
        }
    }
    for (k, what) in ["range", "azimuth", "elevation"].iter().enumerate() {
        assert_noise(what, &stats(&z[k]), 1.0);
    }
}

/// The true two-way Doppler: the derivative of the independent two-way
/// range with respect to the reception time (a 5-point stencil, h = 0.05 s).
fn independent_range_rate(st: &Station, t_s: f64) -> Option<f64> {
    const H_S: f64 = 1e-3;
    let r = |k: f64| independent(st, t_s + k * H_S).map(|e| e[0]);
    Some((8.0 * (r(1.0)? - r(-1.0)?) - (r(2.0)? - r(-2.0)?)) / (12.0 * H_S))
}

#[test]
fn sensors_radar_range_rate_is_the_two_way_doppler_with_the_station_sigma() {
    // A Doppler station at the pad: its range-rate, less the true two-way
    // Doppler, is its noise. (Taken as the vehicle's range-rate at
    // reflection, without the two-way factor 1/(1 + ρ̇/c), it was off by
    // 0.48σ on average and 9 % too wide.)
    let mut bkn = station("BKN", 45.96, 63.31, 0.0);
    bkn.measures = Measures::parse("range+range_rate").unwrap();
    bkn.sigma_range_rate_mps = 0.1;
    let cfg = RadarSimConfig {
        gross_probability: 0.0,
        ..RadarSimConfig::default()
    };
    let mut z = Vec::new();
    for seed in 200..207 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let ms = simulate_radar(&flight().truth, std::slice::from_ref(&bkn), &cfg, &mut rng);
        for m in &ms {
            let r = radar(m);
            assert!(r.az_rad.is_none() && r.el_rad.is_none());
            let t = flight().truth.t_s(m.epoch);
            let Some(truth) = independent_range_rate(&bkn, t) else {
                continue; // within 0.1 s of the table's ends
            };
            z.push((r.range_rate_mps.unwrap() - truth) / bkn.sigma_range_rate_mps);
        }
    }
    assert_noise("range-rate", &stats(&z), 1.0);
}

#[test]
fn sensors_radar_sees_only_what_the_geometry_allows() {
    let truth = &flight().truth;
    let mut count = std::collections::BTreeMap::<String, usize>::new();
    for st in stations() {
        let mine: Vec<(f64, bool)> = (main_run().iter())
            .filter(|m| radar(m).station == st.name)
            .map(|m| (truth.t_s(m.epoch), m.fault == Some(true)))
            .collect();
        count.insert(st.name.clone(), mine.len());
        for &(t, fault) in &mine {
            let shifted = fault && st.name == "BKN" && (201.0..=206.0).contains(&t);
            let t_true = if shifted { t - 1.0 } else { t };
            let e = independent(&st, t_true).unwrap();
            assert!(
                e[2] >= st.min_el_deg.to_radians() - 1e-9,
                "{} at {t}: below mask",
                st.name
            );
            assert!(
                st.max_range_m.is_none_or(|r| e[0] <= r + 1e-3),
                "{} beyond range",
                st.name
            );
            assert!(
                !(st.name == "KRG" && (300.0..=360.0).contains(&t)),
                "during the dropout"
            );
        }
        // Every clearly visible sample time outside the dropout is measured.
        let n = (truth.span_s().1 * st.rate_hz) as usize;
        for k in 1..=n {
            let t = k as f64 / st.rate_hz;
            let Some(e) = independent(&st, t) else {
                continue;
            };
            let clear = e[2] > (st.min_el_deg + 0.01).to_radians()
                && st.max_range_m.is_none_or(|r| e[0] < r - 100.0)
                && !(st.name == "KRG" && (300.0..=360.0).contains(&t));
            let tagged = if st.name == "BKN" && (200.0..=205.0).contains(&t) {
                t + 1.0
            } else {
                t
            };
            if clear {
                assert!(
                    mine.iter().any(|&(u, _)| (u - tagged).abs() < 1e-6),
                    "{} at {t}",
                    st.name
                );
            }
        }
        let dropout_edges =
            mine.iter().any(|&(t, _)| t < 300.0) && mine.iter().any(|&(t, _)| t > 360.0);
        assert!(
            st.name != "KRG" || dropout_edges,
            "KRG should track around its dropout"
        );
    }
    eprintln!("measurements per station: {count:?}");
    assert!(count.values().all(|&n| n > 100));
}

#[test]
fn sensors_radar_time_tag_faults_carry_the_true_values_at_the_wrong_time() {
    let truth = &flight().truth;
    let cfg = config();
    let faulty: Vec<&Measurement> = (main_run().iter())
        .filter(|m| radar(m).station == "BKN" && m.fault == Some(true))
        .filter(|m| (201.0..=206.0).contains(&truth.t_s(m.epoch)))
        .collect();
    assert_eq!(faulty.len(), 6, "true times 200..205, tags 201..206");
    for m in faulty {
        let t = truth.t_s(m.epoch);
        let at_true = normalised_residuals(radar(m), t - 1.0, &cfg);
        let at_tag = normalised_residuals(radar(m), t, &cfg);
        let small = at_true.iter().flatten().filter(|z| z.abs() < 5.0).count();
        assert!(small >= 2, "{at_true:?}");
        // A second of flight moves the range by kilometres: hundreds of σ.
        assert!(at_tag[0].unwrap().abs() > 30.0, "{at_tag:?}");
    }
}

#[test]
fn sensors_radar_gross_errors_come_at_the_configured_rate_and_size() {
    let truth = &flight().truth;
    let cfg = config();
    let (mut n, mut gross) = (0usize, 0usize);
    for m in main_run() {
        let r = radar(m);
        let t = truth.t_s(m.epoch);
        if is_tag_fault(r, t) {
            continue;
        }
        n += 1;
        let z: Vec<f64> = normalised_residuals(r, t, &cfg)
            .into_iter()
            .flatten()
            .collect();
        let big = z.iter().filter(|v| v.abs() > 20.0).count();
        if m.fault == Some(true) {
            gross += 1;
            assert_eq!(big, 1, "one component off: {z:?}");
            let k = z.iter().map(|v| v.abs()).fold(0.0, f64::max);
            assert!((25.0..=105.0).contains(&k), "{z:?}");
        } else {
            assert_eq!(big, 0, "{z:?}");
        }
    }
    let p = cfg.gross_probability;
    let expected = p * n as f64;
    let sd = (expected * (1.0 - p)).sqrt();
    eprintln!("radar gross errors: {gross} of {n} (expected {expected:.1} ± {sd:.1})");
    assert!((gross as f64 - expected).abs() < 4.0 * sd);
}

#[test]
fn sensors_radar_range_bias_is_added_only_when_configured() {
    let cfg = RadarSimConfig {
        gross_probability: 0.0,
        range_bias: false,
        ..RadarSimConfig::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let krg = vec![station_of("KRG")];
    let plain = simulate_radar(&flight().truth, &krg, &cfg, &mut rng);
    let biased = run(
        &RadarSimConfig {
            range_bias: true,
            ..cfg.clone()
        },
        5,
    );
    let mean = |ms: &[Measurement]| {
        let z: Vec<f64> = (ms.iter())
            .filter(|m| radar(m).station == "KRG")
            .filter_map(|m| normalised_residuals(radar(m), flight().truth.t_s(m.epoch), &cfg)[0])
            .collect();
        stats(&z).mean * 20.0
    };
    let (a, b) = (mean(&plain), mean(&biased));
    eprintln!("KRG mean range residual: {a:.2} m without, {b:.2} m with the 50 m bias");
    assert!(a.abs() < 3.0 && (b - 50.0).abs() < 3.0);
}

#[test]
fn sensors_radar_is_time_ordered_flagged_and_deterministic_per_seed() {
    let m = main_run();
    assert!(m.windows(2).all(|p| p[0].epoch <= p[1].epoch));
    assert!(m
        .iter()
        .all(|x| x.origin == "sim" && x.fault.is_some() && radar(x).epoch == x.epoch));
    assert!(m
        .iter()
        .enumerate()
        .all(|(i, x)| radar(x).origin.line == i + 1));
    // BRN measures angles only.
    assert!(m
        .iter()
        .filter(|x| radar(x).station == "BRN")
        .all(|x| radar(x).range_m.is_none()));
    assert_eq!(run(&config(), 21), *m);
    assert_ne!(run(&config(), 22), *m);
}

#[test]
fn sensors_radar_config_defaults_and_refusals() {
    use serde::de::value::{Error, MapDeserializer};
    use serde::Deserialize;
    let from = |pairs: Vec<(&str, f64)>| {
        RadarSimConfig::deserialize(MapDeserializer::<_, Error>::new(pairs.into_iter()))
    };
    assert_eq!(from(vec![]).unwrap(), RadarSimConfig::default());
    assert_eq!(
        from(vec![("gross_probability", 0.5)])
            .unwrap()
            .gross_probability,
        0.5
    );
    assert!(
        from(vec![("gross_probabilty", 0.5)]).is_err(),
        "unknown field"
    );
    let st = stations();
    assert!(config().validate(&st).is_ok());
    let mut bad = config();
    bad.dropouts[0].station = "XYZ".into();
    assert!(bad.validate(&st).unwrap_err().to_string().contains("XYZ"));
    let mut bad = config();
    bad.dropouts[0].to_s = 100.0;
    assert!(bad.validate(&st).is_err());
    let bad = RadarSimConfig {
        gross_probability: -0.1,
        ..config()
    };
    assert!(bad.validate(&st).is_err());
    // Unusable settings never panic the simulator.
    let wild = RadarSimConfig {
        gross_probability: f64::NAN,
        gross_min_sigma: 5.0,
        gross_max_sigma: 1.0,
        ..config()
    };
    let _ = run(&wild, 1);
}

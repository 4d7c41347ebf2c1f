//! The GNSS receiver simulation against independent computations: a
//! light-time solution written here in an inertial frame from the precise
//! orbit, an independent elevation and tangent-height check, lock-loss
//! windows, fault counts and the receiver's own solutions against the truth.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::WGS84;
use ascent_core::geodetic::Geodetic;
use ascent_core::nominal::Nominal;
use ascent_gnss::nav::read_nav;
use ascent_gnss::sp3::read_sp3;
use ascent_gnss::{Broadcast, SatId, SatelliteSource, Sp3Source, System};
use ascent_sim::sensors::clock::ClockConfig;
use ascent_sim::sensors::{simulate_gnss, Constellation, GnssSimConfig};
use ascent_track::{GnssMeasurement, Measurement, Payload};
use hifitime::Duration;
use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use crate::sensors_common as common;
use common::{assert_noise, flight, stats, C};

struct World {
    truth: &'static Nominal,
    events_s: Vec<f64>,
    sp3: Sp3Source,
    broadcast: Broadcast,
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata/gnss")
        .join(name)
}

fn world() -> &'static World {
    static W: OnceLock<World> = OnceLock::new();
    W.get_or_init(|| {
        let nav = read_nav(&data("ESBC00DNK_R_20201770000_01D_MN.rnx.gz")).unwrap();
        let broadcast = Broadcast::new(&nav);
        let sp3 = read_sp3(&data("GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz")).unwrap();
        World {
            truth: &flight().truth,
            events_s: flight().staging_s.clone(),
            sp3: Sp3Source::new(&sp3).with_broadcast_extras(&broadcast),
            broadcast,
        }
    })
}

fn run(cfg: &GnssSimConfig, seed: u64) -> Vec<Measurement> {
    let w = world();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let sky = Constellation::new(&w.sp3, &w.broadcast);
    simulate_gnss(w.truth, &sky, cfg, &w.events_s, f64::INFINITY, &mut rng)
}

/// Earth rotation rate, rad/s (IS-GPS-200).
const OMEGA: f64 = 7.292_115_146_7e-5;

fn rz(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// An independent pseudorange (vacuum): the antenna at the true reception
/// instant t − b/c, the light time iterated in the inertial frame whose axes
/// are the ECEF axes at reception, the satellite from the precise orbit.
/// Returns (pr, satellite in reception-time ECEF, antenna position).
fn independent_pr(sat: SatId, t_s: f64, b_m: f64, glo_m: f64) -> (f64, Vector3<f64>, Vector3<f64>) {
    let w = world();
    let t_r = t_s - b_m / C;
    // Before lift-off the vehicle stands on the pad where the table starts.
    let r = w.truth.state_at_s(t_r.max(0.0)).unwrap().r_ecef_m;
    let rx_epoch = w.truth.liftoff() + Duration::from_seconds(t_r);
    let mut tau = 0.07;
    let mut x = Vector3::zeros();
    let mut st = None;
    for _ in 0..20 {
        let s = w
            .sp3
            .sat_state(sat, rx_epoch - Duration::from_seconds(tau))
            .unwrap();
        x = rz(-OMEGA * tau) * s.pos_m;
        tau = (x - r).norm() / C;
        st = Some(s);
    }
    let s = st.unwrap();
    let offset = if sat.system == System::Glonass {
        glo_m
    } else {
        0.0
    };
    (
        (x - r).norm() + b_m - C * (s.clock_s - s.group_delay_s) + offset,
        x,
        r,
    )
}

/// A configuration whose truth the test can rebuild: a clock without noise,
/// vacuum, no receiver solutions, 2 % gross errors.
fn vacuum_cfg() -> GnssSimConfig {
    GnssSimConfig {
        clock: ClockConfig {
            h0_s: 0.0,
            h_minus2_per_s: 0.0,
            ..ClockConfig::default()
        },
        ionosphere: false,
        troposphere: false,
        gross_probability: 0.02,
        pvt_rate_hz: 0.0,
        ..GnssSimConfig::default()
    }
}

fn vacuum_run() -> &'static Vec<Measurement> {
    static M: OnceLock<Vec<Measurement>> = OnceLock::new();
    M.get_or_init(|| run(&vacuum_cfg(), 11))
}

fn default_run() -> &'static Vec<Measurement> {
    static M: OnceLock<Vec<Measurement>> = OnceLock::new();
    M.get_or_init(|| run(&GnssSimConfig::default(), 12))
}

fn clock_at(cfg: &GnssSimConfig, t_s: f64) -> (f64, f64) {
    (
        cfg.clock.initial_bias_m + cfg.clock.initial_drift_mps * t_s,
        cfg.clock.initial_drift_mps,
    )
}

#[test]
fn sensors_gnss_noise_is_zero_mean_with_the_configured_sigma() {
    let cfg = vacuum_cfg();
    let w = world();
    let (mut pr_res, mut prr_res) = (Vec::new(), Vec::new());
    for m in vacuum_run() {
        let t = w.truth.t_s(m.epoch);
        let (b, _) = clock_at(&cfg, t);
        match &m.payload {
            Payload::Gnss(GnssMeasurement::Pseudorange { sat, pr_m }) if m.fault == Some(false) => {
                pr_res.push(pr_m - independent_pr(*sat, t, b, cfg.glonass_offset_m).0);
            }
            Payload::Gnss(GnssMeasurement::PseudorangeRate { sat, prr_mps }) => {
                let h = 0.05;
                let (b1, _) = clock_at(&cfg, t + h);
                let (b0, _) = clock_at(&cfg, t - h);
                let up = independent_pr(*sat, t + h, b1, 0.0).0;
                let down = independent_pr(*sat, t - h, b0, 0.0).0;
                prr_res.push(prr_mps - (up - down) / (2.0 * h));
            }
            _ => {}
        }
    }
    assert_noise("pseudorange", &stats(&pr_res), cfg.pseudorange_sigma_m);
    assert_noise(
        "pseudorange rate",
        &stats(&prr_res),
        cfg.pseudorange_rate_sigma_mps,
    );
}

#[test]
fn sensors_gnss_gross_errors_come_at_the_configured_rate_and_size() {
    let cfg = vacuum_cfg();
    let w = world();
    let (mut n, mut faults) = (0usize, 0usize);
    for m in vacuum_run() {
        let Payload::Gnss(GnssMeasurement::Pseudorange { sat, pr_m }) = &m.payload else {
            assert_eq!(m.fault, Some(false), "only pseudoranges get gross errors");
            continue;
        };
        n += 1;
        if m.fault == Some(true) {
            faults += 1;
            let t = w.truth.t_s(m.epoch);
            let (b, _) = clock_at(&cfg, t);
            let k = (pr_m - independent_pr(*sat, t, b, cfg.glonass_offset_m).0).abs();
            // 30–100 σ plus the noise (σ = 1 m).
            assert!((25.0..=105.0).contains(&k), "gross error of {k} m");
        }
    }
    let p = cfg.gross_probability;
    let expected = p * n as f64;
    let sd = (expected * (1.0 - p)).sqrt();
    eprintln!("gross errors: {faults} of {n} pseudoranges (expected {expected:.1} ± {sd:.1})");
    assert!((faults as f64 - expected).abs() < 4.0 * sd);
}

/// The elevation of `x` from `r` above the ellipsoid's tangent plane, and
/// the geodetic height of the point of the ray nearest the Earth's centre
/// when it lies between them (None when the ray only rises).
fn geometry(r: &Vector3<f64>, x: &Vector3<f64>) -> (f64, Option<f64>) {
    let g = Geodetic::from_ecef(r, &WGS84);
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    let up = Vector3::new(cl * co, cl * so, sl);
    let d = x - r;
    let el = (d.dot(&up) / d.norm()).asin();
    let lambda = -r.dot(&d) / d.norm_squared();
    let grazing = (lambda > 0.0 && lambda < 1.0)
        .then(|| Geodetic::from_ecef(&(r + d * lambda), &WGS84).alt_m);
    (el, grazing)
}

#[test]
fn sensors_gnss_measures_exactly_the_visible_satellites() {
    let cfg = GnssSimConfig::default();
    let w = world();
    let mask = cfg.elevation_mask_deg.to_radians();
    let mut seen: BTreeMap<i64, Vec<SatId>> = BTreeMap::new();
    for m in default_run() {
        if let Payload::Gnss(GnssMeasurement::Pseudorange { sat, .. }) = &m.payload {
            let t = w.truth.t_s(m.epoch);
            seen.entry(t.round() as i64).or_default().push(*sat);
            let (_, x, r) = independent_pr(*sat, t, cfg.clock.initial_bias_m, 0.0);
            let (el, grazing) = geometry(&r, &x);
            assert!(
                el >= mask - 1e-6,
                "{sat} at {t}: elevation {}",
                el.to_degrees()
            );
            assert!(
                grazing.is_none_or(|h| h > 95e3),
                "{sat} at {t}: ray down to {grazing:?} m"
            );
            assert!(w.broadcast.sat_state(*sat, m.epoch).is_ok());
        }
    }
    // Every satellite clearly visible with a broadcast ephemeris is measured.
    let (mut per_sys_min, mut per_sys_max) = ([usize::MAX; 2], [0usize; 2]);
    for (&t, sats) in seen.iter() {
        let epoch = w.truth.liftoff() + Duration::from_seconds(t as f64);
        for sat in w
            .sp3
            .sats()
            .filter(|s| matches!(s.system, System::Gps | System::Glonass))
        {
            let Ok(_) = w.broadcast.sat_state(sat, epoch) else {
                continue;
            };
            let (_, x, r) = independent_pr(sat, t as f64, cfg.clock.initial_bias_m, 0.0);
            let (el, grazing) = geometry(&r, &x);
            if el > mask + 0.01 && grazing.is_none_or(|h| h > 110e3) {
                assert!(
                    sats.contains(&sat),
                    "{sat} visible at {t} s but not measured"
                );
            }
        }
        for (k, system) in [System::Gps, System::Glonass].into_iter().enumerate() {
            let n = sats.iter().filter(|s| s.system == system).count();
            per_sys_min[k] = per_sys_min[k].min(n);
            per_sys_max[k] = per_sys_max[k].max(n);
        }
    }
    eprintln!(
        "in view along the flight: GPS {}–{}, GLONASS {}–{}",
        per_sys_min[0], per_sys_max[0], per_sys_min[1], per_sys_max[1]
    );
    assert!(per_sys_min[0] >= 8 && per_sys_min[1] >= 3);
}

#[test]
fn sensors_gnss_loses_lock_after_staging() {
    let cfg = GnssSimConfig::default();
    let w = world();
    assert_eq!(w.events_s.len(), 2, "strap-on and core separation");
    let times: Vec<f64> = default_run().iter().map(|m| w.truth.t_s(m.epoch)).collect();
    for &e in &w.events_s {
        // Receiver fixes are time-tagged t − b/c (~0.1 ms earlier).
        let inside = times
            .iter()
            .filter(|&&t| t > e + 1e-3 && t < e + cfg.lock_loss_s - 1e-3)
            .count();
        assert_eq!(inside, 0, "measurements during lock loss after {e}");
        assert!(
            times.iter().any(|&t| t < e && t > e - 1.5),
            "none just before {e}"
        );
        let back = e + cfg.lock_loss_s;
        assert!(
            times.iter().any(|&t| t >= back - 1e-3 && t < back + 1.5),
            "none after {back}"
        );
    }
}

#[test]
fn sensors_gnss_receiver_solutions_are_within_metres_of_the_truth() {
    let w = world();
    let (mut pos, mut vel, mut sig) = (Vec::new(), Vec::new(), Vec::new());
    for m in default_run() {
        if let Payload::Gnss(GnssMeasurement::Pvt {
            r_ecef_m,
            v_ecef_mps,
            sigma_pos_m,
            sigma_vel_mps,
            ..
        }) = &m.payload
        {
            let s = w.truth.state_at(m.epoch).unwrap();
            pos.push((r_ecef_m - s.r_ecef_m).norm());
            vel.push((v_ecef_mps - s.v_ecef_mps).norm());
            sig.push((sigma_pos_m.unwrap(), sigma_vel_mps.unwrap()));
        }
    }
    let pct = |v: &mut Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q) as usize]
    };
    let n = pos.len();
    let (p50, p95, pmax) = (pct(&mut pos, 0.5), pct(&mut pos, 0.95), pct(&mut pos, 1.0));
    let (v50, v95) = (pct(&mut vel, 0.5), pct(&mut vel, 0.95));
    eprintln!("receiver solutions: {n}; position error median {p50:.2} m, 95 % {p95:.2} m, max {pmax:.2} m; velocity median {v50:.3} m/s, 95 % {v95:.3} m/s; σ {:?}", sig[n / 2]);
    // 530 s at 1 Hz less 40 s of lock loss.
    assert!(n > 480, "{n}");
    assert!(p50 < 5.0 && p95 < 10.0 && pmax < 30.0);
    assert!(v95 < 0.3);
}

/// The fix covariance is that of the receiver noise: the difference of two
/// consecutive fixes' errors against the truth (the slow broadcast-orbit
/// part cancels) has covariance C₁ + C₂, so its Mahalanobis square has
/// mean 3 for position and for velocity.
#[test]
fn sensors_gnss_fix_covariance_matches_the_noise_of_the_fixes() {
    let w = world();
    let mut fixes = Vec::new();
    for m in default_run() {
        if let Payload::Gnss(GnssMeasurement::Pvt {
            r_ecef_m,
            v_ecef_mps,
            covariance: Some(c),
            ..
        }) = &m.payload
        {
            let s = w.truth.state_at(m.epoch).unwrap();
            fixes.push((
                m.epoch,
                r_ecef_m - s.r_ecef_m,
                v_ecef_mps - s.v_ecef_mps,
                c.clone(),
            ));
        }
    }
    let (mut d2_pos, mut d2_vel, mut n) = (0.0, 0.0, 0.0);
    for pair in fixes.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if (b.0 - a.0).to_seconds() > 1.5 || (b.1 - a.1).norm() > 20.0 {
            continue; // lock loss, or a fix with a gross error in it
        }
        let mahalanobis = |d: nalgebra::Vector3<f64>, c: nalgebra::Matrix3<f64>| {
            (d.transpose() * c.try_inverse().unwrap() * d)[0]
        };
        d2_pos += mahalanobis(b.1 - a.1, a.3.pos_m2 + b.3.pos_m2);
        d2_vel += mahalanobis(b.2 - a.2, a.3.vel_m2ps2 + b.3.vel_m2ps2);
        n += 1.0;
    }
    let (p, v) = (d2_pos / n, d2_vel / n);
    eprintln!("{n} fix pairs: mean Mahalanobis² of the difference: position {p:.2}, velocity {v:.2} (expected 3)");
    assert!(n > 450.0, "{n}");
    assert!(
        (2.6..3.4).contains(&p) && (2.6..3.4).contains(&v),
        "{p} {v}"
    );
}

#[test]
fn sensors_gnss_is_time_ordered_and_deterministic_per_seed() {
    let cfg = GnssSimConfig {
        rate_hz: 0.1,
        pvt_rate_hz: 0.1,
        ..GnssSimConfig::default()
    };
    let a = run(&cfg, 7);
    assert_eq!(a, run(&cfg, 7));
    assert_ne!(a, run(&cfg, 8));
    assert!(a.windows(2).all(|p| p[0].epoch <= p[1].epoch));
    assert!(default_run().windows(2).all(|p| p[0].epoch <= p[1].epoch));
    assert!(a.iter().all(|m| m.origin == "sim" && m.fault.is_some()));
    let gps_only = run(
        &GnssSimConfig {
            systems: "G".into(),
            ..cfg.clone()
        },
        7,
    );
    assert!(gps_only.iter().all(|m| match &m.payload {
        Payload::Gnss(GnssMeasurement::Pseudorange { sat, .. })
        | Payload::Gnss(GnssMeasurement::PseudorangeRate { sat, .. }) => sat.system == System::Gps,
        _ => true,
    }));
    assert!(gps_only
        .iter()
        .any(|m| matches!(m.payload, Payload::Gnss(GnssMeasurement::Pvt { .. }))));
}

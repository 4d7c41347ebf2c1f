//! The instantaneous impact point against two independent answers: the
//! Keplerian conic meeting a sphere in closed form, and a fine-step
//! integration in the rotating frame (Coriolis and centrifugal terms, no
//! inertial frame at all); its σ ellipse against sampling the covariance.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::{Ellipsoid, WGS84};
use ascent_core::frames::LocalFrame;
use ascent_core::geodetic::Geodetic;
use ascent_core::gravity::acceleration_j2;
use ascent_orbit::impact::{impact_point, impact_with_sigma, ImpactWithSigma};
use nalgebra::{Matrix2, Matrix6, Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::f64::consts::{PI, TAU};

/// A non-flattened Earth without J2, rotating: the conic is exact.
const SPHERE: Ellipsoid = Ellipsoid {
    name: "sphere",
    a_m: 6_371_000.0,
    flattening: 0.0,
    j2: 0.0,
    ..WGS84
};

/// A suborbital ECEF state 100 km above 45.9° N 63.3° E, climbing at
/// 20° towards the north-east at 3 km/s (a stage-1 separation's state).
fn suborbital(ell: &Ellipsoid) -> (Vector3<f64>, Vector3<f64>) {
    let site = Geodetic::from_degrees(45.9, 63.3, 100e3);
    let frame = LocalFrame::launch(&site, 50f64.to_radians(), ell);
    let (s, c) = 20f64.to_radians().sin_cos();
    let v_local = Vector3::new(3000.0 * c, 3000.0 * s, 0.0);
    (site.to_ecef(ell), frame.vector_to_ecef(&v_local))
}

/// Surface distance between two geodetic points on a sphere of radius r, m.
fn distance_m(a: &Geodetic, b: &Geodetic, r: f64) -> f64 {
    let (ua, ub) = (
        Geodetic { alt_m: 0.0, ..*a }.to_ecef(&SPHERE),
        Geodetic { alt_m: 0.0, ..*b }.to_ecef(&SPHERE),
    );
    r * ua.angle(&ub)
}

#[test]
fn the_impact_is_where_the_conic_meets_the_sphere() {
    let (r, v) = suborbital(&SPHERE);
    let iip = impact_point(&r, &v, &SPHERE).unwrap();
    // The conic in the inertial frame that is ECEF now.
    let mu = SPHERE.gm_m3ps2;
    let vi = v + SPHERE.omega_ecef_radps().cross(&r);
    let h = r.cross(&vi);
    let e_vec = vi.cross(&h) / mu - r.normalize();
    let e = e_vec.norm();
    let p = h.norm_squared() / mu;
    let (p_hat, q_hat) = (e_vec / e, h.normalize().cross(&(e_vec / e)));
    let nu0 = r.dot(&q_hat).atan2(r.dot(&p_hat)).rem_euclid(TAU);
    // r(ν) = p/(1 + e cos ν) falls to the radius at 2π − acos c.
    let nu1 = TAU - ((p / SPHERE.a_m - 1.0) / e).acos();
    let mean = |nu: f64| {
        let ecc = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (nu / 2.0).tan()).atan();
        let ecc = ecc.rem_euclid(TAU);
        ecc - e * ecc.sin()
    };
    let a = p / (1.0 - e * e);
    let flight_s = (mean(nu1) - mean(nu0)).rem_euclid(TAU) / (mu / (a * a * a)).sqrt();
    let inertial = SPHERE.a_m * (p_hat * nu1.cos() + q_hat * nu1.sin());
    let turn = SPHERE.omega_radps * flight_s;
    let ecef = Vector3::new(
        turn.cos() * inertial.x + turn.sin() * inertial.y,
        -turn.sin() * inertial.x + turn.cos() * inertial.y,
        inertial.z,
    );
    let expected = Geodetic::from_ecef(&ecef, &SPHERE);
    let miss = distance_m(&iip.geodetic, &expected, SPHERE.a_m);
    println!(
        "IIP {:.4}° {:.4}° after {:.2} s; conic {:.2} s, miss {miss:.3} m",
        iip.geodetic.lat_rad.to_degrees(),
        iip.geodetic.lon_rad.to_degrees(),
        iip.flight_s,
        flight_s
    );
    assert!(nu0 > PI / 2.0 && nu0 < nu1, "ascending: ν0 {nu0}");
    assert!(miss < 0.5, "{miss} m");
    assert!((iip.flight_s - flight_s).abs() < 1e-3);
    assert!(iip.flight_s > 300.0 && miss.is_finite());
}

/// The flight of the ECEF state (r, v) over WGS-84 with J2, integrated
/// in the rotating frame (Coriolis and centrifugal terms, and with a
/// ballistic coefficient the drag of air at rest in that frame,
/// −½ρ|v|v/B) by RK4 at 20-ms steps, the crossing interpolated linearly:
/// the impact point in ECEF and the flight time.
fn rotating_frame_flight(
    r: &Vector3<f64>,
    v: &Vector3<f64>,
    ballistic_kgpm2: Option<f64>,
) -> (Vector3<f64>, f64) {
    let w = WGS84.omega_ecef_radps();
    let height =
        |x: &Vector6<f64>| Geodetic::from_ecef(&x.fixed_rows::<3>(0).into_owned(), &WGS84).alt_m;
    let f = |x: &Vector6<f64>| {
        let (r, v) = (
            x.fixed_rows::<3>(0).into_owned(),
            x.fixed_rows::<3>(3).into_owned(),
        );
        let drag = ballistic_kgpm2.map_or(0.0, |b| {
            0.5 * ascent_core::atmosphere::air(height(x)).density_kgpm3 * v.norm() / b
        });
        let a = acceleration_j2(&r, &WGS84) - 2.0 * w.cross(&v) - w.cross(&w.cross(&r)) - v * drag;
        Vector6::new(v.x, v.y, v.z, a.x, a.y, a.z)
    };
    let h = 0.02;
    let mut x = Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z);
    let mut t = 0.0;
    loop {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        let next = x + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
        if height(&next) <= 0.0 {
            let s = height(&x) / (height(&x) - height(&next));
            let at = (x + (next - x) * s).fixed_rows::<3>(0).into_owned();
            let ground = Geodetic {
                alt_m: 0.0,
                ..Geodetic::from_ecef(&at, &WGS84)
            };
            return (ground.to_ecef(&WGS84), t + s * h);
        }
        x = next;
        t += h;
    }
}

/// The same flight over WGS-84 with J2, against the rotating-frame
/// integration.
#[test]
fn the_impact_agrees_with_a_rotating_frame_integration() {
    let (r, v) = suborbital(&WGS84);
    let iip = impact_point(&r, &v, &WGS84).unwrap();
    let (expected, flight_s) = rotating_frame_flight(&r, &v, None);
    let miss = (iip.r_ecef_m - expected).norm();
    println!(
        "IIP after {:.3} s vs {flight_s:.3} s: {miss:.3} m apart",
        iip.flight_s
    );
    assert!(miss < 1.0, "{miss} m");
    assert!((iip.flight_s - flight_s).abs() < 1e-3);
}

#[test]
fn the_sigma_ellipse_is_that_of_sampled_states() {
    let (r, v) = suborbital(&WGS84);
    let sigmas = [150.0, 150.0, 150.0, 2.0, 2.0, 2.0];
    let p = Matrix6::from_diagonal(&Vector6::from_column_slice(&sigmas).map(|s| s * s));
    let with = impact_with_sigma(&r, &v, &p, &WGS84).unwrap();
    let frame = LocalFrame::station(&with.point.geodetic, &WGS84);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n = 3000;
    let mut cov = Matrix2::zeros();
    for _ in 0..n {
        let d: Vector6<f64> = Vector6::from_fn(|i, _| {
            sigmas[i] * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng)
        });
        let hit = impact_point(
            &(r + d.fixed_rows::<3>(0)),
            &(v + d.fixed_rows::<3>(3)),
            &WGS84,
        )
        .unwrap();
        let local = frame.vector_from_ecef(&(hit.r_ecef_m - with.point.r_ecef_m));
        let ne = nalgebra::Vector2::new(local.x, local.z);
        cov += ne * ne.transpose() / n as f64;
    }
    let (major, minor, azimuth) = with.ellipse();
    println!(
        "σ ellipse {major:.0} × {minor:.0} m at {:.1}°; sampled σN {:.0} σE {:.0}, linear {:.0} {:.0}",
        azimuth.to_degrees(),
        cov[(0, 0)].sqrt(),
        cov[(1, 1)].sqrt(),
        with.cov_ne_m2[(0, 0)].sqrt(),
        with.cov_ne_m2[(1, 1)].sqrt(),
    );
    for k in 0..2 {
        let ratio = cov[(k, k)] / with.cov_ne_m2[(k, k)];
        assert!((0.9..1.1).contains(&ratio), "axis {k}: {ratio}");
    }
    let rho = |c: &Matrix2<f64>| c[(0, 1)] / (c[(0, 0)] * c[(1, 1)]).sqrt();
    assert!((rho(&cov) - rho(&with.cov_ne_m2)).abs() < 0.05);
    // Along the flight (azimuth 50°), the downrange spread dominates.
    assert!(major > 1.5 * minor && (azimuth.to_degrees() - 50.0).abs() < 15.0);
}

#[test]
fn an_orbit_has_no_impact_and_a_grounded_state_impacts_where_it_is() {
    let r0 = WGS84.a_m + 200e3;
    let v_circular = (WGS84.gm_m3ps2 / r0).sqrt();
    let r = Vector3::new(r0, 0.0, 0.0);
    let v = Vector3::new(0.0, v_circular - WGS84.omega_radps * r0, 0.0);
    assert!(impact_point(&r, &v, &WGS84).is_none());
    // 3 % short of circular, the perigee is under the surface: it comes
    // down, a long way on.
    let short = Vector3::new(0.0, 0.97 * v_circular - WGS84.omega_radps * r0, 0.0);
    let hit = impact_point(&r, &short, &WGS84).unwrap();
    assert!(hit.flight_s > 600.0, "{}", hit.flight_s);
    let pad = Geodetic::from_degrees(45.9, 63.3, -1.0).to_ecef(&WGS84);
    let hit = impact_point(&pad, &Vector3::zeros(), &WGS84).unwrap();
    assert_eq!(hit.flight_s, 0.0);
    assert!((hit.geodetic.lat_rad.to_degrees() - 45.9).abs() < 1e-9);
}

#[test]
fn the_ellipse_of_a_covariance_by_hand() {
    let of = |c: Matrix2<f64>| {
        ImpactWithSigma {
            point: impact_point(
                &Vector3::new(WGS84.a_m, 0.0, 0.0),
                &Vector3::zeros(),
                &WGS84,
            )
            .unwrap(),
            cov_ne_m2: c,
        }
        .ellipse()
    };
    let (a, b, az) = of(Matrix2::new(4.0, 0.0, 0.0, 1.0));
    assert!((a - 2.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12 && az.abs() < 1e-12);
    let (a, b, az) = of(Matrix2::new(1.0, 0.0, 0.0, 9.0));
    assert!((a - 3.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12);
    assert!((az - PI / 2.0).abs() < 1e-12, "east: {az}");
    // Equal variances with a positive correlation: the major axis at 45°.
    let (a, b, az) = of(Matrix2::new(2.0, 1.0, 1.0, 2.0));
    assert!((a - 3f64.sqrt()).abs() < 1e-12 && (b - 1.0).abs() < 1e-12);
    assert!((az - PI / 4.0).abs() < 1e-12);
}

/// With drag: the flight of a stage-1 separation's state (the one above,
/// 100 km up at 3 km/s) and of one low in the air (30 km, 1.2 km/s, as
/// at 70 s of flight), against the rotating-frame integration with drag.
/// Drag shortens the flight; a ballistic coefficient so large that drag
/// vanishes gives the vacuum answer.
#[test]
fn the_impact_with_drag_agrees_with_a_rotating_frame_integration() {
    use ascent_orbit::impact::{impact_point_with, Ballistic};
    let b_kgpm2 = 650.0;
    let low = {
        let site = Geodetic::from_degrees(46.2, 63.8, 30e3);
        let frame = LocalFrame::launch(&site, 50f64.to_radians(), &WGS84);
        let (s, c) = 35f64.to_radians().sin_cos();
        let v = frame.vector_to_ecef(&Vector3::new(1200.0 * c, 1200.0 * s, 0.0));
        (site.to_ecef(&WGS84), v)
    };
    let drag = Ballistic {
        ballistic_kgpm2: Some(b_kgpm2),
    };
    for (r, v) in [suborbital(&WGS84), low] {
        let iip = impact_point_with(&r, &v, &WGS84, &drag).unwrap();
        let (expected, flight_s) = rotating_frame_flight(&r, &v, Some(b_kgpm2));
        let miss = (iip.r_ecef_m - expected).norm();
        let vacuum = impact_point(&r, &v, &WGS84).unwrap();
        let shortened = (vacuum.r_ecef_m - iip.r_ecef_m).norm();
        println!(
            "with drag: {miss:.2} m and {:.3} s from the rotating-frame answer; {shortened:.0} m short of the vacuum IIP",
            (iip.flight_s - flight_s).abs()
        );
        assert!(miss < 1.0, "{miss} m");
        assert!((iip.flight_s - flight_s).abs() < 0.01);
        assert!(shortened > 1e3, "{shortened} m");
        let thin = Ballistic {
            ballistic_kgpm2: Some(1e15),
        };
        let same = impact_point_with(&r, &v, &WGS84, &thin).unwrap();
        assert!((same.r_ecef_m - vacuum.r_ecef_m).norm() < 1.0);
    }
}

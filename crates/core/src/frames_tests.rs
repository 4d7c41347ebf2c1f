use super::*;
use crate::earth::WGS84;
use hifitime::{Duration, Epoch};

fn liftoff() -> Epoch {
    Epoch::from_gregorian_utc(1998, 1, 29, 16, 33, 42, 0)
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

#[test]
fn station_frame_at_equator_by_hand() {
    // At (0°, 0°): north = +Z, up = +X, east = +Y of ECEF.
    let site = Geodetic::from_degrees(0.0, 0.0, 0.0);
    let skip = LocalFrame::station(&site, &WGS84);
    let r = skip.position_from_ecef(&Vector3::new(WGS84.a_m + 3.0, 2.0, 1.0));
    assert!(close(&r, &Vector3::new(1.0, 3.0, 2.0), 1e-9), "{r}");
}

#[test]
fn launch_frame_axes_by_hand() {
    // At (0°, 0°) aiming east: X = east = +Y_ecef, Y = up = +X_ecef,
    // Z = X × Y = south = −Z_ecef.
    let site = Geodetic::from_degrees(0.0, 0.0, 0.0);
    let ssk = LocalFrame::launch(&site, 90f64.to_radians(), &WGS84);
    let m = ssk.local_from_ecef();
    let expected = Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0);
    assert!((m - expected).abs().max() < 1e-15, "{m}");
}

#[test]
fn frames_are_right_handed_rotations_and_round_trip() {
    for (lat, lon, az) in [
        (45.92, 63.34, 62.0),
        (-33.0, -70.0, 190.0),
        (89.99, 10.0, 359.0),
    ] {
        let site = Geodetic::from_degrees(lat, lon, 100.0);
        let f = LocalFrame::launch(&site, f64::to_radians(az), &WGS84);
        let m = f.local_from_ecef();
        assert!((m * m.transpose() - Matrix3::identity()).abs().max() < 1e-14);
        assert!((m.determinant() - 1.0).abs() < 1e-14);
        let r = Vector3::new(1.2e6, -3.4e6, 5.6e6);
        assert!(close(
            &f.position_to_ecef(&f.position_from_ecef(&r)),
            &r,
            1e-8
        ));
    }
}

#[test]
fn nssk_equals_ssk_at_liftoff() {
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
        azimuth_rad: 62f64.to_radians(),
        liftoff: liftoff(),
    };
    let m = site.nssk(&WGS84).nssk_from_ssk(liftoff());
    assert!((m - Matrix3::identity()).abs().max() < 1e-15);
}

#[test]
fn nssk_at_the_pole_by_hand() {
    // At the north pole, aiming north along the 0° meridian, SSK X = −X_ecef,
    // Z = +Y_ecef. A point fixed on the ground at SSK (1000, 0, 0) turns with
    // the Earth: in NSSK it sits at (1000 cos θ, 0, −1000 sin θ).
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(90.0, 0.0, 0.0),
        azimuth_rad: 0.0,
        liftoff: liftoff(),
    };
    let nssk = site.nssk(&WGS84);
    let ssk = site.ssk(&WGS84);
    let r_ecef = ssk.position_to_ecef(&Vector3::new(1000.0, 0.0, 0.0));
    let dt_s = 600.0;
    let epoch = liftoff() + Duration::from_seconds(dt_s);
    let theta = WGS84.omega_radps * dt_s;
    let (r, v) = nssk.state_from_ecef(epoch, &r_ecef, &Vector3::zeros());
    let (s, c) = theta.sin_cos();
    assert!(
        close(&r, &Vector3::new(1000.0 * c, 0.0, -1000.0 * s), 1e-6),
        "{r}"
    );
    let w = WGS84.omega_radps * 1000.0;
    assert!(close(&v, &Vector3::new(-w * s, 0.0, -w * c), 1e-9), "{v}");
}

#[test]
fn nssk_velocity_is_the_rate_of_nssk_position() {
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
        azimuth_rad: 62f64.to_radians(),
        liftoff: liftoff(),
    };
    let nssk = site.nssk(&WGS84);
    let r0 = site.geodetic.to_ecef(&WGS84) + Vector3::new(1e5, 2e5, 3e5);
    let v = Vector3::new(-3000.0, 4000.0, 5000.0);
    let t = 300.0;
    let h = 1e-3;
    let at = |dt: f64| {
        let e = liftoff() + Duration::from_seconds(t + dt);
        nssk.state_from_ecef(e, &(r0 + v * dt), &v)
    };
    let fd = (at(h).0 - at(-h).0) / (2.0 * h);
    assert!(close(&fd, &at(0.0).1, 1e-5), "{fd} vs {}", at(0.0).1);
}

#[test]
fn inertial_speed_of_a_ground_point_on_the_equator() {
    let fr = LiftoffInertial::new(liftoff(), &WGS84);
    let r = Vector3::new(WGS84.a_m, 0.0, 0.0);
    let (ri, vi) = fr.state_from_ecef(liftoff(), &r, &Vector3::zeros());
    assert!(close(&ri, &r, 1e-9));
    assert!(close(
        &vi,
        &Vector3::new(0.0, WGS84.omega_radps * WGS84.a_m, 0.0),
        1e-9
    ));
    let e = liftoff() + Duration::from_seconds(3600.0);
    let (ri, vi) = fr.state_from_ecef(e, &r, &Vector3::new(10.0, 20.0, 30.0));
    let (rb, vb) = fr.state_to_ecef(e, &ri, &vi);
    assert!(close(&rb, &r, 1e-8) && close(&vb, &Vector3::new(10.0, 20.0, 30.0), 1e-9));
}

#[test]
fn jacobians_match_finite_differences() {
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
        azimuth_rad: 62f64.to_radians(),
        liftoff: liftoff(),
    };
    let nssk = site.nssk(&WGS84);
    let inertial = LiftoffInertial::new(liftoff(), &WGS84);
    let e = liftoff() + Duration::from_seconds(400.0);
    let x0 = nalgebra::Vector6::new(3e5, 1.5e5, -2e4, 6000.0, 500.0, -30.0);
    let eval_nssk = |x: &nalgebra::Vector6<f64>| {
        let (r, v) = nssk.from_ssk(
            e,
            &x.fixed_rows::<3>(0).into(),
            &x.fixed_rows::<3>(3).into(),
        );
        nalgebra::Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    };
    let eval_inertial = |x: &nalgebra::Vector6<f64>| {
        let (r, v) = inertial.state_from_ecef(
            e,
            &x.fixed_rows::<3>(0).into(),
            &x.fixed_rows::<3>(3).into(),
        );
        nalgebra::Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    };
    for (f, j) in [
        (&eval_nssk as &dyn Fn(&_) -> _, nssk.jacobian_from_ssk(e)),
        (&eval_inertial, inertial.jacobian_from_ecef(e)),
    ] {
        for k in 0..6 {
            let mut dx = nalgebra::Vector6::zeros();
            dx[k] = 1.0;
            let col = (f(&(x0 + dx)) - f(&(x0 - dx))) / 2.0;
            assert!(
                (col - j.column(k)).norm() <= 1e-9 * (1.0 + col.norm()),
                "column {k}"
            );
        }
    }
}

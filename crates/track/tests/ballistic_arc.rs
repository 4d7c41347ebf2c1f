//! Data from "other software": an ECEF nominal table of a ballistic arc and
//! a radar CSV computed here from first principles (two-way light time in
//! an inertial frame, Earth rotation during it), processed through the same
//! pipeline as `ascent process`. The real arc starts 400 m and 0.4 m/s off
//! the nominal; the estimate must find that deviation.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::earth::{SPEED_OF_LIGHT_MPS, WGS84};
use ascent_core::geodetic::Geodetic;
use ascent_orbit::propagate::rk4_step;
use ascent_track::process::{process_files, FileInputs};
use ascent_track::{Mode, ReceiverModel, TrackConfig};
use nalgebra::{Rotation3, Vector3, Vector6};

const EPOCH: &str = "2024-03-20T12:00:00 UTC";
const SPAN_S: f64 = 300.0;
const STATION: (f64, f64, f64) = (50.0, 75.0, 300.0);

/// Inertial (ECEF at t = 0, frozen) J2 arc sampled every second.
fn arc(offset: &Vector6<f64>) -> Vec<Vector6<f64>> {
    let r0 = Geodetic::from_degrees(48.0, 70.0, 180e3).to_ecef(&WGS84);
    let east = Vector3::new(-(70f64.to_radians().sin()), 70f64.to_radians().cos(), 0.0);
    let up = r0.normalize();
    let v0 = east * 7_700.0 + up * 50.0 + WGS84.omega_ecef_radps().cross(&r0);
    let mut x = Vector6::new(r0.x, r0.y, r0.z, v0.x, v0.y, v0.z) + offset;
    let mut out = vec![x];
    for _ in 0..SPAN_S as usize {
        for _ in 0..10 {
            x = rk4_step(&x, 0.1, &WGS84);
        }
        out.push(x);
    }
    out
}

fn rot(t: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), WGS84.omega_radps * t)
}

/// Inertial position at any time by cubic Hermite between the 1 s samples.
fn pos(samples: &[Vector6<f64>], t: f64) -> Vector3<f64> {
    let i = (t.floor() as usize).min(samples.len() - 2);
    let s = t - i as f64;
    let (a, b) = (samples[i], samples[i + 1]);
    let h = [
        2.0 * s.powi(3) - 3.0 * s * s + 1.0,
        s.powi(3) - 2.0 * s * s + s,
        -2.0 * s.powi(3) + 3.0 * s * s,
        s.powi(3) - s * s,
    ];
    Vector3::from_fn(|k, _| h[0] * a[k] + h[1] * a[k + 3] + h[2] * b[k] + h[3] * b[k + 3])
}

/// Two-way range, azimuth and elevation received at t: solved by fixed-point
/// iteration in the inertial frame (station moving with the Earth).
fn measure(samples: &[Vector6<f64>], t: f64) -> (f64, f64, f64) {
    let site = Geodetic::from_degrees(STATION.0, STATION.1, STATION.2);
    let st = |t: f64| rot(t) * site.to_ecef(&WGS84);
    let mut down = 0.0;
    for _ in 0..10 {
        down = (pos(samples, t - down) - st(t)).norm() / SPEED_OF_LIGHT_MPS;
    }
    let tr = t - down;
    let mut up = down;
    for _ in 0..10 {
        up = (pos(samples, tr) - st(tr - up)).norm() / SPEED_OF_LIGHT_MPS;
    }
    let range = 0.5 * SPEED_OF_LIGHT_MPS * (up + down);
    // Angles: the line of sight at reception, in the station's ENU axes then.
    let los = rot(t).inverse() * (pos(samples, tr) - st(t));
    let (sl, cl) = site.lat_rad.sin_cos();
    let (so, co) = site.lon_rad.sin_cos();
    let (n, e, u) = (
        Vector3::new(-sl * co, -sl * so, cl).dot(&los),
        Vector3::new(-so, co, 0.0).dot(&los),
        Vector3::new(cl * co, cl * so, sl).dot(&los),
    );
    (
        range,
        e.atan2(n).rem_euclid(std::f64::consts::TAU),
        (u / los.norm()).asin(),
    )
}

fn ecef_table(samples: &[Vector6<f64>]) -> String {
    let mut s = format!("# frame: ECEF\n# epoch: {EPOCH}\nt_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n");
    for (k, x) in samples.iter().enumerate() {
        let t = k as f64;
        let r = rot(t).inverse() * Vector3::new(x[0], x[1], x[2]);
        let v =
            rot(t).inverse() * Vector3::new(x[3], x[4], x[5]) - WGS84.omega_ecef_radps().cross(&r);
        s += &format!("{t},{},{},{},{},{},{}\n", r.x, r.y, r.z, v.x, v.y, v.z);
    }
    s
}

#[test]
fn ballistic_arc_from_other_software_is_tracked() {
    let nominal = arc(&Vector6::zeros());
    let offset = Vector6::new(400.0, -300.0, 200.0, 0.4, -0.3, 0.2);
    let real = arc(&offset);
    let dir = std::env::temp_dir().join(format!("ascent-arc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("nominal.csv"), ecef_table(&nominal)).unwrap();
    let (lat, lon, alt) = STATION;
    std::fs::write(
        dir.join("stations.csv"),
        format!("name,lat_deg,lon_deg,alt_m,sigma_range_m,sigma_az_rad,sigma_el_rad,min_el_deg\nRADAR,{lat},{lon},{alt},5,1e-4,1e-4,0\n"),
    )
    .unwrap();
    let mut radar = format!("# epoch: {EPOCH}\ntime_s,station,range_m,az_rad,el_rad\n");
    let mut visible = 0;
    for k in 5..295 {
        let (r, a, e) = measure(&real, k as f64);
        visible += (e >= 0.0) as usize;
        radar += &format!("{k},RADAR,{r},{a},{e}\n");
    }
    std::fs::write(dir.join("radar.csv"), radar).unwrap();
    let inputs = FileInputs {
        nominal: dir.join("nominal.csv"),
        stations: dir.join("stations.csv"),
        radar: vec![dir.join("radar.csv")],
        ..FileInputs::default()
    };
    let config = TrackConfig {
        initial_sigma_pos_m: 2_000.0,
        initial_sigma_vel_mps: 5.0,
        ..TrackConfig::default()
    };
    let out = process_files(&inputs, &[Mode::Radar], &config, &ReceiverModel::default()).unwrap();
    let o = &out.outputs[0];
    // Above the horizon: used; below it (the arc sets): stage 1, with the reason.
    assert_eq!(o.counts.used, visible, "{:?}", o.counts);
    let below = o
        .measurements
        .iter()
        .filter(|m| m.reason == "below_elevation_mask")
        .count();
    assert_eq!(below, 290 - visible);
    // The last trajectory row (the last used measurement) against the real arc.
    let row = o.trajectory.last().unwrap();
    let t = row.t_s;
    let x = real[t as usize];
    let r_true = rot(t).inverse() * Vector3::new(x[0], x[1], x[2]);
    let err = (Vector3::new(row.x_m, row.y_m, row.z_m) - r_true).norm();
    assert!(
        err < 3.0 * row.sigma_pos_m && err < 50.0,
        "error {err} m, σ {}",
        row.sigma_pos_m
    );
    std::fs::remove_dir_all(&dir).ok();
}

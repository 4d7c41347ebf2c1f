//! The radar model against a peer's: Orekit 13.1.9's noise-free two-way
//! `Range` and `AngularAzEl` of its ballistic arc (testdata/peer-ballistic,
//! README there: light time solved, the station at reception, the body at
//! emission, no refraction), predicted here from Orekit's own truth table
//! at zero deviation.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_core::frames::LaunchSite;
use ascent_core::geodetic::Geodetic;
use ascent_core::hermite::Node;
use ascent_core::nominal::Nominal;
use ascent_core::time::parse_epoch;
use ascent_fusion::state::StateLayout;
use ascent_radar::model::{ModelOptions, RadarModel};
use ascent_radar::station::Station;
use nalgebra::{SVector, Vector3};
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

/// Agreement asked of the range, m: Orekit's integrator tolerance and the
/// cubic interpolation of its 1-s table leave tens of µm.
const RANGE_TOLERANCE_M: f64 = 1e-3;
/// Agreement asked of the angles, rad (1 mm at 100 km).
const ANGLE_TOLERANCE_RAD: f64 = 1e-8;

fn rows(file: &str) -> Vec<HashMap<String, String>> {
    let path = format!(
        "{}/../../testdata/peer-ballistic/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut reader = csv::Reader::from_path(&path).expect(&path);
    let header = reader.headers().unwrap().clone();
    reader
        .records()
        .map(|r| {
            header
                .iter()
                .map(String::from)
                .zip(r.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap()
}

/// Orekit's truth as a nominal table (ECEF, 1 s), so that the deviation is zero.
fn truth() -> Nominal {
    let v3 = |r: &HashMap<String, String>, k: [&str; 3]| {
        Vector3::new(num(r, k[0]), num(r, k[1]), num(r, k[2]))
    };
    let nodes = rows("truth.csv")
        .iter()
        .map(|r| Node {
            t_s: num(r, "time_s"),
            r_m: v3(r, ["x", "y", "z"]),
            v_mps: v3(r, ["vx", "vy", "vz"]),
            a_mps2: None,
        })
        .collect();
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(45.05, 10.10, 80e3),
        azimuth_rad: 0.0,
        liftoff: parse_epoch("2024-03-20T12:00:00 UTC").unwrap(),
    };
    Nominal::from_ecef_nodes(site, nodes).unwrap()
}

#[test]
fn predictions_match_orekits_noise_free_range_and_angles() {
    let nominal = truth();
    let models: HashMap<String, RadarModel> = rows("stations.csv")
        .iter()
        .map(|r| {
            let s = Station::new(
                &r["name"],
                num(r, "lat_deg"),
                num(r, "lon_deg"),
                num(r, "alt_m"),
            );
            (
                r["name"].clone(),
                RadarModel::new(&s, ModelOptions::default()),
            )
        })
        .collect();
    let zero = SVector::<f64, 6>::zeros();
    let (mut worst_range_m, mut worst_angle_rad, mut n) = (0.0f64, 0.0f64, 0);
    for r in rows("meas_clean.csv") {
        let p = models[&r["station"]]
            .predict(&nominal, &StateLayout::PV, num(&r, "time_s"), &zero)
            .unwrap();
        let wrapped = |d: f64| (d + PI).rem_euclid(TAU) - PI;
        worst_range_m = worst_range_m.max((p.value.range_m - num(&r, "range_m")).abs());
        worst_angle_rad = worst_angle_rad
            .max(wrapped(p.value.az_rad - num(&r, "az_rad")).abs())
            .max((p.value.el_rad - num(&r, "el_rad")).abs());
        n += 1;
    }
    assert_eq!(n, 1803, "every row of Orekit's file");
    assert!(
        worst_range_m < RANGE_TOLERANCE_M,
        "range off by {worst_range_m:.2e} m"
    );
    assert!(
        worst_angle_rad < ANGLE_TOLERANCE_RAD,
        "angle off by {worst_angle_rad:.2e} rad"
    );
}

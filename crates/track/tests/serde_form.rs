//! Measurements as JSON (serde): the form written is the one documented,
//! and a hand-written one reads back to the same measurement.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_gnss::SatId;
use ascent_radar::measurement::{Origin, RadarMeasurement};
use ascent_track::input::FixCovariance;
use ascent_track::{GnssMeasurement, Measurement, Payload};
use hifitime::Epoch;
use nalgebra::{Matrix3, Vector3};
use serde_json::json;

fn epoch() -> Epoch {
    Epoch::from_gregorian_utc(2020, 6, 25, 6, 0, 18, 500_000_000)
        .to_time_scale(hifitime::TimeScale::GPST)
}

#[test]
fn a_receiver_fix_is_written_with_its_kind_rows_and_epoch() {
    // Not symmetric, so that rows and columns cannot be confused.
    let pos_m2 = Matrix3::new(4.0, 0.5, 0.0, 0.25, 9.0, 0.0, 0.0, 0.0, 16.0);
    let mut m = Measurement::pvt(
        epoch(),
        Vector3::new(6.5e6, -1.0, 2.5),
        Vector3::new(0.0, 7500.0, 0.0),
        "pvt.csv:3",
    );
    if let Payload::Gnss(GnssMeasurement::Pvt { covariance, .. }) = &mut m.payload {
        *covariance = Some(Box::new(FixCovariance {
            pos_m2,
            vel_m2ps2: Matrix3::identity() * 0.01,
        }));
    }
    let written = serde_json::to_value(&m).unwrap();
    let expected = json!({
        "epoch": "2020-06-25T06:00:36.500000000 GPST",
        "payload": {
            "sensor": "gnss",
            "kind": "pvt",
            "r_ecef_m": [6.5e6, -1.0, 2.5],
            "v_ecef_mps": [0.0, 7500.0, 0.0],
            "sigma_pos_m": null,
            "sigma_vel_mps": null,
            "covariance": {
                "pos_m2": [[4.0, 0.5, 0.0], [0.25, 9.0, 0.0], [0.0, 0.0, 16.0]],
                "vel_m2ps2": [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]
            }
        },
        "origin": "pvt.csv:3",
        "fault": null
    });
    assert_eq!(written, expected);
    let back: Measurement = serde_json::from_value(written).unwrap();
    assert_eq!(back, m);
}

#[test]
fn hand_written_radar_and_gnss_measurements_read_back() {
    let radar: Measurement = serde_json::from_value(json!({
        "epoch": "2020-06-25T06:00:36.500000000 GPST",
        "payload": {
            "sensor": "radar",
            "epoch": "2020-06-25T06:00:36.500000000 GPST",
            "station": "Baikonur",
            "range_m": 6177.25,
            "az_rad": 2.75,
            "el_rad": null,
            "origin": { "source_name": "radar.csv", "line": 3 }
        },
        "origin": "radar.csv:3",
        "fault": false
    }))
    .unwrap();
    let origin = Origin {
        source_name: "radar.csv".into(),
        line: 3,
    };
    let inner = RadarMeasurement::new(epoch(), "Baikonur", origin)
        .with_range_m(6177.25)
        .with_az_rad(2.75);
    let mut expected = Measurement::radar(inner);
    expected.fault = Some(false);
    assert_eq!(radar, expected);

    let pr: Measurement = serde_json::from_value(json!({
        "epoch": "2020-06-25T06:00:36.500000000 GPST",
        "payload": { "sensor": "gnss", "kind": "pseudorange", "sat": "R07", "pr_m": 2.1e7 },
        "origin": "obs.rnx:epoch 1",
        "fault": null
    }))
    .unwrap();
    assert_eq!(
        pr,
        Measurement::pseudorange(epoch(), SatId::glonass(7), 2.1e7, "obs.rnx:epoch 1")
    );
    // A satellite that does not exist, an unknown kind and an unknown
    // sensor are refused.
    let bad_sat = json!({ "epoch": "2020-06-25T06:00:36 GPST",
        "payload": { "sensor": "gnss", "kind": "pseudorange_rate", "sat": "X01", "prr_mps": 1.0 },
        "origin": "x", "fault": null });
    assert!(serde_json::from_value::<Measurement>(bad_sat).is_err());
    let bad_kind = json!({ "epoch": "2020-06-25T06:00:36 GPST",
        "payload": { "sensor": "gnss", "kind": "doppler", "hz": 1.0 }, "origin": "x", "fault": null });
    assert!(serde_json::from_value::<Measurement>(bad_kind).is_err());
    let bad_sensor = json!({ "epoch": "2020-06-25T06:00:36 GPST",
        "payload": { "sensor": "sonar", "kind": "pseudorange", "sat": "G01", "pr_m": 2.1e7 },
        "origin": "x", "fault": null });
    assert!(serde_json::from_value::<Measurement>(bad_sensor).is_err());
}

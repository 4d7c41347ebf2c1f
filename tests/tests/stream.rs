//! The stream session against the batch pipeline: the simulated launch's
//! `stream.ndjson`, shuffled within the reordering window, gives the same
//! final state as the batch run; bad lines get error records; late lines
//! are rejected with a reason.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::export::stream_record;
use ascent_track::stream::StreamSession;
use ascent_track::{track, Mode};
use serde_json::Value;

#[test]
fn stream_equals_batch_and_every_line_has_a_record() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let launch = prepared.simulate(4).unwrap();
    let setup = prepared.setup(None, true);
    let radar_only: Vec<_> = launch
        .measurements
        .iter()
        .filter(|m| matches!(m.payload, ascent_track::Payload::Radar(_)))
        .cloned()
        .collect();
    let batch = track(Mode::Radar, setup, &radar_only).unwrap();
    let liftoff = prepared.nominal.liftoff();
    let mut lines: Vec<String> = radar_only
        .iter()
        .map(|m| stream_record(m, liftoff).to_string())
        .collect();
    // Swap neighbours of different time tags: out of order by one sample,
    // inside the 2 s window, so the session restores the batch order (tags
    // that are equal keep their arrival order, as in the batch).
    let mut swapped = 0;
    for k in (0..lines.len() - 1).step_by(7) {
        if radar_only[k].epoch != radar_only[k + 1].epoch {
            lines.swap(k, k + 1);
            swapped += 1;
        }
    }
    assert!(swapped > 20);
    lines.insert(10, "{not json".into());
    lines.insert(
        20,
        r#"{"kind":"radar","t_s":5,"station":"Nowhere","range_m":1}"#.into(),
    );
    lines.insert(30, r#"{"kind":"teleport","t_s":5}"#.into());
    let mut session = StreamSession::new(Mode::Radar, setup, 2.0, 10.0).unwrap();
    let mut out: Vec<Value> = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        out.extend(session.line(l, i + 1));
    }
    // A line far behind the newest tag is late.
    let late = session.line(
        r#"{"kind":"radar","t_s":1,"station":"Baikonur","range_m":1000}"#,
        99_999,
    );
    assert_eq!(
        late[0]["reason"].as_str().unwrap().split(':').next(),
        Some("late")
    );
    out.extend(session.finish().unwrap());
    let of = |t: &str| out.iter().filter(|v| v["type"] == t).count();
    assert_eq!(of("error"), 2, "not JSON and unknown kind");
    assert_eq!(
        of("disposition"),
        radar_only.len() + 1,
        "every measurement and the unknown station"
    );
    assert!(of("report") >= 50);
    // Each report carries the instantaneous impact point, as the batch's.
    let reports: Vec<&Value> = out.iter().filter(|v| v["type"] == "report").collect();
    let (first, iip) = (reports[5], &batch.impacts[5]);
    assert_eq!(first["t_s"].as_f64(), Some(iip.t_s));
    assert_eq!(first["impact"]["lat_deg"].as_f64(), iip.lat_deg);
    assert!(first["impact"]["sigma_major_m"].as_f64().unwrap() > 0.0);
    let summary = out.iter().find(|v| v["type"] == "summary").unwrap();
    assert!(summary["latency_p99_ms"].as_f64().unwrap() < 50.0);
    // A line's own cost is part of its latency (which adds the window's
    // hold): both quantiles positive, processing within latency.
    let ms = |k: &str| summary[k].as_f64().unwrap();
    assert!(ms("processing_p50_ms") > 0.0 && ms("processing_p99_ms") >= ms("processing_p50_ms"));
    assert!(ms("processing_p99_ms") <= ms("latency_p99_ms") * 1.01);
    // Every measurement line is received, the late one too (before, the
    // summary left out late and not-used lines).
    assert_eq!(summary["measurements"]["received"], of("disposition") + 1);
    // The final report equals the batch's last deviation row to 1e-9.
    let last = out.iter().rev().find(|v| v["type"] == "report").unwrap();
    let b = batch.deviations.last().unwrap();
    for (key, want) in [
        ("dx_m", b.dx_m),
        ("dy_m", b.dy_m),
        ("dz_m", b.dz_m),
        ("sx_m", b.sx_m),
    ] {
        let got = last[key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{key}: {got} vs {want}"
        );
    }
}

/// A receiver fix survives the stream record: σ and the full covariance
/// (the twelve `cov_*` keys, as in pvt.csv) come back bit for bit, so a
/// loose-mode stream fuses the same fixes as the batch run; some of the
/// twelve keys alone are refused.
#[test]
fn receiver_fixes_keep_their_covariance_through_the_stream() {
    use ascent_track::stream::parse_line;
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let launch = prepared.simulate(2).unwrap();
    let liftoff = prepared.nominal.liftoff();
    let fixes: Vec<_> = launch
        .measurements
        .iter()
        .filter(|m| {
            matches!(
                m.payload,
                ascent_track::Payload::Gnss(ascent_track::GnssMeasurement::Pvt { .. })
            )
        })
        .collect();
    assert!(fixes.len() > 400);
    for (i, m) in fixes.iter().enumerate() {
        let line = stream_record(m, liftoff).to_string();
        let back = parse_line(&line, i + 1, liftoff).unwrap();
        assert_eq!(back.payload, m.payload, "{line}");
    }
    let partial = r#"{"kind":"pvt","t_s":21.0,"x_m":1.0e6,"y_m":4.0e6,"z_m":4.5e6,"vx_mps":100.0,"vy_mps":200.0,"vz_mps":300.0,"cov_xx_m2":1.0}"#;
    let e = parse_line(partial, 7, liftoff).unwrap_err();
    assert!(
        matches!(&e, ascent_track::stream::LineError::Covariance(c) if c.given == 1),
        "{e}"
    );
    assert!(e.to_string().contains("1 of the 12"), "{e}");
}

/// Every way a line can fail is a typed `LineError` naming the key or value
/// concerned; its text is the `reason` of the line's error record.
#[test]
fn bad_lines_give_typed_errors() {
    use ascent_track::stream::{parse_line, LineError};
    let liftoff = hifitime::Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
    let radar = r#"{"kind":"radar","t_s":1,"station":"A","range_m":1e5,"az_rad":1,"el_rad":0.5"#;
    let cases: [(String, LineError); 8] = [
        ("{\"kind\":".into(), LineError::NotJson(String::new())),
        ("[1,2]".into(), LineError::NotObject),
        (r#"{"t_s":1}"#.into(), LineError::Missing("kind")),
        (
            format!("{radar}}}").replace("\"t_s\":1", "\"t_s\":\"x\""),
            LineError::NotFinite("t_s"),
        ),
        (
            format!("{radar},\"extra\":1}}"),
            LineError::UnknownKey("extra".into()),
        ),
        (
            r#"{"kind":"pseudorange","t_s":1,"sat":"X99","pr_m":2e7}"#.into(),
            LineError::UnknownSatellite("X99".into()),
        ),
        (
            r#"{"kind":"lidar","t_s":1}"#.into(),
            LineError::UnknownKind("lidar".into()),
        ),
        (
            r#"{"kind":"pseudorange_rate","t_s":1,"sat":"G05"}"#.into(),
            LineError::Missing("prr_mps"),
        ),
    ];
    for (line, want) in cases {
        let got = parse_line(&line, 3, liftoff).unwrap_err();
        match (&got, &want) {
            (LineError::NotJson(_), LineError::NotJson(_)) => {}
            _ => assert_eq!(got, want, "{line}"),
        }
    }
    assert!(parse_line(&format!("{radar}}}"), 3, liftoff).is_ok());
}

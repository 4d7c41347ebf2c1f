//! Station calibration (issue #20): biases put into simulated radar data
//! and not into the stations file are recovered by `ascent_radar::
//! calibration` within their formal σ, from one flight and from many; the
//! two solvers agree; the calibrated stations file then tracks better.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_radar::calibration::{
    apply, calibrate, rows_for_flight, BiasRow, Calibration, CalibrationOptions, Solver, TimeBias,
};
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_sim::sensors::radar::TrueBias;
use ascent_track::{Measurement, Payload};

/// True biases well above the formal σ of one flight (≈ 8 m, 0.1 mrad,
/// 2 ms over a 200-s pass), different per station, signs mixed.
fn true_biases(stations: &[String]) -> Vec<TrueBias> {
    stations
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            TrueBias {
                station: name.clone(),
                range_m: sign * (50.0 + 10.0 * i as f64),
                az_rad: -sign * (1.0e-3 + 0.2e-3 * i as f64),
                el_rad: sign * 0.7e-3,
                time_s: sign * (20.0e-3 + 5.0e-3 * i as f64),
            }
        })
        .collect()
}

fn prepared() -> (Prepared, Vec<String>) {
    let mut s = Scenario::default();
    let names: Vec<String> = s.stations.iter().map(|st| st.name.clone()).collect();
    s.radar.biases = true_biases(&names);
    (Prepared::new(&s).unwrap(), names)
}

fn radar(measurements: &[Measurement]) -> Vec<ascent_radar::measurement::RadarMeasurement> {
    measurements
        .iter()
        .filter_map(|m| match &m.payload {
            Payload::Radar(r) => Some(r.clone()),
            _ => None,
        })
        .collect()
}

fn rows(p: &Prepared, seeds: &[u64]) -> Vec<BiasRow> {
    let mut all = Vec::new();
    for (flight, &seed) in seeds.iter().enumerate() {
        let launch = p.simulate_sensors(seed, false).unwrap();
        let options = Default::default();
        let (rows, _) = rows_for_flight(
            &p.scenario.stations,
            options,
            &launch.truth,
            &radar(&launch.measurements),
            flight,
        );
        all.extend(rows);
    }
    all
}

/// Every estimated bias against the truth: |error| ≤ 4σ (a 99.99 % bound
/// over the ≈ 30 parameters); and the σ small enough to mean something for
/// most (one flight cannot separate the time bias of an angles-only
/// station from its angle biases: σ 68 ms there, and says so).
fn check(c: &Calibration, p: &Prepared, truth: &[TrueBias], with_time: bool) {
    let (mut sharp, mut all) = (0, 0);
    for ((est, t), st) in c.stations.iter().zip(truth).zip(&p.scenario.stations) {
        let m = st.measures;
        let pairs = [
            (est.range_bias_m, t.range_m),
            (est.az_bias_rad, t.az_rad),
            (est.el_bias_rad, t.el_rad),
            (est.time_bias_s, t.time_s),
        ];
        for (k, (e, want)) in pairs.iter().enumerate() {
            let Some(e) = e else {
                // Only what the station does not measure has no estimate.
                let measured = [m.range, m.azimuth, m.elevation, with_time];
                assert!(!measured[k], "{}: parameter {k} missing", est.station);
                continue;
            };
            let z = (e.value - want) / e.sigma;
            assert!(
                z.abs() < 4.0,
                "{} param {k}: {} vs {want} (σ {}, z {z:.1})",
                est.station,
                e.value,
                e.sigma
            );
            all += 1;
            sharp += usize::from(e.sigma < want.abs() / 3.0);
        }
    }
    assert!(
        sharp * 10 >= all * 9,
        "{sharp} of {all} estimates below a third of the bias"
    );
}

#[test]
fn one_flight_recovers_the_biases_within_their_sigma() {
    let (p, names) = prepared();
    let rows = rows(&p, &[11]);
    let c = calibrate(&rows, &names, &CalibrationOptions::default()).unwrap();
    check(&c, &p, &true_biases(&names), true);
    // The simulator's 1 % gross errors (20σ and more) are the ones rejected.
    let rejected = c.rows_rejected as f64 / rows.len() as f64;
    assert!((0.002..0.02).contains(&rejected), "{rejected}");
    let (chi2, dof) = c.chi2;
    assert!(
        (chi2 / dof as f64 - 1.0).abs() < 0.1,
        "χ²/dof {}",
        chi2 / dof as f64
    );
}

#[test]
fn per_pass_time_biases_over_flights_and_both_solvers_agree() {
    let (p, names) = prepared();
    let rows = rows(&p, &[21, 22, 23, 24]);
    let options = CalibrationOptions {
        time_bias: TimeBias::PerPass,
        ..CalibrationOptions::default()
    };
    let reduced = calibrate(&rows, &names, &options).unwrap();
    let dense = calibrate(
        &rows,
        &names,
        &CalibrationOptions {
            solver: Solver::Dense,
            ..options
        },
    )
    .unwrap();
    check(&reduced, &p, &true_biases(&names), false);
    assert_eq!(reduced.parameters, dense.parameters);
    assert!(
        reduced.passes.len() >= 4 * 3,
        "{} passes",
        reduced.passes.len()
    );
    for (a, b) in reduced.stations.iter().zip(&dense.stations) {
        let pairs = [
            (a.range_bias_m, b.range_bias_m),
            (a.az_bias_rad, b.az_bias_rad),
            (a.el_bias_rad, b.el_bias_rad),
        ];
        for (x, y) in pairs.iter().filter_map(|(x, y)| x.zip(*y)) {
            assert!((x.value - y.value).abs() < 1e-6 * x.sigma, "{x:?} {y:?}");
            assert!((x.sigma / y.sigma - 1.0).abs() < 1e-9, "{x:?} {y:?}");
        }
    }
    let truth = true_biases(&names);
    for (a, b) in reduced.passes.iter().zip(&dense.passes) {
        assert!((a.time_bias_s.value - b.time_bias_s.value).abs() < 1e-6 * a.time_bias_s.sigma);
        assert!((a.time_bias_s.sigma / b.time_bias_s.sigma - 1.0).abs() < 1e-9);
        let want = truth[a.station].time_s;
        let z = (a.time_bias_s.value - want) / a.time_bias_s.sigma;
        assert!(z.abs() < 4.0, "pass {a:?}: z {z:.1}");
    }
}

#[test]
fn the_calibrated_stations_file_leaves_no_bias() {
    let (p, names) = prepared();
    let rows1 = rows(&p, &[31]);
    let c = calibrate(&rows1, &names, &CalibrationOptions::default()).unwrap();
    let calibrated = apply(&p.scenario.stations, &c);
    // Another flight's data against the calibrated stations: what is left
    // is within the first calibration's σ (plus this one's).
    let launch = p.simulate_sensors(32, false).unwrap();
    let (again, _) = rows_for_flight(
        &calibrated,
        Default::default(),
        &launch.truth,
        &radar(&launch.measurements),
        0,
    );
    let left = calibrate(&again, &names, &CalibrationOptions::default()).unwrap();
    for (l, first) in left.stations.iter().zip(&c.stations) {
        let pairs = [
            (l.range_bias_m, first.range_bias_m),
            (l.az_bias_rad, first.az_bias_rad),
            (l.el_bias_rad, first.el_bias_rad),
            (l.time_bias_s, first.time_bias_s),
        ];
        for (k, pair) in pairs.iter().enumerate() {
            let (Some(now), Some(before)) = pair else {
                continue; // a component the station does not measure
            };
            let sigma = now.sigma.hypot(before.sigma);
            assert!(
                now.value.abs() < 4.0 * sigma,
                "{} param {k}: {} left (σ {sigma})",
                l.station,
                now.value
            );
        }
    }
}

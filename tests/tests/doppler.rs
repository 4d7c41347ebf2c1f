//! A radar range-rate (Doppler), the observable issue 19 asked to add
//! inside its sensor crate alone: `ascent-radar` (measurement, stations,
//! stage 1, model, channel, CSV and TDM) and the simulator; the pipeline
//! took it with no change. Tracked radar-only, stations that also measure
//! range-rate must give a far better velocity and stay consistent.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::records::DispositionKind;
use ascent_track::{track, Mode, Payload, TrackOutput};

/// A Doppler σ of the order of a tracking radar's, m/s.
const SIGMA_RANGE_RATE_MPS: f64 = 0.1;

/// RMS over the reports of the velocity error, m/s.
fn velocity_rms_mps(out: &TrackOutput) -> f64 {
    let sq: Vec<f64> = (out.deviations.iter())
        .filter_map(|d| {
            let t = [d.true_dvx_mps?, d.true_dvy_mps?, d.true_dvz_mps?];
            let e = [t[0] - d.dvx_mps, t[1] - d.dvy_mps, t[2] - d.dvz_mps];
            Some(e.iter().map(|x| x * x).sum())
        })
        .collect();
    (sq.iter().sum::<f64>() / sq.len() as f64).sqrt()
}

fn run(scenario: &Scenario, seed: u64) -> TrackOutput {
    let prepared = Prepared::new(scenario).unwrap();
    let launch = prepared.simulate(seed).unwrap();
    let setup = prepared.setup(Some(&launch.truth), true);
    track(Mode::Radar, setup, &launch.measurements).unwrap()
}

#[test]
fn stations_measuring_range_rate_track_velocity_better_and_stay_consistent() {
    let plain = Scenario::default();
    let mut doppler = plain.clone();
    for s in &mut doppler.stations {
        s.measures.range_rate = true;
        s.sigma_range_rate_mps = SIGMA_RANGE_RATE_MPS;
    }
    for seed in [3, 4] {
        let (without, with) = (run(&plain, seed), run(&doppler, seed));
        let (rms0, rms1) = (velocity_rms_mps(&without), velocity_rms_mps(&with));
        let nees = with.consistency.nees_mean.unwrap();
        let nis = with.consistency.nis_mean.unwrap();
        eprintln!(
            "seed {seed}: velocity RMS {rms0:.3} → {rms1:.3} m/s, NEES {:.2} → {nees:.2}, NIS {nis:.2}",
            without.consistency.nees_mean.unwrap()
        );
        // Each range-rate is one more row of its measurement, used with
        // the rest.
        let rows = |o: &TrackOutput| -> usize {
            (o.measurements.iter())
                .filter(|r| r.disposition == DispositionKind::Used)
                .map(|r| r.innovation.len())
                .sum()
        };
        assert!(rows(&with) > rows(&without) + 500, "{}", rows(&with));
        assert!(rms1 < rms0 / 3.0, "seed {seed}: {rms0} → {rms1}");
        assert!((2.0..12.0).contains(&nees), "seed {seed}: NEES {nees}");
        assert!((0.7..1.4).contains(&nis), "seed {seed}: NIS {nis}");
    }
}

#[test]
fn a_range_rate_in_a_radar_file_and_a_stream_line_reads_back() {
    // The CSV gains the column only when a measurement has a range-rate;
    // the stream record its key.
    let mut doppler = Scenario::default();
    doppler.stations[0].measures.range_rate = true;
    let prepared = Prepared::new(&doppler).unwrap();
    let launch = prepared.simulate(5).unwrap();
    let radar: Vec<_> = (launch.measurements.iter())
        .filter_map(|m| match &m.payload {
            Payload::Radar(r) => Some(r.clone()),
            Payload::Gnss(_) => None,
        })
        .collect();
    assert!(radar.iter().any(|r| r.range_rate_mps.is_some()));
    let liftoff = prepared.nominal.liftoff();
    let csv = ascent_radar::csv::write_radar_csv(&radar, liftoff);
    assert!(csv.lines().nth(1).unwrap().ends_with(",range_rate_mps"));
    let back = ascent_radar::csv::read_radar_csv(&csv, "radar.csv", None).unwrap();
    for (a, b) in radar.iter().zip(&back.measurements) {
        assert_eq!(a.range_rate_mps, b.range_rate_mps);
    }
    let first = (launch.measurements.iter())
        .find(|m| matches!(&m.payload, Payload::Radar(r) if r.range_rate_mps.is_some()))
        .unwrap();
    let line = ascent_track::export::stream_record(first, liftoff).to_string();
    assert!(line.contains("\"range_rate_mps\""), "{line}");
    let parsed = ascent_track::stream::parse_line(&line, 1, liftoff).unwrap();
    match (&parsed.payload, &first.payload) {
        (Payload::Radar(a), Payload::Radar(b)) => assert_eq!(a.range_rate_mps, b.range_rate_mps),
        _ => panic!("not radar"),
    }
}

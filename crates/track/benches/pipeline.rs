//! The pipeline against its filter core, on the same measurements: Orekit's
//! radar file (`testdata/peer-ballistic/`, 1 803 rows of range, azimuth and
//! elevation from two stations, made by other software). Issue 21 asks the
//! pipeline for at least half the core's throughput; the ratio of
//! `core_filter` to `pipeline_records` says how far it is.
//!
//! `cargo bench -p ascent-track --bench pipeline`
//!
//! - `core_filter`: per row, the channel's observation and the filter's
//!   predict and update with the tuning's dynamics: what tracking cannot do
//!   without.
//! - `pipeline_counts`: [`track`] without records (stage 1, reorder
//!   window, reports every 10 s, trajectory rows, the first orbit).
//! - `pipeline_records`: the same with a record per measurement, as
//!   `ascent process` keeps them.
//! - `process_files`: `ascent process`'s library call: reading and parsing
//!   the files too.

#![allow(clippy::expect_used)] // a benchmark of fixed files: failing loudly is right

use ascent_core::nominal::Nominal;
use ascent_fusion::Context;
use ascent_radar::station::{read_stations_csv, Station};
use ascent_track::channels::{Channels, Sensors};
use ascent_track::files::load_radar;
use ascent_track::process::{process_files, FileInputs};
use ascent_track::run::{layout_of, N_RADAR};
use ascent_track::tuning::Tuning;
use ascent_track::{track, Measurement, Mode, ReceiverModel, Setup, TrackConfig};
use std::path::PathBuf;
use std::sync::OnceLock;

fn main() {
    divan::main();
}

fn peer(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata/peer-ballistic")
        .join(file)
}

fn read(file: &str) -> String {
    std::fs::read_to_string(peer(file)).expect("peer-ballistic file")
}

/// The peer case in memory: nominal, stations, radar rows.
struct Case {
    nominal: Nominal,
    stations: Vec<Station>,
    measurements: Vec<Measurement>,
    config: TrackConfig,
}

fn case() -> &'static Case {
    static CASE: OnceLock<Case> = OnceLock::new();
    CASE.get_or_init(|| Case {
        nominal: Nominal::from_csv(&read("nominal.csv"), "nominal.csv", None).expect("nominal"),
        stations: read_stations_csv(&read("stations.csv"), "stations.csv").expect("stations"),
        measurements: load_radar(&read("radar.csv"), "radar.csv", None)
            .expect("radar")
            .measurements,
        config: TrackConfig::default(),
    })
}

/// Scalar components per iteration (range, azimuth, elevation per row).
fn components() -> divan::counter::ItemsCount {
    divan::counter::ItemsCount::new(3 * case().measurements.len())
}

#[divan::bench(sample_count = 30, sample_size = 1)]
fn core_filter(bencher: divan::Bencher) {
    let c = case();
    let setup = Setup::new(&c.nominal, &c.stations, &c.config);
    let layout = layout_of(Mode::Radar, &setup);
    bencher.counter(components()).bench(|| {
        let mut tuning = Tuning::new(&c.config, &c.nominal);
        let mut filter = tuning
            .initial_filter::<N_RADAR>(layout, &c.nominal)
            .expect("filter");
        let sensors = Sensors::of(&setup);
        let mut channels = Channels::default();
        channels
            .add_initial(&mut filter, &sensors, &c.config)
            .expect("channels");
        let ctx = Context::with_nominal(&c.nominal, &layout);
        let mut used = 0usize;
        for m in &c.measurements {
            let key = sensors.key(&m.payload).expect("station");
            let id = channels
                .id(key, &m.payload, &sensors, &mut filter, &c.config)
                .expect("channel");
            let obs = sensors.observation(key, &m.payload, m.epoch);
            let t_s = c.nominal.t_s(m.epoch);
            tuning.apply(&mut filter, &c.nominal, t_s);
            let d = match tuning.dynamics_of(&filter, &c.nominal, t_s) {
                Some(dynamics) => filter.process_with(id, &obs, &ctx, &dynamics),
                None => filter.process(id, &obs, &ctx),
            };
            used += d.is_used() as usize;
        }
        used
    });
}

#[divan::bench(sample_count = 30, sample_size = 1)]
fn pipeline_counts(bencher: divan::Bencher) {
    let c = case();
    let setup = Setup::new(&c.nominal, &c.stations, &c.config).without_records();
    bencher
        .counter(components())
        .bench(|| track(Mode::Radar, setup, &c.measurements).expect("track"));
}

#[divan::bench(sample_count = 30, sample_size = 1)]
fn pipeline_records(bencher: divan::Bencher) {
    let c = case();
    let setup = Setup::new(&c.nominal, &c.stations, &c.config);
    bencher
        .counter(components())
        .bench(|| track(Mode::Radar, setup, &c.measurements).expect("track"));
}

#[divan::bench(sample_count = 30, sample_size = 1)]
fn process_files_radar(bencher: divan::Bencher) {
    let inputs = FileInputs {
        nominal: peer("nominal.csv"),
        stations: peer("stations.csv"),
        radar: vec![peer("radar.csv")],
        ..Default::default()
    };
    let config = TrackConfig::default();
    let receiver = ReceiverModel::default();
    bencher
        .counter(components())
        .bench(|| process_files(&inputs, &[Mode::Radar], &config, &receiver).expect("process"));
}

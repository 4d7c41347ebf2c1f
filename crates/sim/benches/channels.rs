//! One measurement update through the real channels on the default
//! scenario (issue 9): a 3-component radar vector through
//! `ascent_radar::channel::RadarChannel` into the 9-state radar-mode
//! filter, and a scalar pseudorange through
//! `ascent_gnss::channels::PseudorangeChannel` into the 15-state tight
//! filter. Each update is at the filter's epoch (no prediction) and the
//! same measurement again each iteration, as in the fusion benches; the
//! gate is open so every iteration does the whole update.
//!
//! `cargo bench -p ascent-sim --bench channels`

#![allow(clippy::expect_used, clippy::unwrap_used)]

use ascent_fusion::{Context, Filter, Gate, GateConfig, Observation, StateLayout};
use ascent_gnss::channels::PseudorangeChannel;
use ascent_radar::channel::RadarChannel;
use ascent_radar::model::ModelOptions;
use ascent_sim::launch::{Launch, Prepared};
use ascent_sim::scenario::Scenario;
use ascent_track::run::layout_of;
use ascent_track::tuning::Tuning;
use ascent_track::{GnssMeasurement, Mode, Payload};
use divan::{black_box, Bencher};
use std::sync::OnceLock;

fn main() {
    divan::main();
}

fn prepared() -> &'static Prepared {
    static P: OnceLock<Prepared> = OnceLock::new();
    P.get_or_init(|| Prepared::new(&Scenario::default()).expect("default scenario"))
}

fn launch() -> &'static Launch {
    static L: OnceLock<Launch> = OnceLock::new();
    L.get_or_init(|| prepared().simulate(1).expect("launch"))
}

const OPEN: GateConfig = GateConfig { gate: Gate::Open };

/// The radar-mode filter with the first station's channel, predicted to
/// its first 3-component measurement 60 s or more after lift-off.
fn radar_case() -> (Filter<9>, ascent_fusion::ChannelId, Observation) {
    let p = prepared();
    let station = p
        .scenario
        .stations
        .iter()
        .find(|s| s.measures.mask() == 0b111)
        .expect("a station measuring range, azimuth and elevation");
    let m = launch()
        .measurements
        .iter()
        .find_map(|m| match &m.payload {
            Payload::Radar(r)
                if r.station == station.name
                    && r.present_mask() == 0b111
                    && p.nominal.t_s(r.epoch) >= 60.0 =>
            {
                Some(r)
            }
            _ => None,
        })
        .expect("a radar measurement");
    let tuning = Tuning::new(&p.scenario.filter, &p.nominal);
    let mut f = tuning
        .initial_filter::<9>(StateLayout::PVA, &p.nominal)
        .expect("filter");
    let channel = RadarChannel::new(station, ModelOptions::default());
    let obs = channel.observation(m);
    let id = f.add_channel(Box::new(channel), OPEN).expect("channel");
    f.predict_to(obs.epoch).expect("predict");
    (f, id, obs)
}

/// The tight-mode filter with the first pseudorange's satellite channel,
/// predicted to that measurement.
fn pseudorange_case() -> (Filter<15>, ascent_fusion::ChannelId, Observation) {
    let p = prepared();
    let (sat, epoch, pr) = launch()
        .measurements
        .iter()
        .find_map(|m| match m.payload {
            Payload::Gnss(GnssMeasurement::Pseudorange { sat, pr_m })
                if p.nominal.t_s(m.epoch) >= 60.0 =>
            {
                Some((sat, m.epoch, pr_m))
            }
            _ => None,
        })
        .expect("a pseudorange");
    let tuning = Tuning::new(&p.scenario.filter, &p.nominal);
    let mut f = tuning
        .initial_filter::<15>(layout_of(Mode::Tight, &p.setup(None, false)), &p.nominal)
        .expect("filter");
    let g = &p.receiver;
    let channel =
        PseudorangeChannel::new(sat, g.source.clone(), g.corrections, g.pseudorange_sigma_m);
    let id = f.add_channel(Box::new(channel), OPEN).expect("channel");
    f.predict_to(epoch).expect("predict");
    (f, id, Observation::full(epoch, &[pr]))
}

/// One 3-component radar update: the station model (light time, the
/// frames, partials), gate, Joseph update, SPD check (9 states).
#[divan::bench]
fn radar_update_3_components(bencher: Bencher) {
    let p = prepared();
    let (mut f, id, obs) = radar_case();
    let layout = *f.layout();
    let ctx = Context {
        nominal: Some(&p.nominal),
        layout: &layout,
    };
    assert!(f.process(id, &obs, &ctx).is_used());
    bencher.bench_local(|| black_box(f.process(id, black_box(&obs), &ctx)));
}

/// One scalar pseudorange update: broadcast ephemeris, light time,
/// ionosphere and troposphere, partials, gate, update (15 states).
#[divan::bench]
fn pseudorange_update(bencher: Bencher) {
    let p = prepared();
    let (mut f, id, obs) = pseudorange_case();
    let layout = *f.layout();
    let ctx = Context {
        nominal: Some(&p.nominal),
        layout: &layout,
    };
    assert!(f.process(id, &obs, &ctx).is_used());
    bencher.bench_local(|| black_box(f.process(id, black_box(&obs), &ctx)));
}

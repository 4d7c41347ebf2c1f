//! Monte Carlo accumulators: shards merge to one run, threads do not matter.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_study::montecarlo::{merge, run, shard_seeds, stats, Accumulators};
use ascent_track::Mode;
use serde_json::Value;
use std::sync::OnceLock;

fn prepared() -> &'static Prepared {
    static P: OnceLock<Prepared> = OnceLock::new();
    P.get_or_init(|| Prepared::new(&Scenario::default()).unwrap())
}

/// Every number of `a` equals the one of `b` to `rel` relative.
fn assert_close(a: &Value, b: &Value, rel: f64, path: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let scale = x.abs().max(y.abs());
            assert!((x - y).abs() <= rel * scale + 1e-300, "{path}: {x} vs {y}");
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: keys differ");
            for (k, v) in x {
                assert_close(v, &y[k], rel, &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: lengths differ");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                assert_close(u, v, rel, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

fn shards(first: u64, runs: u64, count: u64, modes: &[Mode]) -> Accumulators {
    let mut acc: Option<Accumulators> = None;
    for i in 0..count {
        let part = run(
            prepared(),
            shard_seeds(first, runs, i, count),
            modes,
            &|| {},
        );
        acc = Some(match acc {
            None => part,
            Some(a) => merge(&a, &part).unwrap(),
        });
    }
    acc.unwrap()
}

fn check_merge(runs: u64, count: u64, modes: &[Mode]) -> Value {
    let whole = run(prepared(), 100..100 + runs, modes, &|| {});
    let merged = shards(100, runs, count, modes);
    assert_eq!(merged.seeds, vec![[100, 100 + runs]]);
    let (w, m) = (stats(&whole).to_json(), stats(&merged).to_json());
    assert_eq!(w["radar"]["runs"], runs);
    assert!(w["radar"]["table6"]["std"]["hmax_km"].is_number(), "{w}");
    // Exact sums: the merged statistics are the single run's to the bit
    // (before, Chan's merge agreed to ≈ 1e-15 only).
    assert_close(&w, &m, 0.0, "stats");
    assert_eq!(w.to_string(), m.to_string());
    assert_eq!(whole, merged);
    // Through JSON and back, unchanged.
    let text = serde_json::to_string(&merged).unwrap();
    let back: Accumulators = serde_json::from_str(&text).unwrap();
    assert_eq!(back, merged);
    w
}

#[test]
fn two_shards_of_four_merge_to_one_run_of_eight() {
    check_merge(8, 2, &[Mode::Radar]);
}

/// The check, 4 × 10 seeds, radar-only (no GNSS simulated: seconds).
#[test]
fn four_shards_of_ten_merge_to_one_run_of_forty() {
    let stats = check_merge(40, 4, &[Mode::Radar]);
    // Each station's NIS over the 40 launches: the simulator's noise is
    // the filter's, so near 1, a little less for the gate's cut tail.
    let groups = stats["radar"]["channel_nis"].as_object().unwrap();
    assert_eq!(groups.len(), 8, "every station");
    for (station, g) in groups {
        let nis = g["nis_per_dof"].as_f64().unwrap();
        println!(
            "{station}: NIS {nis:.3} over {} dof, band {:.3}–{:.3}",
            g["dof"],
            g["lower95"].as_f64().unwrap(),
            g["upper95"].as_f64().unwrap()
        );
        assert!((0.8..1.1).contains(&nis), "{station}: {nis}");
    }
    // Each run's (error/σ)² by axis reaches the statistics: six means of
    // order 1 (radar sits at about 0.84 in position and 0.5 in velocity
    // on this family, docs/fusion.md "Session 28").
    let axes = stats["radar"]["nees"]["axis_mean"].as_array().unwrap();
    println!("(error/σ)² by axis: {axes:?}");
    assert_eq!(axes.len(), 6);
    for a in axes {
        assert!((0.1..3.0).contains(&a.as_f64().unwrap()), "{axes:?}");
    }
}

/// The same in every mode: a minute in the test profile, so run with
/// `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn four_shards_of_ten_merge_to_one_run_of_forty_every_mode() {
    check_merge(40, 4, &Mode::ALL);
}

#[test]
fn result_does_not_depend_on_the_thread_count() {
    let with = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let acc = pool.install(|| run(prepared(), 7..10, &[Mode::Radar], &|| {}));
        serde_json::to_string(&acc).unwrap()
    };
    assert_eq!(with(1), with(2));
}

/// An interrupted run, its accumulators through JSON (the checkpoint
/// file), continued: the same accumulators to the bit as one run.
#[test]
fn a_run_resumed_from_its_checkpoint_equals_one_run_to_the_bit() {
    use ascent_study::montecarlo::{resume, Control};
    let p = prepared();
    let modes = [Mode::Radar];
    let whole = run(p, 1..7, &modes, &|| {});
    let first = run(p, 1..4, &modes, &|| {});
    let text = serde_json::to_string(&first).unwrap();
    let checkpoint: Accumulators = serde_json::from_str(&text).unwrap();
    let mut chunks = 0;
    let control = Control {
        on_done: &|| {},
        stop: &|| false,
        on_chunk: &mut |acc| {
            chunks += 1;
            assert_eq!(acc.seeds, [[1, 7]]);
        },
    };
    let resumed = resume(p, checkpoint, 1..7, &modes, control).unwrap();
    assert_eq!(chunks, 1);
    assert_eq!(resumed, whole);
    // A stop before the first chunk leaves the checkpoint as it was.
    let stopped = resume(
        p,
        first.clone(),
        1..7,
        &modes,
        Control {
            on_done: &|| {},
            stop: &|| true,
            on_chunk: &mut |_| {},
        },
    )
    .unwrap();
    assert_eq!(stopped, first);
    // Seeds that are not a beginning of the run are refused.
    let other = run(p, 2..4, &modes, &|| {});
    let control = Control {
        on_done: &|| {},
        stop: &|| false,
        on_chunk: &mut |_| {},
    };
    assert!(resume(p, other, 1..7, &modes, control).is_err());
}

#[test]
fn a_study_with_a_missing_part_is_incomplete() {
    let p = prepared();
    let mut a = run(p, 1..3, &[Mode::Radar], &|| {});
    a.study = Some([1, 9]);
    let mut b = run(p, 5..7, &[Mode::Radar], &|| {});
    b.study = Some([1, 9]);
    let m = merge(&a, &b).unwrap();
    assert!(!m.is_complete());
    assert_eq!(m.missing_seeds(), [[3, 5], [7, 9]]);
    b.study = Some([1, 7]);
    assert!(merge(&a, &b).is_err());
}

/// A run that finished but says nothing about the flight (here a gate
/// that passes nothing, so no measurement is used) is recorded as lost,
/// with its reason, and kept out of every statistic: one diverged run
/// would otherwise own every RMS.
#[test]
fn a_meaningless_run_is_lost_not_averaged() {
    let mut scenario = Scenario::default();
    scenario.filter.gate = ascent_track::GateChoice::Component { k: 1e-9 };
    scenario.filter.lockout_guard = false;
    let p = Prepared::new(&scenario).unwrap();
    let acc = run(&p, 4..6, &[Mode::Radar], &|| {});
    let m = &acc.modes[0];
    assert_eq!(m.runs, 0);
    assert_eq!(m.lost_seeds.len(), 2, "{:?}", m.lost_seeds);
    assert_eq!(m.lost_seeds[0].0, 4);
    assert!(
        m.lost_seeds[0].1.contains("no measurement was used"),
        "{:?}",
        m.lost_seeds
    );
    let s = stats(&acc).to_json();
    assert_eq!(s["radar"]["lost"], 2);
    assert_eq!(s["radar"]["lost_seeds"][1]["seed"], 5);
    assert!(s["radar"]["cutoff"]["position_rms_m"].is_null());
}

/// A seed that failed keeps its error through a merge (in seed order) into
/// `stats.json`'s `failed_reasons`, beside `failed_seeds`.
#[test]
fn a_failed_seed_keeps_its_reason() {
    let fail = |seed: u64, why: &str| {
        let mut acc = Accumulators::new("x", &[Mode::Radar]);
        acc.seeds.push([seed, seed + 1]);
        acc.modes[0].failed_seeds.push(seed);
        acc.modes[0].failed_reasons.push((seed, why.to_string()));
        acc
    };
    let m = merge(&fail(8, "tracking: b"), &fail(7, "simulation: a")).unwrap();
    let s = stats(&m).to_json();
    assert_eq!(s["radar"]["failed"], 2);
    assert_eq!(s["radar"]["failed_seeds"], serde_json::json!([7, 8]));
    assert_eq!(s["radar"]["failed_reasons"][0]["seed"], 7);
    assert_eq!(s["radar"]["failed_reasons"][0]["reason"], "simulation: a");
    assert_eq!(s["radar"]["failed_reasons"][1]["reason"], "tracking: b");
}

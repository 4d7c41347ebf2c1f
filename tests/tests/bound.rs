//! The posterior Cramér–Rao bound along simulated flights (`[filter]
//! posterior_bound`): beside each filter's σ in a Monte Carlo, and off
//! unless asked for.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_study::montecarlo::{self, envelope, stats, Accumulators};
use ascent_track::{Mode, TrackConfig};
use std::sync::OnceLock;

const SEEDS: std::ops::Range<u64> = 1..7;

fn accumulators() -> &'static Accumulators {
    static CELL: OnceLock<Accumulators> = OnceLock::new();
    CELL.get_or_init(|| {
        let scenario = Scenario {
            filter: TrackConfig {
                posterior_bound: true,
                ..TrackConfig::default()
            },
            ..Scenario::default()
        };
        let prepared = Prepared::new(&scenario).unwrap();
        montecarlo::run(&prepared, SEEDS, &[Mode::Radar, Mode::Loose], &|| {})
    })
}

/// The bound is of the filter's own base model given every measurement;
/// the filter has fewer (its gates), more process noise (its bank's
/// other members) and no more: its σ cannot fall below the bound (2 %
/// for linearizing at the estimate instead of the truth).
#[test]
fn no_filter_is_more_certain_than_the_bound_of_its_own_model() {
    for m in &accumulators().modes {
        assert_eq!(m.runs, SEEDS.end - SEEDS.start, "{}", m.mode);
        for axis in 0..3 {
            let e = envelope(m, axis);
            assert!(e.t_s.len() > 50, "{} has {} reports", m.mode, e.t_s.len());
            for (i, t) in e.t_s.iter().enumerate() {
                let (sigma, bound) = (e.sigma_mean_m[i], e.bound_mean_m[i]);
                assert!(bound > 0.0, "{} axis {axis} t = {t}: bound {bound}", m.mode);
                assert!(
                    sigma >= 0.98 * bound,
                    "{} axis {axis} t = {t}: mean σ {sigma:.3} m below the bound {bound:.3} m",
                    m.mode
                );
            }
        }
    }
}

/// In steady flight with a receiver fix every second and no event, the
/// gates pass everything and the bank stays on its base model: the
/// filter's σ is then the bound itself, to the linearization point.
#[test]
fn in_steady_flight_the_bound_is_the_filters_sigma() {
    let loose = accumulators()
        .modes
        .iter()
        .find(|m| m.mode == Mode::Loose)
        .unwrap();
    for axis in 0..3 {
        let e = envelope(loose, axis);
        let steady: Vec<usize> = (0..e.t_s.len())
            .filter(|&i| (160.0..=260.0).contains(&e.t_s[i]))
            .collect();
        assert!(steady.len() >= 10);
        for i in steady {
            let ratio = e.sigma_mean_m[i] / e.bound_mean_m[i];
            assert!(
                (1.0 - ratio).abs() < 0.03,
                "axis {axis} t = {}: σ / bound = {ratio:.4}",
                e.t_s[i]
            );
        }
    }
}

/// `stats.json` carries the bound beside the RMS error: per report time
/// and axis, and at cutoff, where the radar error of six flights lies
/// within a factor of two of it (the simulator's dispersions are not the
/// filter's model, but of its size).
#[test]
fn stats_carry_the_bound_beside_the_error() {
    let s = stats(accumulators()).to_json();
    for mode in ["radar", "loose"] {
        let env = &s[mode]["envelopes"];
        let n = env["t_s"].as_array().unwrap().len();
        for axis in ["x", "y", "z"] {
            for key in ["error_rms_m", "sigma_mean_m", "bound_mean_m", "bound_rms_m"] {
                let v = env[axis][key].as_array().unwrap();
                assert_eq!(v.len(), n, "{mode} {axis} {key}");
                assert!(
                    v.iter().all(|x| x.as_f64().is_some()),
                    "{mode} {axis} {key}"
                );
            }
        }
    }
    let cutoff = &s["radar"]["cutoff"];
    let (rms, bound) = (
        cutoff["position_rms_m"].as_f64().unwrap(),
        cutoff["position_bound_m"].as_f64().unwrap(),
    );
    assert!(
        (0.5..2.0).contains(&(rms / bound)),
        "cutoff RMS {rms:.1} m against the bound {bound:.1} m"
    );
    assert!(cutoff["velocity_bound_mps"].as_f64().unwrap() > 0.0);
}

/// Off by default: no second recursion, no bound anywhere in the output.
#[test]
fn the_bound_is_computed_only_when_asked_for() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let launch = prepared.simulate_sensors(1, false).unwrap();
    let out = prepared.track(&launch, Mode::Radar, false).unwrap();
    assert!(out.deviations.iter().all(|r| r.bound_sigma.is_none()));
    assert!(out.cutoff.position_bound_m.is_none());
    let mut acc = Accumulators::new("s", &[Mode::Radar]);
    acc.modes[0].add_run(&out);
    let s = stats(&acc).to_json();
    assert!(s["radar"]["cutoff"]["position_bound_m"].is_null());
    assert!(s["radar"]["envelopes"]["x"]["bound_rms_m"]
        .as_array()
        .unwrap()
        .iter()
        .all(|v| v.is_null()));
}

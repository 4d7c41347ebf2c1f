//! A contingency in flight (the third stage loses a fifth of its thrust
//! at 400 s) and the operator's swap to the contingency table
//! (`Setup::with_swaps`, `ascent process --swap`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::contingency::Contingency;
use ascent_sim::launch::{Launch, Prepared};
use ascent_sim::scenario::Scenario;
use ascent_sim::variation::Burner;
use ascent_track::forces::specific_force_ssk;
use ascent_track::swap::{NominalSwap, SwapError};
use ascent_track::{track, Mode, TrackError, TrackOutput};
use std::sync::OnceLock;

const AT_S: f64 = 400.0;
const THRUST_REL: f64 = -0.2;
/// The swap, 49.5 s after the event: the tables are kilometres apart,
/// and no measurement shares its time (they come on whole seconds), so
/// the report there shows the state carried, before any update.
const SWAP_S: f64 = 449.5;
/// Reports this often, s, so that one falls on the swap.
const REPORT_S: f64 = 0.5;
/// The tables' free flight after cutoff, s (the scenario's `coast_s`).
const COAST_S: f64 = 30.0;

fn prepared() -> &'static (Prepared, Launch) {
    static CELL: OnceLock<(Prepared, Launch)> = OnceLock::new();
    CELL.get_or_init(|| {
        let scenario = Scenario {
            filter: ascent_track::TrackConfig {
                report_interval_s: REPORT_S,
                ..Default::default()
            },
            contingency: Some(Contingency {
                at_s: AT_S,
                stage: Burner::Upper,
                thrust_rel: THRUST_REL,
            }),
            ..Scenario::default()
        };
        let prepared = Prepared::new(&scenario).unwrap();
        let launch = prepared.simulate(3).unwrap();
        (prepared, launch)
    })
}

fn run(mode: Mode, swap_s: Option<f64>) -> Result<TrackOutput, TrackError> {
    let (p, launch) = prepared();
    let table = p.contingency_nominal.as_ref().unwrap();
    let swaps: Vec<NominalSwap> = swap_s
        .map(|t_s| NominalSwap {
            t_s,
            nominal: table,
            name: "contingency",
        })
        .into_iter()
        .collect();
    let setup = p.setup(Some(&launch.truth), true).with_swaps(&swaps);
    track(mode, setup, &launch.measurements)
}

/// The contingency table is the nominal flight up to the event; there the
/// specific force drops by the thrust's factor (same mass, no air at
/// 400 s), and the rest of the burn stretches by 1/0.8, as the rocket
/// equation says for the same Δv from the same propellant (gravity losses
/// of a nearly horizontal burn are second order).
#[test]
fn the_contingency_table_follows_the_rocket_equation() {
    let (p, _) = prepared();
    let (nominal, table) = (&p.nominal, p.contingency_nominal.as_ref().unwrap());
    let before = AT_S - 10.0;
    let (r0, r1) = (
        nominal.state_ssk(before).unwrap().0,
        table.state_ssk(before).unwrap().0,
    );
    assert!((r0 - r1).norm() < 1e-6, "{}", (r0 - r1).norm());
    let f_before = specific_force_ssk(table, AT_S - 1e-3).unwrap().norm();
    let f_after = specific_force_ssk(table, AT_S).unwrap().norm();
    let ratio = f_after / f_before;
    assert!((ratio - (1.0 + THRUST_REL)).abs() < 1e-3, "{ratio}");
    let cutoff = |n: &ascent_sim::ascent_core::nominal::Nominal| n.span_s().1 - COAST_S;
    let expected_s = AT_S + (cutoff(nominal) - AT_S) / (1.0 + THRUST_REL);
    let got_s = cutoff(table);
    assert!(
        (got_s - expected_s).abs() < 0.01 * (expected_s - AT_S),
        "cutoff {got_s:.2} s, rocket equation {expected_s:.2} s"
    );
}

/// The swap carries the estimate: at the swap time the reported deviation
/// moves by exactly the tables' offset (the absolute state stays), and
/// from then on the run follows the table the vehicle flies: every
/// measurement up to its end is taken, and the first orbit comes out
/// closer to the truth than without the swap.
#[test]
fn a_swap_carries_the_estimate_and_follows_the_contingency() {
    for mode in [Mode::Radar, Mode::Loose] {
        let plain = run(mode, None).unwrap();
        let swapped = run(mode, Some(SWAP_S)).unwrap();
        let at = |o: &TrackOutput| *o.deviations.iter().find(|r| r.t_s == SWAP_S).unwrap();
        let (a, b) = (at(&plain), at(&swapped));
        let moved =
            ((b.dx_m - a.dx_m).powi(2) + (b.dy_m - a.dy_m).powi(2) + (b.dz_m - a.dz_m).powi(2))
                .sqrt();
        let record = &swapped.swaps[0];
        assert!(record.applied, "{record:?}");
        assert!(record.table_offset_pos_m > 1e3, "{record:?}");
        assert!(
            (moved - record.table_offset_pos_m).abs() < 1e-3,
            "{mode}: moved {moved} m, tables {} m apart",
            record.table_offset_pos_m
        );
        let outside = |o: &TrackOutput| {
            o.measurements
                .iter()
                .filter(|m| m.reason == "outside_window")
                .count()
        };
        assert_eq!(outside(&swapped), 0, "{mode}");
        assert!(outside(&plain) > 0, "{mode}");
        let orbit_error = |o: &TrackOutput| {
            let e = o.orbit.as_ref().unwrap().error.unwrap();
            e.hmin_km.abs().max(e.hmax_km.abs())
        };
        let (e0, e1) = (orbit_error(&plain), orbit_error(&swapped));
        assert!(e1 < 0.5 * e0, "{mode}: orbit error {e0:.3} → {e1:.3} km");
        let nees = swapped.consistency.nees_mean.unwrap();
        assert!(nees < 12.0, "{mode}: NEES {nees:.2}");
        let nees0 = plain.consistency.nees_mean.unwrap();
        eprintln!(
            "{mode}: orbit error {e0:.3} → {e1:.3} km with the swap, NEES {nees0:.2} → {nees:.2}"
        );
    }
}

/// A table of another launch frame, or a swap time outside the tables,
/// is refused before the run, by name.
#[test]
fn a_swap_that_cannot_fit_is_refused() {
    let (p, launch) = prepared();
    let other = Prepared::new(&Scenario {
        liftoff: "2020-06-25T07:00:00 UTC".into(),
        ..Scenario::default()
    })
    .unwrap();
    for (t_s, table, want) in [
        (SWAP_S, &other.nominal, "launch site"),
        (
            1e5,
            p.contingency_nominal.as_ref().unwrap(),
            "outside the span",
        ),
    ] {
        let swaps = [NominalSwap {
            t_s,
            nominal: table,
            name: "B.csv",
        }];
        let setup = p.setup(None, true).with_swaps(&swaps);
        let e = track(Mode::Radar, setup, &launch.measurements).unwrap_err();
        assert!(matches!(e, TrackError::Swap(_)), "{e}");
        let text = e.to_string();
        assert!(text.contains("B.csv") && text.contains(want), "{text}");
    }
    assert!(matches!(
        ascent_track::swap::check_swap(
            &p.nominal,
            &NominalSwap {
                t_s: f64::NAN,
                nominal: &p.nominal,
                name: "x"
            }
        ),
        Err(SwapError::NotFinite { .. })
    ));
}

/// The stream's `swap_nominal` line does what `--swap` does: the same
/// swap record and the same last report as the batch run; a table the
/// session was not given, or a time already passed, is an error record.
#[test]
fn a_stream_swap_line_matches_the_batch_swap() {
    use ascent_track::stream::StreamSession;
    let (p, launch) = prepared();
    let table = p.contingency_nominal.clone().unwrap();
    let tables = vec![("engine-out".to_string(), table)];
    let setup = p.setup(Some(&launch.truth), true);
    let mut session = StreamSession::new(Mode::Loose, setup, 2.0, REPORT_S)
        .unwrap()
        .with_tables(&tables);
    let text = ascent_track::export::stream_ndjson(&launch.measurements, p.nominal.liftoff());
    let mut records = Vec::new();
    let mut swap_sent = false;
    for (i, line) in text.lines().enumerate() {
        records.extend(session.line(line, i + 1));
        if !swap_sent && line.contains("\"t_s\":300") {
            let swap = format!(r#"{{"kind":"swap_nominal","t_s":{SWAP_S},"table":"engine-out"}}"#);
            records.extend(session.line(&swap, 100_000));
            records.extend(session.line(
                r#"{"kind":"swap_nominal","t_s":500,"table":"abort"}"#,
                100_001,
            ));
            records.extend(session.line(
                r#"{"kind":"swap_nominal","t_s":100,"table":"engine-out"}"#,
                100_002,
            ));
            swap_sent = true;
        }
    }
    records.extend(session.finish().unwrap());
    let of_type = |t: &'static str| records.iter().filter(move |r| r["type"] == t);
    assert_eq!(of_type("swap_scheduled").count(), 1);
    let errors: Vec<String> = of_type("error")
        .filter(|r| r["line"].as_u64() > Some(99_999))
        .map(|r| r["reason"].to_string())
        .collect();
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(errors[0].contains("no table \\\"abort\\\""), "{errors:?}");
    assert!(errors[1].contains("already at"), "{errors:?}");
    let swaps: Vec<_> = of_type("swap").collect();
    let batch = run(Mode::Loose, Some(SWAP_S)).unwrap();
    assert_eq!(swaps.len(), 1);
    let offset = swaps[0]["table_offset_pos_m"].as_f64().unwrap();
    assert!((offset - batch.swaps[0].table_offset_pos_m).abs() < 1e-9);
    let last = of_type("report").next_back().unwrap();
    let end = batch.deviations.last().unwrap();
    assert_eq!(last["t_s"].as_f64(), Some(end.t_s));
    assert!((last["dy_m"].as_f64().unwrap() - end.dy_m).abs() < 1e-6);
}

/// The bank of the nominal and the contingency table, tracked side by
/// side, on `launch`: the switches and the run of the table chosen.
fn bank_run(launch: &Launch, mode: Mode) -> ascent_track::bank::BankOutput {
    let (p, _) = prepared();
    let tables = [
        ("nominal", &p.nominal),
        ("engine-out", p.contingency_nominal.as_ref().unwrap()),
    ];
    let setup = p.setup(Some(&launch.truth), true);
    ascent_track::bank::track_bank(
        mode,
        setup,
        &tables,
        &launch.measurements,
        ascent_track::bank::BankConfig::default(),
    )
    .unwrap()
}

/// The automatic choice: on the contingency flight the bank switches to
/// the engine-out table within 20 s of the event, in every mode, and the
/// chosen run stays consistent; on nominal flights of the default
/// scenario it never switches.
#[test]
fn the_bank_switches_within_20_s_and_never_on_a_nominal_flight() {
    let (_, launch) = prepared();
    for mode in [Mode::Loose, Mode::Tight, Mode::Radar] {
        let bank = bank_run(launch, mode);
        let s = &bank.record.switches;
        assert_eq!(s.len(), 1, "{mode}: {s:?}");
        assert_eq!(s[0].to, "engine-out");
        let delay_s = s[0].t_s - AT_S;
        // Radar alone sees a 2.6 m/s² step later: ½·a·t² reaches its
        // 60-m range σ after 7 s, and the nominal's manoeuvring member
        // follows part of it.
        let within_s = 20.0;
        assert!(
            (0.0..=within_s).contains(&delay_s),
            "{mode}: switched {delay_s:.1} s after"
        );
        let chosen = bank.into_chosen().unwrap();
        let nees = chosen.consistency.nees_mean.unwrap();
        assert!(nees < 12.0, "{mode}: NEES {nees:.2}");
        eprintln!("{mode}: switched {delay_s:.1} s after the event, NEES {nees:.2}");
    }
    let normal = Prepared::new(&Scenario {
        filter: prepared().0.scenario.filter,
        ..Scenario::default()
    })
    .unwrap();
    // Radar alone is the mode whose bank moves most on nominal flights
    // (over 200 launches: docs/fusion.md, "A bank of tables").
    for seed in 1..=4 {
        let launch = normal.simulate(seed).unwrap();
        let bank = bank_run(&launch, Mode::Radar);
        let worst = bank
            .record
            .rows
            .iter()
            .map(|r| r.probabilities[1])
            .fold(0.0, f64::max);
        let switches = &bank.record.switches;
        assert!(switches.is_empty(), "seed {seed}: {switches:?}");
        eprintln!("seed {seed} radar: engine-out at most {worst:.3}");
    }
}

/// The issue's Monte Carlo check, too long for CI (≈ 2 min here): over
/// 200 launches of the default scenario, in every mode, the bank never
/// leaves the nominal. Run with `cargo test --release -p ascent-tests
/// --test workspace -- --ignored contingency`.
#[test]
#[ignore]
fn the_bank_never_switches_over_200_default_launches() {
    use rayon::prelude::*;
    let normal = Prepared::new(&Scenario::default()).unwrap();
    let worst: Vec<[f64; 3]> = (1..=200u64)
        .into_par_iter()
        .map(|seed| {
            let launch = normal.simulate(seed).unwrap();
            [Mode::Radar, Mode::Loose, Mode::Tight].map(|mode| {
                let bank = bank_run(&launch, mode);
                assert!(bank.record.switches.is_empty(), "seed {seed} {mode}");
                let p = bank.record.rows.iter().map(|r| r.probabilities[1]);
                p.fold(0.0, f64::max)
            })
        })
        .collect();
    for (k, mode) in ["radar", "loose", "tight"].iter().enumerate() {
        let max = worst.iter().map(|w| w[k]).fold(0.0, f64::max);
        eprintln!("{mode}: highest engine-out probability over 200 launches {max:.3}");
    }
}

/// The stream's bank (`StreamSession::with_bank`, `ascent stream --bank`)
/// does what the batch bank does: one `table_switch` record at the batch
/// bank's switch time, the last report that of the chosen run, and
/// `swap_nominal` lines refused.
#[test]
fn the_stream_bank_switches_as_the_batch_bank_does() {
    use ascent_track::stream::StreamSession;
    let (p, launch) = prepared();
    let tables = vec![(
        "engine-out".to_string(),
        p.contingency_nominal.clone().unwrap(),
    )];
    let setup = p.setup(Some(&launch.truth), true);
    let mut session = StreamSession::with_bank(Mode::Loose, setup, &tables, 2.0, 10.0).unwrap();
    let text = ascent_track::export::stream_ndjson(&launch.measurements, p.nominal.liftoff());
    let mut records = Vec::new();
    for (i, line) in text.lines().enumerate() {
        records.extend(session.line(line, i + 1));
    }
    records.extend(session.line(
        r#"{"kind":"swap_nominal","t_s":590,"table":"engine-out"}"#,
        100_000,
    ));
    records.extend(session.finish().unwrap());
    let switches: Vec<_> = records
        .iter()
        .filter(|r| r["type"] == "table_switch")
        .collect();
    let batch = bank_run(launch, Mode::Loose);
    assert_eq!(switches.len(), 1, "{switches:?}");
    assert_eq!(
        switches[0]["t_s"].as_f64(),
        Some(batch.record.switches[0].t_s)
    );
    assert_eq!(switches[0]["to"], "engine-out");
    let refused = records.iter().find(|r| r["line"] == 100_000).unwrap();
    assert!(
        refused["reason"]
            .to_string()
            .contains("chooses the table itself"),
        "{refused}"
    );
    let chosen = batch.into_chosen().unwrap();
    let last = records.iter().rfind(|r| r["type"] == "report").unwrap();
    let end = chosen.deviations.last().unwrap();
    assert_eq!(last["t_s"].as_f64(), Some(end.t_s));
    assert!((last["dx_m"].as_f64().unwrap() - end.dx_m).abs() < 1e-6);
}

//! Data no one here made, through `ascent process` with the defaults:
//! a real Falcon 9 ascent (CRS-9) tracked against another real flight as
//! its nominal (CRS-8), and Orekit's coasting arc scored against Orekit's
//! own truth and result (testdata/realascent, testdata/peer-ballistic).
//! The bounds are what the filter achieves now with a margin; where the
//! goal of issue 16 is tighter, the comment says so.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_track::process::{process_files, process_files_with, FileInputs, ProcessOptions};
use ascent_track::records::DispositionKind;
use ascent_track::{Mode, ReceiverModel, TrackConfig, TrackOutput};
use std::collections::HashSet;
use std::path::PathBuf;

fn data(case: &str, file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../testdata")
        .join(case)
        .join(file)
}

fn rows(path: &PathBuf) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn crs9(mode: Mode) -> TrackOutput {
    tracked("realascent/crs8_crs9", mode)
}

/// `ascent process --smooth` of a real pair's folder, with its truth.
fn tracked(case: &str, mode: Mode) -> TrackOutput {
    let inputs = FileInputs {
        nominal: data(case, "nominal.csv"),
        stations: data(case, "stations.csv"),
        radar: vec![data(case, "radar.csv")],
        pvt: (mode == Mode::Loose).then(|| data(case, "pvt.csv")),
        truth: Some(data(case, "truth.csv")),
        ..FileInputs::default()
    };
    let (config, receiver) = (TrackConfig::default(), ReceiverModel::default());
    let options = ProcessOptions {
        smooth: true,
        ..Default::default()
    };
    let mut out = process_files_with(&inputs, &[mode], &config, &receiver, options).unwrap();
    out.outputs.remove(0)
}

/// (time, station) of every injected gross error of a pair.
fn gross(case: &str) -> HashSet<(i64, String)> {
    rows(&data(case, "gross.csv"))
        .into_iter()
        .map(|r| {
            (
                (r[0].parse::<f64>().unwrap() * 1e3).round() as i64,
                r[1].clone(),
            )
        })
        .collect()
}

/// Good measurements rejected and the longest run of them on one channel,
/// per kind (radar, pvt); gross errors used.
fn rejections(out: &TrackOutput) -> ([(usize, usize, usize); 2], usize) {
    pair_rejections("realascent/crs8_crs9", out)
}

/// As [`rejections`], for the pair in folder `case`.
fn pair_rejections(case: &str, out: &TrackOutput) -> ([(usize, usize, usize); 2], usize) {
    let gross = gross(case);
    let mut counts = [(0, 0, 0); 2];
    let mut runs: std::collections::HashMap<String, usize> = Default::default();
    let mut gross_used = 0;
    for m in &out.measurements {
        let station = m.channel.strip_prefix("radar:");
        let key = (
            (m.t_s * 1e3).round() as i64,
            station.unwrap_or("").to_string(),
        );
        if station.is_some() && gross.contains(&key) {
            gross_used += (m.disposition == DispositionKind::Used) as usize;
            continue;
        }
        if m.disposition == DispositionKind::RejectedStage1 {
            continue;
        }
        let c = &mut counts[station.is_none() as usize];
        let rejected = m.disposition != DispositionKind::Used;
        c.0 += 1;
        c.1 += rejected as usize;
        let run = runs.entry(m.channel.clone()).or_default();
        *run = if rejected { *run + 1 } else { 0 };
        c.2 = c.2.max(*run);
    }
    (counts, gross_used)
}

/// Radar only on CRS-9: consistent (the goal NEES ≤ 9 on the six
/// NSSK axes; the full 6 × 6 NEES here is 4.6), no report beyond 3σ (goal
/// ≤ 5 %; 7 % while a staging's step was taken at its window's end), good
/// radar data kept (goal ≤ 1.5 %: 0.7 %), no lock-out, every gross error
/// rejected.
#[test]
fn radar_tracks_a_real_flight_it_was_not_tuned_on() {
    let out = crs9(Mode::Radar);
    let c = out.consistency;
    let nees = c.nees_mean.unwrap();
    let beyond = c.beyond_3sigma_share.unwrap();
    let ([(good, rejected, run), _], gross_used) = rejections(&out);
    eprintln!("CRS-9 radar: NEES {nees:.2}, beyond 3σ {beyond:.3}, {rejected} of {good} good rejected, longest run {run}");
    assert!(nees < 9.0, "NEES {nees}");
    assert!(beyond <= 0.05, "{beyond}");
    assert!((rejected as f64) < 0.015 * good as f64);
    assert!(run < 10 && gross_used == 0);
    // After the flight, the smoother (--smooth) on the same run.
    let s = out.smoothed.unwrap();
    let (f, r) = (s.filtered, s.smoothed);
    let (fe, re) = (
        f.position_error_rms_m.unwrap(),
        r.position_error_rms_m.unwrap(),
    );
    let nees = r.nees_mean.unwrap();
    eprintln!("CRS-9 radar smoothed: position error RMS {fe:.1} → {re:.1} m, NEES {nees:.2}");
    assert!(re < 0.8 * fe && nees < 9.0, "{re} vs {fe}, NEES {nees}");
}

/// Radar and receiver fixes on CRS-9: consistent (goal NEES ≤ 9: 7.4, the
/// receiver's bias shaped as its fixes' covariance, isotropic here), no
/// lock-out of the receiver (the fixed model rejected 81 % of the fixes),
/// fixes kept (goal ≤ 2 %: 0.9 %), every gross error rejected, reports
/// beyond 3σ ≤ 5 % (2 %; 12 % with the bias's τ at 3600 s, the cross-plane
/// drift of this receiver's bias draw: docs/fusion.md, session 25).
#[test]
fn loose_does_not_lock_out_the_receiver_on_a_real_flight() {
    let out = crs9(Mode::Loose);
    let nees = out.consistency.nees_mean.unwrap();
    let beyond = out.consistency.beyond_3sigma_share.unwrap();
    let ([_, (fixes, rejected, run)], gross_used) = rejections(&out);
    eprintln!(
        "CRS-9 loose: NEES {nees:.2}, beyond 3σ {beyond:.3}, {rejected} of {fixes} fixes \
         rejected, longest run {run}"
    );
    assert!(nees < 9.0, "NEES {nees}");
    assert!(beyond <= 0.05, "{beyond}");
    assert!(
        (rejected as f64) < 0.02 * fixes as f64,
        "{rejected} of {fixes}"
    );
    assert!(run < 10 && gross_used == 0);
}

/// A third real flight (testdata/realascent/README.md, "More real
/// flights"): CRS-10 against CRS-9 as its nominal, radar and fixes. The two
/// flights cut off and ignite their second stages at the same instants but
/// fly them differently. Taken at its window's end, the step of SES threw
/// away what 12 s of fixes had taught the filter of the second stage: a
/// 4.4 m/s velocity error 16 s after SES, four fixes rejected in a row and
/// the guard's firing (now 0.35 m/s, two in a row at most, no firing).
#[test]
fn loose_follows_a_real_second_stage_ignition() {
    let case = "realascent/crs9_crs10";
    let out = tracked(case, Mode::Loose);
    let (_, worst_mps) = worst_errors(case, &out, 150.0..=200.0);
    let nees = out.consistency.nees_mean.unwrap();
    let ([_, (fixes, rejected, run)], gross_used) = pair_rejections(case, &out);
    eprintln!(
        "CRS-10 on CRS-9 loose: worst velocity error 150–200 s {worst_mps:.2} m/s, NEES {nees:.2}, \
         {rejected} of {fixes} fixes rejected, longest run {run}, {} guard firings",
        out.recoveries.len()
    );
    assert!(worst_mps < 1.0, "{worst_mps} m/s");
    assert!(nees < 9.0, "NEES {nees}");
    assert!(
        (rejected as f64) < 0.02 * fixes as f64,
        "{rejected} of {fixes}"
    );
    assert!(run < 4 && gross_used == 0);
}

/// The worst error of the 1-Hz trajectory against the pair's truth over
/// `span` s: position (m) and velocity (m/s).
fn worst_errors(case: &str, out: &TrackOutput, span: std::ops::RangeInclusive<f64>) -> (f64, f64) {
    let truth: Vec<[f64; 7]> = rows(&data(case, "truth.csv"))
        .iter()
        .map(|r| std::array::from_fn(|k| r[k].parse().unwrap()))
        .collect();
    let norm = |v: [f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (out.trajectory.iter())
        .filter(|r| span.contains(&r.t_s))
        .filter_map(|r| {
            let t = truth.iter().find(|t| (t[0] - r.t_s).abs() < 1e-6)?;
            Some((
                norm([r.x_m - t[1], r.y_m - t[2], r.z_m - t[3]]),
                norm([r.vx_mps - t[4], r.vy_mps - t[5], r.vz_mps - t[6]]),
            ))
        })
        .fold((0.0, 0.0), |(p, v), (dp, dv)| (p.max(dp), v.max(dv)))
}

/// CRS-9 against CRS-14 as its nominal (`testdata/realascent/crs14_crs9`):
/// the real MECO and SES 21 s before the nominal's, ≈ 30 m/s² the filter
/// does not expect. The guard widened P after five rejected fixes, and the
/// trajectory was 800 m and 130 m/s off at 150 s (NEES 241 over the
/// flight); the step test takes the step at the second rejected fix
/// (15 m and 33 m/s at worst, at the first).
#[test]
fn loose_takes_a_staging_21_s_before_the_nominals() {
    let case = "realascent/crs14_crs9";
    let out = tracked(case, Mode::Loose);
    let (worst_m, worst_mps) = worst_errors(case, &out, 140.0..=200.0);
    // Once the step is taken (145 s): the velocity back within the fixes'.
    let (_, after_mps) = worst_errors(case, &out, 146.0..=200.0);
    let nees = out.consistency.nees_mean.unwrap();
    let ([_, (fixes, rejected, run)], gross_used) = pair_rejections(case, &out);
    let steps: Vec<f64> = (out.recoveries.iter())
        .filter(|r| r.rule == ascent_fusion::RecoveryRule::Step)
        .map(|r| r.t_s)
        .collect();
    eprintln!(
        "CRS-9 on CRS-14 loose: worst error 140–200 s {worst_m:.1} m, {worst_mps:.2} m/s \
         ({after_mps:.2} m/s from 146 s), NEES {nees:.2}, \
         {rejected} of {fixes} fixes rejected, longest run {run}, steps at {steps:?} s"
    );
    // The first fix after the real MECO is a second of 30 m/s² late.
    assert!(
        worst_m < 50.0 && worst_mps < 50.0,
        "{worst_m} m, {worst_mps} m/s"
    );
    assert!(after_mps < 3.0, "{after_mps} m/s");
    assert!(nees < 9.0, "NEES {nees}");
    assert!(
        steps.iter().any(|t| (143.0..=147.0).contains(t)),
        "{steps:?}"
    );
    assert!(run <= 2 && gross_used == 0, "run {run}");
}

/// Orekit's coasting arc, radar only: at least as accurate as Orekit's
/// own EKF over 300–600 s (1.277 m, 0.00718 m/s), and no good row lost
/// at acquisition though the nominal starts 509 m and 9 m/s off.
#[test]
fn a_coasting_arc_is_tracked_as_well_as_orekit_does() {
    let case = "peer-ballistic";
    let inputs = FileInputs {
        nominal: data(case, "nominal.csv"),
        stations: data(case, "stations.csv"),
        radar: vec![data(case, "radar.csv")],
        ..FileInputs::default()
    };
    let out = process_files(
        &inputs,
        &[Mode::Radar],
        &TrackConfig::default(),
        &ReceiverModel::default(),
    )
    .unwrap()
    .outputs
    .remove(0);
    let truth: Vec<[f64; 7]> = rows(&data(case, "truth.csv"))
        .iter()
        .map(|r| std::array::from_fn(|k| r[k].parse().unwrap()))
        .collect();
    let (mut ep, mut ev, mut n) = (0.0, 0.0, 0);
    for row in out
        .trajectory
        .iter()
        .filter(|r| (300.0..=600.0).contains(&r.t_s))
    {
        let t = truth
            .iter()
            .find(|t| (t[0] - row.t_s).abs() < 1e-6)
            .unwrap();
        let dp = [row.x_m - t[1], row.y_m - t[2], row.z_m - t[3]];
        let dv = [row.vx_mps - t[4], row.vy_mps - t[5], row.vz_mps - t[6]];
        ep += dp.iter().map(|v| v * v).sum::<f64>();
        ev += dv.iter().map(|v| v * v).sum::<f64>();
        n += 1;
    }
    let (pos_rms, vel_rms) = ((ep / n as f64).sqrt(), (ev / n as f64).sqrt());
    // Gross flags from Orekit's own file: (time, station) → range or angles gross.
    let flagged: HashSet<(i64, String)> = rows(&data(case, "meas_clean.csv"))
        .into_iter()
        .filter(|r| r[8] == "1" || r[9] == "1" || r[8] == "True" || r[9] == "True")
        .map(|r| {
            (
                (r[0].parse::<f64>().unwrap() * 1e3).round() as i64,
                r[1].clone(),
            )
        })
        .collect();
    let good_rejected: Vec<f64> = out
        .measurements
        .iter()
        .filter(|m| m.disposition != DispositionKind::Used)
        .filter(|m| {
            let station = m.channel.trim_start_matches("radar:").to_string();
            !flagged.contains(&((m.t_s * 1e3).round() as i64, station))
        })
        .map(|m| m.t_s)
        .collect();
    eprintln!(
        "peer arc: {pos_rms:.3} m, {vel_rms:.5} m/s RMS; {} good rows rejected, first at {:?} s",
        good_rejected.len(),
        good_rejected.first()
    );
    assert_eq!(flagged.len(), 36, "Orekit's file flags 36 gross rows");
    assert!(
        pos_rms <= 1.277 && vel_rms <= 0.00718,
        "{pos_rms} {vel_rms}"
    );
    assert!(
        good_rejected.iter().all(|&t| t >= 10.0),
        "{good_rejected:?}"
    );
    assert!(good_rejected.len() <= 20, "{}", good_rejected.len());
}

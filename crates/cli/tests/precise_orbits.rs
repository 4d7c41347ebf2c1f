//! `ascent process --sp3`: tight mode with the precise orbits and clocks
//! instead of the broadcast ones. The simulator's receiver sees the SP3's
//! satellites (its truth), so the broadcast orbit and clock errors (≈ 1 m)
//! leave the innovations and the cutoff error shrinks. And the receiver
//! clock tight mode writes (`clock_tight.csv`) against single-epoch fixes.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use common::*;

const NAV: &str = "testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz";
const SP3: &str = "testdata/gnss/GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz";

fn tight(sim: &std::path::Path, out: &std::path::Path, sp3: bool) -> serde_json::Value {
    let f = |name: &str| sim.join(name).display().to_string();
    let mut args = vec![
        "process".to_string(),
        "--nominal".into(),
        f("nominal.csv"),
        "--stations".into(),
        f("stations.csv"),
        "--radar".into(),
        f("radar.csv"),
        "--nav".into(),
        NAV.into(),
        "--gnss-obs".into(),
        f("gnss_obs.rnx"),
        "--truth".into(),
        f("truth.csv"),
        "--mode".into(),
        "tight".into(),
        "--out".into(),
        out.display().to_string(),
    ];
    if sp3 {
        args.extend(["--sp3".into(), SP3.into()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = ascent(&args);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    serde_json::from_str::<serde_json::Value>(&text).unwrap()["modes"]["tight"].clone()
}

#[test]
fn precise_orbits_take_the_broadcast_errors_out() {
    let (dir, scenario) = folder_with_scenario("sp3");
    let sim = dir.join("sim");
    let (code, _, err) = ascent(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        sim.to_str().unwrap(),
        "--seed",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    let broadcast = tight(&sim, &dir.join("broadcast"), false);
    let precise = tight(&sim, &dir.join("precise"), true);
    let get = |v: &serde_json::Value, a: &str, b: &str| v[a][b].as_f64().unwrap();
    // Seed 3: cutoff 2.24 → 0.81 m, NIS 0.91 → 0.82 (measured).
    let (e_b, e_p) = (
        get(&broadcast, "cutoff", "position_error_m"),
        get(&precise, "cutoff", "position_error_m"),
    );
    assert!(e_p < 0.6 * e_b, "cutoff error {e_b} m → {e_p} m");
    let (n_b, n_p) = (
        get(&broadcast, "consistency", "nis_mean"),
        get(&precise, "consistency", "nis_mean"),
    );
    assert!(n_p < n_b, "NIS {n_b} → {n_p}");
    clock_agrees_with_single_epoch_fixes(&sim, &dir.join("broadcast"));
    // Without --nav the GLONASS channels and group delays are missing.
    let (code, _, err) = ascent(&[
        "process",
        "--nominal",
        sim.join("nominal.csv").to_str().unwrap(),
        "--stations",
        sim.join("stations.csv").to_str().unwrap(),
        "--radar",
        sim.join("radar.csv").to_str().unwrap(),
        "--sp3",
        SP3,
        "--out",
        dir.join("x").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("--sp3 needs --nav"), "{err}");
}

/// `clock_tight.csv` against an independent estimate of the same clock:
/// single-point positioning of each epoch of the simulated receiver's
/// observation file on its own (no filter, no dynamics).
fn clock_agrees_with_single_epoch_fixes(sim: &std::path::Path, run: &std::path::Path) {
    use ascent_gnss::spp::{solve_position, SppConfig};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let nav = ascent_gnss::nav::read_nav(&root.join(NAV)).unwrap();
    let b = ascent_gnss::Broadcast::new(&nav);
    let cfg = SppConfig {
        corrections: ascent_gnss::model::Corrections {
            klobuchar: b.klobuchar(),
            troposphere: true,
        },
        ..SppConfig::default()
    };
    let obs = ascent_gnss::obs::read_obs(&sim.join("gnss_obs.rnx")).unwrap();
    let text = std::fs::read_to_string(run.join("clock_tight.csv")).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("t_s,clock_bias_m,sigma_clock_bias_m"));
    let filter: Vec<(f64, f64, f64)> = lines
        .map(|l| {
            let c: Vec<f64> = l.split(',').take(3).map(|v| v.parse().unwrap()).collect();
            (c[0], c[1], c[2])
        })
        .collect();
    let t0 = obs.epochs[0].epoch;
    let first_s = filter[0].0;
    let mut diffs = Vec::new();
    for ep in obs.epochs.iter().step_by(10) {
        let Ok(fix) = solve_position(&b, ep, &cfg, Default::default()) else {
            continue;
        };
        let t = first_s + (ep.epoch - t0).to_seconds();
        let Some(&(_, bias, sigma)) = filter.iter().find(|(tf, _, _)| (tf - t).abs() < 1e-3) else {
            continue;
        };
        diffs.push(((fix.clock_bias_m - bias).abs(), sigma));
    }
    assert!(diffs.len() > 30, "{} epochs compared", diffs.len());
    diffs.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Single-epoch SPP clocks scatter by metres (σ_pr 2 m over ~10
    // satellites, geometry). Measured, seed 3: median 1.06 m, worst 2.59 m
    // over 52 epochs.
    let median = diffs[diffs.len() / 2].0;
    assert!(median < 2.0, "median |filter − SPP| {median} m");
    assert!(diffs.iter().all(|d| d.0 < 5.0), "worst {:?}", diffs.last());
}

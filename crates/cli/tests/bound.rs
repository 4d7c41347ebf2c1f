//! `[filter] posterior_bound` from the command line: `ascent process
//! --truth` writes the bound beside the filter's σ, and `ascent
//! montecarlo` its envelopes (`stats.json`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use common::*;

#[test]
fn process_with_a_truth_writes_the_bound_beside_the_sigma() {
    let (dir, scenario) = folder_with_scenario("bound");
    let text = std::fs::read_to_string(&scenario).unwrap();
    assert!(
        text.contains("posterior_bound = false"),
        "documented in the default"
    );
    std::fs::write(
        &scenario,
        text.replace("posterior_bound = false", "posterior_bound = true"),
    )
    .unwrap();
    let (sim, out) = (dir.join("sim"), dir.join("out"));
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let scenario_arg = s(&scenario);
    let (code, _, err) = ascent(&[
        "simulate",
        "--scenario",
        &scenario_arg,
        "--out",
        &s(&sim),
        "--seed",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    let f = |name: &str| s(&sim.join(name));
    let (code, _, err) = ascent(&[
        "process",
        "--scenario",
        &scenario_arg,
        "--nominal",
        &f("nominal.csv"),
        "--stations",
        &f("stations.csv"),
        "--radar",
        &f("radar.csv"),
        "--truth",
        &f("truth.csv"),
        "--mode",
        "radar",
        "--out",
        &s(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("deviations_radar.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (sx, bx) = (col("sx_m"), col("bound_sx_m"));
    assert!(
        col("bound_svz_mps") > col("nees"),
        "appended after the truth"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert!(rows.len() > 50);
    for r in &rows {
        assert!(
            r[bx] > 0.0 && r[bx] <= 1.02 * r[sx],
            "t = {}: {} > {}",
            r[0],
            r[bx],
            r[sx]
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let cutoff = &summary["modes"]["radar"]["cutoff"];
    let bound = cutoff["position_bound_m"].as_f64().unwrap();
    assert!(bound > 0.0 && bound <= 1.02 * cutoff["position_sigma_m"].as_f64().unwrap());
}

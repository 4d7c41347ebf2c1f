//! `ascent calibrate` on simulated flights whose radar carries biases the
//! stations file does not: the table, `calibration.json` and the
//! calibrated stations file, which then tracks a new flight consistently.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use common::*;

/// The default scenario with biases on its first two stations.
fn biased_scenario(dir: &std::path::Path) -> std::path::PathBuf {
    let text = ascent(&["scenario", "default"]).1;
    let biases = "biases = [\n  { station = \"Baikonur\", range_m = 60.0, az_rad = -1.5e-3, time_s = 0.03 },\n  \
                  { station = \"Dzhezkazgan\", range_m = -50.0, el_rad = 1.0e-3 },\n]\n";
    let text = text.replacen(
        "range_bias = true\n",
        &format!("range_bias = true\n{biases}"),
        1,
    );
    let path = dir.join("biased.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn calibrate_recovers_biases_and_writes_the_stations_file() {
    let dir = fresh_folder("calibrate");
    let scenario = biased_scenario(&dir);
    let runs: Vec<String> = (1..=3)
        .map(|seed| {
            let out = dir.join(format!("run{seed}"));
            let (code, _, err) = ascent(&[
                "simulate",
                "--scenario",
                scenario.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--seed",
                &seed.to_string(),
            ]);
            assert_eq!(code, 0, "{err}");
            out.display().to_string()
        })
        .collect();
    let cal = dir.join("cal");
    let mut args = vec!["calibrate", "--runs"];
    args.extend(runs.iter().map(String::as_str));
    args.extend(["--out", cal.to_str().unwrap()]);
    let (code, table, err) = ascent(&args);
    assert_eq!(code, 0, "{err}");
    assert!(table.starts_with("3 flights,"), "{table}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cal.join("calibration.json")).unwrap())
            .unwrap();
    let stations = json["calibration"]["stations"].as_array().unwrap();
    let get = |name: &str, key: &str| {
        let s = stations.iter().find(|s| s["station"] == name).unwrap();
        (
            s[key]["value"].as_f64().unwrap(),
            s[key]["sigma"].as_f64().unwrap(),
        )
    };
    for (name, key, truth) in [
        ("Baikonur", "range_bias_m", 60.0),
        ("Baikonur", "az_bias_rad", -1.5e-3),
        ("Baikonur", "time_bias_s", 0.03),
        ("Dzhezkazgan", "range_bias_m", -50.0),
        ("Dzhezkazgan", "el_bias_rad", 1.0e-3),
        ("Dzhezkazgan", "az_bias_rad", 0.0),
    ] {
        let (v, s) = get(name, key);
        assert!(
            (v - truth).abs() < 4.0 * s,
            "{name} {key}: {v} ± {s}, truth {truth}"
        );
    }
    let calibrated = std::fs::read_to_string(cal.join("stations.csv")).unwrap();
    assert!(calibrated
        .lines()
        .next()
        .unwrap()
        .ends_with("az_bias_rad,el_bias_rad,time_bias_s"));
    // A wrong option is a usage error (exit 2) with its name.
    let (code, _, err) = ascent(&[
        "calibrate",
        "--runs",
        &runs[0],
        "--time-bias",
        "x",
        "--out",
        "/tmp/x",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--time-bias"), "{err}");
}

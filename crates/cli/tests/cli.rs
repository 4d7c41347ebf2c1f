//! The binary's contract: exit codes and `error: FILE:LINE:` messages.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use crate::common;
use common::*;

/// [`folder_with_scenario`] with one simulated launch in its `sim`;
/// returns the folder and `sim`.
fn simulated(tag: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let (dir, scenario) = folder_with_scenario(tag);
    let sim = dir.join("sim");
    let sc = scenario.to_str().unwrap();
    let (code, _, err) = ascent(&["simulate", "--scenario", sc, "--out", sim.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    (dir, sim)
}

/// `ascent process` in radar mode on a nominal, stations and radar file,
/// into `out`.
fn process_radar(files: [&str; 3], out: &std::path::Path) -> (i32, String, String) {
    let [nominal, stations, radar] = files;
    ascent(&[
        "process",
        "--nominal",
        nominal,
        "--stations",
        stations,
        "--radar",
        radar,
        "--mode",
        "radar",
        "--out",
        out.to_str().unwrap(),
    ])
}

/// The nominal, stations and radar CSV of a simulated folder.
fn sim_files(sim: &std::path::Path) -> [String; 3] {
    ["nominal.csv", "stations.csv", "radar.csv"].map(|f| sim.join(f).to_str().unwrap().to_string())
}

/// A filter value the TOML types allow but the filter refuses is refused
/// by `ascent process`, naming the scenario file (before: the value alone;
/// and a negative bank scale silently ran without the bank).
#[test]
fn process_names_the_scenario_whose_filter_value_is_refused() {
    let (dir, sim) = simulated("process-bad-filter");
    let text = std::fs::read_to_string(dir.join("scenario.toml")).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        text.replacen("noise_scale = 10.0", "noise_scale = -1.0", 1),
    )
    .unwrap();
    let files = sim_files(&sim);
    let (code, _, err) = ascent(&[
        "process",
        "--scenario",
        bad.to_str().unwrap(),
        "--nominal",
        &files[0],
        "--stations",
        &files[1],
        "--radar",
        &files[2],
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    let want = format!("error: {}: ", bad.display());
    assert!(
        err.starts_with(&want) && err.contains("model noise scale = -1"),
        "{err}"
    );
}

/// Starts `ascent stream` in radar mode on a free loopback port, under
/// `cmd` (the binary itself, or a launcher such as prlimit), and returns
/// the child and the address it says it listens on.
fn listening_stream(
    mut cmd: Command,
    scenario: &std::path::Path,
    reconnect_s: &str,
) -> (std::process::Child, String) {
    let mut child = cmd
        .args(["stream", "--scenario", scenario.to_str().unwrap()])
        .args(["--listen", "127.0.0.1:0", "--mode", "radar"])
        .args(["--reconnect-s", reconnect_s])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Port 0 asks the system for a port; the stream says which on stderr.
    let mut said = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(child.stderr.take().unwrap()),
        &mut said,
    )
    .unwrap();
    let addr = said
        .trim()
        .strip_prefix("ascent stream: listening on ")
        .unwrap_or_else(|| panic!("{said}"))
        .to_string();
    (child, addr)
}

#[test]
fn inspect_describes_a_nominal_table() {
    let (code, out, _) = ascent(&["inspect", "testdata/nominal/two_cubic_arcs_ssk.csv"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("given in SSK") && out.contains("12 rows"),
        "{out}"
    );
    assert!(out.contains("discontinuities at: [50.0]"), "{out}");
}

#[test]
fn malformed_nominal_exits_1_with_file_and_line() {
    let dir = fresh_folder("cli-test");
    let bad = dir.join("bad_nominal.csv");
    std::fs::write(
        &bad,
        "# frame: SSK\n# epoch: 1998-01-29T16:33:42 UTC\n# site_lat_deg: 45.9\n# site_lon_deg: 63.3\n\
         # site_alt_m: 90\n# azimuth_deg: 62\nt_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n\
         0,0,0,0,0,0,0\n10,1,1,1,1,1,1\n5,2,2,2,2,2,2\n",
    )
    .unwrap();
    let (code, out, err) = ascent(&["inspect", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(out.is_empty(), "{out}");
    let expected = format!("error: {}:10: ", bad.display());
    assert!(err.starts_with(&expected), "{err}");
    assert!(err.contains("does not increase"), "{err}");
}

#[test]
fn missing_file_and_unknown_kind_exit_1() {
    assert_eq!(ascent(&["inspect", "no/such/file.csv"]).0, 1);
    let (code, _, err) = ascent(&["inspect", "README.md"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error: README.md:1: not a file kind"),
        "{err}"
    );
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(ascent(&["no-such-command"]).0, 2);
    assert_eq!(ascent(&["inspect"]).0, 2);
    assert_eq!(ascent(&["--help"]).0, 0);
}

#[test]
fn inspect_recognises_radar_files() {
    let (code, out, err) = ascent(&[
        "inspect",
        "testdata/ccsds/TDMExample6.txt",
        "testdata/ccsds/TDMExample6.xml",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("CCSDS TDM (KVN)") && out.contains("CCSDS TDM (XML)"),
        "{out}"
    );
    let (code, _, err) = ascent(&["inspect", "testdata/ccsds/TDM-data-number-format-error.txt"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error: testdata/ccsds/TDM-data-number-format-error.txt:"),
        "{err}"
    );
}

#[test]
fn inspect_recognises_gnss_files() {
    let (code, out, err) = ascent(&[
        "inspect",
        "testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz",
        "testdata/gnss/GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz",
        "testdata/gnss/ESBC00DNK_R_20201770000_01D_30S_MO.first30min.rnx",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("NAV") || out.contains("navigation"), "{out}");
}

#[test]
fn ephemeris_writes_the_contract_csv() {
    let (code, out, err) = ascent(&[
        "ephemeris",
        "--nav",
        "testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz",
        "--from",
        "2020-06-25T06:00:00 GPST",
        "--to",
        "2020-06-25T06:10:00 GPST",
        "--step",
        "300",
        "--sats",
        "G05,R12",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("sat,epoch,x_m,y_m,z_m,clock_s"));
    let rows: Vec<&str> = lines.collect();
    assert!(
        rows.iter()
            .any(|r| r.starts_with("G05,2020-06-25T06:00:00 GPST,")),
        "{out}"
    );
    // GPS orbit radius ≈ 26,560 km.
    let g05: Vec<f64> = rows[0]
        .split(',')
        .skip(2)
        .take(3)
        .map(|v| v.parse().unwrap())
        .collect();
    let radius = (g05[0].powi(2) + g05[1].powi(2) + g05[2].powi(2)).sqrt();
    assert!((radius - 26.56e6).abs() < 0.2e6, "{radius}");
    let (code, _, err) = ascent(&[
        "ephemeris",
        "--nav",
        "README.md",
        "--from",
        "2020-06-25T06:00:00 GPST",
        "--to",
        "2020-06-25T06:10:00 GPST",
        "--step",
        "60",
    ]);
    assert_eq!(code, 1);
    assert!(err.starts_with("error: README.md:"), "{err}");
}

#[test]
fn demo_writes_the_whole_report_set() {
    let dir = std::env::temp_dir().join(format!("ascent-demo-test-{}", std::process::id()));
    let (code, out, err) = ascent(&["demo", "--out", dir.to_str().unwrap(), "--seed", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("radar") && out.contains("tight"), "{out}");
    for mode in ["radar", "loose", "tight"] {
        for f in [
            format!("deviations_{mode}.csv"),
            format!("trajectory_{mode}.csv"),
            format!("measurements_{mode}.csv"),
            format!("figures/deviation_{mode}.svg"),
            format!("figures/deviation_{mode}.png"),
        ] {
            assert!(dir.join(&f).is_file(), "{f} missing");
        }
    }
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(
        summary.contains("\"seed\": 2") || summary.contains("\"seed\":2"),
        "{summary}"
    );
    assert!(dir.join("report.html").is_file());
    // The cutoff OPM's covariance is the filter's: its position block's
    // trace, km² → m², is summary.json's position σ squared.
    let summary: serde_json::Value = serde_json::from_str(&summary).unwrap();
    for mode in ["radar", "loose", "tight"] {
        let opm = std::fs::read_to_string(dir.join(format!("cutoff_{mode}.opm"))).unwrap();
        let value = |key: &str| -> f64 {
            let line = opm
                .lines()
                .find(|l| l.starts_with(&format!("{key} = ")))
                .unwrap();
            line[key.len() + 3..].parse().unwrap()
        };
        let trace_m2 = (value("CX_X") + value("CY_Y") + value("CZ_Z")) * 1e6;
        let sigma_m = summary["modes"][mode]["cutoff"]["position_sigma_m"]
            .as_f64()
            .unwrap();
        assert!((trace_m2.sqrt() / sigma_m - 1.0).abs() < 1e-12, "{mode}");
        // The trajectory OEM: a line and a covariance per second of flight,
        // the last at the cutoff (Orekit's parser: benches/peer/orekit_oem.py).
        let oem = std::fs::read_to_string(dir.join(format!("trajectory_{mode}.oem"))).unwrap();
        assert!(oem.starts_with("CCSDS_OEM_VERS = 2.0\n"));
        let lines = oem.lines().filter(|l| l.starts_with("2020-")).count();
        let covariances = oem.matches("\nEPOCH = ").count();
        let cutoff_s = summary["modes"][mode]["cutoff"]["t_s"].as_f64().unwrap();
        assert_eq!(lines, covariances, "{mode}");
        assert!(
            lines as f64 > 0.45 * cutoff_s && lines as f64 <= cutoff_s + 1.0,
            "{mode}: {lines}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn inspect_recognises_a_scenario_file() {
    let (dir, scenario) = folder_with_scenario("inspect-scenario");
    let (code, out, err) = ascent(&["inspect", scenario.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("scenario \"default: Soyuz-type"), "{out}");
    assert!(out.contains("8 stations (Baikonur"), "{out}");
    // A mistyped key is an error at its line, as for simulate.
    let text = std::fs::read_to_string(&scenario).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, text.replace("coast_s =", "coast_seconds =")).unwrap();
    let (code, _, err) = ascent(&["inspect", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("bad.toml:") && err.contains("coast_seconds"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn scenario_default_prints_toml_that_reads_back() {
    let (code, out, err) = ascent(&["scenario", "default"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("liftoff = \"2020-06-25T06:00:00 UTC\""),
        "{out}"
    );
    assert!(out.contains("[[stations]]") && out.contains("Baikonur"));
}

#[test]
fn simulate_then_process_gives_the_report_set_without_truth() {
    let dir = std::env::temp_dir().join(format!("ascent-sim-test-{}", std::process::id()));
    let scenario = dir.join("scenario.toml");
    std::fs::create_dir_all(&dir).unwrap();
    let (_, toml, _) = ascent(&["scenario", "default"]);
    std::fs::write(&scenario, toml).unwrap();
    let data = dir.join("data");
    let (code, _, err) = ascent(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        data.to_str().unwrap(),
        "--seed",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    for f in [
        "nominal.csv",
        "truth.csv",
        "stations.csv",
        "radar.csv",
        "radar.tdm",
        "gnss_obs.rnx",
        "pvt.csv",
        "stream.ndjson",
    ] {
        assert!(data.join(f).is_file(), "{f} missing");
    }
    // Every simulated file is one `inspect` recognises.
    let inspect: Vec<String> = [
        "nominal.csv",
        "stations.csv",
        "radar.csv",
        "radar.tdm",
        "gnss_obs.rnx",
    ]
    .iter()
    .map(|f| data.join(f).to_str().unwrap().to_string())
    .collect();
    let mut args = vec!["inspect"];
    args.extend(inspect.iter().map(String::as_str));
    let (code, _, err) = ascent(&args);
    assert_eq!(code, 0, "{err}");
    let out = dir.join("report");
    let p = |f: &str| data.join(f).to_str().unwrap().to_string();
    let (code, stdout, err) = ascent(&[
        "process",
        "--nominal",
        &p("nominal.csv"),
        "--stations",
        &p("stations.csv"),
        "--radar",
        &p("radar.tdm"),
        "--nav",
        "testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz",
        "--gnss-obs",
        &p("gnss_obs.rnx"),
        "--pvt",
        &p("pvt.csv"),
        "--smooth",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("radar") && stdout.contains("loose") && stdout.contains("tight"),
        "{stdout}"
    );
    // --smooth: the smoothed reports and their figure beside the filtered.
    for f in [
        "deviations_smoothed_tight.csv",
        "figures/smoothed_radar.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let smoothing = &json["modes"]["radar"]["smoothing"];
    let sigma = |k: &str| smoothing[k]["position_sigma_rms_m"].as_f64().unwrap();
    assert!(sigma("smoothed") < sigma("filtered"), "{smoothing}");
    assert!(smoothing["smoothed"]["position_error_rms_m"].is_null());
    let header = std::fs::read_to_string(out.join("deviations_tight.csv")).unwrap();
    assert!(!header.lines().next().unwrap().contains("true_dx_m"));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(
        summary.contains("\"position_error_m\": null")
            || summary.contains("\"position_error_m\":null"),
        "{summary}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Every number of `a` equals the one of `b` to `rel` relative.
fn assert_json_close(a: &serde_json::Value, b: &serde_json::Value, rel: f64, path: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= rel * x.abs().max(y.abs()),
                "{path}: {x} vs {y}"
            );
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (k, v) in x {
                assert_json_close(v, &y[k], rel, &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                assert_json_close(u, v, rel, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[test]
fn montecarlo_shards_merge_to_the_whole_run() {
    let dir = std::env::temp_dir().join(format!("ascent-mc-test-{}", std::process::id()));
    let sub = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let mc = |extra: &[&str], out: &str| {
        let mut args = vec![
            "montecarlo",
            "--runs",
            "2",
            "--modes",
            "radar",
            "--seed",
            "5",
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", out]);
        let (code, stdout, err) = ascent(&args);
        assert_eq!(code, 0, "{err}");
        assert!(err.is_empty(), "progress only on a terminal: {err}");
        stdout
    };
    mc(&[], &sub("whole"));
    mc(&["--shard", "0/2"], &sub("s0"));
    mc(&["--shard", "1/2"], &sub("s1"));
    let (code, _, err) = ascent(&["merge", &sub("s1"), &sub("s0"), "--out", &sub("merged")]);
    assert_eq!(code, 0, "{err}");
    let read = |name: &str| -> serde_json::Value {
        let text = std::fs::read_to_string(dir.join(name).join("stats.json")).unwrap();
        serde_json::from_str(&text).unwrap()
    };
    let (whole, merged) = (read("whole"), read("merged"));
    let radar = &whole["radar"];
    assert_eq!(radar["runs"], 2, "{whole}");
    for key in ["hmin_km", "hmax_km", "period_min", "incl_deg"] {
        assert!(radar["table6"]["mean"][key].is_number(), "{whole}");
        assert!(radar["table6"]["std"][key].is_number(), "{whole}");
    }
    assert!(radar["cutoff"]["position_rms_m"].is_number());
    assert!(radar["cutoff"]["velocity_rms_mps"].is_number());
    for key in ["mean", "lower95", "upper95"] {
        assert!(radar["nees"][key].is_number(), "{whole}");
    }
    assert!(radar["gross"]["injected"].is_u64() && radar["gross"]["rejected"].is_u64());
    assert!(radar["good_rejected_fraction"].is_number());
    // The page: table 6 with the paper's row, the envelopes beside it; a
    // shard writes none, its merge does.
    let page = std::fs::read_to_string(dir.join("whole").join("report.html")).unwrap();
    assert!(page.contains("paper, radar 1988–1998") && page.contains("<td>11.335</td>"));
    assert!(page.contains("<svg role=\"img\" aria-label=\"radar, NSSK X\""));
    assert!(!dir.join("s0").join("report.html").exists());
    assert!(dir.join("merged").join("report.html").exists());
    assert!(whole.get("loose").is_none());
    assert_json_close(&whole, &merged, 1e-12, "stats");
    for name in ["whole", "merged"] {
        for axis in ["x", "y", "z"] {
            let f = dir
                .join(name)
                .join(format!("figures/envelope_radar_{axis}.svg"));
            assert!(f.is_file(), "{f:?} missing");
        }
        for f in ["figures/modes.svg", "figures/modes.png"] {
            assert!(dir.join(name).join(f).is_file(), "{name}/{f} missing");
        }
    }
    assert!(page.contains("mean filter σ (dashed) and RMS error (solid)"));
    assert!(!dir.join("s0/figures").exists());
    // The same shard twice is refused.
    let (code, _, err) = ascent(&["merge", &sub("s0"), &sub("s0"), "--out", &sub("bad")]);
    assert_eq!(code, 1);
    assert!(err.contains("covered twice"), "{err}");
    assert_eq!(
        ascent(&[
            "montecarlo",
            "--runs",
            "2",
            "--shard",
            "2/2",
            "--out",
            &sub("x")
        ])
        .0,
        2
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stream_over_tcp_gives_a_record_per_line_and_a_summary() {
    use std::io::Write;
    let (dir, scenario) = folder_with_scenario("stream-test");
    let data = dir.join("data");
    let (code, _, err) = ascent(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        data.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<String> = std::fs::read_to_string(data.join("stream.ndjson"))
        .unwrap()
        .lines()
        .filter(|l| l.contains("\"radar\""))
        .map(str::to_string)
        .collect();
    let (child, addr) =
        listening_stream(Command::new(env!("CARGO_BIN_EXE_ascent")), &scenario, "1");
    // Half the lines, a disconnect, then the rest from a new connection:
    // the session carries on across the reconnect.
    let half = lines.len() / 2;
    for (k, part) in [&lines[..half], &lines[half..]].into_iter().enumerate() {
        let mut client = std::net::TcpStream::connect(&addr).unwrap();
        for l in part {
            writeln!(client, "{l}").unwrap();
        }
        if k == 1 {
            writeln!(client, "not json").unwrap();
        }
        drop(client);
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains(r#""ended":"clients_gone""#));
    let count = |t: &str| {
        stdout
            .lines()
            .filter(|l| l.contains(&format!("\"type\":\"{t}\"")))
            .count()
    };
    assert_eq!(count("disposition"), lines.len());
    assert_eq!(count("error"), 1);
    assert!(
        count("report") >= 50 && count("summary") == 1,
        "{}",
        &stdout[stdout.len().saturating_sub(500)..]
    );
    // The same radar data through `process` (batch) ends in the same state.
    let report = dir.join("batch");
    let [n, st, r] = sim_files(&data);
    let (code, _, err) = process_radar([&n, &st, &r], &report);
    assert_eq!(code, 0, "{err}");
    let batch = std::fs::read_to_string(report.join("deviations_radar.csv")).unwrap();
    let last_batch: Vec<f64> = batch
        .lines()
        .last()
        .unwrap()
        .split(',')
        .take(4)
        .map(|v| v.parse().unwrap())
        .collect();
    let last_stream = stdout
        .lines()
        .rfind(|l| l.contains("\"type\":\"report\""))
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(last_stream).unwrap();
    assert_eq!(v["t_s"].as_f64().unwrap(), last_batch[0]);
    for (k, key) in ["dx_m", "dy_m", "dz_m"].iter().enumerate() {
        let (got, want) = (v[key].as_f64().unwrap(), last_batch[k + 1]);
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{key}: stream {got} batch {want}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn output_folders_never_overwrite_a_users_files_and_hold_a_manifest() {
    let (dir, scenario) = folder_with_scenario("outdir");
    let sim = dir.join("sim1");
    std::fs::create_dir_all(&sim).unwrap();
    // Before (issue #18, case 7): simulate silently replaced these.
    std::fs::write(sim.join("radar.csv"), "my own radar\n").unwrap();
    let simulate = |out: &std::path::Path, extra: &[&str]| {
        let mut args = vec!["simulate", "--scenario", scenario.to_str().unwrap()];
        args.extend(["--out", out.to_str().unwrap()]);
        args.extend(extra);
        ascent(&args)
    };
    let (code, _, err) = simulate(&sim, &[]);
    assert_eq!(code, 1);
    assert!(
        err.contains("radar.csv") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(sim.join("radar.csv")).unwrap(),
        "my own radar\n"
    );
    // A fresh folder: written whole, with a manifest naming the command.
    let fresh = dir.join("sim2");
    let (code, _, err) = simulate(&fresh, &[]);
    assert_eq!(code, 0, "{err}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fresh.join("manifest.json")).unwrap())
            .unwrap();
    assert!(manifest["command"].as_str().unwrap().contains("simulate"));
    assert_eq!(manifest["files"].as_array().unwrap().len(), 10);
    // Processing into the folder that holds the inputs would replace them.
    let [n, st, r] = sim_files(&fresh);
    let (code, _, err) = process_radar([&n, &st, &r], &fresh);
    assert_eq!(code, 1);
    assert!(err.contains("holds the input"), "{err}");
    // --force writes Ascent's files over the user's by name, keeps the rest.
    std::fs::write(sim.join("notes.txt"), "keep me\n").unwrap();
    let (code, _, err) = simulate(&sim, &["--force"]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(sim.join("radar.csv"))
        .unwrap()
        .contains("range_m"));
    assert_eq!(
        std::fs::read_to_string(sim.join("notes.txt")).unwrap(),
        "keep me\n"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_run_that_used_nothing_exits_1_and_says_why() {
    let (dir, sim) = simulated("meaningless");
    // A simulated file as of another launch: its epoch a day later.
    let another_day = |file: &str| {
        let text = std::fs::read_to_string(sim.join(file)).unwrap();
        let moved = text.replace("# epoch: 2020-06-25", "# epoch: 2020-06-26");
        assert_ne!(moved, text, "{file} has the day's epoch");
        let path = dir.join(format!("other_{file}"));
        std::fs::write(&path, moved).unwrap();
        path
    };
    // Radar of another launch. Before (issue #18, case 11): 0 of 1,212
    // used, exit 0 without a word.
    let other = another_day("radar.csv");
    let out = dir.join("run");
    let [n, st, _] = sim_files(&sim);
    let (code, _, err) = process_radar([&n, &st, other.to_str().unwrap()], &out);
    assert_eq!(code, 1);
    assert!(
        err.contains("meaningless") && err.contains("no measurement was used"),
        "{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let problems = summary["modes"]["radar"]["problems"].as_array().unwrap();
    assert!(!problems.is_empty());
    // Loose with fixes of another day: radar alone under loose's name,
    // said so (before: exit 0).
    let other_pvt = another_day("pvt.csv");
    let [n, st, r] = sim_files(&sim);
    let out = dir.join("loose");
    let (code, _, err) = ascent(&[
        "process",
        "--nominal",
        &n,
        "--stations",
        &st,
        "--radar",
        &r,
        "--pvt",
        other_pvt.to_str().unwrap(),
        "--mode",
        "loose",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("no receiver measurement was used in mode loose"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A Monte Carlo in which no launch counts (every station's elevation
/// mask at 89.9°: nothing is used): exit 1 naming the mode and the first
/// seed's reason, `stats.json` written with the lost seeds; a sweep alike. Before: `error:
/// …/figures/modes.svg: No such file or directory`, and nothing written.
#[test]
fn a_monte_carlo_or_sweep_whose_every_launch_is_lost_exits_1_and_says_why() {
    let (dir, scenario) = folder_with_scenario("mc-lost");
    let text = std::fs::read_to_string(&scenario).unwrap();
    let blind = text.replace("min_el_deg = 3.0", "min_el_deg = 89.9");
    assert_ne!(
        blind, text,
        "the default scenario's stations have a 3° mask"
    );
    std::fs::write(&scenario, blind).unwrap();
    // Two radar launches of the blind scenario, by `command` with `extra`.
    let study = |command: &str, extra: &[&str], out: &std::path::Path| {
        let sc = scenario.to_str().unwrap();
        let mut args = vec![command, "--scenario", sc, "--runs", "2", "--modes", "radar"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", out.to_str().unwrap()]);
        let (code, _, err) = ascent(&args);
        assert_eq!(code, 1, "{err}");
        err
    };
    let out = dir.join("mc");
    let err = study("montecarlo", &[], &out);
    assert!(
        err.contains(
            "no launch gave a result (radar: 2 lost, 0 failed; seed 1: no measurement was used"
        ),
        "{err}"
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["radar"]["runs"], 0);
    assert_eq!(stats["radar"]["lost_seeds"].as_array().unwrap().len(), 2);
    assert!(out.join("report.html").exists());
    // A sweep at whose every value every launch is lost: the same (before:
    // exit 0, a table of dashes, not a word of why).
    let out = dir.join("sweep");
    let err = study("sweep", &["--param", "gnss.pseudorange_sigma_m=1,2"], &out);
    assert!(
        err.contains("no launch gave a result at any value"),
        "{err}"
    );
    assert!(
        err.contains("at gnss.pseudorange_sigma_m=2, 2 seed(s) in mode radar are left out"),
        "{err}"
    );
    assert!(out.join("sweep.json").exists());
    // A gate the filter refuses: refused once, naming the file, before any
    // launch (before: every launch a failed seed, and no reason given).
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(&scenario, text.replacen("k = 3.0", "k = 0.0", 1)).unwrap();
    let err = study("montecarlo", &[], &dir.join("mc-k0"));
    let file = scenario.display().to_string();
    assert!(
        err.starts_with(&format!(
            "error: {file}: tracking: filter: invalid configuration: gate width k = 0"
        )),
        "{err}"
    );
    assert!(!dir.join("mc-k0").exists(), "nothing written");
    // A report every nanosecond: refused the same way (it had filled 12 GB).
    std::fs::write(
        &scenario,
        text.replacen("report_interval_s = 10.0", "report_interval_s = 1e-9", 1),
    )
    .unwrap();
    let err = study("montecarlo", &[], &dir.join("mc-tiny"));
    assert!(
        err.contains("filter.report_interval_s = 0.000000001: must be ≥ 0.001 s"),
        "{err}"
    );
    // Seeds past 2⁶⁴ (before: "interrupted after 0 of 2 launches").
    let err = study(
        "montecarlo",
        &["--seed", "18446744073709551615"],
        &dir.join("mc-seed"),
    );
    assert!(
        err.contains("--seed 18446744073709551615 --runs 2"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn byte_order_marks_and_station_names_in_any_script_are_read() {
    let (dir, sim) = simulated("bom");
    // Before (issue #18, low): a BOM was refused with a misleading message
    // by every reader, and a non-ASCII name became `Baik?nur`.
    let bommed = |name: &str| {
        let text = std::fs::read_to_string(sim.join(name)).unwrap();
        let path = dir.join(name);
        std::fs::write(
            &path,
            format!("\u{feff}{}", text.replace("Baikonur", "Байконур")),
        )
        .unwrap();
        path.to_str().unwrap().to_string()
    };
    let (nominal, stations, radar) = (
        bommed("nominal.csv"),
        bommed("stations.csv"),
        bommed("radar.csv"),
    );
    let out = dir.join("run");
    let (code, _, err) = process_radar([&nominal, &stations, &radar], &out);
    assert_eq!(code, 0, "{err}");
    let records = std::fs::read_to_string(out.join("measurements_radar.csv")).unwrap();
    assert!(records.contains("Байконур") && !records.contains("Baik?"));
    // Bytes that are not UTF-8 are an error at their line.
    let mut bytes = std::fs::read(sim.join("stations.csv")).unwrap();
    let at = bytes.windows(8).position(|w| w == b"Baikonur").unwrap();
    bytes[at + 4] = 0xf4;
    let latin1 = dir.join("latin1.csv");
    std::fs::write(&latin1, bytes).unwrap();
    let (code, _, err) = process_radar(
        [&nominal, latin1.to_str().unwrap(), &radar],
        &dir.join("run2"),
    );
    assert_eq!(code, 1);
    assert!(err.contains("latin1.csv:2: not UTF-8"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_empty_file_is_named_without_a_line_0() {
    let dir = fresh_folder("empty");
    let empty = dir.join("empty.csv");
    std::fs::write(&empty, "").unwrap();
    let e = empty.to_str().unwrap();
    let (code, _, err) = ascent(&["inspect", e]);
    assert_eq!(code, 1);
    assert_eq!(err.trim(), format!("error: {e}: the file is empty"));
    let (code, _, err) = process_radar([e, e, e], &dir.join("run"));
    assert_eq!(code, 1);
    // Before: `empty.csv:0: ...`, a line that does not exist.
    assert!(
        err.starts_with(&format!("error: {e}: ")) && !err.contains(":0:"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_interrupted_monte_carlo_resumes_to_the_same_bits_and_gaps_are_not_merged() {
    let dir = fresh_folder("mc-resume");
    let out = dir.join("mc");
    // 150 launches: an interrupt after the first chunk of 64 leaves work.
    let mc = |out: &std::path::Path, extra: &[&str]| {
        let mut args = vec!["montecarlo", "--runs", "150", "--modes", "radar"];
        args.extend(["--out", out.to_str().unwrap()]);
        args.extend_from_slice(extra);
        args.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    // Before (issue #18, case 14): SIGINT left nothing and no resume existed.
    let child = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(mc(&out, &[]))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let checkpoint = dir.join(".mc.checkpoint.json");
    while !checkpoint.exists() {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let interrupted = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&interrupted.stderr);
    assert_eq!(interrupted.status.code(), Some(1), "{err}");
    assert!(
        err.contains("interrupted after") && err.contains("--resume"),
        "{err}"
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["complete"], false);
    let args = mc(&out, &["--resume"]);
    let (code, _, err) = ascent(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert!(!checkpoint.exists());
    let resumed = std::fs::read_to_string(out.join("accumulators.json")).unwrap();
    let straight = dir.join("straight");
    let args = mc(&straight, &[]);
    let (code, _, err) = ascent(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        resumed,
        std::fs::read_to_string(straight.join("accumulators.json")).unwrap()
    );
    // Two shards of three: refused as incomplete unless --partial.
    let shard = |i: &str| {
        let d = dir.join(format!("s{i}"));
        let spec = format!("{i}/3");
        let (code, _, err) = ascent(&[
            "montecarlo",
            "--runs",
            "6",
            "--modes",
            "radar",
            "--shard",
            &spec,
            "--out",
            d.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        d.to_str().unwrap().to_string()
    };
    let (s0, s2) = (shard("0"), shard("2"));
    let merged = dir.join("merged");
    let m = merged.to_str().unwrap();
    let (code, _, err) = ascent(&["merge", &s0, &s2, "--out", m]);
    assert_eq!(code, 1);
    assert!(
        err.contains("missing [[3, 5]]") && err.contains("--partial"),
        "{err}"
    );
    let (code, _, err) = ascent(&["merge", &s0, &s2, "--out", m, "--partial"]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Spawns `ascent stream` on stdin in radar mode with the default scenario.
fn stream_on_stdin(scenario: &std::path::Path, extra: &[&str]) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(["stream", "--scenario", scenario.to_str().unwrap()])
        .args(["--mode", "radar"])
        .args(extra)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Peak resident memory of a process, kB (Linux `VmHWM`).
fn peak_rss_kb(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn stream_drops_an_overlong_line_as_it_arrives_and_ends_on_sigterm() {
    use std::io::Write;
    let (dir, scenario) = folder_with_scenario("stream-sig");
    let mut child = stream_on_stdin(&scenario, &[]);
    let mut stdin = child.stdin.take().unwrap();
    let good = r#"{"kind":"radar","t_s":5,"station":"Baikonur","range_m":1000}"#;
    writeln!(stdin, "{good}").unwrap();
    // 256 MiB with no newline: before, all of it was held (1 GiB sent gave
    // 1.06 GB RSS) and only then refused.
    let block = vec![b'x'; 1 << 20];
    for _ in 0..256 {
        stdin.write_all(&block).unwrap();
    }
    writeln!(stdin).unwrap();
    writeln!(stdin, "{good}").unwrap();
    stdin.flush().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(300));
    let peak_kb = peak_rss_kb(child.id());
    assert!(peak_kb < 128 * 1024, "peak RSS {peak_kb} kB");
    // stdin stays open: only the signal ends the session, with the lines
    // still in the window given dispositions and a summary.
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    drop(stdin);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let records: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let errors: Vec<_> = records.iter().filter(|r| r["type"] == "error").collect();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0]["line"], 2);
    assert_eq!(errors[0]["reason"], "line longer than 4096 bytes");
    let dispositions = records
        .iter()
        .filter(|r| r["type"] == "disposition")
        .count();
    assert_eq!(
        dispositions, 2,
        "both good lines, the second drained from the window"
    );
    let summary = records.last().unwrap();
    assert_eq!(summary["type"], "summary");
    assert_eq!(summary["ended"], "signal");
    assert_eq!(summary["lines"], 3);
    std::fs::remove_dir_all(&dir).ok();
}

/// CPU time a process has used, s (Linux `/proc/PID/stat`, at 100 ticks/s).
fn cpu_s(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    let after_name = &stat[stat.rfind(')').unwrap() + 2..];
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of stat, 12 and 13 after the name.
    let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
    ticks / 100.0
}

#[test]
fn stream_out_of_file_descriptors_backs_off_instead_of_spinning() {
    let (dir, scenario) = folder_with_scenario("stream-fd");
    let mut launcher = Command::new("prlimit");
    launcher
        .arg("--nofile=32")
        .arg(env!("CARGO_BIN_EXE_ascent"));
    let (child, addr) = listening_stream(launcher, &scenario, "0.3");
    // More clients than the server has descriptors, held for a second.
    let clients: Vec<_> = (0..64)
        .map(|_| std::net::TcpStream::connect(&addr).unwrap())
        .collect();
    let cpu_before = cpu_s(child.id());
    std::thread::sleep(std::time::Duration::from_secs(1));
    let cpu_held = cpu_s(child.id()) - cpu_before;
    drop(clients);
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let errors = stdout
        .lines()
        .filter(|l| l.contains(r#""type":"error""#))
        .count();
    // Before: accept() spun at 100 % CPU, 1.5 M error records in 3 s.
    assert!((1..=3).contains(&errors), "{errors} error records");
    assert!(cpu_held < 0.5, "{cpu_held} CPU-s while out of descriptors");
    assert!(stdout.contains(r#""ended":"clients_gone""#));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stream_reports_as_often_as_every_asks() {
    use std::io::Write;
    let (dir, sim) = simulated("stream-every");
    let text = std::fs::read_to_string(sim.join("stream.ndjson")).unwrap();
    let radar: Vec<&str> = text.lines().filter(|l| l.contains(r#""radar""#)).collect();
    let mut child = stream_on_stdin(&sim.join("scenario.toml"), &["--every", "2"]);
    let mut stdin = child.stdin.take().unwrap();
    for l in &radar {
        writeln!(stdin, "{l}").unwrap();
    }
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    let t: Vec<f64> = stdout
        .lines()
        .filter(|l| l.contains(r#""type":"report""#))
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["t_s"]
                .as_f64()
                .unwrap()
        })
        .collect();
    // Before (issue #17): 2 s gave a report every 10 s.
    let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(t.len() > 200, "{} reports", t.len());
    assert!(
        steps.iter().all(|s| (s - 2.0).abs() < 1e-6 || *s < 2.0),
        "{steps:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A reader of the records that goes away (a `| head`) ends the session
/// with exit 1 and a message saying how many records it took (before:
/// exit 0 in silence, the later records lost unnoticed).
#[test]
fn stream_whose_reader_goes_away_exits_1_and_says_so() {
    use std::io::{BufRead, Write};
    let (dir, sim) = simulated("stream-epipe");
    let text = std::fs::read_to_string(sim.join("stream.ndjson")).unwrap();
    let mut child = stream_on_stdin(&sim.join("scenario.toml"), &[]);
    let mut stdin = child.stdin.take().unwrap();
    let stdout = child.stdout.take().unwrap();
    // Every line, for records to be written after the reader has left;
    // the server may stop reading its input once it knows.
    let writer = std::thread::spawn(move || {
        for l in text.lines() {
            if writeln!(stdin, "{l}").is_err() {
                break;
            }
        }
    });
    // The first record read, then the reader closes its end.
    let mut first = String::new();
    std::io::BufReader::new(stdout)
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with('{'), "{first}");
    // The child first: a writer blocked on a child that reads no more
    // ends when the child does.
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("standard output was closed by its reader after"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stream_refuses_a_meaningless_report_interval() {
    for every in ["0", "-1", "NaN", "inf"] {
        let flag = format!("--every={every}");
        let (code, _, err) = ascent(&["stream", "--scenario", "x.toml", &flag]);
        assert_eq!(code, 1, "{every}");
        assert!(err.contains("--every"), "{every}: {err}");
    }
}

#[test]
fn sweep_writes_the_contract_json_and_figures_and_its_shards_merge() {
    let dir = std::env::temp_dir().join(format!("ascent-sweep-test-{}", std::process::id()));
    let sub = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let sweep = |extra: &[&str], out: &str| {
        let mut args = vec![
            "sweep",
            "--param",
            "stations.0.sigma_range_m=30,120",
            "--runs",
            "2",
            "--modes",
            "radar",
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", out]);
        let (code, stdout, err) = ascent(&args);
        assert_eq!(code, 0, "{err}");
        assert!(err.is_empty(), "progress only on a terminal: {err}");
        stdout
    };
    let out = sweep(&[], &sub("whole"));
    assert!(
        out.contains("stations.0.sigma_range_m") && out.contains("σ(H_max)"),
        "{out}"
    );
    let read = |name: &str| -> serde_json::Value {
        let text = std::fs::read_to_string(dir.join(name).join("sweep.json")).unwrap();
        serde_json::from_str(&text).unwrap()
    };
    let whole = read("whole");
    assert_eq!(whole["param"], "stations.0.sigma_range_m");
    assert_eq!(whole["values"], serde_json::json!([30.0, 120.0]));
    let radar = whole["modes"]["radar"].as_array().unwrap();
    assert_eq!(radar.len(), 2);
    for s in radar {
        assert_eq!(s["runs"], 2);
        assert!(s["cutoff"]["position_rms_m"].is_number(), "{s}");
        assert!(s["table6"]["std"]["hmax_km"].is_number(), "{s}");
        assert!(s["nees"]["mean"].is_number(), "{s}");
    }
    assert!(whole["modes"].get("tight").is_none());
    for ext in ["svg", "png"] {
        let f = dir
            .join("whole")
            .join(format!("figures/sweep_stations.0.sigma_range_m.{ext}"));
        assert!(f.is_file(), "{f:?} missing");
    }
    // Shards at every value merge to the whole sweep.
    sweep(&["--shard", "1/2"], &sub("s1"));
    sweep(&["--shard", "0/2"], &sub("s0"));
    assert!(!dir.join("s0/figures").exists());
    let (code, _, err) = ascent(&["merge", &sub("s0"), &sub("s1"), "--out", &sub("merged")]);
    assert_eq!(code, 0, "{err}");
    assert_json_close(&whole, &read("merged"), 1e-12, "sweep");
    assert!(dir
        .join("merged/figures/sweep_stations.0.sigma_range_m.png")
        .is_file());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sweep_refuses_bad_keys_and_values_before_any_run() {
    let dir = std::env::temp_dir().join(format!("ascent-sweep-bad-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let run = |param: &str| ascent(&["sweep", "--param", param, "--runs", "1", "--out", out]);
    let (code, stdout, err) = run("gnss.pseudorange_sigma=1,2");
    assert_eq!(code, 1);
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        err.starts_with("error: --param gnss.pseudorange_sigma: no key")
            && err.contains("pseudorange_sigma_m"),
        "{err}"
    );
    let (code, _, err) = run("gnss.pseudorange_sigma_m=1,2,big");
    assert_eq!(code, 1);
    assert!(err.contains("big") && err.contains("number"), "{err}");
    let (code, _, err) = run("gnss.lock_loss_s");
    assert_eq!(code, 1);
    assert!(err.contains("KEY=V1,V2"), "{err}");
    // A value the filter refuses, though its type is right: refused with
    // the value before any launch (before: each launch a failed seed, no
    // reason given, exit 0).
    let (code, stdout, err) = run("filter.gate.k=0,3");
    assert_eq!(code, 1);
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        err.contains("filter.gate.k=0") && err.contains("gate width k = 0"),
        "{err}"
    );
    assert!(!dir.exists(), "nothing written");
    // A scenario file's own bad value: refused at the first value, naming
    // the file and that value.
    let (scenario_dir, scenario) = folder_with_scenario("sweep-bad-base");
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(
        &scenario,
        text.replacen("noise_scale = 10.0", "noise_scale = -1.0", 1),
    )
    .unwrap();
    let sc = scenario.to_str().unwrap();
    let (code, _, err) = ascent(&[
        "sweep",
        "--scenario",
        sc,
        "--param",
        "gnss.lock_loss_s=10,20",
        "--runs",
        "1",
        "--out",
        out,
    ]);
    assert_eq!(code, 1);
    let want = format!("error: {sc}: gnss.lock_loss_s=10: ");
    assert!(
        err.starts_with(&want) && err.contains("model noise scale = -1"),
        "{err}"
    );
    assert!(!dir.exists(), "nothing written");
    std::fs::remove_dir_all(scenario_dir).ok();
    // No --param at all is a usage error.
    assert_eq!(ascent(&["sweep", "--runs", "1", "--out", out]).0, 2);
}

/// A reader that stops early (`ascent ephemeris … | head -1`): the program
/// ends with success, without a panic (Rust's 101) or an error message.
#[test]
fn a_closed_pipe_ends_quietly() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args([
            "ephemeris",
            "--nav",
            "testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz",
            "--from",
            "2020-06-25T00:00:00 GPST",
            "--to",
            "2020-06-25T23:00:00 GPST",
            "--step",
            "1",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("sat,epoch"), "{first}");
    // The reader is dropped here: the pipe closes with megabytes unwritten.
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}

/// A scenario with a `[contingency]`: `simulate` writes the contingency
/// table, `process --swap T=FILE` takes it over (summary.json `swaps`, the
/// report's table), and a `--swap` that is not T=FILE is a usage error.
#[test]
fn process_swaps_to_the_contingency_table() {
    let dir = std::env::temp_dir().join(format!("ascent-swap-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, toml, _) = ascent(&["scenario", "default"]);
    let toml =
        format!("{toml}\n[contingency]\nat_s = 400.0\nstage = \"upper\"\nthrust_rel = -0.2\n");
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, toml).unwrap();
    let sim = dir.join("sim");
    let (code, _, err) = ascent(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        sim.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let table = sim.join("nominal_contingency.csv");
    let swap = format!("450={}", table.display());
    let [nominal, stations, radar] = sim_files(&sim);
    let out = dir.join("report");
    // Radar-mode `process` on the simulated files, with `extra` arguments.
    let process = |extra: &[&str], out: &std::path::Path| {
        let mut args = vec!["process", "--stations", &stations, "--radar", &radar];
        args.extend(["--mode", "radar", "--nominal", &nominal]);
        args.extend(extra);
        args.extend(["--out", out.to_str().unwrap()]);
        ascent(&args)
    };
    let run = |swap: &str, out: &std::path::Path| process(&["--swap", swap], out);
    let (code, _, err) = run(&swap, &out);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let swaps = &json["modes"]["radar"]["swaps"];
    assert_eq!(swaps[0]["applied"], true, "{swaps}");
    assert_eq!(swaps[0]["t_s"], 450.0, "{swaps}");
    assert!(
        swaps[0]["table_offset_pos_m"].as_f64().unwrap() > 1e3,
        "{swaps}"
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("swapped in flight"),
        "no swap table in the report"
    );
    assert_eq!(run("soon", &dir.join("bad")).0, 2);
    let (code, _, err) = run("1e6=", &dir.join("bad"));
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = run(&format!("1e6={}", table.display()), &dir.join("late"));
    assert_eq!(code, 1);
    assert!(err.contains("outside the span"), "{err}");
    // The bank: both tables given as nominals, the data choose.
    let bank = dir.join("bank");
    let table = table.to_str().unwrap();
    let (code, _, err) = process(&["--nominal", table], &bank);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(bank.join("summary.json")).unwrap()).unwrap();
    let record = &json["modes"]["radar"]["bank"];
    assert_eq!(record["in_use"], table, "{record}");
    let switch_s = record["switches"][0]["t_s"].as_f64().unwrap();
    assert!((400.0..=430.0).contains(&switch_s), "{record}");
    let csv = std::fs::read_to_string(bank.join("bank_radar.csv")).unwrap();
    assert!(
        csv.starts_with("# table 1: ") && csv.contains("t_s,in_use,p_1,p_2"),
        "{csv}"
    );
    // The same bank from a folder of tables (its .csv files in name order).
    let folder = dir.join("tables");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::copy(table, folder.join("a_engine_out.csv")).unwrap();
    std::fs::write(folder.join("notes.txt"), "not a table").unwrap();
    let from_folder = dir.join("bank_folder");
    let (code, _, err) = process(&["--nominal", folder.to_str().unwrap()], &from_folder);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(from_folder.join("summary.json")).unwrap())
            .unwrap();
    let folder_record = &json["modes"]["radar"]["bank"];
    let switch = &folder_record["switches"][0];
    assert_eq!(
        switch["t_s"], record["switches"][0]["t_s"],
        "{folder_record}"
    );
    let to = switch["to"].as_str().unwrap();
    assert!(to.ends_with("a_engine_out.csv"), "{folder_record}");
    assert_eq!(
        folder_record["tables"].as_array().unwrap().len(),
        2,
        "notes.txt is no table"
    );
    let empty = dir.join("no_tables");
    std::fs::create_dir_all(&empty).unwrap();
    let (code, _, err) = process(&["--nominal", empty.to_str().unwrap()], &dir.join("none"));
    assert_eq!(code, 1);
    assert!(err.contains("a folder with no .csv table"), "{err}");
    // The nominal itself must be a file; a table given twice counts once.
    let (code, _, err) = ascent(&[
        "process",
        "--nominal",
        folder.to_str().unwrap(),
        "--stations",
        &stations,
        "--radar",
        &radar,
        "--out",
        dir.join("first").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("the first --nominal is the nominal table"),
        "{err}"
    );
    let twice = dir.join("twice");
    let copy = folder.join("a_engine_out.csv");
    let copy = copy.to_str().unwrap();
    let (code, _, err) = process(
        &[
            "--nominal",
            copy,
            "--nominal",
            &folder.display().to_string(),
        ],
        &twice,
    );
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(twice.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        json["modes"]["radar"]["bank"]["tables"]
            .as_array()
            .unwrap()
            .len(),
        2
    );
    let (code, _, err) = process(&["--nominal", table, "--swap", &swap], &dir.join("both"));
    assert_eq!(code, 1);
    assert!(err.contains("exclude each other"), "{err}");
    // The stream's bank needs its tables.
    let sc = scenario.to_str().unwrap();
    let (code, _, err) = ascent(&["stream", "--scenario", sc, "--bank"]);
    assert_eq!(code, 1);
    assert!(err.contains("--bank needs"), "{err}");
    let named = format!("engine-out={table}");
    let (code, out, err) = ascent(&["stream", "--scenario", sc, "--bank", "--table", &named]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"type\":\"summary\""), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn process_tracks_the_recorded_galileo_of_a_receiver_whose_scenario_lists_it() {
    // Before, `process` took GPS and GLONASS only, whatever gnss.systems said.
    let (dir, scenario) = folder_with_scenario("galileo");
    let text = std::fs::read_to_string(&scenario).unwrap();
    assert!(text.contains("systems = \"GR\""));
    std::fs::write(
        &scenario,
        text.replace("systems = \"GR\"", "systems = \"GRE\""),
    )
    .unwrap();
    let sc = scenario.to_str().unwrap();
    let sim = dir.join("sim");
    let (code, _, err) = ascent(&["simulate", "--scenario", sc, "--out", sim.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let file = |f: &str| sim.join(f).to_str().unwrap().to_string();
    let tight = |out: &std::path::Path, scenario: Option<&str>| {
        let (nominal, stations, obs) = (
            file("nominal.csv"),
            file("stations.csv"),
            file("gnss_obs.rnx"),
        );
        let radar = file("radar.csv");
        let mut args = vec![
            "process",
            "--nominal",
            &nominal,
            "--stations",
            &stations,
            "--radar",
            &radar,
            "--nav",
            "testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz",
            "--gnss-obs",
            &obs,
            "--mode",
            "tight",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(scenario.iter().flat_map(|s| ["--scenario", *s]));
        let (code, _, err) = ascent(&args);
        assert_eq!(code, 0, "{err}");
        let records = std::fs::read_to_string(out.join("measurements_tight.csv")).unwrap();
        let galileo_used = (records.lines())
            .filter(|l| l.contains(",pr:E") && l.contains(",used,"))
            .count();
        (galileo_used, err)
    };
    let (with_e, _) = tight(&dir.join("gre"), Some(sc));
    assert!(with_e > 1000, "{with_e} Galileo pseudoranges used");
    let (without, note) = tight(&dir.join("gr"), None);
    assert_eq!(without, 0);
    assert!(
        note.contains("does not track") && note.contains("tracks GR"),
        "{note}"
    );
}

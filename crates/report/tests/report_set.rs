//! The report set written from hand-made tracking outputs: files, exact
//! headers, CSV round trips, summary.json key paths, the page and figures.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_report::{synthetic, write_report_set, ReportError, ReportSet};
use ascent_track::records::DispositionKind;
use ascent_track::Mode;
use std::path::Path;

use crate::TempDir;

/// A small CSV reader: quoted fields with doubled quotes, no line breaks
/// inside fields (the report never writes them).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = split(lines.next().unwrap());
    let rows: Vec<Vec<String>> = lines.map(split).collect();
    for r in &rows {
        assert_eq!(
            r.len(),
            header.len(),
            "{}: ragged row {r:?}",
            path.display()
        );
    }
    (header, rows)
}

fn split(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (false, ',') => out.push(std::mem::take(&mut cur)),
            (false, '"') if cur.is_empty() => quoted = true,
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                cur.push('"');
            }
            (true, '"') => quoted = false,
            (_, c) => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn f(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

fn of(s: &str) -> Option<f64> {
    (!s.is_empty()).then(|| f(s))
}

const DEV: &str =
    "t_s,dx_m,dy_m,dz_m,sx_m,sy_m,sz_m,dvx_mps,dvy_mps,dvz_mps,svx_mps,svy_mps,svz_mps";
const TRAJ: &str =
    "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m,sigma_vel_mps,p_manoeuvre,p_quiet";
const MEAS: &str = "t_s,channel,kind,disposition,reason,origin,nu1,nu2,nu3,nu4,nu5,nu6,\
sigma1,sigma2,sigma3,sigma4,sigma5,sigma6,nis,gross,recovery,detail";

fn first_line(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string()
}

#[test]
fn every_file_is_written_with_the_exact_headers() {
    for truth in [true, false] {
        let dir = TempDir::new(&format!("files-{truth}"));
        let set = synthetic::report_set(truth);
        let written = write_report_set(&dir.0, &set).unwrap();
        for mode in ["radar", "loose", "tight"] {
            let dev = first_line(&dir.0.join(format!("deviations_{mode}.csv")));
            if truth {
                assert_eq!(
                    dev,
                    format!(
                        "{DEV},true_dx_m,true_dy_m,true_dz_m,\
                         true_dvx_mps,true_dvy_mps,true_dvz_mps,nees"
                    )
                );
            } else {
                assert_eq!(dev, DEV);
            }
            assert_eq!(
                first_line(&dir.0.join(format!("trajectory_{mode}.csv"))),
                TRAJ
            );
            assert_eq!(
                first_line(&dir.0.join(format!("measurements_{mode}.csv"))),
                MEAS
            );
            for ext in ["svg", "png"] {
                assert!(dir
                    .0
                    .join(format!("figures/deviation_{mode}.{ext}"))
                    .is_file());
            }
        }
        assert!(dir.0.join("summary.json").is_file());
        assert_eq!(
            written.report_html(),
            Some(dir.0.join("report.html").as_path())
        );
        for ext in ["svg", "png"] {
            assert!(dir.0.join(format!("figures/modes.{ext}")).is_file());
        }
        // Per mode three tables and figure 1; the modes figure, the summary
        // and the page.
        assert_eq!(written.files.len(), 3 * 5 + 2 + 2);
        assert!(written.files.iter().all(|p| p.is_file()));
    }
}

#[test]
fn csv_files_read_back_to_the_same_numbers() {
    let dir = TempDir::new("roundtrip");
    let mut set = synthetic::report_set(true);
    // A reason and a channel that need quoting.
    set.outputs[0].measurements[0].reason = "odd, \"quoted\" reason".into();
    set.outputs[0].measurements[0].channel = "radar:Site, \"B\"".into();
    write_report_set(&dir.0, &set).unwrap();
    for out in &set.outputs {
        let mode = out.mode.as_str();
        let (_, rows) = read_csv(&dir.0.join(format!("deviations_{mode}.csv")));
        assert_eq!(rows.len(), out.deviations.len());
        for (r, d) in rows.iter().zip(&out.deviations) {
            let want = [
                d.t_s, d.dx_m, d.dy_m, d.dz_m, d.sx_m, d.sy_m, d.sz_m, d.dvx_mps, d.dvy_mps,
                d.dvz_mps, d.svx_mps, d.svy_mps, d.svz_mps,
            ];
            for (cell, w) in r.iter().zip(want) {
                assert_eq!(f(cell), w);
            }
            assert_eq!(of(&r[13]), d.true_dx_m);
            assert_eq!(of(&r[14]), d.true_dy_m);
            assert_eq!(of(&r[15]), d.true_dz_m);
            assert_eq!(of(&r[16]), d.true_dvx_mps);
            assert_eq!(of(&r[19]), d.nees);
        }

        let (_, rows) = read_csv(&dir.0.join(format!("trajectory_{mode}.csv")));
        assert_eq!(rows.len(), out.trajectory.len());
        for (r, t) in rows.iter().zip(&out.trajectory) {
            let want = [
                t.t_s,
                t.x_m,
                t.y_m,
                t.z_m,
                t.vx_mps,
                t.vy_mps,
                t.vz_mps,
                t.sigma_pos_m,
                t.sigma_vel_mps,
                t.p_manoeuvre,
                t.p_quiet,
            ];
            let got: Vec<f64> = r.iter().map(|c| f(c)).collect();
            assert_eq!(got, want);
        }

        let (_, rows) = read_csv(&dir.0.join(format!("measurements_{mode}.csv")));
        assert_eq!(rows.len(), out.measurements.len());
        for (r, m) in rows.iter().zip(&out.measurements) {
            assert_eq!(f(&r[0]), m.t_s);
            assert_eq!(r[1], m.channel);
            assert_eq!(r[2], m.kind);
            assert_eq!(r[3], m.disposition.as_str());
            assert_eq!(r[4], m.reason);
            assert_eq!(r[5], m.origin);
            let nu: Vec<f64> = r[6..12].iter().filter_map(|c| of(c)).collect();
            let sig: Vec<f64> = r[12..18].iter().filter_map(|c| of(c)).collect();
            assert_eq!(nu, m.innovation);
            assert_eq!(sig, m.innovation_sigma);
            assert_eq!(of(&r[18]), m.nis);
            let gross = match r[19].as_str() {
                "" => None,
                "true" => Some(true),
                "false" => Some(false),
                other => panic!("gross {other:?}"),
            };
            assert_eq!(gross, m.gross);
        }
        let rejected = rows.iter().filter(|r| r[3] != "used").count();
        let want = out
            .measurements
            .iter()
            .filter(|m| m.disposition != DispositionKind::Used)
            .count();
        assert_eq!(rejected, want);
    }
}

/// Every key path of CONTRACT's summary.json.
fn check_summary(v: &serde_json::Value, modes: &[&str]) {
    assert!(v["scenario"].is_string());
    assert!(v.get("seed").is_some());
    let orbit_keys = ["hmin_km", "hmax_km", "period_min", "incl_deg"];
    let groups: [(&str, &[&str]); 4] = [
        (
            "cutoff",
            &[
                "t_s",
                "position_error_m",
                "velocity_error_mps",
                "position_sigma_m",
                "velocity_sigma_mps",
            ],
        ),
        (
            "measurements",
            &[
                "received",
                "used",
                "rejected_stage1",
                "rejected_stage2",
                "gross_injected",
                "gross_rejected",
                "good_rejected",
            ],
        ),
        ("consistency", &["nees_mean", "nis_mean"]),
        ("timing", &["process_s", "measurements_per_s"]),
    ];
    let obj = v["modes"].as_object().unwrap();
    assert_eq!(obj.len(), modes.len());
    for mode in modes {
        let m = &v["modes"][mode];
        for (group, keys) in groups {
            for key in keys {
                assert!(
                    m[group].get(key).is_some(),
                    "modes.{mode}.{group}.{key} missing"
                );
            }
        }
        for which in ["estimated", "reference", "error", "sigma"] {
            for key in orbit_keys {
                assert!(
                    m["orbit"][which].get(key).is_some(),
                    "modes.{mode}.orbit.{which}.{key} missing"
                );
            }
        }
    }
}

#[test]
fn summary_json_has_every_contract_key_and_nulls_without_truth() {
    let dir = TempDir::new("summary");
    let set = synthetic::report_set(true);
    write_report_set(&dir.0, &set).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.0.join("summary.json")).unwrap())
            .unwrap();
    check_summary(&v, &["radar", "loose", "tight"]);
    assert_eq!(v["seed"], 1);
    let radar = &set.outputs[0];
    assert_eq!(
        v["modes"]["radar"]["measurements"]["received"],
        radar.counts.received
    );
    assert_eq!(
        v["modes"]["radar"]["measurements"]["gross_rejected"],
        radar.counts.gross_rejected
    );
    let err = radar.orbit.unwrap().error.unwrap();
    assert_eq!(
        v["modes"]["radar"]["orbit"]["error"]["hmax_km"].as_f64(),
        Some(err.hmax_km)
    );
    assert!(v["modes"]["tight"]["cutoff"]["position_error_m"].is_number());

    let dir = TempDir::new("summary-notruth");
    let mut set = synthetic::report_set(false);
    set.outputs[2].orbit = None;
    write_report_set(&dir.0, &set).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.0.join("summary.json")).unwrap())
            .unwrap();
    check_summary(&v, &["radar", "loose", "tight"]);
    assert!(v["seed"].is_null());
    assert!(v["modes"]["radar"]["cutoff"]["position_error_m"].is_null());
    assert!(v["modes"]["radar"]["orbit"]["error"]["hmin_km"].is_null());
    assert!(v["modes"]["radar"]["orbit"]["estimated"]["hmin_km"].is_number());
    assert!(v["modes"]["radar"]["consistency"]["nees_mean"].is_null());
    assert!(v["modes"]["tight"]["orbit"]["estimated"]["incl_deg"].is_null());
}

#[test]
fn the_page_is_self_contained_and_embeds_the_figures() {
    let dir = TempDir::new("html");
    let mut set = synthetic::report_set(true);
    set.scenario = "a <b> & c".into();
    write_report_set(&dir.0, &set).unwrap();
    let html = std::fs::read_to_string(dir.0.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    let lower = html.to_lowercase();
    for bad in [
        "http", "src=\"/", "src=", "href=", "<script", "url(", "@import", "<link",
    ] {
        assert!(!lower.contains(bad), "page contains {bad:?}");
    }
    // Figure 1 of each mode and the modes compared.
    assert_eq!(html.matches("<svg").count(), 4);
    assert_eq!(html.matches("</svg>").count(), 4);
    assert!(html.contains("Every mode on the same axes: |error| (solid) and 3σ (dashed)"));
    assert!(html.contains("a &lt;b&gt; &amp; c"));
    assert!(html.contains("table 6"));
    for mode in ["radar", "loose", "tight"] {
        assert!(html.contains(&format!("id=\"mode-{mode}\"")));
    }
    assert!(html.ends_with("</html>\n"));
}

#[test]
fn png_has_the_magic_and_the_requested_size() {
    let dir = TempDir::new("png");
    write_report_set(&dir.0, &synthetic::report_set(true)).unwrap();
    let png = std::fs::read(dir.0.join("figures/deviation_radar.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&png[12..16], b"IHDR");
    let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((w, h), ascent_report::FIGURE_SIZE);
    assert_eq!((w, h), (1200, 900));
}

#[test]
fn svg_is_well_formed_enough_and_carries_the_labels() {
    let dir = TempDir::new("svg");
    write_report_set(&dir.0, &synthetic::report_set(true)).unwrap();
    let svg = std::fs::read_to_string(dir.0.join("figures/deviation_loose.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<svg").count(), 1);
    for text in [
        "ΔX, km",
        "ΔY, km",
        "ΔZ, km",
        "t, s from lift-off",
        "loose mode",
        "reference at end",
    ] {
        assert!(svg.contains(text), "svg lacks {text:?}");
    }
}

#[test]
fn no_truth_means_no_truth_columns_and_no_reference_mark() {
    let dir = TempDir::new("notruth");
    write_report_set(&dir.0, &synthetic::report_set(false)).unwrap();
    let (header, rows) = read_csv(&dir.0.join("deviations_radar.csv"));
    assert_eq!(header.len(), 13);
    assert_eq!(rows.len(), 54);
    let svg = std::fs::read_to_string(dir.0.join("figures/deviation_radar.svg")).unwrap();
    assert!(!svg.contains("reference at end"));
    assert!(!svg.contains("truth"));
}

#[test]
fn empty_outputs_still_give_a_report() {
    let dir = TempDir::new("empty");
    let mut out = synthetic::output(Mode::Radar, false);
    out.deviations.clear();
    out.trajectory.clear();
    out.measurements.clear();
    out.orbit = None;
    let set = ReportSet {
        scenario: "empty".into(),
        seed: None,
        outputs: vec![out],
        truth: false,
    };
    write_report_set(&dir.0, &set).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.0.join("trajectory_radar.csv")).unwrap(),
        format!("{TRAJ}\n")
    );
    assert!(dir.0.join("figures/deviation_radar.png").is_file());
    let html = std::fs::read_to_string(dir.0.join("report.html")).unwrap();
    assert!(html.contains("no closed orbit"));
}

#[test]
fn errors_name_the_file_or_the_mode() {
    let dir = TempDir::new("errors");
    let mut set = synthetic::report_set(true);
    set.outputs.push(synthetic::output(Mode::Tight, true));
    match write_report_set(&dir.0, &set) {
        Err(ReportError::DuplicateMode { mode }) => assert_eq!(mode, "tight"),
        other => panic!("{other:?}"),
    }

    // The report directory is a file.
    let blocker = dir.0.join("blocker");
    std::fs::write(&blocker, "x").unwrap();
    let err = write_report_set(&blocker, &synthetic::report_set(true)).unwrap_err();
    assert!(err.to_string().contains("blocker"), "{err}");

    let mut set = synthetic::report_set(true);
    set.outputs[0].measurements[3].innovation = vec![1.0; 7];
    let err = write_report_set(&dir.0.join("out"), &set).unwrap_err();
    assert!(
        matches!(err, ReportError::TooManyComponents { count: 7, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("measurements_radar.csv"), "{err}");
}

/// A smoothed run (`--smooth`) adds its CSV, with the same columns, its
/// figure and its scores; the others stay as they were.
#[test]
fn a_smoothed_run_adds_its_reports_figure_and_scores() {
    let dir = TempDir::new("smoothed");
    let mut set = synthetic::report_set(true);
    set.outputs[0] = synthetic::with_smoothing(set.outputs[0].clone());
    let written = write_report_set(&dir.0, &set).unwrap();
    let names: Vec<String> = written
        .files
        .iter()
        .map(|p| p.strip_prefix(&dir.0).unwrap().display().to_string())
        .collect();
    for f in [
        "deviations_smoothed_radar.csv",
        "figures/smoothed_radar.svg",
        "figures/smoothed_radar.png",
    ] {
        assert!(names.iter().any(|n| n == f), "{f} not in {names:?}");
    }
    assert!(!names.iter().any(|n| n.contains("smoothed_loose")));
    let (header, rows) = read_csv(&dir.0.join("deviations_smoothed_radar.csv"));
    let (filtered_header, filtered) = read_csv(&dir.0.join("deviations_radar.csv"));
    assert_eq!((header, rows.len()), (filtered_header, filtered.len()));
    // σ no larger than the filter's at any report.
    for (s, f) in rows.iter().zip(&filtered) {
        assert!(self::f(&s[4]) <= self::f(&f[4]) + 1e-9, "{s:?} vs {f:?}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.0.join("summary.json")).unwrap())
            .unwrap();
    let smoothing = &v["modes"]["radar"]["smoothing"];
    let error = |k: &str| smoothing[k]["position_error_rms_m"].as_f64().unwrap();
    assert!(error("smoothed") < error("filtered"), "{smoothing}");
    assert!(v["modes"]["loose"]["smoothing"].is_null());
    let html = std::fs::read_to_string(dir.0.join("report.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 5);
    assert!(html.contains("RTS-smoothed"));
}

/// Impact points add their CSV (exact columns, `in_orbit` after cutoff)
/// and the map; a mode without them has neither.
#[test]
fn impact_points_add_their_table_and_map() {
    let dir = TempDir::new("impact");
    let mut set = synthetic::report_set(true);
    set.outputs[1] = synthetic::with_impacts(set.outputs[1].clone());
    write_report_set(&dir.0, &set).unwrap();
    let (header, rows) = read_csv(&dir.0.join("impact_loose.csv"));
    assert_eq!(header.join(","), ascent_report::IMPACT_COLUMNS.join(","));
    assert_eq!(
        header.join(","),
        "t_s,lat_deg,lon_deg,flight_s,sigma_major_m,sigma_minor_m,major_azimuth_deg,\
true_lat_deg,true_lon_deg,miss_m,in_orbit"
    );
    assert_eq!(rows.len(), set.outputs[1].deviations.len());
    let last = rows.last().unwrap();
    assert_eq!((last[1].as_str(), last[10].as_str()), ("", "true"));
    assert_eq!(rows[0][10], "false");
    assert!((f(&rows[0][1]) - 45.92).abs() < 1e-12);
    let png = std::fs::read(dir.0.join("figures/impact_loose.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(!dir.0.join("impact_radar.csv").exists());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.0.join("summary.json")).unwrap())
            .unwrap();
    let impact = &v["modes"]["loose"]["impact"];
    assert!(
        (impact["miss_rms_m"].as_f64().unwrap() - 11.1).abs() < 1e-9,
        "{impact}"
    );
    assert!(impact["last_t_s"].as_f64().unwrap() < 530.0);
    assert!(v["modes"]["radar"]["impact"].is_null());
    let html = std::fs::read_to_string(dir.0.join("report.html")).unwrap();
    assert!(html.contains("Instantaneous impact point at"));
    assert_eq!(html.matches("<svg").count(), 5);
}

/// The modes compared: every mode's 3σ, and its |error| only with a truth.
#[test]
fn the_modes_figure_draws_every_mode_and_errors_only_with_a_truth() {
    for truth in [true, false] {
        let set = synthetic::report_set(truth);
        let svg =
            ascent_report::modes_figure("t", &set.outputs, truth, ascent_report::FigureFormat::Svg)
                .unwrap();
        let svg = String::from_utf8(svg).unwrap();
        for mode in ["radar", "loose", "tight"] {
            assert!(svg.contains(&format!("{mode}: 3σ")), "{mode}");
            assert_eq!(svg.contains(&format!("{mode}: |error|")), truth, "{mode}");
        }
    }
}

#[test]
fn tables_written_as_the_run_goes_equal_those_written_at_the_end() {
    use ascent_track::RowSink;
    let mut kept = synthetic::report_set(true);
    // Tight mode's rows carry the receiver clock (`clock_tight.csv`).
    let tight = kept
        .outputs
        .iter_mut()
        .find(|o| o.mode == Mode::Tight)
        .unwrap();
    for (k, r) in tight.trajectory.iter_mut().enumerate() {
        r.clock = Some(ascent_track::records::ClockEstimate {
            bias_m: (k as f64, 1.5),
            drift_mps: (0.1, 0.01),
            glonass_offset_m: Some((3.0, 0.5)),
            galileo_offset_m: None,
        });
    }
    // And each a state at cutoff, so that the OEM is written.
    for out in &mut kept.outputs {
        let last = *out.trajectory.last().unwrap();
        let mut covariance = [[0.0; 6]; 6];
        (0..6).for_each(|i| covariance[i][i] = 1.0 + i as f64);
        out.cutoff.state = Some(ascent_track::records::CutoffState {
            epoch_tai_s: 3.8e9 + last.t_s,
            r_ecef_m: [last.x_m, last.y_m, last.z_m],
            v_ecef_mps: [last.vx_mps, last.vy_mps, last.vz_mps],
            covariance,
        });
        out.cutoff.t_s = last.t_s;
    }
    let held = TempDir::new("rows-held");
    write_report_set(&held.0, &kept).unwrap();
    // The same runs, their rows sent to files as they come.
    let streamed_dir = TempDir::new("rows-streamed");
    let mut set = kept.clone();
    let mut streamed = Vec::new();
    for out in &mut set.outputs {
        let mut files = ascent_report::RowFiles::create(&streamed_dir.0, out.mode).unwrap();
        for r in std::mem::take(&mut out.measurements) {
            files.measurement(&r).unwrap();
        }
        for r in std::mem::take(&mut out.trajectory) {
            files.trajectory(&r).unwrap();
        }
        streamed.push(files.close().unwrap());
    }
    ascent_report::write_report_set_streamed(&streamed_dir.0, &set, &streamed).unwrap();
    let names = |dir: &Path| {
        let mut v: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&held.0), names(&streamed_dir.0));
    for name in ["clock_tight.csv", "trajectory_loose.oem"] {
        assert!(names(&held.0).iter().any(|n| n == name), "{name}");
    }
    for name in names(&held.0) {
        let (a, b) = (held.0.join(&name), streamed_dir.0.join(&name));
        if a.is_file() {
            assert!(
                std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
                "{name:?} differs"
            );
        }
    }
    // A table already there is never overwritten.
    let again = ascent_report::RowFiles::create(&streamed_dir.0, Mode::Radar);
    assert!(matches!(again, Err(ReportError::Io { .. })));
}

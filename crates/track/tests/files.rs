//! Reading recorded measurements: counts against the shared files' own
//! documented contents (testdata/gnss/README.md, testdata/ccsds/README.md).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_gnss::System;
use ascent_track::files::{load_obs, load_pvt, load_radar};
use ascent_track::{GnssMeasurement, Payload};

fn testdata(path: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../testdata/{path}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn obs_file_gives_every_c1c_and_d1c() {
    // The README: C1C and D1C on all 663 GPS lines and on 539 GLONASS lines.
    let text = testdata("gnss/ESBC00DNK_R_20201770000_01D_30S_MO.first30min.rnx");
    let gr = [System::Gps, System::Glonass];
    let loaded = load_obs(&text, "esbc.rnx", None, &gr).unwrap();
    let count =
        |f: fn(&Payload) -> bool| loaded.measurements.iter().filter(|m| f(&m.payload)).count();
    let pr = count(|p| matches!(p, Payload::Gnss(GnssMeasurement::Pseudorange { .. })));
    let prr = count(|p| matches!(p, Payload::Gnss(GnssMeasurement::PseudorangeRate { .. })));
    let glonass_pr = count(
        |p| matches!(p, Payload::Gnss(GnssMeasurement::Pseudorange { sat, .. }) if sat.system == ascent_gnss::System::Glonass),
    );
    assert_eq!((pr, glonass_pr), (663 + 539, 539));
    // Every D1C (as many as C1C) is either a rate or a note saying why not;
    // one more note says the records of other systems were not used: 505
    // Galileo, 621 BeiDou and 219 SBAS lines (the last two had vanished
    // without a word, the reader taking no values of them).
    let (galileo, per_record): (Vec<_>, Vec<_>) = loaded
        .notes
        .iter()
        .partition(|n| n.contains("does not track"));
    assert_eq!(galileo.len(), 1);
    assert!(
        galileo[0].contains("1345 satellite records") && galileo[0].contains("tracks GR"),
        "{}",
        galileo[0]
    );
    // The other 61 of the file's 600 GLONASS lines have neither value:
    // each is noted (they had vanished without a word too).
    let empty = |n: &&&String| n.contains("has no C1C or D1C");
    assert_eq!(per_record.iter().filter(empty).count(), 600 - 539);
    assert_eq!(prr + per_record.len() - (600 - 539), 663 + 539);
    // A receiver that tracks Galileo too takes them: 505 pseudoranges and
    // as many rates (E1's wavelength is GPS L1's); the note keeps BeiDou's
    // and SBAS's.
    let gre = [System::Gps, System::Glonass, System::Galileo];
    let with_e = load_obs(&text, "esbc.rnx", None, &gre).unwrap();
    let of_e = |f: fn(&GnssMeasurement) -> bool| {
        (with_e.measurements.iter())
            .filter(|m| matches!(&m.payload, Payload::Gnss(g) if g.sat().is_some_and(|s| s.system == System::Galileo) && f(g)))
            .count()
    };
    let e_pr = of_e(|g| matches!(g, GnssMeasurement::Pseudorange { .. }));
    let e_prr = of_e(|g| matches!(g, GnssMeasurement::PseudorangeRate { .. }));
    assert_eq!(e_pr, 505);
    assert!(e_prr > 0 && e_prr <= e_pr, "{e_prr}");
    let others = with_e.notes.iter().filter(|n| n.contains("does not track"));
    assert!(
        others.clone().count() == 1 && others.clone().all(|n| n.contains("840 satellite records"))
    );
    // A static receiver: pseudorange-rates are satellite range rates, < 1 km/s.
    for m in &loaded.measurements {
        if let Payload::Gnss(GnssMeasurement::PseudorangeRate { prr_mps, .. }) = m.payload {
            assert!(prr_mps.abs() < 1_000.0, "{prr_mps}");
        }
    }
}

#[test]
fn tdm_example_gives_its_radar_measurements_and_notes_the_rest() {
    let loaded = load_radar(&testdata("ccsds/TDMExample6.txt"), "TDMExample6.txt", None).unwrap();
    assert_eq!(loaded.measurements.len(), 4);
    assert!(loaded
        .notes
        .iter()
        .all(|n| n.starts_with("TDMExample6.txt:") && n.contains("unsupported")));
    assert!(loaded.measurements[0]
        .origin
        .starts_with("TDMExample6.txt:"));
}

#[test]
fn pvt_csv_reads_and_refuses_with_line_numbers() {
    let good =
        "# epoch: 2020-06-25T06:00:00 UTC\ntime_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m\n\
                1,6.5e6,0,0,0,7500,0,3\n2,6.5e6,7500,0,0,7500,0,\n";
    let loaded = load_pvt(good, "pvt.csv", None).unwrap();
    assert_eq!(loaded.measurements.len(), 2);
    match &loaded.measurements[1].payload {
        Payload::Gnss(GnssMeasurement::Pvt { sigma_pos_m, .. }) => assert_eq!(*sigma_pos_m, None),
        other => panic!("{other:?}"),
    }
    for (bad, line) in [
        ("# epoch: 2020-06-25T06:00:00 UTC\ntime_s,x_m,y_m,z_m,vx_mps,vy_mps\n", 2),
        ("# epoch: 2020-06-25T06:00:00 UTC\ntime_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n1,2,3\n", 3),
        ("# epoch: 2020-06-25T06:00:00 UTC\ntime_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n1,a,0,0,0,0,0\n", 3),
        ("time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n1,0,0,0,0,0,0\n", 2),
    ] {
        let e = load_pvt(bad, "pvt.csv", None).unwrap_err().to_string();
        assert!(e.starts_with(&format!("pvt.csv:{line}:")), "{e}");
    }
}

/// A TDM with one segment per station, as `ascent simulate` writes it: the
/// second station's segment starts back in time. The loader interleaves the
/// stations by time (a filter fed segment by segment would refuse most of
/// the second one as going back in time), each station in its own order.
#[test]
fn tdm_segments_of_several_stations_come_out_in_time_order() {
    let segment = |station: &str, seconds: &[u32]| {
        let rows: String = seconds
            .iter()
            .map(|s| {
                format!(
                    "RANGE = 2020-06-25T06:00:{s:02} 1000.0\n\
                     ANGLE_1 = 2020-06-25T06:00:{s:02} 10.0\n\
                     ANGLE_2 = 2020-06-25T06:00:{s:02} 20.0\n"
                )
            })
            .collect();
        format!(
            "META_START\nTIME_SYSTEM = GPS\nPARTICIPANT_1 = {station}\nPARTICIPANT_2 = LV\n\
             MODE = SEQUENTIAL\nPATH = 1,2,1\nRANGE_UNITS = km\nANGLE_TYPE = AZEL\n\
             META_STOP\nDATA_START\n{rows}DATA_STOP\n"
        )
    };
    let text = format!(
        "CCSDS_TDM_VERS = 1.0\nCREATION_DATE = 2020-06-25T07:00:00\nORIGINATOR = TEST\n{}{}",
        segment("A", &[0, 2, 4]),
        segment("B", &[1, 3, 5])
    );
    let loaded = load_radar(&text, "two.tdm", None).unwrap();
    let stations: Vec<&str> = loaded
        .measurements
        .iter()
        .map(|m| match &m.payload {
            Payload::Radar(r) => r.station.as_str(),
            _ => "?",
        })
        .collect();
    assert_eq!(stations, ["A", "B", "A", "B", "A", "B"]);
    assert!(loaded
        .measurements
        .windows(2)
        .all(|w| w[0].epoch < w[1].epoch));
}

/// A fix's covariance survives the CSV: written by `export::pvt_csv`, read
/// back by `load_pvt`, bit for bit (shortest round-trip decimals); a file
/// with some of the twelve columns, or a row with some of the fields, is
/// refused at its line.
#[test]
fn pvt_csv_keeps_the_fix_covariance_and_refuses_a_partial_one() {
    use ascent_track::export::pvt_csv;
    use ascent_track::{FixCovariance, Measurement};
    use nalgebra::{Matrix3, Vector3};
    let epoch = ascent_core::time::parse_epoch("2020-06-25T06:00:00 GPST").unwrap();
    let pos = Matrix3::new(0.61, 0.12, -0.2, 0.12, 1.7, 0.33, -0.2, 0.33, 0.9);
    let vel = pos * 1e-3;
    let fix = |t_s: f64, covariance: Option<Box<FixCovariance>>| Measurement {
        epoch: epoch + hifitime::Duration::from_seconds(t_s),
        payload: Payload::Gnss(GnssMeasurement::Pvt {
            r_ecef_m: Vector3::new(1.0e6, 4.5e6, 4.4e6),
            v_ecef_mps: Vector3::new(7.0e3, 1.0, 2.0),
            sigma_pos_m: Some(1.0),
            sigma_vel_mps: Some(0.03),
            covariance,
        }),
        origin: "sim".into(),
        fault: None,
    };
    let cov = FixCovariance {
        pos_m2: pos,
        vel_m2ps2: vel,
    };
    let written = pvt_csv(&[fix(1.0, Some(Box::new(cov))), fix(2.0, None)], epoch);
    let back = load_pvt(&written, "pvt.csv", None).unwrap().measurements;
    let covariance_of = |m: &Measurement| match &m.payload {
        Payload::Gnss(GnssMeasurement::Pvt { covariance, .. }) => covariance.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(covariance_of(&back[0]).as_deref(), Some(&cov));
    assert_eq!(covariance_of(&back[1]), None);

    let header =
        "# epoch: 2020-06-25T06:00:00 UTC\ntime_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,cov_xx_m2\n";
    let e = load_pvt(header, "pvt.csv", None).unwrap_err().to_string();
    assert!(
        e.starts_with("pvt.csv:2:") && e.contains("1 of the 12"),
        "{e}"
    );
    let mut lines: Vec<String> = written.lines().map(String::from).collect();
    lines[2] = lines[2].rsplit_once(',').unwrap().0.to_string() + ",";
    let e = load_pvt(&lines.join("\n"), "pvt.csv", None)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("pvt.csv:3:") && e.contains("11 of the 12"),
        "{e}"
    );
}

/// `process_files` says which file failed, and how, as a value a caller can
/// match on: the peer's good files with one of them broken at a time.
#[test]
fn process_errors_are_typed_and_name_the_file() {
    use ascent_track::files::FileError;
    use ascent_track::process::{process_files, FileInputs, ProcessError};
    use ascent_track::{Mode, ReceiverModel, TrackConfig};
    let peer = |f: &str| {
        std::path::PathBuf::from(format!(
            "{}/../../testdata/peer-ballistic/{f}",
            env!("CARGO_MANIFEST_DIR")
        ))
    };
    let dir = std::env::temp_dir().join(format!("ascent-typed-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = FileInputs {
        nominal: peer("nominal.csv"),
        stations: peer("stations.csv"),
        radar: vec![peer("radar.csv")],
        ..Default::default()
    };
    let run = |inputs: &FileInputs, modes: &[Mode]| {
        process_files(
            inputs,
            modes,
            &TrackConfig::default(),
            &ReceiverModel::default(),
        )
    };
    assert!(run(&good, &[Mode::Radar]).is_ok());

    let missing = FileInputs {
        nominal: dir.join("absent.csv"),
        ..good.clone()
    };
    let e = run(&missing, &[Mode::Radar]).unwrap_err();
    assert!(
        matches!(&e, ProcessError::Unreadable { path, .. } if path.ends_with("absent.csv")),
        "{e}"
    );

    let latin1 = dir.join("stations.csv");
    let mut bytes = std::fs::read(peer("stations.csv")).unwrap();
    bytes.extend_from_slice(b"BETA\xe9,1,2,3\n");
    std::fs::write(&latin1, &bytes).unwrap();
    let lines = bytes.iter().filter(|&&b| b == b'\n').count();
    let e = run(
        &FileInputs {
            stations: latin1,
            ..good.clone()
        },
        &[Mode::Radar],
    )
    .unwrap_err();
    assert!(
        matches!(e, ProcessError::NotUtf8 { line, byte: 0xe9, .. } if line == lines),
        "{e}"
    );

    let radar = dir.join("radar.csv");
    let text = std::fs::read_to_string(peer("radar.csv")).unwrap();
    std::fs::write(&radar, text.replacen("time_s", "tim_s", 1)).unwrap();
    let e = run(
        &FileInputs {
            radar: vec![radar],
            ..good.clone()
        },
        &[Mode::Radar],
    )
    .unwrap_err();
    match &e {
        ProcessError::File(FileError::Radar(r)) => assert_eq!(r.line, 2, "{e}"),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("radar.csv:2"), "{e}");

    // The radar CSV is read as a stream; its bytes give the whole-file
    // readers' typed error all the same.
    let latin1_radar = dir.join("radar_latin1.csv");
    let mut bytes = std::fs::read(peer("radar.csv")).unwrap();
    let lines = bytes.iter().filter(|&&b| b == b'\n').count();
    bytes.extend_from_slice(b"600,Baik\xf4nur,1,2,3\n");
    std::fs::write(&latin1_radar, &bytes).unwrap();
    let inputs = FileInputs {
        radar: vec![latin1_radar.clone()],
        ..good.clone()
    };
    let e = run(&inputs, &[Mode::Radar]).unwrap_err();
    assert!(
        matches!(&e, ProcessError::NotUtf8 { path, line, byte: 0xf4 } if *line == lines + 1 && *path == latin1_radar),
        "{e}"
    );

    let e = run(&good, &[Mode::Tight]).unwrap_err();
    assert!(matches!(e, ProcessError::TightWithoutGnss), "{e}");
    let e = run(&good, &[Mode::Loose]).unwrap_err();
    assert!(matches!(e, ProcessError::LooseWithoutPvt), "{e}");
    // Another object's state as the reference (a 1998 satellite's for a
    // 2024 flight had given ΔH_max = −35,648 km and exit 0).
    let other = FileInputs {
        reference: Some(std::path::PathBuf::from(format!(
            "{}/../../testdata/ccsds/OPMExample2.txt",
            env!("CARGO_MANIFEST_DIR")
        ))),
        ..good.clone()
    };
    let e = run(&other, &[Mode::Radar]).unwrap_err();
    assert!(matches!(e, ProcessError::ReferenceEpoch { .. }), "{e}");

    // A report every nanosecond would be 6e11 rows: refused, not run.
    let config = TrackConfig {
        report_interval_s: 1e-9,
        ..TrackConfig::default()
    };
    let e = process_files(&good, &[Mode::Radar], &config, &ReceiverModel::default()).unwrap_err();
    assert!(e.to_string().contains("report_interval_s"), "{e}");
    // A negative initial σ had been squared into a positive one.
    let config = TrackConfig {
        initial_sigma_pos_m: -5.0,
        ..TrackConfig::default()
    };
    let e = process_files(&good, &[Mode::Radar], &config, &ReceiverModel::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains("filter.initial_sigma_pos_m = -5: must be > 0"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A truth is read with the nominal's limits and names the line of a bad
/// row: a position of 1e308 m had hung the run, a time going back had
/// been reported by row index.
#[test]
fn a_truth_refuses_unphysical_rows_and_times_going_back_at_their_line() {
    use ascent_track::truth_csv::read_truth;
    let nominal_text = testdata("peer-ballistic/nominal.csv");
    let nominal = ascent_core::nominal::Nominal::from_csv(&nominal_text, "n.csv", None).unwrap();
    // Orekit's truth.csv, its header renamed to the trajectory CSV's.
    let mut lines: Vec<String> = testdata("peer-ballistic/truth.csv")
        .lines()
        .map(String::from)
        .collect();
    lines[0] = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps".into();
    let read = |lines: &[String]| read_truth(&lines.join("\n"), "t.csv", &nominal);
    assert!(read(&lines).is_ok());
    let with_x = |row: &str, x: &str| {
        let mut f: Vec<&str> = row.split(',').collect();
        f[1] = x;
        f.join(",")
    };

    let mut huge = lines.clone();
    huge[101] = with_x(&lines[101], "1e308");
    let e = read(&huge).unwrap_err().to_string();
    assert!(
        e.starts_with("t.csv:102:") && e.contains("physical limit"),
        "{e}"
    );

    let mut back = lines.clone();
    back.swap(50, 51);
    let e = read(&back).unwrap_err().to_string();
    assert!(
        e.starts_with("t.csv:52:") && e.contains("does not increase"),
        "{e}"
    );

    let mut long = lines.clone();
    long[10].push_str(",7");
    let e = read(&long).unwrap_err().to_string();
    assert!(e.starts_with("t.csv:11:") && e.contains("fields"), "{e}");

    // A truth of other times scores nothing: refused (it had given every
    // score empty, silently); one of part of the flight is noted.
    use ascent_track::truth_csv::coverage;
    let shifted: Vec<String> = std::iter::once(lines[0].clone())
        .chain(lines[1..].iter().map(|row| {
            let (t, rest) = row.split_once(',').unwrap();
            format!("{},{rest}", t.parse::<f64>().unwrap() + 1000.0)
        }))
        .collect();
    let e = coverage(&read(&shifted).unwrap(), &nominal, "t.csv").unwrap_err();
    assert!(e.to_string().contains("nothing to score"), "{e}");
    let part = coverage(&read(&lines[..50]).unwrap(), &nominal, "t.csv").unwrap();
    assert!(part.is_some_and(|n| n.contains("not scored")));
    assert_eq!(
        coverage(&read(&lines).unwrap(), &nominal, "t.csv").unwrap(),
        None
    );
}

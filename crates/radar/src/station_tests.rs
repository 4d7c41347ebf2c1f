use super::*;

const CSV: &str = "\
# stations for a test
name,lat_deg,lon_deg,alt_m,sigma_range_m,sigma_az_rad,sigma_el_rad,min_el_deg
Tyuratam,45.96,63.31,100,15,2e-4,,5

Dzhusaly,45.48,64.08,-20.5,,,3e-4,
";

#[test]
fn contract_csv_values_and_defaults() {
    let s = read_stations_csv(CSV, "st.csv").unwrap();
    assert_eq!(s.len(), 2);
    assert_eq!(s[0].name, "Tyuratam");
    assert_eq!(
        (s[0].lat_deg, s[0].lon_deg, s[0].alt_m),
        (45.96, 63.31, 100.0)
    );
    assert_eq!((s[0].sigma_range_m, s[0].sigma_az_rad), (15.0, 2e-4));
    assert_eq!(s[0].sigma_el_rad, DEFAULT_SIGMA_EL_RAD);
    assert_eq!(s[0].min_el_deg, 5.0);
    assert_eq!(s[1].alt_m, -20.5);
    assert_eq!(s[1].sigma_range_m, DEFAULT_SIGMA_RANGE_M);
    assert_eq!(s[1].measures, Measures::ALL);
    assert_eq!(s[1].max_range_m, None);
}

#[test]
fn minimal_csv_and_ascent_columns() {
    let text = "name,lat_deg,lon_deg,alt_m,measures,max_range_m,rate_hz,range_bias_m\n\
                A,1,2,3,az+el,2.5e6,0.5,12\nB,0,0,0,range,,,\n";
    let s = read_stations_csv(text, "x").unwrap();
    assert_eq!(s[0].measures.mask(), 0b110);
    assert_eq!(s[0].max_range_m, Some(2.5e6));
    assert_eq!(s[0].rate_hz, 0.5);
    assert_eq!(s[0].range_bias_m, Some(12.0));
    assert_eq!(s[1].measures.mask(), 0b001);
    assert_eq!(s[1].rate_hz, DEFAULT_RATE_HZ);
}

#[test]
fn a_doppler_station_reads_and_writes_its_range_rate_and_sigma() {
    let text = "name,lat_deg,lon_deg,alt_m,measures,sigma_range_rate_mps\n\
                A,1,2,3,range+doppler,0.05\nB,0,0,0,az+el,\n";
    let s = read_stations_csv(text, "x").unwrap();
    assert_eq!(s[0].measures.mask(), 0b1001);
    assert_eq!(s[0].sigma(3), 0.05);
    assert_eq!(s[1].sigma_range_rate_mps, DEFAULT_SIGMA_RANGE_RATE_MPS);
    let written = write_stations_csv(&s);
    assert!(written
        .lines()
        .next()
        .unwrap()
        .ends_with(",sigma_range_rate_mps"));
    assert_eq!(read_stations_csv(&written, "w.csv").unwrap(), s);
    let toml = stations_to_toml(&s).unwrap();
    assert_eq!(stations_from_toml(&toml, "w.toml").unwrap(), s);
    // A station without it writes the file it always did.
    let plain = write_stations_csv(&s[1..]);
    assert!(!plain.contains("range_rate"), "{plain}");
    assert!(!stations_to_toml(&s[1..]).unwrap().contains("range_rate"));
}

fn csv_error(text: &str) -> StationError {
    read_stations_csv(text, "st.csv").unwrap_err()
}

#[test]
fn csv_errors_name_file_and_line() {
    let head = "name,lat_deg,lon_deg,alt_m\n";
    let e = csv_error(&format!("{head}A,1,2,3\nB,91,2,3\n"));
    assert_eq!(e.line, 3);
    assert_eq!(e.station.as_deref(), Some("B"));
    assert!(
        e.to_string()
            .starts_with("st.csv:3: station \"B\": lat_deg = 91"),
        "{e}"
    );
    let e = csv_error(&format!("{head}A,1,x,3\n"));
    assert_eq!(e.line, 2);
    assert!(matches!(e.kind, StationErrorKind::BadCell { .. }));
    assert_eq!(csv_error(&format!("{head}A,1,2\n")).line, 2);
    assert_eq!(csv_error(&format!("{head}A,1,2,3\nA,1,2,3\n")).line, 3);
    assert_eq!(csv_error("name,lat_deg,lon_deg\n").line, 1);
    assert_eq!(csv_error("name,lat_deg,lon_deg,alt_m,colour\n").line, 1);
    assert!(matches!(csv_error(head).kind, StationErrorKind::Empty));
    let e = csv_error("name,lat_deg,lon_deg,alt_m,measures\nA,1,2,3,sonar\n");
    assert_eq!(e.line, 2);
    let e = csv_error("name,lat_deg,lon_deg,alt_m,sigma_range_m\nA,1,2,3,-1\n");
    assert!(e.to_string().contains("sigma_range_m"), "{e}");
    let e = csv_error("name,lat_deg,lon_deg,alt_m\nA,NaN,2,3\n");
    assert!(e.to_string().contains("lat_deg"), "{e}");
}

const TOML: &str = r#"
[[station]]
name = "Tyuratam"
lat_deg = 45.96
lon_deg = 63.31
alt_m = 100.0
sigma_range_m = 15.0
sigma_az_rad = 2e-4
min_el_deg = 5.0

[[station]]
name = "Kolpashevo"
lat_deg = 58.3
lon_deg = 82.9
alt_m = 70.0
measures = { range = true, azimuth = false, elevation = false }
max_range_m = 3.0e6
rate_hz = 0.2
range_bias_m = -4.0
"#;

#[test]
fn toml_values_and_defaults() {
    let s = stations_from_toml(TOML, "sc.toml").unwrap();
    assert_eq!(s.len(), 2);
    assert_eq!(s[0].sigma_az_rad, 2e-4);
    assert_eq!(s[0].sigma_el_rad, DEFAULT_SIGMA_EL_RAD);
    assert_eq!(s[1].measures.mask(), 1);
    assert_eq!(s[1].max_range_m, Some(3.0e6));
    assert_eq!(s[1].range_bias_m, Some(-4.0));
    // The TOML form and the CSV form of the same stations agree.
    let csv = read_stations_csv(CSV, "st.csv").unwrap();
    assert_eq!(s[0], csv[0]);
}

#[test]
fn toml_errors_have_lines() {
    let bad = TOML.replace("lat_deg = 58.3", "lat_deg = 158.3");
    let e = stations_from_toml(&bad, "sc.toml").unwrap_err();
    assert_eq!(e.station.as_deref(), Some("Kolpashevo"));
    assert_eq!(e.line, 11, "{e}");
    let bad = TOML.replace("rate_hz = 0.2", "rate_hz = \"fast\"");
    let e = stations_from_toml(&bad, "sc.toml").unwrap_err();
    assert_eq!(e.line, 18, "{e}");
    // A σ no radar declares (1e308 m had had every measurement rejected).
    let bad = TOML.replace("lat_deg = 58.3", "lat_deg = 58.3\nsigma_az_rad = 30.0");
    let e = stations_from_toml(&bad, "sc.toml").unwrap_err();
    assert!(
        e.line == 11 && e.to_string().contains("sigma_az_rad = 30 is outside"),
        "{e}"
    );
    // A rate no radar outputs (it had asked the simulator for terabytes).
    let bad = TOML.replace("rate_hz = 0.2", "rate_hz = 1e9");
    let e = stations_from_toml(&bad, "sc.toml").unwrap_err();
    assert!(e.line == 11 && e.to_string().contains("rate_hz"), "{e}");
    let bad = TOML.replace("rate_hz", "colour");
    let e = stations_from_toml(&bad, "sc.toml").unwrap_err();
    assert!(e.to_string().contains("colour"), "{e}");
    assert!(stations_from_toml("", "e.toml").is_err());
    // The second of two stations of one name, at its table's line.
    let twice = TOML.replace("Kolpashevo", "Tyuratam");
    let e = stations_from_toml(&twice, "sc.toml").unwrap_err();
    assert_eq!(
        (e.line, e.station.as_deref()),
        (11, Some("Tyuratam")),
        "{e}"
    );
    assert!(matches!(
        e.kind,
        StationErrorKind::Invalid(StationProblem::Duplicate(_))
    ));
    // Lines are counted in bytes past multi-byte names.
    let cyrillic = TOML
        .replace("Tyuratam", "Тюратам")
        .replace("rate_hz", "colour");
    let e = stations_from_toml(&cyrillic, "sc.toml").unwrap_err();
    assert_eq!(e.line, 18, "{e}");
}

#[test]
fn writers_round_trip() {
    let s = stations_from_toml(TOML, "sc.toml").unwrap();
    let back = read_stations_csv(&write_stations_csv(&s), "w.csv").unwrap();
    assert_eq!(back, s);
    let back = stations_from_toml(&stations_to_toml(&s).unwrap(), "w.toml").unwrap();
    assert_eq!(back, s);
}

#[test]
fn frame_axes_by_hand() {
    // At 0°N 0°E: north = +Z_ecef, up = +X_ecef, east = +Y_ecef.
    let s = Station::new("Null", 0.0, 0.0, 0.0);
    let c = s.frame().local_from_ecef();
    let expect = nalgebra::Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    assert!((c - expect).abs().max() < 1e-15);
    assert!((s.ecef_m() - Vector3::new(6_378_137.0, 0.0, 0.0)).norm() < 1e-9);
}

#[test]
fn names_the_readers_would_refuse_are_refused_at_validation() {
    // Before (issue #18, low): the simulator accepted a newline and 5000
    // characters, which its own readers then refused.
    for bad in [
        "Cape\nCod",
        "Tab\there",
        &"x".repeat(5000),
        " Patrick",
        "a,b",
        "",
    ] {
        let e = Station::new(bad, 45.0, 63.0, 100.0).validate().unwrap_err();
        assert!(
            matches!(&e, StationProblem::BadName(n) if n.chars().count() <= 65),
            "{e}"
        );
    }
    for good in [
        "Байконур",
        "Cape Canaveral",
        &"y".repeat(MAX_STATION_NAME_CHARS),
    ] {
        assert!(
            Station::new(good, 45.0, 63.0, 100.0).validate().is_ok(),
            "{good}"
        );
    }
}

//! Inputs that crashed a reader under cargo fuzz (testdata/fuzz-regressions,
//! provenance in its README): each must now be a typed error at its line.

#![allow(clippy::unwrap_used)]

use ascent_radar::csv::read_radar_csv;
use ascent_radar::measurement::ReadErrorKind;

fn regression(name: &str) -> String {
    let path = format!(
        "{}/../../testdata/fuzz-regressions/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    String::from_utf8_lossy(&std::fs::read(path).unwrap()).into_owned()
}

#[test]
fn radar_csv_julian_date_epoch_is_an_error_at_its_line() {
    // `# epoch:JD 19e23018UTC`: an infinite Julian day panicked in hifitime.
    let text = regression("radar_csv-jd-epoch.csv");
    let e = read_radar_csv(&text, "crash.csv", None).unwrap_err();
    assert_eq!(e.line, 1, "{e}");
    assert!(matches!(e.kind, ReadErrorKind::BadEpoch { .. }), "{e}");
    assert!(e.to_string().starts_with("crash.csv:1: "), "{e}");
    // The same epoch forms by hand, finite or not.
    for epoch in [
        "JD 1e400 UTC",
        "MJD inf UTC",
        "SEC NaN TAI",
        "JD 2451545.0 UTC",
    ] {
        let text = format!("# epoch: {epoch}\ntime_s,station,range_m,az_rad,el_rad\n");
        let e = read_radar_csv(&text, "r.csv", None).unwrap_err();
        assert_eq!(e.line, 1, "{epoch}: {e}");
    }
}

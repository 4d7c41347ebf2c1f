//! Inputs that crashed a reader under cargo fuzz (testdata/fuzz-regressions,
//! provenance in its README): each must now be read or be a typed error.

#![allow(clippy::unwrap_used)]

use ascent_core::time::parse_epoch;
use ascent_orbit::opm::read_opm;

fn testdata(name: &str) -> String {
    let path = format!("{}/../../testdata/{name}", env!("CARGO_MANIFEST_DIR"));
    String::from_utf8_lossy(&std::fs::read(path).unwrap()).into_owned()
}

#[test]
fn opm_epoch_with_ten_fraction_digits_is_read_not_a_panic() {
    // `EPOCH = 5999-12-18T14:28:15.1100000007`: more than nine digits of
    // fractional seconds overflowed hifitime's parser. The file has no
    // REF_FRAME or state, so it is now refused for that, as a whole.
    let text = testdata("fuzz-regressions/opm-long-fraction.txt");
    let e = read_opm(&text, "crash.opm").unwrap_err();
    assert_eq!(e.to_string(), "crash.opm: missing REF_FRAME");
    // A complete OPM with a long fraction reads, to the nanosecond.
    let text = testdata("ccsds/OPMExample1.txt").replace(
        "1998-12-18T14:28:15.1172",
        "1998-12-18T14:28:15.117200000123",
    );
    let state = read_opm(&text, "long.opm").unwrap();
    assert_eq!(
        state.epoch,
        parse_epoch("1998-12-18T14:28:15.1172 UTC").unwrap()
    );
}

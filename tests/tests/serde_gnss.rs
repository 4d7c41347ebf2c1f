//! `ascent-gnss`'s optional `serde` feature: satellite ids and systems as
//! RINEX writes them, read back; what RINEX would not accept is refused.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_gnss::{SatId, System};

#[test]
fn satellites_and_systems_round_trip_as_rinex_writes_them() {
    let sats = [SatId::gps(5), SatId::glonass(24), SatId::galileo(11)];
    let json = serde_json::to_string(&sats).unwrap();
    assert_eq!(json, r#"["G05","R24","E11"]"#);
    assert_eq!(serde_json::from_str::<Vec<SatId>>(&json).unwrap(), sats);
    assert_eq!(
        serde_json::from_str::<SatId>(r#""R 5""#).unwrap(),
        SatId::glonass(5)
    );

    let systems = [
        System::Gps,
        System::Glonass,
        System::Galileo,
        System::Beidou,
    ];
    let json = serde_json::to_string(&systems).unwrap();
    assert_eq!(json, r#"["G","R","E","C"]"#);
    assert_eq!(serde_json::from_str::<Vec<System>>(&json).unwrap(), systems);

    for bad in [r#""X01""#, r#""G00""#, r#""G123""#, "5"] {
        assert!(serde_json::from_str::<SatId>(bad).is_err(), "{bad}");
    }
    for bad in [r#""GR""#, r#""""#, r#"" ""#, r#""X""#] {
        assert!(serde_json::from_str::<System>(bad).is_err(), "{bad}");
    }
}

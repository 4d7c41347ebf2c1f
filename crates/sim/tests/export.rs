//! `write_simulation`: the files read back by the readers `ascent process`
//! uses, and a directory that cannot be made is a typed error naming it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::export::{write_simulation, ExportError, FILES};
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::files::load_radar;
use ascent_track::Payload;

#[test]
fn files_read_back_and_a_bad_directory_is_named() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let launch = prepared.simulate(2).unwrap();
    let root = std::env::temp_dir().join(format!("ascent-export-{}", std::process::id()));
    let written = write_simulation(&prepared, &launch, &root).unwrap();
    assert_eq!(written.len(), FILES.len());
    assert!(written.iter().all(|p| p.is_file()));

    // The radar CSV and the TDM each give back every radar measurement.
    let radar = (launch.measurements.iter())
        .filter(|m| matches!(m.payload, Payload::Radar(_)))
        .count();
    for name in ["radar.csv", "radar.tdm"] {
        let text = std::fs::read_to_string(root.join(name)).unwrap();
        let loaded = load_radar(&text, name, None).unwrap();
        assert_eq!(loaded.measurements.len(), radar, "{name}");
    }

    // A directory below a regular file cannot be created.
    let blocked = root.join("nominal.csv").join("out");
    match write_simulation(&prepared, &launch, &blocked) {
        Err(ExportError::Io { path, .. }) => assert_eq!(path, blocked),
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&root).ok();
}

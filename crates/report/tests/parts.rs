//! A report set made mode by mode ([`ModeReport`], as `ascent demo` makes
//! it while the other modes still run) against the one made at once.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::TempDir;
use ascent_report::{synthetic, write_report_set, write_report_set_from, ModeReport, ReportError};
use std::path::{Path, PathBuf};

/// Every file under `dir`, relative, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn parts_made_ahead_give_the_same_files_in_the_same_order() {
    let set = synthetic::report_set(true);
    let (whole, parted) = (TempDir::new("parts-whole"), TempDir::new("parts-parted"));
    let at_once = write_report_set(&whole.0, &set).unwrap();
    // Made last mode first, as the modes may end in any order.
    let mut parts: Vec<_> = set
        .outputs
        .iter()
        .rev()
        .map(|out| ModeReport::make(&parted.0, &set.scenario, set.truth, out, None))
        .collect();
    parts.reverse();
    let by_parts = write_report_set_from(&parted.0, &set, parts).unwrap();
    let relative = |w: &ascent_report::Written, dir: &Path| -> Vec<PathBuf> {
        let strip = |p: &PathBuf| p.strip_prefix(dir).unwrap().to_path_buf();
        w.files.iter().map(strip).collect()
    };
    assert_eq!(relative(&at_once, &whole.0), relative(&by_parts, &parted.0));
    let names = files(&whole.0);
    assert_eq!(names, files(&parted.0));
    assert!(names.len() > 10, "{names:?}");
    for name in names {
        let (a, b) = (whole.0.join(&name), parted.0.join(&name));
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(b).unwrap(),
            "{name:?} differs"
        );
    }
}

#[test]
fn parts_not_of_the_sets_modes_in_its_order_are_refused() {
    let set = synthetic::report_set(true);
    let dir = TempDir::new("parts-mismatch");
    let mut parts: Vec<_> = (set.outputs.iter())
        .map(|out| ModeReport::make(&dir.0, &set.scenario, set.truth, out, None))
        .collect();
    parts.swap(0, 1);
    let err = write_report_set_from(&dir.0, &set, parts).unwrap_err();
    assert!(matches!(err, ReportError::PartsMismatch { .. }), "{err}");
    let text = err.to_string();
    assert!(
        text.contains("loose, radar") && text.contains("radar, loose"),
        "{text}"
    );
    // One part short.
    let parts: Vec<_> = (set.outputs.iter().skip(1))
        .map(|out| ModeReport::make(&dir.0, &set.scenario, set.truth, out, None))
        .collect();
    let err = write_report_set_from(&dir.0, &set, parts).unwrap_err();
    assert!(matches!(err, ReportError::PartsMismatch { .. }), "{err}");
    assert!(!dir.0.join("report.html").exists());
}

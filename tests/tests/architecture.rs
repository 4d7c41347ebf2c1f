//! The dependency rules of docs/architecture.md, checked on the manifests.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;
use std::path::Path;

/// Each crate folder and the Ascent crates its manifest depends on (normal deps).
fn graph() -> BTreeMap<String, Vec<String>> {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates");
    let mut g = BTreeMap::new();
    for entry in std::fs::read_dir(crates).unwrap() {
        let dir = entry.unwrap().path();
        let Ok(manifest) = std::fs::read_to_string(dir.join("Cargo.toml")) else {
            continue;
        };
        let deps = manifest
            .split("\n[")
            .filter(|section| section.starts_with("dependencies]"))
            .flat_map(|section| section.lines().skip(1))
            .filter_map(|l| l.trim().strip_prefix("ascent-"))
            .map(|l| {
                l.split(|c: char| !c.is_alphanumeric())
                    .next()
                    .unwrap_or("")
                    .to_string()
            })
            .collect();
        g.insert(
            dir.file_name().unwrap().to_string_lossy().into_owned(),
            deps,
        );
    }
    g
}

/// Layers from the bottom; a crate may depend only on crates of lower layers.
const LAYERS: [&[&str]; 7] = [
    &["core", "io"],
    &["fusion", "orbit"],
    &["radar", "gnss"],
    &["track"],
    &["sim", "report"],
    &["study"],
    &["cli"],
];

fn layer_of(name: &str) -> usize {
    LAYERS
        .iter()
        .position(|l| l.contains(&name))
        .unwrap_or_else(|| panic!("crate folder {name} is in no layer"))
}

#[test]
fn every_edge_points_down_and_radar_and_gnss_stay_apart() {
    let g = graph();
    assert!(g.contains_key("core") && g.contains_key("cli"));
    for (name, deps) in &g {
        for dep in deps {
            assert!(
                layer_of(dep) < layer_of(name),
                "{name} must not depend on {dep}"
            );
        }
    }
    assert!(!g
        .get("radar")
        .is_some_and(|d| d.contains(&"gnss".to_string())));
    assert!(!g
        .get("gnss")
        .is_some_and(|d| d.contains(&"radar".to_string())));
    assert!(g["core"].is_empty(), "core depends on nothing of Ascent");
}
